"""Quaternion algebra on ``(..., 4)`` float64 arrays ``(w, x, y, z)``, w first as in q = w + xi + yj + zk.

Every function broadcasts over leading dimensions and returns new float64 arrays. A unit quaternion
``q = (cos(θ/2), n sin(θ/2))`` rotates a vector ``v`` by the angle θ about the unit axis n through the
sandwich ``p' = q p q⁻¹`` with ``p = (0, v)``; q and −q are the same rotation. Matrices act on column
vectors (``v' = R @ v``).
"""

from __future__ import annotations

import numpy as np

# Conversions to matrices work on blocks of this many quaternions so their temporaries stay in cache.
_BLOCK = 32768

# The rotation matrix of q is homogeneous quadratic in q: sums of the ten monomials
# (ww, xx, yy, zz, xy, xz, yz, wx, wy, wz) over |q|² (see to_matrix).
_MONOMIAL_PAIRS = ((0, 0), (1, 1), (2, 2), (3, 3), (1, 2), (1, 3), (2, 3), (0, 1), (0, 2), (0, 3))


def as_quaternions(q, name: str = "q") -> np.ndarray:
    """Return ``q`` as a float64 array of shape (..., 4), raising ValueError for any other shape."""
    q = np.asarray(q, dtype=np.float64)
    if q.ndim == 0 or q.shape[-1] != 4:
        raise ValueError(f"{name} must have shape (..., 4) holding (w, x, y, z); got shape {q.shape}")
    return q


def _as_vectors(v, name: str = "v") -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    if v.ndim == 0 or v.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3); got shape {v.shape}")
    return v


def _require_nonzero(squared_norm: np.ndarray, what: str) -> None:
    if not np.all(squared_norm > 0.0):
        bad = np.argwhere(~(squared_norm > 0.0))[0]
        raise ValueError(f"cannot {what} a zero (or NaN) quaternion; found one at index {tuple(bad)}")


def identity(shape: tuple[int, ...] = ()) -> np.ndarray:
    """Return identity quaternions (1, 0, 0, 0) of shape (*shape, 4)."""
    out = np.zeros((*shape, 4))
    out[..., 0] = 1.0
    return out


def multiply(p, q) -> np.ndarray:
    """Hamilton product ``p q = [pw qw − pv·qv, pv×qv + pw qv + qw pv]``; (..., 4) × (..., 4) -> (..., 4).

    ``multiply(p, q)`` rotates by q first, then by p (as ``R(p) @ R(q)``).
    """
    p = as_quaternions(p, "p")
    q = as_quaternions(q, "q")
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    out = np.empty(np.broadcast_shapes(p.shape, q.shape))
    out[..., 0] = pw * qw - px * qx - py * qy - pz * qz
    out[..., 1] = pw * qx + px * qw + py * qz - pz * qy
    out[..., 2] = pw * qy + py * qw + pz * qx - px * qz
    out[..., 3] = pw * qz + pz * qw + px * qy - py * qx
    return out


def conjugate(q) -> np.ndarray:
    """Return q* = (w, −x, −y, −z); (..., 4) -> (..., 4)."""
    out = np.array(as_quaternions(q), dtype=np.float64, copy=True)
    out[..., 1:] *= -1.0
    return out


def dot(p, q) -> np.ndarray:
    """Four-dimensional dot product; (..., 4) × (..., 4) -> (...). For unit p, q it is cos Ω of their arc."""
    return np.sum(as_quaternions(p, "p") * as_quaternions(q, "q"), axis=-1)


def norm(q) -> np.ndarray:
    """Return |q| = sqrt(w² + x² + y² + z²); (..., 4) -> (...)."""
    q = as_quaternions(q)
    return np.sqrt(np.sum(q * q, axis=-1))


def is_unit(q, tol: float = 1e-9) -> np.ndarray:
    """Return ``||q| − 1| <= tol`` as a bool array; (..., 4) -> (...)."""
    return np.abs(norm(q) - 1.0) <= tol


def normalize(q) -> np.ndarray:
    """Return q / |q|; (..., 4) -> (..., 4). Raises ValueError for a zero quaternion."""
    q = as_quaternions(q)
    squared = np.sum(q * q, axis=-1)
    _require_nonzero(squared, "normalize")
    return q / np.sqrt(squared)[..., None]


