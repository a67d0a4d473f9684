"""Interpolating orientations: slerp, nlerp and squad, and the naive schemes they are compared with
(per-angle Euler lerp, component-wise matrix lerp, matrix → Euler → matrix), plus the finite-difference
angular velocity used to compare them.

Quaternions are (..., 4) (w, x, y, z); ``t`` is an array broadcast against the leading dimensions of the
orientations, so two single orientations and t of shape (m,) give (m, 4). t = 0 gives the first
orientation, t = 1 the second; other values extrapolate along the same arc.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.euler import euler_from_matrix, matrix_from_euler, quat_from_euler, quat_to_euler
from animeditor.core.rotation.matrix import orthonormality_error

# Arc angles Ω (half the rotation angle between the two orientations) below this use nlerp. The
# tangent form used here stays accurate for any Ω > 0, so this only removes the 0/0 of identical
# keys; nlerp's deviation from slerp is O(Ω³) ≈ 1e-19 there, far below rounding.
SLERP_NLERP_THRESHOLD_RAD = 1e-6

# |q1 − (q0·q1) q0| below this with q0·q1 < 0 means q1 = −q0 exactly enough that the arc's direction
# is rounding noise: any great circle is then a valid long arc and a fixed perpendicular one is used.
_ANTIPODAL_SINE = 1e-12


def _t_array(t) -> np.ndarray:
    return np.asarray(t, dtype=np.float64)


def slerp_frame(q0, q1, shortest: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per-pair quantities of slerp: (q0, tangent, omega, q1), all normalised and broadcast.

    q0, q1 (..., 4) -> q0 (..., 4), tangent (..., 4), omega (...) in [0, π], q1 (..., 4) (negated when
    ``shortest`` and q0·q1 < 0). The arc is q(t) = cos(tΩ) q0 + sin(tΩ) tangent with cos Ω = q0·q1 and
    tangent = (q1 − cos Ω q0) / sin Ω the unit direction of q1 orthogonal to q0, which is the usual
    (sin((1−t)Ω) q0 + sin(tΩ) q1) / sin Ω rearranged. Ω = atan2(sin Ω, cos Ω) is accurate at both ends.
    """
    q0 = quat.normalize(q0)
    q1 = quat.normalize(q1)
    q0, q1 = np.broadcast_arrays(q0, q1)
    cos_omega = np.sum(q0 * q1, axis=-1)
    if shortest:
        flip = np.where(cos_omega < 0.0, -1.0, 1.0)
        q1 = q1 * flip[..., None]
        cos_omega = cos_omega * flip
    perp = q1 - cos_omega[..., None] * q0
    sin_omega = np.sqrt(np.sum(perp * perp, axis=-1))
    omega = np.arctan2(sin_omega, cos_omega)
    tangent = np.zeros(perp.shape)
    np.divide(perp, sin_omega[..., None], out=tangent, where=(sin_omega > 0.0)[..., None])
    antipodal = (sin_omega < _ANTIPODAL_SINE) & (cos_omega < 0.0)
    if np.any(antipodal):
        # q0 (0, 1, 0, 0) = (−x, w, −z, y) is orthogonal to q0: a full turn about the body x axis.
        w, x, y, z = np.moveaxis(q0, -1, 0)
        perpendicular = np.stack([-x, w, -z, y], axis=-1)
        tangent = np.where(antipodal[..., None], perpendicular, tangent)
        omega = np.where(antipodal, np.pi, omega)
    # Re-orthogonalise: for q1 near −q0 the difference above has lost its relative accuracy.
    tangent -= np.sum(tangent * q0, axis=-1)[..., None] * q0
    length = np.sqrt(np.sum(tangent * tangent, axis=-1))
    np.divide(tangent, length[..., None], out=tangent, where=(length > 0.0)[..., None])
    return q0, tangent, omega, np.array(q1, copy=True)


