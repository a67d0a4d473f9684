"""The exact piecewise structure of an F-curve over a time range, as glTF export needs it.

A glTF sampler holds keys of one interpolation: STEP (piecewise constant), LINEAR or CUBICSPLINE
(cubic Hermite in time). An F-curve over the export range splits at its key times (and at the
copies of them that cycle extrapolation makes, and at the middle of polynomial in-out easings) into
pieces that are each a polynomial of degree 0, 1 or 3 in time, or something else:

- ``constant`` segments and constant extrapolation: degree 0;
- ``linear`` segments and linear extrapolation: degree 1;
- ``bezier`` segments whose handles sit at exactly 1/3 and 2/3 of the segment in time (so x(s) is
  linear in s and y a cubic in time), and ``quad``/``cubic`` easings: degree 3;
- everything else (other easings, Bezier segments with other handle lengths): degree -1, sampled.

Each piece carries its values and time derivatives at both ends, fitted from samples of the curve
inside the piece (so one-sided limits at jumps come out right) and checked against the curve at
more interior points: a piece only keeps its degree when the polynomial reproduces the curve.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve
from animeditor.core.curves.curve_eval import DEFAULT_FPS, cycle_time, dense_sampler
from animeditor.core.curves.easing import resolve_easing

OTHER = -1
# Interior points where a piece's polynomial is fitted, and where it is checked.
_FIT_S = np.array([0.125, 0.375, 0.625, 0.875])
_CHECK_S = np.array([1 / 16, 2 / 16, 3 / 16, 5 / 16, 7 / 16, 9 / 16, 11 / 16, 13 / 16, 15 / 16])
# A polynomial reproduces a curve when it agrees to this, relative to the curve's magnitude.
EXACT_RTOL = 1e-9
# Handles within this fraction of the segment's duration of 1/3 and 2/3 count as uniform.
_UNIFORM_RTOL = 1e-9
_MAX_BREAKS = 2_000_000
# A one-sided limit differing from the value by more than this (relative) is a jump.
_JUMP_RTOL = 1e-6

# Value and derivative (in s) at s = 0 and s = 1 of the cubic through (_FIT_S, y): rows of a matrix
# applied to the four samples (Lagrange interpolation on fixed nodes).
_VANDER = np.vander(_FIT_S, 4, increasing=True)
_COEFFS = np.linalg.inv(_VANDER)                     # (4 coefficients, 4 samples)
_AT0 = _COEFFS[0]
_AT1 = _COEFFS.sum(axis=0)
_D0 = _COEFFS[1]
_D1 = _COEFFS[1] + 2.0 * _COEFFS[2] + 3.0 * _COEFFS[3]


@dataclass(frozen=True, slots=True, eq=False)
class Pieces:
    """A function of time with c components over ``[breaks[0], breaks[-1]]``, split into k pieces.

    ``breaks`` (k+1,) seconds, strictly increasing; ``degree`` (k,) int: 0, 1, 3 (a polynomial of at
    most that degree in time) or -1 (anything else); ``v0``/``v1`` (k, c) values at the start (limit
    from the right) and end (limit from the left) of each piece; ``d0``/``d1`` (k, c) time
    derivatives there (value per second; meaningful where degree >= 0). ``truth(times (m,)) -> (m, c)``
    evaluates the function itself (the animation model).
    """

    breaks: np.ndarray
    degree: np.ndarray
    v0: np.ndarray
    v1: np.ndarray
    d0: np.ndarray
    d1: np.ndarray
    truth: Callable[[np.ndarray], np.ndarray]

    @property
    def count(self) -> int:
        return self.degree.shape[0]

    @property
    def width(self) -> int:
        return self.v0.shape[1]


def hermite(v0, d0, v1, d1, h, s):
    """Cubic Hermite at s in [0, 1] of a piece h seconds long; arrays broadcast. Returns values."""
    s2 = s * s
    s3 = s2 * s
    return ((2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * h * d0 + (3 * s2 - 2 * s3) * v1
            + (s3 - s2) * h * d1)


def hermite_slope(v0, d0, v1, d1, h, s):
    """Time derivative of :func:`hermite` at s."""
    s2 = s * s
    return ((6 * s2 - 6 * s) * v0 / h + (3 * s2 - 4 * s + 1) * d0 + (6 * s - 6 * s2) * v1 / h
            + (3 * s2 - 2 * s) * d1)


def constant_pieces(values, t0: float, t1: float) -> Pieces:
    """One degree-0 piece holding ``values`` (c,) over [t0, t1]."""
    v = np.asarray(values, dtype=np.float64).reshape(1, -1)
    zero = np.zeros_like(v)

    def truth(times):
        return np.repeat(v, np.asarray(times).shape[0], axis=0)

    return Pieces(np.array([t0, t1], dtype=np.float64), np.zeros(1, dtype=np.int8), v, v.copy(), zero, zero, truth)


# ---------------------------------------------------------------------------- breaks of a curve
def _home_breaks(curve: Curve) -> np.ndarray:
    """Key times, plus the middles of polynomial in-out easing segments (where the formula changes)."""
    x = curve.times
    kinds = curve.interp[:-1]
    extra = [0.5 * (x[i] + x[i + 1]) for i in np.flatnonzero((kinds == V.QUAD) | (kinds == V.CUBIC)).tolist()
             if resolve_easing(int(kinds[i]), int(curve.easing[i])) == V.EASE_IN_OUT]
    return np.union1d(x, np.array(extra, dtype=np.float64)) if extra else np.array(x, dtype=np.float64)


def _cycle_copies(home: np.ndarray, mode: str, side: int, t0: float, t1: float) -> list[np.ndarray]:
    """Copies of the home breaks in the cycles of one side that reach into [t0, t1]."""
    x0, x1 = float(home[0]), float(home[-1])
    period = x1 - x0
    if side > 0:
        reach = t1 - x1
    else:
        reach = x0 - t0
    if reach <= 0.0 or period <= 0.0:
        return []
    cycles = int(np.ceil(reach / period))
    if cycles * home.shape[0] > _MAX_BREAKS:
        raise ValueError(f"cycle extrapolation of a {period:.6g} s curve over [{t0:.6g}, {t1:.6g}] s would need "
                         f"more than {_MAX_BREAKS} keys; shorten the frame range")
    out = []
    forward = home - x0            # offsets into a cycle run forwards
    backward = x1 - home           # ... and mirrored (ping-pong)
    for k in range(1, cycles + 1):
        mirrored = mode == "ping_pong" and k % 2 == 1
        if side > 0:
            start = x1 + (k - 1) * period
            out.append(start + (backward if mirrored else forward))
        else:
            end = x0 - (k - 1) * period
            out.append(end - (forward if mirrored else backward))
    return out


def curve_breaks(curve: Curve, t0: float, t1: float) -> np.ndarray:
    """Times in [t0, t1] where the curve's formula may change, with t0 and t1. Returns (b,) sorted."""
    parts = [np.array([t0, t1], dtype=np.float64)]
    if len(curve) >= 2:
        home = _home_breaks(curve)
        parts.append(home)
        for side, mode in ((-1, curve.extrapolation_before), (1, curve.extrapolation_after)):
            if mode in ("cycle", "cycle_offset", "ping_pong"):
                parts += _cycle_copies(home, mode, side, t0, t1)
    b = np.unique(np.concatenate(parts))
    return b[(b >= t0) & (b <= t1)]


