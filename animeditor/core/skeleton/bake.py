"""Bake IK into FK keys: one patch (one undo step) that replaces what the IK modifiers of an
armature do over a frame range by rotation keys on the chain bones, then switches IK off.

For every bone in an IK chain, the evaluated pose rotation (after IK, blended by ``ik_influence``)
is keyed at every frame of the range: a rotation track (slerp) for a bone in quaternion mode,
three linear Euler curves (run through the Euler filter, so no key jumps by a turn) otherwise,
replacing the bone's earlier rotation animation. Each IK bone's ``ik_influence`` is then set to 0
and its influence curve removed, so the baked FK pose is what plays, and what exports anywhere.
Blender's "Bake Action" with "Visual Keying" and "Clear Constraints" does the same.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document, unique_name
from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.euler import quat_to_euler
from animeditor.core.rotation.euler_filter import filter_euler
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
from animeditor.core.skeleton.armature import Armature, Bone, armature_of, with_armature
from animeditor.core.target import bone_owner, parse_target

Patch = dict


def ik_chain_bones(document: Document, armature_id: str) -> tuple[str, ...]:
    """Every bone some IK modifier of the armature turns, in bone order."""
    armature = armature_of(document.objects[armature_id])
    names: set[str] = set()
    for bone in armature.bones:
        if bone.ik is not None:
            names.update(armature.chain(bone.name, bone.ik.chain_length))
    return tuple(b.name for b in armature.bones if b.name in names)


def bake_ik(document: Document, armature_id: str, frame_start: int, frame_end: int) -> Patch:
    """The patch baking the armature's IK over frames ``frame_start..frame_end`` (both included)."""
    from animeditor.core.evaluate import evaluate

    obj = document.objects.get(armature_id)
    if obj is None or obj.kind != "armature":
        raise ValueError(f"{armature_id!r} is not an armature")
    if frame_end < frame_start:
        raise ValueError(f"bake range {frame_start}..{frame_end}: the end comes before the start")
    names = ik_chain_bones(document, armature_id)
    if not names:
        raise ValueError(f"armature {armature_id!r} has no IK modifier to bake")
    armature = armature_of(obj)
    frames = np.arange(int(frame_start), int(frame_end) + 1)
    times = frames / document.fps
    rotations = {name: np.empty((len(frames), 4)) for name in names}
    for j, t in enumerate(times):
        pose = evaluate(document, float(t)).armatures[armature_id]
        for name in names:
            rotations[name][j] = pose.pose_rotation[pose.index[name]]
    ik_bones = {b.name for b in armature.bones if b.ik is not None}
    owners = {bone_owner(armature_id, n): n for n in names}
    influence_targets = {f"{bone_owner(armature_id, n)}/ik_influence" for n in ik_bones}
    patch: Patch = {}
    for cid, curve in document.curves.items():
        t = parse_target(curve.target)
        if (t.owner in owners and t.property in ("rotation_euler", "rotation_quaternion")) \
                or curve.target in influence_targets:
            patch[("curves", cid)] = None
    for tid, track in document.rotation_tracks.items():
        if parse_target(track.target).owner in owners:
            patch[("rotation_tracks", tid)] = None
    key_ids = [f"f{int(f)}" for f in frames]
    taken_curves = set(document.curves) - {k for (c, k) in patch if c == "curves"}
    taken_tracks = set(document.rotation_tracks) - {k for (c, k) in patch if c == "rotation_tracks"}
    for name in names:
        bone: Bone = armature.bone(name)
        owner = bone_owner(armature_id, name)
        q = quat.align_hemisphere(rotations[name])
        stem = f"{armature_id}_{name}".replace(" ", "_")
        if bone.rotation_mode == "quaternion":
            tid = unique_name(f"{stem}_rotation", taken_tracks)
            taken_tracks.add(tid)
            patch[("rotation_tracks", tid)] = RotationTrack.from_arrays(
                f"{owner}/rotation_quaternion", key_ids, times, q,
                np.full(len(times), ROTATION_INTERP_CODE["slerp"], dtype=np.int8))
        else:
            angles = filter_euler(quat_to_euler(q, bone.rotation_mode), bone.rotation_mode).angles
            for axis in range(3):
                cid = unique_name(f"{stem}_rot{'xyz'[axis]}", taken_curves)
                taken_curves.add(cid)
                patch[("curves", cid)] = Curve.from_arrays(
                    f"{owner}/rotation_euler[{axis}]", key_ids=key_ids, times=times, values=angles[:, axis],
                    interp=np.full(len(times), V.LINEAR, dtype=np.int8))
    bones = []
    for b in armature.bones:
        if b.name in ik_bones:
            props = dict(b.properties)
            props["ik_influence"] = (0.0,)
            b = replace(b, properties=props)
        bones.append(b)
    patch[("objects", armature_id)] = with_armature(obj, Armature(tuple(bones), armature.display, armature.show_rest))
    return patch