def nlerp(q0, q1, t, shortest: bool = True) -> np.ndarray:
    """Normalised linear interpolation normalize((1−t) q0 + t q1); (..., 4), (..., 4), t (...) -> (..., 4).

    Follows the same great arc as slerp but at a non-constant speed (faster in the middle). With
    ``shortest`` q1 is negated when q0·q1 < 0. Where the blend is zero (q1 = −q0 with shortest=False,
    t = 1/2) the slerp point is returned, since the arc is otherwise undefined there.
    """
    q0 = quat.normalize(q0)
    q1 = quat.normalize(q1)
    if shortest:
        q1 = q1 * np.where(np.sum(q0 * q1, axis=-1) < 0.0, -1.0, 1.0)[..., None]
    t = _t_array(t)[..., None]
    blend = q0 * (1.0 - t) + q1 * t
    length = np.sqrt(np.sum(blend * blend, axis=-1))
    if np.any(length == 0.0):
        fallback = slerp(q0, q1, t[..., 0], shortest=False)
        blend = np.where((length == 0.0)[..., None], fallback, blend)
        length = np.where(length == 0.0, 1.0, length)
    return blend / length[..., None]


def slerp(q0, q1, t, shortest: bool = True) -> np.ndarray:
    """Spherical linear interpolation at constant angular speed; (..., 4), (..., 4), t (...) -> (..., 4).

    cos Ω = q0·q1; with ``shortest`` (default) q1 is negated when the dot is negative, so the path is
    the shorter of the two arcs between the rotations; with shortest=False it follows the arc as
    keyed (up to a 360° turn). Pairs with Ω < SLERP_NLERP_THRESHOLD_RAD use nlerp.
    """
    q0, tangent, omega, q1 = slerp_frame(q0, q1, shortest)
    t = _t_array(t)
    angle = t * omega
    out = np.cos(angle)[..., None] * q0 + np.sin(angle)[..., None] * tangent
    tiny = omega < SLERP_NLERP_THRESHOLD_RAD
    if np.any(tiny):
        out = np.where(tiny[..., None], nlerp(q0, q1, t, shortest=False), out)
    return out


def squad(q0, q1, s0, s1, t) -> np.ndarray:
    """Shoemake's spherical quadrangle interpolation from q0 to q1 with control points s0, s1.

    squad = slerp(slerp(q0, q1, t), slerp(s0, s1, t), 2t(1 − t)); all (..., 4), t (...) -> (..., 4).
    It passes through q0 at t = 0 and q1 at t = 1. The inner slerps do not flip signs: align the keys
    (quaternion.align_hemisphere) before computing control points if the shorter arcs are wanted.
    """
    t = _t_array(t)
    return slerp(slerp(q0, q1, t, shortest=False), slerp(s0, s1, t, shortest=False),
                 2.0 * t * (1.0 - t), shortest=False)


def _control_point(q, q_prev, q_next, dt_prev, dt_next) -> np.ndarray:
    inv = quat.conjugate(q)
    to_next = quat.log(quat.multiply(inv, q_next))[..., 1:]
    to_prev = quat.log(quat.multiply(inv, q_prev))[..., 1:]
    tangent = np.zeros(q.shape)
    tangent[..., 1:] = -(to_next * dt_prev[..., None] + to_prev * dt_next[..., None]) / (
        2.0 * (dt_prev + dt_next))[..., None]
    return quat.multiply(q, quat.exp(tangent))


def squad_control_points(qs, times_s=None) -> np.ndarray:
    """Shoemake's intermediate quaternions for squad through the keys ``qs`` (n, 4) -> (n, 4).

    Interior keys: s_i = q_i exp(−(log(q_i⁻¹ q_{i+1}) + log(q_i⁻¹ q_{i−1})) / 4), which makes the
    angular velocity continuous at q_i when the keys are evenly spaced in time. Given ``times_s`` (n,)
    the two logs are weighted by the neighbouring segment durations, −(Δ_{i−1} L_next + Δ_i L_prev) /
    (2 (Δ_{i−1} + Δ_i)), which keeps it continuous in time for uneven spacing too (and reduces to the
    formula above for even spacing). The end keys have no neighbour: s_0 = q_0, s_{n−1} = q_{n−1}.
    Keys are normalised; their signs are used as given.
    """
    qs = quat.normalize(qs)
    if qs.ndim != 2:
        raise ValueError(f"qs must have shape (n, 4); got shape {qs.shape}")
    n = qs.shape[0]
    if times_s is None:
        dt = np.ones(max(n - 1, 0))
    else:
        times = np.asarray(times_s, dtype=np.float64)
        if times.shape != (n,):
            raise ValueError(f"times_s must have shape ({n},) to match qs; got shape {times.shape}")
        dt = np.diff(times)
        if np.any(~(dt > 0.0)):
            raise ValueError("times_s must be strictly increasing")
    out = qs.copy()
    if n >= 3:
        out[1:-1] = _control_point(qs[1:-1], qs[:-2], qs[2:], dt[:-1], dt[1:])
    return out


