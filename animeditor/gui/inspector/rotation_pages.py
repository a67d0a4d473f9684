"""The rotation inspector's three pages: Euler angles, matrix, quaternion.

Each page only shows what it is given and reports what the user typed, as signals; the inspector
(``gui/inspector/rotation_inspector.py``) turns those into undoable patches and decides what to show.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QRectF, Qt, Signal
from PySide6.QtGui import QColor, QPainter
from PySide6.QtWidgets import QDial, QGridLayout, QHBoxLayout, QLabel, QPushButton, QVBoxLayout, QWidget

from animeditor.core.rotation.gimbal import coinciding_axes, lock_distance_rad
from animeditor.gui.inspector.rotation_fields import NumberField, fmt_vector, new_merge_id, order_combo, set_combo_data, \
    value_label
from animeditor.render.gimbal_rig import DISPLAY_LOCK_TOL_RAD

LOCK_STYLE = "color: #ffc733; font-weight: bold;"
WARN_STYLE = "color: #ff8a65;"
OK_STYLE = "color: #8fd18f;"
DIM_STYLE = "color: #9a9a9a;"
_DIAL_STEPS_PER_DEG = 10


def lock_text(angles_rad, order: str) -> tuple[str, bool]:
    """The gimbal-lock message for Euler ``angles_rad`` (3,) in ``order``, and whether it is locked."""
    names = coinciding_axes(np.asarray(angles_rad, dtype=np.float64), order, DISPLAY_LOCK_TOL_RAD)
    if names is not None:
        first, third = names
        axes = f"{first} and {third} axes coincide" if first.upper() != third.upper() else \
            f"the first and third rotations (both about {first}) turn about one axis"
        return f"Gimbal lock: {axes} — one degree of freedom lost", True
    distance = math.degrees(float(lock_distance_rad(np.asarray(angles_rad, dtype=np.float64), order)))
    return f"Middle angle {distance:.1f}° from gimbal lock", False


def restyle(widget: QWidget, style: str) -> None:
    """Set a style sheet only when it changes: re-polishing on every refresh costs milliseconds."""
    if widget.styleSheet() != style:
        widget.setStyleSheet(style)


def _note(text: str = "", style: str = DIM_STYLE) -> QLabel:
    label = QLabel(text)
    label.setWordWrap(True)
    label.setStyleSheet(style)
    return label


class ClosenessBar(QWidget):
    """A bar for a value in [0, 1] with its number on it, repainted lazily (``update``), unlike
    QProgressBar, whose setValue repaints at once and costs milliseconds per frame of playback."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setMinimumHeight(18)
        self._value = 0.0
        self._color = QColor("#4f8ff0")

    def value(self) -> int:
        """The value in thousandths (0..1000), as shown."""
        return int(round(1000 * self._value))

    def set_value(self, value: float, color: str) -> None:
        value = min(max(float(value), 0.0), 1.0)
        if value != self._value or color != self._color.name():
            self._value, self._color = value, QColor(color)
            self.update()

    def paintEvent(self, _event) -> None:  # noqa: N802 - Qt override
        p = QPainter(self)
        r = QRectF(self.rect()).adjusted(0.5, 0.5, -0.5, -0.5)
        p.setPen(QColor("#1a1a1a"))
        p.setBrush(QColor("#242424"))
        p.drawRect(r)
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(self._color)
        p.drawRect(QRectF(r.left() + 1, r.top() + 1, max(0.0, (r.width() - 2) * self._value), r.height() - 2))
        p.setPen(QColor("#f0f0f0"))
        p.drawText(r, Qt.AlignmentFlag.AlignCenter, f"{self._value:.3f}")


