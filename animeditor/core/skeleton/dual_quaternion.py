"""Unit dual quaternions for rigid transforms, vectorised over ``(..., 8)`` float64 arrays.

A dual quaternion is ``q = r + ε d`` stored as ``[r_w, r_x, r_y, r_z, d_w, d_x, d_y, d_z]``: the real
part r is the unit rotation quaternion (w, x, y, z) and the dual part is ``d = ½ (0, t) r`` for the
translation t, so the rigid transform ``v -> R v + t`` (rotate first, then translate, as the 4×4
matrix ``[R | t]`` acting on column vectors) is ``q``. q and −q are the same transform. Products
compose like matrices: ``multiply(a, b)`` applies b first, then a.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.rotation import quaternion as quat


def as_dual_quaternions(dq, name: str = "dq") -> np.ndarray:
    """Return ``dq`` as a float64 array of shape (..., 8), raising ValueError for any other shape."""
    dq = np.asarray(dq, dtype=np.float64)
    if dq.ndim == 0 or dq.shape[-1] != 8:
        raise ValueError(f"{name} must have shape (..., 8) holding (real w, x, y, z, dual w, x, y, z); got {dq.shape}")
    return dq


def identity(shape: tuple[int, ...] = ()) -> np.ndarray:
    """Identity dual quaternions (1, 0, 0, 0, 0, 0, 0, 0) of shape (*shape, 8)."""
    out = np.zeros(tuple(shape) + (8,))
    out[..., 0] = 1.0
    return out


def from_rotation_translation(rotation, translation) -> np.ndarray:
    """Dual quaternions of ``v -> R(rotation) v + translation``; (..., 4) unit quaternions, (..., 3) -> (..., 8)."""
    r = quat.normalize(quat.as_quaternions(rotation, "rotation"))
    t = np.asarray(translation, dtype=np.float64)
    if t.ndim == 0 or t.shape[-1] != 3:
        raise ValueError(f"translation must have shape (..., 3); got {t.shape}")
    lead = np.broadcast_shapes(r.shape[:-1], t.shape[:-1])
    pure = np.zeros(lead + (4,))
    pure[..., 1:] = t
    r = np.broadcast_to(r, lead + (4,))
    return np.concatenate([r, 0.5 * quat.multiply(pure, r)], axis=-1)


def from_matrices(matrices) -> np.ndarray:
    """Dual quaternions of rigid 4×4 matrices ``[R | t]``; (..., 4, 4) -> (..., 8).

    The 3×3 block must be a rotation (no scale, shear or mirroring: split those off first, as
    ``skinning.split_rigid`` does); the bottom row is ignored. The real part's sign is that of
    ``quaternion.from_matrix`` (largest component positive).
    """
    m = np.asarray(matrices, dtype=np.float64)
    if m.ndim < 2 or m.shape[-2:] != (4, 4):
        raise ValueError(f"matrices must have shape (..., 4, 4); got {m.shape}")
    return from_rotation_translation(quat.from_matrix(m[..., :3, :3]), m[..., :3, 3])


def rotation(dq) -> np.ndarray:
    """The unit rotation quaternion (real part, normalised); (..., 8) -> (..., 4)."""
    return quat.normalize(as_dual_quaternions(dq)[..., :4])


def translation(dq) -> np.ndarray:
    """The translation ``t = 2 vec(d r*) / |r|²`` (any non-zero real part); (..., 8) -> (..., 3)."""
    dq = as_dual_quaternions(dq)
    r, d = dq[..., :4], dq[..., 4:]
    squared = np.sum(r * r, axis=-1)
    return 2.0 * quat.multiply(d, quat.conjugate(r))[..., 1:] / squared[..., None]


def to_matrices(dq) -> np.ndarray:
    """Rigid 4×4 matrices ``[R | t; 0 0 0 1]`` of dual quaternions (normalised first); (..., 8) -> (..., 4, 4)."""
    dq = as_dual_quaternions(dq)
    out = np.zeros(dq.shape[:-1] + (4, 4))
    out[..., :3, :3] = quat.to_matrix(dq[..., :4])
    out[..., :3, 3] = translation(dq)
    out[..., 3, 3] = 1.0
    return out


def multiply(a, b) -> np.ndarray:
    """Product ``a b = r_a r_b + ε (r_a d_b + d_a r_b)``: the transform b, then a; (..., 8) × (..., 8) -> (..., 8)."""
    a = as_dual_quaternions(a, "a")
    b = as_dual_quaternions(b, "b")
    real = quat.multiply(a[..., :4], b[..., :4])
    dual = quat.multiply(a[..., :4], b[..., 4:]) + quat.multiply(a[..., 4:], b[..., :4])
    return np.concatenate([real, dual], axis=-1)


def conjugate(dq) -> np.ndarray:
    """Quaternion conjugate of both parts ``r* + ε d*``: the inverse transform of a unit dual quaternion."""
    dq = as_dual_quaternions(dq)
    out = dq.copy()
    out[..., [1, 2, 3, 5, 6, 7]] *= -1.0
    return out


def norm(dq) -> tuple[np.ndarray, np.ndarray]:
    """The dual number ``|q| = |r| + ε (r·d)/|r|`` as (real part (...), dual part (...))."""
    dq = as_dual_quaternions(dq)
    length = np.sqrt(np.sum(dq[..., :4] ** 2, axis=-1))
    return length, np.sum(dq[..., :4] * dq[..., 4:], axis=-1) / length


def normalize(dq) -> np.ndarray:
    """Divide by the dual norm: ``r/|r| + ε (d/|r| − r (r·d)/|r|³)``, so |r| = 1 and r·d = 0; (..., 8) -> (..., 8).

    Raises ValueError for a zero real part (a blend of opposite rotations that cancel).
    """
    dq = as_dual_quaternions(dq)
    r, d = dq[..., :4], dq[..., 4:]
    squared = np.sum(r * r, axis=-1)
    if not np.all(squared > 0.0):
        raise ValueError("cannot normalise a dual quaternion whose real part is zero (or NaN)")
    length = np.sqrt(squared)[..., None]
    rd = np.sum(r * d, axis=-1)[..., None]
    return np.concatenate([r / length, d / length - r * rd / (length * squared[..., None])], axis=-1)


def is_unit(dq, tol: float = 1e-9) -> np.ndarray:
    """``| |r| − 1 | <= tol`` and ``|r·d| <= tol``, as a bool array (...)."""
    dq = as_dual_quaternions(dq)
    r, d = dq[..., :4], dq[..., 4:]
    return (np.abs(np.sqrt(np.sum(r * r, axis=-1)) - 1.0) <= tol) & (np.abs(np.sum(r * d, axis=-1)) <= tol)


def transform_points(dq, points) -> np.ndarray:
    """Apply ``v -> R v + t`` (dual quaternions normalised on the fly); dq (..., 8), points (..., 3) -> (..., 3).

    Kavan et al.: with q = (w, u) + ε (w_ε, u_ε) and s = 2 / |r|²,
    ``v' = v + s (w (u × v) + u × (u × v)) + s (w u_ε − w_ε u + u × u_ε)``.
    """
    dq = as_dual_quaternions(dq)
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 0 or p.shape[-1] != 3:
        raise ValueError(f"points must have shape (..., 3); got {p.shape}")
    w, u = dq[..., :1], dq[..., 1:4]
    we, ue = dq[..., 4:5], dq[..., 5:8]
    squared = np.sum(dq[..., :4] ** 2, axis=-1, keepdims=True)
    if not np.all(squared > 0.0):
        raise ValueError("cannot transform by a dual quaternion whose real part is zero (or NaN)")
    uxp = np.cross(u, p)
    moved = w * uxp + np.cross(u, uxp) + w * ue - we * u + np.cross(u, ue)
    return p + moved * (2.0 / squared)


def transform_vectors(dq, vectors) -> np.ndarray:
    """Rotate directions (no translation) by the real part; dq (..., 8), vectors (..., 3) -> (..., 3)."""
    return quat.rotate_vectors(as_dual_quaternions(dq)[..., :4], vectors)
