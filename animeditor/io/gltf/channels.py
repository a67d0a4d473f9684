"""glTF sampler keys for an animated channel: exact where glTF can say it, sampled where it cannot.

A channel arrives as :class:`~animeditor.io.gltf.pieces.Pieces` (polynomial degree per piece).
The sampler takes the simplest interpolation that the channel's kind allows and that covers every
piece: STEP for degree 0, LINEAR for degree <= 1, CUBICSPLINE for degree <= 3 (tangents are the
pieces' one-sided time derivatives). Any other piece makes the sampler LINEAR and is sampled on the
frame grid, refined (2×, 4×, ... the frame rate) piece by piece until linear interpolation (slerp
for rotations) between the samples stays within the tolerance at the quarter points of every
interval; pieces that are exactly linear keep just their two ends.

A value that jumps inside a LINEAR or CUBICSPLINE sampler (a constant key next to moving keys, the
seam of a cycle) becomes two keys ``JUMP_WIDTH_S`` apart. Every fit is then measured against the
model at the quarter points of every key interval using the float32 values the file holds.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.interpolation import SLERP_NLERP_THRESHOLD_RAD, nlerp, slerp, slerp_frame
from animeditor.io.gltf.pieces import EXACT_RTOL, OTHER, Pieces, hermite

STEP, LINEAR, CUBICSPLINE = "STEP", "LINEAR", "CUBICSPLINE"
_CAPABILITY = {STEP: 0, LINEAR: 1, CUBICSPLINE: 3}
SAMPLE_TOLERANCE = 5e-5       # units of the channel (m, rad, weight): half the 1e-4 promised (float32 adds ~1e-7)
MAX_REFINEMENT = 8            # at most 2**8 samples per frame
JUMP_WIDTH_S = 1e-5
_CHECK_FRACTIONS = np.array([0.25, 0.5, 0.75])


@dataclass(frozen=True, slots=True, eq=False)
class SamplerKeys:
    """The keys of one glTF animation sampler.

    ``times`` (k,) seconds strictly increasing (also as float32); ``values`` (k, c); for CUBICSPLINE
    ``in_tangents``/``out_tangents`` (k, c) in value per second (else None). ``rotation``: the
    values are unit quaternions (x, y, z, w after :func:`to_gltf_order`; (w, x, y, z) here),
    LINEAR means slerp and CUBICSPLINE results are normalised.
    """

    interpolation: str
    times: np.ndarray
    values: np.ndarray
    in_tangents: np.ndarray | None = None
    out_tangents: np.ndarray | None = None
    rotation: bool = False

    @property
    def count(self) -> int:
        return self.times.shape[0]


@dataclass(frozen=True, slots=True)
class ChannelFit:
    """How a channel was represented: ``exact`` or ``sampled`` (at up to ``sample_rate_hz``),
    the largest error measured against the model (outside jump windows) and the jumps spread over
    ``JUMP_WIDTH_S``; ``unmet`` when refinement stopped above the tolerance."""

    method: str
    max_error: float
    sample_rate_hz: float = 0.0
    jumps: int = 0
    unmet: bool = False


class MemoTruth:
    """A model function of time that remembers what it was asked: sampling refines on nested grids
    and the error measure checks the very times the refinement checked, so most later calls are
    answered from memory. Called with (m,) times, returns (m, c)."""

    def __init__(self, truth, width: int, seen: tuple[np.ndarray, np.ndarray] | None = None) -> None:
        """``seen``: what ``truth`` already gave, (k,) strictly increasing times and (k, width) values."""
        self._truth = truth
        self._times = np.zeros(0) if seen is None else seen[0]
        self._values = np.zeros((0, width)) if seen is None else seen[1].reshape(-1, width)

    def __call__(self, times) -> np.ndarray:
        t = np.asarray(times, dtype=np.float64).reshape(-1)
        known = self._times
        if known.size:
            at = np.minimum(np.searchsorted(known, t), known.size - 1)
            hit = known[at] == t
        else:
            at, hit = np.zeros(t.shape, dtype=np.intp), np.zeros(t.shape, dtype=bool)
        out = np.empty((t.shape[0], self._values.shape[1]))
        if np.any(hit):
            out[hit] = self._values[at[hit]]
        miss = ~hit
        if np.any(miss):
            new_t = np.unique(t[miss])
            new_v = np.asarray(self._truth(new_t), dtype=np.float64).reshape(new_t.shape[0], -1)
            out[miss] = new_v[np.searchsorted(new_t, t[miss])]
            # Merge the two sorted runs (none of the new times is known): each new time goes after
            # the known ones below it, so its place is its own index plus that count.
            place = np.searchsorted(known, new_t) + np.arange(new_t.shape[0])
            old = np.ones(known.shape[0] + new_t.shape[0], dtype=bool)
            old[place] = False
            times = np.empty(old.shape[0])
            values = np.empty((old.shape[0], self._values.shape[1]))
            times[place], values[place] = new_t, new_v
            times[old], values[old] = known, self._values
            self._times, self._values = times, values
        return out


def _at_fractions(v_lo: np.ndarray, v_hi: np.ndarray, rotation: bool) -> np.ndarray:
    """Each interval's interpolant (slerp for rotations, else linear) at the check fractions: (3 m, c),
    interval by interval. The same arithmetic as ``slerp`` on the pairs repeated three times, with
    each pair's arc (``slerp_frame``, elementwise) found once."""
    s = np.tile(_CHECK_FRACTIONS, v_lo.shape[0])
    if not rotation:
        v_lo, v_hi = np.repeat(v_lo, 3, axis=0), np.repeat(v_hi, 3, axis=0)
        return v_lo + (v_hi - v_lo) * s[:, None]
    return _slerp_on(slerp_frame(v_lo, v_hi, True), np.repeat(np.arange(v_lo.shape[0]), 3), s)


