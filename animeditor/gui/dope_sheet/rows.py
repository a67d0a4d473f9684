"""Rows of the dope sheet: the row index (rows by y) and the per-curve key caches. The rows
themselves (one group row per object, with its summary keys, and one row per curve) come from
``gui.keys.channel_rows``, shared with the curve editor's channel list.

The layout is rebuilt only when the set of curves or objects changes (or a group is collapsed);
per-row key positions are cached on the curve *object* (curves are immutable, so a curve that is
the same object has the same keys), which makes a repaint after a time change cost nothing here.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np

from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document
from animeditor.gui.keys.channel_rows import ChannelRow
from animeditor.gui.keys.theme import interp_classes


class RowIndex:
    """Finds rows by y (content coordinates, 0 = top of the first row) with a bisection."""

    def __init__(self, rows: list[ChannelRow]) -> None:
        self.rows = rows
        self._tops = [r.top_px for r in rows]
        self.height_px = rows[-1].top_px + rows[-1].height_px if rows else 0

    def row_at(self, y: float) -> int | None:
        i = bisect.bisect_right(self._tops, y) - 1
        if 0 <= i < len(self.rows) and y < self.rows[i].top_px + self.rows[i].height_px:
            return i
        return None

    def visible(self, y0: float, y1: float) -> range:
        """Indices of the rows overlapping content ``[y0, y1)``."""
        first = max(bisect.bisect_right(self._tops, y0) - 1, 0)
        last = bisect.bisect_left(self._tops, y1)
        return range(first, min(last, len(self.rows)))

    def find(self, curve_id: str, kind: str = "channel") -> ChannelRow | None:
        return next((r for r in self.rows if r.kind == kind and curve_id in r.curve_ids), None)


@dataclass(frozen=True, slots=True)
class CurveKeys:
    """A curve's keys in display form: ``frames`` (n,) float64 sorted, ``classes`` (n,) int8."""

    curve: Curve
    fps: float
    frames: np.ndarray
    classes: np.ndarray


class KeyCache:
    """Per-curve frames and colour classes, recomputed only when the curve object or fps changes;
    per-object summary frames likewise."""

    def __init__(self) -> None:
        self._curves: dict[str, CurveKeys] = {}
        self._summaries: dict[str, tuple[tuple, np.ndarray]] = {}

    def keys(self, curve_id: str, curve: Curve, fps: float) -> CurveKeys:
        entry = self._curves.get(curve_id)
        if entry is None or entry.curve is not curve or entry.fps != fps:
            frames = np.asarray(curve.times) * fps
            entry = CurveKeys(curve, fps, frames, interp_classes(curve.interp))
            self._curves[curve_id] = entry
        return entry

    def summary(self, object_id: str, document: Document, curve_ids: tuple[str, ...]) -> np.ndarray:
        """(m,) sorted unique frames of the keys of ``curve_ids``."""
        curves = tuple(document.curves.get(c) for c in curve_ids)
        token = (document.fps,) + curves
        hit = self._summaries.get(object_id)
        if hit is not None and len(hit[0]) == len(token) and all(a is b for a, b in zip(hit[0], token)):
            return hit[1]
        parts = [self.keys(c, cv, document.fps).frames for c, cv in zip(curve_ids, curves) if cv is not None]
        frames = np.unique(np.concatenate(parts)) if parts else np.empty(0)
        self._summaries[object_id] = (token, frames)
        return frames

    def forget(self, keep_curve_ids) -> None:
        """Drop entries of curves that no longer exist."""
        keep = set(keep_curve_ids)
        for cid in [c for c in self._curves if c not in keep]:
            del self._curves[cid]
