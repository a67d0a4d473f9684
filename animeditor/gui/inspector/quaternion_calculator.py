"""The lab's quaternion calculator: two quaternions, their products both ways, conjugates, inverses,
norms, and what each does to a vector. Every number comes from ``core.rotation.quaternion``.

q1 and q2 are typed (w, x, y, z) or picked from an object (its orientation at the playhead). The
products show that the Hamilton product does not commute: q1·q2 rotates by q2 first, then by q1.
"""

from __future__ import annotations

import html

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QComboBox, QGridLayout, QGroupBox, QLabel, QVBoxLayout, QWidget

from animeditor.core.rotation import quaternion as quat
from animeditor.core.document import Document
from animeditor.core.rotation.edits import orientation_at
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.inspector.rotation_fields import NumberField, fmt_vector
from animeditor.gui.selection import Selection

DEFAULT_Q1 = tuple(float(c) for c in quat.from_axis_angle([1.0, 0.0, 0.0], np.radians(45.0)))
DEFAULT_Q2 = tuple(float(c) for c in quat.from_axis_angle([0.0, 1.0, 0.0], np.radians(90.0)))
DECIMALS = 6
UNIT_TOLERANCE = 10.0 ** -DECIMALS  # typed to DECIMALS places, a unit quaternion is unit to about this


class QuaternionCalculator(QWidget):
    """q1, q2 and everything computed from them (see the module docstring)."""

    def __init__(self, document: Document, selection: Selection, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.selection = selection
        layout = QVBoxLayout(self)
        layout.setContentsMargins(8, 8, 8, 8)
        self.q_fields: list[list[NumberField]] = []
        self.pickers: list[QComboBox] = []
        inputs = QGroupBox("Quaternions (w, x, y, z)")
        grid = QGridLayout(inputs)
        for row, (name, default) in enumerate((("q1", DEFAULT_Q1), ("q2", DEFAULT_Q2))):
            grid.addWidget(QLabel(name), row, 0)
            fields = []
            for k, letter in enumerate("wxyz"):
                field = NumberField(DECIMALS, 0.05, limit=1000.0)
                field.setObjectName(f"calc_{name}_{letter}")
                field.setPrefix(f"{letter}  ")
                field.setValue(default[k])
                field.valueChanged.connect(lambda _v: self.recompute())
                grid.addWidget(field, row, 1 + k)
                fields.append(field)
            self.q_fields.append(fields)
            picker = QComboBox()
            picker.setObjectName(f"calc_{name}_object")
            picker.setToolTip("Take the orientation of an object at the playhead")
            picker.activated.connect(lambda _i, r=row: self._on_pick(r))
            grid.addWidget(picker, row, 5)
            self.pickers.append(picker)
        grid.addWidget(QLabel("v"), 2, 0)
        self.v_fields = []
        for k, value in enumerate((1.0, 0.0, 0.0)):
            field = NumberField(3, 0.1, limit=1000.0)
            field.setObjectName(f"calc_v_{k}")
            field.setPrefix(f"{'xyz'[k]}  ")
            field.setValue(value)
            field.valueChanged.connect(lambda _v: self.recompute())
            grid.addWidget(field, 2, 1 + k)
            self.v_fields.append(field)
        layout.addWidget(inputs)
        intro = QLabel("The Hamilton product q1·q2 rotates by q2 first, then by q1; swapping them changes the "
                       "result. For a unit quaternion the inverse is the conjugate.")
        intro.setWordWrap(True)
        intro.setStyleSheet("color: #a8a8a8;")
        layout.addWidget(intro)
        self.results = QLabel()
        self.results.setObjectName("calc_results")
        self.results.setWordWrap(True)
        self.results.setTextFormat(Qt.TextFormat.RichText)
        self.results.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.results.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        layout.addWidget(self.results, 1)
        self._links = DocumentLinks(self)
        self.set_document(document)

    def set_document(self, document: Document) -> None:
        self.document = document
        self._links.link(document, [("objects_changed", self._fill_pickers)])
        self._fill_pickers()
        self.recompute()

    def _fill_pickers(self) -> None:
        for picker in self.pickers:
            picker.blockSignals(True)
            picker.clear()
            picker.addItem("From object…", None)
            for oid, obj in self.document.objects.items():
                picker.addItem(obj.name, oid)
            picker.blockSignals(False)

    def _on_pick(self, row: int) -> None:
        oid = self.pickers[row].currentData()
        if oid is None or oid not in self.document.objects:
            return
        self.set_quaternion(row, orientation_at(self.document, oid, self.document.time_s))
        self.pickers[row].setCurrentIndex(0)

    def set_quaternion(self, row: int, q) -> None:
        for field, value in zip(self.q_fields[row], np.asarray(q, dtype=np.float64)):
            field.blockSignals(True)
            field.setValue(float(value))
            field.blockSignals(False)
        self.recompute()

    def quaternions(self) -> tuple[np.ndarray, np.ndarray]:
        return tuple(np.array([f.value() for f in fields]) for fields in self.q_fields)  # type: ignore[return-value]

    def recompute(self) -> None:
        q1, q2 = self.quaternions()
        v = np.array([f.value() for f in self.v_fields])
        rows: list[tuple[str, str]] = []
        p12, p21 = quat.multiply(q1, q2), quat.multiply(q2, q1)
        rows += [("q1 · q2", fmt_vector(p12)), ("q2 · q1", fmt_vector(p21)),
                 ("q1·q2 − q2·q1", fmt_vector(p12 - p21) + ("   (zero: these two commute)"
                                                            if np.allclose(p12, p21, atol=1e-12) else
                                                            "   (not zero: the product does not commute)"))]
        for name, q in (("q1", q1), ("q2", q2)):
            n = float(quat.norm(q))
            note = "" if abs(n - 1.0) < UNIT_TOLERANCE else f"   (not unit: it rotates as {name}/|{name}|)"
            rows.append((f"|{name}|", f"{n:.6f}{note}"))
            rows.append((f"{name}*", fmt_vector(quat.conjugate(q))))
            if n > 0.0:
                axis, angle = quat.to_axis_angle(q)
                rows.append((f"{name}⁻¹ = {name}*/|{name}|²", fmt_vector(quat.inverse(q))))
                rows.append((f"{name} as axis-angle", f"{np.degrees(float(angle)):.3f}° about {fmt_vector(axis, 4)}"))
                rows.append((f"{name} v {name}⁻¹", fmt_vector(quat.rotate_vectors_sandwich(q, v))))
            else:
                rows.append((f"{name}⁻¹", "none: the zero quaternion has no inverse and is no rotation"))
        if float(quat.norm(p12)) > 0.0:
            both = quat.rotate_vectors_sandwich(p12, v)
            rows.append(("(q1·q2) v (q1·q2)⁻¹", fmt_vector(both) + "   = q1 (q2 v q2⁻¹) q1⁻¹: q2 first"))
            rows.append(("(q2·q1) v (q2·q1)⁻¹", fmt_vector(quat.rotate_vectors_sandwich(p21, v))))
        body = "".join(f"<tr><td style='color:#a8a8a8; padding-right:14px'>{html.escape(a)}</td>"
                       f"<td style='font-family:monospace'>{html.escape(b)}</td></tr>" for a, b in rows)
        self.results.setText(f"<table cellspacing='3'>{body}</table>")
        self.rows = rows


__all__ = ["QuaternionCalculator"]