# ---------------------------------------------------------------------------- degrees
def _segment_degrees(curve: Curve) -> np.ndarray:
    """Degree of each key segment (n-1,) by its interpolation and handles."""
    x = curve.times
    d = np.diff(x)
    kinds = curve.interp[:-1]
    out = np.full(kinds.shape[0], OTHER, dtype=np.int8)
    out[kinds == V.CONSTANT] = 0
    out[kinds == V.LINEAR] = 1
    right = curve.handle_right[:-1, 0] - x[:-1]
    left = x[1:] - curve.handle_left[1:, 0]
    uniform = (np.abs(right - d / 3.0) <= _UNIFORM_RTOL * d) & (np.abs(left - d / 3.0) <= _UNIFORM_RTOL * d)
    out[(kinds == V.BEZIER) & uniform] = 3
    out[(kinds == V.QUAD) | (kinds == V.CUBIC)] = 3
    return out


def _piece_degrees(curve: Curve, breaks: np.ndarray) -> np.ndarray:
    """Degree of each piece between consecutive breaks, found by mapping its middle into the keys."""
    k = breaks.shape[0] - 1
    if len(curve) < 2:
        return np.zeros(k, dtype=np.int8)
    mids = 0.5 * (breaks[:-1] + breaks[1:])
    tau, _ = cycle_time(curve, mids)
    x = curve.times
    seg_degree = _segment_degrees(curve)
    seg = np.clip(np.searchsorted(x, tau, side="right") - 1, 0, len(curve) - 2)
    out = seg_degree[seg]
    for side, mode in ((0, curve.extrapolation_before), (1, curve.extrapolation_after)):
        outside = tau < x[0] if side == 0 else tau > x[-1]
        out = np.where(outside, 1 if mode == "linear" else 0, out)
    return out.astype(np.int8)


