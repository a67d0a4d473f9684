"""Graphics items of the curve editor: curve paths, and keys with their Bezier handles.

Each item draws MANY curves (not one item per curve) and is cached by Qt as one device-coordinate
pixmap, so a repaint that only moves the playhead blits two pixmaps. The editor keeps two of each:
a *static* pair for the curves not being edited and an *active* pair for the curves a drag changes,
so a drag step redraws only what moves. Keys and handles are drawn in pixel space (fixed size
whatever the zoom) with the polygon trick of ``key_diamonds``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import QGraphicsItem

from animeditor.core import vocabulary as V
from animeditor.gui import editor_theme as theme
from animeditor.gui.key_diamonds import draw_diamonds

KEY_RADIUS_PX = 4.5
HANDLE_RADIUS_PX = 3.5
_PAD_PX = 8.0

# Blender's (selected) handle colours by type, lightened where Blender's would vanish on dark grey.
HANDLE_COLORS = {V.H_FREE: QColor("#d0d0d0"), V.H_ALIGNED: QColor("#f033a1"), V.H_VECTOR: QColor("#40ff40"),
                 V.H_AUTO: QColor("#f0f000"), V.H_AUTO_CLAMPED: QColor("#f07878")}


@dataclass(frozen=True, slots=True)
class CurvePaths:
    """One curve's paths (plot coordinates) and pens."""

    solid: QPainterPath
    dashed: QPainterPath
    pen: QPen
    dashed_pen: QPen


@dataclass(frozen=True, slots=True)
class HandleMarks:
    """Handles on one side of some keys, in plot coordinates: ``keys`` and ``points`` (m, 2),
    ``types`` (m,) int8 handle-type codes, ``index`` (m,) the keys' positions in the curve."""

    keys: np.ndarray
    points: np.ndarray
    types: np.ndarray
    index: np.ndarray


@dataclass(frozen=True, slots=True)
class KeyMarks:
    """One curve's keys in plot coordinates, ``x``, ``y`` (n,) with ``selected`` (n,) bool, and the
    handles drawn for the selected keys (``left``, ``right``)."""

    x: np.ndarray
    y: np.ndarray
    selected: np.ndarray
    left: HandleMarks
    right: HandleMarks


class _Layer(pg.GraphicsObject):
    def __init__(self) -> None:
        super().__init__()
        self._bounds = QRectF()
        self.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)

    def boundingRect(self) -> QRectF:  # noqa: N802 - Qt override
        if self._bounds.isNull():
            return QRectF()
        try:
            pw, ph = self.pixelWidth(), self.pixelHeight()
        except Exception:  # not in a view yet: pyqtgraph cannot measure a pixel
            pw = ph = 0.0
        pad_x, pad_y = _PAD_PX * (pw or 0.0), _PAD_PX * (ph or 0.0)
        return self._bounds.adjusted(-pad_x, -pad_y, pad_x, pad_y)

    def viewTransformChanged(self) -> None:  # noqa: N802 - pyqtgraph hook
        self.prepareGeometryChange()  # the pixel padding changed


class CurveLayerItem(_Layer):
    """The paths of many curves."""

    def __init__(self) -> None:
        super().__init__()
        self._curves: list[CurvePaths] = []

    def set_curves(self, curves: list[CurvePaths]) -> None:
        self.prepareGeometryChange()
        self._curves = curves
        bounds = QRectF()
        for c in curves:
            for path in (c.solid, c.dashed):
                if not path.isEmpty():
                    bounds = bounds.united(path.controlPointRect())
        self._bounds = bounds
        self.update()

    def paint(self, p: QPainter, *args) -> None:
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        for c in self._curves:
            p.setPen(c.pen)
            p.drawPath(c.solid)
            if not c.dashed.isEmpty():
                p.setPen(c.dashed_pen)
                p.drawPath(c.dashed)


