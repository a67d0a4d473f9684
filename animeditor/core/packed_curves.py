"""Packed evaluation of many curves at one time: the per-frame path of ``evaluate``.

All curves of a document are concatenated into one set of key columns (a "super curve") with
per-curve offsets; a frame then costs one ``searchsorted`` (over complex numbers ``curve + 1j·time``,
which numpy orders lexicographically, so the search is exact per curve) and one pass of the segment
kernels of :mod:`animeditor.core.curve_eval` over all curves at once, instead of one Python call per
curve. The pack is cached per document revision.
"""

from __future__ import annotations

import weakref

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.bezier_eval import horner, segment_polynomials, x_table
from animeditor.core.bezier_inverse import BezierInverse
from animeditor.core.curve_eval import evaluate_segments

_FIELDS = ("times", "values", "handle_left", "handle_right", "interp", "easing", "back", "amplitude", "period_s")
_CODES = {"constant": 0, "linear": 1, "cycle": 2, "cycle_offset": 3, "ping_pong": 4}


class _SuperCurve:
    """Duck-typed Curve columns (what the segment kernels read)."""

    __slots__ = _FIELDS


class PackedCurves:
    """Curves packed for evaluation at a single time.

    ``targets`` (c,) target paths in pack order; ``sample_at(t)`` returns (c,) float64 values equal
    to ``curve.sample([t])`` of each curve.
    """

    def __init__(self, curves) -> None:
        curves = [c for c in curves]
        self.targets = tuple(c.target for c in curves)
        self._curves = curves
        sizes = np.array([len(c) for c in curves], dtype=np.intp)
        self._sizes = sizes
        self.key_counts = sizes  # (c,) keys per curve, in ``targets`` order
        starts = np.zeros(len(curves), dtype=np.intp)
        if len(curves):
            starts[1:] = np.cumsum(sizes)[:-1]
        self._starts = starts
        multi = sizes >= 2
        self._multi = np.flatnonzero(multi)
        self._single = np.flatnonzero(sizes == 1)
        self._single_values = np.array([curves[i].values[0] for i in self._single], dtype=np.float64)
        packed = _SuperCurve()
        for name in _FIELDS:
            parts = [getattr(curves[i], name) for i in self._multi]
            if parts:
                setattr(packed, name, np.concatenate(parts))
            else:
                setattr(packed, name, np.zeros((0, 2) if name.startswith("handle") else 0))
        self._packed = packed
        m = self._multi
        local_starts = np.zeros(len(m), dtype=np.intp)
        if len(m):
            local_starts[1:] = np.cumsum(sizes[m])[:-1]
        self._first = local_starts                       # index of each multi curve's first key
        self._last = local_starts + sizes[m] - 1          # ... and last key
        owner = np.repeat(np.arange(len(m)), sizes[m])
        self._search = owner.astype(np.float64) + 1j * packed.times
        self._x0 = packed.times[self._first] if len(m) else np.zeros(0)
        self._x1 = packed.times[self._last] if len(m) else np.zeros(0)
        self._v0 = packed.values[self._first] if len(m) else np.zeros(0)
        self._v1 = packed.values[self._last] if len(m) else np.zeros(0)
        before = np.array([_CODES[curves[i].extrapolation_before] for i in m], dtype=np.int8)
        after = np.array([_CODES[curves[i].extrapolation_after] for i in m], dtype=np.int8)
        self._before, self._after = before, after
        self._simple = bool(np.all(before == 0) and np.all(after == 0))
        self._owner_ids = np.arange(len(m), dtype=np.float64)
        # Every segment's Bezier polynomials, once (those spanning two curves are never used).
        with np.errstate(all="ignore"):
            self._polynomials = (segment_polynomials(packed.times, packed.values, packed.handle_left,
                                                     packed.handle_right) if len(packed.times) > 1 else None)
            self._x_tables = x_table(self._polynomials[0]) if self._polynomials is not None else None
        # Bezier segments inside a curve (not the joins between curves) get a tabulated inverse.
        self._inverse = None
        if self._polynomials is not None:
            inside = np.ones(len(packed.times) - 1, dtype=bool)
            inside[self._last[:-1]] = False
            bezier = inside & (packed.interp[:-1] == V.BEZIER)
            self._inverse = BezierInverse(self._polynomials[0], bezier)

    def sample_at(self, time_s: float) -> np.ndarray:
        """Every curve's value at ``time_s``. Returns (c,) float64 in ``targets`` order."""
        out = np.zeros(len(self._curves))
        if len(self._single):
            out[self._single] = self._single_values
        m = self._multi
        if not len(m):
            return out
        if self._simple:
            tau = np.clip(np.full(len(m), float(time_s)), self._x0, self._x1)
            values = self._segments(tau)
        else:
            values = self._with_extrapolation(float(time_s))
        out[m] = values
        return out

    def _segments(self, tau: np.ndarray) -> np.ndarray:
        # Segment start key of each curve: the last key with time <= tau, within the curve.
        seg = np.searchsorted(self._search, self._owner_ids + 1j * tau, side="right") - 1
        np.clip(seg, self._first, self._last - 1, out=seg)
        packed = self._packed
        times, keys = packed.times, packed.values
        kind = packed.interp[seg]
        values = keys[seg]  # constant segments, and every time exactly at a key
        linear = np.flatnonzero(kind == V.LINEAR)
        if linear.size:
            i = seg[linear]
            values[linear] += (keys[i + 1] - keys[i]) * (tau[linear] - times[i]) / (times[i + 1] - times[i])
        if self._inverse is None:
            fast = np.zeros(kind.shape[0], dtype=bool)
        else:
            fast = (kind == V.BEZIER) & self._inverse.fast[seg]
            j = np.flatnonzero(fast)
            if j.size:
                i = seg[j]
                local = np.clip(tau[j], times[i], times[i + 1])
                values[j] = horner(self._polynomials[1][:, i], self._inverse.solve(i, local))
        rest = np.flatnonzero((kind > V.LINEAR) & ~fast)  # ill-conditioned Bezier and easing segments
        if rest.size:
            values[rest] = evaluate_segments(packed, tau[rest], seg[rest], self._polynomials, self._x_tables)
        at_key = tau == times[seg]  # exactly the key's value there, as a single curve gives it
        values[at_key] = keys[seg[at_key]]
        # At or beyond the ends: exactly the end keys' values, as a single curve returns them.
        np.copyto(values, self._v0, where=tau <= self._x0)
        np.copyto(values, self._v1, where=tau >= self._x1)
        return values

    def _with_extrapolation(self, t: float) -> np.ndarray:
        # The few curves that cycle or extrapolate linearly are evaluated one by one: exactness over
        # speed there, and the common (constant) case above stays a single vectorised pass.
        tau = np.clip(np.full(len(self._multi), t), self._x0, self._x1)
        values = self._segments(tau)
        special = np.flatnonzero(((self._before != 0) & (t < self._x0)) | ((self._after != 0) & (t > self._x1)))
        for j in special:
            values[j] = self._curves[self._multi[j]].sample(np.array([t]))[0]
        return values


_CACHE: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def packed_curves_for(document) -> PackedCurves:
    """The document's curves packed for evaluation, rebuilt only when the document changed."""
    entry = _CACHE.get(document)
    if entry is not None and entry[0] == document.revision:
        return entry[1]
    packed = PackedCurves(document.curves.values())
    _CACHE[document] = (document.revision, packed)
    return packed
