"""F-curves: one animated scalar channel as an immutable, column-stored set of keys.

A :class:`Curve` keeps its keys as parallel read-only numpy arrays (struct of arrays), sorted by time,
so evaluation is vectorised and a project with a million keys loads without a million objects.
:class:`Key` is the row view used by editors and edits. Handles are *absolute* ``(time_s, value)``
points, as in Blender; handles of ``vector``/``auto``/``auto_clamped`` keys are derived from the
neighbouring keys by :func:`animeditor.core.curves.bezier_handles.recalc_handles`, which every constructor
here runs, so a Curve never holds stale derived handles.

The channel toggles ``mute`` (evaluation skips the curve: its property keeps its rest value), ``lock``
(edits of its keys are refused, see ``core.channel_flags``) and ``hide`` (the curve editor does not
draw it) are per-curve settings; :meth:`Curve.sample` itself ignores them.

Evaluation (:meth:`Curve.sample`) follows Blender 3.4 at the edges too: exact cycle seams land on the
key Blender lands on, and a time within 1e-4 frames of a key gives the key's value (so it takes the
document's ``fps``; :mod:`animeditor.core.curves.curve_eval` states the rule).

The kernels this module calls (``bezier_handles``, ``curve_eval``) take columns, not a Curve, and do
not import this module: the dependency goes one way.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Sequence

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.bezier_handles import recalc_handles
from animeditor.core.curves.curve_eval import DEFAULT_FPS, sample_curve


def readonly(array: np.ndarray) -> np.ndarray:
    """Return ``array`` marked read-only (values are shared between immutable curves)."""
    array.setflags(write=False)
    return array


@dataclass(frozen=True, slots=True)
class Key:
    """One key of a curve, as a row. Handles are absolute ``(time_s, value)`` points.

    ``handle_left``/``handle_right`` may be ``None`` for derived handle types (and for free/aligned
    handles of a new key, which then start where ``auto_clamped`` would put them).
    ``period_s`` is the elastic period in seconds (Blender keeps frames; 4.1 frames at 24 fps).
    """

    id: str
    time_s: float
    value: float
    interp: str = "bezier"
    easing: str = "auto"
    handle_left: tuple[float, float] | None = None
    handle_right: tuple[float, float] | None = None
    handle_left_type: str = "auto_clamped"
    handle_right_type: str = "auto_clamped"
    back: float = V.DEFAULT_BACK
    amplitude: float = V.DEFAULT_AMPLITUDE
    period_s: float = V.DEFAULT_PERIOD_S


@dataclass(frozen=True, slots=True, eq=False)
class Curve:
    """An F-curve: keys sorted by strictly increasing time, stored column-wise.

    Arrays (n = number of keys, all read-only):
      times (n,) float64 seconds; values (n,) float64;
      handle_left, handle_right (n, 2) float64 absolute (time_s, value);
      handle_left_type, handle_right_type, interp, easing (n,) int8 codes of ``vocabulary``;
      back, amplitude, period_s (n,) float64 easing parameters.
    ``key_ids`` is a tuple of n unique strings that survive every edit.
    :data:`KEY_COLUMNS` names the per-key arrays and :data:`SETTINGS` the per-curve settings;
    :meth:`replace` is the one way to make a changed copy.
    """

    target: str
    key_ids: tuple[str, ...]
    times: np.ndarray
    values: np.ndarray
    handle_left: np.ndarray
    handle_right: np.ndarray
    handle_left_type: np.ndarray
    handle_right_type: np.ndarray
    interp: np.ndarray
    easing: np.ndarray
    back: np.ndarray
    amplitude: np.ndarray
    period_s: np.ndarray
    extrapolation_before: str = "constant"
    extrapolation_after: str = "constant"
    auto_smoothing: str = "none"
    mute: bool = False
    lock: bool = False
    hide: bool = False
    _index: dict = field(default=None, repr=False, compare=False)  # type: ignore[assignment]

    # ----------------------------------------------------------------- construction
    @staticmethod
    def from_keys(target: str, keys: Iterable[Key], *, extrapolation_before: str = "constant",
                  extrapolation_after: str = "constant", auto_smoothing: str = "none",
                  mute: bool = False, lock: bool = False, hide: bool = False) -> "Curve":
        """Build a curve from key rows (any order; sorted here). Equal times raise ValueError."""
        rows = sorted(keys, key=lambda k: k.time_s)
        n = len(rows)
        hl = np.empty((n, 2))
        hr = np.empty((n, 2))
        missing = np.zeros(n, dtype=bool)
        for i, k in enumerate(rows):
            if k.handle_left is None or k.handle_right is None:
                missing[i] = True
                hl[i] = (k.time_s, k.value)
                hr[i] = (k.time_s, k.value)
            else:
                hl[i] = k.handle_left
                hr[i] = k.handle_right
        columns = dict(
            key_ids=tuple(k.id for k in rows),
            times=np.array([k.time_s for k in rows], dtype=np.float64),
            values=np.array([k.value for k in rows], dtype=np.float64),
            handle_left=hl,
            handle_right=hr,
            handle_left_type=np.array([V.HANDLE_CODE[V.check_name("handle type", k.handle_left_type, V.HANDLE_TYPES)] for k in rows], dtype=np.int8),
            handle_right_type=np.array([V.HANDLE_CODE[V.check_name("handle type", k.handle_right_type, V.HANDLE_TYPES)] for k in rows], dtype=np.int8),
            interp=np.array([V.INTERP_CODE[V.check_name("interpolation", k.interp, V.INTERPOLATIONS)] for k in rows], dtype=np.int8),
            easing=np.array([V.EASING_CODE[V.check_name("easing", k.easing, V.EASINGS)] for k in rows], dtype=np.int8),
            back=np.array([k.back for k in rows], dtype=np.float64),
            amplitude=np.array([k.amplitude for k in rows], dtype=np.float64),
            period_s=np.array([k.period_s for k in rows], dtype=np.float64),
        )
        return Curve.from_arrays(target, extrapolation_before=extrapolation_before,
                                 extrapolation_after=extrapolation_after,
                                 auto_smoothing=auto_smoothing, mute=mute, lock=lock, hide=hide,
                                 missing_handles=missing, **columns)

    @staticmethod
    def from_arrays(target: str, *, key_ids: Sequence[str], times, values, handle_left=None,
                    handle_right=None, handle_left_type=None, handle_right_type=None, interp=None,
                    easing=None, back=None, amplitude=None, period_s=None,
                    extrapolation_before: str = "constant", extrapolation_after: str = "constant",
                    auto_smoothing: str = "none", mute: bool = False, lock: bool = False,
                    hide: bool = False, missing_handles=None) -> "Curve":
        """Build a curve from columns (already sorted by time); omitted columns take defaults.

        ``missing_handles`` (n,) bool marks free/aligned keys whose handles were not given: they are
        placed where ``auto_clamped`` would put them. Derived handles are always recomputed.
        """
        times = np.array(times, dtype=np.float64).reshape(-1)
        n = times.shape[0]
        values = np.array(values, dtype=np.float64).reshape(-1)
        if values.shape[0] != n or len(key_ids) != n:
            raise ValueError(f"curve {target!r}: {n} times, {values.shape[0]} values, {len(key_ids)} ids")
        if n > 1 and not np.all(np.diff(times) > 0):
            i = int(np.argmin(np.diff(times) > 0))
            raise ValueError(f"curve {target!r}: key times must be strictly increasing; "
                             f"key {i + 1} at {times[i + 1]!r} s follows key {i} at {times[i]!r} s")
        if len(set(key_ids)) != n:
            raise ValueError(f"curve {target!r}: key ids must be unique")
        for name in ("extrapolation_before", "extrapolation_after"):
            V.check_name("extrapolation", locals()[name], V.EXTRAPOLATIONS)
        V.check_name("auto_smoothing", auto_smoothing, V.AUTO_SMOOTHINGS)

        def col(a, fill, dtype):
            if a is None:
                return np.full(n, fill, dtype=dtype)
            out = np.array(a, dtype=dtype).reshape(-1)
            if out.shape[0] != n:
                raise ValueError(f"curve {target!r}: a key column has {out.shape[0]} entries for {n} keys")
            return out

        def handles(a):
            if a is None:
                return np.stack([times, values], axis=1)
            out = np.array(a, dtype=np.float64).reshape(n, 2)
            return out

        if missing_handles is not None:
            missing_handles = np.asarray(missing_handles, dtype=bool).reshape(-1)
            if missing_handles.shape[0] != n:
                raise ValueError(f"curve {target!r}: missing_handles has {missing_handles.shape[0]} entries for {n} keys")
        handle_left_type = col(handle_left_type, V.H_AUTO_CLAMPED, np.int8)
        handle_right_type = col(handle_right_type, V.H_AUTO_CLAMPED, np.int8)
        handle_left, handle_right = recalc_handles(
            times, values, handles(handle_left), handles(handle_right), handle_left_type, handle_right_type,
            extrapolation_before, extrapolation_after, auto_smoothing, missing_handles=missing_handles)
        return Curve(
            target=target,
            key_ids=tuple(key_ids),
            times=times,
            values=values,
            handle_left=handle_left,
            handle_right=handle_right,
            handle_left_type=handle_left_type,
            handle_right_type=handle_right_type,
            interp=col(interp, V.BEZIER, np.int8),
            easing=col(easing, V.EASE_AUTO, np.int8),
            back=col(back, V.DEFAULT_BACK, np.float64),
            amplitude=col(amplitude, V.DEFAULT_AMPLITUDE, np.float64),
            period_s=col(period_s, V.DEFAULT_PERIOD_S, np.float64),
            extrapolation_before=extrapolation_before,
            extrapolation_after=extrapolation_after,
            auto_smoothing=auto_smoothing,
            mute=bool(mute),
            lock=bool(lock),
            hide=bool(hide),
        )

    def replace(self, **changes) -> "Curve":
        """A copy with some of ``target``, ``key_ids``, the :data:`KEY_COLUMNS` and the :data:`SETTINGS`
        replaced, built by :meth:`from_arrays`: validated (times strictly increasing, ids unique,
        names known), derived handles recomputed, arrays copied and read-only. The columns must be
        in time order (edits that reorder keys select their rows first)."""
        unknown = set(changes).difference(_REPLACEABLE)
        if unknown:
            raise TypeError(f"Curve.replace: unknown field(s) {', '.join(sorted(unknown))}")
        fields = {name: getattr(self, name) for name in ("key_ids",) + KEY_COLUMNS + SETTINGS}
        fields.update(changes)
        target = fields.pop("target", self.target)
        return Curve.from_arrays(target, **fields)

    def __post_init__(self) -> None:
        for name in KEY_COLUMNS:
            a = getattr(self, name)
            if a.flags.writeable:
                a.setflags(write=False)

    # ----------------------------------------------------------------- queries
    def __len__(self) -> int:
        return self.times.shape[0]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Curve):
            return NotImplemented
        return (self.target == other.target and self.key_ids == other.key_ids
                and self.extrapolation_before == other.extrapolation_before
                and self.extrapolation_after == other.extrapolation_after
                and self.auto_smoothing == other.auto_smoothing
                and self.mute == other.mute and self.lock == other.lock and self.hide == other.hide
                and all(np.array_equal(getattr(self, n), getattr(other, n)) for n in KEY_COLUMNS))

    __hash__ = None  # type: ignore[assignment]

    def index_of(self, key_id: str) -> int:
        """Position of the key with this id (KeyError naming the id if absent)."""
        index = self._index
        if index is None:
            index = {k: i for i, k in enumerate(self.key_ids)}
            object.__setattr__(self, "_index", index)
        try:
            return index[key_id]
        except KeyError:
            raise KeyError(f"curve {self.target!r} has no key {key_id!r}") from None

    def key(self, i: int) -> Key:
        """The key at position ``i`` as a row."""
        return Key(
            id=self.key_ids[i], time_s=float(self.times[i]), value=float(self.values[i]),
            interp=V.INTERPOLATIONS[self.interp[i]], easing=V.EASINGS[self.easing[i]],
            handle_left=(float(self.handle_left[i, 0]), float(self.handle_left[i, 1])),
            handle_right=(float(self.handle_right[i, 0]), float(self.handle_right[i, 1])),
            handle_left_type=V.HANDLE_TYPES[self.handle_left_type[i]],
            handle_right_type=V.HANDLE_TYPES[self.handle_right_type[i]],
            back=float(self.back[i]), amplitude=float(self.amplitude[i]), period_s=float(self.period_s[i]),
        )

    def keys(self) -> list[Key]:
        """All keys as rows, in time order."""
        return [self.key(i) for i in range(len(self))]

    def sample(self, times_s, fps: float = DEFAULT_FPS) -> np.ndarray:
        """Evaluate at ``times_s`` (any shape, seconds). Returns float64 values of the same shape.

        ``fps`` is the document's: a time within 1e-4 frames of a key (inside the key range, after
        the cycle mapping) gives the key's value, as in Blender (see ``curve_eval``); without it,
        ``DEFAULT_FPS`` (24)."""
        t = np.asarray(times_s, dtype=np.float64)
        return sample_curve(self, t.reshape(-1), fps).reshape(t.shape)

    def settings(self) -> dict:
        """The per-curve :data:`SETTINGS` as keyword arguments (for building a changed copy)."""
        return {name: getattr(self, name) for name in SETTINGS}

    def time_range(self) -> tuple[float, float]:
        """(first, last) key time in seconds; (0, 0) for an empty curve."""
        if len(self) == 0:
            return (0.0, 0.0)
        return (float(self.times[0]), float(self.times[-1]))


# The per-key columns of a Curve (each an (n,) or (n, 2) array), and its per-curve settings: listed
# once here; edits, packing and evaluation take their column names from these.
KEY_COLUMNS = ("times", "values", "handle_left", "handle_right", "handle_left_type", "handle_right_type",
               "interp", "easing", "back", "amplitude", "period_s")
SETTINGS = ("extrapolation_before", "extrapolation_after", "auto_smoothing", "mute", "lock", "hide")
_REPLACEABLE = frozenset(("target", "key_ids") + KEY_COLUMNS + SETTINGS)


__all__ = ["KEY_COLUMNS", "SETTINGS", "Curve", "Key", "readonly"]
