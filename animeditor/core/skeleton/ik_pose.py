"""IK modifiers applied to a posed armature (called by ``core.skeleton.pose``).

For each bone with an IK modifier, in parent order: the chain's joints (the heads of the chain's
bones and the IK bone's tail, scene space) go to the solver (``core.skeleton.ik``: analytic
two-bone, or FABRIK); each chain bone then turns by the minimal rotation taking its FK segment to
its solved one (``ik.swing_rotations``), which fixes its new world rotation; that becomes a pose
rotation relative to its (already turned) parent and rest; finally the pose rotation is blended with
the FK one, ``slerp(FK, IK, ik_influence)``. Locations and scales are not touched, so bone lengths
hold. A missing target (object deleted) leaves the chain in FK.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.interpolation import slerp
from animeditor.core.skeleton import ik as solvers


def _world_rotation(matrix: np.ndarray) -> np.ndarray:
    from animeditor.core.rotation.matrix import orthonormalize

    return quat.from_matrix(orthonormalize(matrix[:3, :3]))


def apply_ik(layout, flat, armature_world, object_world, pose_loc, pose_rot, pose_scale, space) -> np.ndarray:
    """The pose rotations (n, 4) after every IK modifier; ``space`` (n, 4, 4) is the FK pose in
    armature space."""
    pose_rot = pose_rot.copy()
    for bone_i, settings, chain in layout.iks:
        target = object_world(settings.target)
        influence = float(np.clip(flat[layout.influence_idx[bone_i]], 0.0, 1.0))
        if target is None or influence <= 0.0:
            continue
        # the FK pose with the IK modifiers already applied
        _, _, _, local = layout._local(pose_loc, pose_rot, pose_scale)
        space = layout._chain(local)
        world = armature_world @ space
        heads = world[chain, :3, 3]
        tip = world[bone_i, :3, 3] + world[bone_i, :3, 1] * layout.lengths[bone_i]
        points = np.vstack([heads, tip[None]])
        goal = target[:3, 3]
        pole = object_world(settings.pole_target) if settings.pole_target else None
        pole_point = None if pole is None else pole[:3, 3]
        bend = None
        if settings.bend_direction is not None:
            bend = armature_world[:3, :3] @ np.asarray(settings.bend_direction, np.float64)
        if settings.solver == "two_bone" and len(chain) == 2:
            mid, end = solvers.two_bone_ik(points[0], points[1], points[2], goal, pole=pole_point,
                                           pole_angle=settings.pole_angle, bend_direction=bend)
            new_points = np.vstack([points[0], mid, end])
        else:
            limits = None
            if settings.max_angles:
                limits = np.array([settings.max_angles.get(layout.names[c], np.pi) for c in chain], np.float64)
            new_points = solvers.fabrik(points, goal, iterations=settings.iterations, tolerance=settings.tolerance,
                                        pole=pole_point, max_angles=limits)
        swings = solvers.swing_rotations(points, new_points)
        new_world_rot = quat.multiply(swings, np.array([_world_rotation(world[c]) for c in chain]))
        for k, c in enumerate(chain):
            p = layout.parent[c]
            if k == 0:
                parent_rot = _world_rotation(armature_world @ space[p]) if p >= 0 else _world_rotation(armature_world)
            else:
                parent_rot = new_world_rot[k - 1]
                if p != chain[k - 1]:  # a chain through an unlisted bone cannot happen: chains follow parents
                    parent_rot = _world_rotation(armature_world @ space[p])
            local_rot = quat.multiply(quat.conjugate(parent_rot), new_world_rot[k])
            ik_rot = quat.normalize(quat.multiply(quat.conjugate(layout.rest_rot[c]), local_rot))
            if influence >= 1.0:
                pose_rot[c] = ik_rot
            else:
                pose_rot[c] = slerp(pose_rot[c], ik_rot, influence)
    return pose_rot