def _slerp_on(frame, pair: np.ndarray, s: np.ndarray) -> np.ndarray:
    """``slerp(q0[pair], q1[pair], s, shortest=True)`` from the pairs' ``slerp_frame(q0, q1, True)``."""
    q0, tangent, omega, q1 = frame
    q0, tangent, omega = q0[pair], tangent[pair], omega[pair]
    angle = s * omega
    out = np.cos(angle)[:, None] * q0 + np.sin(angle)[:, None] * tangent
    tiny = omega < SLERP_NLERP_THRESHOLD_RAD
    if np.any(tiny):
        out = np.where(tiny[:, None], nlerp(q0, q1[pair], s, shortest=False), out)
    return out


def evaluate_keys(keys: SamplerKeys, times_s) -> np.ndarray:
    """The sampler's value at (m,) times as a glTF viewer computes it. Returns (m, c) float64."""
    t = np.asarray(times_s, dtype=np.float64).reshape(-1)
    kt = np.asarray(keys.times, dtype=np.float64)
    v = np.asarray(keys.values, dtype=np.float64)
    n = kt.shape[0]
    if n == 1:
        return np.repeat(v, t.shape[0], axis=0)
    i = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, n - 2)
    if keys.interpolation == STEP:
        j = np.where(t >= kt[-1], n - 1, i)
        return v[np.where(t < kt[0], 0, j)]
    h = kt[i + 1] - kt[i]
    s = np.clip((t - kt[i]) / h, 0.0, 1.0)[:, None]
    if keys.interpolation == LINEAR:
        if keys.rotation:
            if t.shape[0] > n:   # many times per interval: each interval's arc once
                return _slerp_on(slerp_frame(v[:-1], v[1:], True), i, s[:, 0])
            return slerp(v[i], v[i + 1], s[:, 0], shortest=True)
        return v[i] + (v[i + 1] - v[i]) * s
    out = hermite(v[i], keys.out_tangents[i], v[i + 1], keys.in_tangents[i + 1], h[:, None], s)
    return quat.normalize(out) if keys.rotation else out


