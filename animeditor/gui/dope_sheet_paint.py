"""Painting of the dope sheet's key area: row bands, frame-range shading, grid, keys, playhead.

Only the rows and the time span in view are touched; each curve's key frames come from the view's
cache, and the diamonds of all visible rows are drawn with a few polygon fills per colour.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QPainter, QPen

from animeditor.gui import editor_theme as theme
from animeditor.gui.dope_sheet_view import DopeSheetView
from animeditor.gui.key_diamonds import draw_diamonds
from animeditor.gui.time_ruler import RULER_HEIGHT_PX, label_width, paint_ruler, ticks

KEY_RADIUS_PX = 5.0
SUMMARY_RADIUS_PX = 5.5


def paint_key_area(painter: QPainter, view: DopeSheetView, width: int, height: int,
                   box: QRectF | None = None, hint: str | None = None) -> None:
    """Paint the whole canvas (``width`` x ``height`` px; the ruler strip at the top); ``box`` is a
    rubber band, ``hint`` a line of text about the running tool."""
    doc = view.document
    axis = view.axis
    top = RULER_HEIGHT_PX
    painter.fillRect(0, 0, width, height, theme.BACKGROUND)
    rows = view.rows
    visible = view.index.visible(view.scroll_px, view.scroll_px + height - top)
    active = set(view.selection.objects)
    for i in visible:
        row = rows[i]
        y = top + row.top_px - view.scroll_px
        if row.kind == "object":
            color = theme.GROUP_ROW_ACTIVE if row.object_id in active else theme.GROUP_ROW
        else:
            color = theme.ROW_EVEN if i % 2 == 0 else theme.ROW_ODD
        painter.fillRect(QRectF(0, y, width, row.height_px), color)

    # grid lines under the keys, at the ruler's ticks
    major, minor, _ = ticks(axis, width, label_width(painter.fontMetrics(), doc.frame_end))
    for frames, color in ((minor, theme.GRID), (major, theme.GRID_MAJOR)):
        painter.setPen(QPen(color, 1))
        for x in axis.frame_to_x(frames):
            painter.drawLine(QPointF(x + 0.5, top), QPointF(x + 0.5, height))

    # outside the frame range, darker
    x_start = float(axis.frame_to_x(doc.frame_start))
    x_end = float(axis.frame_to_x(doc.frame_end))
    if x_start > 0:
        painter.fillRect(QRectF(0, top, x_start, height - top), theme.OUT_OF_RANGE)
    if x_end < width:
        painter.fillRect(QRectF(x_end, top, width - x_end, height - top), theme.OUT_OF_RANGE)

    painter.save()
    painter.setClipRect(QRectF(0, top, width, height - top))
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    _paint_keys(painter, view, visible, width, top)
    if box is not None:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, False)
        painter.setPen(QPen(theme.BOX_EDGE, 1))
        painter.setBrush(theme.BOX_FILL)
        painter.drawRect(box.normalized())
    painter.restore()

    x_now = float(axis.frame_to_x(doc.frame))
    painter.setPen(QPen(theme.PLAYHEAD, 2))
    painter.drawLine(QPointF(x_now, top), QPointF(x_now, height))
    paint_ruler(painter, 0.0, width, axis, frame_end=doc.frame_end, current_frame=doc.frame)
    if hint:
        metrics = painter.fontMetrics()
        rect = QRectF(6, top + 4, metrics.horizontalAdvance(hint) + 12, metrics.height() + 6)
        painter.fillRect(rect, theme.HINT_BACKGROUND)
        painter.setPen(QPen(theme.TEXT, 1))
        painter.drawText(rect, Qt.AlignmentFlag.AlignCenter, hint)


def _paint_keys(painter: QPainter, view: DopeSheetView, visible: range, width: int, top: int) -> None:
    doc = view.document
    axis = view.axis
    margin = (SUMMARY_RADIUS_PX + 3) / axis.px_per_frame
    f0 = float(axis.x_to_frame(0.0)) - margin
    f1 = float(axis.x_to_frame(width)) + margin
    preview = view.preview
    by_class: list[list[tuple[float, np.ndarray]]] = [[] for _ in theme.INTERP_CLASSES]
    summary_rows: list[tuple[float, np.ndarray]] = []
    selected_rows: list[tuple[float, np.ndarray]] = []
    selected_summary: list[tuple[float, np.ndarray]] = []

    def shown(frames: np.ndarray) -> np.ndarray:
        lo, hi = np.searchsorted(frames, (f0, f1))
        return frames[lo:hi]

    for i in visible:
        row = view.rows[i]
        y = top + row.top_px - view.scroll_px + row.height_px / 2.0
        if row.kind == "object":
            unselected, selected = view.summary_split(row)
            summary_rows.append((y, axis.frame_to_x(shown(unselected))))
            if len(selected):
                moved = selected if preview is None else np.unique(preview(selected))
                selected_summary.append((y, axis.frame_to_x(shown(moved))))
            continue
        curve = doc.curves.get(row.curve_id)
        if curve is None:
            continue
        keys = view.cache.keys(row.curve_id, curve, doc.fps)
        lo, hi = np.searchsorted(keys.frames, (f0, f1))
        frames = keys.frames[lo:hi]
        classes = keys.classes[lo:hi]
        xs = axis.frame_to_x(frames)
        if view.has_selected(row.curve_id):
            mask = view.selected_mask(row.curve_id)
            window = mask[lo:hi]
            for c in range(len(by_class)):
                by_class[c].append((y, xs[(classes == c) & ~window]))
            chosen = keys.frames[mask]
            if preview is not None:
                chosen = np.sort(preview(chosen))
            selected_rows.append((y, axis.frame_to_x(shown(chosen))))
        elif not classes.any():  # all Bezier, the common case: no masking
            by_class[0].append((y, xs))
        else:
            for c in range(len(by_class)):
                by_class[c].append((y, xs[classes == c]))

    for c, rows in enumerate(by_class):
        draw_diamonds(painter, *_points(rows), KEY_RADIUS_PX, theme.KEY_FILL[c], theme.KEY_OUTLINE)
    draw_diamonds(painter, *_points(summary_rows), SUMMARY_RADIUS_PX, theme.SUMMARY_KEY, theme.KEY_OUTLINE)
    draw_diamonds(painter, *_points(selected_rows), KEY_RADIUS_PX, theme.SELECTED, theme.KEY_OUTLINE)
    draw_diamonds(painter, *_points(selected_summary), SUMMARY_RADIUS_PX, theme.SELECTED, theme.KEY_OUTLINE)


def _points(rows: list[tuple[float, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """Rows of ``(y, xs)`` as flat ``(xs, ys)`` arrays."""
    rows = [(y, xs) for y, xs in rows if len(xs)]
    if not rows:
        return np.empty(0), np.empty(0)
    xs = np.concatenate([xs for _, xs in rows])
    ys = np.repeat([y for y, _ in rows], [len(xs) for _, xs in rows])
    return xs, ys
