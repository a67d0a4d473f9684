"""Painting of the dope sheet's key area: row bands, frame-range shading, grid, keys, playhead.

Only the rows and the time span in view are touched; each curve's key frames come from the view's
cache, the diamonds are stamped from pixmaps (``key_diamonds``), and the keys are kept as two
cached layers (unselected / selected), so a time change or a drag step mostly blits pixmaps: a
time change repaints only the ruler and the playhead over them. Keys of locked channels are grey,
of muted ones dim (a muted channel's selected keys stay orange; a locked one's are a greyed orange
and stay in the still layer, since they do not move). A rotation track's row is painted as a curve's
(its keys coloured by ``rows.track_classes``), and its keys are in its group's summary.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QPainter, QPen, QPixmap

from animeditor.gui.keys import theme
from animeditor.gui.dope_sheet.view import DopeSheetView
from animeditor.gui.keys.diamonds import draw_diamonds
from animeditor.gui.keys.time_ruler import RULER_HEIGHT_PX, label_width, paint_ruler, ticks

KEY_RADIUS_PX = 5.0
SUMMARY_RADIUS_PX = 5.5
LOCKED_KEY = QColor("#6c6c6c")            # a locked channel's keys: grey, they cannot be edited
LOCKED_SELECTED_KEY = QColor("#9c7a4c")   # selected, but locked: a greyed orange
MUTED_KEY = QColor("#4a4a4a")             # a muted channel's keys: dim, the channel does not play
MUTED_OUTLINE = QColor("#303030")


def paint_key_area(painter: QPainter, view: DopeSheetView, layers: "KeyLayers", width: int, height: int,
                   box: QRectF | None = None, hint: str | None = None) -> None:
    """Paint the whole canvas (``width`` x ``height`` px; the ruler strip at the top); ``box`` is a
    rubber band, ``hint`` a line of text about the running tool."""
    doc = view.document
    axis = view.axis
    top = RULER_HEIGHT_PX
    visible = view.index.visible(view.scroll_px, view.scroll_px + height - top)
    painter.save()
    painter.setClipRect(QRectF(0, top, width, height - top))
    layers.paint(painter, view, visible, width, height)
    if box is not None:
        painter.setPen(QPen(theme.BOX_EDGE, 1))
        painter.setBrush(theme.BOX_FILL)
        painter.drawRect(box.normalized())
    painter.restore()

    x_now = float(axis.frame_to_x(doc.frame))
    painter.fillRect(QRectF(x_now - 1, top, 2, height - top), theme.PLAYHEAD)
    paint_ruler(painter, 0.0, width, axis, frame_end=doc.frame_end, current_frame=doc.frame)
    if not view.rows:
        painter.setPen(QPen(theme.TEXT_DIM, 1))
        painter.drawText(QRectF(12, top + 8, width - 24, height - top - 16),
                         Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignHCenter | Qt.TextFlag.TextWordWrap,
                         view.empty_message())
    if hint:
        metrics = painter.fontMetrics()
        rect = QRectF(6, top + 4, metrics.horizontalAdvance(hint) + 12, metrics.height() + 6)
        painter.fillRect(rect, theme.HINT_BACKGROUND)
        painter.setPen(QPen(theme.TEXT, 1))
        painter.drawText(rect, Qt.AlignmentFlag.AlignCenter, hint)


def _paint_background(painter: QPainter, view: DopeSheetView, visible: range, width: int, height: int) -> None:
    """Row bands, grid lines at the ruler's ticks and the shading outside the frame range."""
    doc = view.document
    axis = view.axis
    top = RULER_HEIGHT_PX
    painter.fillRect(0, 0, width, height, theme.BACKGROUND)
    rows = view.rows
    active = set(view.selection.bones and [view.selection.active_owner] or view.selection.objects)
    for i in visible:
        row = rows[i]
        y = top + row.top_px - view.scroll_px
        if row.kind == "object":
            color = theme.GROUP_ROW_ACTIVE if row.group in active else theme.GROUP_ROW
        else:
            color = theme.ROW_EVEN if i % 2 == 0 else theme.ROW_ODD
        painter.fillRect(QRectF(0, y, width, row.height_px), color)

    # grid lines under the keys, at the ruler's ticks (1 px rectangles: much cheaper than lines)
    major, minor, _ = ticks(axis, width, label_width(painter.fontMetrics(), doc.frame_end))
    for frames, color in ((minor, theme.GRID), (major, theme.GRID_MAJOR)):
        for x in axis.frame_to_x(frames):
            painter.fillRect(QRectF(math.floor(x), top, 1, height - top), color)

    # outside the frame range, darker
    x_start = float(axis.frame_to_x(doc.frame_start))
    x_end = float(axis.frame_to_x(doc.frame_end))
    if x_start > 0:
        painter.fillRect(QRectF(0, top, x_start, height - top), theme.OUT_OF_RANGE)
    if x_end < width:
        painter.fillRect(QRectF(x_end, top, width - x_end, height - top), theme.OUT_OF_RANGE)


