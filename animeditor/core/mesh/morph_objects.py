"""Morph objects in a document: their settings, their evaluated weights, checks and constructors.

A ``"morph_mesh"`` object (blend shapes, see :mod:`core.mesh.morph`)::

    data["morph"] = {"base": REF, "targets": [{"name": "smile", "mesh": REF, "min": 0.0, "max": 1.0}, ...],
                     "normals": "blend" | "recompute"}
    component_names["morph_weight"] = ("smile", ...)      # the target names, in the same order

A ``"morph_sequence"`` object (keyed states, see :mod:`core.mesh.morph_sequence`)::

    data["morph_sequence"] = {"states": [{"name": "sphere", "mesh": REF}, ...]}

REF (where a mesh comes from) is ``{"primitive": "cube", ...}``, ``{"shape": "star", ...}`` (a
procedural shape of :mod:`core.mesh.morph_shapes`, stored as its spec only), ``{"asset": id}`` (a mesh
file) or ``{"asset": id, "morph_target": "smile"}`` (a morph target of a glTF file asset).

Weights are clamped to their target's [min, max] when applied, as Blender clamps a shape key's
value to [slider_min, slider_max]; ranges default to 0…1 and may reach −10…10.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.morph import NORMAL_MODES, MorphTopologyError, check_same_topology
from animeditor.core.mesh.morph_shapes import morph_shape_parameters, shape_mesh
from animeditor.core.scene_object import SceneObject

WEIGHT_LIMIT = 10.0          # Blender's bound on slider_min / slider_max
DEFAULT_RANGE = (0.0, 1.0)


@dataclass(frozen=True, slots=True)
class TargetSpec:
    """One morph target: its name, where its mesh comes from, and its weight range."""

    name: str
    mesh: Mapping[str, Any]
    min: float = DEFAULT_RANGE[0]
    max: float = DEFAULT_RANGE[1]


@dataclass(frozen=True, slots=True)
class MorphMeshSpec:
    """The settings of ``data["morph"]``."""

    base: Mapping[str, Any]
    targets: tuple[TargetSpec, ...]
    normals: str = "blend"

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(t.name for t in self.targets)

    def ranges(self) -> np.ndarray:
        """Returns (k, 2) float64 [min, max] per target."""
        return np.array([(t.min, t.max) for t in self.targets], dtype=np.float64).reshape(-1, 2)


@dataclass(frozen=True, slots=True)
class MorphSequenceSpec:
    """The settings of ``data["morph_sequence"]``: (name, mesh ref) per state, in order."""

    states: tuple[tuple[str, Mapping[str, Any]], ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(name for name, _ in self.states)


def morph_mesh_spec(obj: SceneObject) -> MorphMeshSpec:
    """The blend-shape settings of a ``morph_mesh`` object (ValueError saying what is missing)."""
    data = obj.data.get("morph")
    if not isinstance(data, Mapping) or "base" not in data:
        raise ValueError(f"object {obj.name!r}: a morph_mesh needs data['morph'] with a 'base' mesh and 'targets'")
    targets = tuple(TargetSpec(t["name"], t["mesh"], float(t.get("min", DEFAULT_RANGE[0])),
                               float(t.get("max", DEFAULT_RANGE[1]))) for t in data.get("targets", ()))
    return MorphMeshSpec(data["base"], targets, str(data.get("normals", "blend")))


def morph_sequence_spec(obj: SceneObject) -> MorphSequenceSpec:
    """The states of a ``morph_sequence`` object (ValueError if it has none)."""
    data = obj.data.get("morph_sequence")
    states = data.get("states", ()) if isinstance(data, Mapping) else ()
    if not states:
        raise ValueError(f"object {obj.name!r}: a morph_sequence needs data['morph_sequence'] with at least one state")
    return MorphSequenceSpec(tuple((s["name"], s["mesh"]) for s in states))


def clamped_weights(spec: MorphMeshSpec, values: np.ndarray) -> np.ndarray:
    """Returns (k,) float32 evaluated ``morph_weight`` values clamped to each target's range."""
    ranges = spec.ranges()
    w = np.asarray(values, dtype=np.float64).reshape(-1)
    if w.shape[0] != len(ranges):
        raise ValueError(f"expected {len(ranges)} morph weights (one per target); got {w.shape[0]}")
    return np.clip(np.nan_to_num(w), ranges[:, 0], ranges[:, 1]).astype(np.float32)


