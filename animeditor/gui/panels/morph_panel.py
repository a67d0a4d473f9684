"""The morph panel: one slider per morph target (or the state of a keyed-state morph) of the active object.

Shown by the properties panel for ``morph_mesh`` and ``morph_sequence`` objects. Each slider shows
the weight at the playhead (tinted as a number field is: keyed, animated, changed but not keyed) over
its target's range; dragging it is one undo step (every change of the drag pushes with the drag's
merge id) and follows auto-key exactly as a property field does (``gui.object_commands.edit_property``:
with auto-key off an animated weight shows the new value until the frame changes). ``I`` with the
mouse over a slider keys that weight (or the state) at the playhead. The normals option of a blend-shape
object (blend or recompute) is a combo box below the sliders.
"""

from __future__ import annotations

import itertools
from dataclasses import replace

from PySide6.QtCore import QEvent, QObject, Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import (QApplication, QComboBox, QGridLayout, QGroupBox, QLabel, QSlider, QVBoxLayout,
                               QWidget)

from animeditor.core.channel_flags import channel_name
from animeditor.core.curves import edits
from animeditor.core.document import Document
from animeditor.core.mesh.morph import NORMAL_MODES
from animeditor.core.mesh.morph_objects import morph_mesh_spec, morph_sequence_spec
from animeditor.core.target import format_target
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.commands import push_patch
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.fields.number_field import COLORS
from animeditor.gui.fields.pending import pending_of
from animeditor.gui.fields.state import field_state
from animeditor.gui.object_commands import edit_property, shown_value

STEPS = 1000                         # slider positions across a target's range
_merge_ids = itertools.count(40_000)  # one per drag
_TINT = {**COLORS, "": "transparent"}   # the number fields' colours
MORPH_KINDS = ("morph_mesh", "morph_sequence")


class WeightRow:
    """One slider: which property component it edits and its [low, high] range."""

    def __init__(self, panel: "MorphPanel", prop: str, component: int, name: str, low: float, high: float) -> None:
        self.prop, self.component, self.name, self.low, self.high = prop, component, name, low, high
        self.label = QLabel(name)
        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setObjectName(f"morph_{name}")
        self.slider.setRange(0, STEPS)
        self.slider.setMouseTracking(True)
        self.slider.setToolTip(f"{name}: {low:g} … {high:g}. Drag to set (one undo step); I over it to key.")
        self.value_label = QLabel()
        self.value_label.setMinimumWidth(52)
        self.value_label.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        self.merge_id = next(_merge_ids)
        self.slider.sliderPressed.connect(self._on_slider_pressed)
        self.slider.sliderReleased.connect(self._on_slider_released)
        self.slider.valueChanged.connect(lambda position: panel.on_row_moved(self, position))

    def value_at(self, position: int) -> float:
        return self.low + (self.high - self.low) * position / STEPS

    def position_of(self, value: float) -> int:
        fraction = (min(max(value, self.low), self.high) - self.low) / (self.high - self.low)
        return round(fraction * STEPS)

    def _on_slider_pressed(self) -> None:
        self.merge_id = next(_merge_ids)

    def _on_slider_released(self) -> None:
        self.merge_id = next(_merge_ids)   # the next drag (or key press) is a step of its own

    def widgets(self) -> tuple[QWidget, ...]:
        return (self.label, self.slider, self.value_label)


class _HoverKeyFilter(QObject):
    """Tracks the slider under the mouse and takes ``I`` for it before the window's Insert Key shortcut."""

    def __init__(self, panel: "MorphPanel") -> None:
        super().__init__(panel)
        self.panel = panel
        self.hovered: WeightRow | None = None

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802 - Qt override
        kind = event.type()
        if kind in (QEvent.Type.Enter, QEvent.Type.MouseMove, QEvent.Type.HoverMove):
            row = self.panel.row_of(watched)
            if row is not None:
                self.hovered = row
        elif kind == QEvent.Type.Leave and self.panel.row_of(watched) is self.hovered:
            self.hovered = None
        elif kind in (QEvent.Type.ShortcutOverride, QEvent.Type.KeyPress) and self.hovered is not None:
            key_event: QKeyEvent = event  # type: ignore[assignment]
            if key_event.key() == Qt.Key.Key_I and key_event.modifiers() == Qt.KeyboardModifier.NoModifier \
                    and self.panel.isVisible() and self.hovered in self.panel.rows:
                event.accept()
                if kind == QEvent.Type.KeyPress and not key_event.isAutoRepeat():
                    self.panel.key_row(self.hovered)
                return True
        return False


