"""Gimbal lock of Euler sequences: how close a rotation is to it, which axes coincide, and the three
rotation axes in world space for drawing a gimbal rig.

An Euler sequence is a gimbal of three nested rings. It locks when the middle angle puts the inner
ring's axis on the outer ring's axis: for Tait-Bryan sequences ("XYZ") at a middle angle of ±π/2,
for proper Euler sequences ("ZXZ") at 0 or π. Then the first and third rotations turn about the same
world axis and one degree of freedom is lost.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.euler import DEFAULT_LOCK_TOL_RAD, EulerOrder, parse_euler_order
from animeditor.core.rotation.matrix import axis_rotation_matrix


def _middle_from_lock(angles_or_q, spec: EulerOrder) -> np.ndarray:
    """Return (..., 2): (sin, cos) of the angular distance of the middle angle from its lock value."""
    x = np.asarray(angles_or_q, dtype=np.float64)
    if x.ndim == 0 or x.shape[-1] not in (3, 4):
        raise ValueError(f"expected Euler angles (..., 3) or quaternions (..., 4); got shape {x.shape}")
    if x.shape[-1] == 3:
        b = x[..., 1]
        # Distance δ from the lock: proper Euler middle b = δ (or π − δ); Tait-Bryan b = π/2 − δ (or …).
        if spec.proper:
            return np.stack([np.abs(np.sin(b)), np.abs(np.cos(b))], axis=-1)
        return np.stack([np.abs(np.cos(b)), np.abs(np.sin(b))], axis=-1)
    # Quaternion: in the proper-Euler frame of quat_to_euler (Bernardes & Viollet), the middle angle
    # is θ = 2 atan2(|(c, d)|, |(a, b)|); its distance from 0 or π is δ with |sin δ| = sin θ and
    # |cos δ| = |cos θ|, computed from the half-angle terms without any inverse trig.
    extrinsic = not spec.intrinsic
    i, j, k = spec.axes if extrinsic else spec.axes[::-1]
    q = quat.as_quaternions(x)
    if i == k:
        k = 3 - i - j
        ab2 = q[..., 0] ** 2 + q[..., 1 + i] ** 2
        cd2 = q[..., 1 + j] ** 2 + q[..., 1 + k] ** 2
    else:
        sign = float((i - j) * (j - k) * (k - i) // 2)
        qw, qi, qj, qk = q[..., 0], q[..., 1 + i], q[..., 1 + j], q[..., 1 + k] * sign
        ab2 = (qw - qj) ** 2 + (qi + qk) ** 2
        cd2 = (qj + qw) ** 2 + (qk - qi) ** 2
    total = ab2 + cd2
    return np.stack([2.0 * np.sqrt(ab2 * cd2) / total, np.abs(ab2 - cd2) / total], axis=-1)


def lock_closeness(angles_or_q, order: str) -> np.ndarray:
    """How close the sequence is to gimbal lock, 1.0 locked, 0.0 as far as possible; (...) in [0, 1].

    ``angles_or_q`` is Euler angles (..., 3) in ``order`` or quaternions (..., 4). The value is
    |sin(middle)| for Tait-Bryan sequences (lock at ±π/2) and |cos(middle)| for proper Euler ones
    (lock at 0, π): the cosine of the middle angle's distance from the lock. It is 0 when the middle
    ring is perpendicular to the lock position (Tait-Bryan middle 0, proper Euler middle π/2).
    """
    return _middle_from_lock(angles_or_q, parse_euler_order(order))[..., 1]


def lock_distance_rad(angles_or_q, order: str) -> np.ndarray:
    """Angular distance (...) in [0, π/2] radians of the middle angle from its nearest lock value."""
    sc = _middle_from_lock(angles_or_q, parse_euler_order(order))
    return np.arctan2(sc[..., 0], sc[..., 1])


def is_locked(angles_or_q, order: str, tol_rad: float = DEFAULT_LOCK_TOL_RAD) -> np.ndarray:
    """True (...) where the middle angle is within ``tol_rad`` radians of gimbal lock.

    With the default tolerance this agrees with the ``locked`` flag of ``euler.euler_from_matrix``.
    """
    return lock_distance_rad(angles_or_q, order) <= tol_rad


def coinciding_axes(angles, order: str, tol_rad: float = DEFAULT_LOCK_TOL_RAD) -> tuple[str, str] | None:
    """Names of the two rotation axes that coincide at the lock, or None if ``angles`` is not locked.

    ``angles`` is one Euler triple (3,). At the lock the first and third rotations turn about the
    same world axis, so the names are the first and third letters of ``order`` in its case:
    ("X", "Z") for "XYZ" at a middle angle of ±π/2, ("z", "z") for "zxz" at 0 or π.
    """
    a = np.asarray(angles, dtype=np.float64)
    if a.shape != (3,):
        raise ValueError(f"coinciding_axes takes one Euler triple of shape (3,); got shape {a.shape}")
    spec = parse_euler_order(order)
    if not bool(is_locked(a, order, tol_rad)):
        return None
    return spec.axis_name(0), spec.axis_name(2)


def gimbal_nesting(order: str) -> tuple[int, int, int]:
    """Angle indices from the outermost ring to the innermost.

    Intrinsic "ABC" (R = R_A R_B R_C): the first angle's ring is outermost, (0, 1, 2). Extrinsic
    "abc" (R = R_c R_b R_a): the last angle turns about a fixed world axis and is outermost, (2, 1, 0).
    """
    return (0, 1, 2) if parse_euler_order(order).intrinsic else (2, 1, 0)


def rotation_axes_world(angles, order: str) -> np.ndarray:
    """World-space unit axes about which each angle rotates; angles (..., 3) -> (..., 3, 3).

    Row k is the axis of angle k (order-string order) at the given angles: changing angle k by dθ
    rotates the object by dθ about that world axis. The outermost ring's axis (row 0 intrinsic, row
    2 extrinsic, see :func:`gimbal_nesting`) is a fixed coordinate axis; each inner ring's axis is
    turned by the rings outside it. At the lock rows 0 and 2 are parallel.
    """
    spec = parse_euler_order(order)
    a = np.asarray(angles, dtype=np.float64)
    if a.ndim == 0 or a.shape[-1] != 3:
        raise ValueError(f"Euler angles must have shape (..., 3) in radians; got shape {a.shape}")
    out = np.empty(a.shape[:-1] + (3, 3))
    outside = np.broadcast_to(np.eye(3), a.shape[:-1] + (3, 3))
    for k in gimbal_nesting(order):
        out[..., k, :] = outside[..., :, spec.axes[k]]
        outside = outside @ axis_rotation_matrix(spec.axes[k], a[..., k])
    return out
