"""A plain, scalar reference evaluator of F-curves: the semantics, written to be read, not to be fast.

It follows Blender 3.4's ``fcurve_eval_keyframes`` (and three.js's ``Interpolant``) step by step,
one time at a time, on Python floats:

1. outside the keys, a cycling side maps the time into the key range (the Cycles modifier's
   ``fcm_cycles_time``: ``cycle`` repeats, ``cycle_offset`` repeats and adds the rise of one
   period per cycle, ``ping_pong`` mirrors every other cycle). A time a whole number of periods
   from the cycling end is on the seam (Blender's ``cyct == 0.0f``): exactly, up to float64's
   rounding of seconds (``curve_eval.seam_tolerance``), so the cycle count is that whole number
   and the time lands on the end key Blender lands on;
2. one interval search, Blender's ``BKE_fcurve_bezt_binarysearch_index_ex`` with a threshold of
   1e-4 frames (``fps`` converts): a time inside the key range within 1e-4 frames of a key is that
   key's value; otherwise the last key before the time starts the interval;
3. before the first key or after the last: ``constant`` holds the end value, ``linear`` extends
   along the end key (``fcurve_eval_keyframes_extrapolate``);
4. inside, one ``interpolate`` per mode of the interval's first key: constant, linear, Bezier
   (Blender's handle correction, then x(s) = t solved by bisection, then y(s)) or an easing
   (:func:`animeditor.core.curves.easing.ease` on one number).

The vectorised code (``curve_eval``, ``bezier_eval``, ``bezier_inverse``, ``packed_curves``) is
tested against this module (``tests/core/test_reference_evaluator.py``). Handles are the curve's
own (derived handles are computed when the curve is built). Nothing here is used by the editor.
"""

from __future__ import annotations

import math

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve_eval import DEFAULT_FPS, KEY_SNAP_FRAMES, seam_tolerance
from animeditor.core.curves.easing import ease

_FLT_EPSILON = 1.1920928955078125e-07  # Blender compares handle heights in float32
_CYCLE_MODES = ("cycle", "cycle_offset", "ping_pong")


def sample(curve, t: float, fps: float = DEFAULT_FPS) -> float:
    """The value of ``curve`` (a Curve, or anything with its columns and settings) at time ``t``
    (seconds) in a document of ``fps`` frames per second (Blender's 1e-4-frame key snap)."""
    return _evaluate(curve, float(t), 0.0, fps)[0]


def sample_range(curve, t: float, time_error: float, fps: float = DEFAULT_FPS) -> tuple[float, float]:
    """(lowest, highest) value at ``t`` when a Bezier interval's x(s) = t is only solvable to within
    ``time_error`` seconds (float64's limit where x'(s) nearly vanishes: there any s whose x(s) rounds
    to t is as right as any other). Other intervals and the extrapolation give (value, value)."""
    return _evaluate(curve, float(t), float(time_error), fps)[1]


def _evaluate(curve, t: float, time_error: float, fps: float) -> tuple[float, tuple[float, float]]:
    n = len(curve)
    if n == 0:
        return 0.0, (0.0, 0.0)
    if n == 1:
        value = math.nan if math.isnan(t) else float(curve.values[0])
        return value, (value, value)
    t, offset = cycle_time(curve, t)
    value, low, high = _keyframes(curve, t, time_error, float(fps))
    return value + offset, (low + offset, high + offset)


def cycle_time(curve, t: float) -> tuple[float, float]:
    """(time inside the key range, value offset) for a time beyond a cycling side; else (t, 0)."""
    times, values = curve.times, curve.values
    first, last = float(times[0]), float(times[-1])
    if t < first and curve.extrapolation_before in _CYCLE_MODES:
        mode, side, home, away = curve.extrapolation_before, -1, first, last
    elif t > last and curve.extrapolation_after in _CYCLE_MODES:
        mode, side, home, away = curve.extrapolation_after, 1, last, first
    else:
        return t, 0.0
    period = last - first
    d = t - home                          # how far past the end, signed
    whole = round(d / period)             # the nearest whole number of periods
    if abs(d - whole * period) <= float(seam_tolerance(t, first, last, float(whole))):
        cycle = float(side * whole)       # on the seam: exactly that many periods
        cyct = 0.0
        rises = float(whole)
    else:
        cycle = side * d / period         # how many periods past it (>= 0)
        cyct = math.fmod(d, period)       # the time into the current cycle (sign of d, as C's fmod)
        rises = float(math.floor(d / period) if side < 0 else math.ceil(d / period))
    offset = 0.0
    if mode == "cycle_offset":
        offset = rises * (float(values[-1]) - float(values[0]))
    if mode == "ping_pong":
        backwards = math.fmod(math.trunc(cycle + 1.0), 2.0) == 1.0
        mapped = home - cyct if backwards else first + cyct
        at_end = away if math.fmod(math.trunc(cycle), 2.0) == 1.0 else home
    else:
        mapped = first + cyct
        at_end = home
    if cyct == 0.0:                       # exactly a whole number of periods away
        mapped = at_end
    if mapped < first:
        mapped += period
    return mapped, offset


