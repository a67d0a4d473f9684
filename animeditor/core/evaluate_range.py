"""Evaluation over many times at once: ``evaluate_range(document, times_s) -> RangePose``.

What ``core.evaluate.evaluate`` does for one time, done for a whole column of times in one pass
(the same layout, the same arithmetic, so every value equals the one ``evaluate`` gives at that
time, to the bit): every curve at every time through ``PackedCurves.sample_many``, every rotation
track through ``PackedTracks.sample_at(times)``, the values in one (times, values) array, rotations
of all objects at all times converted together, local matrices composed as one stack and world
matrices by one batched matmul per parent depth (the local matrices are composed time by time:
``compose_trs`` turns quaternions into matrices with a matrix product whose rounding depends on how
many rows it is given, and the same rows keep the same bits); bones through
``core.skeleton.pose.pose_armature_range``. What is defined frame by frame runs frame by frame on
its row of the array: clip-layer strips (``core.actions.layers``), the pose modifiers (follow-path
and any registered one; skipped when no object can use them) and IK chains (the armature's bones
posed per time by ``pose_armature``). ``sample --objects`` prints this.
"""

from __future__ import annotations

from dataclasses import dataclass
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from animeditor.core.document import Document
from animeditor.core.evaluate import _layout_for, _Values
from animeditor.core.pose_modifiers import apply_pose_modifiers, registered_may_act
from animeditor.core.skeleton.pose import ArmatureRange, compose_each_time, pose_armature_range


@dataclass(frozen=True, slots=True)
class RangePose:
    """Object transforms at ``times_s`` (k,), objects in ``object_ids`` order (parents first):
    ``location`` (k, n, 3), ``rotation_quaternion`` (k, n, 4) (w, x, y, z, whatever the rotation
    mode), ``scale`` (k, n, 3), ``world_matrix`` (k, n, 4, 4); ``armatures`` by object id."""

    times_s: np.ndarray
    object_ids: tuple[str, ...]
    location: np.ndarray
    rotation_quaternion: np.ndarray
    scale: np.ndarray
    world_matrix: np.ndarray
    armatures: Mapping[str, ArmatureRange]
    curve_values: np.ndarray


def _modifiers_may_act(document: Document) -> bool:
    """Whether running the pose modifiers can change anything: a registered modifier may; the
    built-in follow-path one only moves objects with ``data["follow_path"]``."""
    if registered_may_act(document):
        return True
    return any("follow_path" in obj.data for obj in document.objects.values())


_BLOCK_FLOATS = 1 << 19   # times per block: about this many floats of flat values (4 MiB)