class KeyLayerItem(_Layer):
    """Keys as diamonds (selected ones orange) and the handles of selected keys."""

    def __init__(self) -> None:
        super().__init__()
        self._marks: list[KeyMarks] = []

    def set_marks(self, marks: list[KeyMarks]) -> None:
        self.prepareGeometryChange()
        self._marks = marks
        xs = [m.x for m in marks] + [h.points[:, 0] for m in marks for h in (m.left, m.right)]
        ys = [m.y for m in marks] + [h.points[:, 1] for m in marks for h in (m.left, m.right)]
        xs = [a for a in xs if len(a)]
        ys = [a for a in ys if len(a)]
        if xs:
            x = np.concatenate(xs)
            y = np.concatenate(ys)
            self._bounds = QRectF(QPointF(float(x.min()), float(y.min())), QPointF(float(x.max()), float(y.max())))
        else:
            self._bounds = QRectF()
        self.update()

    def paint(self, p: QPainter, *args) -> None:
        if not self._marks:
            return
        t = p.transform()
        view = self.getViewBox()
        rect = view.viewRect() if view is not None else self._bounds
        pad_x = (KEY_RADIUS_PX + 2) / max(abs(t.m11()), 1e-12)
        pad_y = (KEY_RADIUS_PX + 2) / max(abs(t.m22()), 1e-12)
        x0, x1 = rect.left() - pad_x, rect.right() + pad_x
        y0, y1 = min(rect.top(), rect.bottom()) - pad_y, max(rect.top(), rect.bottom()) + pad_y

        def to_px(x, y):
            return x * t.m11() + y * t.m21() + t.dx(), x * t.m12() + y * t.m22() + t.dy()

        plain: list[tuple[np.ndarray, np.ndarray]] = []
        chosen: list[tuple[np.ndarray, np.ndarray]] = []
        for m in self._marks:
            if not len(m.x):
                continue
            lo, hi = np.searchsorted(m.x, (x0, x1))
            x, y, sel = m.x[lo:hi], m.y[lo:hi], m.selected[lo:hi]
            keep = (y >= y0) & (y <= y1)
            px, py = to_px(x[keep], y[keep])
            sel = sel[keep]
            plain.append((px[~sel], py[~sel]))
            chosen.append((px[sel], py[sel]))
        p.resetTransform()
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        self._paint_handles(p, to_px)
        for points, color in ((plain, theme.CURVE_KEY), (chosen, theme.SELECTED)):
            xs = np.concatenate([x for x, _ in points]) if points else np.empty(0)
            ys = np.concatenate([y for _, y in points]) if points else np.empty(0)
            draw_diamonds(p, xs, ys, KEY_RADIUS_PX, color, theme.KEY_OUTLINE, anchor_x=-1e4)

    def _paint_handles(self, p: QPainter, to_px) -> None:
        for m in self._marks:
            for side in (m.left, m.right):
                if not len(side.types):
                    continue
                kx, ky = to_px(side.keys[:, 0], side.keys[:, 1])
                hx, hy = to_px(side.points[:, 0], side.points[:, 1])
                for code in np.unique(side.types):
                    idx = np.flatnonzero(side.types == code)
                    color = HANDLE_COLORS.get(int(code), theme.TEXT)
                    p.setPen(QPen(color, 1.3))
                    p.drawLines([QLineF(kx[i], ky[i], hx[i], hy[i]) for i in idx])
                    p.setBrush(color)
                    p.setPen(QPen(theme.KEY_OUTLINE, 1))
                    for i in idx:
                        p.drawEllipse(QPointF(hx[i], hy[i]), HANDLE_RADIUS_PX, HANDLE_RADIUS_PX)


def handle_pen(color: QColor, width: float = 2.0, dashed: bool = False) -> QPen:
    """A cosmetic pen (width in pixels whatever the zoom)."""
    pen = QPen(color, width)
    pen.setCosmetic(True)
    if dashed:
        pen.setStyle(Qt.PenStyle.DashLine)
    return pen
