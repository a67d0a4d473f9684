"""Vectorised evaluation of F-curves with Blender 3.4's semantics (``fcurve_eval_keyframes``).

The key whose segment contains a time governs it with its ``interp``: constant, linear, Bezier
(:mod:`animeditor.core.curves.bezier_eval`) or one of Blender's easings (:mod:`animeditor.core.curves.easing`).
Outside the keys, ``constant``/``linear`` extrapolation follow ``fcurve_eval_keyframes_extrapolate``
and ``cycle``/``cycle_offset``/``ping_pong`` follow the Cycles modifier (``fcm_cycles_time``, modes
REPEAT / REPEAT_OFFSET / MIRROR, infinite count) for each side independently.

Times at the edges follow Blender exactly (values elsewhere agree to float32 rounding: Blender
evaluates in 32-bit floats, we evaluate the same formulas in float64):

* **Cycle seams.** A time a whole number of periods from the cycling end (within float64's rounding
  of seconds: :data:`BOUNDARY_ULPS` units in the last place of the magnitudes involved, far below a
  millionth of a frame) is *on the seam*: it maps onto the end key Blender's ``fcm_cycles_time``
  takes for ``cyct == 0`` (the cycling end, or for ``ping_pong`` after an odd number of periods the
  other end), with ``cycle_offset``'s whole number of rises; ``fmod`` and the division are not
  trusted there (in seconds they leave +-1 ulp and pick the neighbouring cycle).
* **Key snap.** A time strictly inside the key range and within :data:`KEY_SNAP_FRAMES` (1e-4)
  frames of a key gives that key's value, as ``fcurve_eval_keyframes_interpolate`` does
  (``BKE_fcurve_bezt_binarysearch_index_ex(..., 0.0001, &exact)``), also after the cycle mapping.
  Outside the key range the extrapolation decides (a linear side is not snapped). Keys closer than
  2e-4 frames: the nearer key (Blender's binary search takes the first it meets).

The snap is in frames, so evaluation takes the document's ``fps`` (``sample_curve(..., fps=)``,
``Curve.sample(..., fps=)``); where no fps is given it is :data:`DEFAULT_FPS` (24, Blender's and
``Document``'s default).

The functions take a curve's columns, not the :class:`~animeditor.core.curves.curve.Curve` class:
any object with ``times``, ``values``, ``handle_left``, ``handle_right``, ``interp``, ``easing``,
``back``, ``amplitude``, ``period_s``, ``extrapolation_before``/``extrapolation_after`` and a length
(a Curve is one). This module does not import ``curve``; ``Curve.sample`` calls into it.
"""

from __future__ import annotations

from typing import Callable, Protocol

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.bezier_eval import (
    BezierTable, TableTooLarge, horner, segment_polynomials, solve_s,
)
from animeditor.core.curves.easing import ease



class CurveColumns(Protocol):
    """What these functions read of a curve (a :class:`~animeditor.core.curves.curve.Curve` is one)."""

    times: np.ndarray
    values: np.ndarray
    handle_left: np.ndarray
    handle_right: np.ndarray
    interp: np.ndarray
    easing: np.ndarray
    back: np.ndarray
    amplitude: np.ndarray
    period_s: np.ndarray
    extrapolation_before: str
    extrapolation_after: str

    def __len__(self) -> int: ...


_CYCLE_MODES = ("cycle", "cycle_offset", "ping_pong")
DEFAULT_FPS = 24.0      # frames per second where the caller gives none (Blender's and Document's default)
KEY_SNAP_FRAMES = 1e-4  # Blender: a time this close to a key (in frames) is on the key
BOUNDARY_ULPS = 8.0     # a cycle seam: this many ulps (of the magnitudes involved) from whole periods
_ULP = 2.0 ** -52
# Below this many samples per segment, building a Bezier table costs more than it saves; and a
# table is never allowed more nodes than a quarter of the samples it is built for.
_TABLE_SAMPLES_PER_SEGMENT = 64
_TABLE_NODES_PER_SAMPLE = 0.25
# Tables of the last few all-Bezier curves sampled densely (curves are immutable values, and the
# same curve is typically sampled again: playback, redraw). Entries hold the curve itself, so an
# id is never reused while its entry lives.
_TABLES: dict[int, tuple[object, BezierTable]] = {}
_DENSE_NODES_PER_SEGMENT = 64   # dense_sampler's table budget (smooth curves take ~10-40)
_TABLES_KEPT = 4


