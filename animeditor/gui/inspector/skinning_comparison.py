"""The lab's skinning tab: one twisted arm, linear blend beside dual-quaternion skinning.

The arm of ``core.skeleton.twist`` (a cylinder on two bones along +Y, automatic weights) has its
lower bone twisted about its own axis by the slider's angle. Each method gets a panel: the arm seen
from the side (its rings and the lines along it, so the twist is visible as the lines wind), and
under it the cross-section at the joint seen along the arm, drawn over the rest circle, with the
measured radius. Linear blending averages the two bones' matrices, so at 180° every radial offset
cancels and the joint collapses to a point (the "candy wrapper"); dual quaternions blend the two
rigid motions into a 90° twist and keep the radius.

Reads nothing of the document; all numbers come from ``core.skeleton.twist``.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QColor, QPainter, QPen, QPolygonF
from PySide6.QtWidgets import QGridLayout, QHBoxLayout, QLabel, QSlider, QVBoxLayout, QWidget

from animeditor.core.skeleton.twist import arm_rest, cross_section_radius, twisted_arm

RADIUS = 0.25
LENGTH = 2.0
SIDES = 32
RINGS = 32
METHOD_TITLES = {"linear": "Linear blend skinning (glTF, three.js)",
                 "dual_quaternion": "Dual-quaternion skinning (Blender's Preserve Volume)"}
METHOD_COLORS = {"linear": QColor("#ef8a5a"), "dual_quaternion": QColor("#6fcf97")}
_BACKGROUND = QColor("#2b2b2d")
_REST = QColor("#8a8a8a")


class ArmView(QWidget):
    """The arm from the side (above) and its joint cross-section along the arm (below)."""

    def __init__(self, method: str, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.method = method
        self.setMinimumSize(260, 360)
        self.positions = arm_rest(radius=RADIUS, length=LENGTH, sides=SIDES, rings=RINGS).positions
        self.radius = RADIUS

    def set_positions(self, positions: np.ndarray, radius: float) -> None:
        self.positions = positions
        self.radius = radius
        self.update()

    def _rings(self) -> list[np.ndarray]:
        """The side's vertex loops, bottom to top (the caps' duplicate rims left out)."""
        per_ring = SIDES + 1
        side = self.positions[: (RINGS + 1) * per_ring]
        return [side[i * per_ring:(i + 1) * per_ring] for i in range(RINGS + 1)]

    def paintEvent(self, event) -> None:  # noqa: N802 (Qt)
        p = QPainter(self)
        p.setRenderHint(QPainter.Antialiasing)
        p.fillRect(self.rect(), _BACKGROUND)
        w, h = self.width(), self.height()
        side_h = h * 0.6
        color = METHOD_COLORS[self.method]
        # side view: x right, y up, tilted a little about x so the rings are ellipses
        tilt = math.radians(20.0)
        scale = min(w / (4.0 * RADIUS * 1.6), (side_h - 20) / (LENGTH * 1.1))

        def side(v: np.ndarray) -> list[QPointF]:
            y = v[:, 1] * math.cos(tilt) - v[:, 2] * math.sin(tilt)
            return [QPointF(w / 2 + x * scale, side_h - 10 - yy * scale) for x, yy in zip(v[:, 0], y)]

        rings = self._rings()
        p.setPen(QPen(color.darker(140), 1))
        for k in range(0, SIDES, 4):   # lines along the arm: they wind with the twist
            p.drawPolyline(QPolygonF(side(np.array([r[k] for r in rings]))))
        for i, ring in enumerate(rings):
            pen = QPen(color if i == RINGS // 2 else color.darker(110), 2.5 if i == RINGS // 2 else 1)
            p.setPen(pen)
            p.drawPolyline(QPolygonF(side(ring)))
        # cross-section at the joint, seen along the arm
        cy = side_h + (h - side_h) / 2
        r_px = min(w, h - side_h) * 0.38
        unit = r_px / RADIUS
        p.setPen(QPen(_REST, 1, Qt.DashLine))
        p.drawEllipse(QPointF(w / 2, cy), r_px, r_px)
        joint = rings[RINGS // 2]
        p.setPen(QPen(color, 2.5))
        p.drawPolygon(QPolygonF([QPointF(w / 2 + x * unit, cy - z * unit) for x, z in zip(joint[:, 0], joint[:, 2])]))
        p.setPen(QPen(color, 1))
        p.drawEllipse(QPointF(w / 2, cy), 2, 2)
        p.end()


class SkinningComparison(QWidget):
    """Twist slider, the two arm views and the measured joint radius of each method."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.slider = QSlider(Qt.Horizontal)
        self.slider.setRange(0, 360)
        self.slider.setPageStep(10)
        self.slider.setValue(180)
        self.slider.setToolTip("twist of the lower bone about its own axis, degrees")
        self.angle_label = QLabel()
        self.views = {m: ArmView(m) for m in METHOD_TITLES}
        self.radius_labels = {m: QLabel() for m in METHOD_TITLES}
        top = QHBoxLayout()
        top.addWidget(QLabel("Twist of the forearm:"))
        top.addWidget(self.slider, 1)
        top.addWidget(self.angle_label)
        grid = QGridLayout()
        for col, method in enumerate(METHOD_TITLES):
            title = QLabel(f"<b>{METHOD_TITLES[method]}</b>")
            title.setWordWrap(True)
            grid.addWidget(title, 0, col)
            grid.addWidget(self.views[method], 1, col)
            grid.addWidget(self.radius_labels[method], 2, col)
        explain = QLabel("Linear blending averages the two bones' matrices: twisted by 180° their average squeezes "
                         "the joint to a point (the \"candy wrapper\"). Dual quaternions blend the two rigid motions "
                         "into a rigid motion, here a 90° twist, and keep the radius. Dashed: the rest cross-section.")
        explain.setWordWrap(True)
        layout = QVBoxLayout(self)
        layout.addLayout(top)
        layout.addLayout(grid, 1)
        layout.addWidget(explain)
        self.slider.valueChanged.connect(self._on_angle_changed)
        self._on_angle_changed(self.slider.value())

    def radii(self) -> dict[str, float]:
        """The measured joint radius of each method at the slider's angle (what the labels show)."""
        return dict(self._radii)

    def _on_angle_changed(self, degrees: int) -> None:
        angle = math.radians(degrees)
        self.angle_label.setText(f"{degrees}°")
        self._radii = {}
        for method, view in self.views.items():
            positions = twisted_arm(method, angle, radius=RADIUS, length=LENGTH, sides=SIDES, rings=RINGS)
            radius = cross_section_radius(positions, LENGTH / 2.0)
            self._radii[method] = radius
            view.set_positions(positions, radius)
            self.radius_labels[method].setText(f"radius at the joint: {radius:.3f} "
                                               f"({100.0 * radius / RADIUS:.0f} % of the rest radius {RADIUS:g})")
