"""Keyframe reduction: a curve's dense keys replaced by the fewest Bezier keys within an error.

The original curve is sampled at every frame and half-frame of its span (the *samples*); the result
is a Bezier curve through some of the samples (keys on whole frames where possible) whose value at
every sample differs from the original by at most the error, measured vertically in the channel's
units (degrees for ``rotation_euler`` channels, whose curves hold radians). Keys outside the span
are kept as they were.

Fitting is Schneider's algorithm ("An algorithm for automatically fitting digitized curves",
Graphics Gems 1990) with aligned handles: every key's tangent is the samples' central slope, a
segment's two handle lengths are the least-squares fit of the cubic to the samples between its keys
(alternated with Newton re-parameterisation so each sample is compared with the curve at its own
time, x(s) = t, as the evaluator solves it), and a segment that misses the error is split at its
worst sample. Splitting top-down from short chunks is followed by a bottom-up pass, as Blender's
Decimate works: a key whose two segments one refitted segment can replace within the error is
removed (the cheapest first, never two neighbours in one round). Handles stay inside their segment
(at most 0.9 of its duration), so Blender's handle correction never changes them and x(s) is
monotone; the result is checked with :meth:`Curve.sample` (any segment that misses is split again).

Everything is vectorised over all segments of all curves at once (flat sample arrays, ``bincount``
sums, per-segment constants gathered with ``np.take``); the bottom-up pass never refits a candidate
whose two segments are unchanged, nor one the top-down pass split. :func:`reduce_segments` is the
generic engine (the rotation tracks' slerp reduction in
``core.mocap`` uses it with its own segment fit).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Iterable, Mapping

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve
from animeditor.core.target import parse_target

_A_MIN, _A_MAX = 0.02, 0.9  # a handle's time extent, as a fraction of its segment's duration
_FIT_ROUNDS = 1  # least-squares / re-parameterisation rounds per segment fit
_NEWTON = 1  # Newton steps per re-parameterisation
_FINAL_NEWTON = 2  # Newton steps before measuring the error (more change no key count: the final check decides)
_CHUNK = 16  # the top-down split starts from segments of at most this many samples
_GROUP_SAMPLES = 40_000  # samples of the channels reduced together
_X_WEIGHT = 1.0  # weight of the time residual in the least-squares fit (normalised units)
SNAP_FRAMES = 1e-4  # a grid time this close (in frames) to a span end is the end itself

# A segment fit: (starts (S,), ends (S,) flat sample indices) -> (params (S, P), error (S,), worst (S,)).
SegmentFit = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class ReduceStats:
    """What a reduction did: keys before and after (in the reduced spans) and the largest error
    found by sampling the result (in the error's own unit: value units, degrees for Euler curves)."""

    keys_before: int
    keys_after: int
    max_error: float
    channels: int = 1

    def merged(self, other: "ReduceStats") -> "ReduceStats":
        return ReduceStats(self.keys_before + other.keys_before, self.keys_after + other.keys_after,
                           max(self.max_error, other.max_error), self.channels + other.channels)

    def describe(self) -> str:
        return (f"{self.channels} channel{'s' if self.channels != 1 else ''}: {self.keys_before} keys -> "
                f"{self.keys_after}, largest error {self.max_error:.6g}")


NO_CHANGE = ReduceStats(0, 0, 0.0, 0)


def is_angle_channel(target: str) -> bool:
    """Whether the curve holds an Euler angle in radians (errors for it are given in degrees)."""
    try:
        return parse_target(target).property == "rotation_euler"
    except ValueError:
        return False


def sample_grid(t_first: float, t_last: float, fps: float) -> tuple[np.ndarray, np.ndarray]:
    """The span's samples: every frame and half-frame strictly inside, plus both ends.

    Returns (times (m,), on_frame (m,) bool: whole frames and the ends, where keys may go first)."""
    h = 0.5 / fps
    snap = SNAP_FRAMES / fps
    j0 = math.ceil((t_first + snap) / h)
    j1 = math.floor((t_last - snap) / h)
    j = np.arange(j0, j1 + 1) if j1 >= j0 else np.zeros(0, dtype=np.int64)
    grid = j * h
    keep = (grid > t_first + snap) & (grid < t_last - snap)
    times = np.concatenate([[t_first], grid[keep], [t_last]])
    on_frame = np.concatenate([[True], (j[keep] % 2) == 0, [True]])
    return times, on_frame


def central_slopes(times: np.ndarray, values: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Per sample, the slope of the line through its two neighbours (one-sided at each channel's
    first and last sample); ``starts``/``ends`` are the channels' first and last flat indices."""
    m = np.zeros_like(values)
    if values.shape[0] < 2:
        return m
    with np.errstate(divide="ignore", invalid="ignore"):
        m[1:-1] = (values[2:] - values[:-2]) / (times[2:] - times[:-2])
        one_sided = (values[1:] - values[:-1]) / (times[1:] - times[:-1])
    single = starts == ends
    m[starts[~single]] = one_sided[starts[~single]]
    m[ends[~single]] = one_sided[ends[~single] - 1]
    m[starts[single]] = 0.0
    return np.nan_to_num(m)


# ----------------------------------------------------------------------------- flat segment layout
def segment_layout(a: np.ndarray, b: np.ndarray):
    """The samples a..b (inclusive) of every segment laid end to end.

    Returns (idx (N,) flat sample indices, sid (N,) segment of each, first (S,) where each starts)."""
    length = b - a + 1
    first = np.cumsum(length) - length
    total = int(length.sum())
    sid = np.repeat(np.arange(a.shape[0]), length)
    idx = np.arange(total) + np.repeat(a - first, length)
    return idx, sid, first


def worst_of(err: np.ndarray, sid: np.ndarray, first: np.ndarray, idx: np.ndarray, count: int):
    """(largest error (S,), flat index of the first sample reaching it (S,)) per segment."""
    if err.shape[0] == 0:
        return np.zeros(count), np.zeros(count, dtype=np.intp)
    top = np.maximum.reduceat(err, first)
    hits = np.flatnonzero(err >= np.take(top, sid))
    at = hits[np.searchsorted(sid[hits], np.arange(count))]
    return top, idx[at]


class BezierSegmentFit:
    """Schneider's least-squares fit of one cubic per segment, all segments at once.

    Samples are flat arrays (all channels end to end): ``times``, ``values``, ``slopes`` (the
    tangent at a sample when it is a key). A segment from sample a to b gets the handles
    (t_a + a1·dt, v_a + a1·dt·m_a) and (t_b − a2·dt, v_b − a2·dt·m_b), dt = t_b − t_a.
    """

    def __init__(self, times: np.ndarray, values: np.ndarray, slopes: np.ndarray, scale: np.ndarray):
        self.times, self.values, self.slopes, self.scale = times, values, slopes, scale

    def __call__(self, a: np.ndarray, b: np.ndarray):
        count = a.shape[0]
        if count == 0:
            return np.zeros((0, 2)), np.zeros(0), np.zeros(0, dtype=np.intp)
        idx, sid, first = segment_layout(a, b)
        T, D = self.times, self.values
        t0 = T[a]
        dt = T[b] - t0
        y0 = D[a]
        Y = self.scale[a]  # normalising value scale (the channel's error): residuals are O(1)
        # Per-sample work uses gathers of per-segment constants (np.take) and in-place arithmetic.
        xt = np.take(T, idx)
        xt -= np.take(t0, sid)
        xt /= np.take(dt, sid)
        yt = np.take(D, idx)
        yt -= np.take(y0, sid)
        yt *= np.take(1.0 / Y, sid)
        m1 = self.slopes[a] * dt / Y  # per segment: the handles' slopes and the end value, normalised
        m2 = self.slopes[b] * dt / Y
        y3 = (D[b] - y0) / Y
        y3s = np.take(y3, sid)
        u = xt.copy()
        w = _X_WEIGHT
        a1 = np.full(count, 1.0 / 3.0)
        a2 = np.full(count, 1.0 / 3.0)
        for _ in range(_FIT_ROUNDS):
            mu = 1.0 - u
            b1 = u * mu
            b2 = b1 * u
            b1 *= mu
            b1 *= 3.0
            b2 *= 3.0  # b1 = 3 u (1-u)^2, b2 = 3 u^2 (1-u)
            b23 = u * u
            b23 *= u
            b23 += b2
            rx = xt - b23
            ry = y3s * b23
            np.subtract(yt, ry, out=ry)
            # m1, m2 are constant per segment: the weighted normal equations from plain sums.
            s11 = np.bincount(sid, b1 * b1, count)
            s12 = np.bincount(sid, b1 * b2, count)
            s22 = np.bincount(sid, b2 * b2, count)
            s1x = np.bincount(sid, b1 * rx, count)
            s1y = np.bincount(sid, b1 * ry, count)
            s2x = np.bincount(sid, b2 * rx, count)
            s2y = np.bincount(sid, b2 * ry, count)
            c11 = s11 * (w + m1 * m1)
            c12 = -s12 * (w + m1 * m2)
            c22 = s22 * (w + m2 * m2)
            x1 = w * s1x + m1 * s1y
            x2 = -(w * s2x + m2 * s2y)
            det = c11 * c22 - c12 * c12
            with np.errstate(divide="ignore", invalid="ignore"):
                s1 = (c22 * x1 - c12 * x2) / det
                s2 = (c11 * x2 - c12 * x1) / det
            bad = ~(np.abs(det) > 1e-12 * np.abs(c11 * c22)) | ~np.isfinite(s1) | ~np.isfinite(s2)
            s1[bad] = 1.0 / 3.0
            s2[bad] = 1.0 / 3.0
            a1 = np.clip(s1, _A_MIN, _A_MAX)
            a2 = np.clip(s2, _A_MIN, _A_MAX)
            final = _ == _FIT_ROUNDS - 1
            u = _reparameterise(u, a1, a2, xt, _NEWTON + (_FINAL_NEWTON if final else 0), sid=sid,
                                converge=final)
        if _FIT_ROUNDS == 0:
            u = _reparameterise(u, a1, a2, xt, _FINAL_NEWTON, sid=sid, converge=True)
        # y(u) = a1 m1 b1 + (y3 - a2 m2) b2 + y3 u^3, the error in normalised units (scaled per segment).
        mu = 1.0 - u
        b1 = u * mu
        b2 = b1 * u
        b1 *= mu
        b1 *= 3.0 * np.take(a1 * m1, sid)
        b2 *= 3.0 * np.take(y3 - a2 * m2, sid)
        y = u * u
        y *= u
        y *= y3s
        y += b1
        y += b2
        y -= yt
        err = np.abs(y, out=y)
        top, worst = worst_of(err, sid, first, idx, count)
        return np.stack([a1, a2], axis=1), top * Y, worst


def _reparameterise(u, a1, a2, xt, steps: int, *, sid: np.ndarray | None = None,
                    converge: bool = False) -> np.ndarray:
    """Newton steps towards x(u) = xt on x(u) = 3 a1 u (1-u)^2 + 3 (1-a2) u^2 (1-u) + u^3 (monotone:
    with both handles at most 0.9 of the segment, x' >= 0.15 everywhere). ``a1``/``a2`` are per
    sample, or per segment with ``sid`` (each sample's segment) given: the power-basis coefficients
    are then computed per segment and gathered. With ``converge`` the steps stop early once no
    sample moves by more than 1e-13 (Newton's convergence is quadratic: the next step would change
    nothing a float64 error measurement sees)."""
    c1 = 3.0 * a1
    c2 = 3.0 * (1.0 - a2) - 2.0 * c1
    c3 = c1 + 3.0 * a2 - 2.0
    d2 = 2.0 * c2
    d3 = 3.0 * c3
    if sid is not None:
        c1, c2, c3, d2, d3 = (np.take(c, sid) for c in (c1, c2, c3, d2, d3))
    u = np.array(u, dtype=float, copy=True)
    x = np.empty_like(u)
    d = np.empty_like(u)
    for _ in range(steps):
        np.multiply(c3, u, out=x)
        x += c2
        x *= u
        x += c1
        x *= u
        x -= xt
        np.multiply(d3, u, out=d)
        d += d2
        d *= u
        d += c1
        x /= d
        u -= x
        np.maximum(u, 0.0, out=u)
        np.minimum(u, 1.0, out=u)
        if converge and x.shape[0] and float(np.abs(x).max()) < 1e-13:
            break
    return u


# ----------------------------------------------------------------------------- the engine
def reduce_segments(fit: SegmentFit, starts: np.ndarray, ends: np.ndarray, tolerance: np.ndarray,
                    on_frame: np.ndarray, *, chunk: int | None = None, merge: bool = True):
    """The fewest keys (flat sample indices) whose segments ``fit`` within ``tolerance``.

    ``starts``/``ends`` (C,) the first and last flat sample of each channel (both always keys);
    ``tolerance`` (n,) the error allowed at each sample's channel; ``on_frame`` (n,) samples keys
    should prefer. Returns (keys (K,) sorted flat indices, params (K, P): row i the parameters of
    the segment starting at key i; rows of channel ends are unused).
    """
    starts = np.asarray(starts, dtype=np.intp)
    ends = np.asarray(ends, dtype=np.intp)
    chunk = _CHUNK if chunk is None else chunk
    # Top-down: chunks first, then split every segment that misses at its worst sample.
    a_list, b_list = [], []
    for s, e in zip(starts.tolist(), ends.tolist()):
        if e <= s:
            continue
        pieces = max(1, -(-(e - s) // chunk))
        cuts = np.unique(np.round(np.linspace(s, e, pieces + 1)).astype(np.intp))
        cuts = _to_frames(cuts, on_frame, s, e)
        a_list.append(cuts[:-1])
        b_list.append(cuts[1:])
    if not a_list:
        return np.unique(np.concatenate([starts, ends])), np.zeros((0, 0))
    a = np.concatenate(a_list)
    b = np.concatenate(b_list)
    missed: list[np.ndarray] = []
    keys_a, keys_b, keys_p = _top_down(fit, a, b, tolerance, on_frame, missed)
    order = np.argsort(keys_a, kind="stable")
    keys_a, keys_b, keys_p = keys_a[order], keys_b[order], keys_p[order]
    if merge:
        # A merge candidate the top-down pass split is a known miss: its fit is not repeated.
        n = np.int64(tolerance.shape[0] + 1)
        known = np.sort(np.concatenate([m.astype(np.int64) for m in missed] + [np.zeros(0, np.int64)]))
        keys_a, keys_b, keys_p = _merge(fit, keys_a, keys_b, keys_p, tolerance, known, n)
    return _as_keys(keys_a, keys_b, keys_p, starts, ends)


def split_segments(fit: SegmentFit, a: np.ndarray, b: np.ndarray, tolerance: np.ndarray, on_frame: np.ndarray):
    """Top-down splitting of the given segments until each fits: (starts, ends, params) sorted."""
    ka, kb, kp = _top_down(fit, np.asarray(a, dtype=np.intp), np.asarray(b, dtype=np.intp), tolerance, on_frame)
    order = np.argsort(ka, kind="stable")
    return ka[order], kb[order], kp[order]


def _to_frames(cuts: np.ndarray, on_frame: np.ndarray, s: int, e: int) -> np.ndarray:
    inner = (cuts > s) & (cuts < e) & ~on_frame[np.clip(cuts, 0, on_frame.shape[0] - 1)]
    cuts = cuts.copy()
    cuts[inner] += 1
    cuts = np.clip(cuts, s, e)
    return np.unique(cuts)


def _top_down(fit, a, b, tolerance, on_frame, missed: list | None = None):
    """Split every segment that misses at (next to) its worst sample until all fit; ``missed``
    collects the codes a·(n+1)+b of the segments that missed."""
    done_a, done_b, done_p = [], [], []
    while a.shape[0]:
        params, err, worst = fit(a, b)
        ok = (err <= tolerance[a]) | (b - a <= 1)
        done_a.append(a[ok])
        done_b.append(b[ok])
        done_p.append(params[ok])
        a, b, worst = a[~ok], b[~ok], worst[~ok]
        if missed is not None:
            missed.append(a.astype(np.int64) * (tolerance.shape[0] + 1) + b)
        split = worst.copy()
        off = ~on_frame[split]
        left = np.minimum(split - 1, b - 1)
        right = split + 1
        use_left = off & (left > a) & on_frame[np.maximum(left, 0)]
        use_right = off & ~use_left & (right < b) & on_frame[np.minimum(right, on_frame.shape[0] - 1)]
        split[use_left] = left[use_left]
        split[use_right] = right[use_right]
        split = np.clip(split, a + 1, b - 1)
        a, b = np.concatenate([a, split]), np.concatenate([split, b])
    return np.concatenate(done_a), np.concatenate(done_b), np.concatenate(done_p)


def _merge(fit, sa, sb, sp, tolerance, known_miss=None, code_base=None):
    """Bottom-up: remove keys whose two segments one refitted segment replaces within the error.

    A candidate's fit is kept while both its segments stay as they were (a key not removed only
    because a neighbour was cheaper is tried again next round from the kept fit); ``known_miss``
    (sorted codes a·code_base+b) are segments known not to fit."""
    # Segment i runs sa[i]..sb[i]; key between segments i and i+1 is removable when they touch.
    count = sa.shape[0]
    dirty = np.ones(count, dtype=bool)  # dirty[i]: the key ending segment i needs a try
    have = np.zeros(count, dtype=bool)  # have[i]: c_err/c_par hold the fit of sa[i]..sb[i + 1]
    c_err = np.full(count, np.inf)
    c_par = np.zeros((count, sp.shape[1] if sp.ndim == 2 else 0))
    first_round = True
    while True:
        touching = sb[:-1] == sa[1:]
        cand = np.flatnonzero(touching & dirty[:-1])
        if cand.shape[0] == 0:
            break
        todo = cand[~have[cand]]
        if first_round and known_miss is not None and known_miss.shape[0] and todo.shape[0]:
            code = sa[todo].astype(np.int64) * code_base + sb[todo + 1]
            pos = np.minimum(np.searchsorted(known_miss, code), known_miss.shape[0] - 1)
            miss = known_miss[pos] == code
            c_err[todo[miss]] = np.inf
            have[todo[miss]] = True
            todo = todo[~miss]
        first_round = False
        if todo.shape[0]:
            p_new, e_new, _ = fit(sa[todo], sb[todo + 1])
            if c_par.shape[1] != p_new.shape[1]:
                c_par = np.zeros((count, p_new.shape[1]))
            c_par[todo] = p_new
            c_err[todo] = e_new
            have[todo] = True
        err = c_err[cand]
        ok = err <= tolerance[sa[cand]]
        cost = np.full(count + 1, np.inf)
        cost[cand[ok]] = err[ok]
        # Accept local minima of the cost among the tried keys: never two neighbours at once.
        prev = np.concatenate([[np.inf], cost[:-1]])
        nxt = cost[1:]
        mine = cost[:-1]
        accept_all = np.isfinite(mine) & (mine < prev[:-1]) & (mine <= nxt)
        acc = np.flatnonzero(accept_all)
        new_dirty = np.zeros(count, dtype=bool)
        new_dirty[cand[ok]] = True
        new_dirty[acc] = False
        # The keys next to a removed one see a new neighbour.
        neighbours = np.concatenate([acc - 1, acc + 1])
        neighbours = neighbours[(neighbours >= 0) & (neighbours < count)]
        new_dirty[neighbours] = True
        have[neighbours] = False
        sb = sb.copy()
        sp = sp.copy()
        sb[acc] = sb[acc + 1]
        sp[acc] = c_par[acc]
        new_dirty[acc] = new_dirty[acc] | new_dirty[acc + 1]
        have[acc] = False
        keep = np.ones(count, dtype=bool)
        keep[acc + 1] = False
        sa, sb, sp, dirty = sa[keep], sb[keep], sp[keep], new_dirty[keep]
        have, c_err, c_par = have[keep], c_err[keep], c_par[keep]
        count = sa.shape[0]
    return sa, sb, sp


def _as_keys(sa, sb, sp, starts, ends):
    keys = np.unique(np.concatenate([sa, sb, starts, ends]))
    params = np.zeros((keys.shape[0], sp.shape[1] if sp.ndim == 2 else 0))
    if sa.shape[0]:
        params[np.searchsorted(keys, sa)] = sp
    return keys, params


# ----------------------------------------------------------------------------- curves
@dataclass(frozen=True)
class _Span:
    curve_id: str
    curve: Curve
    first: int  # key positions of the span's ends in the curve
    last: int
    tol: float  # in the curve's stored units
    unit: float  # stored units per report unit (radians per degree for Euler curves)
    times: np.ndarray
    on_frame: np.ndarray
    fps: float


def reduce_curves(curves: Mapping[str, Curve], error, *, fps: float,
                  key_ids: Mapping[str, Iterable[str]] | None = None,
                  check: bool = True) -> tuple[dict[str, Curve], ReduceStats]:
    """Reduce every curve (or, with ``key_ids``, each curve's span from its first to its last
    listed key) to the fewest Bezier keys within ``error`` at every frame and half-frame.

    ``error`` is one number or a mapping from curve id to a number, in the channel's units
    (degrees for Euler angle curves). Curves with fewer than three keys in the span are left out
    of the result. Returns (new curves by id, stats: keys before/after in the spans, the largest
    error measured with :meth:`Curve.sample`)."""
    if not fps > 0:
        raise ValueError(f"fps must be > 0; got {fps!r}")
    spans = []
    for cid, curve in curves.items():
        e = float(error[cid] if isinstance(error, Mapping) else error)
        if not (e >= 0 and math.isfinite(e)):
            raise ValueError(f"curve {curve.target!r}: the error must be a finite number >= 0; got {e!r}")
        n = len(curve)
        if key_ids is not None:
            chosen = [curve.index_of(k) for k in key_ids.get(cid, ())]
            if not chosen:
                continue
            first, last = min(chosen), max(chosen)
        else:
            first, last = 0, n - 1
        if last - first < 2:
            continue
        unit = math.pi / 180.0 if is_angle_channel(curve.target) else 1.0
        times, on_frame = sample_grid(float(curve.times[first]), float(curve.times[last]), fps)
        spans.append(_Span(cid, curve, first, last, e * unit, unit, times, on_frame, fps))
    if not spans:
        return {}, NO_CHANGE
    out: dict[str, Curve] = {}
    stats = NO_CHANGE
    # Channels go through the engine in groups of about _GROUP_SAMPLES samples: all of a group's
    # segments at once, small enough for its arrays to stay in cache.
    group: list[_Span] = []
    size = 0
    for span in spans + [None]:
        if span is None or (group and size + span.times.shape[0] > _GROUP_SAMPLES):
            part, part_stats = _reduce_group(group, fps, check)
            out.update(part)
            stats = stats.merged(part_stats) if stats.channels else part_stats
            group, size = [], 0
        if span is not None:
            group.append(span)
            size += span.times.shape[0]
    return out, stats


def _original_samples(curve: Curve, times: np.ndarray, fps: float) -> np.ndarray:
    """``curve.sample(times, fps)``, evaluating only the times that are not on a key (a time within
    1e-4 frames of a key inside the key range is that key's value, Blender's rule)."""
    out = np.empty(times.shape[0])
    pos = np.clip(np.searchsorted(curve.times, times), 0, len(curve) - 1)
    lower = np.maximum(pos - 1, 0)
    nearer = np.where(np.abs(curve.times[lower] - times) < np.abs(curve.times[pos] - times), lower, pos)
    on_key = np.abs(curve.times[nearer] - times) <= 0.5 * SNAP_FRAMES / fps
    out[on_key] = curve.values[nearer[on_key]]
    rest = ~on_key
    if rest.any():
        out[rest] = curve.sample(times[rest], fps)
    return out


def _reduce_group(spans: list[_Span], fps: float, check: bool) -> tuple[dict[str, Curve], ReduceStats]:
    T = np.concatenate([s.times for s in spans])
    D = np.concatenate([_original_samples(s.curve, s.times, fps) for s in spans])
    sizes = np.array([s.times.shape[0] for s in spans])
    starts = np.cumsum(sizes) - sizes
    ends = starts + sizes - 1
    tol = np.repeat([s.tol for s in spans], sizes)
    scale = np.repeat([max(s.tol, 1e-9 * max(1.0, float(np.ptp(s.curve.values)))) for s in spans], sizes)
    on_frame = np.concatenate([s.on_frame for s in spans])
    M = central_slopes(T, D, starts, ends)
    fit = BezierSegmentFit(T, D, M, scale)
    keys, params = reduce_segments(fit, starts, ends, tol, on_frame)
    out: dict[str, Curve] = {}
    stats = NO_CHANGE
    for c, span in enumerate(spans):
        for _attempt in range(8):
            lo, hi = np.searchsorted(keys, [starts[c], ends[c]])
            k = keys[lo:hi + 1]
            p = params[lo:hi + 1]
            new = _build(span, T, D, M, k, p)
            worst_err = 0.0
            if not check:
                break
            got = _original_samples(new, span.times, fps)  # Curve.sample, skipping the times on keys
            miss = np.abs(got - D[starts[c]:ends[c] + 1])
            worst_err = float(miss.max()) if miss.size else 0.0
            if worst_err <= span.tol * (1 + 1e-9) + 1e-12:
                break
            # A segment the evaluator sees differently from the fit (rare): split it again.
            bad_samples = starts[c] + np.flatnonzero(miss > span.tol)
            seg = np.unique(np.searchsorted(k, bad_samples, side="right") - 1)
            seg = seg[seg < k.shape[0] - 1]
            sa, sb, sp = split_segments(fit, k[seg], k[seg + 1], tol * 0.5, on_frame)
            keep = ~np.isin(np.arange(k.shape[0] - 1), seg)
            seg_a = np.concatenate([k[:-1][keep], sa])
            seg_b = np.concatenate([k[1:][keep], sb])
            seg_p = np.concatenate([p[:-1][keep], sp])
            order = np.argsort(seg_a)
            nk, np_ = _as_keys(seg_a[order], seg_b[order], seg_p[order], starts[c:c + 1], ends[c:c + 1])
            keys = np.concatenate([keys[:lo], nk, keys[hi + 1:]])
            params = np.concatenate([params[:lo], np_, params[hi + 1:]])
        out[span.curve_id] = new
        one = ReduceStats(span.last - span.first + 1, int(k.shape[0]), worst_err / span.unit)
        stats = stats.merged(one) if stats.channels else one
    return out, stats


def reduce_curve(curve: Curve, error: float, *, fps: float, key_ids: Iterable[str] | None = None) -> tuple[Curve, ReduceStats]:
    """One curve reduced (see :func:`reduce_curves`); a curve with too few keys comes back as it was."""
    result, stats = reduce_curves({"c": curve}, error, fps=fps,
                                  key_ids=None if key_ids is None else {"c": list(key_ids)})
    return result.get("c", curve), stats


def _build(span: _Span, T, D, M, k: np.ndarray, p: np.ndarray) -> Curve:
    """The curve with the span's keys replaced by keys at samples ``k`` with segment params ``p``."""
    curve = span.curve
    n = k.shape[0]
    t, v, m = T[k], D[k], M[k]
    dt = np.diff(t)
    hl = np.stack([t, v], axis=1)
    hr = hl.copy()
    a1, a2 = p[:-1, 0], p[:-1, 1]
    hr[:-1, 0] = t[:-1] + a1 * dt
    hr[:-1, 1] = v[:-1] + a1 * dt * m[:-1]
    hl[1:, 0] = t[1:] - a2 * dt
    hl[1:, 1] = v[1:] - a2 * dt * m[1:]
    # The span's outer handles: mirrored at the curve's own ends, the old ones inside the curve.
    hl[0] = (t[0] - a1[0] * dt[0], v[0] - a1[0] * dt[0] * m[0])
    hr[-1] = (t[-1] + a2[-1] * dt[-1], v[-1] + a2[-1] * dt[-1] * m[-1])
    tl = np.full(n, V.H_ALIGNED, dtype=np.int8)
    tr = tl.copy()
    first, last = span.first, span.last
    if first > 0:
        hl[0] = curve.handle_left[first]
        tl[0] = tr[0] = V.H_FREE
    if last < len(curve) - 1:
        hr[-1] = curve.handle_right[last]
        tl[-1] = tr[-1] = V.H_FREE
    # Ids: a key on an old key's time keeps that key's id.
    old_t = curve.times[first:last + 1]
    old_ids = curve.key_ids[first:last + 1]
    pos = np.clip(np.searchsorted(old_t, t), 0, old_t.shape[0] - 1)
    best = pos.copy()
    lower = np.clip(pos - 1, 0, old_t.shape[0] - 1)
    closer = np.abs(old_t[lower] - t) < np.abs(old_t[pos] - t)
    best[closer] = lower[closer]
    close = np.abs(old_t[best] - t) <= 0.5 * SNAP_FRAMES / span.fps
    # ``best`` never decreases along the keys: of several keys near one old key the first takes its id.
    close_at = np.flatnonzero(close)
    takes = np.zeros(n, dtype=bool)
    takes[close_at[np.concatenate([[True], best[close_at[1:]] != best[close_at[:-1]]])] if close_at.size else close_at] = True
    ids = [None] * n
    for j in np.flatnonzero(takes).tolist():
        ids[j] = old_ids[best[j]]
    fresh = np.flatnonzero(~takes).tolist()
    if fresh:
        taken = set(curve.key_ids)
        counter = 0
        for j in fresh:
            while f"r{counter}" in taken:
                counter += 1
            ids[j] = f"r{counter}"
            taken.add(ids[j])
    # The end keys are the span's own (same times and values).
    ids[0], ids[-1] = curve.key_ids[first], curve.key_ids[last]
    t[close] = old_t[best[close]]
    t[0], t[-1] = curve.times[first], curve.times[last]

    def col(name, mid):
        old = np.asarray(getattr(curve, name))
        return np.concatenate([old[:first], mid, old[last + 1:]])

    interp = np.full(n, V.BEZIER, dtype=np.int8)
    interp[-1] = curve.interp[last]
    easing = np.full(n, V.EASE_AUTO, dtype=np.int8)
    easing[-1] = curve.easing[last]
    cols = dict(
        key_ids=list(curve.key_ids[:first]) + ids + list(curve.key_ids[last + 1:]),
        times=col("times", t), values=col("values", v),
        handle_left=col("handle_left", hl), handle_right=col("handle_right", hr),
        handle_left_type=col("handle_left_type", tl), handle_right_type=col("handle_right_type", tr),
        interp=col("interp", interp), easing=col("easing", easing),
        back=col("back", np.full(n, V.DEFAULT_BACK)), amplitude=col("amplitude", np.full(n, V.DEFAULT_AMPLITUDE)),
        period_s=col("period_s", np.full(n, V.DEFAULT_PERIOD_S)),
    )
    cols["back"][first + n - 1] = curve.back[last]
    cols["amplitude"][first + n - 1] = curve.amplitude[last]
    cols["period_s"][first + n - 1] = curve.period_s[last]
    return curve.replace(**cols)


__all__ = ["BezierSegmentFit", "NO_CHANGE", "ReduceStats", "central_slopes", "is_angle_channel", "reduce_curve",
           "reduce_curves", "reduce_segments", "sample_grid", "segment_layout", "split_segments", "worst_of"]