def sample_curve(curve: "CurveColumns", t: np.ndarray, fps: float = DEFAULT_FPS) -> np.ndarray:
    """Values of ``curve`` at (m,) times in seconds, in any order. Returns (m,) float64.

    ``fps`` (the document's) converts the key snap's 1e-4 frames to seconds.
    An empty curve is 0 everywhere; a one-key curve is its value everywhere.
    """
    t = np.asarray(t, dtype=np.float64)
    if t.ndim != 1:
        raise ValueError(f"sample_curve expects a 1-D array of times; got shape {t.shape}")
    n = len(curve)
    if n == 0 or t.shape[0] == 0:
        return np.zeros(t.shape[0])
    if n == 1:
        return np.where(np.isnan(t), np.nan, float(curve.values[0]))
    tau, offset = cycle_time(curve, t)
    out = _evaluate_keys(curve, tau)
    snap_to_keys(curve.times, curve.values, tau, out, snap_seconds(fps))
    if offset is not None:
        out += offset
    return out


def dense_sampler(curve: "CurveColumns", fps: float = DEFAULT_FPS) -> Callable[[np.ndarray], np.ndarray]:
    """``sample_curve`` of ``curve`` at ``fps`` as a function of (m,) times, for a caller that asks
    many times, a few thousand times per call (refining a glTF export's samples): an all-Bezier
    curve gets its Bezier table now, whatever one call's size, and keeps it (``sample_curve``
    builds one only for a single call dense enough to pay for it). Other curves: ``sample_curve``."""
    n = len(curve)
    kinds = curve.interp[:-1]
    if n < 2 or not (kinds == V.BEZIER).all():
        return lambda t: sample_curve(curve, t, fps)
    cx, cy = segment_polynomials(curve.times, curve.values, curve.handle_left, curve.handle_right)
    try:   # (a budget: hostile handles could ask for hundreds of nodes per segment)
        table = BezierTable(curve.times, curve.values, cx, cy, node_budget=_DENSE_NODES_PER_SEGMENT * (n - 1) + 4096)
    except TableTooLarge:
        return lambda t: sample_curve(curve, t, fps)
    eps = snap_seconds(fps)

    def sample(t):
        t = np.asarray(t, dtype=np.float64)
        if t.ndim != 1:
            raise ValueError(f"sample_curve expects a 1-D array of times; got shape {t.shape}")
        if t.shape[0] == 0:
            return np.zeros(0)
        tau, offset = cycle_time(curve, t)
        out = _evaluate_keys(curve, tau, table)
        snap_to_keys(curve.times, curve.values, tau, out, eps)
        if offset is not None:
            out += offset
        return out

    return sample


