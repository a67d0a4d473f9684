"""Rotation matrices: axis rotations, orthonormalisation, geodesic distance, uniform random rotations,
and the 4×4 homogeneous embedding with translation/rotation/scale composition.

Matrices act on column vectors (``v' = R @ v``); 3×3 for rotation math, 4×4 for OpenGL.
All functions broadcast over leading dimensions and return float64.
"""

from __future__ import annotations

import math

import numpy as np

from animeditor.core.rotation import quaternion as quat
_AXIS_INDEX = {"x": 0, "y": 1, "z": 2}


def _as_matrices(m, name: str = "R", size: int = 3) -> np.ndarray:
    m = np.asarray(m, dtype=np.float64)
    if m.ndim < 2 or m.shape[-2:] != (size, size):
        raise ValueError(f"{name} must have shape (..., {size}, {size}); got shape {m.shape}")
    return m


def axis_index(axis) -> int:
    """Return 0, 1 or 2 for an axis given as 'x'/'y'/'z' (either case) or as that integer."""
    if isinstance(axis, str) and axis.lower() in _AXIS_INDEX:
        return _AXIS_INDEX[axis.lower()]
    if isinstance(axis, (int, np.integer)) and not isinstance(axis, bool) and 0 <= int(axis) <= 2:
        return int(axis)
    raise ValueError(f"axis must be 'x', 'y', 'z' or 0, 1, 2; got {axis!r}")


def axis_rotation_matrix(axis, angle_rad) -> np.ndarray:
    """Rotation by ``angle_rad`` (...) about a coordinate axis ('x'/'y'/'z' or 0/1/2) -> (..., 3, 3).

    Right-handed: about z, +x turns towards +y.
    """
    i = axis_index(axis)
    j, k = (i + 1) % 3, (i + 2) % 3
    angle = np.asarray(angle_rad, dtype=np.float64)
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros(angle.shape + (3, 3))
    out[..., i, i] = 1.0
    out[..., j, j] = c
    out[..., k, k] = c
    out[..., j, k] = -s
    out[..., k, j] = s
    return out


def orthonormalize(matrix) -> np.ndarray:
    """Nearest rotation to each matrix (Frobenius norm); (..., 3, 3) -> (..., 3, 3) with det +1.

    Polar decomposition through the SVD M = U S Vᵀ: the orthogonal factor is U Vᵀ; when that is a
    reflection (det −1) the singular direction of the smallest singular value is flipped instead.
    """
    m = _as_matrices(matrix)
    u, _, vt = np.linalg.svd(m)
    det = np.linalg.det(u @ vt)
    u[..., :, 2] *= np.where(det < 0.0, -1.0, 1.0)[..., None]
    return u @ vt


def orthonormality_error(matrix) -> np.ndarray:
    """Return ‖RᵀR − I‖_F; (..., 3, 3) -> (...). Zero for an orthogonal matrix."""
    m = _as_matrices(matrix)
    gram = np.swapaxes(m, -1, -2) @ m
    gram -= np.eye(3)
    return np.sqrt(np.sum(gram * gram, axis=(-2, -1)))


def angle_between(r0, r1) -> np.ndarray:
    """Geodesic angle in [0, π] of the rotation R0ᵀR1 taking R0 to R1; (..., 3, 3) × (..., 3, 3) -> (...).

    Uses atan2(|axial vector|, tr − 1) = atan2(2 sin θ, 2 cos θ), accurate near 0 and π where the
    arccos of (tr − 1)/2 is not.
    """
    rel = np.swapaxes(_as_matrices(r0, "r0"), -1, -2) @ _as_matrices(r1, "r1")
    axial = np.stack([rel[..., 2, 1] - rel[..., 1, 2],
                      rel[..., 0, 2] - rel[..., 2, 0],
                      rel[..., 1, 0] - rel[..., 0, 1]], axis=-1)
    cos2 = rel[..., 0, 0] + rel[..., 1, 1] + rel[..., 2, 2] - 1.0
    return np.arctan2(np.sqrt(np.sum(axial * axial, axis=-1)), cos2)


