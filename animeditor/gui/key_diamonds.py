"""Draw thousands of key diamonds with two QPainter calls.

All diamonds of one colour go into ONE polygon filled with the winding rule: for each key the path
leaves an anchor point left of the painted area along the key's horizontal line, runs round the
diamond, and returns to the anchor the same way; consecutive keys are joined along the vertical
line through the anchor, and the polygon closes there too. Every connecting edge is retraced in
both directions, so it encloses no area and only the diamonds are filled. The points are written
straight into the QPolygonF's memory with numpy (pyqtgraph's helpers): no Python loop per key.

Buffer layout per key at (x, y), r = radius:
  [(anchor, y) | (x-r, y) (x, y-r) (x+r, y) (x, y+r) (x-r, y) | (anchor, y)]   7 points, float64
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QPainter, QPolygonF
from pyqtgraph.functions import create_qpolygonf, ndarray_from_qpolygonf

_DX = np.array([0.0, -1.0, 0.0, 1.0, 0.0, -1.0, 0.0])
_DY = np.array([0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0])
_AT_ANCHOR = np.array([1.0, 0, 0, 0, 0, 0, 1.0])


def diamonds_polygon(xs: np.ndarray, ys: np.ndarray, radius_px: float, anchor_x: float) -> QPolygonF | None:
    """One polygon with a diamond of ``radius_px`` centred at each ``(xs[i], ys[i])`` (pixels);
    ``anchor_x`` must be left of the painted area. None when there are no points."""
    n = len(xs)
    if n == 0:
        return None
    poly = create_qpolygonf(7 * n)
    out = ndarray_from_qpolygonf(poly).reshape(n, 7, 2)
    x = np.asarray(xs, dtype=np.float64)[:, None]
    out[:, :, 0] = (x + _DX * radius_px) * (1.0 - _AT_ANCHOR) + anchor_x * _AT_ANCHOR
    out[:, :, 1] = np.asarray(ys, dtype=np.float64)[:, None] + _DY * radius_px
    return poly


def draw_diamonds(painter: QPainter, xs: np.ndarray, ys: np.ndarray, radius_px: float, fill: QColor,
                  outline: QColor, outline_px: float = 1.5, anchor_x: float = -50.0) -> None:
    """Outlined diamonds: a larger outline-coloured diamond under each filled one (two fills)."""
    outer = diamonds_polygon(xs, ys, radius_px + outline_px, anchor_x)
    if outer is None:
        return
    painter.setPen(Qt.PenStyle.NoPen)
    painter.setBrush(outline)
    painter.drawPolygon(outer, Qt.FillRule.WindingFill)
    painter.setBrush(fill)
    painter.drawPolygon(diamonds_polygon(xs, ys, radius_px, anchor_x), Qt.FillRule.WindingFill)
