"""The lab's "Quaternions vs matrices" panel: the lecture's comparison, with numbers the code measures.

Storage comes from the sizes of what the core returns, operation counts from running the counted
scalar formulas (``core.rotation.operation_counts`` via ``core.rotation.costs``), drift from composing 10,000
small rotations both ways in float64 and float32 (measured when the panel is first shown, or on
"Measure again" with the next seed). Nothing in the table is typed in.
"""

from __future__ import annotations

import html

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QHBoxLayout, QLabel, QPushButton, QVBoxLayout, QWidget

from animeditor.core.rotation import costs
DRIFT_STEPS = 10_000
DRIFT_STEP_RAD = 0.01


class RotationComparison(QWidget):
    """A table of storage, counted operations and measured drift for quaternions and matrices."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(10, 10, 10, 10)
        self.table = QLabel()
        self.table.setObjectName("comparison_table")
        self.table.setTextFormat(Qt.TextFormat.RichText)
        self.table.setWordWrap(True)
        self.table.setAlignment(Qt.AlignmentFlag.AlignTop | Qt.AlignmentFlag.AlignLeft)
        self.table.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        layout.addWidget(self.table, 1)
        row = QHBoxLayout()
        self.measure = QPushButton("Measure drift again")
        self.measure.setObjectName("measure_drift")
        self.measure.setToolTip(f"Compose {DRIFT_STEPS:,} new random small rotations both ways")
        self.measure.clicked.connect(lambda: self.measure_drift(self.seed + 1))
        row.addStretch(1)
        row.addWidget(self.measure)
        layout.addLayout(row)
        self.storage = costs.storage()
        self.ops = costs.operation_costs()
        self.seed = 0
        self.drift: dict[str, costs.DriftReport] = {}
        self._render()

    def showEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().showEvent(event)
        if not self.drift:
            self.measure_drift(self.seed)

    def measure_drift(self, seed: int) -> None:
        """Compose DRIFT_STEPS small rotations as matrices and as quaternions, in float64 and float32."""
        self.seed = int(seed)
        self.drift = {np.dtype(dt).name: costs.composition_drift(DRIFT_STEPS, DRIFT_STEP_RAD, dt, self.seed)
                      for dt in (np.float64, np.float32)}
        self._render()

    def rows(self) -> list[tuple[str, str, str, str]]:
        """(what, quaternion, 3×3 matrix, note) rows of the table, as shown."""
        s, o = self.storage, self.ops
        out = [
            ("Storage", f"{s.quaternion} floats", f"{s.matrix3} floats ({s.matrix4} as 4×4)",
             f"{s.matrix3 / s.quaternion:.2f}× (3×3) and {s.matrix4 / s.quaternion:.0f}× (4×4) the quaternion"),
            ("Compose two rotations", str(o.quat_compose), f"{o.matrix3_compose}  (4×4: {o.matrix4_compose})",
             f"{o.matrix3_compose.total / o.quat_compose.total:.2f}× the arithmetic for the 3×3 product"),
            ("Rotate one vector", f"{o.quat_rotate}  (as q p q*: {o.quat_rotate_sandwich})", str(o.matrix3_rotate),
             "rotating many vectors: convert once to a matrix, then 9 mul / 6 add each"),
            ("Renormalise", str(o.quat_normalize), f"{o.matrix3_gram_schmidt} (Gram–Schmidt)",
             "a quaternion off unit length is still a rotation (q/|q|); a drifted matrix scales and shears"),
            ("Hand to OpenGL", f"{o.quat_to_matrix3} to make its matrix", "uploaded as is",
             "GLSL takes matrices: evaluation turns each quaternion into a 4×4 world matrix before upload"),
        ]
        for name, report in self.drift.items():
            out.append((f"Drift after {report.steps:,} compositions ({name})",
                        f"||q| − 1| = {report.quaternion_norm_error:.2e}",
                        f"‖RᵀR − I‖ = {report.matrix_orthonormality_error:.2e}",
                        f"after one renormalisation: {report.quaternion_error_after_repair:.1e} / "
                        f"{report.matrix_error_after_repair:.1e}; the two results differ by "
                        f"{np.degrees(report.disagreement_rad):.1e}°"))
        return out

    def _render(self) -> None:
        head = ("", "Quaternion", "3×3 matrix", "")
        cells = "".join(f"<th align='left' style='color:#e0e0e0; padding:4px 10px'>{html.escape(h)}</th>" for h in head)
        body = [f"<tr>{cells}</tr>"]
        for i, (what, q, m, note) in enumerate(self.rows()):
            bg = "#262829" if i % 2 else "#2d2f31"
            body.append(f"<tr style='background:{bg}'>"
                        f"<td style='color:#bdbdbd; padding:5px 10px'><b>{html.escape(what)}</b></td>"
                        f"<td style='font-family:monospace; color:#9fe0a0; padding:5px 10px'>{html.escape(q)}</td>"
                        f"<td style='font-family:monospace; color:#ffcc80; padding:5px 10px'>{html.escape(m)}</td>"
                        f"<td style='color:#9a9a9a; padding:5px 10px'>{html.escape(note)}</td></tr>")
        pending = "" if self.drift else "<p style='color:#9a9a9a'>Drift is measured when this tab is shown.</p>"
        self.table.setText(
            "<p style='color:#cfcfcf'>Counts are taken by running the core's formulas with numbers that count "
            "their own multiplications (mul), additions and subtractions (add), divisions and square roots. "
            f"Drift: {DRIFT_STEPS:,} random turns of about {np.degrees(DRIFT_STEP_RAD):.2f}° composed as "
            f"R ← R·dR and q ← q·dq (seed {self.seed}).</p>"
            f"<table cellspacing='0'>{''.join(body)}</table>{pending}")


__all__ = ["RotationComparison"]
