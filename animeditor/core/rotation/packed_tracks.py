"""Many rotation tracks sampled at one time in a handful of numpy calls.

An imported character has a quaternion track per joint: sampling them one by one costs a Python
call chain per track per frame. :class:`PackedTracks` builds, once per document revision, the
segment tables ``core.rotation.quaternion_keys`` builds per call (each segment's start quaternion,
unit tangent of its slerp arc, arc angle Ω, start time and 1/Δt; the key signs aligned for the
shorter arc where the track asks), all tracks' rows concatenated; ``sample_at(t)`` then finds every
track's segment at once (the number of its keys at or before t, by one ``reduceat``) and evaluates
the slerp kernel for all tracks together. Segments that are nlerp (and slerp ones with a tiny arc,
as the kernel does) are evaluated vectorised too; squad segments go through the single-track
kernel. Results equal ``RotationTrack.sample`` (same tables, same arithmetic).
"""

from __future__ import annotations

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.interpolation import SLERP_NLERP_THRESHOLD_RAD, nlerp, slerp_frame
from animeditor.core.rotation.quaternion_keys import QUAT_CONSTANT, QUAT_NLERP, QUAT_SLERP, QUAT_SQUAD


class PackedTracks:
    """The segment tables of ``tracks`` (a sequence of ``RotationTrack``), ready to sample at a time."""

    def __init__(self, tracks) -> None:
        all_tracks = tuple(tracks)
        self.size = len(all_tracks)
        self.keyed = np.array([i for i, t in enumerate(all_tracks) if len(t)], dtype=np.intp)
        self.tracks = tuple(all_tracks[i] for i in self.keyed)   # only tracks with keys are packed
        m = len(self.tracks)
        counts = np.array([len(t) for t in self.tracks], dtype=np.intp)
        self.counts = counts
        self.offsets = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.intp) if m else np.zeros(0, np.intp)
        total = int(counts.sum())
        self.times = np.empty(total)
        self.q0 = np.empty((total, 4))
        self.tangent = np.zeros((total, 4))
        self.omega = np.zeros(total)
        self.inv_dt = np.zeros(total)
        self.kernel = np.zeros(total, dtype=np.int64)
        self.keys = np.empty((total, 4))
        self.squad_tracks = []
        for j, track in enumerate(self.tracks):
            n = len(track)
            if n == 0:
                continue
            a = self.offsets[j]
            keys = quat.normalize(track.values)
            if track.shortest_arc:
                keys = quat.align_hemisphere(keys)
            self.keys[a:a + n] = keys
            self.times[a:a + n] = track.times
            self.q0[a:a + n] = keys
            kernel = track.interp.astype(np.int64).copy()
            kernel[-1] = QUAT_CONSTANT
            if n > 1:
                q0, tangent, omega, _ = slerp_frame(keys[:-1], keys[1:], shortest=False)
                self.q0[a:a + n - 1] = q0
                self.tangent[a:a + n - 1] = tangent
                self.omega[a:a + n - 1] = omega
                self.inv_dt[a:a + n - 1] = 1.0 / np.diff(track.times)
                kernel[(kernel == QUAT_SLERP) & (self.omega[a:a + n] < SLERP_NLERP_THRESHOLD_RAD)] = QUAT_NLERP
            omega_view = self.omega[a:a + n]
            omega_view[kernel == QUAT_CONSTANT] = 0.0
            self.kernel[a:a + n] = kernel
            if np.any(kernel == QUAT_SQUAD):
                self.squad_tracks.append(j)
        self.has_nlerp = bool(np.any(self.kernel == QUAT_NLERP))
        self.squad = np.array(self.squad_tracks, dtype=np.intp)

    def __len__(self) -> int:
        return self.size

    def sample_at(self, time_s: float) -> np.ndarray:
        """(m, 4) every track's orientation at ``time_s``, in the order given (identity for a track
        without keys)."""
        result = np.empty((self.size, 4))
        result[:] = (1.0, 0.0, 0.0, 0.0)
        if not self.tracks:
            return result
        t = float(time_s)
        m = len(self.tracks)
        out = np.empty((m, 4))
        at_or_before = np.add.reduceat((self.times <= t).astype(np.intp), self.offsets)
        seg = self.offsets + np.maximum(at_or_before - 1, 0)
        u = np.clip((t - self.times[seg]) * self.inv_dt[seg], 0.0, 1.0)
        angle = u * self.omega[seg]
        np.multiply(self.q0[seg], np.cos(angle)[:, None], out=out)
        out += self.tangent[seg] * np.sin(angle)[:, None]
        if self.has_nlerp:
            sel = np.flatnonzero(self.kernel[seg] == QUAT_NLERP)
            if sel.size:
                i = seg[sel]
                out[sel] = nlerp(self.keys[i], self.keys[i + 1], u[sel], shortest=False)
        for j in self.squad:
            out[j] = self.tracks[j].sample(np.array([t]))[0]
        result[self.keyed] = out
        return result