def normalize_or_identity(q) -> np.ndarray:
    """Return q / |q|, and the identity (1, 0, 0, 0) where q is zero or not finite; (..., 4) -> (..., 4).

    For animated quaternion components, as Blender's ``normalize_qt`` does: four curves that all pass
    through 0 at some time give no rotation there, not an error.
    """
    q = as_quaternions(q)
    squared = np.sum(q * q, axis=-1)
    good = np.isfinite(squared) & (squared > 0)
    if np.all(good):
        return q / np.sqrt(squared)[..., None]
    out = np.zeros_like(q)
    out[..., 0] = 1.0
    out[good] = q[good] / np.sqrt(squared[good])[..., None]
    return out


def inverse(q) -> np.ndarray:
    """Return q⁻¹ = q* / |q|² (the conjugate only for unit q); (..., 4) -> (..., 4)."""
    q = as_quaternions(q)
    squared = np.sum(q * q, axis=-1)
    _require_nonzero(squared, "invert")
    return conjugate(q) / squared[..., None]


def exp(q) -> np.ndarray:
    """Quaternion exponential e^q = e^w (cos|v|, v sin|v| / |v|); (..., 4) -> (..., 4).

    For a pure quaternion (0, θ/2 n) this is the unit quaternion of the rotation by θ about n.
    """
    q = as_quaternions(q)
    v = q[..., 1:]
    vnorm = np.sqrt(np.sum(v * v, axis=-1))
    scale = np.exp(q[..., 0])
    out = np.empty(q.shape)
    out[..., 0] = scale * np.cos(vnorm)
    # np.sinc(x/π) = sin(x)/x, finite at x = 0, so the pure-real case needs no branch.
    out[..., 1:] = v * (scale * np.sinc(vnorm / np.pi))[..., None]
    return out


def log(q) -> np.ndarray:
    """Quaternion logarithm (ln|q|, n atan2(|v|, w)) with n = v/|v|; (..., 4) -> (..., 4).

    For a unit quaternion (cos(θ/2), n sin(θ/2)) it is the pure quaternion (0, θ/2 n). A negative real
    quaternion has no defined axis; its logarithm is taken about +x, (ln|w|, π, 0, 0). Raises
    ValueError for a zero quaternion.
    """
    q = as_quaternions(q)
    v = q[..., 1:]
    vv = np.sum(v * v, axis=-1)
    squared = vv + q[..., 0] ** 2
    _require_nonzero(squared, "take the logarithm of")
    vnorm = np.sqrt(vv)
    angle = np.arctan2(vnorm, q[..., 0])
    has_axis = vnorm > 0.0
    factor = np.divide(angle, vnorm, out=np.zeros_like(angle), where=has_axis)
    out = np.empty(q.shape)
    out[..., 0] = 0.5 * np.log(squared)
    out[..., 1:] = v * factor[..., None]
    negative_real = ~has_axis & (q[..., 0] < 0.0)
    out[..., 1] = np.where(negative_real, np.pi, out[..., 1])
    return out


def power(q, t) -> np.ndarray:
    """Return q**t = exp(t log q); q (..., 4), t broadcastable to q's leading shape -> (..., 4).

    For unit q this rotates t times as far about the same axis (t = 0.5 halves the angle).
    """
    t = np.asarray(t, dtype=np.float64)
    return exp(log(q) * t[..., None])


def from_axis_angle(axis, angle_rad) -> np.ndarray:
    """Unit quaternion ``(cos(θ/2), n sin(θ/2))`` of the rotation by θ about ``axis``.

    axis (..., 3), normalised here; angle_rad (...) broadcast against it. Returns (..., 4).
    The half angle is there because the sandwich ``p' = q p q⁻¹`` applies q twice, once on each
    side: each factor turns the vector part by θ/2, so the composition turns it by θ.
    A zero axis is accepted only with a zero angle (the identity).
    """
    axis = _as_vectors(axis, "axis")
    angle = np.asarray(angle_rad, dtype=np.float64)
    length = np.sqrt(np.sum(axis * axis, axis=-1))
    length, angle = np.broadcast_arrays(length, angle)
    bad = (length == 0.0) & (angle != 0.0)
    if np.any(bad):
        raise ValueError(f"rotation axis is zero at index {tuple(np.argwhere(bad)[0])} "
                         "for a non-zero angle; expected a non-zero axis")
    unit_axis = np.divide(axis, length[..., None], out=np.zeros(np.broadcast_shapes(axis.shape, angle.shape + (3,))),
                          where=(length > 0.0)[..., None])
    half = 0.5 * angle
    out = np.empty(angle.shape + (4,))
    out[..., 0] = np.cos(half)
    out[..., 1:] = unit_axis * np.sin(half)[..., None]
    return out


