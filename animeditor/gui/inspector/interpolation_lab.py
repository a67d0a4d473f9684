"""The interpolation lab: six ways between two orientations, side by side, with their angular speed.

Tabs:
- **Interpolation**: two orientations (a preset; the two rotation keys around the playhead on the
  selected object; or typed Euler angles) interpolated by Euler lerp, component-wise matrix lerp,
  matrix decompose-lerp-recompose, nlerp, slerp and squad (``core.rotation.interpolation_compare``). Each gets a
  panel with a ghost airplane on a unit sphere and the traces of its forward and up axis tips; under
  them, pyqtgraph plots of the angular speed over t (slerp's is flat) and of det M(t).
- **Quaternion calculator** (``gui/inspector/quaternion_calculator.py``), **Quaternions vs matrices**
  (``gui/inspector/rotation_comparison.py``) and **Skinning** (``gui/inspector/skinning_comparison.py``:
  a twisted arm, linear blend beside dual-quaternion skinning, with the joint's measured radius).

The lab reads the document and never edits it. Open it with :func:`show_interpolation_lab`.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (QComboBox, QDialog, QGridLayout, QHBoxLayout, QLabel, QPushButton, QSlider,
                               QSplitter, QTabWidget, QVBoxLayout, QWidget)

from animeditor.core.document import Document
from animeditor.core.rotation.euler import quat_from_euler, quat_to_euler
from animeditor.core.rotation.interpolation_compare import PRESETS, SCHEMES, InterpolationComparison, compare_interpolations
from animeditor.core.rotation.edits import keys_around
from animeditor.core.skeleton.edits import owner_exists, owner_value
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.inspector.quaternion_calculator import QuaternionCalculator
from animeditor.gui.inspector.rotation_comparison import RotationComparison
from animeditor.gui.inspector.rotation_fields import NumberField, order_combo, set_combo_data
from animeditor.gui.inspector.scheme_panel import SchemePanel
from animeditor.gui.inspector.skinning_comparison import SkinningComparison
from animeditor.gui.selection import Selection

SCHEME_COLORS = {
    "euler_lerp": QColor("#ef5350"), "matrix_lerp": QColor("#ffb74d"), "matrix_decompose_lerp": QColor("#ba68c8"),
    "nlerp": QColor("#4fc3f7"), "slerp": QColor("#81c784"), "squad": QColor("#f06292"),
}
KEYS_SOURCE = "keys"
TYPED_SOURCE = "typed"
SAMPLES = 121
PLAY_PERIOD_S = 3.0
PLAY_TICK_MS = 33


class InterpolationTab(QWidget):
    """The schemes between two orientations (see the module docstring)."""

    def __init__(self, document: Document, selection: Selection, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.selection = selection
        self.comparison: InterpolationComparison | None = None
        self.neighbours: tuple = (None, None)
        self.t = 0.5
        self._build()
        self._links = DocumentLinks(self)
        self.set_document(document)
        selection.changed.connect(self._on_document_changed)
        self._timer = QTimer(self)
        self._timer.setInterval(PLAY_TICK_MS)
        self._timer.timeout.connect(self._on_tick)
        self.choose_source(f"preset:{PRESETS[0].name}")

    # ------------------------------------------------------------------ building
    def _build(self) -> None:
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 6, 6, 6)
        controls = QHBoxLayout()
        controls.addWidget(QLabel("Orientations"))
        self.source = QComboBox()
        self.source.setObjectName("lab_source")
        for preset in PRESETS:
            self.source.addItem(f"Preset: {preset.name}", f"preset:{preset.name}")
        self.source.addItem("Keys around the playhead (selected object)", KEYS_SOURCE)
        self.source.addItem("Typed below", TYPED_SOURCE)
        self.source.currentIndexChanged.connect(lambda _i: self.choose_source(self.source.currentData()))
        controls.addWidget(self.source, 2)
        controls.addWidget(QLabel("Euler order"))
        self.order = order_combo()
        self.order.setObjectName("lab_order")
        self.order.currentIndexChanged.connect(lambda _i: self._on_order_chosen())
        controls.addWidget(self.order, 1)
        layout.addLayout(controls)
        editors = QHBoxLayout()
        self.start_fields = self._angle_editor(editors, "Start")
        self.end_fields = self._angle_editor(editors, "End")
        layout.addLayout(editors)
        t_row = QHBoxLayout()
        self.play = QPushButton("Play")
        self.play.setObjectName("lab_play")
        self.play.setCheckable(True)
        self.play.toggled.connect(self._on_play_toggled)
        t_row.addWidget(self.play)
        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setObjectName("lab_t")
        self.slider.setRange(0, 1000)
        self.slider.setValue(int(self.t * 1000))
        self.slider.valueChanged.connect(lambda v: self.set_t(v / 1000.0))
        t_row.addWidget(self.slider, 1)
        self.t_label = QLabel()
        self.t_label.setMinimumWidth(60)
        t_row.addWidget(self.t_label)
        layout.addLayout(t_row)
        self.info = QLabel()
        self.info.setObjectName("lab_info")
        self.info.setWordWrap(True)
        self.info.setStyleSheet("color: #a8a8a8;")
        layout.addWidget(self.info)
        splitter = QSplitter(Qt.Orientation.Vertical)
        grid_host = QWidget()
        grid = QGridLayout(grid_host)
        grid.setContentsMargins(0, 0, 0, 0)
        grid.setSpacing(4)
        self.panels: dict[str, SchemePanel] = {}
        for i, name in enumerate(SCHEMES):
            panel = SchemePanel(SCHEME_COLORS[name])
            panel.setObjectName(f"scheme_{name}")
            grid.addWidget(panel, i // 3, i % 3)
            self.panels[name] = panel
        splitter.addWidget(grid_host)
        splitter.addWidget(self._build_plots())
        splitter.setStretchFactor(0, 5)
        splitter.setStretchFactor(1, 3)
        splitter.setSizes([520, 300])
        layout.addWidget(splitter, 1)

    def _angle_editor(self, row: QHBoxLayout, title: str) -> list[NumberField]:
        row.addWidget(QLabel(title))
        fields = []
        for k in range(3):
            field = NumberField(1, 5.0, "°", limit=3600.0)
            field.setObjectName(f"lab_{title.lower()}_{k}")
            field.valueChanged.connect(lambda _v: self._on_typed())
            row.addWidget(field, 1)
            fields.append(field)
        row.addSpacing(12)
        return fields

    def _build_plots(self) -> QWidget:
        host = QWidget()
        row = QHBoxLayout(host)
        row.setContentsMargins(0, 0, 0, 0)
        self.speed_plot = pg.PlotWidget(background="#1d1f22")
        self.speed_plot.setObjectName("lab_speed_plot")
        self.speed_plot.setTitle("Angular speed over t (° per unit t) — slerp's is flat", color="#d0d0d0")
        self.speed_plot.setLabel("bottom", "t")
        self.speed_plot.showGrid(x=True, y=True, alpha=0.25)
        self.speed_plot.setLabel("left", "° per unit t")
        legend = self.speed_plot.addLegend(offset=(-10, 4), labelTextColor="#d0d0d0", brush=pg.mkBrush(20, 20, 20, 210))
        legend.setColumnCount(3)
        # Decompose-lerp-recompose follows the Euler lerp exactly: dashed, so both stay visible.
        self.speed_curves = {name: self.speed_plot.plot([], [], pen=pg.mkPen(
            SCHEME_COLORS[name], width=2.5, style=Qt.PenStyle.DashLine if name == "matrix_decompose_lerp"
            else Qt.PenStyle.SolidLine), name=name.replace("_", " ")) for name in SCHEMES}
        self.det_plot = pg.PlotWidget(background="#1d1f22")
        self.det_plot.setObjectName("lab_det_plot")
        self.det_plot.setTitle("det M(t) — only the matrix lerp leaves 1", color="#d0d0d0")
        self.det_plot.setLabel("bottom", "t")
        self.det_plot.showGrid(x=True, y=True, alpha=0.25)
        self.det_curves = {name: self.det_plot.plot([], [], pen=pg.mkPen(SCHEME_COLORS[name], width=2))
                           for name in ("slerp", "matrix_lerp")}
        self.t_lines = []
        for plot in (self.speed_plot, self.det_plot):
            line = pg.InfiniteLine(pos=self.t, angle=90, pen=pg.mkPen("#bbbbbb", width=1, style=Qt.PenStyle.DashLine))
            plot.addItem(line)
            self.t_lines.append(line)
        row.addWidget(self.speed_plot, 3)
        row.addWidget(self.det_plot, 2)
        return host

    def set_document(self, document: Document) -> None:
        self.document = document
        self._links.link(document, [("changed", self._on_document_changed),
                                    ("time_changed", self._on_document_changed)])
        if self.source.currentData() == KEYS_SOURCE:
            self._compare_keys()

    # ------------------------------------------------------------------ sources
    def choose_source(self, source: str) -> None:
        """``preset:<name>``, ``keys`` or ``typed``: where the two orientations come from."""
        set_combo_data(self.source, source)
        if source.startswith("preset:"):
            preset = next(p for p in PRESETS if f"preset:{p.name}" == source)
            set_combo_data(self.order, preset.order)
            self._show_angles(np.radians(preset.start_deg), np.radians(preset.end_deg))
            q0, q1, before, after = preset.quaternions()
            self._compare(q0, q1, (before, after), preset.description)
        elif source == KEYS_SOURCE:
            self._compare_keys()
        else:
            self._on_typed(switch=False)

    def _compare_keys(self) -> None:
        oid = self.selection.active_owner
        if oid is None or not owner_exists(self.document, oid):
            self.info.setText("Select an object with rotation keys to compare the interpolation between them.")
            return
        found = keys_around(self.document, oid, self.document.time_s)
        if found is None:
            self.info.setText(f"{owner_value(self.document, oid).name} has fewer than two rotation keys.")
            return
        t0, t1, q0, q1, before, after = found
        mode = owner_value(self.document, oid).rotation_mode
        if mode != "quaternion":
            set_combo_data(self.order, mode)
        order = self.order.currentData()
        self._show_angles(quat_to_euler(q0, order), quat_to_euler(q1, order))
        fps = self.document.fps
        self._compare(q0, q1, (before, after), f"{owner_value(self.document, oid).name}: keys at frames {t0 * fps:g} and "
                                               f"{t1 * fps:g} (squad uses the keys either side).")

    def _show_angles(self, start_rad, end_rad) -> None:
        for fields, angles in ((self.start_fields, start_rad), (self.end_fields, end_rad)):
            for field, a in zip(fields, np.degrees(angles)):
                field.show_value(float(a))

    def _typed(self) -> tuple[np.ndarray, np.ndarray]:
        order = self.order.currentData()
        start = np.radians([f.value() for f in self.start_fields])
        end = np.radians([f.value() for f in self.end_fields])
        return quat_from_euler(start, order), quat_from_euler(end, order)

    def _on_typed(self, switch: bool = True) -> None:
        if switch and self.source.currentData() != TYPED_SOURCE:
            set_combo_data(self.source, TYPED_SOURCE)
        q0, q1 = self._typed()
        self._compare(q0, q1, (None, None), "Typed orientations (Euler angles in the chosen order). Squad has no "
                                            "neighbouring keys here, so it is exactly slerp.")

    def _on_order_chosen(self) -> None:
        source = self.source.currentData()
        if source == TYPED_SOURCE or source.startswith("preset:"):
            # The same two orientations, read in the new order (the Euler schemes change; the others do not).
            if self.comparison is not None:
                order = self.order.currentData()
                self._show_angles(quat_to_euler(self.comparison.q0, order), quat_to_euler(self.comparison.q1, order))
                self._compare(self.comparison.q0, self.comparison.q1, self.neighbours, self.info.text())
        else:
            self._compare_keys()

    def _on_document_changed(self, *_args) -> None:
        if self.source.currentData() == KEYS_SOURCE and self.isVisible():
            self._compare_keys()

    # ------------------------------------------------------------------ comparing and showing
    def _compare(self, q0, q1, neighbours, text: str) -> None:
        self.neighbours = neighbours
        self.comparison = compare_interpolations(q0, q1, self.order.currentData(), SAMPLES,
                                                 q_before=neighbours[0], q_after=neighbours[1])
        c = self.comparison
        euler, slerp = c.path("euler_lerp"), c.path("slerp")
        self.info.setText(f"{text}\nShortest turn {np.degrees(c.geodesic_rad):.1f}°. Euler lerp turns "
                          f"{np.degrees(euler.path_angle_rad):.1f}° (speed spread {euler.speed_spread:.3f}); "
                          f"slerp {np.degrees(slerp.path_angle_rad):.1f}° (spread {slerp.speed_spread:.1e}).")
        mid_t = 0.5 * (c.paths[0].t[1:] + c.paths[0].t[:-1])
        for path in c.paths:
            self.panels[path.name].set_path(path, self.t)
            self.speed_curves[path.name].setData(mid_t, np.degrees(path.angular_speed))
            if path.name in self.det_curves:
                self.det_curves[path.name].setData(path.t, path.determinant)
        self.det_plot.setYRange(min(0.0, float(c.path("matrix_lerp").determinant.min())), 1.1)
        # Room above the curves for the legend.
        top = max(float(np.degrees(np.max(p.angular_speed))) for p in c.paths)
        self.speed_plot.setYRange(0.0, 1.45 * top, padding=0.0)
        self._show_t()

    def speed_data(self, name: str) -> np.ndarray:
        """The angular speeds (° per unit t) the plot shows for scheme ``name``."""
        return np.asarray(self.speed_curves[name].getData()[1])

    def set_t(self, t: float) -> None:
        self.t = min(max(float(t), 0.0), 1.0)
        if self.slider.value() != round(self.t * 1000):
            self.slider.blockSignals(True)
            self.slider.setValue(round(self.t * 1000))
            self.slider.blockSignals(False)
        for panel in self.panels.values():
            panel.set_t(self.t)
        self._show_t()

    def _show_t(self) -> None:
        self.t_label.setText(f"t = {self.t:.3f}")
        for line in self.t_lines:
            line.setValue(self.t)

    def _on_play_toggled(self, on: bool) -> None:
        self.play.setText("Pause" if on else "Play")
        if on:
            self._timer.start()
        else:
            self._timer.stop()

    def _on_tick(self) -> None:
        step = PLAY_TICK_MS / 1000.0 / PLAY_PERIOD_S
        self.set_t((self.t + step) % 1.0 if self.t < 1.0 else 0.0)


class InterpolationLab(QWidget):
    """Interpolation, quaternion calculator and quaternions-vs-matrices tabs."""

    def __init__(self, document: Document, selection: Selection, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("interpolation_lab")
        self.setWindowTitle("Interpolation Lab")
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        self.tabs = QTabWidget()
        self.interpolation = InterpolationTab(document, selection)
        self.calculator = QuaternionCalculator(document, selection)
        self.comparison = RotationComparison()
        self.skinning = SkinningComparison()
        self.tabs.addTab(self.interpolation, "Interpolation")
        self.tabs.addTab(self.calculator, "Quaternion calculator")
        self.tabs.addTab(self.comparison, "Quaternions vs matrices")
        self.tabs.addTab(self.skinning, "Skinning")
        layout.addWidget(self.tabs)

    def set_document(self, document: Document) -> None:
        self.interpolation.set_document(document)
        self.calculator.set_document(document)


def show_interpolation_lab(parent: QWidget, document: Document, selection: Selection) -> QDialog:
    """Open the lab in a non-modal window over ``parent`` (View ▸ Interpolation Lab); returns the dialog."""
    dialog = QDialog(parent)
    dialog.setObjectName("interpolation_lab_dialog")
    dialog.setWindowTitle("Interpolation Lab — why quaternions")
    dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
    layout = QVBoxLayout(dialog)
    layout.setContentsMargins(0, 0, 0, 0)
    dialog.lab = InterpolationLab(document, selection, dialog)
    layout.addWidget(dialog.lab)
    dialog.resize(1180, 900)
    dialog.show()
    return dialog


__all__ = ["InterpolationLab", "InterpolationTab", "SCHEME_COLORS", "show_interpolation_lab"]
