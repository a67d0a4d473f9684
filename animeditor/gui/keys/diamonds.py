"""Draw thousands of key diamonds with one QPainter call per colour.

Each colour's outlined diamond is rendered once, antialiased, into a small pixmap; the keys are
then stamped with ``QPainter.drawPixmapFragments`` from a contiguous array of fragments that numpy
fills (PySide takes a pointer to the first ``PixmapFragment`` and a count: the fast path pyqtgraph's
ScatterPlotItem uses too, without importing pyqtgraph, which the dope sheet otherwise does not
need), so no Python loop touches a key. (Filling one big polygon of diamonds instead is slow: Qt's antialiasing
rasterizer runs out of cell memory on tens of thousands of edges and re-renders band by band.)

Fragment array layout, one row per key, float64:
  [x centre | y centre | source left | source top | width | height | scale x | scale y | rotation | opacity]
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QColor, QPainter, QPixmap, QPolygonF
from shiboken6 import Shiboken

Chain = tuple[np.ndarray, np.ndarray]  # (xs, ys) pixel centres, (n,) each

_STAMPS: dict[tuple, tuple[QPixmap, float]] = {}


def _stamp(radius_px: float, fill: QColor, outline: QColor, outline_px: float, dpr: float) -> tuple[QPixmap, float]:
    """The diamond pixmap for these parameters and its side in device pixels (cached)."""
    token = (radius_px, fill.rgba(), outline.rgba(), outline_px, dpr)
    hit = _STAMPS.get(token)
    if hit is not None:
        return hit
    side = math.ceil(2 * (radius_px + outline_px) + 2)
    pixmap = QPixmap(round(side * dpr), round(side * dpr))
    pixmap.setDevicePixelRatio(dpr)
    pixmap.fill(Qt.GlobalColor.transparent)
    p = QPainter(pixmap)
    p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    p.setPen(Qt.PenStyle.NoPen)
    c = side / 2.0
    for r, color in ((radius_px + outline_px, outline), (radius_px, fill)):
        p.setBrush(color)
        p.drawPolygon(QPolygonF([QPointF(c - r, c), QPointF(c, c - r), QPointF(c + r, c), QPointF(c, c + r)]))
    p.end()
    _STAMPS[token] = (pixmap, side * dpr)
    return _STAMPS[token]


def draw_diamonds(painter: QPainter, chains: list[Chain], radius_px: float, fill: QColor, outline: QColor,
                  outline_px: float = 1.5) -> None:
    """Outlined diamonds centred on every point of every chain (one fragments call)."""
    chains = [(x, y) for x, y in chains if len(x)]
    if not chains:
        return
    xs = np.concatenate([np.asarray(x, dtype=np.float64) for x, _ in chains])
    ys = np.concatenate([np.broadcast_to(np.asarray(y, dtype=np.float64), np.shape(x)) for x, y in chains])
    dpr = painter.device().devicePixelRatioF() if painter.device() is not None else 1.0
    pixmap, side = _stamp(radius_px, fill, outline, outline_px, dpr)
    a = np.empty((len(xs), 10))  # C-contiguous rows laid out as QPainter::PixmapFragment (10 qreals)
    a[:, 0] = xs
    a[:, 1] = ys
    a[:, 2:4] = 0.0
    a[:, 4:6] = side
    a[:, 6:8] = 1.0 / dpr  # the source is in device pixels, the target in logical ones
    a[:, 8] = 0.0
    a[:, 9] = 1.0
    first = Shiboken.wrapInstance(a.ctypes.data, QPainter.PixmapFragment)
    painter.drawPixmapFragments(first, len(xs), pixmap)  # ``a`` outlives the call
