"""The horizontal time axis of the dope sheet (frames <-> pixels) and its ruler.

The core keeps seconds; the ruler shows frames (``frame = time_s * fps``). :class:`TimeAxis` is view
state: the frame at the left edge of the key area and the zoom in pixels per frame.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QFontMetrics, QPainter, QPen, QPolygonF

from animeditor.gui.keys import theme
RULER_HEIGHT_PX = 26
_MIN_PX_PER_FRAME = 0.02
_MAX_PX_PER_FRAME = 400.0


class TimeAxis:
    """Maps frames to x pixels: ``x = (frame - left_frame) * px_per_frame``."""

    def __init__(self, left_frame: float = -5.0, px_per_frame: float = 8.0) -> None:
        self.left_frame = float(left_frame)
        self.px_per_frame = float(px_per_frame)

    def frame_to_x(self, frame):
        """x pixel of ``frame`` (float or array)."""
        return (frame - self.left_frame) * self.px_per_frame

    def x_to_frame(self, x):
        """Frame at pixel ``x`` (float or array)."""
        return x / self.px_per_frame + self.left_frame

    def zoom(self, factor: float, anchor_x: float) -> None:
        """Zoom by ``factor`` keeping the frame under ``anchor_x`` where it is."""
        anchor = self.x_to_frame(anchor_x)
        self.px_per_frame = min(_MAX_PX_PER_FRAME, max(_MIN_PX_PER_FRAME, self.px_per_frame * factor))
        self.left_frame = anchor - anchor_x / self.px_per_frame

    def pan(self, dx_px: float) -> None:
        """Scroll so the content moves right by ``dx_px`` pixels."""
        self.left_frame -= dx_px / self.px_per_frame

    def fit(self, first_frame: float, last_frame: float, width_px: float, margin_px: float = 30.0) -> None:
        """Show ``[first_frame, last_frame]`` across ``width_px`` with a margin on both sides."""
        span = max(last_frame - first_frame, 1.0)
        usable = max(width_px - 2 * margin_px, 20.0)
        self.px_per_frame = min(_MAX_PX_PER_FRAME, max(_MIN_PX_PER_FRAME, usable / span))
        self.left_frame = first_frame - margin_px / self.px_per_frame


def tick_step(px_per_frame: float, min_spacing_px: float) -> int:
    """The smallest step of 1, 2, 5, 10, 20, 50, ... frames whose ticks are ``min_spacing_px`` apart."""
    step = 1
    while step * px_per_frame < min_spacing_px:
        step = step * 5 // 2 if str(step)[0] == "2" else step * 2
    return step


def ticks(axis: TimeAxis, width_px: float, label_width_px: float) -> tuple[np.ndarray, np.ndarray, int]:
    """(major frames, minor frames, major step) visible in ``[0, width_px]``."""
    major = tick_step(axis.px_per_frame, label_width_px)
    minor = next((major // d for d in (5, 2) if major % d == 0 and major // d * axis.px_per_frame >= 6), 0)
    first = axis.x_to_frame(0.0)
    last = axis.x_to_frame(width_px)

    def frames(step: int) -> np.ndarray:
        if step <= 0:
            return np.empty(0)
        return np.arange(math.floor(first / step) * step, math.ceil(last / step) * step + step, step, dtype=np.float64)

    return frames(major), frames(minor), major


def label_width(metrics: QFontMetrics, frame_end: int) -> float:
    """Room one frame label needs: the widest number plus padding, so labels never overlap."""
    digits = max(len(str(abs(int(frame_end)))) + 1, 3)
    return metrics.horizontalAdvance("8" * digits) + 14.0


def paint_ruler(painter: QPainter, x0: float, width_px: float, axis: TimeAxis, *, frame_end: int,
                current_frame: float) -> None:
    """Draw the ruler strip (``RULER_HEIGHT_PX`` tall, starting at x = ``x0``) with frame labels and
    the playhead's frame number."""
    h = RULER_HEIGHT_PX
    painter.save()
    painter.setClipRect(QRectF(x0, 0, width_px, h))
    painter.fillRect(QRectF(x0, 0, width_px, h), theme.RULER)
    metrics = painter.fontMetrics()
    major, minor, step = ticks(axis, width_px, label_width(metrics, frame_end))
    for x in axis.frame_to_x(minor) + x0:  # 1 px rectangles: much cheaper than lines
        painter.fillRect(QRectF(math.floor(x), h - 5, 1, 5), theme.TEXT_DIM)
    painter.setPen(QPen(theme.RULER_TEXT, 1))
    for f, x in zip(major, axis.frame_to_x(major) + x0):
        painter.fillRect(QRectF(math.floor(x), h - 10, 1, 10), theme.RULER_TEXT)
        label = str(int(f))
        half = metrics.horizontalAdvance(label) / 2 + 1
        if x - half >= x0 and x + half <= x0 + width_px:  # no label cut by the edges
            painter.drawText(QRectF(x - 40, 2, 80, h - 12), Qt.AlignmentFlag.AlignCenter, label)
    painter.setPen(QPen(theme.GRID_MAJOR, 1))
    painter.drawLine(QPointF(x0, h - 0.5), QPointF(x0 + width_px, h - 0.5))
    # the playhead's frame number in a box, as in Blender
    x = float(axis.frame_to_x(current_frame)) + x0
    text = f"{current_frame:.0f}" if abs(current_frame - round(current_frame)) < 1e-6 else f"{current_frame:.1f}"
    w = metrics.horizontalAdvance(text) + 12
    box = QRectF(x - w / 2, 3, w, h - 8)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    painter.setPen(Qt.PenStyle.NoPen)
    painter.setBrush(theme.PLAYHEAD)
    painter.drawRoundedRect(box, 4, 4)
    painter.drawPolygon(QPolygonF([QPointF(x - 4, h - 5), QPointF(x + 4, h - 5), QPointF(x, h)]))
    painter.setPen(QPen(theme.PLAYHEAD_TEXT, 1))
    painter.drawText(box, Qt.AlignmentFlag.AlignCenter, text)
    painter.restore()
