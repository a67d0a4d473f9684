"""The twisted-arm comparison the lab shows: linear blend vs dual quaternion skinning under a twist.

A capped cylinder along +Y from y = 0 to ``length`` (radius ``radius``, many rings) is bound to two
bones along +Y, upper 0..length/2 and lower length/2..length, with ``automatic_weights``. Twisting the
lower bone about its own axis collapses the ring at the joint under linear blending (the "candy
wrapper": at 180° the two influences average every radial offset to zero) while dual quaternions keep
its radius (they blend to a 90° twist there).
"""

from __future__ import annotations

import numpy as np

from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.primitives import cylinder
from animeditor.core.rotation import matrix as rmatrix
from animeditor.core.rotation import quaternion as quat
from animeditor.core.skeleton.auto_weights import automatic_weights
from animeditor.core.skeleton.skinning import METHODS, skin_vertices


def arm_rest(*, radius: float = 0.25, length: float = 2.0, sides: int = 32, rings: int = 32) -> Mesh:
    """The rest cylinder: along +Y from y = 0 to ``length``; ``rings`` even puts a ring on the joint."""
    mesh = cylinder(radius, length, sides, rings)
    return mesh.transformed(rmatrix.translation_matrix((0.0, length / 2.0, 0.0)))


def arm_bones(length: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """(heads (2, 3), tails (2, 3)) of the upper and lower bones."""
    half = length / 2.0
    return np.array([[0.0, 0.0, 0.0], [0.0, half, 0.0]]), np.array([[0.0, half, 0.0], [0.0, length, 0.0]])


def arm_joint_matrices(angle_rad: float, length: float = 2.0) -> np.ndarray:
    """(2, 4, 4) skinning matrices: the upper bone at rest, the lower one twisted by angle_rad about +Y at its head."""
    head = np.array([0.0, length / 2.0, 0.0])
    twist = rmatrix.matrix4_from_matrix3(quat.to_matrix(quat.from_axis_angle((0.0, 1.0, 0.0), float(angle_rad))))
    lower = rmatrix.translation_matrix(head) @ twist @ rmatrix.translation_matrix(-head)
    return np.stack([np.eye(4), lower])


def twisted_arm_mesh(method: str, angle_rad: float, *, radius: float = 0.25, length: float = 2.0,
                     sides: int = 32, rings: int = 32, falloff: float = 2.0) -> Mesh:
    """The arm skinned with ``method`` ("linear" or "dual_quaternion"), the lower bone twisted by angle_rad."""
    if method not in METHODS:
        raise ValueError(f"unknown skinning method {method!r}; expected one of {', '.join(METHODS)}")
    rest = arm_rest(radius=radius, length=length, sides=sides, rings=rings)
    heads, tails = arm_bones(length)
    joints, weights = automatic_weights(rest.positions, heads, tails, falloff=falloff, max_influences=4)
    positions, normals = skin_vertices(rest.positions, arm_joint_matrices(angle_rad, length), joints, weights,
                                       method=method, normals=rest.normals)
    return Mesh(positions, normals, rest.uvs, rest.faces, f"twisted_arm_{method}")


def twisted_arm(method: str, angle_rad: float, *, radius: float = 0.25, length: float = 2.0,
                sides: int = 32, rings: int = 32, falloff: float = 2.0) -> np.ndarray:
    """Skinned positions (n, 3) of the twisted arm (see ``twisted_arm_mesh``)."""
    return twisted_arm_mesh(method, angle_rad, radius=radius, length=length, sides=sides, rings=rings,
                            falloff=falloff).positions


def cross_section_radius(positions, y: float) -> float:
    """Mean distance from the Y axis of the vertices in the ring nearest height ``y``.

    The ring is every vertex whose height is within 1e-9 (relative) of the vertex height nearest ``y``
    (a twist about Y keeps every height). Meant for heights inside the arm: at either end the cap's
    centre and rim share the end ring's height and are counted too.
    """
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0:
        raise ValueError(f"positions must have shape (n, 3), n >= 1; got {p.shape}")
    gap = np.abs(p[:, 1] - float(y))
    ring = gap <= gap.min() + 1e-9 * max(1.0, float(np.abs(p).max()))
    return float(np.hypot(p[ring, 0], p[ring, 2]).mean())


def twist_comparison(angle_rad: float, *, radius: float = 0.25, length: float = 2.0, sides: int = 32,
                     rings: int = 32) -> dict[str, float]:
    """Joint-ring radius {"rest", "linear", "dual_quaternion"} of the arm twisted by angle_rad."""
    joint_y = length / 2.0
    rest = arm_rest(radius=radius, length=length, sides=sides, rings=rings).positions
    out = {"rest": cross_section_radius(rest, joint_y)}
    for method in METHODS:
        positions = twisted_arm(method, angle_rad, radius=radius, length=length, sides=sides, rings=rings)
        out[method] = cross_section_radius(positions, joint_y)
    return out