def _keyframes(curve, t: float, time_error: float, fps: float) -> tuple[float, float, float]:
    """``fcurve_eval_keyframes`` on a time after the cycle mapping: (value, lowest, highest)."""
    times, values = curve.times, curve.values
    n = len(curve)
    if math.isnan(t):
        return math.nan, math.nan, math.nan
    if t <= float(times[0]) or t >= float(times[-1]):
        before = t <= float(times[0])
        mode = curve.extrapolation_before if before else curve.extrapolation_after
        value = extrapolate(curve, t, 0 if before else n - 1, 1 if before else -1, mode == "linear")
        return value, value, value
    i, exact = key_search(times, t, fps)
    if exact:                             # within 1e-4 frames of key i: its value
        value = float(values[i])
        return value, value, value
    return interpolate_range(curve, i - 1, t, time_error)


def key_search(times, t: float, fps: float) -> tuple[int, bool]:
    """``BKE_fcurve_bezt_binarysearch_index_ex(bezts, frame, n, 0.0001, &exact)`` in frames: (index,
    exact). Exact: key ``index`` is within 1e-4 frames of t. Otherwise ``index`` is the first key
    after t. (Blender compares in float32; here float64, |a - b| <= 1e-4 as its ``IS_EQT``.)"""
    frame = t * fps

    def near(i: int) -> bool:
        return abs(frame - float(times[i]) * fps) <= KEY_SNAP_FRAMES

    n = len(times)
    if near(0):
        return 0, True
    if frame < float(times[0]) * fps:
        return 0, False
    if near(n - 1):
        return n - 1, True
    if frame > float(times[-1]) * fps:
        return n, False
    start, end = 0, n
    for _ in range(2 * n):               # Blender's loop breaker
        if start > end:
            break
        mid = start + (end - start) // 2
        if near(mid):
            return mid, True
        midfra = float(times[mid]) * fps
        if frame > midfra:
            start = mid + 1
        elif frame < midfra:
            end = mid - 1
    return start, False


def interpolate_range(curve, i: int, t: float, time_error: float) -> tuple[float, float, float]:
    """:func:`interpolate`, and for a Bezier interval the lowest and highest value at the times within
    ``time_error`` of t inside the interval: (value, lowest, highest)."""
    value = interpolate(curve, i, t)
    if curve.interp[i] != V.BEZIER or time_error == 0.0:
        return value, value, value
    lo_t = max(t - time_error, float(curve.times[i]))
    hi_t = min(t + time_error, float(curve.times[i + 1]))
    ends = (interpolate(curve, i, lo_t), interpolate(curve, i, hi_t))
    return value, min(value, *ends), max(value, *ends)


def extrapolate(curve, t: float, end: int, towards: int, linear: bool) -> float:
    """``fcurve_eval_keyframes_extrapolate``: the value at ``t`` beyond end key ``end`` (0 or n-1),
    whose neighbour is ``end + towards``. Constant extrapolation and constant end keys hold the end
    value; a linear end key extends towards its neighbour key; any other along its outer handle."""
    x, y = float(curve.times[end]), float(curve.values[end])
    kind = curve.interp[end]
    if not linear or kind == V.CONSTANT:
        return y
    if kind == V.LINEAR:
        dx = float(curve.times[end + towards]) - x
        if dx == 0.0:
            return y
        return y + (float(curve.values[end + towards]) - y) / dx * (t - x)
    handle = curve.handle_left[end] if towards > 0 else curve.handle_right[end]
    dx = x - float(handle[0])
    if dx == 0.0:
        return y
    return y + (y - float(handle[1])) / dx * (t - x)


