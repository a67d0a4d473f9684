"""The clip track editor dock: the strip canvas, its tool bar and the chosen strip's fields.

The tool bar adds a strip of an action at the playhead (on the selected object), pushes the
object's active action down into a strip, cross-fades to another action ("Cross-fade to…"), deletes
the chosen strip and edits its action. **Edit Action** is Blender's tweak mode done the simplest
honest way: it makes the strip's action the object's active action (one undo step), so the dope
sheet and the curve editor show and edit that action's channels; the active action plays on top of
the strips until it is pushed down or unlinked (Actions list). The fields edit the chosen strip:
start (frame), scale, repeat, blend in / out (seconds), mode (replace / add) and its influence,
the object's keyable ``strip_influence[<strip name>]``: typing sets it (keys the playhead when it
is animated, as the properties panel does), ``I`` with the mouse over the field keys it. Each edit is
one undo step.
"""

from __future__ import annotations

import itertools

from PySide6.QtCore import QEvent, QObject, QSize, Qt
from PySide6.QtGui import QAction
from PySide6.QtWidgets import (QAbstractSpinBox, QApplication, QComboBox, QDoubleSpinBox, QFormLayout, QHBoxLayout,
                               QLabel, QMenu, QPushButton, QScrollArea, QSplitter, QToolBar, QToolButton, QVBoxLayout,
                               QWidget)

from animeditor.core.actions.action import active_action_of
from animeditor.core.actions.strips import STRIP_MODES
from animeditor.core.document import Document
from animeditor.gui.clips import commands
from animeditor.gui.clips.strip_canvas import MIN_REPEAT, StripCanvas
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.keys import theme

_merge_ids = itertools.count(60_000)
_TINT = {"keyed": "#6e5f22", "animated": "#2f5a33", "": ""}
TWEAK_NOTE = ("Edit Action makes the strip's action the object's active action (Blender's tweak mode): the Dope "
              "Sheet and Curve Editor then edit it, and it plays on top of the strips. Push Down or Unlink it "
              "(Actions) when done.")


class _Field(QDoubleSpinBox):
    """A number field whose edits share one merge id until editing finishes; it commits on Enter,
    on focus out and on each arrow step (no keyboard tracking)."""

    def __init__(self, decimals: int, step: float, low: float, high: float, suffix: str = "") -> None:
        super().__init__()
        self.setRange(low, high)
        self.setDecimals(decimals)
        self.setSingleStep(step)
        self.setSuffix(suffix)
        self.setKeyboardTracking(False)
        self.setAlignment(Qt.AlignmentFlag.AlignRight)
        self.setButtonSymbols(QAbstractSpinBox.ButtonSymbols.UpDownArrows)
        self.merge_id = next(_merge_ids)
        self.editingFinished.connect(self._on_editing_finished)

    def _on_editing_finished(self) -> None:
        self.merge_id = next(_merge_ids)

    def show_value(self, value: float) -> None:
        self.blockSignals(True)
        self.setValue(value)
        self.blockSignals(False)


class _InfluenceKey(QObject):
    """``I`` with the mouse over the influence field keys it (taken before the window's Insert Key)."""

    def __init__(self, editor: "ClipEditor") -> None:
        super().__init__(editor)
        self.editor = editor
        self.hovered = False

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802 - Qt override
        kind = event.type()
        field = self.editor.influence
        if kind in (QEvent.Type.Enter, QEvent.Type.MouseMove, QEvent.Type.HoverMove):
            if watched is field or watched is field.lineEdit():
                self.hovered = True
            elif isinstance(watched, QWidget) and watched.isWindowType() is False and kind == QEvent.Type.Enter:
                self.hovered = False
        elif kind == QEvent.Type.Leave and (watched is field or watched is field.lineEdit()):
            self.hovered = field.underMouse()
        elif kind in (QEvent.Type.ShortcutOverride, QEvent.Type.KeyPress):
            key = commands.binding(self.editor.editor_context, "key_influence")
            if (event.text().upper() == key and event.modifiers() == Qt.KeyboardModifier.NoModifier
                    and field.isVisible() and field.isEnabled() and self.hovered):
                event.accept()
                if event.type() == QEvent.Type.KeyPress and not event.isAutoRepeat():
                    self.editor.key_influence()
                return True
        return False