def random_quaternions(n: int, rng: np.random.Generator) -> np.ndarray:
    """Return (n, 4) unit quaternions (w, x, y, z) uniformly distributed over rotations.

    Shoemake's method (Graphics Gems III): with u1, u2, u3 uniform in [0, 1),
    q = (√u1 cos 2πu3, √(1−u1) sin 2πu2, √(1−u1) cos 2πu2, √u1 sin 2πu3) is uniform on S³.
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator; got {type(rng).__name__}")
    if int(n) != n or n < 0:
        raise ValueError(f"n must be a non-negative integer; got {n!r}")
    u1, u2, u3 = rng.random((3, int(n)))
    a, b = np.sqrt(1.0 - u1), np.sqrt(u1)
    out = np.empty((int(n), 4))
    out[:, 0] = b * np.cos(2.0 * np.pi * u3)
    out[:, 1] = a * np.sin(2.0 * np.pi * u2)
    out[:, 2] = a * np.cos(2.0 * np.pi * u2)
    out[:, 3] = b * np.sin(2.0 * np.pi * u3)
    return out


def random_rotation_matrices(n: int, rng: np.random.Generator) -> np.ndarray:
    """Return (n, 3, 3) rotation matrices uniformly distributed over rotations (see random_quaternions)."""
    return quat.to_matrix(random_quaternions(n, rng))


def matrix4_from_matrix3(matrix) -> np.ndarray:
    """Embed 3×3 blocks in homogeneous 4×4 matrices (zero translation); (..., 3, 3) -> (..., 4, 4)."""
    m = _as_matrices(matrix)
    out = np.zeros(m.shape[:-2] + (4, 4))
    out[..., :3, :3] = m
    out[..., 3, 3] = 1.0
    return out


def matrix3_from_matrix4(matrix) -> np.ndarray:
    """Return the upper-left 3×3 block of homogeneous matrices; (..., 4, 4) -> (..., 3, 3) (a copy)."""
    return np.array(_as_matrices(matrix, "M", 4)[..., :3, :3], dtype=np.float64, copy=True)


def translation_matrix(location) -> np.ndarray:
    """Homogeneous translation by ``location`` (..., 3) -> (..., 4, 4)."""
    loc = np.asarray(location, dtype=np.float64)
    if loc.ndim == 0 or loc.shape[-1] != 3:
        raise ValueError(f"location must have shape (..., 3); got shape {loc.shape}")
    out = np.zeros(loc.shape[:-1] + (4, 4))
    out[..., [0, 1, 2, 3], [0, 1, 2, 3]] = 1.0
    out[..., :3, 3] = loc
    return out


def scale_matrix(scale) -> np.ndarray:
    """Homogeneous per-axis scale (..., 3) (a scalar scales uniformly) -> (..., 4, 4)."""
    s = np.asarray(scale, dtype=np.float64)
    if s.ndim == 0:
        s = np.full(3, float(s))
    if s.shape[-1] != 3:
        raise ValueError(f"scale must be a scalar or have shape (..., 3); got shape {s.shape}")
    out = np.zeros(s.shape[:-1] + (4, 4))
    out[..., [0, 1, 2], [0, 1, 2]] = s
    out[..., 3, 3] = 1.0
    return out


def compose_trs(location, quaternion, scale) -> np.ndarray:
    """Object-to-world matrices M = T(location) R(quaternion) S(scale) -> (..., 4, 4).

    location (..., 3), quaternion (..., 4) (w, x, y, z), scale (..., 3) or a scalar, broadcast
    together. A point is scaled first, then rotated, then translated: M @ (p, 1).
    """
    loc = np.asarray(location, dtype=np.float64)
    if loc.ndim == 0 or loc.shape[-1] != 3:
        raise ValueError(f"location must have shape (..., 3); got shape {loc.shape}")
    s = np.asarray(scale, dtype=np.float64)
    if s.ndim == 0:
        s = np.full(3, float(s))
    if s.shape[-1] != 3:
        raise ValueError(f"scale must be a scalar or have shape (..., 3); got shape {s.shape}")
    q = quat.as_quaternions(quaternion)
    lead = np.broadcast_shapes(loc.shape[:-1], q.shape[:-1], s.shape[:-1])
    n = math.prod(lead)
    rows = quat.matrix_rows(np.broadcast_to(q, lead + (4,)).reshape(n, 4))   # (9, n)
    scale_rows = np.ascontiguousarray(np.broadcast_to(s, lead + (3,)).reshape(n, 3).T)
    out = np.empty((n, 16))
    for i in range(3):   # R @ diag(s) scales the columns of R; the translation is the last column
        for j in range(3):
            np.multiply(rows[3 * i + j], scale_rows[j], out=out[:, 4 * i + j])
    out[:, 3:12:4] = np.broadcast_to(loc, lead + (3,)).reshape(n, 3)
    out[:, 12:15] = 0.0
    out[:, 15] = 1.0
    return out.reshape(lead + (4, 4))


def decompose_trs(matrix) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split M = T R S back into (location (..., 3), quaternion (..., 4), scale (..., 3)).

    Scale is the length of each column of the 3×3 block; a mirroring matrix (det < 0) is reported
    as a negative x scale so that R stays a rotation. Shear is not representable and is folded into R's
    estimate. Zero scale has no rotation and raises ValueError.
    """
    m = _as_matrices(matrix, "M", 4)
    block = m[..., :3, :3]
    scale = np.sqrt(np.sum(block * block, axis=-2))
    if not np.all(scale > 0.0):
        raise ValueError("cannot decompose a matrix with a zero-length basis column (zero scale)")
    mirrored = np.linalg.det(block) < 0.0
    scale[..., 0] = np.where(mirrored, -scale[..., 0], scale[..., 0])
    rotation = block / scale[..., None, :]
    return np.array(m[..., :3, 3], copy=True), quat.from_matrix(rotation), scale