class KeyLayers:
    """The background with the unselected keys, and the selected keys, as two pixmaps re-rendered
    only when what they show changed: a scrub repaints them with two blits, and a drag that moves
    the selected keys in time (a constant frame shift) only blits the selected layer further along."""

    def __init__(self) -> None:
        self._static: tuple[tuple, QPixmap] | None = None
        self._selected: tuple[tuple, QPixmap] | None = None

    def paint(self, painter: QPainter, view: DopeSheetView, visible: range, width: int, height: int) -> None:
        doc = view.document
        dpr = painter.device().devicePixelRatioF()
        curves = tuple(doc.curves.get(c) for i in visible for c in view.rows[i].curve_ids) + \
            tuple(doc.rotation_tracks.get(t) for i in visible for t in view.rows[i].track_ids)
        token = (width, height, dpr, view.scroll_px, view.axis.left_frame, view.axis.px_per_frame,
                 id(view.index), doc.fps, doc.frame_start, doc.frame_end, view.selection_version, visible, curves)
        self._static = self._layer(self._static, token, view, visible, width, height, dpr, "unselected")
        painter.drawPixmap(0, 0, self._static[1])
        if view.preview is not None and view.preview_shift_frames is None:  # scaling: not a shift
            _paint_keys(painter, view, visible, width, "selected")
            return
        self._selected = self._layer(self._selected, token, view, visible, width, height, dpr, "selected")
        shift = 0.0 if view.preview is None else view.preview_shift_frames * view.axis.px_per_frame
        painter.drawPixmap(QPointF(shift, 0.0), self._selected[1])

    @staticmethod
    def _layer(cached, token, view, visible, width, height, dpr, part):
        if cached is not None and _same(cached[0], token):
            return cached
        pixmap = QPixmap(round(width * dpr), round(height * dpr))
        pixmap.setDevicePixelRatio(dpr)
        pixmap.fill(Qt.GlobalColor.transparent)
        p = QPainter(pixmap)
        if part == "unselected":
            _paint_background(p, view, visible, width, height)
        # the selected layer may be shifted by a drag: render keys a little beyond the view too
        extra = width if part == "selected" else 0
        _paint_keys(p, view, visible, width, part, extra_px=extra, no_preview=True)
        p.end()
        return token, pixmap


def _same(a: tuple, b: tuple) -> bool:
    return len(a) == len(b) and all(x is y or (type(x) is not tuple and x == y) or
                                    (type(x) is tuple and len(x) == len(y) and all(u is v for u, v in zip(x, y)))
                                    for x, y in zip(a, b))


