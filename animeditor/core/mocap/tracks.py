"""Quaternion rotation tracks: reduction to fewer slerp keys within an angle, and smoothing.

Reduction samples the track at every frame and half-frame of its span (sign-aligned so consecutive
samples are in one hemisphere) and keeps the fewest samples as ``slerp`` keys such that the
slerp between consecutive keys is within the angle of every sample: the same engine as the curves'
(:func:`animeditor.core.curves.reduce.reduce_segments`: split at the worst sample, then bottom-up
key removal), with a slerp segment (no parameters) as the fit. The result is checked with
:meth:`RotationTrack.sample`. Smoothing filters the sign-aligned quaternion's four components
(zero-phase) and normalises them again.
"""

from __future__ import annotations

import math
from typing import Iterable, Mapping

import numpy as np

from animeditor.core.curves.reduce import (
    SNAP_FRAMES, ReduceStats, NO_CHANGE, reduce_segments, sample_grid, segment_layout, split_segments, worst_of,
)
from animeditor.core.curves.smooth import frame_samples, smooth_samples
from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack



def _key_span(track: RotationTrack, key_ids: Iterable[str] | None) -> tuple[int, int] | None:
    """The first and last key index a reduction or smoothing works on: the chosen keys' span (all
    keys when ``key_ids`` is None), or None when it holds fewer than three keys."""
    if key_ids is not None:
        chosen = [track.index_of(k) for k in key_ids]
        if not chosen:
            return None
        first, last = min(chosen), max(chosen)
    else:
        first, last = 0, len(track) - 1
    return None if last - first < 2 else (first, last)

def rotation_angle(q: np.ndarray, p: np.ndarray) -> np.ndarray:
    """(m,) angle in radians of the rotation between (m, 4) unit quaternions q and p (either sign)."""
    s = np.where(np.einsum("ij,ij->i", q, p) < 0.0, -1.0, 1.0)
    chord = np.linalg.norm(q - s[:, None] * p, axis=1)
    return 4.0 * np.arcsin(np.clip(chord / 2.0, 0.0, 1.0))


