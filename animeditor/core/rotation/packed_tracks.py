"""Many rotation tracks sampled at one time, or at many times, in a handful of numpy calls.

An imported character has a quaternion track per joint: sampling them one by one costs a Python
call chain per track per frame. :class:`PackedTracks` concatenates the tracks' segment tables
(``core.rotation.quaternion_keys.QuaternionKeys``: keys checked and hemisphere-aligned once per
track value, kept on the track, so a new pack after an edit rebuilds only what the edit replaced)
into one table; ``sample_at(t)`` finds every track's segment by one ``searchsorted`` over all keys
(the keys sorted by (track, time), searched as complex numbers track + i·time) and runs the
per-sample kernel (``quaternion_keys.segment_values``: slerp, nlerp and squad segments, all
vectorised) once for all tracks; ``sample_at(times)`` does the same for every (time, track) pair
at once (each track's segments at all the times by one ``searchsorted`` of its keys), so a range of
frames costs one pass. A frame's cost grows with the log of the keys, not
with their number. Results equal ``RotationTrack.sample`` to the bit (same table, same kernel).
"""

from __future__ import annotations

import numpy as np

from animeditor.core.rotation.interpolation import nlerp, squad
from animeditor.core.rotation.quaternion_keys import QUAT_NLERP, QUAT_SQUAD, _TABLE_WIDTH, segment_values

# Pairs (time, track) are evaluated in blocks of this many so temporaries stay small.
_BLOCK = 65536


