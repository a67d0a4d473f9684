"""An armature's animation as a BVH file, baked to the BVH frame grid.

:func:`export_bvh` evaluates the document (or one action alone, ``core.actions.solo``) at every frame
of its range and writes each bone as a joint whose frame is the bone's own (rest ∘ pose, IK
included), so Blender's importer and three.js's ``BVHLoader`` put every joint where the editor has
its bone:

- ``OFFSET`` is the bone's rest location in its parent's frame; a root's is ``0 0 0`` and its
  position channels carry the armature object's world transform composed with the bone's (BVH has
  no object transform), in scene units;
- a joint's rotation channels follow its bone's ``rotation_mode``: an intrinsic Tait-Bryan order is
  written as it is (``"ZXY"`` → ``Zrotation Xrotation Yrotation``), an extrinsic one as the intrinsic
  order it equals (``"xyz"`` → ``Zrotation Yrotation Xrotation``); quaternion and proper-Euler bones
  get the Tait-Bryan order whose middle angle stays farthest from ±90° (gimbal lock) over the
  whole clip. Angles are Euler-filtered (no 360° jumps between frames), in degrees;
- non-root joints get position channels only when their location moves; their values are the
  joint's translation in the parent's frame (as Blender reads them; three.js adds them to the
  ``OFFSET``);
- a leaf bone's tail is its ``End Site`` (its ``tail``, else ``length`` along its +Y). BVH has no scale: a bone whose
  scale is not 1 is written without it, with a warning.
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.euler import quat_to_euler
from animeditor.core.rotation.euler_filter import filter_euler
from animeditor.core.rotation.gimbal import lock_distance_rad
from animeditor.core.rotation.matrix import decompose_trs

TAIT_BRYAN: tuple[str, ...] = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")


class BvhExportError(ValueError):
    """The document cannot be written as BVH (no armature, an unknown action...)."""


@dataclass(frozen=True, slots=True)
class BvhExportReport:
    path: Path
    armature_id: str
    joint_count: int
    frame_count: int
    fps: float
    orders: dict
    warnings: tuple[str, ...] = ()

    def lines(self) -> list[str]:
        chosen = [f"{b} {o}" for b, o in self.orders.items()]
        out = [f"{self.path}: {self.joint_count} joints of {self.armature_id!r}, {self.frame_count} frames at {self.fps:g} fps"]
        if chosen:
            out.append("note: quaternion bones written in the Euler order farthest from gimbal lock: " + ", ".join(chosen))
        return out + ["warning: " + w for w in self.warnings]


def best_euler_order(q: np.ndarray) -> str:
    """The intrinsic Tait-Bryan order whose middle angle stays farthest from gimbal lock over all
    rotations ``q`` (n, 4): the largest smallest lock distance (ties: the first in TAIT_BRYAN)."""
    best, best_d = TAIT_BRYAN[0], -1.0
    for order in TAIT_BRYAN:
        d = float(np.min(lock_distance_rad(q, order))) if len(q) else 0.0
        if d > best_d + 1e-12:
            best, best_d = order, d
    return best


def channel_order(mode: str, q: np.ndarray) -> tuple[str, bool]:
    """(intrinsic order, chosen): the BVH rotation order of a bone in ``mode`` over rotations ``q``;
    ``chosen`` is True when it was picked for lock distance (quaternion and proper-Euler modes)."""
    if mode.upper() in TAIT_BRYAN:
        return (mode if mode.isupper() else mode[::-1].upper()), False
    return best_euler_order(q), True


def _pick_armature(document, armature: str | None) -> str:
    arms = [oid for oid, o in document.objects.items() if o.kind == "armature"]
    if armature is None:
        if len(arms) == 1:
            return arms[0]
        if not arms:
            raise BvhExportError("the project has no armature to write as BVH")
        raise BvhExportError(f"the project has {len(arms)} armatures ({', '.join(arms)}); choose one with --armature")
    if armature in arms:
        return armature
    named = [oid for oid in arms if document.objects[oid].name == armature]
    if len(named) == 1:
        return named[0]
    raise BvhExportError(f"--armature {armature!r}: no such armature; the project has {', '.join(arms) or 'none'}")


def _bvh_names(names) -> tuple[list[str], list[str]]:
    out, warnings, taken = [], [], set()
    for n in names:
        clean = re.sub(r"\s+", "_", n.strip()) or "bone"
        base, k = clean, 1
        while clean in taken:
            clean = f"{base}.{k:03d}"
            k += 1
        taken.add(clean)
        if clean != n:
            warnings.append(f"bone {n!r} is written as {clean!r} (BVH names have no spaces)")
        out.append(clean)
    return out, warnings


def bake_armature(document, armature_id: str, frames: np.ndarray):
    """(location (F, n, 3), rotation (F, n, 4), scale (F, n, 3)) of every bone's BVH joint frame at
    ``frames`` (root bones in scene space, others relative to the parent bone), bones in armature
    order; and the armature's bone-order names."""
    from animeditor.core.evaluate import evaluate

    first = evaluate(document, float(frames[0]) / document.fps).armatures[armature_id]
    names = first.names
    parent = [first.index.get(document_bone_parent(document, armature_id, nm)) for nm in names]
    roots = np.array([p is None for p in parent])
    n = len(names)
    loc = np.empty((len(frames), n, 3))
    rot = np.empty((len(frames), n, 4))
    scale = np.empty((len(frames), n, 3))
    for f, frame in enumerate(frames):
        pose = evaluate(document, float(frame) / document.fps)
        ap = pose.armatures[armature_id]
        loc[f], rot[f], scale[f] = ap.local_location, ap.local_rotation, ap.local_scale
        if roots.any():
            world = pose.objects[armature_id].world_matrix @ ap.local_matrix[roots]
            l, r, s = decompose_trs(world)
            loc[f, roots], rot[f, roots], scale[f, roots] = l, r, s
    return names, parent, loc, rot, scale


