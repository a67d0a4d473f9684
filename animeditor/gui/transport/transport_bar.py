"""The transport bar, as Blender's Timeline header: one compact row under the dope sheet.

Left to right: the auto-key (record) toggle, jump to start, previous key, play reverse, play, next
key, jump to end, stop; the current-frame field; the start and end fields; the frame rate; the loop
toggle. Play and play reverse show a pause glyph while playing their way and pause when clicked
again; stop pauses and puts the playhead back where playback started (Blender's Esc). Previous/next
key jump to the keys of the selected objects, or of every object when none is selected.

The frame fields are Blender's number fields (``gui.fields``): drag one sideways to scrub, click to
type a frame or an expression ("48+12", "2s"). The current-frame field moves the playhead; the start
and end fields change the document's frame range, one undo step per edit or drag ("Frame range 0–96"); the fps field takes a
typed rate ("29.97", "30 fps") or one from its list, one undo step. A value that cannot be used turns
the field red with the reason in its tooltip and changes nothing.

The record toggle is ``EditorContext.auto_key`` (off by default, as in Blender); checked, it turns red.
"""

from __future__ import annotations

from PySide6.QtCore import QSize, Qt, Signal
from PySide6.QtGui import QColor, QPalette
from PySide6.QtWidgets import QComboBox, QHBoxLayout, QLabel, QToolButton, QWidget

from animeditor.core.document import Document
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.fields import NumberField
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.keys import theme
from animeditor.gui.transport import glyphs
from animeditor.gui.transport.bindings import TABLE  # noqa: F401 - registers the bar's table
from animeditor.gui.transport.range_edits import MAX_FRAME, format_fps, parse_fps, set_fps, set_frame_range

FPS_CHOICES: tuple[float, ...] = (12.0, 15.0, 23.976, 24.0, 25.0, 29.97, 30.0, 48.0, 50.0, 60.0, 120.0)

# Styles set on the buttons and the fps box themselves, not on the bar: a style sheet on the bar would
# reach the frame fields too, whose colours (Blender's red for a refused entry) are their palette's.
_BUTTON_STYLE = f"""
QToolButton {{ color: {theme.TEXT.name()}; background: #3a3a3a; border: 1px solid #1c1c1c; border-radius: 3px;
               padding: 1px 3px; }}
QToolButton:hover {{ background: #474747; }}
QToolButton:checked {{ background: #4f6d9a; }}
QToolButton#autoKeyButton:checked {{ background: #b52f2f; border: 1px solid #ff7a7a; }}
QToolButton#autoKeyButton:checked:hover {{ background: #c83a3a; }}
"""
_COMBO_STYLE = f"""
QComboBox {{ color: {theme.TEXT.name()}; background: #3a3a3a; border: 1px solid #1c1c1c; border-radius: 3px;
             padding: 0px 4px; selection-background-color: #4f6d9a; }}
QComboBox[invalid="true"] {{ background: #7a2626; border: 1px solid #ff6a6a; }}
QComboBox QAbstractItemView {{ color: {theme.TEXT.name()}; background: #2e2e2e; }}
"""
FIELD_BASE = QColor("#3a3a3a")