class EulerPage(QWidget):
    """Order selector, three angle fields with dials, and the gimbal-lock indicator."""

    order_chosen = Signal(str)
    angle_edited = Signal(int, float, int)   # angle index, degrees, merge id

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 6, 6, 6)
        row = QHBoxLayout()
        row.addWidget(QLabel("Order"))
        self.order = order_combo()
        self.order.setObjectName("euler_order")
        self.order.currentIndexChanged.connect(lambda _i: self.order_chosen.emit(self.order.currentData()))
        row.addWidget(self.order, 1)
        layout.addLayout(row)
        grid = QGridLayout()
        grid.setColumnStretch(1, 1)
        self.axis_labels: list[QLabel] = []
        self.angle_fields: list[NumberField] = []
        self.dials: list[QDial] = []
        self._dial_merge = [new_merge_id() for _ in range(3)]
        for k in range(3):
            label = QLabel()
            label.setMinimumWidth(74)
            field = NumberField(2, 1.0, "°", limit=36000.0)
            field.setObjectName(f"euler_angle_{k}")
            field.valueChanged.connect(lambda v, k=k: self.angle_edited.emit(k, v, self.angle_fields[k].merge_id))
            dial = QDial()
            dial.setObjectName(f"euler_dial_{k}")
            dial.setRange(-180 * _DIAL_STEPS_PER_DEG, 180 * _DIAL_STEPS_PER_DEG)
            dial.setWrapping(True)
            dial.setNotchesVisible(True)
            dial.setNotchTarget(30.0 * _DIAL_STEPS_PER_DEG)
            dial.setFixedSize(46, 46)
            dial.valueChanged.connect(lambda v, k=k: self._on_dial_moved(k, v))
            dial.sliderPressed.connect(lambda k=k: self._renew_dial_merge(k))
            dial.sliderReleased.connect(lambda k=k: self._renew_dial_merge(k))
            grid.addWidget(label, k, 0)
            grid.addWidget(field, k, 1)
            grid.addWidget(dial, k, 2)
            self.axis_labels.append(label)
            self.angle_fields.append(field)
            self.dials.append(dial)
        layout.addLayout(grid)
        bar_row = QHBoxLayout()
        bar_row.addWidget(QLabel("Lock closeness"))
        self.closeness_bar = ClosenessBar()
        self.closeness_bar.setObjectName("lock_closeness")
        self.closeness_bar.setToolTip("How close the middle angle is to its gimbal-lock value: |sin| of it "
                                      "for Tait-Bryan orders (lock at ±90°), |cos| for proper Euler ones "
                                      "(lock at 0°/180°)")
        bar_row.addWidget(self.closeness_bar, 1)
        layout.addLayout(bar_row)
        self.lock_message = _note()
        self.lock_message.setObjectName("lock_message")
        self.lock_message.setMinimumHeight(34)
        layout.addWidget(self.lock_message)
        layout.addStretch(1)

    def _renew_dial_merge(self, k: int) -> None:
        self._dial_merge[k] = new_merge_id()

    def _on_dial_moved(self, k: int, steps: int) -> None:
        # The dial wraps at ±180°; the angle may be anywhere: move it by the dial's change, the short way.
        current = self.angle_fields[k].value()
        wanted = steps / _DIAL_STEPS_PER_DEG
        value = current + ((wanted - current + 180.0) % 360.0 - 180.0)
        self.angle_edited.emit(k, value, self._dial_merge[k])

    def show_angles(self, order: str, angles_deg, closeness: float, lock_text: str, locked: bool) -> None:
        set_combo_data(self.order, order)
        for k in range(3):
            axis = order[k]
            ring = ("outer", "middle", "inner")[k if order.isupper() else 2 - k]
            self.axis_labels[k].setText(f"{axis}  ({ring})")
            self.angle_fields[k].show_value(float(angles_deg[k]))
            if not self.dials[k].isSliderDown():
                self.dials[k].blockSignals(True)
                wrapped = (float(angles_deg[k]) + 180.0) % 360.0 - 180.0
                self.dials[k].setValue(int(round(wrapped * _DIAL_STEPS_PER_DEG)))
                self.dials[k].blockSignals(False)
        self.closeness_bar.set_value(closeness, "#e0a020" if locked else "#c0603a" if closeness > 0.95 else "#4f8ff0")
        self.lock_message.setText(lock_text)
        restyle(self.lock_message, LOCK_STYLE if locked else WARN_STYLE if closeness > 0.95 else DIM_STYLE)


class MatrixPage(QWidget):
    """The 3×3 matrix (editable), its determinant and orthonormality error, Orthonormalise / Revert."""

    cell_edited = Signal(int, int, float, int)   # row, column, value, merge id
    orthonormalise_clicked = Signal()
    revert_clicked = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 6, 6, 6)
        grid = QGridLayout()
        self.cells: list[list[NumberField]] = []
        for i in range(3):
            row = []
            for j in range(3):
                cell = NumberField(4, 0.01, limit=100.0)
                cell.setObjectName(f"matrix_{i}{j}")
                cell.valueChanged.connect(lambda v, i=i, j=j: self.cell_edited.emit(i, j, v, self.cells[i][j].merge_id))
                grid.addWidget(cell, i, j)
                row.append(cell)
            self.cells.append(row)
        layout.addLayout(grid)
        self.det_label = value_label()
        self.det_label.setObjectName("matrix_det")
        self.error_label = value_label()
        self.error_label.setObjectName("matrix_error")
        layout.addWidget(self.det_label)
        layout.addWidget(self.error_label)
        buttons = QHBoxLayout()
        self.orthonormalise = QPushButton("Orthonormalise")
        self.orthonormalise.setObjectName("orthonormalise")
        self.orthonormalise.setToolTip("Replace the matrix by the nearest rotation (polar decomposition) and "
                                       "write it to the object (one undo step)")
        self.orthonormalise.clicked.connect(self.orthonormalise_clicked)
        self.revert = QPushButton("Revert")
        self.revert.setObjectName("matrix_revert")
        self.revert.setToolTip("Forget the edited matrix and show the object's rotation again")
        self.revert.clicked.connect(self.revert_clicked)
        buttons.addWidget(self.orthonormalise)
        buttons.addWidget(self.revert)
        layout.addLayout(buttons)
        self.status = _note()
        self.status.setObjectName("matrix_status")
        layout.addWidget(self.status)
        layout.addWidget(_note("Columns are the object's X, Y, Z axes in its parent's space (v' = R v). "
                               "An edited matrix that is not a rotation is kept here, with its determinant "
                               "and error, and is not written to the object until you orthonormalise it."))
        layout.addStretch(1)

    def show_matrix(self, matrix, det: float, error: float, pending: bool) -> None:
        for i in range(3):
            for j in range(3):
                self.cells[i][j].show_value(float(matrix[i][j]))
        self.det_label.setText(f"det R           = {det:+.6f}")
        self.error_label.setText(f"‖RᵀR − I‖_F     = {error:.3e}")
        rotation = error < 1e-6 and det > 0
        restyle(self.error_label, "font-family: monospace;" + ("" if rotation else WARN_STYLE))
        restyle(self.det_label, "font-family: monospace;" + ("" if abs(det - 1) < 1e-6 else WARN_STYLE))
        self.orthonormalise.setEnabled(not rotation or pending)
        self.revert.setEnabled(pending)
        if pending and not rotation:
            self.status.setText("Not a rotation: it would scale or shear the object. Not written to the object "
                                "until orthonormalised.")
            restyle(self.status, WARN_STYLE)
        elif pending:
            self.status.setText("Edited matrix (a rotation).")
            restyle(self.status, DIM_STYLE)
        else:
            self.status.setText("A rotation: orthonormal, det +1.")
            restyle(self.status, OK_STYLE)


