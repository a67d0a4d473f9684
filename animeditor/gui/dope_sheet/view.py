"""View state of the dope sheet shared by its channel list and key canvas (never saved in the document).

Holds the time axis, the vertical scroll, collapsed groups, the "Only Selected" filter, the row
layout (curves and rotation tracks: ``rows.build_sheet_rows``), the key caches, the selection split
per channel, and the transform previewed during a drag, G or S (``preview``: the running
``KeyTransform``'s map from the selected keys' frames to where they would go), so both widgets paint
from one source. A rotation track's keys are selected as ``(track_id, key_id)`` pairs, as curve keys
are ``(curve_id, key_id)`` (``gui.keys.mocap_commands`` reads them so too); a pair names the curve
when a curve has that id.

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
from animeditor.gui.dope_sheet.rows import TRACKS, KeyCache, RowIndex, SheetRow, build_sheet_rows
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
        self.track_ids_laid_out: frozenset[str] = frozenset()  # the tracks the rows were built with
        self._selected: dict[str, set[str]] = {}
        self._masks: dict[tuple[str, str], tuple[object, np.ndarray]] = {}  # by (collection, id)
        self._summaries: dict[str, tuple[tuple, np.ndarray, np.ndarray]] = {}
        self.selection_changed()

    # ----------------------------------------------------------------- layout
    def rebuild(self) -> None:
        """Recompute the rows (when curves/objects change, a group collapses or the filter changes)."""
        objects = set(self.selection.objects)
        only = objects if self.only_selected and objects else None
        rows = build_sheet_rows(self.document, self.collapsed, only)
        if only is not None and self.selection.bones:
            rows = _only_selected_bones(rows, self.selection.bones)
        self.index = RowIndex(rows)
        self.track_ids_laid_out = frozenset(self.document.rotation_tracks)
        self.cache.forget(self.document.curves, self.document.rotation_tracks)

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
    def rows(self) -> list[SheetRow]:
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
        return self._mask("curves", curve_id)

    def selected_track_mask(self, track_id: str) -> np.ndarray:
        """(n,) bool: which keys of the rotation track are selected (cached likewise)."""
        return self._mask(TRACKS, track_id)

    def row_mask(self, row: SheetRow) -> np.ndarray:
        """The selected mask of a channel or track row's keys."""
        return self.selected_track_mask(row.channel_id) if row.kind == "track" else self.selected_mask(row.curve_id)

    def _mask(self, collection: str, channel_id: str) -> np.ndarray:
        channel = getattr(self.document, collection)[channel_id]
        hit = self._masks.get((collection, channel_id))
        if hit is not None and hit[0] is channel:
            return hit[1]
        mask = np.zeros(len(channel), dtype=bool)
        chosen = self._selected.get(channel_id, ())
        if chosen:
            index = {kid: i for i, kid in enumerate(channel.key_ids)}
            mask[[index[k] for k in chosen if k in index]] = True
        self._masks[(collection, channel_id)] = (channel, mask)
        return mask

    def has_selected(self, curve_id: str) -> bool:
        """Whether a key of the curve or track ``curve_id`` is selected."""
        return bool(self._selected.get(curve_id))

    def row_channel(self, row: SheetRow):
        """The curve or rotation track of a channel or track row (None when it is gone)."""
        if row.kind == "track":
            return self.document.rotation_tracks.get(row.channel_id)
        return self.document.curves.get(row.curve_id)

    def _group_channels(self, row: SheetRow) -> list[tuple[str, object, np.ndarray]]:
        """``(channel id, channel, selected mask)`` of a group row's curves and tracks that exist."""
        doc = self.document
        out = [(c, doc.curves[c], self.selected_mask(c)) for c in row.curve_ids if c in doc.curves]
        return out + [(t, doc.rotation_tracks[t], self.selected_track_mask(t))
                      for t in row.track_ids if t in doc.rotation_tracks]

    def summary_split(self, row: SheetRow) -> tuple[np.ndarray, np.ndarray]:
        """(unselected frames, selected frames) of an object row: sorted unique key frames of its
        channels (curves and rotation tracks), split by whether the key there is selected (a frame
        can be in both)."""
        doc = self.document
        channels = tuple(doc.curves.get(c) for c in row.curve_ids) + \
            tuple(doc.rotation_tracks.get(t) for t in row.track_ids)
        token = (doc.fps,) + channels
        hit = self._summaries.get(row.group)
        if hit is not None and len(hit[0]) == len(token) and all(a is b for a, b in zip(hit[0], token)):
            return hit[1], hit[2]
        if not any(self.has_selected(c) for c in row.channel_ids):
            unselected = self.cache.summary(row.group, doc, row.curve_ids, row.track_ids)
            selected = np.empty(0)
        else:
            un, se = [], []
            for cid, channel, mask in self._group_channels(row):
                frames = self.cache.keys(cid, channel, doc.fps).frames
                un.append(frames[~mask])
                se.append(frames[mask])
            unselected = np.unique(np.concatenate(un)) if un else np.empty(0)
            selected = np.unique(np.concatenate(se)) if se else np.empty(0)
        self._summaries[row.group] = (token, unselected, selected)
        return unselected, selected

    # ----------------------------------------------------------------- queries
    def keys_in_frames(self, row: SheetRow, first_frame: float, last_frame: float) -> list[tuple[str, str]]:
        """``(channel_id, key_id)`` of the keys of the row (all curves and tracks of an object row)
        within ``[first_frame, last_frame]``."""
        return [pair for pair, _ in self.keys_and_frames(row, first_frame, last_frame)]

    def keys_and_frames(self, row: SheetRow, first_frame: float,
                        last_frame: float) -> list[tuple[tuple[str, str], float]]:
        """``((channel_id, key_id), frame)`` of the row's keys within ``[first_frame, last_frame]``."""
        doc = self.document
        if row.kind == "object":
            channels = [(c, doc.curves.get(c)) for c in row.curve_ids] + \
                       [(t, doc.rotation_tracks.get(t)) for t in row.track_ids]
        else:
            channels = [(row.channel_id, self.row_channel(row))]
        out = []
        for cid, channel in channels:
            if channel is None:
                continue
            frames = self.cache.keys(cid, channel, doc.fps).frames
            lo = int(np.searchsorted(frames, first_frame, side="left"))
            hi = int(np.searchsorted(frames, last_frame, side="right"))
            out += [((cid, channel.key_ids[i]), float(frames[i])) for i in range(lo, hi)]
        return out

    def empty_message(self) -> str:
        """What the key area says when it has no rows."""
        doc = self.document
        if not self.filtered:
            return "No animated channels yet: select an object and press I to key it"
        names = [doc.objects[o].name or o for o in self.selection.objects if o in doc.objects]
        who = names[0] if len(names) == 1 else "the selected objects"
        return f"{who}: no keyed channels (press I to key, or untick Only Selected to see every channel)"

    def row_curve_ids(self) -> list[str]:
        """The curves of the rows shown (every channel of a collapsed group too)."""
        return list(dict.fromkeys(c for r in self.rows for c in r.curve_ids))

    def row_track_ids(self) -> list[str]:
        """The rotation tracks of the rows shown (a collapsed group's too)."""
        return list(dict.fromkeys(t for r in self.rows for t in r.track_ids))

    def key_frame_range(self) -> tuple[float, float] | None:
        """(first, last) key frame over the rows' curves and rotation tracks, or None without keys."""
        lo, hi = np.inf, -np.inf
        channels = [self.document.curves.get(c) for c in self.row_curve_ids()] + \
                   [self.document.rotation_tracks.get(t) for t in self.row_track_ids()]
        for channel in channels:
            if channel is not None and len(channel):
                lo = min(lo, float(channel.times[0]))
                hi = max(hi, float(channel.times[-1]))
        if lo > hi:
            return None
        return lo * self.document.fps, hi * self.document.fps


def _only_selected_bones(rows: list[SheetRow], bones) -> list[SheetRow]:
    """``rows`` without the bone groups of unselected bones of armatures that have selected bones,
    laid out again from the top."""
    chosen: dict[str, set[str]] = {}
    for armature_id, bone in bones:
        chosen.setdefault(armature_id, set()).add(bone)
    out: list[SheetRow] = []
    top = 0
    for row in rows:
        if row.bone is not None and row.object_id in chosen and row.bone not in chosen[row.object_id]:
            continue
        out.append(row if row.top_px == top else replace(row, top_px=top))
        top += row.height_px
    return out
