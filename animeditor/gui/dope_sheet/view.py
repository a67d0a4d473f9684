"""View state of the dope sheet shared by its channel list and key canvas (never saved in the document).

Holds the time axis, the vertical scroll, collapsed groups, the "Only Selected" filter, the row
layout, the key caches, the selection split per curve, and the transform previewed during a drag, G
or S (``preview``: the running ``KeyTransform``'s map from the selected keys' frames to where they
would go), so both widgets paint from one source.

"Only Selected" (on by default, as Blender's "Only Show Selected") shows the rows of the selected
objects, and of an armature with selected bones only its own group and those bones' groups; with
nothing selected it shows every row (an empty dope sheet would only puzzle). ``reveal(owner)`` expands
a group and scrolls it into view: the dope sheet calls it when the selection changes.
"""

from __future__ import annotations

from typing import Callable

from dataclasses import replace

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
        self.only_selected = True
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
        objects = set(self.selection.objects)
        only = objects if self.only_selected and objects else None
        rows = build_rows(self.document, self.collapsed, only)
        if only is not None and self.selection.bones:
            rows = _only_selected_bones(rows, self.selection.bones)
        self.index = RowIndex(rows)
        self.cache.forget(self.document.curves)

    @property
    def filtered(self) -> bool:
        """Whether the "Only Selected" filter hides rows right now."""
        return self.only_selected and bool(self.selection.objects)

    def reveal(self, owner: str, visible_px: int) -> bool:
        """Expand ``owner``'s group (an object id or a bone's owner path) and scroll so that its group
        row and as many of its channels as fit are in view; False when no row shows it."""
        if owner in self.collapsed:
            self.collapsed.discard(owner)
            self.rebuild()
        rows = [r for r in self.rows if r.group == owner]
        if not rows:
            return False
        top = rows[0].top_px
        bottom = rows[-1].top_px + rows[-1].height_px
        if top < self.scroll_px or bottom > self.scroll_px + visible_px:
            # the group's first row at the top (or its end at the bottom when it starts in view and fits)
            if top >= self.scroll_px and bottom - top <= visible_px:
                self.scroll_px = bottom - visible_px
            else:
                self.scroll_px = top
        self.clamp_scroll(visible_px)
        return True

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

    def empty_message(self) -> str:
        """What the key area says when it has no rows."""
        doc = self.document
        if not self.filtered:
            return "No animated channels yet: select an object and press I to key it"
        names = [doc.objects[o].name or o for o in self.selection.objects if o in doc.objects]
        who = names[0] if len(names) == 1 else "the selected objects"
        owners = set(self.selection.objects)
        tracks = any(t.target.split("/", 1)[0] in owners for t in doc.rotation_tracks.values())
        if tracks:
            return (f"{who}: only quaternion rotation keys, which the dope sheet does not list "
                    "(untick Only Selected to see every channel)")
        return f"{who}: no keyed channels (press I to key, or untick Only Selected to see every channel)"

    def row_curve_ids(self) -> list[str]:
        """The curves of the rows shown (every channel of a collapsed group too)."""
        return list(dict.fromkeys(c for r in self.rows for c in r.curve_ids))

    def key_frame_range(self) -> tuple[float, float] | None:
        """(first, last) key frame over the rows' curves, or None without keys."""
        lo, hi = np.inf, -np.inf
        for cid in self.row_curve_ids():
            curve = self.document.curves.get(cid)
            if curve is not None and len(curve):
                lo = min(lo, float(curve.times[0]))
                hi = max(hi, float(curve.times[-1]))
        if lo > hi:
            return None
        return lo * self.document.fps, hi * self.document.fps


def _only_selected_bones(rows: list[ChannelRow], bones) -> list[ChannelRow]:
    """``rows`` without the bone groups of unselected bones of armatures that have selected bones,
    laid out again from the top."""
    chosen: dict[str, set[str]] = {}
    for armature_id, bone in bones:
        chosen.setdefault(armature_id, set()).add(bone)
    out: list[ChannelRow] = []
    top = 0
    for row in rows:
        if row.bone is not None and row.object_id in chosen and row.bone not in chosen[row.object_id]:
            continue
        out.append(row if row.top_px == top else replace(row, top_px=top))
        top += row.height_px
    return out