class TransportBar(ContextView, QWidget):
    """``TransportBar(editor_context, playback)``: the buttons drive ``playback`` (a
    :class:`gui.transport.playback.Playback`), the fields edit ``editor_context.document``."""

    keymap_editor = "timeline"   # gui.transport.bindings: the keys over the bar
    status_message = Signal(str)   # a sentence for the status bar (a refused value, a jump with no key)

    def __init__(self, editor_context: EditorContext, playback, parent: QWidget | None = None) -> None:
        self.editor_context = editor_context
        QWidget.__init__(self, parent)
        self.playback = playback
        self.setObjectName("transportBar")
        palette = self.palette()   # the header's colours; the frame fields built below take theirs from here
        palette.setColor(QPalette.ColorRole.Window, theme.RULER)
        palette.setColor(QPalette.ColorRole.WindowText, theme.TEXT_DIM)
        palette.setColor(QPalette.ColorRole.Base, FIELD_BASE)
        palette.setColor(QPalette.ColorRole.Text, theme.TEXT)
        self.setPalette(palette)
        self.setAutoFillBackground(True)
        row = QHBoxLayout(self)
        row.setContentsMargins(6, 2, 6, 2)
        row.setSpacing(2)

        self.auto_key_button = self._button("record", "Auto Keying: edits key the property they change "
                                            "at the current frame (off: they only preview until the frame "
                                            "changes)", checkable=True)
        self.auto_key_button.setObjectName("autoKeyButton")
        self.auto_key_button.toggled.connect(self._on_auto_key_toggled)
        row.addWidget(self.auto_key_button)
        row.addSpacing(8)
        self.jump_start_button = self._button("jump_start", "Jump to the first frame of the range (Shift+Left)")
        self.prev_key_button = self._button("prev_key", "Jump to the previous key of the selected objects, "
                                            "or of every object when none is selected (Down)")
        self.play_reverse_button = self._button("play_reverse", "Play backwards (Shift+Ctrl+Space)")
        self.play_button = self._button("play", "Play (Space)")
        self.next_key_button = self._button("next_key", "Jump to the next key of the selected objects, "
                                            "or of every object when none is selected (Up)")
        self.jump_end_button = self._button("jump_end", "Jump to the last frame of the range (Shift+Right)")
        self.stop_button = self._button("stop", "Stop: pause and go back to the frame playback started from")
        for button in (self.jump_start_button, self.prev_key_button, self.play_reverse_button, self.play_button,
                       self.next_key_button, self.jump_end_button, self.stop_button):
            row.addWidget(button)
        self.jump_start_button.clicked.connect(self.playback.jump_to_start)
        self.jump_end_button.clicked.connect(self.playback.jump_to_end)
        self.prev_key_button.clicked.connect(lambda: self.jump_to_key(-1))
        self.next_key_button.clicked.connect(lambda: self.jump_to_key(1))
        self.play_button.clicked.connect(self._on_play_clicked)
        self.play_reverse_button.clicked.connect(self._on_play_reverse_clicked)
        self.stop_button.clicked.connect(self.playback.stop)

        row.addSpacing(10)
        self.frame_field = self._spin("The current frame: type a frame and press Enter to go there")
        row.addWidget(self.frame_field)
        row.addSpacing(10)
        row.addWidget(QLabel("Start", self))
        self.start_field = self._spin("First frame of the range (one undo step)")
        row.addWidget(self.start_field)
        row.addWidget(QLabel("End", self))
        self.end_field = self._spin("Last frame of the range (one undo step)")
        row.addWidget(self.end_field)
        row.addSpacing(10)
        self.fps_field = QComboBox(self)
        self.fps_field.setEditable(True)
        self.fps_field.setStyleSheet(_COMBO_STYLE)
        self.fps_field.setInsertPolicy(QComboBox.InsertPolicy.NoInsert)
        for fps in FPS_CHOICES:
            self.fps_field.addItem(format_fps(fps), fps)
        self.fps_field.setMinimumContentsLength(8)
        self.fps_field.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.fps_field.setToolTip("Frames per second (one undo step; key times stay in seconds)")
        self.fps_field.activated.connect(self._on_fps_chosen)
        self.fps_field.lineEdit().editingFinished.connect(self._on_fps_typed)
        row.addWidget(self.fps_field)
        row.addSpacing(4)
        self.loop_button = self._button("loop", "Loop playback over the range (off: stop at its end)",
                                        checkable=True)
        self.loop_button.toggled.connect(self._on_loop_toggled)
        row.addWidget(self.loop_button)
        row.addStretch(1)

        self.frame_field.valueChanged.connect(self._on_frame_typed)
        self.start_field.valueChanged.connect(lambda v: self._on_range_typed(self.start_field, start=round(v)))
        self.end_field.valueChanged.connect(lambda v: self._on_range_typed(self.end_field, end=round(v)))
        self.playback.playing_changed.connect(self._on_playing_changed)
        self.playback.loop_changed.connect(self._on_loop_changed)
        self._links = DocumentLinks(self)
        self.set_document(editor_context.document)
        self._on_loop_changed(self.playback.loop)
        self._on_playing_changed(self.playback.playing)
        self.sync_auto_key()

    # ------------------------------------------------------------------ building
    def _button(self, glyph: str, tip: str, checkable: bool = False) -> QToolButton:
        button = QToolButton(self)
        button.setIcon(glyphs.icon(glyph))
        button.setIconSize(QSize(16, 16))
        button.setToolTip(tip)
        button.setCheckable(checkable)
        button.setAutoRaise(False)
        button.setFocusPolicy(Qt.FocusPolicy.NoFocus)  # the keys stay with the editors
        button.setStyleSheet(_BUTTON_STYLE)
        return button

    def _spin(self, tip: str) -> NumberField:
        """A frame field as Blender's (``gui.fields.NumberField``): drag to scrub, click to type a
        frame or an expression ("48+12", "2s")."""
        field = NumberField(0, 1.0, limit=MAX_FRAME, unit="frames", parent=self)
        field.setAlignment(Qt.AlignmentFlag.AlignCenter)
        field.setMinimumWidth(56)
        field.setMaximumWidth(80)
        field.setToolTip(tip)
        return field

    # ------------------------------------------------------------------ the document
    def set_document(self, document: Document) -> None:
        """Show ``document`` (the window calls this after New/Open)."""
        self._links.link(document, [("time_changed", self._on_time_changed),
                                    ("settings_changed", self._on_settings_changed)])
        self._on_settings_changed()
        self._on_time_changed(document.time_s)

    def _on_time_changed(self, _time_s: float) -> None:
        _set_quietly(self.frame_field, round(self.document.frame))

    def _on_settings_changed(self) -> None:
        doc = self.document
        _set_quietly(self.start_field, doc.frame_start)
        _set_quietly(self.end_field, doc.frame_end)
        self._show_fps(doc.fps)
        self._on_time_changed(doc.time_s)

    def _show_fps(self, fps: float) -> None:
        self.fps_field.blockSignals(True)
        index = self.fps_field.findData(fps)
        if index >= 0:
            self.fps_field.setCurrentIndex(index)
        else:
            self.fps_field.setCurrentIndex(-1)
        self.fps_field.setEditText(format_fps(fps))
        self.fps_field.blockSignals(False)
        _mark_invalid(self.fps_field, None, "Frames per second (one undo step; key times stay in seconds)")

    # ------------------------------------------------------------------ fields
    def _on_frame_typed(self, frame: float) -> None:
        self.playback.pause()
        self.document.set_frame(round(frame))

    def _on_range_typed(self, field: NumberField, *, start: int | None = None, end: int | None = None) -> None:
        try:
            set_frame_range(self.undo_stack, self.document, start=start, end=end, merge_id=field.merge_id)
        except ValueError as exc:
            self.status_message.emit(f"Frame range not changed: {exc}")
        self._on_settings_changed()  # shows a pushed-along other end, or the old value if nothing changed

    def _on_fps_chosen(self, index: int) -> None:
        fps = self.fps_field.itemData(index)
        if fps is not None:
            self._apply_fps(float(fps))

    def _on_fps_typed(self) -> None:
        text = self.fps_field.currentText()
        if text == format_fps(self.document.fps):
            return
        try:
            fps = parse_fps(text)
        except ValueError as exc:
            _mark_invalid(self.fps_field, str(exc))
            self.status_message.emit(f"Frame rate not changed: {exc}")
            return
        self._apply_fps(fps)

    def _apply_fps(self, fps: float) -> None:
        try:
            set_fps(self.undo_stack, self.document, fps)
        except ValueError as exc:
            _mark_invalid(self.fps_field, str(exc))
            self.status_message.emit(f"Frame rate not changed: {exc}")
            return
        self._show_fps(self.document.fps)

    # ------------------------------------------------------------------ buttons
    def _on_play_clicked(self) -> None:
        pb = self.playback
        if pb.playing and not pb.reverse:
            pb.pause()
        else:
            pb.play()

    def _on_play_reverse_clicked(self) -> None:
        pb = self.playback
        if pb.playing and pb.reverse:
            pb.pause()
        else:
            pb.play_reverse()

    def jump_to_key(self, direction: int) -> None:
        """Previous (``direction < 0``) or next key of the selected objects (all without a selection)."""
        self.playback.pause()
        before = self.document.time_s
        key_actions.jump_to_key(self.document, direction, selection=self.selection)
        if self.document.time_s == before:
            which = "selected objects" if self.selection.objects else "document"
            self.status_message.emit(f"No {'earlier' if direction < 0 else 'later'} key in the {which}")

    def _on_playing_changed(self, playing: bool) -> None:
        reverse = bool(getattr(self.playback, "reverse", False))
        forwards, backwards = playing and not reverse, playing and reverse
        self.play_button.setIcon(glyphs.icon("pause" if forwards else "play"))
        self.play_button.setToolTip("Pause (Space)" if forwards else "Play (Space)")
        self.play_reverse_button.setIcon(glyphs.icon("pause" if backwards else "play_reverse"))
        self.play_reverse_button.setToolTip("Pause (Shift+Ctrl+Space)" if backwards
                                            else "Play backwards (Shift+Ctrl+Space)")

    def _on_loop_toggled(self, on: bool) -> None:
        self.playback.loop = on

    def _on_loop_changed(self, on: bool) -> None:
        if self.loop_button.isChecked() != on:
            self.loop_button.setChecked(on)

    def run_command(self, command: str) -> bool:
        """Run a command of the bar's binding table (``gui.transport.bindings``)."""
        if command == "stop":
            if not self.playback.playing:
                return False
            self.playback.stop()
        elif command == "toggle_auto_key":
            self.auto_key_button.toggle()
        elif command == "toggle_loop":
            self.loop_button.toggle()
        else:
            return False
        return True

    # ------------------------------------------------------------------ auto-key
    def _on_auto_key_toggled(self, on: bool) -> None:
        self.editor_context.auto_key = bool(on)
        self.auto_key_button.setToolTip(
            ("Auto Keying is ON: an edit keys the property it changes at the current frame"
             if on else "Auto Keying: edits key the property they change at the current frame "
             "(off: they only preview until the frame changes)"))

    def sync_auto_key(self) -> None:
        """Show ``editor_context.auto_key`` (after something else changed it)."""
        if self.auto_key_button.isChecked() != bool(self.editor_context.auto_key):
            self.auto_key_button.setChecked(bool(self.editor_context.auto_key))

    def set_auto_key(self, on: bool) -> None:
        """Turn auto-key on or off (the button follows)."""
        self.auto_key_button.setChecked(bool(on))

    def showEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().showEvent(event)
        self.sync_auto_key()


def _set_quietly(spin: NumberField, value: int) -> None:
    if spin.value() != value:
        spin.blockSignals(True)
        spin.setValue(float(value))
        spin.blockSignals(False)


def _mark_invalid(field: QWidget, reason: str | None, tip: str | None = None) -> None:
    """Red with ``reason`` in the tooltip, or (``reason`` None) back to normal."""
    invalid = reason is not None
    if bool(field.property("invalid")) == invalid and not invalid:
        return
    field.setProperty("invalid", invalid)
    field.setToolTip(reason if invalid else (tip or field.property("tip") or ""))
    field.style().unpolish(field)
    field.style().polish(field)