def _paint_keys(painter: QPainter, view: DopeSheetView, visible: range, width: int, part: str,
                extra_px: float = 0.0, no_preview: bool = False) -> None:
    """Diamonds of the unselected (``part="unselected"``) or the selected keys of the visible rows;
    the selected ones where the drag preview puts them unless ``no_preview``."""
    doc = view.document
    axis = view.axis
    top = RULER_HEIGHT_PX
    margin = (SUMMARY_RADIUS_PX + 3) / axis.px_per_frame
    f0 = float(axis.x_to_frame(-extra_px)) - margin
    f1 = float(axis.x_to_frame(width + extra_px)) + margin
    preview = None if no_preview else view.preview
    by_class: list[list[tuple[float, np.ndarray]]] = [[] for _ in theme.INTERP_CLASSES]
    summary_rows: list[tuple[float, np.ndarray]] = []
    muted_rows: list[tuple[float, np.ndarray]] = []
    locked_rows: list[tuple[float, np.ndarray]] = []
    locked_selected_rows: list[tuple[float, np.ndarray]] = []

    def shown(frames: np.ndarray) -> np.ndarray:
        lo, hi = np.searchsorted(frames, (f0, f1))
        return frames[lo:hi]

    for i in visible:
        row = view.rows[i]
        y = top + row.top_px - view.scroll_px + row.height_px / 2.0
        if row.kind == "object":
            unselected, selected = view.summary_split(row)
            if part == "unselected":
                summary_rows.append((y, axis.frame_to_x(shown(unselected))))
            elif len(selected):
                moved = selected if preview is None else np.unique(preview(selected))
                summary_rows.append((y, axis.frame_to_x(shown(moved))))
            continue
        curve = view.row_channel(row)  # the curve, or the rotation track of a track row
        if curve is None:
            continue
        keys = view.cache.keys(row.channel_id, curve, doc.fps)
        has_selected = view.has_selected(row.channel_id)
        if part == "selected":
            if has_selected and not curve.lock:  # a locked channel's selected keys stay in the still layer
                chosen = keys.frames[view.row_mask(row)]
                if preview is not None:
                    chosen = np.sort(preview(chosen))
                by_class[0].append((y, axis.frame_to_x(shown(chosen))))
            continue
        lo, hi = np.searchsorted(keys.frames, (f0, f1))
        xs = axis.frame_to_x(keys.frames[lo:hi])
        classes = keys.classes[lo:hi]
        keep = ~view.row_mask(row)[lo:hi] if has_selected else None
        if curve.lock:  # grey, its selected keys too (they stay put in a drag: the still layer)
            locked_rows.append((y, xs if keep is None else xs[keep]))
            if keep is not None:
                locked_selected_rows.append((y, xs[~keep]))
            continue
        if curve.mute:  # dim: the channel does not play
            muted_rows.append((y, xs if keep is None else xs[keep]))
            continue
        if keep is None and not classes.any():  # all Bezier, nothing selected: the common case
            by_class[0].append((y, xs))
            continue
        for c in range(len(by_class)):
            pick = classes == c
            by_class[c].append((y, xs[pick if keep is None else pick & keep]))

    painter.save()
    painter.setClipRect(QRectF(0, top, width, painter.device().height() / painter.device().devicePixelRatioF() - top))
    if part == "selected":
        draw_diamonds(painter, _chains(by_class[0]), KEY_RADIUS_PX, theme.SELECTED, theme.KEY_OUTLINE)
        draw_diamonds(painter, _chains(summary_rows), SUMMARY_RADIUS_PX, theme.SELECTED, theme.KEY_OUTLINE)
    else:
        for c, rows in enumerate(by_class):
            draw_diamonds(painter, _chains(rows), KEY_RADIUS_PX, theme.KEY_FILL[c], theme.KEY_OUTLINE)
        draw_diamonds(painter, _chains(summary_rows), SUMMARY_RADIUS_PX, theme.SUMMARY_KEY, theme.KEY_OUTLINE)
        draw_diamonds(painter, _chains(locked_rows), KEY_RADIUS_PX, LOCKED_KEY, theme.KEY_OUTLINE)
        draw_diamonds(painter, _chains(locked_selected_rows), KEY_RADIUS_PX, LOCKED_SELECTED_KEY, theme.KEY_OUTLINE)
        draw_diamonds(painter, _chains(muted_rows), KEY_RADIUS_PX, MUTED_KEY, MUTED_OUTLINE)
    painter.restore()


def _chains(rows: list[tuple[float, np.ndarray]]) -> list[tuple[np.ndarray, np.ndarray]]:
    """Rows of ``(y, xs)`` as diamond chains ``(xs, ys)``."""
    return [(xs, np.full(len(xs), y)) for y, xs in rows if len(xs)]