def slerp_rows(qa: np.ndarray, qb: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Row-wise slerp of (m, 4) unit quaternions at (m,) fractions (shorter arc; nlerp when tiny)."""
    dot = np.einsum("ij,ij->i", qa, qb)
    qb = np.where(dot[:, None] < 0.0, -qb, qb)
    dot = np.abs(dot)
    omega = np.arccos(np.clip(dot, -1.0, 1.0))
    small = omega < 1e-6
    so = np.where(small, 1.0, np.sin(omega))
    wa = np.where(small, 1.0 - u, np.sin((1.0 - u) * omega) / so)
    wb = np.where(small, u, np.sin(u * omega) / so)
    out = wa[:, None] * qa + wb[:, None] * qb
    return out / np.linalg.norm(out, axis=1, keepdims=True)


class SlerpSegmentFit:
    """A slerp between the samples at a segment's ends: its largest angle to the samples between."""

    def __init__(self, times: np.ndarray, quats: np.ndarray):
        self.times, self.quats = times, quats

    def __call__(self, a: np.ndarray, b: np.ndarray):
        count = a.shape[0]
        idx, sid, first = segment_layout(a, b)
        T = self.times
        u = (T[idx] - T[a][sid]) / (T[b] - T[a])[sid]
        q = slerp_rows(self.quats[a][sid], self.quats[b][sid], u)
        err = rotation_angle(q, self.quats[idx])
        top, worst = worst_of(err, sid, first, idx, count)
        return np.zeros((count, 0)), top, worst


def reduce_tracks(tracks: Mapping[str, RotationTrack], angle_deg, *, fps: float,
                  key_ids: Mapping[str, Iterable[str]] | None = None) -> tuple[dict[str, RotationTrack], ReduceStats]:
    """Each track (or its listed keys' span) reduced to slerp keys within ``angle_deg`` degrees
    (one number, or by track id) at every frame and half-frame. Returns (new tracks, stats in degrees)."""
    spans = []
    for tid, track in tracks.items():
        e = float(angle_deg[tid] if isinstance(angle_deg, Mapping) else angle_deg)
        if not (e >= 0 and math.isfinite(e)):
            raise ValueError(f"rotation track {track.target!r}: the angle must be a finite number >= 0; got {e!r}")
        span = _key_span(track, None if key_ids is None else key_ids.get(tid, ()))
        if span is None:
            continue
        first, last = span
        times, on_frame = sample_grid(float(track.times[first]), float(track.times[last]), fps)
        spans.append((tid, track, first, last, math.radians(e), times, on_frame))
    if not spans:
        return {}, NO_CHANGE
    T = np.concatenate([s[5] for s in spans])
    Q = np.concatenate([quat.align_hemisphere(s[1].sample(s[5])) for s in spans])
    sizes = np.array([s[5].shape[0] for s in spans])
    starts = np.cumsum(sizes) - sizes
    ends = starts + sizes - 1
    tol = np.repeat([s[4] for s in spans], sizes)
    on_frame = np.concatenate([s[6] for s in spans])
    fit = SlerpSegmentFit(T, Q)
    keys, _ = reduce_segments(fit, starts, ends, tol, on_frame)
    out: dict[str, RotationTrack] = {}
    stats = NO_CHANGE
    for c, (tid, track, first, last, tolerance, times, _) in enumerate(spans):
        for _attempt in range(8):
            lo, hi = np.searchsorted(keys, [starts[c], ends[c]])
            k = keys[lo:hi + 1]
            new = _build(track, first, last, T[k], Q[k], fps)
            miss = rotation_angle(new.sample(times), Q[starts[c]:ends[c] + 1])
            worst_err = float(miss.max())
            if worst_err <= tolerance * (1 + 1e-9) + 1e-12:
                break
            bad = starts[c] + np.flatnonzero(miss > tolerance)
            seg = np.unique(np.searchsorted(k, bad, side="right") - 1)
            seg = seg[seg < k.shape[0] - 1]
            sa, sb, _ = split_segments(fit, k[seg], k[seg + 1], tol * 0.5, on_frame)
            nk = np.unique(np.concatenate([k, sa, sb]))
            keys = np.concatenate([keys[:lo], nk, keys[hi + 1:]])
        out[tid] = new
        stats = stats.merged(ReduceStats(last - first + 1, int(k.shape[0]), math.degrees(worst_err)))
    return out, stats


def _build(track: RotationTrack, first: int, last: int, t: np.ndarray, q: np.ndarray, fps: float) -> RotationTrack:
    old_t = track.times[first:last + 1]
    old_ids = track.key_ids[first:last + 1]
    pos = np.clip(np.searchsorted(old_t, t), 0, old_t.shape[0] - 1)
    lower = np.clip(pos - 1, 0, old_t.shape[0] - 1)
    best = np.where(np.abs(old_t[lower] - t) < np.abs(old_t[pos] - t), lower, pos)
    close = np.abs(old_t[best] - t) <= SNAP_FRAMES / fps
    taken = set(track.key_ids)
    ids, used, counter = [], set(), 0
    t = t.copy()
    for j in range(t.shape[0]):
        if close[j] and old_ids[best[j]] not in used:
            ids.append(old_ids[best[j]])
            t[j] = old_t[best[j]]
        else:
            while f"r{counter}" in taken:
                counter += 1
            ids.append(f"r{counter}")
            taken.add(ids[-1])
        used.add(ids[-1])
    ids[0], ids[-1] = track.key_ids[first], track.key_ids[last]
    interp = np.full(t.shape[0], ROTATION_INTERP_CODE["slerp"], dtype=np.int8)
    interp[-1] = track.interp[last]
    # Keep the stored sign of the span's end keys (the keys outside the span are unchanged).
    q = q.copy()
    for j, i in ((0, first), (-1, last)):
        if np.dot(q[j], track.values[i]) < 0:
            q[j] = -q[j]
    if not track.shortest_arc:
        q = quat.align_hemisphere(q)
    return RotationTrack.from_arrays(
        track.target, list(track.key_ids[:first]) + ids + list(track.key_ids[last + 1:]),
        np.concatenate([track.times[:first], t, track.times[last + 1:]]),
        np.concatenate([track.values[:first], q, track.values[last + 1:]]),
        np.concatenate([track.interp[:first], interp, track.interp[last + 1:]]), **track.settings())


def smooth_tracks(tracks: Mapping[str, RotationTrack], method: str, *, fps: float,
                  key_ids: Mapping[str, Iterable[str]] | None = None, **filter_args) -> dict[str, RotationTrack]:
    """Each track's span smoothed on the sign-aligned quaternion (filtered per frame, normalised;
    each key takes the filtered orientation at its time)."""
    out = {}
    for tid, track in tracks.items():
        span = _key_span(track, None if key_ids is None else key_ids.get(tid, ()))
        if span is None:
            continue
        first, last = span
        grid = frame_samples(float(track.times[first]), float(track.times[last]), fps)
        q = quat.align_hemisphere(track.sample(grid))
        filtered = smooth_samples(q, method, fps=fps, **filter_args)
        at = np.stack([np.interp(track.times[first:last + 1], grid, filtered[:, c]) for c in range(4)], axis=1)
        at /= np.linalg.norm(at, axis=1, keepdims=True)
        signs = np.where(np.einsum("ij,ij->i", at, track.values[first:last + 1]) < 0, -1.0, 1.0)
        values = np.array(track.values)
        values[first:last + 1] = at * signs[:, None]
        out[tid] = RotationTrack.from_arrays(track.target, list(track.key_ids), track.times, values, track.interp,
                                             **track.settings())
    return out


__all__ = ["SlerpSegmentFit", "reduce_tracks", "rotation_angle", "slerp_rows", "smooth_tracks"]
