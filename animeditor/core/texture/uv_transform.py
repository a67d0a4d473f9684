"""UV animation: the texture-coordinate transform of an object's animatable ``uv_offset``,
``uv_scale`` and ``uv_rotation``, and the wrap modes that fold coordinates back into the image.

A surface point with mesh coordinates uv looks the texture up at

    st = c + R(θ) · (S · (uv − c)) + offset,     c = (0.5, 0.5) (the image centre)

so scale and rotation turn the image about its centre, and offset then slides it; as a 3 × 3
matrix acting on the column (u, v, 1):  M = T(c + offset) · R(θ) · S · T(−c). Increasing an
offset samples further along u (or v), so the picture moves the *other* way on the surface:
``uv_offset[0]`` keyed 0 → 1 over ten seconds scrolls a sea texture one image width towards −u.
Coordinates outside [0, 1] then wrap (:func:`wrap_uvs`): ``"repeat"`` tiles, ``"clamp"`` stretches
the edge texels, ``"mirror"`` tiles with every other copy flipped (no seams). The GPU does the same
per pixel (resources/shaders/flipbook_sample.glsl); these functions are its reference.
"""

from __future__ import annotations

import numpy as np

UV_PIVOT = np.array([0.5, 0.5])
UV_PIVOT.setflags(write=False)


def uv_matrices(offset, scale, rotation_rad) -> np.ndarray:
    """Returns (..., 3, 3) float64 UV matrices M = T(c + offset) · R(θ) · S · T(−c).

    offset: (..., 2); scale: (..., 2); rotation_rad: (...,) radians, counter-clockwise in the
    (u right, v up) plane. The leading shapes broadcast; (2,), (2,), () give one (3, 3) matrix.
    """
    offset = np.asarray(offset, dtype=np.float64)
    scale = np.asarray(scale, dtype=np.float64)
    angle = np.asarray(rotation_rad, dtype=np.float64)
    if offset.shape[-1:] != (2,) or scale.shape[-1:] != (2,):
        raise ValueError(f"uv offset and scale must have a last axis of 2 (u, v); got {offset.shape} and {scale.shape}")
    lead = np.broadcast_shapes(offset.shape[:-1], scale.shape[:-1], angle.shape)
    cos, sin = np.cos(angle), np.sin(angle)
    su, sv = scale[..., 0], scale[..., 1]
    m = np.zeros(lead + (3, 3))
    # R · S as columns: R @ diag(su, sv).
    m[..., 0, 0] = cos * su
    m[..., 0, 1] = -sin * sv
    m[..., 1, 0] = sin * su
    m[..., 1, 1] = cos * sv
    # Translation: c + offset − (R·S)·c.
    cu, cv = UV_PIVOT
    m[..., 0, 2] = cu + offset[..., 0] - (m[..., 0, 0] * cu + m[..., 0, 1] * cv)
    m[..., 1, 2] = cv + offset[..., 1] - (m[..., 1, 0] * cu + m[..., 1, 1] * cv)
    m[..., 2, 2] = 1.0
    return m


def transform_uvs(matrix, uvs) -> np.ndarray:
    """Returns the (n, 2) lookup coordinates st = M · (u, v, 1) of (n, 2) uvs under one (3, 3) matrix."""
    m = np.asarray(matrix, dtype=np.float64)
    uv = np.asarray(uvs, dtype=np.float64).reshape(-1, 2)
    return uv @ m[:2, :2].T + m[:2, 2]


def wrap_uvs(st, mode: str) -> np.ndarray:
    """Returns ``st`` (any shape) folded into [0, 1] by a wrap mode: repeat, clamp or mirror."""
    st = np.asarray(st, dtype=np.float64)
    if mode == "repeat":
        return st - np.floor(st)
    if mode == "clamp":
        return np.clip(st, 0.0, 1.0)
    if mode == "mirror":
        return 1.0 - np.abs(np.mod(st, 2.0) - 1.0)
    raise ValueError(f"wrap mode must be one of repeat, clamp, mirror; got {mode!r}")


__all__ = ["UV_PIVOT", "transform_uvs", "uv_matrices", "wrap_uvs"]