def to_axis_angle(q) -> tuple[np.ndarray, np.ndarray]:
    """Return (axis (..., 3) unit, angle_rad (...) in [0, π]) of the rotation of q (any non-zero norm).

    The sign of q is chosen so w >= 0, which puts the angle in [0, π]; the identity gets axis +x.
    """
    q = canonical(q)
    v = q[..., 1:]
    vnorm = np.sqrt(np.sum(v * v, axis=-1))
    angle = 2.0 * np.arctan2(vnorm, q[..., 0])
    axis = np.zeros(v.shape)
    axis[..., 0] = 1.0
    has_axis = vnorm > 0.0
    np.divide(v, vnorm[..., None], out=axis, where=has_axis[..., None])
    return axis, angle


def rotate_vectors_sandwich(q, v) -> np.ndarray:
    """Rotate v by the literal sandwich ``p' = q p q⁻¹`` with p = (0, v); q (..., 4), v (..., 3) -> (..., 3)."""
    v = _as_vectors(v)
    p = np.zeros(v.shape[:-1] + (4,))
    p[..., 1:] = v
    return multiply(multiply(q, p), inverse(q))[..., 1:]


def rotate_vectors(q, v) -> np.ndarray:
    """Rotate v by q; q (..., 4) non-zero, v (..., 3) -> (..., 3). Same result as the sandwich, cheaper.

    Expanding q p q⁻¹ with q = (w, u) gives v' = v + s (w (u × v) + u × (u × v)), s = 2 / |q|².
    """
    q = as_quaternions(q)
    v = _as_vectors(v)
    squared = np.sum(q * q, axis=-1)
    _require_nonzero(squared, "rotate by")
    u = q[..., 1:]
    uxv = np.cross(u, v)
    inner = uxv * q[..., :1] + np.cross(u, uxv)
    return v + inner * (2.0 / squared)[..., None]


def to_matrix(q) -> np.ndarray:
    """Rotation matrix of q (normalised first); (..., 4) -> (..., 3, 3) acting on column vectors.

    Element-wise on contiguous component rows: every matrix gets the same bits however many are
    converted together (a BLAS product's rounding depends on how many rows it is given), so a
    pose evaluated for a whole range of times equals the pose of each time alone."""
    q = as_quaternions(q)
    return matrix_rows(q.reshape(-1, 4)).T.reshape(q.shape[:-1] + (3, 3))


def matrix_rows(flat: np.ndarray) -> np.ndarray:
    """The rotation matrices of (n, 4) quaternions as (9, n) rows: R00, R01, R02, R10, ... R22."""
    n = flat.shape[0]
    out = np.empty((9, n))
    block = min(n, _BLOCK)
    p = np.empty((10, block))
    for start in range(0, n, _BLOCK):
        stop = min(start + _BLOCK, n)
        size = stop - start
        rows = np.ascontiguousarray(flat[start:stop].T)
        m = p[:, :size]
        for k, (i, j) in enumerate(_MONOMIAL_PAIRS):
            np.multiply(rows[i], rows[j], out=m[k])
        ww, xx, yy, zz, xy, xz, yz, wx, wy, wz = m
        s = ww + xx
        s += yy
        s += zz
        _require_nonzero(s, "convert to a matrix")
        r = np.divide(1.0, s, out=s)
        o = out[:, start:stop]
        np.add(ww, xx, out=o[0]); o[0] -= yy; o[0] -= zz      # R00 = ww + xx - yy - zz
        np.subtract(ww, xx, out=o[4]); o[4] += yy; o[4] -= zz  # R11 = ww - xx + yy - zz
        np.subtract(ww, xx, out=o[8]); o[8] -= yy; o[8] += zz  # R22 = ww - xx - yy + zz
        for k in (0, 4, 8):
            o[k] *= r
        r *= 2.0
        np.subtract(xy, wz, out=o[1]); np.add(xy, wz, out=o[3])   # R01, R10 = 2 (xy -+ wz)
        np.add(xz, wy, out=o[2]); np.subtract(xz, wy, out=o[6])   # R02, R20 = 2 (xz +- wy)
        np.subtract(yz, wx, out=o[5]); np.add(yz, wx, out=o[7])   # R12, R21 = 2 (yz -+ wx)
        for k in (1, 2, 3, 5, 6, 7):
            o[k] *= r
    return out


def to_matrix4(q) -> np.ndarray:
    """Homogeneous 4×4 rotation matrix of q (no translation); (..., 4) -> (..., 4, 4)."""
    rotation = to_matrix(q)
    out = np.zeros(rotation.shape[:-2] + (4, 4))
    out[..., :3, :3] = rotation
    out[..., 3, 3] = 1.0
    return out