class ClipEditor(ContextView, QWidget):
    """The clip layers of the shown objects; the chosen strip's fields beside them."""

    def __init__(self, context: EditorContext, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("clip_editor")
        self.editor_context = context
        commands.register_bindings(context)
        self._syncing = False
        self.canvas = StripCanvas(context, self)
        self.canvas.strip_selected.connect(self._on_strip_selected)
        self.canvas.edit_action_requested.connect(self.edit_action)

        header = QWidget(self)
        header.setObjectName("editorHeader")
        header.setAttribute(Qt.WidgetAttribute.WA_StyledBackground, True)
        header.setStyleSheet(theme.HEADER_STYLE)
        self.tool_bar = QToolBar(header)
        self.tool_bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        add_button = QToolButton(header, text="Add Strip")
        add_button.setToolTip("Add a strip of an action on top of the selected object's layers, at the playhead")
        add_button.setPopupMode(QToolButton.ToolButtonPopupMode.InstantPopup)
        self.add_menu = QMenu(add_button)
        self.add_menu.aboutToShow.connect(self._fill_add_menu)
        add_button.setMenu(self.add_menu)
        self.tool_bar.addWidget(add_button)
        self.push_down_action = self._tool("Push Down", "The selected object's active action becomes a strip on top",
                                           self.push_down)
        self.cross_fade_action = self._tool("Cross-fade to…", "Fade from the object's top strip (or its action) to "
                                                              "another action at the playhead", self.cross_fade)
        self.edit_action_action = self._tool("Edit Action", TWEAK_NOTE, self.edit_action)
        self.delete_strip_action = self._tool("Delete Strip", "Delete the chosen strip (Delete)", self.delete_strip)
        self._tool("Frame All", "Fit every strip in view (Home)", self.canvas.fit)
        bar = QHBoxLayout(header)
        bar.setContentsMargins(4, 0, 4, 0)
        bar.addWidget(self.tool_bar)
        bar.addStretch(1)

        scroll = QScrollArea(self)
        scroll.setWidget(self.canvas)
        scroll.setWidgetResizable(True)
        scroll.setFrameShape(QScrollArea.Shape.NoFrame)

        self.fields = QWidget(self)
        form = QFormLayout(self.fields)
        form.setContentsMargins(6, 6, 6, 6)
        self.strip_label = QLabel("No strip chosen")
        self.strip_label.setWordWrap(True)
        form.addRow(self.strip_label)
        self.start = _Field(2, 1.0, -1e6, 1e6, " fr")
        self.scale = _Field(3, 0.1, 0.001, 1000.0)
        self.repeat = _Field(3, 0.5, MIN_REPEAT, 1e4)
        self.blend_in = _Field(3, 0.1, 0.0, 1e5, " s")
        self.blend_out = _Field(3, 0.1, 0.0, 1e5, " s")
        self.influence = _Field(3, 0.05, 0.0, 1.0)
        self.influence.setObjectName("strip_influence_field")
        self.influence.setToolTip("strip_influence[<strip>]: keyable; typing keys the playhead when it is "
                                  "animated; I with the mouse over it inserts a key")
        self.mode = QComboBox()
        for m in STRIP_MODES:
            self.mode.addItem(m.capitalize(), m)
        self.mode.setToolTip("Replace: blended with what is below by its weight. Add: the action's difference "
                             "from its first frame added on top")
        for label, field in (("Start", self.start), ("Scale", self.scale), ("Repeat", self.repeat),
                             ("Blend in", self.blend_in), ("Blend out", self.blend_out), ("Mode", self.mode),
                             ("Influence", self.influence)):
            form.addRow(label, field)
        self.edit_button = QPushButton("Edit Action")
        self.edit_button.setToolTip(TWEAK_NOTE)
        self.edit_button.clicked.connect(self.edit_action)
        form.addRow(self.edit_button)
        note = QLabel(TWEAK_NOTE)
        note.setWordWrap(True)
        note.setStyleSheet("color: #9a9a9a;")
        form.addRow(note)
        self.start.valueChanged.connect(lambda v: self._set("start_s", v / self.document.fps, self.start))
        self.scale.valueChanged.connect(lambda v: self._set("scale", v, self.scale))
        self.repeat.valueChanged.connect(lambda v: self._set("repeat", v, self.repeat))
        self.blend_in.valueChanged.connect(lambda v: self._set("blend_in_s", v, self.blend_in))
        self.blend_out.valueChanged.connect(lambda v: self._set("blend_out_s", v, self.blend_out))
        self.mode.currentIndexChanged.connect(lambda _i: self._set("mode", self.mode.currentData(), None))
        self.influence.valueChanged.connect(self._on_influence_typed)
        self.fields_scroll = QScrollArea(self)
        self.fields_scroll.setWidget(self.fields)
        self.fields_scroll.setWidgetResizable(True)
        self.fields_scroll.setMinimumWidth(230)

        self.splitter = QSplitter(Qt.Orientation.Horizontal, self)
        self.splitter.addWidget(scroll)
        self.splitter.addWidget(self.fields_scroll)
        self.splitter.setStretchFactor(0, 1)
        self.splitter.setSizes([800, 250])
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(header)
        layout.addWidget(self.splitter, 1)
        self._key_filter = _InfluenceKey(self)
        QApplication.instance().installEventFilter(self._key_filter)
        self.selection.objects_changed.connect(self._on_layout_changed)
        self._links = DocumentLinks(self)
        self._link(context.document)
        self._framed = False
        self._on_layout_changed()

    def sizeHint(self) -> QSize:  # noqa: N802 - Qt override
        # the fields scroll: the dock need not be as tall as all of them (the bottom docks share a height)
        return QSize(900, 240)

    def _tool(self, text: str, tip: str, slot) -> QAction:
        action = self.tool_bar.addAction(text, slot)
        action.setToolTip(tip)
        return action

    def _link(self, document: Document) -> None:
        self._links.link(document, [("objects_changed", self._on_layout_changed),
                                    ("actions_changed", self._on_layout_changed),
                                    ("curve_changed", self._on_curve_changed),
                                    ("curves_changed", self._on_curve_changed),
                                    ("time_changed", self._on_time_changed),
                                    ("settings_changed", self._on_layout_changed)])

    def set_document(self, document: Document) -> None:
        self.editor_context.set_document(document)
        self.canvas.cancel_drag()
        self.canvas.selected = None
        self._link(document)
        self._framed = False
        self._on_layout_changed()

    def showEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().showEvent(event)
        if not self._framed:
            self._framed = True
            self.canvas.fit()

    # ------------------------------------------------------------------ showing
    def _on_layout_changed(self, *_args) -> None:
        self.canvas.cancel_drag()
        self.canvas.rebuild()
        self._show_fields()

    def _on_curve_changed(self, *_args) -> None:
        self._show_fields()

    def _on_time_changed(self, _t: float) -> None:
        self.canvas.update()
        self._show_fields()

    def _on_strip_selected(self) -> None:
        self._show_fields()

    def target_object(self) -> str | None:
        """The object strips are added to: the chosen strip's, else the selected object."""
        if self.canvas.selected is not None:
            return self.canvas.selected[0]
        oid = self.selection.active_object
        return oid if oid in self.document.objects else None

    def chosen(self):
        """(object id, Strip) of the chosen strip, or None."""
        if self.canvas.selected is None:
            return None
        strip = self.canvas.strip(*self.canvas.selected)
        return None if strip is None else (self.canvas.selected[0], strip)

    def _show_fields(self) -> None:
        chosen = self.chosen()
        editable = [self.start, self.scale, self.repeat, self.blend_in, self.blend_out, self.mode, self.influence,
                    self.edit_button]
        for w in editable:
            w.setEnabled(chosen is not None)
        self.edit_action_action.setEnabled(chosen is not None)
        self.delete_strip_action.setEnabled(chosen is not None)
        oid = self.target_object()
        self.push_down_action.setEnabled(oid is not None)
        self.cross_fade_action.setEnabled(oid is not None and bool(self.document.actions))
        if chosen is None:
            self.strip_label.setText("No strip chosen: click a strip's bar.")
            return
        oid, strip = chosen
        doc = self.document
        action = doc.actions.get(strip.action)
        tweak = active_action_of(doc.objects[oid]) == strip.action
        self.strip_label.setText(f"<b>{strip.name}</b> on {doc.objects[oid].name}: plays "
                                 f"{action.name if action else strip.action}"
                                 + (" (its action is active: being edited)" if tweak else ""))
        self._syncing = True
        try:
            self.start.show_value(strip.start_s * doc.fps)
            self.scale.show_value(strip.scale)
            self.repeat.show_value(strip.repeat)
            self.blend_in.show_value(strip.blend_in_s)
            self.blend_out.show_value(strip.blend_out_s)
            self.mode.blockSignals(True)
            self.mode.setCurrentIndex(max(0, STRIP_MODES.index(strip.mode)))
            self.mode.blockSignals(False)
            value, anim = commands.strip_influence(self.editor_context, oid, strip.name)
            self.influence.show_value(value)
            self.influence.setStyleSheet(f"background-color: {_TINT[anim]};" if anim else "")
        finally:
            self._syncing = False

    # ------------------------------------------------------------------ editing
    def _set(self, field: str, value, widget: _Field | None) -> None:
        chosen = self.chosen()
        if self._syncing or chosen is None:
            return
        oid, strip = chosen
        if getattr(strip, field) == value:
            return
        merge = widget.merge_id if widget is not None else -1
        try:
            commands.update_strip(self.editor_context, oid, strip.name, f"Strip {strip.name}: {field}", merge,
                                  **{field: value})
        except ValueError as error:   # a value the strip refuses (shown again as it was)
            self.strip_label.setText(str(error))
            self._show_fields()

    def _on_influence_typed(self, value: float) -> None:
        chosen = self.chosen()
        if self._syncing or chosen is None:
            return
        commands.set_strip_influence(self.editor_context, chosen[0], chosen[1].name, value, self.influence.merge_id)

    def key_influence(self) -> str | None:
        chosen = self.chosen()
        if chosen is None:
            return None
        return commands.key_strip_influence(self.editor_context, chosen[0], chosen[1].name)

    def _fill_add_menu(self) -> None:
        self.add_menu.clear()
        oid = self.target_object()
        if oid is None or not self.document.actions:
            self.add_menu.addAction("(select an object; make an action first)").setEnabled(False)
            return
        for aid, action in self.document.actions.items():
            self.add_menu.addAction(action.name, lambda a=aid: self.add_strip(a))

    def add_strip(self, action_id: str) -> str | None:
        oid = self.target_object()
        if oid is None:
            return None
        name = commands.add_strip(self.editor_context, oid, action_id, self.document.time_s)
        self.canvas.select(oid, name)
        return name

    def push_down(self) -> str | None:
        oid = self.target_object()
        if oid is None:
            return None
        try:
            name = commands.push_down(self.editor_context, oid)
        except ValueError as error:
            self.strip_label.setText(str(error))
            return None
        self.canvas.select(oid, name)
        return name

    def cross_fade(self) -> str | None:
        from animeditor.gui.clips.cross_fade import ask_cross_fade

        oid = self.target_object()
        if oid is None:
            return None
        name = ask_cross_fade(self.editor_context, oid, self)
        if name is not None:
            self.canvas.select(oid, name)
        return name

    def edit_action(self) -> bool:
        """Tweak: the chosen strip's action becomes its object's active action (one undo step)."""
        chosen = self.chosen()
        if chosen is None:
            return False
        oid, strip = chosen
        done = commands.make_active(self.editor_context, oid, strip.action)
        self.canvas.select(oid, strip.name)
        self._show_fields()
        return done

    def delete_strip(self) -> bool:
        chosen = self.chosen()
        if chosen is None:
            return False
        commands.delete_strip(self.editor_context, chosen[0], chosen[1].name)
        return True


__all__ = ["ClipEditor", "TWEAK_NOTE"]