def _errors(truth: np.ndarray, model: np.ndarray, rotation: bool) -> np.ndarray:
    if rotation:
        return quat.angle_between(truth, model)
    return np.max(np.abs(truth - model), axis=1) if truth.shape[1] else np.zeros(truth.shape[0])


def _same(a: np.ndarray, b: np.ndarray, rotation: bool, scale: float) -> np.ndarray:
    if rotation:  # raw quaternion components (CUBICSPLINE keys) need not be unit
        a = a / np.linalg.norm(a, axis=-1, keepdims=True)
        b = b / np.linalg.norm(b, axis=-1, keepdims=True)
        return np.abs(np.sum(a * b, axis=-1)) >= 1.0 - 1e-15
    return np.all(np.abs(a - b) <= EXACT_RTOL * scale, axis=-1)


def _grid_samples(a: np.ndarray, b: np.ndarray, rate: float, gap: float) -> tuple[np.ndarray, np.ndarray]:
    """Times j / rate strictly inside each (a, b) at least ``gap`` from its ends; returns (times, piece index)."""
    first = np.ceil((a + gap) * rate)
    last = np.floor((b - gap) * rate)
    counts = np.maximum(0, (last - first + 1)).astype(np.int64)
    piece = np.repeat(np.arange(a.shape[0]), counts)
    offsets = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    return (np.repeat(first, counts) + offsets) / rate, piece


def _distance(a: np.ndarray, b: np.ndarray, rotation: bool) -> np.ndarray:
    return _errors(a, b, rotation)


def _locate_jumps(truth, lo_t, hi_t, lo_v, hi_v, rotation: bool) -> tuple[np.ndarray, ...]:
    """Narrow each interval (lo, hi) by bisection onto where its value changes most, until it is at
    most JUMP_WIDTH_S wide: a jump inside a sampled piece (say, a bank angle following a curvature
    that is discontinuous at a path's control points) becomes two keys that close.
    ``truth(times, intervals)``: the model at times inside the intervals of those indices."""
    lo_t, hi_t, lo_v, hi_v = lo_t.copy(), hi_t.copy(), lo_v.copy(), hi_v.copy()
    for _ in range(60):
        wide = np.flatnonzero(hi_t - lo_t > JUMP_WIDTH_S)
        if wide.size == 0:
            break
        mid_t = 0.5 * (lo_t[wide] + hi_t[wide])
        mid_v = truth(mid_t, wide)
        left = _distance(lo_v[wide], mid_v, rotation) >= _distance(mid_v, hi_v[wide], rotation)
        go_left, go_right = wide[left], wide[~left]
        hi_t[go_left], hi_v[go_left] = mid_t[left], mid_v[left]
        lo_t[go_right], lo_v[go_right] = mid_t[~left], mid_v[~left]
    return lo_t, hi_t, lo_v, hi_v


@dataclass(frozen=True, slots=True, eq=False)
class Presampled:
    """What the sampling of one channel's pieces found (see :func:`sample_channels`): per piece its
    interior samples ``{piece: (times (m,), values (m, c))}``, the jump windows' start times, the
    finest rate used, and what the model gave at the last level of every piece (its samples and
    check points, asked again by the error measure) as sorted (times, values), or None."""

    samples: dict
    windows: list
    finest: float
    seen: tuple | None


def _lane_slices(lanes: np.ndarray, count: int) -> np.ndarray:
    """Bounds (count + 1,) of each lane's run in ``lanes`` (sorted, non-decreasing)."""
    return np.searchsorted(lanes, np.arange(count + 1))


def lane_truth(truths) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """A model of several channels, ``(times (m,), lanes (m,) sorted) -> (m, c)``, from one truth
    per channel: each channel's run of times in one call of its own truth."""
    truths = list(truths)

    def truth(t, lanes):
        bounds = _lane_slices(lanes, len(truths))
        parts = [truths[k](t[bounds[k]:bounds[k + 1]]) for k in np.flatnonzero(np.diff(bounds)).tolist()]
        return np.concatenate(parts) if parts else np.zeros((0, 1))

    return truth