def _block_times(layout) -> int:
    """Times per block of a range evaluation of ``layout`` (its flat values and curves, per time)."""
    return max(16, _BLOCK_FLOATS // max(1, layout.rest.shape[0] + layout.packed._n_curves))


def evaluate_range(document: Document, times_s) -> RangePose:
    """The document's object and bone transforms at every one of ``times_s`` ((k,) seconds).

    Evaluated in blocks of consecutive times, each block's results written into the whole range's
    arrays: a block's temporaries stay a few MiB, so their memory is reused block after block
    (first touches of fresh pages cost more than the arithmetic)."""
    times = np.asarray(times_s, dtype=np.float64).reshape(-1)
    k = times.shape[0]
    layout = _layout_for(document)
    step = _block_times(layout)
    if k <= step:
        return _evaluate_block(document, layout, times)
    first = _evaluate_block(document, layout, times[:step])
    whole = {name: np.empty((k,) + getattr(first, name).shape[1:])
             for name in ("location", "rotation_quaternion", "scale", "world_matrix", "curve_values")}
    bones = {oid: {name: np.empty((k,) + getattr(arm, name).shape[1:]) for name in _BONE_FIELDS}
             for oid, arm in first.armatures.items()}
    for start in range(0, k, step):
        block = first if start == 0 else _evaluate_block(document, layout, times[start:start + step])
        stop = start + block.times_s.shape[0]
        for name, array in whole.items():
            array[start:stop] = getattr(block, name)
        for oid, arrays in bones.items():
            for name, array in arrays.items():
                array[start:stop] = getattr(block.armatures[oid], name)
    for array in [*whole.values(), *(a for arrays in bones.values() for a in arrays.values())]:
        array.setflags(write=False)
    armatures = {oid: ArmatureRange(first.armatures[oid].armature_id, first.armatures[oid].names, **arrays)
                 for oid, arrays in bones.items()}
    return RangePose(times, first.object_ids, whole["location"], whole["rotation_quaternion"], whole["scale"],
                     whole["world_matrix"], MappingProxyType(armatures), whole["curve_values"])


_BONE_FIELDS = ("local_location", "local_rotation", "local_scale", "world_matrix")


def _flat_values(document: Document, layout, times: np.ndarray, modifiers: bool = True):
    """(curve values (k, curves), flat property values (k, F)) at ``times``, as ``evaluate`` makes
    them at each time: clip layers, the document's channels, rotation tracks, the pose modifiers
    (unless ``modifiers`` is False), non-finite values back to rest."""
    k = times.shape[0]
    curve_values = layout.packed.sample_many(times)
    flat = np.repeat(layout.rest[None, :], k, axis=0)
    valid = layout.curve_valid
    slots = layout.curve_slots[valid]
    if layout.strip_layers:   # clip layers blend under the document's own (live) channels, per time
        from animeditor.core.actions.layers import apply_strip_layers

        for j in range(k):
            live = flat[j].copy()
            live[slots] = curve_values[j, valid]
            apply_strip_layers(layout.strip_layers, flat[j], live, float(times[j]))
    flat[:, slots] = curve_values[:, valid]
    if len(layout.tracks):
        flat[:, layout.track_slots] = layout.tracks.sample_at(times)
    if modifiers and _modifiers_may_act(document):
        for j in range(k):
            apply_pose_modifiers(document, float(times[j]), _Values(layout, flat[j]))
    finite = np.isfinite(flat)
    if not finite.all():
        rest = np.broadcast_to(layout.rest, flat.shape)
        flat[~finite] = rest[~finite]
    return curve_values, flat


@dataclass(frozen=True, slots=True)
class BoneLocals:
    """One armature's bones' local transforms (rest ∘ pose: a glTF joint's TRS) at ``times_s`` (k,):
    ``location`` (k, n, 3), ``rotation`` (k, n, 4), ``scale`` (k, n, 3), bones in ``names`` order
    (``index`` by name)."""

    times_s: np.ndarray
    names: tuple[str, ...]
    index: Mapping[str, int]
    location: np.ndarray
    rotation: np.ndarray
    scale: np.ndarray


def bone_locals_range(document: Document, armature_id: str, times_s) -> BoneLocals | None:
    """The bones' local transforms of armature ``armature_id`` at every one of ``times_s``,
    evaluating only what they depend on: their channels, clip layers and rotation tracks (what
    ``evaluate`` gives at each time, to the bit), not the rest of the scene. None where more is
    needed: an armature with IK (its bones follow other objects), or a registered pose modifier
    that may act on the document (it might write bone channels)."""
    if registered_may_act(document):
        return None
    from animeditor.core.skeleton.pose import _pose_rotations

    layout = _layout_for(document)
    arm = dict(layout.armatures).get(armature_id)
    if arm is None or arm.iks:
        return None
    times = np.asarray(times_s, dtype=np.float64).reshape(-1)
    k, n = times.shape[0], len(arm.names)
    loc, rot, scale = np.empty((k, n, 3)), np.empty((k, n, 4)), np.empty((k, n, 3))
    step = _block_times(layout)
    for start in range(0, k, step):
        tb = times[start:start + step]
        _, flat = _flat_values(document, layout, tb, modifiers=False)
        if n:
            b_loc, b_rot, b_scale, _ = arm._local(flat[:, arm.loc_idx], _pose_rotations(arm, flat), flat[:, arm.scale_idx])
            loc[start:start + tb.shape[0]], rot[start:start + tb.shape[0]] = b_loc, b_rot
            scale[start:start + tb.shape[0]] = b_scale
    for a in (loc, rot, scale):
        a.setflags(write=False)
    return BoneLocals(times, tuple(arm.names), MappingProxyType(dict(arm.index)), loc, rot, scale)


def _evaluate_block(document: Document, layout, times: np.ndarray) -> RangePose:
    from animeditor.core.rotation.euler import quat_from_euler
    from animeditor.core.rotation.quaternion import normalize_or_identity

    k = times.shape[0]
    curve_values, flat = _flat_values(document, layout, times)
    n = len(layout.order)
    q = np.empty((k, n, 4))
    for mode, rows, euler_idx in layout.rotation_groups:
        if mode == "quaternion":
            q[:, rows] = normalize_or_identity(flat[:, layout.quat_idx[rows]])
        else:
            q[:, rows] = quat_from_euler(flat[:, euler_idx], mode)
    loc, scale = flat[:, layout.loc_idx], flat[:, layout.scale_idx]
    world = compose_each_time(loc, q, scale)   # local matrices, made world in place depth by depth
    for rows, parents in layout.levels:
        world[:, rows] = world[:, parents] @ world[:, rows]
    armatures = {}
    if layout.armatures:
        def object_world(j: int):
            def world_of(oid: str):
                i = layout.index.get(oid)
                return None if i is None else world[j, i]
            return world_of

        for oid, arm_layout in layout.armatures:
            armatures[oid] = pose_armature_range(arm_layout, flat, world[:, layout.index[oid]], object_world)
    for a in (loc, q, scale, world, curve_values):
        a.setflags(write=False)
    return RangePose(times, tuple(layout.order), loc, q, scale, world, MappingProxyType(armatures), curve_values)