def interpolate(curve, i: int, t: float) -> float:
    """The value at ``t`` in the interval from key i to key i + 1 (times[i] <= t <= times[i+1])."""
    t0, t1 = float(curve.times[i]), float(curve.times[i + 1])
    v0, v1 = float(curve.values[i]), float(curve.values[i + 1])
    if t == t0:
        return v0
    kind = int(curve.interp[i])
    if kind == V.CONSTANT:
        return v0
    if kind == V.LINEAR:
        return v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    if kind == V.BEZIER:
        return bezier(curve, i, t)
    duration = t1 - t0
    return float(ease(kind, int(curve.easing[i]), (t - t0) / duration, v0, v1 - v0,
                      back=float(curve.back[i]), amplitude=float(curve.amplitude[i]),
                      period=float(curve.period_s[i]) / duration))


def bezier_points(curve, i: int) -> tuple[tuple[float, float], ...]:
    """The four control points of Bezier interval i after ``BKE_fcurve_correct_bezpart``: a handle
    reaching past the other key in time is shortened (direction kept) to end at that key's time."""
    p0 = (float(curve.times[i]), float(curve.values[i]))
    p3 = (float(curve.times[i + 1]), float(curve.values[i + 1]))
    p1 = (float(curve.handle_right[i][0]), float(curve.handle_right[i][1]))
    p2 = (float(curve.handle_left[i + 1][0]), float(curve.handle_left[i + 1][1]))
    length = p3[0] - p0[0]
    reach1, reach2 = abs(p0[0] - p1[0]), abs(p3[0] - p2[0])
    if reach1 > length:
        f = length / reach1
        p1 = (p0[0] - f * (p0[0] - p1[0]), p0[1] - f * (p0[1] - p1[1]))
    if reach2 > length:
        f = length / reach2
        p2 = (p3[0] - f * (p3[0] - p2[0]), p3[1] - f * (p3[1] - p2[1]))
    return p0, p1, p2, p3


def bezier(curve, i: int, t: float) -> float:
    """Bezier interval i at time t: y(s) where x(s) = t."""
    y0, y3 = float(curve.values[i]), float(curve.values[i + 1])
    y1, y2 = float(curve.handle_right[i][1]), float(curve.handle_left[i + 1][1])
    if abs(y0 - y3) < _FLT_EPSILON and abs(y1 - y2) < _FLT_EPSILON and abs(y2 - y3) < _FLT_EPSILON:
        return y0                         # Blender: a flat interval (tested before the correction)
    (x0, y0), (x1, y1), (x2, y2), (x3, y3) = bezier_points(curve, i)
    s = solve_x(x0, x1, x2, x3, t)
    return cubic(y0, y1, y2, y3, s)


def cubic(q0: float, q1: float, q2: float, q3: float, s: float) -> float:
    """A cubic Bezier coordinate at parameter s (Bernstein form)."""
    r = 1.0 - s
    return r * r * r * q0 + 3.0 * r * r * s * q1 + 3.0 * r * s * s * q2 + s * s * s * q3


def solve_x(x0: float, x1: float, x2: float, x3: float, t: float) -> float:
    """s in [0, 1] with x(s) = t, for a corrected (so non-decreasing) x, by bisection to 1e-17.

    x(s) - t is evaluated from the nearer end of the interval: as a polynomial in s from x0 for
    s <= 1/2, in r = 1 - s (exact there) from x3 beyond, so a root next to a key where x' vanishes
    (a handle of zero length) keeps full precision."""
    a1, a2, a3 = 3.0 * (x1 - x0), 3.0 * (x0 - 2.0 * x1 + x2), x3 - x0 + 3.0 * (x1 - x2)
    b1, b2, b3 = 3.0 * (x2 - x3), 3.0 * (x3 - 2.0 * x2 + x1), x0 - x3 + 3.0 * (x2 - x1)

    def x_minus_t(s: float) -> float:
        if s <= 0.5:
            return (x0 - t) + s * (a1 + s * (a2 + s * a3))
        r = 1.0 - s
        return (x3 - t) + r * (b1 + r * (b2 + r * b3))

    if t <= x0:
        return 0.0
    if t >= x3:
        return 1.0
    lo, hi = 0.0, 1.0
    while hi - lo > 1e-17:                # 57 halvings; near s = 1 the floats run out first
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:        # no float64 between them
            break
        f = x_minus_t(mid)
        if f == 0.0:
            return mid
        if f < 0.0:
            lo = mid
        else:
            hi = mid
    return lo if abs(x_minus_t(lo)) <= abs(x_minus_t(hi)) else hi


def sample_many(curve, times, fps: float = DEFAULT_FPS) -> list[float]:
    """:func:`sample` at each of ``times``."""
    return [sample(curve, float(t), fps) for t in times]


__all__ = ["bezier", "bezier_points", "cycle_time", "extrapolate", "interpolate", "interpolate_range", "key_search",
           "sample", "sample_many",
           "sample_range", "solve_x"]