def sample_channels(channels: list[tuple[Pieces, np.ndarray]], fps: float, rotation: bool, tol: float,
                    truth: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None) -> list[Presampled]:
    """Sample the pieces ``which`` of every channel ``(pieces, which)`` (all of one width), level by
    level over all channels at once: on the frame grid, then twice it, ... until slerp (rotations)
    or linear interpolation between a piece's samples is within ``tol`` at the quarter points of
    every interval. ``truth(times, lanes)`` evaluates the channels' models together (default: each
    channel's own ``truth`` on its run of times; see :func:`lane_truth`). Each channel gets what
    sampling it alone would give."""
    if truth is None:
        truth = lane_truth([pieces.truth for pieces, _ in channels])
    n_lanes = len(channels)
    if not n_lanes:
        return []
    width = channels[0][0].width
    which_all = [np.asarray(w, dtype=np.intp) for _, w in channels]
    pieces = [p for p, _ in channels]
    A = np.concatenate([p.breaks[w] for p, w in zip(pieces, which_all)])
    B = np.concatenate([p.breaks[w + 1] for p, w in zip(pieces, which_all)])
    V0 = np.concatenate([p.v0[w] for p, w in zip(pieces, which_all)]).reshape(-1, width)
    V1 = np.concatenate([p.v1[w] for p, w in zip(pieces, which_all)]).reshape(-1, width)
    LANE = np.repeat(np.arange(n_lanes), [w.size for w in which_all])
    LOCAL = np.concatenate(which_all)
    out: list[dict] = [{} for _ in range(n_lanes)]
    windows: list[list[float]] = [[] for _ in range(n_lanes)]
    finest = np.zeros(n_lanes)
    seen_parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    pending = np.arange(A.shape[0])
    for level in range(MAX_REFINEMENT + 1):
        if pending.size == 0:
            break
        rate = fps * 2.0 ** level
        a, b = A[pending], B[pending]
        lanes = LANE[pending]
        st, sp = _grid_samples(a, b, rate, 0.25 / rate)
        sv = truth(st, lanes[sp]) if st.size else np.zeros((0, width))
        # Keys per piece: its start, the samples, its end (the samples come sorted, piece by piece),
        # and each interval's check points at its quarters.
        n = pending.size
        counts = np.bincount(sp, minlength=n)
        sample_start = np.cumsum(counts) - counts              # each piece's first sample in st
        key_start = sample_start + 2 * np.arange(n)            # ... and its start key in kt
        at_b = key_start + counts + 1
        inner = np.arange(st.size) + 2 * sp + 1                # sample j: after its piece's start key
        total = st.size + 2 * n
        kt = np.empty(total)
        kt[key_start], kt[inner], kt[at_b] = a, st, b
        kp = np.empty(total, dtype=np.intp)
        kp[key_start], kp[inner], kp[at_b] = np.arange(n), sp, np.arange(n)
        kv = np.empty((total, width))
        kv[key_start], kv[inner], kv[at_b] = V0[pending], sv, V1[pending]
        lo = np.flatnonzero(kp[1:] == kp[:-1])   # every key but the pieces' ends starts an interval
        hi = lo + 1
        ct = (kt[lo][:, None] + (kt[hi] - kt[lo])[:, None] * _CHECK_FRACTIONS[None, :]).reshape(-1)
        model = _at_fractions(kv[lo], kv[hi], rotation)
        interval_lane = lanes[kp[lo]]
        cv = truth(ct, np.repeat(interval_lane, 3)) if ct.size else np.zeros((0, width))
        err = _errors(cv, model, rotation) if ct.size else np.zeros(0)
        interval_err = err.reshape(-1, 3).max(axis=1) if err.size else np.zeros(0)
        # A piece's intervals are consecutive (counts + 1 of them): its error is their largest.
        piece_err = np.maximum.reduceat(interval_err, sample_start + np.arange(n)) if lo.size else np.zeros(n)
        last = level == MAX_REFINEMENT
        done = (piece_err <= tol) | last
        if lo.size:
            # What this level asked the model for the pieces it finishes, in time order: each
            # interval's three check points, then its end key when that is a sample (not the piece's end).
            finished = done[kp[lo]]
            is_sample = np.ones(lo.size, dtype=bool)
            is_sample[sample_start + np.arange(n) + counts] = False   # each piece's last interval ends at b
            rows_t = np.concatenate([ct.reshape(-1, 3), kt[hi][:, None]], axis=1)[finished]
            rows_v = np.concatenate([cv.reshape(-1, 3, width), kv[hi][:, None]], axis=1)[finished]
            keep = np.ones(rows_t.shape, dtype=bool)
            keep[:, 3] = is_sample[finished]
            seen_parts.append((rows_t[keep], rows_v[keep],
                               np.repeat(interval_lane[finished], keep.sum(axis=1))))
        extra: dict[int, list[tuple[np.ndarray, np.ndarray]]] = {}
        if last and np.any(piece_err > tol):
            bad = np.flatnonzero(interval_err > tol)
            bad_lanes = interval_lane[bad]
            jl, jh, jvl, jvh = _locate_jumps(lambda t, sel: truth(t, bad_lanes[sel]), kt[lo][bad], kt[hi][bad],
                                             kv[lo][bad], kv[hi][bad], rotation)
            for i, j in enumerate(bad.tolist()):
                piece = int(kp[lo][j])
                keep_j = [(t, v) for t, v, orig in ((jl[i], jvl[i], kt[lo][j]), (jh[i], jvh[i], kt[hi][j]))
                          if t != orig]
                extra.setdefault(piece, []).extend(keep_j)
                windows[int(bad_lanes[i])].append(float(jl[i]))
        for j in np.flatnonzero(done).tolist():
            first = int(sample_start[j])
            times, values = st[first:first + int(counts[j])], sv[first:first + int(counts[j])]
            if j in extra:
                times = np.concatenate([times, [t for t, _ in extra[j]]])
                values = np.concatenate([values, np.array([v for _, v in extra[j]]).reshape(-1, width)])
                order_j = np.argsort(times, kind="stable")
                times, values = times[order_j], values[order_j]
            g = int(pending[j])
            out[int(LANE[g])][int(LOCAL[g])] = (times, values)
        finest[lanes[done & (counts > 0)]] = rate   # (rates only grow: the last one is the finest)
        pending = pending[~done]
    return [Presampled(out[k], windows[k], float(finest[k]), _seen_of(seen_parts, k, n_lanes, width))
            for k in range(n_lanes)]