def cycle_time(curve: "CurveColumns", t: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """Blender's Cycles modifier time mapping. Returns (times inside the key range where a side
    cycles, (m,) value offsets for ``cycle_offset`` or None).

    A time on a cycle seam (within :func:`seam_tolerance` of whole periods from the cycling end,
    zero periods included) takes the seam's exact mapping: the cycle count is that whole number and
    the time into the cycle 0, as Blender's ``cyct == 0.0f`` branch; elsewhere ``fmod`` and the
    division, which cannot then disagree about the cycle."""
    modes = (curve.extrapolation_before, curve.extrapolation_after)
    if modes[0] not in _CYCLE_MODES and modes[1] not in _CYCLE_MODES:
        return t, None
    x0, x1 = float(curve.times[0]), float(curve.times[-1])
    period = x1 - x0
    rise = float(curve.values[-1] - curve.values[0])
    tau = t.copy()
    offset = None
    for side, mode in ((-1, modes[0]), (1, modes[1])):
        if mode not in _CYCLE_MODES:
            continue
        idx = np.flatnonzero(t < x0 if side < 0 else t > x1)
        if idx.size == 0:
            continue
        d = t[idx] - (x0 if side < 0 else x1)
        whole = np.rint(d / period)
        seam = np.abs(d - whole * period) <= seam_tolerance(t[idx], x0, x1, whole)
        cycle = np.where(seam, side * whole, side * d / period)
        cyct = np.where(seam, 0.0, np.fmod(d, period))  # C fmod: sign of the dividend
        if mode == "cycle_offset":
            k = np.where(seam, whole, np.floor(d / period) if side < 0 else np.ceil(d / period))
            if offset is None:
                offset = np.zeros(t.shape[0])
            offset[idx] = k * rise
        home = x1 if side > 0 else x0
        away = x0 if side > 0 else x1
        if mode == "ping_pong":
            backwards = np.fmod(np.trunc(cycle + 1.0), 2.0) == 1.0
            new = np.where(backwards, home - cyct, x0 + cyct)
            at_end = np.where(np.fmod(np.trunc(cycle), 2.0) == 1.0, away, home)
        else:
            new = x0 + cyct
            at_end = home
        new = np.where(cyct == 0.0, at_end, new)
        tau[idx] = np.where(new < x0, new + period, new)
    return tau, offset


def seam_tolerance(t, first, last, whole):
    """How far (seconds) a time may be from ``whole`` periods past an end and still be on the seam:
    :data:`BOUNDARY_ULPS` ulps of the magnitudes the seconds carry (the time, both end keys, once
    per period counted). Scale-free, so the same in frames or seconds."""
    return BOUNDARY_ULPS * _ULP * (np.abs(t) + (np.abs(whole) + 2.0) * (abs(first) + abs(last)))


def snap_seconds(fps: float) -> float:
    """:data:`KEY_SNAP_FRAMES` in seconds at ``fps``."""
    fps = float(fps)
    if not fps > 0.0:
        raise ValueError(f"fps must be positive; got {fps!r}")
    return KEY_SNAP_FRAMES / fps


def snap_to_keys(times: np.ndarray, values: np.ndarray, tau: np.ndarray, out: np.ndarray, eps: float) -> None:
    """Blender's key snap, in place: where ``tau`` is strictly inside the key range and within
    ``eps`` seconds of a key, ``out`` becomes that key's value (the nearer key if two are).

    Sorted times (dense sampling) cost two searches per key; others one search per time."""
    n = times.shape[0]
    m = tau.shape[0]
    if n < 2 or m == 0:
        return
    first, last = times[0], times[-1]
    if m > 4 * n and np.greater_equal(tau[1:], tau[:-1]).all():
        # each key's band [key - eps, key + eps], cut to the key range and halfway to its neighbours
        mid = 0.5 * (times[1:] + times[:-1])
        lo_t = np.maximum(times - eps, np.concatenate(([first], mid)))
        hi_t = np.minimum(times + eps, np.concatenate((mid, [last])))
        lo = np.searchsorted(tau, lo_t, side="left")
        hi = np.searchsorted(tau, hi_t, side="right")
        lo[1:] = np.maximum(lo[1:], hi[:-1])  # (a time exactly halfway: the earlier key)
        counts = np.maximum(hi - lo, 0)
        total = int(counts.sum())
        if total:
            starts = np.cumsum(counts) - counts
            idx = np.repeat(lo - starts, counts) + np.arange(total)
            inside = (tau[idx] > first) & (tau[idx] < last)
            out[idx[inside]] = np.repeat(values, counts)[inside]
        return
    inside = np.flatnonzero((tau > first) & (tau < last))
    if not inside.size:
        return
    x = tau[inside]
    j = np.searchsorted(times, x, side="left")  # first key at or after x: 1..n-1
    before, after = x - times[j - 1], times[j] - x
    near = np.minimum(before, after) <= eps
    if near.any():
        k = np.where(before <= after, j - 1, j)
        out[inside[near]] = values[k[near]]


def _evaluate_keys(curve: "CurveColumns", tau: np.ndarray, table: BezierTable | None = None) -> np.ndarray:
    """Keyframe evaluation with constant/linear extrapolation (``fcurve_eval_keyframes``);
    ``table``: the all-Bezier curve's table, if the caller holds one."""
    times, values = curve.times, curve.values
    kinds = curve.interp[:-1]
    if table is not None:
        out = table.evaluate(tau)
    elif (kinds == V.LINEAR).all():
        out = np.interp(tau, times, values)
    elif (kinds == V.BEZIER).all() and (table := _bezier_table(curve, tau.shape[0])) is not None:
        out = table.evaluate(tau)
    else:
        out = _evaluate_segments(curve, tau)
    for side, mode in ((0, curve.extrapolation_before), (1, curve.extrapolation_after)):
        if mode == "linear":
            idx = np.flatnonzero(tau < times[0] if side == 0 else tau > times[-1])
            if idx.size:
                key = 0 if side == 0 else len(curve) - 1
                out[idx] = values[key] + extrapolation_slope(curve, side) * (tau[idx] - times[key])
    return out


def _bezier_table(curve: "CurveColumns", samples: int) -> BezierTable | None:
    """The curve's cached Bezier table, or a new one if worth it for this many samples, or None."""
    entry = _TABLES.get(id(curve))
    if entry is not None and entry[0] is curve:
        return entry[1]
    segments = len(curve) - 1
    if samples < _TABLE_SAMPLES_PER_SEGMENT * segments:
        return None
    cx, cy = segment_polynomials(curve.times, curve.values, curve.handle_left, curve.handle_right)
    try:
        table = BezierTable(curve.times, curve.values, cx, cy, node_budget=int(samples * _TABLE_NODES_PER_SAMPLE))
    except TableTooLarge:
        return None
    _TABLES[id(curve)] = (curve, table)
    while len(_TABLES) > _TABLES_KEPT:
        try:  # another thread may be trimming too
            _TABLES.pop(next(iter(_TABLES)), None)
        except (StopIteration, RuntimeError):
            break
    return table


def extrapolation_slope(curve: "CurveColumns", side: int) -> float:
    """Slope (value per second) of Blender's linear extrapolation before (0) or after (1) the keys.

    A constant end key extrapolates flat, a linear one towards its neighbour key, any other
    (Bezier or easing) along its handle on that side; a vertical handle gives flat.
    """
    n = len(curve)
    key, neighbour = (0, 1) if side == 0 else (n - 1, n - 2)
    kind = curve.interp[key]
    if kind == V.CONSTANT or n < 2:
        return 0.0
    x, y = float(curve.times[key]), float(curve.values[key])
    if kind == V.LINEAR:
        dx = float(curve.times[neighbour]) - x
        return 0.0 if dx == 0.0 else (float(curve.values[neighbour]) - y) / dx
    hx, hy = (curve.handle_left if side == 0 else curve.handle_right)[key]
    dx = x - float(hx)
    return 0.0 if dx == 0.0 else (y - float(hy)) / dx


def _evaluate_segments(curve: "CurveColumns", tau: np.ndarray) -> np.ndarray:
    """General path: any mix of interpolations, constant outside the key range."""
    times, values = curve.times, curve.values
    n = len(curve)
    fi = np.interp(tau, times, np.arange(n, dtype=np.float64))
    seg = np.minimum(np.nan_to_num(fi).astype(np.intp), n - 2)
    # np.interp can round a time just below a key up to the key's index.
    seg -= times[seg] > tau
    np.maximum(seg, 0, out=seg)
    out = evaluate_segments(curve, tau, seg)
    out[tau <= times[0]] = values[0]
    out[tau >= times[-1]] = values[-1]
    return out


def evaluate_segments(columns, tau: np.ndarray, seg: np.ndarray, polynomials=None) -> np.ndarray:
    """Values at (m,) times ``tau`` of the (m,) segments starting at keys ``seg``.

    ``columns`` is a Curve or any object with its key columns (``times``, ``values``,
    ``handle_left``, ``handle_right``, ``interp``, ``easing``, ``back``, ``amplitude``, ``period_s``),
    e.g. several curves' keys concatenated; each ``seg`` must have a next key and
    ``times[seg] <= tau <= times[seg + 1]``. A time exactly on ``times[seg]`` gives that key's value.
    ``polynomials`` may give every segment's ``segment_polynomials`` precomputed ((4, n-1) each),
    for callers that evaluate the same keys at many single times. Returns (m,) float64.
    """
    times, values = columns.times, columns.values
    t0, v0 = times[seg], values[seg]
    out = np.empty(tau.shape[0])
    kind_of = columns.interp[seg]
    for kind in np.flatnonzero(np.bincount(kind_of, minlength=1)):  # (np.unique would import numpy.ma)
        sel = np.flatnonzero(kind_of == kind)
        if kind == V.CONSTANT:
            out[sel] = v0[sel]
            continue
        i = seg[sel]
        duration = times[i + 1] - times[i]
        time = tau[sel] - t0[sel]
        change = values[i + 1] - values[i]
        if kind == V.LINEAR:
            out[sel] = change * time / duration + v0[sel]
        elif kind == V.BEZIER:
            if polynomials is None:
                cx, cy = segment_polynomials(times, values, columns.handle_left, columns.handle_right, seg=i)
            else:
                cx, cy = polynomials[0][:, i], polynomials[1][:, i]
            local = np.clip(tau[sel], times[i], times[i + 1])
            out[sel] = horner(cy, solve_s(cx, local, times[i + 1]))
        else:
            out[sel] = _ease_segments(columns, kind, i, time / duration, v0[sel], change, duration)
    hit = tau == t0
    out[hit] = v0[hit]
    return out


def _ease_segments(columns, kind, i, t01, begin, change, duration):
    """Easing of one interpolation kind on samples in the segments ``i``."""
    result = np.empty(i.shape[0])
    easing_of = columns.easing[i]
    for easing in np.flatnonzero(np.bincount(easing_of, minlength=1)):
        part = np.flatnonzero(easing_of == easing)
        k = i[part]
        result[part] = ease(int(kind), int(easing), t01[part], begin[part], change[part],
                            back=columns.back[k], amplitude=columns.amplitude[k],
                            period=columns.period_s[k] / duration[part])
    return result


__all__ = ["BOUNDARY_ULPS", "DEFAULT_FPS", "KEY_SNAP_FRAMES", "cycle_time", "dense_sampler", "evaluate_segments", "extrapolation_slope",
           "sample_curve", "seam_tolerance", "snap_seconds", "snap_to_keys"]
