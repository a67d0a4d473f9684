"""Bake: whatever moves an owner's transform (pose modifiers such as follow-path, IK, clip-layer
strips, drivers of any kind) keyed every N frames, then switched off, in one patch.

The document is evaluated at frames ``start, start + step, ..., end`` (the end always included);
each baked owner (an object, or an armature object with all its bones) gets new ``location``,
rotation (Euler curves in its rotation mode, run through the Euler filter; a slerp rotation
track in quaternion mode) and ``scale`` channels holding the evaluated pose values, replacing its
earlier transform channels. A bone's pose values are recovered from its evaluated local transform
(rest ∘ pose: pose location = rest rotation⁻¹ · (local − rest location) / rest scale). What did the
moving is then switched off so the keys are what plays: the object's follow-path binding is
removed, its strips are removed, and an armature's IK influences are set to 0 (their curves
removed), as Blender's Bake Action with Visual Keying and Clear Constraints does. With
``reduce_error`` the new channels are reduced right away (``core.curves.reduce``; degrees for
rotations).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Iterable

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve
from animeditor.core.curves.reduce import NO_CHANGE, ReduceStats, reduce_curves
from animeditor.core.document import Document, Patch, unique_name
from animeditor.core.mocap.tracks import reduce_tracks
from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.euler import quat_to_euler
from animeditor.core.rotation.euler_filter import filter_euler
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
from animeditor.core.target import bone_owner, format_target, parse_target

_TRANSFORM = ("location", "rotation_euler", "rotation_quaternion", "scale")


def bake_frames(frame_start: int, frame_end: int, step: int) -> np.ndarray:
    if frame_end < frame_start:
        raise ValueError(f"bake range {frame_start}..{frame_end}: the end comes before the start")
    if step < 1:
        raise ValueError(f"the bake step must be a whole number of frames >= 1; got {step!r}")
    frames = np.arange(int(frame_start), int(frame_end) + 1, int(step))
    if frames[-1] != frame_end:
        frames = np.append(frames, frame_end)
    return frames


def bake_patch(document: Document, object_ids: Iterable[str], frame_start: int, frame_end: int, *,
               step: int = 1, reduce_error: float | None = None) -> tuple[Patch, ReduceStats]:
    """The patch baking these objects (armatures with their bones) and, with ``reduce_error``,
    the reduction's stats (else keys before = after = the baked keys)."""
    from animeditor.core.actions.edits import set_strips
    from animeditor.core.evaluate import evaluate
    from animeditor.core.scene_object import with_data
    from animeditor.core.skeleton.armature import Armature, armature_of, with_armature

    object_ids = list(dict.fromkeys(object_ids))
    for oid in object_ids:
        if oid not in document.objects:
            raise KeyError(f"no object {oid!r}")
    frames = bake_frames(frame_start, frame_end, step)
    times = frames / document.fps
    owners: list[tuple[str, str, str | None]] = []  # (owner path, object id, bone)
    for oid in object_ids:
        owners.append((oid, oid, None))
        obj = document.objects[oid]
        if obj.kind == "armature":
            owners += [(bone_owner(oid, b.name), oid, b.name) for b in armature_of(obj).bones]
    loc = {o: np.empty((len(frames), 3)) for o, _, _ in owners}
    rot = {o: np.empty((len(frames), 4)) for o, _, _ in owners}
    scl = {o: np.empty((len(frames), 3)) for o, _, _ in owners}
    for j, t in enumerate(times):
        pose = evaluate(document, float(t))
        for owner, oid, bone in owners:
            if bone is None:
                op = pose.objects[oid]
                loc[owner][j] = op.value("location")
                rot[owner][j] = op.rotation_quaternion
                scl[owner][j] = op.value("scale")
            else:
                ap = pose.armatures[oid]
                b = armature_of(document.objects[oid]).bone(bone)
                i = ap.index[bone]
                rest_q = np.asarray(b.rest_rotation)
                local = quat.rotate_vectors(quat.conjugate(rest_q), ap.local_location[i] - np.asarray(b.rest_location))
                loc[owner][j] = local / np.asarray(b.rest_scale)
                rot[owner][j] = ap.pose_rotation[i]
                scl[owner][j] = ap.local_scale[i] / np.asarray(b.rest_scale)
    patch: Patch = {}
    baked = {o for o, _, _ in owners}
    for cid, curve in document.curves.items():
        t = _parse(curve.target)
        if t is not None and t.owner in baked and t.property in _TRANSFORM:
            patch[("curves", cid)] = None
    for tid, track in document.rotation_tracks.items():
        t = _parse(track.target)
        if t is not None and t.owner in baked:
            patch[("rotation_tracks", tid)] = None
    taken_curves = set(document.curves) - {k for (c, k) in patch if c == "curves"}
    taken_tracks = set(document.rotation_tracks) - {k for (c, k) in patch if c == "rotation_tracks"}
    key_ids = [f"f{int(f)}" for f in frames]
    new_curves: dict[str, Curve] = {}
    new_tracks: dict[str, RotationTrack] = {}
    for owner, oid, bone in owners:
        value = document.objects[oid] if bone is None else armature_of(document.objects[oid]).bone(bone)
        stem = owner.replace("/bones[", "_").replace("]", "").replace(" ", "_")
        q = quat.align_hemisphere(rot[owner])
        channels = [("location", loc[owner]), ("scale", scl[owner])]
        if value.rotation_mode == "quaternion":
            tid = unique_name(f"{stem}_rotation", taken_tracks)
            taken_tracks.add(tid)
            new_tracks[tid] = RotationTrack.from_arrays(
                format_target(oid, "rotation_quaternion", bone=bone), key_ids, times, q,
                np.full(len(times), ROTATION_INTERP_CODE["slerp"], dtype=np.int8))
        else:
            channels.insert(1, ("rotation_euler", filter_euler(quat_to_euler(q, value.rotation_mode),
                                                               value.rotation_mode).angles))
        for prop, samples in channels:
            rest = np.asarray(value.value(prop))
            if bone is not None and np.allclose(samples, rest[None, :], atol=1e-12, rtol=0):
                continue  # a bone property nothing moves stays un-keyed
            for axis in range(3):
                cid = unique_name(f"{stem}_{prop}{'xyz'[axis]}", taken_curves)
                taken_curves.add(cid)
                new_curves[cid] = Curve.from_arrays(
                    format_target(oid, prop, axis, bone=bone), key_ids=key_ids, times=times,
                    values=samples[:, axis],
                    interp=np.full(len(times), V.BEZIER, dtype=np.int8))
    stats = ReduceStats(sum(len(c) for c in new_curves.values()) + sum(len(t) for t in new_tracks.values()),
                        sum(len(c) for c in new_curves.values()) + sum(len(t) for t in new_tracks.values()),
                        0.0, len(new_curves) + len(new_tracks))
    if reduce_error is not None:
        reduced_c, sc = reduce_curves(new_curves, reduce_error, fps=document.fps)
        reduced_t, st = reduce_tracks(new_tracks, reduce_error, fps=document.fps)
        new_curves.update(reduced_c)
        new_tracks.update(reduced_t)
        kept = NO_CHANGE.merged(sc).merged(st) if (sc.channels or st.channels) else stats
        stats = kept
    patch.update({("curves", cid): c for cid, c in new_curves.items()})
    patch.update({("rotation_tracks", tid): t for tid, t in new_tracks.items()})
    # Switch off what moved them.
    for oid in object_ids:
        obj = document.objects[oid]
        if (obj.data.get("animation") or {}).get("strips"):
            obj = set_strips(document, oid, [])[("objects", oid)]
            for cid, curve in document.curves.items():
                t = _parse(curve.target)
                if t is not None and t.owner == oid and t.property == "strip_influence":
                    patch[("curves", cid)] = None
        obj = with_data(obj, follow_path=None)
        if obj.kind == "armature":
            armature = armature_of(obj)
            ik_bones = {b.name for b in armature.bones if b.ik is not None}
            if ik_bones:
                bones = []
                for b in armature.bones:
                    if b.name in ik_bones:
                        props = dict(b.properties)
                        props["ik_influence"] = (0.0,)
                        b = replace(b, properties=props)
                    bones.append(b)
                obj = with_armature(obj, Armature(tuple(bones), armature.display, armature.show_rest))
                influence = {f"{bone_owner(oid, n)}/ik_influence" for n in ik_bones}
                for cid, curve in document.curves.items():
                    if curve.target in influence:
                        patch[("curves", cid)] = None
        patch[("objects", oid)] = obj
    return patch, stats


def _parse(target: str):
    try:
        return parse_target(target)
    except ValueError:
        return None


__all__ = ["bake_frames", "bake_patch"]