def document_bone_parent(document, armature_id: str, bone: str) -> str | None:
    from animeditor.core.skeleton.armature import armature_of

    return armature_of(document.objects[armature_id]).bone(bone).parent


def export_bvh(document, path: str | Path, *, armature: str | None = None, action: str | None = None) -> BvhExportReport:
    """Write ``armature`` (an id or name; default: the only one) playing ``action`` (a name or id;
    default: what the document plays) as a BVH file at ``path``."""
    from animeditor.core.actions.action import action_by_name
    from animeditor.core.actions.solo import solo_document
    from animeditor.core.skeleton.armature import armature_of
    from animeditor.io.atomic_write import write_atomic

    aid = _pick_armature(document, armature)
    if action is not None:
        act = action_by_name(document, action)
        if act is None:
            names = ", ".join(a.name for a in document.actions.values()) or "none"
            raise BvhExportError(f"--action {action!r}: no such action; the project has {names}")
        document = solo_document(document, act)
    start, end = document.frame_start, document.frame_end
    frames = np.arange(start, end + 1)
    arm = armature_of(document.objects[aid])
    if not arm.bones:
        raise BvhExportError(f"armature {aid!r} has no bones")
    names, parent, loc, rot, scale = bake_armature(document, aid, frames)
    bvh_names, warnings = _bvh_names(names)
    n = len(names)
    size = max(float(np.max(np.linalg.norm(loc, axis=-1))) if loc.size else 0.0, 1e-9)
    bad_scale = [names[i] for i in range(n) if np.any(np.abs(scale[:, i] - 1.0) > 1e-6)]
    if bad_scale:
        warnings.append(f"BVH has no scale channels; the scale of {', '.join(bad_scale)} is left out")
    children: dict[int | None, list[int]] = {}
    for i, p in enumerate(parent):
        children.setdefault(p, []).append(i)
    orders: dict[str, str] = {}
    joint_channels: list[list[str]] = []
    columns: list[np.ndarray] = []
    for i, name in enumerate(names):
        bone = arm.bone(name)
        q = quat.align_hemisphere(rot[:, i])
        order, chosen = channel_order(bone.rotation_mode, q)
        if chosen:
            orders[name] = order
        angles = filter_euler(quat_to_euler(q, order), order).angles
        chans: list[str] = []
        cols: list[np.ndarray] = []
        rest = np.array(bone.rest_location)
        moving = parent[i] is None or np.any(np.abs(loc[:, i] - rest) > 1e-9 * size)
        if moving:
            chans += ["Xposition", "Yposition", "Zposition"]
            cols += [loc[:, i, 0], loc[:, i, 1], loc[:, i, 2]]
        for k, axis in enumerate(order):
            chans.append(f"{axis}rotation")
            cols.append(np.rad2deg(angles[:, k]))
        joint_channels.append(chans)
        columns.append(np.stack(cols, axis=1))
    out = io.StringIO()
    out.write("HIERARCHY\n")

    def joint(i: int, depth: int) -> None:
        pad = "\t" * depth
        bone = arm.bone(names[i])
        out.write(f"{pad}{'ROOT' if parent[i] is None else 'JOINT'} {bvh_names[i]}\n{pad}{{\n")
        offset = (0.0, 0.0, 0.0) if parent[i] is None else bone.rest_location
        out.write(f"{pad}\tOFFSET {_num(offset[0])} {_num(offset[1])} {_num(offset[2])}\n")
        out.write(f"{pad}\tCHANNELS {len(joint_channels[i])} {' '.join(joint_channels[i])}\n")
        kids = children.get(i, [])
        for k in kids:
            joint(k, depth + 1)
        if not kids:
            tail = bone.tail_offset()   # in the bone's own space, as the joint's channels rotate it
            out.write(f"{pad}\tEnd Site\n{pad}\t{{\n{pad}\t\tOFFSET {_num(tail[0])} {_num(tail[1])} {_num(tail[2])}\n"
                      f"{pad}\t}}\n")
        out.write(f"{pad}}}\n")

    for r in children.get(None, []):
        joint(r, 0)
    order_of_file = []

    def collect(i: int) -> None:
        order_of_file.append(i)
        for k in children.get(i, []):
            collect(k)

    for r in children.get(None, []):
        collect(r)
    out.write(f"MOTION\nFrames: {len(frames)}\nFrame Time: {1.0 / document.fps:.10g}\n")
    motion = np.concatenate([columns[i] for i in order_of_file], axis=1)
    np.savetxt(out, motion, fmt="%.9g", delimiter=" ")
    path = Path(path)
    write_atomic(path, out.getvalue().encode("utf-8"))
    return BvhExportReport(path, aid, n, len(frames), document.fps, orders, tuple(warnings))


def _num(v: float) -> str:
    return f"{float(v):.9g}"


__all__ = ["BvhExportError", "BvhExportReport", "TAIT_BRYAN", "best_euler_order", "channel_order", "export_bvh"]