def _seen_of(parts, lane: int, n_lanes: int, width: int):
    """Lane ``lane``'s sorted, distinct (times, values) from every level's (times, values, lanes)."""
    ts, vs = [], []
    for t, v, lanes in parts:
        lo, hi = np.searchsorted(lanes, [lane, lane + 1])
        if hi > lo:
            ts.append(t[lo:hi])
            vs.append(v[lo:hi])
    if not ts:
        return None
    # Sorted runs, one per level: a stable sort (timsort) merges them.
    t = np.concatenate(ts)
    order = np.argsort(t, kind="stable")
    t, v = t[order], np.concatenate(vs)[order]
    first = np.ones(t.shape[0], dtype=bool)
    first[1:] = t[1:] > t[:-1]
    return t[first], v[first].reshape(-1, width)


def choose_interpolation(max_degree: int, allowed: tuple[str, ...]) -> str | None:
    """The simplest allowed interpolation that represents pieces up to ``max_degree`` (-1: none)."""
    if max_degree < 0:
        return None
    for name in (STEP, LINEAR, CUBICSPLINE):
        if name in allowed and _CAPABILITY[name] >= max_degree:
            return name
    return None


def pieces_to_sample(p: Pieces, allowed: tuple[str, ...]) -> np.ndarray | None:
    """The pieces :func:`build_sampler` samples (those neither constant nor, where LINEAR is allowed,
    linear), or None when no allowed interpolation covers the channel exactly and nothing is sampled."""
    deg = p.degree
    if choose_interpolation(int(deg.min()) if np.any(deg < 0) else int(deg.max()), allowed) is not None:
        return None
    return np.flatnonzero(~((deg == 0) | ((deg == 1) & (LINEAR in allowed))))


