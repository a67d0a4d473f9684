"""One interpolation scheme in the lab: a ghost airplane on a unit sphere with its axis-tip traces.

QPainter-drawn orthographic view (``render.ortho_view``): the sphere's outline and two great circles,
the traces of the ghost's forward (−Z, orange) and up (+Y, cyan) axis tips over t ∈ [0, 1] (their far
side dimmer), and the ghost at the lab's current t, transformed by the scheme's matrix as it is, so
the component-wise matrix lerp visibly shrinks and shears and its tips leave the sphere.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QPainter, QPen, QPixmap, QPolygonF
from PySide6.QtWidgets import QSizePolicy, QWidget

from animeditor.core.rotation.interpolation_compare import SchemePath
from animeditor.core.mesh.primitives import airplane
from animeditor.render.ortho_view import OrthoView, shade_triangles, split_by_depth

FORWARD_AXIS = (0.0, 0.0, -1.0)
UP_AXIS = (0.0, 1.0, 0.0)
FORWARD_COLOR = QColor("#ff9d3b")
UP_COLOR = QColor("#45c8e8")
SPHERE = QColor(255, 255, 255, 70)
SPHERE_FAINT = QColor(255, 255, 255, 28)
BACKGROUND = QColor("#1d1f22")
TEXT = QColor("#dadada")
TEXT_DIM = QColor("#9a9a9a")
WARN = QColor("#ff8a65")
GHOST_SIZE = 0.72   # the ghost's largest extent, as a fraction of the sphere's radius


def _polygon(xy: np.ndarray) -> QPolygonF:
    return QPolygonF([QPointF(x, y) for x, y in xy.tolist()])


def _great_circle(normal, samples: int = 73) -> np.ndarray:
    n = np.asarray(normal, dtype=np.float64)
    a = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(n, a)
    s = np.linspace(0.0, 2.0 * np.pi, samples)
    return np.cos(s)[:, None] * a + np.sin(s)[:, None] * b


class SchemePanel(QWidget):
    """Paints one :class:`SchemePath` at parameter ``t``; ``color`` is the scheme's colour in the plots."""

    def __init__(self, color: QColor, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.color = QColor(color)
        self.path: SchemePath | None = None
        self.t = 0.0
        self.yaw_rad, self.pitch_rad = 0.75, 0.42
        self._mesh = airplane()
        self._extent = float(np.max(np.linalg.norm(self._mesh.positions, axis=1)))
        self._circles = [_great_circle(n) for n in ((0, 1, 0), (1, 0, 0), (0, 0, 1))]
        self._cache: tuple | None = None
        self._tips = np.zeros((2, 0, 3))
        self.setMinimumSize(190, 190)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)

    def set_path(self, path: SchemePath, t: float) -> None:
        self.path = path
        self.t = float(t)
        self.update()

    def set_t(self, t: float) -> None:
        self.t = float(t)
        self.update()

    def sample_index(self) -> int:
        """The sample of the path nearest the current t."""
        n = len(self.path.t)
        return int(round(min(max(self.t, 0.0), 1.0) * (n - 1)))

    def view(self) -> OrthoView:
        w, h = max(1, self.width()), max(1, self.height())
        top = 34.0
        size = min(w, h - top - 18.0)
        return OrthoView.looking(self.yaw_rad, self.pitch_rad, 0.43 * size, (w / 2.0, top + (h - top - 18.0) / 2.0))

    # ------------------------------------------------------------------ painting
    def paintEvent(self, _event) -> None:  # noqa: N802 - Qt override
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        if self.path is None:
            p.fillRect(self.rect(), BACKGROUND)
            return
        view = self.view()
        # What does not move with t (sphere, traces) is painted once into two layers: behind the
        # ghost and in front of it. A change of t repaints only the ghost and the tips.
        back, front = self._layers(view)
        p.drawPixmap(0, 0, back)
        k = self.sample_index()
        self._paint_ghost(p, view, self.path.matrices[k])
        p.drawPixmap(0, 0, front)
        for trace, color in zip(self._tips, (FORWARD_COLOR, UP_COLOR)):
            self._paint_tip(p, view, trace, k, color)
        self._paint_text(p, k)

    def _layers(self, view: OrthoView) -> tuple[QPixmap, QPixmap]:
        ratio = self.devicePixelRatioF()
        key = (self.width(), self.height(), ratio, id(self.path), self.yaw_rad, self.pitch_rad)
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1], self._cache[2]
        self._tips = self.path.tip_traces([FORWARD_AXIS, UP_AXIS])
        layers = []
        for front in (False, True):
            pixmap = QPixmap(round(self.width() * ratio), round(self.height() * ratio))
            pixmap.setDevicePixelRatio(ratio)
            pixmap.fill(BACKGROUND if not front else Qt.GlobalColor.transparent)
            painter = QPainter(pixmap)
            painter.setRenderHint(QPainter.RenderHint.Antialiasing)
            if not front:
                painter.setPen(QPen(self.color, 3.0))
                painter.drawLine(QPointF(0, 1.5), QPointF(self.width(), 1.5))
                self._paint_sphere(painter, view)
            for trace, color in zip(self._tips, (FORWARD_COLOR, UP_COLOR)):
                self._paint_trace(painter, view, trace, color, front)
            painter.end()
            layers.append(pixmap)
        self._cache = (key, layers[0], layers[1])
        return layers[0], layers[1]

    def _paint_sphere(self, p: QPainter, view: OrthoView) -> None:
        center = QPointF(*view.center_px)
        p.setPen(QPen(SPHERE, 1.2))
        p.setBrush(QColor(255, 255, 255, 8))
        p.drawEllipse(center, view.scale_px, view.scale_px)
        p.setBrush(Qt.BrushStyle.NoBrush)
        for circle in self._circles:
            xy, depth = view.project(circle)
            for front, run in split_by_depth(xy, depth, 0.0):
                p.setPen(QPen(SPHERE if front else SPHERE_FAINT, 0.8,
                              Qt.PenStyle.SolidLine if front else Qt.PenStyle.DotLine))
                p.drawPolyline(_polygon(run))

    def _paint_trace(self, p: QPainter, view: OrthoView, trace: np.ndarray, color: QColor, front: bool) -> None:
        xy, depth = view.project(trace)
        faint = QColor(color)
        faint.setAlphaF(0.35)
        for in_front, run in split_by_depth(xy, depth, 0.0):
            if in_front == front:
                p.setPen(QPen(color if front else faint, 2.4 if front else 1.6))
                p.drawPolyline(_polygon(run))
        if front:  # start (hollow) and end (filled) of the trace
            p.setPen(QPen(color, 1.5))
            p.setBrush(Qt.BrushStyle.NoBrush)
            p.drawEllipse(QPointF(*xy[0]), 3.5, 3.5)
            p.setBrush(color)
            p.drawRect(QRectF(xy[-1][0] - 3.0, xy[-1][1] - 3.0, 6.0, 6.0))

    def _paint_ghost(self, p: QPainter, view: OrthoView, matrix: np.ndarray) -> None:
        scaled = np.asarray(matrix) * (GHOST_SIZE / self._extent)
        shaded = shade_triangles(self._mesh.positions, self._mesh.faces, scaled, view, cull_back_faces=True)
        p.setPen(Qt.PenStyle.NoPen)
        # Antialiased edges would let the background show through the seams between faces.
        p.setRenderHint(QPainter.RenderHint.Antialiasing, False)
        base = self.color
        for tri, shade in zip(shaded.xy.tolist(), shaded.shade.tolist()):
            s = 0.45 + 0.55 * shade
            p.setBrush(QColor.fromRgbF(min(1.0, 0.35 * s + 0.55 * s * base.redF()),
                                       min(1.0, 0.35 * s + 0.55 * s * base.greenF()),
                                       min(1.0, 0.35 * s + 0.55 * s * base.blueF()), 0.95))
            p.drawPolygon(QPolygonF([QPointF(x, y) for x, y in tri]))
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)

    def _paint_tip(self, p: QPainter, view: OrthoView, trace: np.ndarray, k: int, color: QColor) -> None:
        xy, _ = view.project(np.stack([np.zeros(3), trace[k]]))
        p.setPen(QPen(color, 1.6, Qt.PenStyle.DashLine))
        p.drawLine(QPointF(*xy[0]), QPointF(*xy[1]))
        p.setPen(QPen(QColor("#101010"), 1.0))
        p.setBrush(color)
        p.drawEllipse(QPointF(*xy[1]), 4.5, 4.5)

    def _paint_text(self, p: QPainter, k: int) -> None:
        path = self.path
        font = QFont(p.font())
        font.setBold(True)
        p.setFont(font)
        p.setPen(TEXT)
        p.drawText(QRectF(8, 6, self.width() - 16, 16), Qt.AlignmentFlag.AlignLeft, path.label)
        p.setFont(QFont(font.family(), max(7, font.pointSize() - 2)))
        det = float(path.determinant[k])
        stats = (f"speed spread {path.speed_spread:.3f}   turns {np.degrees(path.path_angle_rad):.1f}°   "
                 f"det {det:.3f}")
        p.setPen(WARN if abs(det - 1.0) > 1e-6 else TEXT_DIM)
        p.drawText(QRectF(8, 21, self.width() - 16, 14), Qt.AlignmentFlag.AlignLeft, stats)
        x = 8.0
        metrics = p.fontMetrics()
        for text, color in (("●", FORWARD_COLOR), (" forward (−Z)   ", TEXT_DIM), ("●", UP_COLOR),
                            (" up (+Y)   ○ start   ■ end", TEXT_DIM)):
            p.setPen(color)
            p.drawText(QPointF(x, self.height() - 5.0), text)
            x += metrics.horizontalAdvance(text)


__all__ = ["FORWARD_AXIS", "SchemePanel", "UP_AXIS"]