def procedural_mesh(ref: Mapping[str, Any]) -> Mesh:
    """The mesh of a primitive or shape reference (ValueError for an asset reference or bad parameters)."""
    if "shape" in ref:
        return shape_mesh(ref)
    if "primitive" in ref:
        from animeditor.core.mesh.primitives import make_primitive

        return make_primitive(ref["primitive"], **{k: v for k, v in ref.items() if k != "primitive"})
    raise ValueError(f"mesh reference {dict(ref)!r} is not procedural (it names an asset)")


# ---------------------------------------------------------------------------------------- checks
def _ref_problems(doc, path: str, ref: Mapping[str, Any]) -> tuple[list[tuple[str, str, str]], Mesh | None]:
    """Problems of one mesh reference, and its mesh when it is procedural and valid."""
    if "asset" in ref:
        asset = doc.assets.get(ref["asset"])
        if asset is None:
            return [(f"{path}.asset", "the id of an asset", f"{ref['asset']!r} (no such asset)")], None
        if asset.kind != "mesh":
            return [(f"{path}.asset", "the id of a mesh asset", f"{ref['asset']!r} (a {asset.kind} asset)")], None
        return [], None
    if "shape" in ref:
        allowed = morph_shape_parameters(ref["shape"])
        unknown = [k for k in ref if k not in allowed and k != "shape"]
        if unknown:
            return [(f"{path}.{k}", f"a parameter of shape {ref['shape']!r} ({', '.join(allowed)})", repr(k))
                    for k in unknown], None
    try:
        return [], procedural_mesh(ref)
    except (ValueError, TypeError) as exc:
        return [(path, "valid mesh parameters", str(exc))], None


def _object_problems(doc, oid: str, obj: SceneObject) -> list[tuple[str, str, str]]:
    where = f"objects.{oid}.data"
    out: list[tuple[str, str, str]] = []
    if obj.kind == "morph_mesh":
        try:
            spec = morph_mesh_spec(obj)
        except (ValueError, KeyError, TypeError) as exc:
            return [(f"{where}.morph", "a base mesh and targets", str(exc))]
        if spec.normals not in NORMAL_MODES:
            out.append((f"{where}.morph.normals", f"one of {', '.join(NORMAL_MODES)}", repr(spec.normals)))
        names = obj.component_names.get("morph_weight", ())
        if tuple(names) != spec.names:
            out.append((f"objects.{oid}.component_names.morph_weight",
                        f"the target names in order {list(spec.names)}", repr(list(names))))
        ref_problems, base = _ref_problems(doc, f"{where}.morph.base", spec.base)
        out += ref_problems
        for i, t in enumerate(spec.targets):
            path = f"{where}.morph.targets[{i}]"
            if not -WEIGHT_LIMIT <= t.min < t.max <= WEIGHT_LIMIT:
                out.append((path, f"min < max within [-{WEIGHT_LIMIT:g}, {WEIGHT_LIMIT:g}]", f"[{t.min!r}, {t.max!r}]"))
            ref_problems, mesh = _ref_problems(doc, f"{path}.mesh", t.mesh)
            out += ref_problems
            if base is not None and mesh is not None:
                try:
                    check_same_topology("morph target", t.name, mesh, "the base mesh", base)
                except MorphTopologyError as exc:
                    out.append((f"{path}.mesh", "the base mesh's vertex count and faces", str(exc)))
        if len(set(spec.names)) != len(spec.names):
            out.append((f"{where}.morph.targets", "unique target names", repr(list(spec.names))))
    elif obj.kind == "morph_sequence":
        try:
            spec_s = morph_sequence_spec(obj)
        except (ValueError, KeyError, TypeError) as exc:
            return [(f"{where}.morph_sequence", "at least one state", str(exc))]
        first: tuple[str, Mesh] | None = None
        for i, (name, ref) in enumerate(spec_s.states):
            path = f"{where}.morph_sequence.states[{i}].mesh"
            ref_problems, mesh = _ref_problems(doc, path, ref)
            out += ref_problems
            if mesh is None:
                continue
            if first is None:
                first = (name, mesh)
                continue
            try:
                check_same_topology("morph state", name, mesh, f"the first state {first[0]!r}", first[1])
            except MorphTopologyError as exc:
                out.append((path, "the first state's vertex count and faces", str(exc)))
        if len(set(spec_s.names)) != len(spec_s.names):
            out.append((f"{where}.morph_sequence.states", "unique state names", repr(list(spec_s.names))))
    return out


def morph_problems(doc) -> list[tuple[str, str, str]]:
    """``(json_path, expected, found)`` for every morph object whose settings do not fit together:
    missing assets, bad shape parameters, target names that are not the weight components,
    ranges outside −10…10, procedural targets or states whose topology differs. (Files are checked
    when they are loaded: see ``io.media.morph_import``.)"""
    out = []
    for oid, obj in doc.objects.items():
        out += _object_problems(doc, oid, obj)
    return out


