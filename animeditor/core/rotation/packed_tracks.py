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

from animeditor.core.rotation.quaternion_keys import _TABLE_WIDTH, segment_values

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
        # Many times: each track's segments at all the times by one searchsorted of its own keys.
        seg = np.empty((k, m), dtype=np.intp)
        for j, track in enumerate(self.tracks):
            found = np.searchsorted(track.times, times, side="right") - 1
            seg[:, j] = self.offsets[j] + np.maximum(found, 0)
        seg = seg.reshape(-1)
        t = np.repeat(times, m)
        out = np.empty((k * m, 4))
        for start in range(0, k * m, _BLOCK):
            stop = min(start + _BLOCK, k * m)
            self._evaluate(self._track_index[np.arange(start, stop) % m], t[start:stop], seg[start:stop],
                           out[start:stop])
        result[:, self.keyed] = out.reshape(k, m, 4)
        return result