def build_sampler(p: Pieces, *, fps: float, allowed: tuple[str, ...] = (STEP, LINEAR, CUBICSPLINE),
                  rotation: bool = False, tol: float = SAMPLE_TOLERANCE,
                  assemble_at_once: bool = True, presampled: Presampled | None = None
                  ) -> tuple[SamplerKeys, ChannelFit]:
    """Sampler keys for the channel ``p`` over its breaks, and how well they fit.

    ``allowed``: the interpolations that mean what the channel means (quaternion tracks: STEP and
    LINEAR = slerp; Euler angles: STEP only, since glTF has no Euler; vectors: all three).
    ``assemble_at_once=False``: keys always by the key-by-key loop (the reference the assembly at
    once, used wherever no jump needs two keys, is tested against). ``presampled``: the sampling of
    the pieces to sample (:func:`pieces_to_sample`), done already with other channels'.
    """
    k = p.count
    deg = p.degree
    to_sample = pieces_to_sample(p, allowed)
    sampled = to_sample is not None
    interpolation = LINEAR if sampled else choose_interpolation(int(deg.max()), allowed)
    scale = max(1.0, float(np.max(np.abs(np.concatenate([p.v0, p.v1]))))) if k else 1.0
    end_value = p.truth(p.breaks[-1:])[0]
    # Jumps between pieces (and at the very end, where the model's value at t1 may differ).
    lefts = p.v1
    rights = np.concatenate([p.v0[1:], end_value[None, :]])
    at = p.breaks[1:]
    jump = ~_same(lefts, rights, rotation, scale)
    if interpolation == STEP:
        jump[:] = False  # STEP keys hold until the next key: jumps are what it does
    values_at = p.truth(at[:-1]) if k > 1 else np.zeros((0, p.width))
    right_continuous = np.ones(k, dtype=bool)
    if k > 1:
        right_continuous[:-1] = _same(values_at, rights[:-1], rotation, scale) | ~_same(values_at, lefts[:-1],
                                                                                       rotation, scale)
    samples: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    finest = 0.0
    if sampled:
        if presampled is None:
            presampled = sample_channels([(p, to_sample)], fps, rotation, tol)[0]
        samples, sample_windows, finest, seen = (presampled.samples, presampled.windows, presampled.finest,
                                                 presampled.seen)
        # The error measure asks again at the check points of the kept keys: the sampling's last
        # level asked the model there already.
        p = replace(p, truth=MemoTruth(p.truth, p.width, seen))

    if assemble_at_once and (interpolation == STEP or not jump.any()):
        keys = _keys_without_jumps(p, interpolation, samples, end_value, rights, right_continuous, rotation)
        windows_arr = np.array(sample_windows if sampled else [], dtype=np.float64)
        error = measure(keys, p.truth, windows_arr, rotation)
        fit = ChannelFit("sampled" if sampled else "exact", error, finest, int(windows_arr.size),
                         sampled and error > 2 * tol)
        return keys, fit

    # Keys in chunks (single keys, and each sampled piece's samples as one block of rows).
    times: list[np.ndarray] = []
    values: list[np.ndarray] = []
    tin: list[np.ndarray] = []
    tout: list[np.ndarray] = []
    windows: list[float] = list(sample_windows) if sampled else []  # jump windows, not measured
    zero = np.zeros(p.width)

    def add(t, v, d_in, d_out):
        times.append(np.array([t], dtype=np.float64))
        values.append(np.array(v, dtype=np.float64, ndmin=2))
        tin.append(np.array(d_in, dtype=np.float64, ndmin=2))
        tout.append(np.array(d_out, dtype=np.float64, ndmin=2))   # a copy: the next piece may set it

    eps_of = lambda j: min(JUMP_WIDTH_S, 0.25 * float(p.breaks[j + 1] - p.breaks[j]))  # noqa: E731
    start_shift = 0.0
    for j in range(k):
        a = float(p.breaks[j])
        if j == 0 or interpolation == STEP:
            add(a + start_shift, p.v0[j], zero, p.d0[j])
        else:
            tout[-1][-1] = p.d0[j]   # the key ending the previous piece (or its jump) starts this one
        start_shift = 0.0
        if j in samples:
            st, sv = samples[j]
            times.append(st)
            values.append(sv)
            tin.append(np.zeros_like(sv))
            tout.append(np.zeros_like(sv))
        b = float(p.breaks[j + 1])
        if interpolation == STEP:
            if j == k - 1:
                add(b, end_value, zero, zero)
            elif not right_continuous[j]:
                start_shift = eps_of(j + 1)   # the next key starts just after the left-continuous seam
            continue
        if not jump[j]:
            add(b, p.v1[j] if j == k - 1 else rights[j], p.d1[j], zero)
            continue
        if right_continuous[j]:
            eps = min(eps_of(j), eps_of(j + 1)) if j < k - 1 else eps_of(j)
            add(b - eps, _inside(p, j, b - eps), p.d1[j], zero)
            windows.append(b - eps)
            add(b, rights[j], zero, zero)
        else:
            eps = eps_of(j + 1)
            add(b, p.v1[j], p.d1[j], zero)
            windows.append(b)
            add(b + eps, _inside(p, j + 1, b + eps), zero, zero)
    keys = _finish(interpolation, times, values, tin, tout, rotation)
    error = measure(keys, p.truth, np.array(windows), rotation)
    # Float32 storage adds its own rounding on top of the sampling tolerance; twice it means refinement failed.
    fit = ChannelFit("sampled" if sampled else "exact", error, finest, int(len(windows)), sampled and error > 2 * tol)
    return keys, fit


