"""Sampling a keyed quaternion track: the kernel behind quaternion rotation tracks.

Keys are parallel arrays (times, unit quaternions, interpolation codes); each key's code governs the
segment that starts at it, as in Blender's F-curves. Sampling is vectorised over the sample times:
one ``searchsorted`` finds the segments, everything per segment (the slerp arc's Ω and unit tangent,
squad's control points) is computed once per key, and per sample only a cosine, a sine and a
weighted sum remain.

:class:`QuaternionKeys` is that per-key work done once: the keys checked, hemisphere-aligned and
turned into the segment table. ``RotationTrack`` keeps one per track (built on its first sample, so
an edit, which makes a new track, makes a new table) and ``core.rotation.packed_tracks`` packs the
tables of many tracks; :func:`segment_values` is the one per-sample kernel all of them run, so a
track sampled alone, packed with others, at one time or at many gives the same bits.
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


class QuaternionKeys:
    """A key track checked and tabulated once: ``sample(t)`` at any times afterwards.

    Columns (n rows, one per key; row n-1 is a virtual constant segment holding the last key):
    ``times``, ``keys`` (unit, aligned for the shorter arc when ``shortest``), ``q0`` and ``tangent``
    (the slerp arc of each segment), ``omega`` (its angle; 0 for constant segments), ``inv_dt``
    (1/Δt), ``kernel`` (the code that runs: slerp with a tiny arc becomes nlerp, the last key
    constant) and ``controls`` (squad control points, or None when no segment is squad).
    """

    __slots__ = ("times", "keys", "q0", "tangent", "omega", "inv_dt", "kernel", "controls", "_table",
                 "needs_nlerp", "needs_squad")

    def __init__(self, times_s, quats, interp_codes, shortest: bool = True) -> None:
        times, keys, codes = _check_keys(times_s, quats, interp_codes)
        if shortest:
            keys = quat.align_hemisphere(keys)
        n = times.size
        q0 = keys.copy()
        tangent = np.zeros((n, 4))
        omega = np.zeros(n)
        inv_dt = np.zeros(n)
        kernel = codes.copy()
        kernel[-1] = QUAT_CONSTANT
        if n > 1:
            q0[:-1], tangent[:-1], omega[:-1], _ = slerp_frame(keys[:-1], keys[1:], shortest=False)
            inv_dt[:-1] = 1.0 / np.diff(times)
            kernel[(kernel == QUAT_SLERP) & (omega < SLERP_NLERP_THRESHOLD_RAD)] = QUAT_NLERP
        # A constant segment is the slerp kernel with Ω = 0: cos 0 = 1 and sin 0 = 0 give q0 exactly.
        omega[kernel == QUAT_CONSTANT] = 0.0
        self.times, self.keys, self.q0, self.tangent = times, keys, q0, tangent
        self.omega, self.inv_dt, self.kernel = omega, inv_dt, kernel
        self.needs_nlerp = bool(np.any(kernel == QUAT_NLERP))
        self.needs_squad = bool(np.any(kernel == QUAT_SQUAD))
        self.controls = squad_control_points(keys, times) if self.needs_squad else None
        table = np.empty((n, _TABLE_WIDTH))
        table[:, 0:4], table[:, 4:8], table[:, 8], table[:, 9], table[:, 10] = q0, tangent, omega, times, inv_dt
        self._table = table
        for a in (times, keys, q0, tangent, omega, inv_dt, kernel, table) + ((self.controls,) if self.needs_squad else ()):
            a.setflags(write=False)

    def __len__(self) -> int:
        return self.times.shape[0]

    def sample(self, t) -> np.ndarray:
        """Orientations at times ``t`` (any shape) -> (*t.shape, 4)."""
        t = np.asarray(t, dtype=np.float64)
        flat_t = t.ravel()
        out = np.empty((flat_t.size, 4))
        if len(self) == 1:
            out[:] = self.keys[0]
            return out.reshape(t.shape + (4,))
        block = min(_BLOCK, max(flat_t.size, 1))
        seg = np.empty(block, dtype=np.intp)
        rows = np.empty((block, _TABLE_WIDTH))
        for start in range(0, flat_t.size, _BLOCK):
            stop = min(start + _BLOCK, flat_t.size)
            m = stop - start
            tb, sb, rb = flat_t[start:stop], seg[:m], rows[:m]
            np.subtract(np.searchsorted(self.times, tb, side="right"), 1, out=sb)
            np.maximum(sb, 0, out=sb)
            np.take(self._table, sb, axis=0, out=rb)
            segment_values(rb, tb, sb, self.kernel if (self.needs_nlerp or self.needs_squad) else None,
                           self.keys, self.controls, out[start:stop])
        return out.reshape(t.shape + (4,))


def segment_values(rows: np.ndarray, t: np.ndarray, seg: np.ndarray, kernel, keys, controls,
                   out: np.ndarray) -> np.ndarray:
    """The per-sample kernel: ``rows`` (m, 11) the table rows of the samples' segments (overwritten),
    ``t`` (m,) their times, ``seg`` (m,) the segments' key indices into ``keys`` (and ``kernel``,
    ``controls``; ``kernel`` None when every segment is slerp or constant). Writes (m, 4) into ``out``."""
    u = np.subtract(t, rows[:, 9])
    u *= rows[:, 10]
    np.clip(u, 0.0, 1.0, out=u)
    angle = np.multiply(u, rows[:, 8])
    sin_angle = np.sin(angle)
    np.cos(angle, out=angle)
    np.multiply(rows[:, 0:4], angle[:, None], out=out)
    rows[:, 4:8] *= sin_angle[:, None]
    out += rows[:, 4:8]
    if kernel is not None:
        k = kernel[seg]
        sel = np.flatnonzero(k == QUAT_NLERP)
        if sel.size:
            i = seg[sel]
            out[sel] = nlerp(keys[i], keys[i + 1], u[sel], shortest=False)
        if controls is not None:
            sel = np.flatnonzero(k == QUAT_SQUAD)
            if sel.size:
                i = seg[sel]
                out[sel] = squad(keys[i], keys[i + 1], controls[i], controls[i + 1], u[sel])
    return out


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
    Sampling the same keys many times: build a :class:`QuaternionKeys` once and call its ``sample``.
    """
    return QuaternionKeys(times_s, quats, interp_codes, shortest).sample(t)