class MorphPanel(ContextView, QGroupBox):
    """Sliders for the active object's morph weights (or state); hidden for other objects."""

    def __init__(self, context: EditorContext, parent: QWidget | None = None) -> None:
        super().__init__("Morph", parent)
        self.setObjectName("morph_panel")
        self.editor_context = context
        document = context.document
        selection = context.selection
        self.rows: list[WeightRow] = []
        self._shown: tuple | None = None   # (object id, kind, names, ranges) the rows were built for
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 6, 6, 6)
        self._grid_host = QWidget()
        self._grid = QGridLayout(self._grid_host)
        self._grid.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self._grid_host)
        self.states_label = QLabel()
        self.states_label.setWordWrap(True)
        layout.addWidget(self.states_label)
        self.normals = QComboBox()
        self.normals.setObjectName("morph_normals")
        self.normals.addItem("Normals: blended", "blend")
        self.normals.addItem("Normals: recomputed", "recompute")
        self.normals.setToolTip("Blend the targets' normals like their positions, or recompute them from the "
                                "blended positions")
        self.normals.currentIndexChanged.connect(self._on_normals_chosen)
        layout.addWidget(self.normals)
        self._filter = _HoverKeyFilter(self)
        QApplication.instance().installEventFilter(self._filter)
        selection.changed.connect(self.refresh)
        self._links = DocumentLinks(self)
        self._links.link(document, [("changed", self.refresh), ("time_changed", self._on_time_changed)])
        pending_of(context).changed.connect(self._on_pending_changed)
        self.refresh()

    def set_document(self, document: Document) -> None:
        self.editor_context.set_document(document)  # a no-op when the window already swapped it
        self._shown = None
        self._links.link(document, [("changed", self.refresh), ("time_changed", self._on_time_changed)])
        self.refresh()

    def row_of(self, widget: QObject) -> WeightRow | None:
        for row in self.rows:
            if widget in row.widgets():
                return row
        return None

    def row(self, name: str) -> WeightRow:
        """The slider row of target (or ``"state"``) ``name``."""
        for row in self.rows:
            if row.name == name:
                return row
        raise KeyError(f"the morph panel has no slider {name!r}; it has {', '.join(r.name for r in self.rows)}")

    def active_object(self) -> str | None:
        oid = self.selection.active_object
        if oid in self.document.objects and self.document.objects[oid].kind in MORPH_KINDS:
            return oid
        return None

    # ------------------------------------------------------------------ showing
    def _on_time_changed(self, _time_s: float) -> None:
        if self.isVisible():
            self.refresh()

    def _on_pending_changed(self) -> None:
        if self.isVisible():
            self.refresh()

    def _layout_key(self, oid: str) -> tuple:
        obj = self.document.objects[oid]
        if obj.kind == "morph_mesh":
            spec = morph_mesh_spec(obj)
            return (oid, obj.kind, spec.names, tuple(map(tuple, spec.ranges().tolist())))
        return (oid, obj.kind, morph_sequence_spec(obj).names, ())

    def _rebuild(self, key: tuple) -> None:
        for row in self.rows:
            for widget in row.widgets():
                widget.removeEventFilter(self._filter)
                widget.deleteLater()
        self.rows = []
        self._filter.hovered = None
        oid, kind, names, ranges = key
        if kind == "morph_mesh":
            self.rows = [WeightRow(self, "morph_weight", i, name, lo, hi)
                         for i, (name, (lo, hi)) in enumerate(zip(names, ranges))]
        else:
            self.rows = [WeightRow(self, "morph_state", 0, "state", 0.0, float(max(len(names) - 1, 1)))]
        for r, row in enumerate(self.rows):
            for c, widget in enumerate(row.widgets()):
                self._grid.addWidget(widget, r, c)
                widget.installEventFilter(self._filter)
                widget.show()   # a layout shows widgets added to a visible parent only later, queued
        self._shown = key

    def refresh(self) -> None:
        oid = self.active_object()
        self.setVisible(oid is not None)
        if oid is None:
            return
        try:
            key = self._layout_key(oid)
        except (ValueError, KeyError, TypeError) as error:   # malformed morph data: say so, show no sliders
            self.states_label.setText(str(error))
            return
        if key != self._shown:
            self._rebuild(key)
        obj = self.document.objects[oid]
        for row in self.rows:
            value, anim = self._channel(oid, row)
            row.slider.blockSignals(True)
            if not row.slider.isSliderDown():
                row.slider.setValue(row.position_of(value))
            row.slider.blockSignals(False)
            row.value_label.setText(f"{value:.3f}")
            row.value_label.setStyleSheet(f"background-color: {_TINT[anim]};")
        if obj.kind == "morph_mesh":
            self.normals.setVisible(True)
            self.normals.blockSignals(True)
            self.normals.setCurrentIndex(max(0, NORMAL_MODES.index(morph_mesh_spec(obj).normals)))
            self.normals.blockSignals(False)
            self.states_label.setText("")
            self.states_label.setVisible(False)
        else:
            self.normals.setVisible(False)
            self.states_label.setVisible(True)
            self.states_label.setText("States: " + " → ".join(f"{i} {n}" for i, n in enumerate(key[2])))

    def _channel(self, oid: str, row: WeightRow) -> tuple[float, str]:
        """The value at the playhead and "keyed" / "animated" / "" as the properties panel tints."""
        rest = self.document.objects[oid].value(row.prop)[row.component]
        target = format_target(oid, row.prop, self._component(oid, row))
        state = field_state(self.editor_context, target)
        return (shown_value(self.editor_context, target) if state else rest), state

    def _component(self, oid: str, row: WeightRow) -> int | str | None:
        # Weights are addressed by name ("face/morph_weight[smile]"); the state has one component.
        return row.name if row.prop == "morph_weight" else None

    # ------------------------------------------------------------------ editing
    def on_row_moved(self, row: WeightRow, position: int) -> None:
        oid = self.active_object()
        if oid is None:
            return
        merge_id = row.merge_id if row.slider.isSliderDown() else next(_merge_ids)
        value = row.value_at(position)
        edit_property(self.editor_context, oid, row.prop, {self._component(oid, row): value}, merge_id=merge_id)

    def key_row(self, row: WeightRow) -> None:
        """Key the row's weight (or state) at the playhead with the value it shows (one undo step)."""
        oid = self.active_object()
        if oid is None:
            return
        value, _ = self._channel(oid, row)
        target = format_target(oid, row.prop, self._component(oid, row))
        found = self.document.curve_for(target)
        if found is None:
            curve_id, curve = self.document.new_id("curves", target), edits.empty_curve(target)
        else:
            curve_id, curve = found
        keyed = edits.insert_value(curve, self.document.time_s, value)
        push_patch(self.undo_stack, self.document, {("curves", curve_id): keyed}, f"Insert Key · {channel_name(self.document, target)}")

    def _on_normals_chosen(self, _index: int) -> None:
        oid = self.active_object()
        mode = self.normals.currentData()
        if oid is None or mode is None:
            return
        obj = self.document.objects[oid]
        data = dict(obj.data)
        morph = dict(data["morph"])
        if morph.get("normals", "blend") == mode:
            return
        morph["normals"] = mode
        data["morph"] = morph
        push_patch(self.undo_stack, self.document, {("objects", oid): replace(obj, data=data)},
                   f"Normals of {obj.name}: {mode}")


__all__ = ["MorphPanel", "STEPS", "WeightRow"]