class PackedTracks:
    """The segment tables of ``tracks`` (a sequence of ``RotationTrack``), ready to sample."""

    def __init__(self, tracks) -> None:
        all_tracks = tuple(tracks)
        self.size = len(all_tracks)
        self.keyed = np.array([i for i, t in enumerate(all_tracks) if len(t)], dtype=np.intp)
        self.tracks = tuple(all_tracks[i] for i in self.keyed)   # only tracks with keys are packed
        samplers = [t.sampler() for t in self.tracks]
        m = len(samplers)
        counts = np.array([len(s) for s in samplers], dtype=np.intp)
        self.counts = counts
        self.offsets = (np.cumsum(counts) - counts).astype(np.intp)
        if m:
            self._table = np.concatenate([s._table for s in samplers])
            self.keys = np.concatenate([s.keys for s in samplers])
            self.kernel = np.concatenate([s.kernel for s in samplers])
            self.times = self._table[:, 9]
            self._search = np.repeat(np.arange(m, dtype=np.float64), counts) + 1j * self.times
        else:
            self._table = np.zeros((0, _TABLE_WIDTH))
            self.keys = np.zeros((0, 4))
            self.kernel = np.zeros(0, np.int64)
            self.times = np.zeros(0)
            self._search = np.zeros(0, np.complex128)
        needs_kernel = any(s.needs_nlerp or s.needs_squad for s in samplers)
        self._kernel = self.kernel if needs_kernel else None
        self._controls = None
        if any(s.needs_squad for s in samplers):
            self._controls = np.concatenate([s.controls if s.needs_squad else s.keys for s in samplers])
        self._track_index = np.arange(m, dtype=np.float64)
        self._single = np.array([len(s) == 1 for s in samplers], dtype=bool)
        self._groups: "tuple[list[_TimeGroup], np.ndarray] | None" = None

    def _time_groups(self) -> "tuple[list[_TimeGroup], np.ndarray]":
        """The packed tracks of two or more keys grouped by their key times (a dense clip keys every
        joint on the same frames), and the indices of the tracks in no group; built on first use."""
        if self._groups is None:
            by_times: dict[bytes, list[int]] = {}
            for j, track in enumerate(self.tracks):
                if len(track) >= 2:
                    by_times.setdefault(np.asarray(track.times, np.float64).tobytes(), []).append(j)
            groups = [np.array(g, dtype=np.intp) for g in by_times.values() if len(g) >= 2]
            alone = np.ones(len(self.tracks), dtype=bool)
            for g in groups:
                alone[g] = False
            self._groups = ([_TimeGroup(self, g) for g in groups], np.flatnonzero(alone))
        return self._groups

    def __len__(self) -> int:
        return self.size

    def _segments(self, track: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Key index (into the packed table) of each (track, time) pair's segment."""
        found = np.searchsorted(self._search, track + 1j * t, side="right")
        start = self.offsets[track.astype(np.intp)]
        return np.maximum(found - 1, start)

    def _evaluate(self, track: np.ndarray, t: np.ndarray, seg: np.ndarray, out: np.ndarray) -> np.ndarray:
        rows = self._table.take(seg, axis=0)
        segment_values(rows, t, seg, self._kernel, self.keys, self._controls, out)
        if self._single.any():   # a one-key track holds its key (also at non-finite times)
            one = self._single[track.astype(np.intp)]
            if one.any():
                out[one] = self.keys[seg[one]]
        return out

    def sample_at(self, time_s) -> np.ndarray:
        """Every track's orientation, in the order given (identity for a track without keys):
        at one time (a number) (size, 4); at times (k,) (k, size, 4)."""
        times = np.asarray(time_s, dtype=np.float64)
        many = times.ndim > 0
        times = times.reshape(-1)
        k, m = times.shape[0], len(self.tracks)
        result = np.empty((k, self.size, 4))
        result[:] = (1.0, 0.0, 0.0, 0.0)
        if not (m and k):
            return result if many else result[0]
        if not many:
            result[0, self.keyed] = self._evaluate(self._track_index, np.full(m, times[0]),
                                                   self._segments(self._track_index, times[0]), np.empty((m, 4)))
            return result[0]
        # Many times: tracks keyed at the same times (two or more keys) as groups, each group's
        # segment and fraction found once per time; the others by (time, track) pairs, each track's
        # segments at all the times by one searchsorted of its keys.
        grouped, rest = self._time_groups()
        for group in grouped:
            result[:, self.keyed[group.tracks]] = group.sample(times, self)
        if not rest.size:
            return result
        r = rest.shape[0]
        seg = np.empty((k, r), dtype=np.intp)
        for j, i in enumerate(rest.tolist()):
            found = np.searchsorted(self.tracks[i].times, times, side="right") - 1
            seg[:, j] = self.offsets[i] + np.maximum(found, 0)
        seg = seg.reshape(-1)
        t = np.repeat(times, r)
        track = np.tile(self._track_index[rest], k)
        out = np.empty((k * r, 4))
        for start in range(0, k * r, _BLOCK):
            stop = min(start + _BLOCK, k * r)
            self._evaluate(track[start:stop], t[start:stop], seg[start:stop], out[start:stop])
        result[:, self.keyed[rest]] = out.reshape(k, r, 4)
        return result


class _TimeGroup:
    """Tracks with the same key times, sampled together: at each time their segment (the same key
    index in each) and the fraction into it are found once; the slerp is per (time, track), with
    the per-sample kernel's arithmetic (``segment_values``), so the values equal ``sample_at``'s
    to the bit."""

    def __init__(self, pack: PackedTracks, tracks: np.ndarray) -> None:
        self.tracks = tracks
        samplers = [pack.tracks[j].sampler() for j in tracks.tolist()]
        self.times = np.asarray(pack.tracks[int(tracks[0])].times, np.float64)
        table = np.stack([sm._table for sm in samplers], axis=1)   # (keys, tracks, 11)
        self.t0, self.inv_dt = table[:, 0, 9].copy(), table[:, 0, 10].copy()
        self.q0 = np.ascontiguousarray(table[:, :, 0:4])
        self.tangent = np.ascontiguousarray(table[:, :, 4:8])
        self.omega = np.ascontiguousarray(table[:, :, 8])
        special = any(sm.needs_nlerp or sm.needs_squad for sm in samplers)
        self.kernel = np.stack([sm.kernel for sm in samplers], axis=1) if special else None
        self.offsets = pack.offsets[tracks]

    def sample(self, times: np.ndarray, pack: PackedTracks) -> np.ndarray:
        j = np.maximum(np.searchsorted(self.times, times, side="right") - 1, 0)
        u = np.subtract(times, self.t0[j])
        u *= self.inv_dt[j]
        np.clip(u, 0.0, 1.0, out=u)
        angle = np.multiply(u[:, None], self.omega[j])   # (k, tracks)
        sin_angle = np.sin(angle)
        np.cos(angle, out=angle)
        out = np.multiply(self.q0[j], angle[..., None])
        tangent = self.tangent[j]
        tangent *= sin_angle[..., None]
        out += tangent
        if self.kernel is not None:
            kinds = self.kernel[j]
            for code in (QUAT_NLERP, QUAT_SQUAD):
                at, which = np.nonzero(kinds == code)
                if not at.size:
                    continue
                i = self.offsets[which] + j[at]
                if code == QUAT_NLERP:
                    out[at, which] = nlerp(pack.keys[i], pack.keys[i + 1], u[at], shortest=False)
                else:
                    c = pack._controls
                    out[at, which] = squad(pack.keys[i], pack.keys[i + 1], c[i], c[i + 1], u[at])
        return out
