"""Graphics items of the curve editor: curve paths, and keys with their Bezier handles.

Each item draws MANY curves (not one item per curve). The editor keeps two of each: a *static*
pair (the grid, the curves not being edited, the keys that stay put), cached by Qt as device
pixmaps so a repaint that only moves the playhead blits them, and an *active* pair drawn directly
(the curves a drag changes and their moving keys), so a drag step redraws only what moves. Keys and
handles are drawn in pixel space (fixed size whatever the zoom), stamped by ``key_diamonds``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QPainter, QPainterPath, QPen, QTransform
from PySide6.QtWidgets import QGraphicsItem

from animeditor.core import vocabulary as V
from animeditor.gui.keys import theme
from animeditor.gui.keys.diamonds import draw_diamonds

KEY_RADIUS_PX = 4.5
HANDLE_RADIUS_PX = 3.5
_PAD_PX = 8.0
LOCKED_KEY = QColor("#6a6a6a")   # keys of a locked curve: greyed, not pickable

# Blender's (selected) handle colours by type, lightened where Blender's would vanish on dark grey.
HANDLE_COLORS = {V.H_FREE: QColor("#d0d0d0"), V.H_ALIGNED: QColor("#f033a1"), V.H_VECTOR: QColor("#40ff40"),
                 V.H_AUTO: QColor("#f0f000"), V.H_AUTO_CLAMPED: QColor("#f07878")}


@dataclass(frozen=True, slots=True)
class CurvePaths:
    """One curve's paths (plot coordinates) and 1 px pens; ``thick`` strokes the solid part twice,
    half a pixel apart, which reads as a 2 px line (a true 2 px pen leaves Qt's fast cosmetic
    stroker and costs ~20x more)."""

    solid: QPainterPath
    dashed: QPainterPath
    pen: QPen
    dashed_pen: QPen
    thick: bool = False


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
    handles drawn for the selected keys (``left``, ``right``); ``locked`` keys are drawn greyed."""

    x: np.ndarray
    y: np.ndarray
    selected: np.ndarray
    left: HandleMarks
    right: HandleMarks
    locked: bool = False


class _Layer(pg.GraphicsObject):
    def __init__(self, cached: bool = True) -> None:
        super().__init__()
        self._bounds = QRectF()
        if cached:  # (layers that change on every drag step are cheaper drawn directly)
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
    """The paths of many curves, over the plot's grid when given the axes to take the ticks from
    (pyqtgraph's own grid is drawn by the axes on every repaint, ~3 ms for a full plot; here it is
    part of one cached pixmap)."""

    def __init__(self, cached: bool = True, grid_axes=None) -> None:
        super().__init__(cached)
        self._curves: list[CurvePaths] = []
        self._grid_axes = grid_axes
        self._grid_pens = (handle_pen(theme.GRID_MAJOR, 1.0), handle_pen(theme.GRID, 1.0))

    def boundingRect(self) -> QRectF:  # noqa: N802 - Qt override
        rect = super().boundingRect()
        view = self.getViewBox() if self._grid_axes is not None else None
        return rect.united(view.viewRect()) if view is not None else rect

    def viewTransformChanged(self) -> None:  # noqa: N802 - pyqtgraph hook
        super().viewTransformChanged()
        if self._grid_axes is not None:
            self.update()  # new ticks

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
        view = self.getViewBox()
        if self._grid_axes is not None and view is not None:
            paint_grid(p, view, self._grid_axes, *self._grid_pens)
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        base = p.transform()
        nudged = base * QTransform.fromTranslate(0.55, 0.55)  # in device pixels, after the view transform
        for c in self._curves:
            p.setPen(c.pen)
            p.drawPath(c.solid)
            if c.thick:
                p.setTransform(nudged)
                p.drawPath(c.solid)
                p.setTransform(base)
            if not c.dashed.isEmpty():
                p.setPen(c.dashed_pen)
                p.drawPath(c.dashed)


class KeyLayerItem(_Layer):
    """Keys as diamonds (selected ones orange) and the handles of selected keys."""

    def __init__(self, cached: bool = True) -> None:
        super().__init__(cached)
        self._marks: list[KeyMarks] = []
        self._parts: list[str] = []

    def set_marks(self, marks: list[KeyMarks], parts: list[str] | None = None) -> None:
        """Draw these curves' keys: per curve ``"all"`` (default), ``"unselected"`` (the keys that
        stay put during a drag) or ``"selected"`` (the moving keys, with their handles)."""
        self.prepareGeometryChange()
        self._marks = marks
        self._parts = parts or ["all"] * len(marks)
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
        greyed: list[tuple[np.ndarray, np.ndarray]] = []
        chosen: list[tuple[np.ndarray, np.ndarray]] = []
        for m, part in zip(self._marks, self._parts):
            if not len(m.x):
                continue
            lo, hi = np.searchsorted(m.x, (x0, x1))
            x, y, sel = m.x[lo:hi], m.y[lo:hi], m.selected[lo:hi]
            keep = (y >= y0) & (y <= y1)
            px, py = to_px(x[keep], y[keep])
            sel = sel[keep]
            if part != "selected":
                (greyed if m.locked else plain).append((px[~sel], py[~sel]))
            if part != "unselected":
                chosen.append((px[sel], py[sel]))
        p.resetTransform()
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        self._paint_handles(p, to_px)
        draw_diamonds(p, plain, KEY_RADIUS_PX, theme.CURVE_KEY, theme.KEY_OUTLINE)
        draw_diamonds(p, greyed, KEY_RADIUS_PX, LOCKED_KEY, theme.KEY_OUTLINE)
        draw_diamonds(p, chosen, KEY_RADIUS_PX, theme.SELECTED, theme.KEY_OUTLINE)

    def _paint_handles(self, p: QPainter, to_px) -> None:
        for m, part in zip(self._marks, self._parts):
            if part == "unselected":
                continue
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


def paint_grid(p: QPainter, view, axes, major: QPen, minor: QPen) -> None:
    """Grid lines over ``view``'s visible range at the ticks of ``axes`` (bottom, left)."""
    rect = view.viewRect()
    x0, x1 = rect.left(), rect.right()
    y0, y1 = min(rect.top(), rect.bottom()), max(rect.top(), rect.bottom())
    size = view.sceneBoundingRect()
    lines: dict[int, list[QLineF]] = {0: [], 1: []}
    for axis, (lo, hi), length, vertical in ((axes[0], (x0, x1), size.width(), True),
                                             (axes[1], (y0, y1), size.height(), False)):
        for level, (_spacing, values) in enumerate(axis.tickValues(lo, hi, length)[:2]):
            for v in values:
                lines[level].append(QLineF(v, y0, v, y1) if vertical else QLineF(x0, v, x1, v))
    for level, pen in ((1, minor), (0, major)):
        p.setPen(pen)
        p.drawLines(lines[level])


def handle_pen(color: QColor, width: float = 2.0, dashed: bool = False) -> QPen:
    """A cosmetic pen (width in pixels whatever the zoom)."""
    pen = QPen(color, width)
    pen.setCosmetic(True)
    if dashed:
        pen.setStyle(Qt.PenStyle.DashLine)
    return pen
