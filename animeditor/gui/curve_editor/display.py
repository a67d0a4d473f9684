"""What the curve editor draws for each curve: its display mapping and its densely sampled path.

The plot's x is frames and y is the *displayed* value ``y = scale * value + offset``: degrees for
``rotation_euler`` channels, and with "Normalize" each curve scaled to -1...1 (display only; edits
map back through :class:`DisplayMap`). Curves are evaluated with ``Curve.sample`` at pixel resolution
of the visible x range, never through a separate approximation; a sample is recomputed only when
the curve object, its mapping, the range or the resolution changed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pyqtgraph.functions import arrayToQPath
from PySide6.QtGui import QPainterPath

from animeditor.core.curves.curve import Curve
from animeditor.gui.curve_editor.concat import concatenate, window
from animeditor.gui.keys.units import target_display_scale as unit_scale  # degrees for Euler rotations


@dataclass(frozen=True, slots=True)
class DisplayMap:
    """``display = scale * value + offset`` (scale > 0)."""

    scale: float = 1.0
    offset: float = 0.0

    def to_display(self, value):
        return value * self.scale + self.offset

    def to_value(self, display):
        return (display - self.offset) / self.scale


def display_map(curve: Curve, normalize: bool) -> DisplayMap:
    """The mapping of ``curve`` (normalised: its range over the keys, handles and the curve itself
    between the first and last key goes to -1...1; a flat curve goes to 0)."""
    unit = unit_scale(curve.target)
    if not normalize or len(curve) == 0:
        return DisplayMap(unit, 0.0)
    t0, t1 = curve.time_range()
    inside = curve.sample(np.linspace(t0, t1, 257)) if t1 > t0 else np.asarray(curve.values)
    values = np.concatenate([inside, curve.values, curve.handle_left[:, 1], curve.handle_right[:, 1]])
    lo, hi = float(np.min(values)), float(np.max(values))
    if not hi - lo > 1e-12 * max(1.0, abs(hi)):
        return DisplayMap(1.0, -lo)
    return DisplayMap(2.0 / (hi - lo), -(hi + lo) / (hi - lo))


@dataclass(frozen=True, slots=True)
class CurveSamples:
    """A sampled curve in plot coordinates: ``solid_x``/``solid_y`` (k,) between the first and last
    key, ``dashed_x``/``dashed_y`` (m,) the extrapolation before and after (NaN between the sides),
    and their paths."""

    solid_x: np.ndarray
    solid_y: np.ndarray
    dashed_x: np.ndarray
    dashed_y: np.ndarray
    solid: QPainterPath
    dashed: QPainterPath

    @staticmethod
    def build(solid_x, solid_y, dashed_x, dashed_y) -> "CurveSamples":
        solid = arrayToQPath(solid_x, solid_y, connect="all", finiteCheck=False) if solid_x.size else QPainterPath()
        dashed = arrayToQPath(dashed_x, dashed_y, connect="finite", finiteCheck=False) if dashed_x.size else QPainterPath()
        return CurveSamples(solid_x, solid_y, dashed_x, dashed_y, solid, dashed)


_EMPTY = np.empty(0)


def sample_grid(first_frame: float, last_frame: float, count: int) -> np.ndarray:
    """The evenly spaced frames a view samples at (one per pixel column)."""
    return np.linspace(first_frame, last_frame, max(count, 2))


def view_frames(key_frames: np.ndarray, first_frame: float, last_frame: float,
                count: int) -> tuple[np.ndarray, np.ndarray]:
    """Where a channel keyed at ``key_frames`` (n >= 1) is sampled over a view: ``solid_x``, the
    view's frames between its first and last key plus its key frames in the view (so corners sit
    exactly on keys; the end keys always join the path, off screen when the view is inside the key
    range), and ``dashed_x``, the frames before and after its keys (NaN between the two sides)."""
    frames = sample_grid(first_frame, last_frame, count)
    k0, k1 = float(key_frames[0]), float(key_frames[-1])
    lo, hi = np.searchsorted(key_frames, (first_frame, last_frame))
    inside = frames[(frames > k0) & (frames < k1)]
    solid_x = np.unique(np.concatenate([inside, key_frames[lo:hi], [k0, k1]]))
    before, after = frames[frames < k0], frames[frames > k1]
    parts: list = []
    if before.size:
        parts.append(np.concatenate([before, [k0]]))
    if after.size:
        if parts:
            parts.append([np.nan])
        parts.append(np.concatenate([[k1], after]))
    return solid_x, (np.concatenate(parts) if parts else _EMPTY)


def sample_curve(curve: Curve, mapping: DisplayMap, fps: float, first_frame: float, last_frame: float,
                 count: int) -> CurveSamples:
    """Sample ``curve`` at ``count`` frames evenly over ``[first_frame, last_frame]`` plus its key times
    in that range (so corners sit exactly on keys)."""
    if len(curve) == 0:
        return CurveSamples.build(_EMPTY, _EMPTY, _EMPTY, _EMPTY)
    solid_x, dashed_x = view_frames(np.asarray(curve.times) * fps, first_frame, last_frame, count)
    solid_y = mapping.to_display(curve.sample(solid_x / fps))
    finite = np.isfinite(dashed_x)
    dashed_y = np.full(dashed_x.shape, np.nan)
    if finite.any():
        dashed_y[finite] = mapping.to_display(curve.sample(dashed_x[finite] / fps))
    return CurveSamples.build(solid_x, solid_y, dashed_x, dashed_y)


def changed_span(old: Curve, new: Curve, fps: float) -> tuple[float, float] | None | bool:
    """Frames over which ``new`` can differ from ``old``, for two versions of one curve with the same
    keys: ``None`` if nothing changed, the span as (first, last) frames when only inner segments
    changed, ``True`` when the ends (and so the extrapolation) may have changed too."""
    if (old.key_ids != new.key_ids or old.extrapolation_before != new.extrapolation_before
            or old.extrapolation_after != new.extrapolation_after):
        return True
    n = len(new)
    changed = np.zeros(n, dtype=bool)
    for name in ("times", "values", "handle_left", "handle_right", "interp", "easing", "back", "amplitude",
                 "period_s"):
        a, b = getattr(old, name), getattr(new, name)
        if a is not b:
            diff = a != b
            changed |= diff.any(axis=1) if diff.ndim == 2 else diff
    hit = np.flatnonzero(changed)
    if hit.size == 0:
        return None
    first, last = int(hit[0]) - 1, int(hit[-1]) + 1   # the segments touching a changed key
    if first <= 0 or last >= n - 1:
        return True
    return (min(float(old.times[first]), float(new.times[first])) * fps,
            max(float(old.times[last]), float(new.times[last])) * fps)


@dataclass(frozen=True, slots=True)
class _Splice:
    """How to re-sample a span: keep ``solid_x[:left]`` and ``solid_x[right:]``, evaluate ``middle``
    (frames) on keys ``first..last`` of the new curve."""

    left: int
    right: int
    middle: np.ndarray
    first: int
    last: int


def _plan_splice(samples: CurveSamples, curve: Curve, fps: float, span: tuple[float, float],
                 first_frame: float, last_frame: float, count: int) -> _Splice:
    s0, s1 = span
    x = samples.solid_x
    grid = sample_grid(first_frame, last_frame, count)
    grid = grid[(grid > s0) & (grid < s1)]
    # the key frames sample_curve would take: those in the view (first_frame <= f < last_frame)
    key_frames = np.asarray(curve.times) * fps
    lo, hi = np.searchsorted(key_frames, (max(s0, first_frame), last_frame))
    keys = key_frames[lo:hi]
    middle = np.unique(np.concatenate([grid, keys[keys <= s1]]))
    # the keys whose segments cover the span, one more each side for safety
    n = len(curve)
    first = max(int(np.searchsorted(curve.times, s0 / fps, side="right")) - 2, 0)
    last = min(int(np.searchsorted(curve.times, s1 / fps, side="left")) + 1, n - 1)
    return _Splice(int(np.searchsorted(x, s0, side="left")), int(np.searchsorted(x, s1, side="right")),
                   middle, first, last)


def _apply_splice(samples: CurveSamples, plan: _Splice, middle_y: np.ndarray) -> CurveSamples:
    x, y = samples.solid_x, samples.solid_y
    return CurveSamples.build(np.concatenate([x[:plan.left], plan.middle, x[plan.right:]]),
                              np.concatenate([y[:plan.left], middle_y, y[plan.right:]]),
                              samples.dashed_x, samples.dashed_y)


def splice_samples(samples: CurveSamples, curve: Curve, mapping: DisplayMap, fps: float, span: tuple[float, float],
                   first_frame: float, last_frame: float, count: int) -> CurveSamples:
    """``samples`` with the part inside ``span`` (frames) re-sampled from ``curve``: exactly what
    :func:`sample_curve` gives when only the segments inside ``span`` changed. Only the keys
    around the span are evaluated (a window of the curve: evaluating a segment needs only its two
    keys and their handles), so the cost follows the span, not the curve."""
    plan = _plan_splice(samples, curve, fps, span, first_frame, last_frame, count)
    values = window(curve, plan.first, plan.last).sample(plan.middle / fps)
    return _apply_splice(samples, plan, mapping.to_display(values))


class SampleCache:
    """Remembers each curve's samples; reuses them while the curve object and the view are
    unchanged, and re-samples only the changed span when a new version of the curve differs from
    the cached one in a few inner segments (a drag step), for several curves in one evaluation."""

    def __init__(self) -> None:
        self._entries: dict[str, tuple[Curve, tuple, CurveSamples]] = {}

    def get(self, curve_id: str, curve: Curve, mapping: DisplayMap, fps: float, first_frame: float,
            last_frame: float, count: int) -> CurveSamples:
        return self.get_many([(curve_id, curve, mapping)], fps, first_frame, last_frame, count)[0]

    def get_many(self, items, fps: float, first_frame: float, last_frame: float, count: int) -> list[CurveSamples]:
        """Samples of ``(curve_id, curve, mapping)`` items over the same view."""
        out: list[CurveSamples | None] = [None] * len(items)
        pending = []
        for i, (cid, curve, mapping) in enumerate(items):
            token = (mapping, fps, first_frame, last_frame, count)
            hit = self._entries.get(cid)
            span = True
            if hit is not None and hit[1] == token:
                span = None if hit[0] is curve else changed_span(hit[0], curve, fps)
            if span is None:
                out[i] = hit[2]
            elif span is True:
                out[i] = sample_curve(curve, mapping, fps, first_frame, last_frame, count)
            else:
                pending.append((i, _plan_splice(hit[2], curve, fps, span, first_frame, last_frame, count)))
                continue
            self._entries[cid] = (curve, token, out[i])
        if pending:
            windows = [window(items[i][1], plan.first, plan.last) for i, plan in pending]
            if len(windows) == 1:
                values = [windows[0].sample(pending[0][1].middle / fps, fps=fps)]
            else:  # one evaluation for all (see curve_concat)
                joined = concatenate(windows)
                t = np.concatenate([plan.middle / fps + shift for (_, plan), shift in zip(pending, joined.shifts)])
                values = np.split(joined.curve.sample(t, fps=fps), np.cumsum([len(plan.middle) for _, plan in pending])[:-1])
            for (i, plan), y in zip(pending, values):
                cid, curve, mapping = items[i]
                out[i] = _apply_splice(self._entries[cid][2], plan, mapping.to_display(y))
                self._entries[cid] = (curve, (mapping, fps, first_frame, last_frame, count), out[i])
        return out

    def forget(self, keep) -> None:
        keep = set(keep)
        for cid in [c for c in self._entries if c not in keep]:
            del self._entries[cid]