def from_matrix(matrix) -> np.ndarray:
    """Unit quaternion of a rotation matrix; (..., 3, 3) -> (..., 4), its largest component positive.

    Shepperd's method: of the four expressions 4w² = 1 + tr, 4x² = 1 + R00 − R11 − R22, … the largest
    is used to divide, so no branch ever divides by a small number, whatever the sign of the trace.
    The branches are chosen per matrix with masks. A slightly non-orthonormal R gives the normalised
    estimate, not the nearest rotation (orthonormalise first for that).
    """
    m = np.asarray(matrix, dtype=np.float64)
    if m.ndim < 2 or m.shape[-2:] != (3, 3):
        raise ValueError(f"matrix must have shape (..., 3, 3); got shape {m.shape}")
    flat = m.reshape(-1, 3, 3)
    r00, r11, r22 = flat[:, 0, 0], flat[:, 1, 1], flat[:, 2, 2]
    candidates = np.stack([r00 + r11 + r22, r00, r11, r22], axis=-1)
    branch = np.argmax(candidates, axis=-1)
    out = np.empty((flat.shape[0], 4))
    for case in range(4):
        idx = np.flatnonzero(branch == case)
        if idx.size == 0:
            continue
        r = flat[idx]
        d0, d1, d2 = r[:, 0, 0], r[:, 1, 1], r[:, 2, 2]
        if case == 0:  # 4w (w, x, y, z)
            cols = (1.0 + d0 + d1 + d2, r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1])
        elif case == 1:  # 4x (w, x, y, z)
            cols = (r[:, 2, 1] - r[:, 1, 2], 1.0 + d0 - d1 - d2, r[:, 0, 1] + r[:, 1, 0], r[:, 0, 2] + r[:, 2, 0])
        elif case == 2:  # 4y (w, x, y, z)
            cols = (r[:, 0, 2] - r[:, 2, 0], r[:, 0, 1] + r[:, 1, 0], 1.0 - d0 + d1 - d2, r[:, 1, 2] + r[:, 2, 1])
        else:  # 4z (w, x, y, z)
            cols = (r[:, 1, 0] - r[:, 0, 1], r[:, 0, 2] + r[:, 2, 0], r[:, 1, 2] + r[:, 2, 1], 1.0 - d0 - d1 + d2)
        out[idx] = np.stack(cols, axis=-1)
    return normalize(out).reshape(m.shape[:-2] + (4,))


def from_matrix4(matrix) -> np.ndarray:
    """Unit quaternion of the rotation block of homogeneous matrices; (..., 4, 4) -> (..., 4).

    The upper-left 3×3 block must be a rotation (no scale: see ``rotation_matrix.decompose_trs``).
    """
    m = np.asarray(matrix, dtype=np.float64)
    if m.ndim < 2 or m.shape[-2:] != (4, 4):
        raise ValueError(f"matrix must have shape (..., 4, 4); got shape {m.shape}")
    return from_matrix(m[..., :3, :3])


def canonical(q) -> np.ndarray:
    """Return ±q chosen so w >= 0 (the angle is then in [0, π]); (..., 4) -> (..., 4).

    When w == 0 the first non-zero of x, y, z is made positive, so q and −q always give the same array.
    """
    q = as_quaternions(q)
    first_nonzero = np.argmax(q != 0.0, axis=-1)
    sign = np.sign(np.take_along_axis(q, first_nonzero[..., None], axis=-1))
    sign[sign == 0.0] = 1.0
    return q * sign


def align_hemisphere(qs) -> np.ndarray:
    """Flip signs along a sequence so consecutive quaternions have dot >= 0; (..., n, 4) -> (..., n, 4).

    The flips accumulate: once q_i is negated, q_{i+1} is compared with the negated q_i. The first
    quaternion keeps its sign. Interpolating the result takes the shorter arc between every pair.
    """
    qs = as_quaternions(qs, "qs")
    if qs.ndim < 2:
        raise ValueError(f"qs must have shape (..., n, 4); got shape {qs.shape}")
    dots = np.sum(qs[..., 1:, :] * qs[..., :-1, :], axis=-1)
    flips = np.where(dots < 0.0, -1.0, 1.0)
    signs = np.concatenate([np.ones(qs.shape[:-2] + (1,)), np.cumprod(flips, axis=-1)], axis=-1)
    return qs * signs[..., None]


def angle_between(p, q) -> np.ndarray:
    """Geodesic angle in [0, π] of the rotation taking p to q (sign-agnostic); (..., 4) × (..., 4) -> (...)."""
    relative = multiply(conjugate(p), q)
    vnorm = np.sqrt(np.sum(relative[..., 1:] ** 2, axis=-1))
    return 2.0 * np.arctan2(vnorm, np.abs(relative[..., 0]))