# ---------------------------------------------------------------------------------- constructors
def morph_mesh_object(name: str, base: Mapping[str, Any], targets: Sequence[TargetSpec], *,
                      normals: str = "blend", properties: Mapping[str, Sequence[float]] | None = None) -> SceneObject:
    """A ``morph_mesh`` object with ``targets`` (their names become the ``morph_weight`` components)."""
    if normals not in NORMAL_MODES:
        raise ValueError(f"morph normals must be one of {', '.join(NORMAL_MODES)}; got {normals!r}")
    entries = []
    for t in targets:
        if not -WEIGHT_LIMIT <= t.min < t.max <= WEIGHT_LIMIT:
            raise ValueError(f"morph target {t.name!r}: range must be min < max within "
                             f"[-{WEIGHT_LIMIT:g}, {WEIGHT_LIMIT:g}]; got [{t.min!r}, {t.max!r}]")
        entries.append({"name": t.name, "mesh": dict(t.mesh), "min": t.min, "max": t.max})
    return SceneObject(name, kind="morph_mesh", properties=dict(properties or {}),
                       component_names={"morph_weight": tuple(t.name for t in targets)},
                       data={"morph": {"base": dict(base), "targets": entries, "normals": normals}})


def morph_sequence_object(name: str, states: Sequence[tuple[str, Mapping[str, Any]]], *,
                          properties: Mapping[str, Sequence[float]] | None = None) -> SceneObject:
    """A ``morph_sequence`` object through ``states`` = [(name, mesh ref), ...] in order."""
    if not states:
        raise ValueError("a morph sequence needs at least one state; got none")
    return SceneObject(name, kind="morph_sequence", properties=dict(properties or {}),
                       data={"morph_sequence": {"states": [{"name": n, "mesh": dict(r)} for n, r in states]}})


def weight_curve(object_id: str, target: str, points: Sequence[tuple[float, float]], *,
                 interp: str = "bezier", **curve_settings: Any) -> Curve:
    """The curve of ``<object_id>/morph_weight[<target>]`` through (time_s, weight) ``points``."""
    keys = [Key(id=f"k{i}", time_s=float(t), value=float(w), interp=interp) for i, (t, w) in enumerate(points)]
    return Curve.from_keys(f"{object_id}/morph_weight[{target}]", keys, **curve_settings)


def add_morph_to_showcase(doc, *, object_id: str = "blob", location: Sequence[float] = (-2.5, 1.0, 1.5)) -> None:
    """Add a small face-like blob with smile / blink / puff targets and their weight curves (one patch).

    The weights are keyed in seconds so any frame rate works: a smile that builds and fades over
    the first 2 s, two quick blinks, and a puff held in the middle; all loop (cycle extrapolation).
    """
    oid = doc.new_id("objects", object_id)
    shape = {"segments": 32, "rings": 16}
    blob = morph_mesh_object("Blob", {"shape": "face", **shape}, [
        TargetSpec(name, {"shape": f"face_{name}", **shape}) for name in ("smile", "blink", "puff")],
        properties={"location": tuple(location), "scale": (0.6, 0.6, 0.6), "color": (0.95, 0.72, 0.55, 1.0)})
    cycle = {"extrapolation_before": "cycle", "extrapolation_after": "cycle"}
    curves = {
        "smile": weight_curve(oid, "smile", [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0), (4.0, 0.0)], **cycle),
        "blink": weight_curve(oid, "blink", [(0.0, 0.0), (0.5, 0.0), (0.6, 1.0), (0.7, 0.0),
                                             (2.5, 0.0), (2.6, 1.0), (2.7, 0.0), (4.0, 0.0)], interp="linear", **cycle),
        "puff": weight_curve(oid, "puff", [(0.0, 0.0), (2.0, 0.0), (2.75, 1.0), (3.25, 1.0), (4.0, 0.0)], **cycle),
    }
    patch: dict = {("objects", oid): blob}
    for name, curve in curves.items():
        patch[("curves", doc.new_id("curves", f"{oid}_{name}"))] = curve
    doc.apply_patch(patch)


__all__ = ["DEFAULT_RANGE", "MorphMeshSpec", "MorphSequenceSpec", "TargetSpec", "WEIGHT_LIMIT",
           "add_morph_to_showcase", "clamped_weights", "morph_mesh_object", "morph_mesh_spec", "morph_problems",
           "morph_sequence_object", "morph_sequence_spec", "procedural_mesh", "weight_curve"]
