"""Rows of the dope sheet: one group row per object (with its summary keys) and one row per curve.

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
from animeditor.core.properties import all_properties, property_spec
from animeditor.core.target import parse_target
from animeditor.gui.keys.theme import interp_classes

CHANNEL_ROW_PX = 20
GROUP_ROW_PX = 24

_PROPERTY_TITLES = {"rotation_euler": "Rotation", "rotation_quaternion": "Quaternion"}


@dataclass(frozen=True, slots=True)
class DopeRow:
    """A row: ``kind`` is ``"object"`` (group + summary of ``curve_ids``) or ``"channel"`` (one curve)."""

    kind: str
    object_id: str
    curve_ids: tuple[str, ...]
    label: str
    top_px: int
    height_px: int

    @property
    def curve_id(self) -> str:
        return self.curve_ids[0]

    @property
    def center_px(self) -> float:
        return self.top_px + self.height_px / 2.0


def channel_label(document: Document, target: str) -> str:
    """A readable channel name: ``"Location X"``, ``"Rotation Z"``, ``"Morph Weight smile"``."""
    try:
        t = parse_target(target)
    except ValueError:
        return target
    title = _PROPERTY_TITLES.get(t.property, t.property.replace("_", " ").title())
    if t.component is None:
        return title
    if isinstance(t.component, str):
        return f"{title} {t.component}"
    labels: tuple[str, ...] = ()
    try:
        labels = property_spec(t.property).component_labels
    except KeyError:
        pass
    obj = document.objects.get(t.object_id)
    names = obj.component_names.get(t.property, ()) if obj is not None else ()
    if t.component < len(names):
        return f"{title} {names[t.component]}"
    if t.component < len(labels):
        return f"{title} {labels[t.component]}"
    return f"{title} [{t.component}]"


def _channel_sort_key(target: str, order: dict[str, int]) -> tuple:
    try:
        t = parse_target(target)
    except ValueError:
        return (len(order) + 1, target, 0)
    comp = t.component if isinstance(t.component, int) else 0
    return (order.get(t.property, len(order)), t.property, comp, str(t.component))


def build_rows(document: Document, collapsed: set[str], only_objects: set[str] | None = None) -> list[DopeRow]:
    """Rows in display order: objects in document order (then curves of missing objects), each
    followed by its channels in property order (location, rotation, scale, ...) unless collapsed."""
    order = {spec.name: i for i, spec in enumerate(all_properties())}
    by_object: dict[str, list[str]] = {}
    for cid, curve in document.curves.items():
        by_object.setdefault(curve.target.split("/", 1)[0], []).append(cid)
    object_ids = [o for o in document.objects if o in by_object] + [o for o in by_object if o not in document.objects]
    rows: list[DopeRow] = []
    top = 0
    for oid in object_ids:
        if only_objects is not None and oid not in only_objects:
            continue
        cids = sorted(by_object[oid], key=lambda c: _channel_sort_key(document.curves[c].target, order))
        obj = document.objects.get(oid)
        label = obj.name if obj is not None and obj.name else oid
        if obj is None:
            label += " (missing)"
        rows.append(DopeRow("object", oid, tuple(cids), label, top, GROUP_ROW_PX))
        top += GROUP_ROW_PX
        if oid in collapsed:
            continue
        for cid in cids:
            rows.append(DopeRow("channel", oid, (cid,), channel_label(document, document.curves[cid].target),
                                top, CHANNEL_ROW_PX))
            top += CHANNEL_ROW_PX
    return rows


class RowIndex:
    """Finds rows by y (content coordinates, 0 = top of the first row) with a bisection."""

    def __init__(self, rows: list[DopeRow]) -> None:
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

    def find(self, curve_id: str, kind: str = "channel") -> DopeRow | None:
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
