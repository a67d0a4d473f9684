"""Rotation tracks: keys holding unit quaternions, interpolated together as one rotation.

Semantics, stated once because users meet both: Euler curves (``rotation_euler[0..2]``) are three
scalar curves interpolated per angle, so keys 0° → 720° spin two full turns; a quaternion track
interpolates between orientations and, with ``shortest_arc`` (the default), takes the shortest way
(q and −q are the same rotation), so the same keys do not spin at all. ``shortest_arc=False`` keeps
the arc as keyed (a key and its negation then make a full 360° turn).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from animeditor.core.rotation.quaternion_keys import QUAT_INTERPOLATIONS as ROTATION_INTERPOLATIONS
from animeditor.core.rotation.quaternion_keys import QuaternionKeys

ROTATION_INTERP_CODE = {name: i for i, name in enumerate(ROTATION_INTERPOLATIONS)}
# The per-track settings: the arc rule and the channel toggles (``mute``: not evaluated, the
# rotation keeps its rest value; ``lock``: its keys are not editable; ``hide``: not drawn in the
# curve editor), kept by every edit through :meth:`RotationTrack.settings`.
TRACK_SETTINGS = ("shortest_arc", "mute", "lock", "hide")


@dataclass(frozen=True, slots=True, eq=False)
class RotationTrack:
    """Quaternion keys of ``target`` (``"<object>/rotation_quaternion"``).

    ``times`` (n,) float64 seconds strictly increasing; ``values`` (n, 4) unit quaternions (w, x, y, z);
    ``interp`` (n,) int8 codes of ROTATION_INTERPOLATIONS (the segment starting at each key);
    ``key_ids`` n unique strings.

    The keys' segment table (``core.rotation.quaternion_keys.QuaternionKeys``: checked, aligned for
    the shorter arc) is built on the first sample and kept with the value: a track never changes,
    an edit makes a new one, so every later sample of it (every frame of playback, export, packing
    into ``core.rotation.packed_tracks``) skips that work.
    """

    target: str
    key_ids: tuple[str, ...]
    times: np.ndarray
    values: np.ndarray
    interp: np.ndarray
    shortest_arc: bool = True
    mute: bool = False
    lock: bool = False
    hide: bool = False
    _sampler: object = field(default_factory=lambda: None, init=False, repr=False, compare=False)

    @staticmethod
    def from_keys(target: str, keys, *, shortest_arc: bool = True, mute: bool = False, lock: bool = False,
                  hide: bool = False) -> "RotationTrack":
        """Build from ``(id, time_s, (w, x, y, z), interp_name)`` tuples (sorted here; normalised)."""
        rows = sorted(keys, key=lambda k: k[1])
        n = len(rows)
        times = np.array([r[1] for r in rows], dtype=np.float64).reshape(n)
        values = np.array([r[2] for r in rows], dtype=np.float64).reshape(n, 4)
        for name in (r[3] for r in rows):
            if name not in ROTATION_INTERP_CODE:
                raise ValueError(f"unknown rotation interpolation {name!r}; expected one of "
                                 f"{', '.join(ROTATION_INTERPOLATIONS)}")
        interp = np.array([ROTATION_INTERP_CODE[r[3]] for r in rows], dtype=np.int8).reshape(n)
        return RotationTrack.from_arrays(target, [r[0] for r in rows], times, values, interp,
                                         shortest_arc=shortest_arc, mute=mute, lock=lock, hide=hide)

    @staticmethod
    def from_arrays(target, key_ids, times, values, interp, *, shortest_arc: bool = True, mute: bool = False,
                    lock: bool = False, hide: bool = False) -> "RotationTrack":
        """Build from columns (sorted by time); quaternions are normalised, zero ones rejected."""
        times = np.array(times, dtype=np.float64).reshape(-1)
        n = times.shape[0]
        values = np.array(values, dtype=np.float64).reshape(n, 4)
        interp = np.array(interp, dtype=np.int8).reshape(n)
        if len(key_ids) != n or len(set(key_ids)) != n:
            raise ValueError(f"rotation track {target!r}: expected {n} unique key ids, got {len(set(key_ids))}")
        if n > 1 and not np.all(np.diff(times) > 0):
            raise ValueError(f"rotation track {target!r}: key times must be strictly increasing")
        norms = np.linalg.norm(values, axis=1)
        if np.any(norms < 1e-12) or not np.all(np.isfinite(values)):
            raise ValueError(f"rotation track {target!r}: every key needs a finite non-zero quaternion")
        values = values / norms[:, None]
        for a in (times, values, interp):
            a.setflags(write=False)
        return RotationTrack(target, tuple(key_ids), times, values, interp, bool(shortest_arc), bool(mute),
                             bool(lock), bool(hide))

    def settings(self) -> dict:
        """The per-track :data:`TRACK_SETTINGS` as keyword arguments (for building a changed copy)."""
        return {name: getattr(self, name) for name in TRACK_SETTINGS}

    def __len__(self) -> int:
        return self.times.shape[0]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RotationTrack):
            return NotImplemented
        return (self.target == other.target and self.key_ids == other.key_ids
                and self.shortest_arc == other.shortest_arc and self.mute == other.mute
                and self.lock == other.lock and self.hide == other.hide and np.array_equal(self.times, other.times)
                and np.array_equal(self.values, other.values) and np.array_equal(self.interp, other.interp))

    __hash__ = None  # type: ignore[assignment]

    def index_of(self, key_id: str) -> int:
        try:
            return self.key_ids.index(key_id)
        except ValueError:
            raise KeyError(f"rotation track {self.target!r} has no key {key_id!r}") from None

    def sample(self, times_s) -> np.ndarray:
        """Orientation at ``times_s`` ((m,) seconds). Returns (m, 4) unit quaternions (w, x, y, z)."""
        t = np.asarray(times_s, dtype=np.float64).reshape(-1)
        if len(self) == 0:
            out = np.zeros((t.shape[0], 4))
            out[:, 0] = 1.0
            return out
        return self.sampler().sample(t)

    def sampler(self) -> QuaternionKeys:
        """The keys' segment table (built once per track value; the track must have keys)."""
        sampler = self._sampler
        if sampler is None:
            sampler = QuaternionKeys(self.times, self.values, self.interp, shortest=self.shortest_arc)
            object.__setattr__(self, "_sampler", sampler)
        return sampler
