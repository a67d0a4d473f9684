"""Sampling a keyed quaternion track: the kernel behind quaternion rotation tracks.

Keys are parallel arrays (times, unit quaternions, interpolation codes); each key's code governs the
segment that starts at it, as in Blender's F-curves. Sampling is vectorised over the sample times:
one ``searchsorted`` finds the segments, everything per segment (the slerp arc's Ω and unit tangent,
squad's control points) is computed once per key, and per sample only a cosine, a sine and a
weighted sum remain.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.interpolation import (
    SLERP_NLERP_THRESHOLD_RAD, nlerp, slerp_frame, squad, squad_control_points,
)

# Interpolation of the segment starting at a key. (The names are what a project file would store.)
QUAT_INTERPOLATIONS: tuple[str, ...] = ("constant", "slerp", "nlerp", "squad")
QUAT_CONSTANT, QUAT_SLERP, QUAT_NLERP, QUAT_SQUAD = range(4)

# Samples are processed in blocks of this size so the per-block temporaries stay in cache.
_BLOCK = 8192

# Per-segment table columns: [q0 w x y z | tangent w x y z | Ω | t0 | 1/Δt]. One row gather per sample
# fetches everything the slerp kernel needs.
_TABLE_WIDTH = 11


def _check_keys(times_s, quats, interp_codes) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    times = np.asarray(times_s, dtype=np.float64)
    if times.ndim != 1 or times.size == 0:
        raise ValueError(f"times_s must have shape (n,) with n >= 1; got shape {times.shape}")
    n = times.size
    if not np.all(np.isfinite(times)):
        raise ValueError("times_s must be finite")
    steps = np.diff(times)
    if np.any(steps <= 0.0):
        k = int(np.argmax(steps <= 0.0))
        raise ValueError(f"times_s must be strictly increasing; times_s[{k + 1}]={times[k + 1]!r} "
                         f"follows times_s[{k}]={times[k]!r}")
    q = quat.as_quaternions(quats, "quats")
    if q.shape != (n, 4):
        raise ValueError(f"quats must have shape ({n}, 4) to match times_s; got shape {q.shape}")
    codes = np.asarray(interp_codes)
    if codes.shape != (n,) or not np.issubdtype(codes.dtype, np.integer):
        raise ValueError(f"interp_codes must be an integer array of shape ({n},); got {codes.dtype} "
                         f"of shape {codes.shape}")
    if np.any((codes < 0) | (codes >= len(QUAT_INTERPOLATIONS))):
        bad = int(codes[(codes < 0) | (codes >= len(QUAT_INTERPOLATIONS))][0])
        raise ValueError(f"interp_codes must be 0..3 ({', '.join(QUAT_INTERPOLATIONS)}); got {bad}")
    return times, quat.normalize(q), codes.astype(np.int64)


def sample_quaternion_keys(times_s, quats, interp_codes, t, shortest: bool = True) -> np.ndarray:
    """Sample a quaternion key track at times ``t``; returns (*t.shape, 4) unit quaternions (w, x, y, z).

    times_s (n,) strictly increasing seconds; quats (n, 4) keys (normalised here); interp_codes (n,)
    integer codes, 0 constant, 1 slerp, 2 nlerp, 3 squad, each governing the segment that starts at
    its key (the last key's code is unused). Before the first key and from the last key on the
    track holds the end key (constant extrapolation).

    ``shortest=True`` first flips key signs so consecutive keys have a non-negative dot product
    (``quaternion.align_hemisphere``), so every segment takes the shorter arc. ``shortest=False``
    interpolates along the arcs exactly as keyed (a key equal to the negated previous one makes a
    full 360° turn). Slerp segments with an arc angle below SLERP_NLERP_THRESHOLD_RAD use nlerp.
    Squad control points come from ``squad_control_points`` with the key times, so the angular
    velocity is continuous across keys between squad segments even for uneven key spacing.
    """
    times, keys, codes = _check_keys(times_s, quats, interp_codes)
    t = np.asarray(t, dtype=np.float64)
    flat_t = t.ravel()
    out = np.empty((flat_t.size, 4))
    if shortest:
        keys = quat.align_hemisphere(keys)
    n = times.size
    if n == 1:
        out[:] = keys[0]
        return out.reshape(t.shape + (4,))

    # Segment table; row n−1 is a virtual constant segment holding the last key for t >= times[-1].
    table = np.zeros((n, _TABLE_WIDTH))
    q0, tangent, omega, _ = slerp_frame(keys[:-1], keys[1:], shortest=False)
    table[:-1, 0:4] = q0
    table[-1, 0:4] = keys[-1]
    table[:-1, 4:8] = tangent
    table[:-1, 8] = omega
    table[:, 9] = times
    table[:-1, 10] = 1.0 / np.diff(times)
    kernel = codes.copy()
    kernel[-1] = QUAT_CONSTANT
    kernel[(kernel == QUAT_SLERP) & (table[:, 8] < SLERP_NLERP_THRESHOLD_RAD)] = QUAT_NLERP
    # A constant segment is the slerp kernel with Ω = 0: cos 0 = 1 and sin 0 = 0 give q0 exactly.
    table[kernel == QUAT_CONSTANT, 8] = 0.0
    needs_nlerp = bool(np.any(kernel == QUAT_NLERP))
    needs_squad = bool(np.any(kernel == QUAT_SQUAD))
    controls = squad_control_points(keys, times) if needs_squad else None

    block = min(_BLOCK, max(flat_t.size, 1))
    seg = np.empty(block, dtype=np.intp)
    u = np.empty(block)
    angle = np.empty(block)
    sin_angle = np.empty(block)
    rows = np.empty((block, _TABLE_WIDTH))
    for start in range(0, flat_t.size, _BLOCK):
        stop = min(start + _BLOCK, flat_t.size)
        m = stop - start
        tb, sb, ub, ab, sinb, rb = flat_t[start:stop], seg[:m], u[:m], angle[:m], sin_angle[:m], rows[:m]
        np.subtract(np.searchsorted(times, tb, side="right"), 1, out=sb)
        np.maximum(sb, 0, out=sb)
        np.take(table, sb, axis=0, out=rb)
        np.subtract(tb, rb[:, 9], out=ub)
        ub *= rb[:, 10]
        np.clip(ub, 0.0, 1.0, out=ub)
        np.multiply(ub, rb[:, 8], out=ab)
        np.sin(ab, out=sinb)
        np.cos(ab, out=ab)
        ob = out[start:stop]
        np.multiply(rb[:, 0:4], ab[:, None], out=ob)
        rb[:, 4:8] *= sinb[:, None]
        ob += rb[:, 4:8]
        if needs_nlerp or needs_squad:
            kb = kernel[sb]
            if needs_nlerp:
                sel = np.flatnonzero(kb == QUAT_NLERP)
                if sel.size:
                    i = sb[sel]
                    ob[sel] = nlerp(keys[i], keys[i + 1], ub[sel], shortest=False)
            if needs_squad:
                sel = np.flatnonzero(kb == QUAT_SQUAD)
                if sel.size:
                    i = sb[sel]
                    ob[sel] = squad(keys[i], keys[i + 1], controls[i], controls[i + 1], ub[sel])
    return out.reshape(t.shape + (4,))