def squad_between(q0, q1, t, q_before=None, q_after=None) -> np.ndarray:
    """Squad from q0 to q1 in the two-orientation form of the other schemes; t (m,) -> (m, 4).

    The control points come from the neighbouring keys ``q_before`` (of q0) and ``q_after`` (of q1)
    with even spacing; a missing neighbour makes that control point its key, so with neither this
    is exactly slerp along the keyed arc. All quaternions (4,).
    """
    keys = [k for k in (q_before, q0, q1, q_after) if k is not None]
    controls = squad_control_points(np.stack([quat.as_quaternions(k) for k in keys]))
    first = 1 if q_before is not None else 0
    return squad(quat.normalize(q0), quat.normalize(q1), controls[first], controls[first + 1], t)


def euler_lerp(q0, q1, t, order: str) -> np.ndarray:
    """Lerp each Euler angle of the two keys' ``order`` representation; returns quaternions (..., 4).

    The angles are those of ``euler.quat_to_euler`` (wrapped to [−π, π), no unwrapping), which is how a
    naive Euler rotation track behaves: near gimbal lock or across the ±π wrap the path swings wide.
    """
    e0 = quat_to_euler(q0, order)
    e1 = quat_to_euler(q1, order)
    t = _t_array(t)[..., None]
    return quat_from_euler(e0 + (e1 - e0) * t, order)


def matrix_lerp(r0, r1, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Component-wise (1−t) R0 + t R1 of rotation matrices, and how far it is from a rotation.

    r0, r1 (..., 3, 3), t (...) -> (R_t (..., 3, 3), orthonormality_error (...) = ‖R_tᵀR_t − I‖_F,
    det (...)). R_t is not orthonormal in general: halfway between opposite 180° turns it is singular.
    """
    r0 = np.asarray(r0, dtype=np.float64)
    r1 = np.asarray(r1, dtype=np.float64)
    t = _t_array(t)[..., None, None]
    r_t = r0 * (1.0 - t) + r1 * t
    return r_t, orthonormality_error(r_t), np.linalg.det(r_t)


def matrix_decompose_lerp(r0, r1, t, order: str) -> np.ndarray:
    """Decompose both matrices to ``order`` Euler angles, lerp the angles, recompose; -> (..., 3, 3)."""
    e0, _ = euler_from_matrix(r0, order)
    e1, _ = euler_from_matrix(r1, order)
    t = _t_array(t)[..., None]
    return matrix_from_euler(e0 + (e1 - e0) * t, order)


def angular_velocity(quats, times_s) -> np.ndarray:
    """Finite-difference world-frame angular velocity of a sampled rotation path.

    quats (..., m, 4), times_s (m,) increasing -> (..., m − 1, 3) rad/s, one per interval: the rotation
    vector of q_{k+1} q_k⁻¹ (shorter way, sign-agnostic) divided by the interval's duration.
    """
    qs = quat.as_quaternions(quats, "quats")
    times = np.asarray(times_s, dtype=np.float64)
    if qs.ndim < 2 or times.shape != qs.shape[-2:-1]:
        raise ValueError(f"times_s must have shape ({qs.shape[-2] if qs.ndim >= 2 else '?'},) to match "
                         f"quats of shape (..., m, 4); got quats {qs.shape} and times_s {times.shape}")
    relative = quat.canonical(quat.multiply(qs[..., 1:, :], quat.conjugate(qs[..., :-1, :])))
    axis, angle = quat.to_axis_angle(relative)
    return axis * (angle / np.diff(times))[..., None]


def angular_speed(quats, times_s) -> np.ndarray:
    """Magnitude of :func:`angular_velocity`: (..., m, 4), (m,) -> (..., m − 1) rad/s."""
    omega = angular_velocity(quats, times_s)
    return np.sqrt(np.sum(omega * omega, axis=-1))
