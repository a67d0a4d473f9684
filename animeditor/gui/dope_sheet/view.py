"""View state of the dope sheet shared by its channel list and key canvas (never saved in the document).

Holds the time axis, the vertical scroll, collapsed groups, the row layout, the key caches, the
selection split per curve, and the transform previewed during a drag, G or S (``preview``: the running
``KeyTransform``'s map from the selected keys' frames to where they would go), so both widgets paint
from one source.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from animeditor.core.document import Document
from animeditor.gui.dope_sheet.rows import KeyCache, RowIndex
from animeditor.gui.keys.channel_rows import ChannelRow, build_rows
from animeditor.gui.keys.time_ruler import TimeAxis


class DopeSheetView:
    """Everything the dope sheet paints from, besides the document."""

    def __init__(self, document: Document, selection) -> None:
        self.document = document
        self.selection = selection
        self.axis = TimeAxis()
        self.scroll_px = 0
        self.collapsed: set[str] = set()
        self.only_selected = False
        self.cache = KeyCache()
        self.index = RowIndex([])
        self.preview: Callable[[np.ndarray], np.ndarray] | None = None
        self.preview_shift_frames: float | None = None  # set when the preview is a plain shift in time
        self.selection_version = 0
        self._selected: dict[str, set[str]] = {}
        self._masks: dict[str, tuple[object, np.ndarray]] = {}
        self._summaries: dict[str, tuple[tuple, np.ndarray, np.ndarray]] = {}
        self.selection_changed()

    # ----------------------------------------------------------------- layout
    def rebuild(self) -> None:
        """Recompute the rows (when curves/objects change, a group collapses or the filter changes)."""
        only = set(self.selection.objects) if self.only_selected else None
        self.index = RowIndex(build_rows(self.document, self.collapsed, only))
        self.cache.forget(self.document.curves)

    @property
    def rows(self) -> list[ChannelRow]:
        return self.index.rows

    def clamp_scroll(self, visible_px: int) -> None:
        self.scroll_px = int(max(0, min(self.scroll_px, self.index.height_px - visible_px)))

    # ----------------------------------------------------------------- selection
    def selection_changed(self) -> None:
        selected: dict[str, set[str]] = {}
        for cid, kid in self.selection.keys:
            selected.setdefault(cid, set()).add(kid)
        self._selected = selected
        self.selection_version += 1
        self._masks.clear()
        self._summaries.clear()

    def selected_mask(self, curve_id: str) -> np.ndarray:
        """(n,) bool: which keys of the curve are selected (cached per curve object and selection)."""
        curve = self.document.curves[curve_id]
        hit = self._masks.get(curve_id)
        if hit is not None and hit[0] is curve:
            return hit[1]
        mask = np.zeros(len(curve), dtype=bool)
        for kid in self._selected.get(curve_id, ()):
            if kid in curve.key_ids:
                mask[curve.index_of(kid)] = True
        self._masks[curve_id] = (curve, mask)
        return mask

    def has_selected(self, curve_id: str) -> bool:
        return bool(self._selected.get(curve_id))

    def summary_split(self, row: ChannelRow) -> tuple[np.ndarray, np.ndarray]:
        """(unselected frames, selected frames) of an object row: sorted unique key frames of its
        channels, split by whether the key there is selected (a frame can be in both)."""
        doc = self.document
        curves = tuple(doc.curves.get(c) for c in row.curve_ids)
        token = (doc.fps,) + curves
        hit = self._summaries.get(row.group)
        if hit is not None and len(hit[0]) == len(token) and all(a is b for a, b in zip(hit[0], token)):
            return hit[1], hit[2]
        if not any(self.has_selected(c) for c in row.curve_ids):
            unselected, selected = self.cache.summary(row.group, doc, row.curve_ids), np.empty(0)
        else:
            un, se = [], []
            for cid, curve in zip(row.curve_ids, curves):
                if curve is None:
                    continue
                frames = self.cache.keys(cid, curve, doc.fps).frames
                mask = self.selected_mask(cid)
                un.append(frames[~mask])
                se.append(frames[mask])
            unselected = np.unique(np.concatenate(un)) if un else np.empty(0)
            selected = np.unique(np.concatenate(se)) if se else np.empty(0)
        self._summaries[row.group] = (token, unselected, selected)
        return unselected, selected

    # ----------------------------------------------------------------- queries
    def keys_in_frames(self, row: ChannelRow, first_frame: float, last_frame: float) -> list[tuple[str, str]]:
        """``(curve_id, key_id)`` of the keys of the row (all channels of an object row) within
        ``[first_frame, last_frame]``."""
        out = []
        for cid in row.curve_ids:
            curve = self.document.curves.get(cid)
            if curve is None:
                continue
            frames = self.cache.keys(cid, curve, self.document.fps).frames
            lo = np.searchsorted(frames, first_frame, side="left")
            hi = np.searchsorted(frames, last_frame, side="right")
            out += [(cid, curve.key_ids[i]) for i in range(int(lo), int(hi))]
        return out

    def key_frame_range(self) -> tuple[float, float] | None:
        """(first, last) key frame over the rows' curves, or None without keys."""
        lo, hi = np.inf, -np.inf
        for cid, curve in self.document.curves.items():
            if len(curve):
                lo = min(lo, float(curve.times[0]))
                hi = max(hi, float(curve.times[-1]))
        if lo > hi:
            return None
        return lo * self.document.fps, hi * self.document.fps