def _keys_without_jumps(p: Pieces, interpolation: str, samples: dict, end_value: np.ndarray, rights: np.ndarray,
                        right_continuous: np.ndarray, rotation: bool) -> SamplerKeys:
    """The keys of :func:`build_sampler`'s loop, built at once, where no jump needs its two keys:
    STEP (a key at each piece's start, the one after a left-continuous seam shifted just past it,
    and the end value at the end), or LINEAR / CUBICSPLINE without jumps (the first piece's start,
    then each piece's samples and end, whose out-tangent is the next piece's start derivative)."""
    k = p.count
    a, b = p.breaks[:-1], p.breaks[1:]
    zero = np.zeros((1, p.width))
    if interpolation == STEP:
        shift = np.zeros(k)
        if k > 1:
            seam = np.flatnonzero(~right_continuous[:-1]) + 1   # pieces starting after such a seam
            shift[seam] = np.minimum(JUMP_WIDTH_S, 0.25 * (b[seam] - a[seam]))
        t = np.concatenate([a + shift, b[-1:]])
        v = np.concatenate([p.v0, end_value[None, :]])
        tin = np.zeros_like(v)
        tout = np.concatenate([p.d0, zero])
    else:
        ends = np.concatenate([rights[:-1], p.v1[-1:]]) if k > 1 else p.v1[-1:]
        t = np.concatenate([a[:1], b])
        v = np.concatenate([p.v0[:1], ends])
        tin = np.concatenate([zero, p.d1])
        tout = np.concatenate([p.d0, zero])
        if samples:
            st = np.concatenate([samples[j][0] for j in sorted(samples)])
            sv = np.concatenate([samples[j][1] for j in sorted(samples)]).reshape(st.shape[0], p.width)
            order = np.argsort(np.concatenate([t, st]), kind="stable")
            t = np.concatenate([t, st])[order]
            v = np.concatenate([v, sv])[order]
            tin = np.concatenate([tin, np.zeros_like(sv)])[order]
            tout = np.concatenate([tout, np.zeros_like(sv)])[order]
    return _finish(interpolation, [t], [v], [tin], [tout], rotation)