# ---------------------------------------------------------------------------- fitting
def one_sided(truth: Callable[[np.ndarray], np.ndarray], t: np.ndarray, side: int, h: np.ndarray,
              rotation: bool = False) -> np.ndarray:
    """Values at ``t`` (m,) approached from the right (side +1) or the left (-1), for pieces ``h`` long.

    Where the function is continuous this is its value at t. A jump shows as a difference between
    the value at t and the value extrapolated (linearly, from two points 1e-7 h and 2e-7 h away
    on that side) much larger than the extrapolation's own error: easings that do not quite reach
    their end value (Blender's elastic), the seams of cycle extrapolation. ``rotation``: the values
    are quaternions (w, x, y, z).
    """
    at = truth(t)
    delta = 1e-7 * h
    near = truth(t + side * delta)
    far = truth(t + 2 * side * delta)
    if rotation:  # quaternions: compare like with like (q and -q are one rotation)
        near = near * np.where(np.sum(near * at, axis=1) < 0.0, -1.0, 1.0)[:, None]
        far = far * np.where(np.sum(far * at, axis=1) < 0.0, -1.0, 1.0)[:, None]
    limit = 2.0 * near - far
    if rotation:
        limit = limit / np.linalg.norm(limit, axis=1, keepdims=True)
    scale = np.maximum(1.0, np.abs(at))
    jump = np.abs(limit - at) > _JUMP_RTOL * scale
    return np.where(jump, limit, at)


def fit_pieces(truth: Callable[[np.ndarray], np.ndarray], breaks: np.ndarray, degree: np.ndarray) -> Pieces:
    """Fit every piece's polynomial from interior samples of ``truth`` and check it.

    ``truth(times) -> (m, c)``. The ends of degree -1 pieces take :func:`one_sided` values. A piece
    whose polynomial misses the truth at the check points becomes -1; a
    cubic that is a line (or a line that is flat) is demoted to the lower degree.
    """
    a, b = breaks[:-1], breaks[1:]
    h = b - a
    k = h.shape[0]
    if k and not np.any(degree >= 0):
        # Nothing to fit (every piece is to be sampled): only the ends' one-sided values are needed.
        v0, v1 = one_sided(truth, a, 1, h), one_sided(truth, b, -1, h)
        zero = np.zeros_like(v0)
        return Pieces(breaks, np.full(k, OTHER, dtype=np.int8), v0, v1, zero, zero.copy(), truth)
    fit_t = a[:, None] + h[:, None] * _FIT_S[None, :]
    y = truth(fit_t.reshape(-1)).reshape(k, 4, -1)                       # (k, 4, c)
    c = y.shape[2]
    v0 = np.einsum("j,kjc->kc", _AT0, y)
    v1 = np.einsum("j,kjc->kc", _AT1, y)
    d0 = np.einsum("j,kjc->kc", _D0, y) / h[:, None]
    d1 = np.einsum("j,kjc->kc", _D1, y) / h[:, None]
    deg = degree.astype(np.int8).copy()
    # Degree 1: the line through the samples at s = 1/8 and 7/8; degree 0: their mean.
    line = deg == 1
    slope = (y[:, 3] - y[:, 0]) / (0.75 * h[:, None])
    lv0 = y[:, 0] - slope * 0.125 * h[:, None]
    lv1 = y[:, 3] + slope * 0.125 * h[:, None]
    v0[line], v1[line], d0[line], d1[line] = lv0[line], lv1[line], slope[line], slope[line]
    flat = deg == 0
    mean = y.mean(axis=1)
    v0[flat], v1[flat] = mean[flat], mean[flat]
    d0[flat] = d1[flat] = 0.0

    check_t = a[:, None] + h[:, None] * _CHECK_S[None, :]
    truth_c = truth(check_t.reshape(-1)).reshape(k, -1, c)
    scale = np.maximum(1.0, np.max(np.abs(y), axis=(1, 2)))[:, None, None]
    s = _CHECK_S[None, :, None]
    hh = h[:, None, None]
    model = hermite(v0[:, None], d0[:, None], v1[:, None], d1[:, None], hh, s)
    ok = np.all(np.abs(model - truth_c) <= EXACT_RTOL * scale, axis=(1, 2))
    deg[(deg >= 0) & ~ok] = OTHER
    # Demote: a cubic that is its chord is a line; a line between equal values is constant.
    chord = v0[:, None] + (v1 - v0)[:, None] * s
    is_line = np.all(np.abs(model - chord) <= EXACT_RTOL * scale, axis=(1, 2))
    to_line = (deg == 3) & is_line
    d0[to_line] = d1[to_line] = ((v1 - v0) / h[:, None])[to_line]
    deg[to_line] = 1
    is_flat = np.all(np.abs(v1 - v0) <= EXACT_RTOL * scale[:, 0], axis=1)
    to_flat = (deg == 1) & is_flat
    v1[to_flat] = v0[to_flat]
    d0[to_flat] = d1[to_flat] = 0.0
    deg[to_flat] = 0

    other = deg == OTHER
    if np.any(other):
        v0[other] = one_sided(truth, a[other], 1, h[other])
        v1[other] = one_sided(truth, b[other], -1, h[other])
        d0[other] = d1[other] = 0.0
    return Pieces(breaks, deg, v0, v1, d0, d1, truth)