class QuaternionPage(QWidget):
    """w, x, y, z fields, |q| with Normalise, the axis-angle reading and a test vector p' = q p q⁻¹."""

    component_edited = Signal(int, float, int)   # component index (w, x, y, z), value, merge id
    normalise_clicked = Signal()
    vector_edited = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 6, 6, 6)
        grid = QGridLayout()
        self.fields: list[NumberField] = []
        for k, name in enumerate("wxyz"):
            field = NumberField(5, 0.01, limit=100.0)
            field.setObjectName(f"quat_{name}")
            field.setPrefix(f"{name}  ")
            field.valueChanged.connect(lambda v, k=k: self.component_edited.emit(k, v, self.fields[k].merge_id))
            grid.addWidget(field, k // 2, k % 2)
            self.fields.append(field)
        layout.addLayout(grid)
        norm_row = QHBoxLayout()
        self.norm_label = value_label()
        self.norm_label.setObjectName("quat_norm")
        norm_row.addWidget(self.norm_label, 1)
        self.normalise = QPushButton("Normalise")
        self.normalise.setObjectName("normalise")
        self.normalise.setToolTip("Divide q by |q|: the same rotation, stored as a unit quaternion")
        self.normalise.clicked.connect(self.normalise_clicked)
        norm_row.addWidget(self.normalise)
        layout.addLayout(norm_row)
        self.axis_angle = value_label()
        self.axis_angle.setObjectName("quat_axis_angle")
        self.axis_angle.setWordWrap(True)
        layout.addWidget(self.axis_angle)
        self.negated = _note()
        self.negated.setObjectName("quat_negated")
        layout.addWidget(self.negated)
        vec_row = QHBoxLayout()
        vec_row.addWidget(QLabel("p ="))
        self.vector_fields: list[NumberField] = []
        for k, value in enumerate((0.0, 0.0, -1.0)):
            field = NumberField(3, 0.1, limit=1000.0)
            field.setObjectName(f"test_vector_{k}")
            field.setValue(value)
            field.valueChanged.connect(lambda _v: self.vector_edited.emit())
            vec_row.addWidget(field)
            self.vector_fields.append(field)
        layout.addLayout(vec_row)
        self.rotated = value_label()
        self.rotated.setObjectName("quat_rotated_vector")
        self.rotated.setWordWrap(True)
        layout.addWidget(self.rotated)
        layout.addStretch(1)

    def test_vector(self) -> tuple[float, float, float]:
        return tuple(f.value() for f in self.vector_fields)  # type: ignore[return-value]

    def show_quaternion(self, q, norm: float, axis, angle_rad: float, rotated, stored_raw: bool,
                        states=None) -> None:
        """Show q (4,); ``states``: each field's colour (``gui.fields.state`` names: "changed" for a
        pending edit, "keyed", "animated", ...), default none."""
        for k in range(4):
            self.fields[k].show_value(float(q[k]), states[k] if states is not None else "")
        unit = abs(norm - 1.0) < 1e-9
        self.norm_label.setText(f"|q| = {norm:.6f}")
        restyle(self.norm_label, "font-family: monospace;" + ("" if unit else WARN_STYLE))
        self.normalise.setEnabled(not unit)
        self.axis_angle.setText(f"axis {fmt_vector(axis, 4)}\nangle {math.degrees(angle_rad):.3f}°")
        negated = [-float(c) for c in q]
        self.negated.setText(f"q and −q = {fmt_vector(negated, 4)} are the same rotation (the sandwich uses q "
                             "twice, so the sign cancels)." + ("" if unit else " The object stores it as given; "
                                                                               "its rotation is q/|q|." if stored_raw
                                                               else ""))
        self.rotated.setText(f"p' = q p q⁻¹ = {fmt_vector(rotated, 4)}")


__all__ = ["EulerPage", "MatrixPage", "QuaternionPage", "lock_text"]
