"""Posed armatures: every bone's local and world matrix at a time, vectorised over the bones.

A bone's local transform is its rest composed with its pose (the animated ``location``, rotation in
the bone's ``rotation_mode`` and ``scale``), component by component::

    local_location = rest_location + rest_rotation · (rest_scale ∘ pose_location)
    local_rotation = rest_rotation · pose_rotation
    local_scale    = rest_scale ∘ pose_scale

which equals ``rest_matrix @ pose_matrix`` whenever the rest scale is uniform (every Blender rest)
and is always a translation/rotation/scale, so it is exactly what a glTF joint node holds (the glTF
import inverts it exactly). World matrices follow the parent chain, one batched matmul per depth:
``world = armature_object_world @ parent_armature_space @ local``. IK modifiers (``core.skeleton.ik``)
then turn their chains towards their targets, blended with the FK rotation by ``ik_influence``.

:class:`ArmatureLayout` (built once per document revision by ``core.evaluate``) holds the index
arrays; :func:`pose_armature` runs per frame, :func:`pose_armature_range` for many times at once
(one stack of (times, bones) arrays; an armature with IK is posed time by time, IK being a per-frame
solve).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.euler import quat_from_euler
from animeditor.core.rotation.matrix import compose_trs, orthonormalize
from animeditor.core.skeleton.armature import Armature


@dataclass(frozen=True, slots=True, eq=False)
class ArmaturePose:
    """One armature's bones at a time, in the armature's bone order (``names``).

    ``local_location`` (n, 3), ``local_rotation`` (n, 4) (w, x, y, z), ``local_scale`` (n, 3): each
    bone's rest ∘ pose relative to its parent bone (or the armature object), what a glTF joint node's
    TRS is; ``local_matrix`` (n, 4, 4) composes them; ``world_matrix`` (n, 4, 4) is scene space;
    ``rest_world_matrix`` (n, 4, 4) the rest pose in scene space (the armature object posed, the
    bones at rest). ``pose_rotation`` (n, 4) is the pose part of the rotation (after IK).
    """

    armature_id: str
    names: tuple[str, ...]
    index: Mapping[str, int]
    local_location: np.ndarray
    local_rotation: np.ndarray
    local_scale: np.ndarray
    local_matrix: np.ndarray
    world_matrix: np.ndarray
    rest_world_matrix: np.ndarray
    pose_rotation: np.ndarray
    lengths: np.ndarray
    tail_offsets: np.ndarray | None = None   # (n, 3) each bone's tail in its own space (Bone.tail_offset)

    def heads(self, rest: bool = False) -> np.ndarray:
        """(n, 3) scene-space head of every bone."""
        m = self.rest_world_matrix if rest else self.world_matrix
        return m[:, :3, 3].copy()

    def tails(self, rest: bool = False) -> np.ndarray:
        """(n, 3) scene-space tail of every bone (its ``tail``, else ``length`` along its local +Y)."""
        m = self.rest_world_matrix if rest else self.world_matrix
        if self.tail_offsets is None:
            return m[:, :3, 3] + m[:, :3, 1] * self.lengths[:, None]
        return m[:, :3, 3] + np.einsum("nij,nj->ni", m[:, :3, :3], self.tail_offsets)


class ArmatureLayout:
    """Where an armature's bone properties live in the evaluator's flat value array.

    ``slots[name][prop]`` is a slice of the flat array (as for objects); parents come before
    children in the arrays (the armature's ``order``)."""

    def __init__(self, armature_id: str, armature: Armature, slots: Mapping[str, Mapping[str, slice]]) -> None:
        self.armature_id = armature_id
        self.armature = armature
        bones = [armature.bones[i] for i in armature.order]
        self.names = tuple(b.name for b in bones)
        self.index = {name: i for i, name in enumerate(self.names)}
        n = len(bones)

        def gather(prop: str, width: int) -> np.ndarray:
            if not n:
                return np.zeros((0, width), np.intp)
            return np.array([np.arange(slots[b.name][prop].start, slots[b.name][prop].stop) for b in bones],
                            dtype=np.intp).reshape(n, width)

        self.loc_idx = gather("location", 3)
        self.scale_idx = gather("scale", 3)
        self.quat_idx = gather("rotation_quaternion", 4)
        self.influence_idx = gather("ik_influence", 1)[:, 0]
        euler_idx = gather("rotation_euler", 3)
        modes: dict[str, list[int]] = {}
        for i, b in enumerate(bones):
            modes.setdefault(b.rotation_mode, []).append(i)
        self.rotation_groups = [(mode, np.array(rows, np.intp), euler_idx[rows]) for mode, rows in modes.items()]
        self.rest_loc = np.array([b.rest_location for b in bones], np.float64).reshape(n, 3)
        self.rest_rot = np.array([b.rest_rotation for b in bones], np.float64).reshape(n, 4)
        self.rest_scale = np.array([b.rest_scale for b in bones], np.float64).reshape(n, 3)
        self.rest_unrotated = bool(np.all(self.rest_rot == (1.0, 0.0, 0.0, 0.0)))
        self.lengths = np.array([b.length for b in bones], np.float64).reshape(n)
        self.tail_offsets = (None if all(b.tail is None for b in bones)
                             else np.array([b.tail_offset() for b in bones], np.float64).reshape(n, 3))
        self.parent = np.array([self.index[b.parent] if b.parent is not None else -1 for b in bones], np.intp)
        depth = np.zeros(n, np.intp)
        for i in range(n):
            if self.parent[i] >= 0:
                depth[i] = depth[self.parent[i]] + 1
        self.levels = [(np.flatnonzero(depth == d), self.parent[depth == d])
                       for d in range(1, int(depth.max(initial=0)) + 1)]
        self.iks = [(self.index[b.name], b.ik, np.array([self.index[c] for c in armature.chain(b.name, b.ik.chain_length)],
                                                        np.intp))
                    for b in bones if b.ik is not None]
        rest_local = compose_trs(self.rest_loc, self.rest_rot, self.rest_scale) if n else np.zeros((0, 4, 4))
        self.rest_armature_space = self._chain(rest_local)

    def _chain(self, local: np.ndarray, in_place: bool = False) -> np.ndarray:
        """Armature-space matrices from the bones' local ones (..., n, 4, 4); ``in_place``
        overwrites ``local`` with them."""
        out = local if in_place else local.copy()
        for rows, parents in self.levels:
            if rows.shape[0] <= _FEW:   # a chain's level: views, no gathers (the same products)
                for r, p in zip(rows.tolist(), parents.tolist()):
                    np.matmul(out[..., p, :, :], local[..., r, :, :], out=out[..., r, :, :])
            else:
                out[..., rows, :, :] = out[..., parents, :, :] @ local[..., rows, :, :]
        return out

    def _local(self, pose_loc, pose_rot, pose_scale):
        if self.rest_unrotated:   # no bone has a rest rotation (a BVH skeleton): nothing to rotate by
            loc = self.rest_loc + self.rest_scale * pose_loc
            rot = pose_rot.copy()
        else:
            loc = self.rest_loc + quat.rotate_vectors(self.rest_rot, self.rest_scale * pose_loc)
            rot = quat.multiply(self.rest_rot, pose_rot)
        scale = self.rest_scale * pose_scale
        return loc, rot, scale, compose_trs(loc, rot, scale) if loc.ndim == 2 else compose_each_time(loc, rot, scale)


_FEW = 4   # bones on one level of the hierarchy composed one by one
_IDENTITY = np.eye(4)


def in_world(armature_world: np.ndarray, space: np.ndarray) -> np.ndarray:
    """``armature_world @ space`` for armature-space matrices ``space`` (..., n, 4, 4) and the
    armature's world matrix (..., 4, 4); an armature at the origin (identity everywhere) skips the
    product and returns ``space`` itself."""
    if np.array_equal(armature_world, np.broadcast_to(_IDENTITY, armature_world.shape)):
        return space
    return armature_world[..., None, :, :] @ space


def compose_each_time(loc: np.ndarray, rot: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """``compose_trs`` of (k, n, ...) stacks: at every time the bits of ``compose_trs`` of that
    time's n rows alone (its arithmetic is element-wise, whatever the number of rows)."""
    k, n = loc.shape[0], loc.shape[1]
    if not (k and n):
        return np.zeros((k, n, 4, 4))
    return compose_trs(loc, rot, scale)


def _rotation_of(matrix: np.ndarray) -> np.ndarray:
    """The rotation part of (..., 4, 4) matrices as quaternions (polar decomposition)."""
    return quat.from_matrix(orthonormalize(matrix[..., :3, :3]))


def _pose_rotations(layout: ArmatureLayout, flat: np.ndarray) -> np.ndarray:
    """The bones' pose rotations from flat values (..., F) -> (..., n, 4)."""
    pose_rot = np.empty(flat.shape[:-1] + (len(layout.names), 4))
    for mode, rows, euler_idx in layout.rotation_groups:
        if mode == "quaternion":
            pose_rot[..., rows, :] = quat.normalize_or_identity(flat[..., layout.quat_idx[rows]])
        else:
            pose_rot[..., rows, :] = quat_from_euler(flat[..., euler_idx], mode)
    return pose_rot


def pose_armature(layout: ArmatureLayout, flat: np.ndarray, armature_world: np.ndarray,
                  object_world: Callable[[str], np.ndarray | None]) -> ArmaturePose:
    """The armature's pose from the evaluated flat values; ``object_world(id)`` gives an object's
    world matrix (IK and pole targets), or None when there is no such object."""
    n = len(layout.names)
    pose_rot = _pose_rotations(layout, flat)
    pose_loc = flat[layout.loc_idx]
    pose_scale = flat[layout.scale_idx]
    loc, rot, scale, local = layout._local(pose_loc, pose_rot, pose_scale) if n else (
        np.zeros((0, 3)), np.zeros((0, 4)), np.zeros((0, 3)), np.zeros((0, 4, 4)))
    space = layout._chain(local)
    if layout.iks:
        from animeditor.core.skeleton.ik_pose import apply_ik

        pose_rot = apply_ik(layout, flat, armature_world, object_world, pose_loc, pose_rot, pose_scale, space)
        loc, rot, scale, local = layout._local(pose_loc, pose_rot, pose_scale)
        space = layout._chain(local)
    world = in_world(armature_world, space)
    rest_world = in_world(armature_world, layout.rest_armature_space)
    for a in (loc, rot, scale, local, world, rest_world, pose_rot):
        a.setflags(write=False)
    return ArmaturePose(layout.armature_id, layout.names, layout.index, loc, rot, scale, local, world,
                        rest_world, pose_rot, layout.lengths, layout.tail_offsets)


@dataclass(frozen=True, slots=True, eq=False)
class ArmatureRange:
    """One armature's bones at k times (``names`` order): ``local_location`` (k, n, 3),
    ``local_rotation`` (k, n, 4), ``local_scale`` (k, n, 3) and ``world_matrix`` (k, n, 4, 4), each
    time's rows what :func:`pose_armature` gives at that time."""

    armature_id: str
    names: tuple[str, ...]
    local_location: np.ndarray
    local_rotation: np.ndarray
    local_scale: np.ndarray
    world_matrix: np.ndarray


def pose_armature_range(layout: ArmatureLayout, flat: np.ndarray, armature_world: np.ndarray,
                        object_world: Callable[[int], Callable[[str], np.ndarray | None]]) -> ArmatureRange:
    """The armature at k times from the evaluated flat values (k, F) and the armature object's
    world matrices (k, 4, 4); ``object_world(j)`` is the ``object_world`` of :func:`pose_armature`
    at time j (IK targets). Without IK every step runs on the whole (k, bones) stack."""
    k, n = flat.shape[0], len(layout.names)
    if layout.iks or not n:
        poses = [pose_armature(layout, flat[j], armature_world[j], object_world(j)) for j in range(k)]

        def stack(name: str, shape: tuple[int, ...]) -> np.ndarray:
            return np.stack([getattr(p, name) for p in poses]) if poses else np.zeros((0, n) + shape)

        loc, rot, scale = stack("local_location", (3,)), stack("local_rotation", (4,)), stack("local_scale", (3,))
        world = stack("world_matrix", (4, 4))
    else:
        pose_rot = _pose_rotations(layout, flat)
        loc, rot, scale, local = layout._local(flat[:, layout.loc_idx], pose_rot, flat[:, layout.scale_idx])
        world = in_world(armature_world, layout._chain(local, in_place=True))
    for a in (loc, rot, scale, world):
        a.setflags(write=False)
    return ArmatureRange(layout.armature_id, layout.names, loc, rot, scale, world)


__all__ = ["ArmatureLayout", "ArmaturePose", "ArmatureRange", "compose_each_time", "pose_armature", "pose_armature_range", "_rotation_of"]