def curve_pieces(curve: Curve | None, rest: float, t0: float, t1: float, fps: float = DEFAULT_FPS,
                 dense: bool = False) -> Pieces:
    """The pieces of one scalar channel over [t0, t1]: a curve, or its rest value when None. Its
    truth is ``curve.sample`` at ``fps`` (the document's: Blender's 1e-4-frame key snap); ``dense``:
    the truth will be sampled finely (a sampled channel's refinement), so a Bezier curve keeps a
    table (:func:`~animeditor.core.curves.curve_eval.dense_sampler`)."""
    if curve is None or len(curve) == 0:
        return constant_pieces([rest if curve is None else 0.0], t0, t1)
    breaks = curve_breaks(curve, t0, t1)
    sample = dense_sampler(curve, fps) if dense else (lambda t: curve.sample(t, fps))

    def truth(times):
        return sample(np.asarray(times, dtype=np.float64)).reshape(-1, 1)

    return fit_pieces(truth, breaks, _piece_degrees(curve, breaks))


# ---------------------------------------------------------------------------- combining
def split_at(p: Pieces, breaks: np.ndarray) -> Pieces:
    """The same function on finer ``breaks`` (a superset of ``p.breaks`` over the same range)."""
    a, b = breaks[:-1], breaks[1:]
    parent = np.clip(np.searchsorted(p.breaks, a, side="right") - 1, 0, p.count - 1)
    pa, pb = p.breaks[parent], p.breaks[parent + 1]
    ph = (pb - pa)[:, None]
    sa = ((a - pa) / (pb - pa))[:, None]
    sb = ((b - pa) / (pb - pa))[:, None]
    pv0, pv1, pd0, pd1 = p.v0[parent], p.v1[parent], p.d0[parent], p.d1[parent]
    v0 = hermite(pv0, pd0, pv1, pd1, ph, sa)
    v1 = hermite(pv0, pd0, pv1, pd1, ph, sb)
    d0 = hermite_slope(pv0, pd0, pv1, pd1, ph, sa)
    d1 = hermite_slope(pv0, pd0, pv1, pd1, ph, sb)
    deg = p.degree[parent]
    # Exactly at the parent's ends, keep its one-sided values (the fit may differ in the last bits).
    at_start = a == pa
    at_end = b == pb
    v0[at_start], d0[at_start] = pv0[at_start], pd0[at_start]
    v1[at_end], d1[at_end] = pv1[at_end], pd1[at_end]
    # A piece reaching past its parent's end (a break dropped as too close) is no polynomial.
    crosses = b > pb
    deg = np.where(crosses, OTHER, deg).astype(np.int8)
    other = deg == OTHER
    inner_start = other & ~at_start
    inner_end = other & ~at_end
    if np.any(inner_start):
        v0[inner_start] = p.truth(a[inner_start])
    if np.any(inner_end):
        v1[inner_end] = p.truth(b[inner_end])
    flat = deg == 0
    v0[flat] = v1[flat] = pv0[flat]
    return Pieces(breaks, deg, v0, v1, d0, d1, p.truth)


