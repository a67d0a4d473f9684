"""The inspector's gimbal: the three Euler rings of the selected object, painted with QPainter.

A QPainter-drawn orthographic projection (not a second GL context): it is small, needs no GPU, and
paints identically under Xvfb. The geometry (rings, spokes, lock highlight, lost axis, segments in
depth order, ring picking, the angle a drag sweeps) comes from ``render.gimbal_rig`` and
``render.ortho_view``; this widget only paints and turns mouse events into signals:

- left-drag a ring: ``ring_drag_moved(angle_index, delta_rad)`` while dragging (the inspector previews
  without touching the undo stack), ``ring_drag_finished(angle_index, delta_rad)`` on release (one
  undo step), ``ring_drag_cancelled()`` on Escape;
- right- or middle-drag: orbit the view (view state only).
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QColor, QFont, QKeyEvent, QMouseEvent, QPainter, QPen, QPolygonF
from PySide6.QtWidgets import QSizePolicy, QWidget

from animeditor.core.mesh.primitives import airplane
from animeditor.render.gimbal_rig import GimbalRig, pick_ring, rig_screen_runs
from animeditor.render.ortho_view import OrthoView, shade_triangles

BACKGROUND = QColor("#1d1f22")
TEXT = QColor("#d0d0d0")
TEXT_DIM = QColor("#8d8d8d")
ORBIT_RAD_PER_PX = 0.01
PICK_TOLERANCE_PX = 9.0


def qcolor(rgba, alpha: float | None = None) -> QColor:
    r, g, b, a = rgba
    return QColor.fromRgbF(r, g, b, a if alpha is None else alpha)


class GimbalView(QWidget):
    """Paints a :class:`GimbalRig`; ring drags become signals (see the module docstring)."""

    ring_drag_moved = Signal(int, float)
    ring_drag_finished = Signal(int, float)
    ring_drag_cancelled = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("gimbal_view")
        self.setMinimumSize(220, 200)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Preferred)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setMouseTracking(True)
        self.yaw_rad = math.radians(35.0)
        self.pitch_rad = math.radians(22.0)
        self.rig: GimbalRig | None = None
        self._rotation = np.eye(3)
        self.caption = ""
        self._mesh = airplane()
        self._hover: int | None = None
        self._drag: tuple[int, QPointF, np.ndarray] | None = None  # (angle index, press position, axis)
        self._orbit: tuple[QPointF, float, float] | None = None

    # ------------------------------------------------------------------ state
    def set_rig(self, rig: GimbalRig | None, rotation_matrix=None, caption: str = "") -> None:
        """Show ``rig`` (None: nothing selected) with the object drawn at ``rotation_matrix`` (3, 3)."""
        self.rig = rig
        self._rotation = np.eye(3) if rotation_matrix is None else np.asarray(rotation_matrix, dtype=np.float64)
        self.caption = caption
        self.update()

    def view(self) -> OrthoView:
        """The projection of the current widget size and orbit."""
        w, h = max(1, self.width()), max(1, self.height())
        return OrthoView.looking(self.yaw_rad, self.pitch_rad, 0.40 * min(w, h), (w / 2.0, h / 2.0 + 6.0))

    def ring_point(self, angle_index: int, s_rad: float) -> QPointF:
        """Where on the widget the ring of ``angle_index`` passes at parameter ``s_rad`` (for tests/tools)."""
        ring = self.rig.ring_for_angle(angle_index)
        k = int(round(s_rad / (2.0 * math.pi) * (len(ring.points) - 1))) % (len(ring.points) - 1)
        xy, _ = self.view().project(ring.points[k])
        return QPointF(float(xy[0]), float(xy[1]))

    @property
    def dragging(self) -> bool:
        return self._drag is not None

    # ------------------------------------------------------------------ painting
    def paintEvent(self, _event) -> None:  # noqa: N802 - Qt override
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        p.fillRect(self.rect(), BACKGROUND)
        if self.rig is None:
            p.setPen(TEXT_DIM)
            p.drawText(self.rect(), Qt.AlignmentFlag.AlignCenter, "No object selected")
            return
        view = self.view()
        rig = self.rig
        runs = rig_screen_runs(rig, view)
        # Back halves of the rings, then the object inside them, then the front halves over it.
        self._paint_runs(p, [r for r in runs if not r.front])
        self._paint_object(p, view, 0.62 * rig.rings[-1].radius)
        self._paint_runs(p, [r for r in runs if r.front])
        if rig.lost_axis is not None:
            self._paint_lost_axis(p, view)
        self._paint_labels(p, view)

    def _paint_runs(self, p: QPainter, runs) -> None:
        for run in runs:
            ring = self.rig.rings[run.level]
            alpha = (0.95 if run.front else 0.42) * (0.75 if run.spoke else 1.0)
            width = (3.4 if ring.coplanar else 2.4) * (1.0 if run.front else 0.8) * (0.55 if run.spoke else 1.0)
            if self._hover == ring.angle_index or (self._drag and self._drag[0] == ring.angle_index):
                width += 1.6
            pen = QPen(qcolor(ring.color, alpha), width)
            pen.setCapStyle(Qt.PenCapStyle.RoundCap)
            pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
            if run.spoke:
                pen.setStyle(Qt.PenStyle.DashLine)
            p.setPen(pen)
            p.drawPolyline(QPolygonF([QPointF(x, y) for x, y in run.xy.tolist()]))

    def _paint_object(self, p: QPainter, view: OrthoView, size: float) -> None:
        extent = float(np.max(np.abs(self._mesh.positions)))
        matrix = self._rotation * (size / extent)
        shaded = shade_triangles(self._mesh.positions, self._mesh.faces, matrix, view, cull_back_faces=True)
        p.setPen(Qt.PenStyle.NoPen)
        # Antialiased edges would let the background show through the seams between faces.
        p.setRenderHint(QPainter.RenderHint.Antialiasing, False)
        for tri, shade in zip(shaded.xy.tolist(), shaded.shade.tolist()):
            g = 0.32 + 0.58 * shade
            p.setBrush(QColor.fromRgbF(g, g, min(1.0, g * 1.06), 1.0))
            p.drawPolygon(QPolygonF([QPointF(x, y) for x, y in tri]))
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)

    def _paint_lost_axis(self, p: QPainter, view: OrthoView) -> None:
        rig = self.rig
        from animeditor.render.gimbal_rig import LOST_AXIS_COLOR

        ends = np.stack([rig.center - 1.2 * rig.radius * rig.lost_axis, rig.center + 1.2 * rig.radius * rig.lost_axis])
        xy, _ = view.project(ends)
        pen = QPen(qcolor(LOST_AXIS_COLOR), 2.0, Qt.PenStyle.DashLine)
        p.setPen(pen)
        p.drawLine(QPointF(*xy[0]), QPointF(*xy[1]))
        p.setBrush(qcolor(LOST_AXIS_COLOR))
        for end in xy:
            p.drawEllipse(QPointF(*end), 4.0, 4.0)
        p.setFont(QFont(p.font().family(), 8))
        p.drawText(QPointF(*xy[1]) + QPointF(6.0, -4.0), "lost axis")

    def _paint_labels(self, p: QPainter, view: OrthoView) -> None:
        rig = self.rig
        font = QFont(p.font())
        font.setPointSizeF(max(7.5, font.pointSizeF() - 1.0))
        font.setBold(True)
        p.setFont(font)
        for level, ring in enumerate(rig.rings):
            # Label each ring where it is highest on the screen, on its front side if it has one.
            xy, depth = view.project(ring.points[:-1])
            score = -xy[:, 1] + 0.2 * depth * view.scale_px
            k = int(np.argmax(score))
            p.setPen(qcolor(ring.color))
            p.drawText(QPointF(*xy[k]) + QPointF(4.0, -4.0 - 2.0 * level), ring.axis_name)
        p.setFont(QFont(p.font().family(), 8))
        p.setPen(TEXT_DIM)
        p.drawText(QRectF(6, 4, self.width() - 12, 16), Qt.AlignmentFlag.AlignLeft, self.caption)
        if rig.locked:
            p.setPen(QColor("#ffc733"))
            bold = QFont(p.font())
            bold.setBold(True)
            p.setFont(bold)
            p.drawText(QRectF(6, self.height() - 20, self.width() - 12, 16), Qt.AlignmentFlag.AlignLeft,
                       "GIMBAL LOCK")
        p.setPen(TEXT_DIM)
        p.setFont(QFont(p.font().family(), 7))
        p.drawText(QRectF(6, self.height() - 20, self.width() - 12, 16), Qt.AlignmentFlag.AlignRight,
                   "drag a ring to turn it · right-drag to orbit")

    # ------------------------------------------------------------------ mouse
    def mousePressEvent(self, event: QMouseEvent) -> None:  # noqa: N802 - Qt override
        self.setFocus(Qt.FocusReason.MouseFocusReason)
        pos = event.position()
        if event.button() == Qt.MouseButton.LeftButton and self.rig is not None:
            hit = pick_ring(self.rig, self.view(), pos.x(), pos.y(), PICK_TOLERANCE_PX)
            if hit is not None:
                self._drag = (hit, QPointF(pos), np.array(self.rig.ring_for_angle(hit).axis))
                self.update()
                event.accept()
                return
        if event.button() in (Qt.MouseButton.RightButton, Qt.MouseButton.MiddleButton):
            self._orbit = (QPointF(pos), self.yaw_rad, self.pitch_rad)
            event.accept()
            return
        super().mousePressEvent(event)

    def _drag_delta(self, pos: QPointF) -> float:
        index, start, axis = self._drag
        return self.view().drag_angle(axis, self.rig.center, (start.x(), start.y()), (pos.x(), pos.y()))

    def mouseMoveEvent(self, event: QMouseEvent) -> None:  # noqa: N802 - Qt override
        pos = event.position()
        if self._drag is not None:
            self.ring_drag_moved.emit(self._drag[0], self._drag_delta(pos))
            event.accept()
            return
        if self._orbit is not None:
            start, yaw, pitch = self._orbit
            self.yaw_rad = yaw - (pos.x() - start.x()) * ORBIT_RAD_PER_PX
            self.pitch_rad = max(-1.45, min(1.45, pitch + (pos.y() - start.y()) * ORBIT_RAD_PER_PX))
            self.update()
            event.accept()
            return
        if self.rig is not None:
            hover = pick_ring(self.rig, self.view(), pos.x(), pos.y(), PICK_TOLERANCE_PX)
            if hover != self._hover:
                self._hover = hover
                self.setCursor(Qt.CursorShape.OpenHandCursor if hover is not None else Qt.CursorShape.ArrowCursor)
                self.update()
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:  # noqa: N802 - Qt override
        if self._drag is not None and event.button() == Qt.MouseButton.LeftButton:
            index, delta = self._drag[0], self._drag_delta(event.position())
            self._drag = None
            self.ring_drag_finished.emit(index, delta)
            self.update()
            event.accept()
            return
        if self._orbit is not None and event.button() in (Qt.MouseButton.RightButton, Qt.MouseButton.MiddleButton):
            self._orbit = None
            event.accept()
            return
        super().mouseReleaseEvent(event)

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 - Qt override
        if event.key() == Qt.Key.Key_Escape and self._drag is not None:
            self._drag = None
            self.ring_drag_cancelled.emit()
            self.update()
            event.accept()
            return
        super().keyPressEvent(event)


__all__ = ["GimbalView"]
