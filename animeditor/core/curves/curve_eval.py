"""Vectorised evaluation of F-curves with Blender 3.4's semantics (``fcurve_eval_keyframes``).

The key whose segment contains a time governs it with its ``interp``: constant, linear, Bezier
(:mod:`animeditor.core.curves.bezier_eval`) or one of Blender's easings (:mod:`animeditor.core.curves.easing`).
Outside the keys, ``constant``/``linear`` extrapolation follow ``fcurve_eval_keyframes_extrapolate``
and ``cycle``/``cycle_offset``/``ping_pong`` follow the Cycles modifier (``fcm_cycles_time``, modes
REPEAT / REPEAT_OFFSET / MIRROR, infinite count) for each side independently.

Blender evaluates in 32-bit floats and snaps times within 1e-4 frames of a key to the key; we
evaluate the same formulas in float64 without the snap (values agree to float32 rounding).

The functions take a curve's columns, not the :class:`~animeditor.core.curves.curve.Curve` class:
any object with ``times``, ``values``, ``handle_left``, ``handle_right``, ``interp``, ``easing``,
``back``, ``amplitude``, ``period_s``, ``extrapolation_before``/``extrapolation_after`` and a length
(a Curve is one). This module does not import ``curve``; ``Curve.sample`` calls into it.
"""

from __future__ import annotations

from typing import Protocol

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
# Below this many samples per segment, building a Bezier table costs more than it saves; and a
# table is never allowed more nodes than a quarter of the samples it is built for.
_TABLE_SAMPLES_PER_SEGMENT = 64
_TABLE_NODES_PER_SAMPLE = 0.25
# Tables of the last few all-Bezier curves sampled densely (curves are immutable values, and the
# same curve is typically sampled again: playback, redraw). Entries hold the curve itself, so an
# id is never reused while its entry lives.
_TABLES: dict[int, tuple[object, BezierTable]] = {}
_TABLES_KEPT = 4


def sample_curve(curve: "CurveColumns", t: np.ndarray) -> np.ndarray:
    """Values of ``curve`` at (m,) times in seconds, in any order. Returns (m,) float64.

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
    if offset is not None:
        out += offset
    return out


def cycle_time(curve: "CurveColumns", t: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """Blender's Cycles modifier time mapping. Returns (times inside the key range where a side
    cycles, (m,) value offsets for ``cycle_offset`` or None)."""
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
        cycle = side * d / period
        cyct = np.fmod(d, period)  # C fmod: sign of the dividend
        if mode == "cycle_offset":
            k = np.floor(d / period) if side < 0 else np.ceil(d / period)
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


def _evaluate_keys(curve: "CurveColumns", tau: np.ndarray) -> np.ndarray:
    """Keyframe evaluation with constant/linear extrapolation (``fcurve_eval_keyframes``)."""
    times, values = curve.times, curve.values
    kinds = curve.interp[:-1]
    if (kinds == V.LINEAR).all():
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


__all__ = ["cycle_time", "evaluate_segments", "extrapolation_slope", "sample_curve"]
