"""glTF 2.0 export: a Document as a ``.glb`` (binary) or ``.gltf`` (JSON, buffer embedded) file.

One scene of nodes (one per object, children under their parents), meshes, materials and cameras
(:mod:`animeditor.io.gltf.scene`) and one animation over the document's frame range whose channels
come from :mod:`animeditor.io.gltf.motion` (transforms), :mod:`animeditor.io.gltf.morph_export`
(morph weights) and :mod:`animeditor.io.gltf.texture_export` (colour and texture transforms through
KHR_animation_pointer): exact where glTF can say what the model means, sampled (and measured) where
it cannot. Before writing, every object's exported transform is compared with
:func:`~animeditor.core.evaluate.evaluate` at 25 frames spread over the range; an object that
disagrees (a pose modifier the exporter does not know) is baked from ``evaluate`` instead.

A document with actions (or clip layers) writes its nodes at their rest values (what holds when no
animation plays) and several animations: every action alone (``core.actions.solo.solo_document``)
over its own frame range, named as the action, with ``extras.animeditor`` ``id``, ``frame_range`` and
``active`` (the objects it plays on, which the importer restores); the scene's own channels
(objects without an active action; ``role: "scene"``); and per object with strips one animation
``"<name> layers"`` baked from the evaluated model (``role: "layers"``), since glTF cannot blend.
Constant channels are kept in these (the nodes do not hold their values).

Output is deterministic: the same document gives the same bytes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import Any, Callable

import numpy as np

import animeditor
from animeditor.core.actions.action import action_objects, active_action_of
from animeditor.core.actions.solo import solo_document
from animeditor.core.channel_flags import without_muted
from animeditor.core.actions.strips import strips_of
from animeditor.core.rotation import quaternion as quat
from animeditor.core.document import Document
from animeditor.core.scene_object import with_data
from animeditor.core.target import target_object_id
from animeditor.core.evaluate import evaluate
from animeditor.core.evaluate_range import bone_locals_range
from animeditor.io.atomic_write import write_atomic
from animeditor.io.gltf.buffer import FLOAT, BufferBuilder, glb_bytes, gltf_text
from animeditor.io.gltf.channels import CUBICSPLINE, JUMP_WIDTH_S, LINEAR, SamplerKeys, build_sampler, evaluate_keys
from animeditor.io.gltf.modifiers import EvaluatedTruth, check_times, evaluated_locals, modifier_truths
from animeditor.io.gltf.motion import (
    ChannelPlan, curves_by_component, euler_pieces_of, object_channels, sample_rotations, property_pieces,
    sampled_pieces,
)
from animeditor.io.gltf.morph_export import MORPH_KINDS, weight_values, weights_plan
from animeditor.io.gltf.scene import SceneParts, add_nodes
from animeditor.io.gltf.skins import add_joint_nodes, add_skins, bone_plans
from animeditor.io.gltf.texture_export import TEXTURE_TRANSFORM, static_transform, texture_plans


# ---------------------------------------------------------------------------- the report
class GltfExportError(ValueError):
    """A document or output path that cannot be exported; the message says what was expected."""


class ExportCancelled(Exception):
    """The user cancelled the export; nothing was written."""


@dataclass(frozen=True, slots=True)
class Approximation:
    """A channel glTF cannot hold exactly: ``target`` (``"<object>/<glTF path>"``), what it came
    from, how it was represented, its key count, and the largest error measured against the model
    at the keys and the quarter points of every key interval (in ``unit``: m, rad, or none)."""

    target: str
    source: str
    method: str
    keys: int
    max_error: float
    unit: str

    def line(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        return (f"{self.target} ({self.source}): {self.method}, {self.keys} keys, "
                f"largest error {self.max_error:.3g}{unit}")


@dataclass(frozen=True, slots=True)
class ExportReport:
    """The result of :func:`animeditor.io.gltf.export.export_gltf`."""

    path: Path | None
    byte_count: int
    node_count: int
    mesh_count: int
    channel_count: int
    exact_channel_count: int
    approximations: tuple[Approximation, ...] = ()
    warnings: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    extensions_used: tuple[str, ...] = ()

    @property
    def max_error(self) -> float:
        """The largest error of any approximation (0 when everything is exact)."""
        return max((a.max_error for a in self.approximations), default=0.0)

    def lines(self) -> list[str]:
        """The report as text lines for a terminal or a dialog."""
        where = str(self.path) if self.path is not None else "(memory)"
        out = [f"{where}: {self.byte_count} bytes, {self.node_count} nodes, {self.mesh_count} meshes, "
               f"{self.channel_count} animation channels ({self.exact_channel_count} exact)"]
        if self.extensions_used:
            out.append("extensions used (not required): " + ", ".join(self.extensions_used))
        out += ["approximation: " + a.line() for a in self.approximations]
        out += ["warning: " + w for w in self.warnings]
        out += ["note: " + n for n in self.notes]
        return out

POINTER = "KHR_animation_pointer"
SUFFIXES = (".glb", ".gltf")
_CHECK_ATOL = 1e-5
Progress = Callable[[float], None]
Cancel = Callable[[], bool]


def _has_morph(document: Document, oid: str) -> bool:
    """Whether a morph object's settings can be read (a broken one exports as an empty node)."""
    try:
        weight_values(document, oid, {}, [0.0])
    except (ValueError, KeyError, TypeError):
        return False
    return True