def _inside(p: Pieces, j: int, t: float) -> np.ndarray:
    """The value of piece j at a time t strictly inside it (its polynomial, or the model)."""
    if p.degree[j] == OTHER:
        return p.truth(np.array([t]))[0]
    a, b = p.breaks[j], p.breaks[j + 1]
    return hermite(p.v0[j], p.d0[j], p.v1[j], p.d1[j], b - a, (t - a) / (b - a))


def _finish(interpolation, times, values, tin, tout, rotation) -> SamplerKeys:
    t = np.concatenate(times)
    v = np.concatenate(values).reshape(t.shape[0], -1)
    ti = np.concatenate(tin).reshape(v.shape)
    to = np.concatenate(tout).reshape(v.shape)
    if interpolation == STEP and t.shape[0] > 2:
        # A STEP key repeating the value before it changes nothing.
        keep = np.ones(t.shape[0], dtype=bool)
        keep[1:-1] = ~_same(v[1:-1], v[:-2], rotation, 1.0)
        t, v, ti, to = t[keep], v[keep], ti[keep], to[keep]
    # The file holds float32 times: keys that would not stay strictly increasing are dropped.
    t32 = t.astype(np.float32)
    keep = np.ones(t.shape[0], dtype=bool)
    keep[1:] = t32[1:] > np.maximum.accumulate(t32)[:-1]
    t, v, ti, to = t[keep], v[keep], ti[keep], to[keep]
    if rotation and interpolation != CUBICSPLINE:
        v = quat.align_hemisphere(quat.normalize(v))
    cubic = interpolation == CUBICSPLINE
    return SamplerKeys(interpolation, t, v, ti if cubic else None, to if cubic else None, rotation)


def as_stored(keys: SamplerKeys) -> SamplerKeys:
    """The keys as the file stores them (float32), back in float64."""
    def f32(a):
        return None if a is None else a.astype(np.float32).astype(np.float64)

    return SamplerKeys(keys.interpolation, f32(keys.times), f32(keys.values), f32(keys.in_tangents),
                       f32(keys.out_tangents), keys.rotation)


def measure(keys: SamplerKeys, truth, windows: np.ndarray, rotation: bool) -> float:
    """Largest error of the stored keys against ``truth`` at the keys and the quarter points of every
    key interval, except inside jump windows (intervals starting at ``windows``)."""
    stored = as_stored(keys)
    t = stored.times
    if t.shape[0] < 2:
        ct = t
    else:
        inside = ~np.isin(keys.times[:-1], windows)
        # Check points from the float64 times: the sampling refinement asked the model there already
        # (a model evaluated frame by frame caches them).
        kt = keys.times
        mid = (kt[:-1, None] + np.diff(kt)[:, None] * _CHECK_FRACTIONS[None, :])[inside].reshape(-1)
        # A jump's keys may round (as float32 times) to either side of the jump: check them between keys only.
        at_jump = np.concatenate([~inside, [False]]) | np.concatenate([[False], ~inside])
        ct = mid if keys.interpolation == STEP else np.concatenate([t[~at_jump], mid])
    err = _errors(truth(ct), evaluate_keys(stored, ct), rotation)
    return float(err.max()) if err.size else 0.0


__all__ = ["CUBICSPLINE", "JUMP_WIDTH_S", "LINEAR", "MAX_REFINEMENT", "SAMPLE_TOLERANCE", "STEP", "ChannelFit",
           "MemoTruth", "Presampled", "SamplerKeys", "as_stored", "build_sampler", "choose_interpolation", "evaluate_keys",
           "lane_truth", "measure", "pieces_to_sample", "sample_channels"]