def stack_pieces(parts: list[Pieces], min_gap_s: float = 0.0) -> Pieces:
    """Components side by side on the union of their breaks; a piece's degree is the highest of its
    components' (-1 if any is -1). Breaks closer than ``min_gap_s`` to the previous one are dropped."""
    breaks = np.unique(np.concatenate([p.breaks for p in parts]))
    if min_gap_s > 0.0 and breaks.shape[0] > 2:
        keep = [0]
        for i in range(1, breaks.shape[0] - 1):
            if breaks[i] - breaks[keep[-1]] >= min_gap_s and breaks[-1] - breaks[i] >= min_gap_s:
                keep.append(i)
        keep.append(breaks.shape[0] - 1)
        breaks = breaks[keep]
    split = [split_at(p, breaks) for p in parts]
    degrees = np.stack([s.degree for s in split], axis=1)
    degree = np.where(np.any(degrees == OTHER, axis=1), OTHER, degrees.max(axis=1)).astype(np.int8)

    def truth(times):
        return np.concatenate([p.truth(times) for p in parts], axis=1)

    return Pieces(breaks, degree, np.concatenate([s.v0 for s in split], axis=1),
                  np.concatenate([s.v1 for s in split], axis=1), np.concatenate([s.d0 for s in split], axis=1),
                  np.concatenate([s.d1 for s in split], axis=1), truth)


def level_crossings(truth: Callable[[np.ndarray], np.ndarray], breaks: np.ndarray, levels: np.ndarray,
                    samples_per_piece: int = 64) -> np.ndarray:
    """Times inside the pieces where a scalar function (truth -> (m, 1)) reaches one of ``levels``.

    Each piece is sampled at ``samples_per_piece`` points; every bracket where the function passes
    a level is narrowed by bisection to rounding. (A function that goes past a level and back
    between two samples is missed; the exporter's check of the pieces then samples that piece.)
    """
    a, b = breaks[:-1], breaks[1:]
    s = np.linspace(0.0, 1.0, samples_per_piece + 1)
    t = (a[:, None] + (b - a)[:, None] * s[None, :])
    v = truth(t.reshape(-1))[:, 0].reshape(t.shape)
    out = []
    for level in np.asarray(levels, dtype=np.float64):
        g = v - level
        lo_i, lo_j = np.nonzero((np.sign(g[:, :-1]) * np.sign(g[:, 1:]) < 0.0))
        exact = t[:, 1:-1][g[:, 1:-1] == 0.0]
        out.append(exact)
        if lo_i.size == 0:
            continue
        lo, hi = t[lo_i, lo_j], t[lo_i, lo_j + 1]
        g_lo = g[lo_i, lo_j]
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            g_mid = truth(mid)[:, 0] - level
            left = np.sign(g_mid) == np.sign(g_lo)
            lo = np.where(left, mid, lo)
            g_lo = np.where(left, g_mid, g_lo)
            hi = np.where(left, hi, mid)
            if np.all(hi - lo <= 4.0 * np.spacing(np.maximum(np.abs(hi), 1.0))):
                break
        out.append(hi)
    found = np.unique(np.concatenate(out)) if out else np.zeros(0)
    return found[(found > breaks[0]) & (found < breaks[-1])]


__all__ = ["EXACT_RTOL", "OTHER", "Pieces", "constant_pieces", "curve_breaks", "curve_pieces", "fit_pieces",
           "hermite", "hermite_slope", "level_crossings", "one_sided", "split_at", "stack_pieces"]