def _local_trs(pose, oid: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    op = pose.objects[oid]
    return np.array(op.location), np.array(op.rotation_quaternion), np.array(op.scale)


def _extrapolation_warnings(document: Document, t0: float, t1: float) -> list[str]:
    out = []
    for cid, curve in document.curves.items():
        if len(curve) < 2:
            continue
        first, last = curve.time_range()
        sides = [(mode, side) for mode, side, beyond in
                 ((curve.extrapolation_before, "before", t0 < first), (curve.extrapolation_after, "after", t1 > last))
                 if beyond and mode != "constant"]
        for mode, side in sides:
            out.append(f"curve {cid!r} ({curve.target}) extrapolates {side} its keys ({mode}); glTF cannot, so it "
                       f"is baked over the frame range")
        if first < t0 or last > t1:
            out.append(f"curve {cid!r} ({curve.target}) has keys outside the frame range; the export covers the "
                       f"frame range only")
    return out


def _check_objects(document: Document, plans: dict[str, list[ChannelPlan]],
                   trs0: dict[str, tuple], t0: float, t1: float) -> list[str]:
    """Objects whose exported local transform differs from ``evaluate`` at the check frames."""
    times = check_times(t0, t1, document.fps)
    truth = evaluated_locals(document, times)
    bad = []
    for oid in document.objects:
        by_path = {p.path: p for p in plans.get(oid, [])}
        for index, path in enumerate(("translation", "rotation", "scale")):
            want = truth[oid][index]
            plan = by_path.get(path)
            got = evaluate_keys(plan.keys, times) if plan else np.repeat(trs0[oid][index][None], times.size, axis=0)
            if path == "rotation":
                wrong = np.any(quat.angle_between(want, got) > _CHECK_ATOL)
            else:
                wrong = np.any(np.abs(want - got) > _CHECK_ATOL * np.maximum(1.0, np.abs(want)))
            if wrong:
                bad.append(oid)
                break
    return bad


def _baked_plans(document: Document, oid: str, t0: float, t1: float,
                 keep_constant: bool = False) -> list[ChannelPlan]:
    truths = EvaluatedTruth(document, oid).truths()
    out = []
    for prop, path, rotation, unit in (("location", "translation", False, "m"), ("rotation", "rotation", True, "rad"),
                                       ("scale", "scale", False, "")):
        pieces = sampled_pieces(truths[prop], t0, t1, document.fps, rotation=rotation)
        keys, fit = build_sampler(pieces, fps=document.fps, allowed=() if rotation else (LINEAR,),
                                  rotation=rotation)
        if keep_constant or not np.all(keys.values == keys.values[0]):
            out.append(ChannelPlan(oid, path, keys, fit, f"{prop} (evaluated frame by frame)", unit, truths[prop]))
    return out


def _color_plan(document: Document, oid: str, curves: dict, material: int, t0: float, t1: float) -> ChannelPlan | None:
    if not curves.get("color"):
        return None
    pieces = property_pieces(curves["color"], document.objects[oid].value("color"), t0, t1, document.fps)
    keys, fit = build_sampler(pieces, fps=document.fps)
    if np.all(keys.values == keys.values[0]):
        return None
    return ChannelPlan(oid, f"/materials/{material}/pbrMetallicRoughness/baseColorFactor", keys, fit,
                       "color curves", "", pieces.truth)


def _output_array(keys: SamplerKeys) -> np.ndarray:
    """Sampler output values in glTF's layout: rotations (x, y, z, w); CUBICSPLINE [in, value, out] per key."""
    def order(a):
        return a[:, [1, 2, 3, 0]] if keys.rotation else a

    if keys.interpolation != CUBICSPLINE:
        return order(keys.values)
    stacked = np.stack([order(keys.in_tangents), order(keys.values), order(keys.out_tangents)], axis=1)
    return stacked.reshape(-1, keys.values.shape[1])


def _animation(builder: BufferBuilder, plans: list[ChannelPlan], node_of: dict[str, int], shift_s: float,
               name: str = "Animation", extras: dict | None = None) -> dict:
    samplers, channels = [], []
    inputs: dict[bytes, int] = {}
    for plan in plans:
        times = (plan.keys.times + shift_s).astype(np.float32)
        key = times.tobytes()
        if key not in inputs:
            inputs[key] = builder.add_accessor(times, FLOAT, bounds=True)
        values = _output_array(plan.keys)
        # Weights are SCALAR: all targets' weights of a key, key after key.
        output = builder.add_accessor(values.reshape(-1, 1) if plan.path == "weights" else values, FLOAT)
        samplers.append({"input": inputs[key], "interpolation": plan.keys.interpolation, "output": output})
        if plan.path.startswith("/"):
            target: dict[str, Any] = {"path": "pointer", "extensions": {POINTER: {"pointer": plan.path}}}
        else:
            target = {"node": node_of[plan.object_id], "path": plan.path}
        channels.append({"sampler": len(samplers) - 1, "target": target})
    out: dict[str, Any] = {"name": name, "samplers": samplers, "channels": channels}
    if extras:
        out["extras"] = {"animeditor": extras}
    return out


def _approximations(plans: list[ChannelPlan], warnings: list[str]) -> list[Approximation]:
    out = []
    for plan in plans:
        target = f"{plan.object_id}/{plan.path}"
        fit = plan.fit
        if fit.method == "sampled":
            how = "slerp" if plan.keys.rotation else "linear"
            out.append(Approximation(target, plan.source, f"sampled ({how}) at up to {fit.sample_rate_hz:g} samples/s",
                                     plan.keys.count, fit.max_error, plan.unit))
        if fit.jumps:
            out.append(Approximation(target, plan.source, f"{fit.jumps} jump(s) spread over {JUMP_WIDTH_S * 1e6:g} µs "
                                     f"each (error outside them measured)", plan.keys.count, fit.max_error, plan.unit))
        if fit.unmet:
            warnings.append(f"{target}: sampling at {fit.sample_rate_hz:g} samples/s still leaves an error of "
                            f"{fit.max_error:.3g} {plan.unit}".rstrip())
    return out


def _plan_animation(document: Document, parts: SceneParts, trs0: dict[str, tuple], t0: float, t1: float,
                    step: Callable[[float], None], lo: float, hi: float, *,
                    keep_constant: bool = False,
                    only: frozenset | None = None) -> tuple[list[ChannelPlan], list[str], list[str]]:
    """The channels of ``document``'s animation over [t0, t1] (per object: transform, bones, morph
    weights, colour and texture transforms; objects the check finds wrong baked), its warnings and
    notes. ``keep_constant``: channels that do not change are kept (the nodes hold rest values, not
    this animation's). ``only``: the objects this animation animates (None: all)."""
    warnings: list[str] = []
    notes: list[str] = []
    plans: dict[str, list[ChannelPlan]] = {}
    bones: dict[str, list[ChannelPlan]] = {}
    pointer_plans: list[ChannelPlan] = []
    curves = curves_by_component(document)
    warnings += _extrapolation_warnings(document, t0, t1)
    baked = modifier_truths(document, t0)
    count = max(1, len(document.objects))
    poses: dict[float, object] = {}   # IK bones: every bone and channel asks for the same times

    def pose_at(times):
        out = []
        for t in times:
            t = float(t)
            got = poses.get(t)
            if got is None:
                if len(poses) > 200_000:
                    poses.clear()
                got = poses[t] = evaluate(document, t)
            out.append(got)
        return out

    moving = [oid for oid in document.objects if (only is None or oid in only) and oid not in parts.skinned]
    # Euler rotations are sampled for all objects together (one refinement pass over all of them).
    euler_pieces = {oid: p for oid in moving
                    if (p := euler_pieces_of(document, oid, curves.get(oid, {}), t0, t1, baked.get(oid))) is not None}
    step(lo + 0.1 * (hi - lo))
    euler_sampled = sample_rotations(euler_pieces, document.fps,
                                     step=lambda f: step(lo + (0.1 + 0.4 * f) * (hi - lo)))
    for i, oid in enumerate(document.objects):
        if only is not None and oid not in only:
            continue
        own = curves.get(oid, {})
        euler = (euler_pieces[oid], euler_sampled.get(oid)) if oid in euler_pieces else None
        plans[oid] = ([] if oid in parts.skinned else   # glTF ignores a skinned mesh node's transform
                      object_channels(document, oid, own, t0, t1, baked=baked.get(oid),
                                      keep_constant=keep_constant, euler=euler))
        if document.objects[oid].kind == "armature":
            bones[oid] = bone_plans(document, oid, curves, t0, t1, pose_at, keep_constant=keep_constant)
        if oid in parts.mesh_of and "targets" in parts.meshes[parts.mesh_of[oid]]["primitives"][0]:
            weights = weights_plan(document, oid, own, t0, t1)
            if weights is not None:
                plans[oid].append(weights)
        if oid in parts.material_of:
            color = _color_plan(document, oid, own, parts.material_of[oid], t0, t1)
            if color is not None:
                pointer_plans.append(color)
        if oid in parts.grid_of:
            texture, texture_notes = texture_plans(document, oid, parts.material_of[oid], parts.grid_of[oid],
                                                   own, t0, t1)
            pointer_plans += texture
            notes += texture_notes
        step(lo + (hi - lo) * (0.5 + 0.5 * (i + 1) / count))
    for oid in _check_objects(document, plans, trs0, t0, t1):
        if oid in parts.skinned:   # its transform held still in the check: it moves, and glTF cannot say so
            notes.append(f"{oid}: the skinned mesh object's own transform is animated, which glTF cannot "
                         f"express (a skinned mesh node's transform is ignored); exported without that "
                         f"animation (the first frame's transform is kept in the node's extras)")
            continue
        warnings.append(f"object {oid!r}: its curves do not give its evaluated transform (a pose modifier?); "
                        f"baked from the evaluated model instead")
        plans[oid] = _baked_plans(document, oid, t0, t1, keep_constant)
    plans_out = [p for oid in document.objects for p in plans.get(oid, []) + bones.get(oid, [])] + pointer_plans
    return plans_out, warnings, notes


@dataclass(frozen=True, slots=True, eq=False)
class _Job:
    """One glTF animation to write: its name, the document it plays, its extras and role."""

    name: str
    document: Document
    extras: dict | None
    role: str                 # "scene" (objects without an active action), "action", "layers"
    object_id: str | None = None
    objects: frozenset | None = None   # the objects the animation moves (None: all)

    @property
    def t0(self) -> float:
        return self.document.time_range_s()[0]

    @property
    def t1(self) -> float:
        return self.document.time_range_s()[1]


def _has_actions(document: Document) -> bool:
    return bool(document.actions) or any(obj.data.get("animation") for obj in document.objects.values())


def _without_animation(document: Document, curves: dict, tracks: dict, frame_range: tuple[int, int]) -> Document:
    objects = {oid: with_data(obj, animation=None) if obj.data.get("animation") else obj
               for oid, obj in document.objects.items()}
    return Document.from_parts(fps=document.fps, frame_range=frame_range, objects=objects, curves=curves,
                               rotation_tracks=tracks, assets=document.assets, view=document.view,
                               path=document.path)


def _rest_document(document: Document) -> Document:
    """The document with nothing animated: what the nodes hold when no animation plays."""
    return _without_animation(document, {}, {}, (document.frame_start, document.frame_end))


def _layered_objects(document: Document) -> set[str]:
    out = set()
    for oid, obj in document.objects.items():
        try:
            if strips_of(obj):
                out.add(oid)
        except (ValueError, KeyError, TypeError):
            pass
    return out


def _animation_jobs(document: Document, notes: list[str]) -> list[_Job]:
    """The animations of a document with actions: every action alone over its own frame range (as
    ``sample --action`` plays it), the scene's own channels (objects without an active action), and
    per object with clip layers its evaluated motion, baked (glTF cannot blend animations)."""
    layered = _layered_objects(document)
    jobs = []
    for aid, action in document.actions.items():
        active = sorted(oid for oid, obj in document.objects.items()
                        if active_action_of(obj) == aid and oid not in layered)
        extras = {"id": aid, "frame_range": list(action.frame_range), "active": active}
        # only the objects the action animates: the others (a follow-path glider, an IK leg) are not its
        jobs.append(_Job(action.name, solo_document(document, aid), extras, "action",
                         objects=frozenset(action_objects(document, aid))))
    live = {oid for oid, obj in document.objects.items() if active_action_of(obj) is None and oid not in layered}
    curves = {cid: c for cid, c in document.curves.items() if target_object_id(c.target) in live}
    tracks = {tid: t for tid, t in document.rotation_tracks.items() if target_object_id(t.target) in live}
    if curves or tracks:
        scene = _without_animation(document, curves, tracks, (document.frame_start, document.frame_end))
        jobs.append(_Job("Animation", scene, {"role": "scene"}, "scene", objects=frozenset(live)))
    for oid in sorted(layered, key=list(document.objects).index):
        name = f"{document.objects[oid].name} layers"
        notes.append(f"{oid}: its clip layers (strips) are exported baked from the evaluated model as the animation "
                     f"{name!r}; glTF has no blending of animations")
        jobs.append(_Job(name, document, {"role": "layers", "object": oid, "active": [oid],
                                          "frame_range": [document.frame_start, document.frame_end]},
                         "layers", oid))
    # Viewers (Blender's importer, three.js loaders) start on the first animation: what plays in the
    # editor comes first — the scene's own animation (which moves most objects; Blender 3.4 leaves an
    # object it does not move at rest when an action's animation comes first), then the actions active
    # somewhere and the clip layers — and the actions waiting to be assigned after.
    playing = ([j for j in jobs if j.role == "scene"] +
               [j for j in jobs if j.role != "scene" and (j.role != "action" or j.extras["active"])])
    return playing + [j for j in jobs if j not in playing]


class _BonesAt:
    """One time of ``bone_locals_range``, read as ``Pose.armatures[id]`` is by ``bone_plans``."""

    __slots__ = ("armatures",)

    def __init__(self, armature_id: str, bones, j: int) -> None:
        self.armatures = {armature_id: SimpleNamespace(index=bones.index, local_location=bones.location[j],
                                                       local_rotation=bones.rotation[j], local_scale=bones.scale[j])}


def _layer_plans(document: Document, oid: str, t0: float, t1: float) -> list[ChannelPlan]:
    """An object's evaluated motion (strips, active action and all), sampled: its transform and,
    for an armature, every bone's."""
    plans = _baked_plans(document, oid, t0, t1, True)
    if document.objects[oid].kind == "armature":
        poses: dict[float, object] = {}

        only = frozenset({oid})   # the other armatures' bones are not this plan's

        def pose_at(times):
            missing = np.array(sorted({float(t) for t in times} - poses.keys()), dtype=np.float64)
            if missing.size:
                # the bones' local transforms alone, at all the new times at once (what evaluate
                # gives, to the bit); an armature with IK needs each time's whole scene
                bones = bone_locals_range(document, oid, missing)
                for j, t in enumerate(missing.tolist()):
                    poses[t] = (evaluate(document, t, armatures=only) if bones is None
                                else _BonesAt(oid, bones, j))
            return [poses[float(t)] for t in times]

        plans += bone_plans(document, oid, {}, t0, t1, pose_at, keep_constant=True, bake_all=True)
    return plans


def build_gltf(document: Document, *, progress: Progress | None = None,
               cancel: Cancel | None = None) -> tuple[dict, bytes, ExportReport]:
    """The glTF JSON, its binary buffer and the report (without writing anything).

    ``progress(fraction)`` is called as objects are done; when ``cancel()`` returns True the
    export stops with :class:`ExportCancelled`.
    """
    def step(fraction: float) -> None:
        if cancel is not None and cancel():
            raise ExportCancelled("the glTF export was cancelled")
        if progress is not None:
            progress(min(max(fraction, 0.0), 1.0))

    document = without_muted(document)  # a muted channel is not evaluated: its property keeps its rest value
    t0, t1 = document.time_range_s()
    warnings: list[str] = []
    notes: list[str] = []
    layered = _has_actions(document)
    jobs = _animation_jobs(document, notes) if layered else [_Job("Animation", document, None, "scene")]
    animate = t1 > t0
    if not animate and not layered:
        warnings.append(f"the frame range [{document.frame_start}, {document.frame_end}] is a single frame; "
                        f"exported without animation")
        jobs = []
    jobs = [job for job in jobs if job.t1 > job.t0]
    shift_s = max([0.0] + [-job.t0 for job in jobs])   # glTF times may not be negative
    if shift_s:
        notes.append(f"the frame range starts before 0 s; glTF times are shifted by {shift_s:g} s")
    # With actions, every animation plays on its own: the nodes hold the values nothing animates (rest).
    node_doc = _rest_document(document) if layered else document
    pose0 = evaluate(node_doc, t0)
    curves = curves_by_component(node_doc)
    trs0 = {oid: _local_trs(pose0, oid) for oid in document.objects}
    colors = {oid: np.array(pose0.objects[oid].value("color")) for oid in document.objects}
    weights0 = {oid: weight_values(node_doc, oid, curves.get(oid, {}), [t0])[0]
                for oid, obj in document.objects.items() if obj.kind in MORPH_KINDS and _has_morph(node_doc, oid)}
    builder = BufferBuilder()
    parts = SceneParts(builder)

    def texture_transform(oid, grid):
        return static_transform(node_doc, oid, grid, curves.get(oid, {}), t0)

    roots = add_nodes(parts, node_doc, trs0, colors, weights0, texture_transform)
    add_joint_nodes(parts, node_doc, pose0)
    add_skins(parts, node_doc, roots, pose0)
    step(0.1)

    animations: list[dict] = []
    all_plans: list[ChannelPlan] = []
    for k, job in enumerate(jobs):
        lo, hi = 0.1 + 0.8 * k / len(jobs), 0.1 + 0.8 * (k + 1) / len(jobs)
        if job.role == "layers":
            job_plans = _layer_plans(job.document, job.object_id, job.t0, job.t1)
        else:
            job_plans, more_warnings, more_notes = _plan_animation(job.document, parts, trs0, job.t0, job.t1, step,
                                                                   lo, hi, keep_constant=layered, only=job.objects)
            warnings += more_warnings
            notes += more_notes
        step(hi)
        if job_plans:
            animations.append(_animation(builder, job_plans, parts.node_of, shift_s, job.name, job.extras))
            all_plans += job_plans
    step(0.9)
    pointer_plans = [p for p in all_plans if p.path.startswith("/")]
    if any(p.path.endswith("baseColorFactor") for p in pointer_plans):
        notes.append("material colour animation uses KHR_animation_pointer; viewers without it show the "
                     "first frame's colour")
    if any(TEXTURE_TRANSFORM in p.path for p in pointer_plans):
        notes.append("texture animation (flipbooks, UV animation) uses KHR_texture_transform animated through "
                     "KHR_animation_pointer; viewers without KHR_animation_pointer show the first frame")
    notes += parts.notes
    for plan in pointer_plans:
        if not plan.path.endswith("baseColorFactor"):
            continue
        if np.any(plan.keys.values < 0.0) or np.any(plan.keys.values > 1.0):
            warnings.append(f"{plan.object_id}: the animated colour leaves [0, 1]; viewers may clamp it")
    warnings += parts.warnings
    gltf = _assemble(document, parts, roots, builder, animations, all_plans, shift_s)
    binary = builder.data()
    approximations = _approximations(all_plans, warnings)
    report = ExportReport(None, 0, len(parts.nodes), len(parts.meshes), len(all_plans),
                          sum(1 for p in all_plans if p.fit.method == "exact"), tuple(approximations),
                          tuple(warnings), tuple(notes), tuple(gltf.get("extensionsUsed", ())))
    step(1.0)
    return gltf, binary, report


def _assemble(document: Document, parts: SceneParts, roots: list[int], builder: BufferBuilder,
              animations: list[dict], plans: list[ChannelPlan], shift_s: float) -> dict:
    extras = {"animeditor": {"fps": document.fps, "frame_range": [document.frame_start, document.frame_end],
                             "time_shift_s": shift_s}}
    gltf: dict[str, Any] = {"asset": {"version": "2.0", "generator": f"animeditor {animeditor.__version__}",
                                      "extras": extras}}
    used = sorted(parts.extensions | ({POINTER} if any(p.path.startswith("/") for p in plans) else set()))
    if used:
        gltf["extensionsUsed"] = used
    gltf["scene"] = 0
    gltf["scenes"] = [{"name": "Scene", "nodes": roots}] if roots else [{"name": "Scene"}]
    for name, items in (("nodes", parts.nodes), ("meshes", parts.meshes), ("materials", parts.materials),
                        ("textures", parts.textures), ("images", parts.images), ("samplers", parts.samplers),
                        ("cameras", parts.cameras), ("skins", parts.skins)):
        if items:
            gltf[name] = items
    if animations:
        gltf["animations"] = animations
    if builder.accessors:
        gltf["accessors"] = builder.accessors
        gltf["bufferViews"] = builder.buffer_views
        gltf["buffers"] = [{"byteLength": builder.byte_length}]
    return gltf


def export_gltf(document: Document, path: str | Path, progress: Progress | None = None,
                cancel: Cancel | None = None) -> ExportReport:
    """Write ``document`` to ``path`` (``.glb`` or ``.gltf``) atomically and report what was done.

    Raises GltfExportError for an unsupported suffix, ExportCancelled when ``cancel()`` said so
    (nothing written), OSError when the file cannot be written.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise GltfExportError(f"cannot export glTF to {str(path)!r}: expected a .glb or .gltf file; got "
                              f"{suffix or 'no suffix'!r}")
    gltf, binary, report = build_gltf(document, progress=progress, cancel=cancel)
    data = glb_bytes(gltf, binary) if suffix == ".glb" else gltf_text(gltf, binary)
    if cancel is not None and cancel():
        raise ExportCancelled("the glTF export was cancelled")
    write_atomic(path, data)
    return ExportReport(path, len(data), report.node_count, report.mesh_count, report.channel_count,
                        report.exact_channel_count, report.approximations, report.warnings, report.notes,
                        report.extensions_used)


__all__ = ["SUFFIXES", "build_gltf", "export_gltf", "ExportCancelled", "ExportReport", "GltfExportError"]
