"""NumberField: a number field as Blender's.

- **Drag** horizontally to scrub (Shift: ten times finer; Ctrl: snap to the step); a drag is one
  editing session (one undo step: every change carries the same ``merge_id``); Escape during a drag
  puts the value back.
- A **click** without a drag, a **double click**, **Enter**, or typing a digit (or ``-``, ``.``,
  ``(``) starts typing. The text is an expression (``core.expressions``: ``1+1``, ``2*pi``,
  ``90deg``, ``sqrt(2)``, ``--1``); units are those of the field (degrees in angle fields, metres,
  frames). Enter or a click elsewhere ends the edit and applies it, Escape restores the old value.
  An invalid text changes nothing (the old value comes back, as in Blender): the field turns red
  and its tooltip says why, until the next edit.
- **Ctrl+wheel** steps the value (Shift: finer); the plain wheel is left to the panel (it scrolls).
- **Right click**: Insert / Delete / Clear Keyframes, Copy / Paste Value, Copy Data Path, Reset.
  Keys over the field (``I``, ``Alt+I``, ...) are its ``"properties"`` table (``gui.fields.bindings``):
  ``keymap_editor`` and :meth:`NumberField.run_command` are what the window's key router calls.
- **Colours** (Blender's): keyed on this frame yellow, animated green, changed but not keyed orange,
  locked or driven grey; invalid red. ``anim`` (a Qt property too) names the state.

The field shows and emits values in its display unit (degrees for angles); ``set_target`` tells it
which property it edits (the path the keyframe actions and the tooltip use) and the scale from the
stored value to the shown one. Compatible with the ``QDoubleSpinBox`` calls the panels make
(``value``, ``setValue``, ``valueChanged``, ``setRange``, ``setDecimals``, ``setSuffix``...).
"""

from __future__ import annotations

import html
import itertools
import math
from typing import Mapping

from PySide6.QtCore import QEvent, QPoint, Qt, Signal
from PySide6.QtGui import QAction, QColor, QContextMenuEvent, QGuiApplication, QKeyEvent, QMouseEvent, QPalette, \
    QWheelEvent
from PySide6.QtWidgets import QApplication, QLineEdit, QMenu, QToolTip, QWidget

from animeditor.core.expressions import (ANGLE_UNITS, LENGTH_UNITS, ExpressionError, evaluate_expression, frame_units,
                                         seconds_units)
from animeditor.gui.context import EditorContext
from animeditor.gui.fields.bindings import PROPERTIES

_merge_ids = itertools.count(60_000)   # one id per editing session (a typed edit, a drag, a wheel step)

COLORS: Mapping[str, str] = {
    "keyed": "#7a6a1c",      # Blender's yellow: a key on this frame
    "animated": "#2f5a33",   # green: driven by keys
    "changed": "#8a5216",    # orange: changed, not keyed (auto-key off)
    "driven": "#4b3a66",     # purple
    "locked": "#3a3a3a",     # grey: locked channel
    "invalid": "#8a2525",    # red: the typed text is not a number
}
SCRUB_STEPS_PER_PX = 0.2     # a drag of 5 px moves the value by one step
FINE = 0.1                   # Shift
_TYPING_STARTS = set("0123456789.-+(")
_TEXT_KEYS_WITH_CTRL = {Qt.Key.Key_A, Qt.Key.Key_C, Qt.Key.Key_V, Qt.Key.Key_X, Qt.Key.Key_Z, Qt.Key.Key_Y,
                        Qt.Key.Key_Left, Qt.Key.Key_Right, Qt.Key.Key_Backspace, Qt.Key.Key_Delete,
                        Qt.Key.Key_Home, Qt.Key.Key_End}


def new_merge_id() -> int:
    return next(_merge_ids)


def units_for_suffix(suffix: str) -> str:
    """The unit kind a suffix means: ``"angle"`` (°), ``"length"`` (m), ``"frames"`` (f),
    ``"seconds"`` (s), or ``""``."""
    s = suffix.strip()
    return {"°": "angle", "m": "length", "f": "frames", "frames": "frames", "s": "seconds"}.get(s, "")


def plain_text(value: float, decimals: int) -> str:
    """The number as typed text: enough digits to read it back, no trailing zeros."""
    if not math.isfinite(value):
        return "0"
    text = f"{value:.{max(decimals, 6)}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


class NumberField(QLineEdit):
    """A Blender-like number field (see the module docstring)."""

    valueChanged = Signal(float)   # noqa: N815 - QDoubleSpinBox's name: every change a person made
    edit_finished = Signal()       # an editing session ended (typed edit applied, drag released)

    keymap_editor = "properties"

    def __init__(self, decimals: int = 3, step: float = 0.1, suffix: str = "", limit: float = 1e7, *,
                 unit: str | None = None, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._value = 0.0
        self._min, self._max = -float(limit), float(limit)
        self._decimals = int(decimals)
        self._step = float(step)
        self._prefix = ""
        self._suffix = suffix
        self._unit = units_for_suffix(suffix) if unit is None else unit
        self._editing = False
        self._edit_start = 0.0
        self._press: tuple[QPoint, float] | None = None
        self._dragging = False
        self._invalid = ""
        self._anim = ""
        self._ctx: EditorContext | None = None
        self._target: str | None = None
        self._scale = 1.0
        self._label = ""
        self._menu: QMenu | None = None
        self.merge_id = new_merge_id()
        self.setReadOnly(True)
        self.setAlignment(Qt.AlignmentFlag.AlignRight)
        self.setMinimumWidth(48)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setCursor(Qt.CursorShape.SizeHorCursor)
        self.setContextMenuPolicy(Qt.ContextMenuPolicy.DefaultContextMenu)
        self._base_palette = QPalette(self.palette())
        self._show_text()
        self._update_tooltip()

    # ------------------------------------------------------------------ QDoubleSpinBox's interface
    def value(self) -> float:
        return self._value

    def setValue(self, value: float) -> None:  # noqa: N802 - QDoubleSpinBox's name
        """Set the value (clamped to the range) and emit ``valueChanged`` if it changed."""
        v = min(max(float(value), self._min), self._max)
        if not math.isfinite(v) or v == self._value:
            return
        self._value = v
        if not self._editing:
            self._show_text()
        self.valueChanged.emit(v)

    def setRange(self, low: float, high: float) -> None:  # noqa: N802
        self._min, self._max = float(low), float(high)
        self._value = min(max(self._value, self._min), self._max)
        self._show_text()

    def setMinimum(self, low: float) -> None:  # noqa: N802
        self.setRange(low, max(low, self._max))

    def setMaximum(self, high: float) -> None:  # noqa: N802
        self.setRange(min(high, self._min), high)

    def minimum(self) -> float:
        return self._min

    def maximum(self) -> float:
        return self._max

    def setDecimals(self, decimals: int) -> None:  # noqa: N802
        self._decimals = int(decimals)
        self._show_text()

    def decimals(self) -> int:
        return self._decimals

    def setSingleStep(self, step: float) -> None:  # noqa: N802
        self._step = float(step)

    def singleStep(self) -> float:  # noqa: N802
        return self._step

    def setSuffix(self, suffix: str) -> None:  # noqa: N802
        self._suffix = suffix
        self._unit = units_for_suffix(suffix)
        self._show_text()

    def suffix(self) -> str:
        return self._suffix

    def setPrefix(self, prefix: str) -> None:  # noqa: N802
        self._prefix = prefix
        self._show_text()

    def prefix(self) -> str:
        return self._prefix

    def lineEdit(self) -> "NumberField":  # noqa: N802 - where tests and helpers type (as a spin box's)
        return self

    def setKeyboardTracking(self, _on: bool) -> None:  # noqa: N802 - typed values apply on Enter only
        pass

    def setAccelerated(self, _on: bool) -> None:  # noqa: N802
        pass

    def setButtonSymbols(self, _symbols) -> None:  # noqa: N802
        pass

    # ------------------------------------------------------------------ what it edits
    def set_target(self, ctx: EditorContext | None, target: str | None, *, scale: float = 1.0,
                   label: str = "") -> None:
        """The property this field edits (``"ball/location[2]"``), the factor from its stored value
        to the shown one (degrees per radian for angles) and its label (``"Ball · Location Z"``)."""
        changed = (target, label) != (self._target, self._label)
        if target != self._target and self._invalid:
            self._invalid = ""   # another property now: the old refusal is not about it
            self._apply_colour()
        self._ctx, self._target, self._scale, self._label = ctx, target, float(scale), label
        if changed:
            self._update_tooltip()

    @property
    def target(self) -> str | None:
        return self._target

    @property
    def label(self) -> str:
        return self._label

    def show_value(self, value: float, anim: str | None = None) -> None:
        """Show ``value`` (display units) without emitting, in the colour of ``anim`` (``"keyed"``,
        ``"animated"``, ``"changed"``, ``"locked"``, ``"driven"`` or ``""``; None keeps the colour);
        a field being typed into keeps its text."""
        if not self._editing and not self._dragging:
            v = float(value)
            if math.isfinite(v) and v != self._value:
                self._value = v
                self._show_text()
        if anim is not None and anim != self._anim:
            self._anim = anim
            self.setProperty("anim", anim)
            self._apply_colour()
            self._update_tooltip()

    @property
    def anim(self) -> str:
        return self._anim

    def is_editing(self) -> bool:
        """True while text is being typed (the field then keeps every key)."""
        return self._editing

    def text_editing(self) -> bool:
        """What the window's key router asks (``gui.app.key_router``): typing keeps every key."""
        return self._editing

    def invalid_reason(self) -> str:
        """Why the last typed text was refused ('' when it was not)."""
        return self._invalid

    # ------------------------------------------------------------------ showing
    def display_text(self) -> str:
        """What the field shows when not typed into: prefix, the rounded value, the unit."""
        number = f"{self._value:.{self._decimals}f}"
        if number.startswith("-") and float(number) == 0.0:
            number = number[1:]
        return f"{self._prefix}{number}{self._suffix}"

    def _show_text(self) -> None:
        if not self._editing:
            self.setText(self.display_text())
            self.setCursorPosition(0)

    def _apply_colour(self) -> None:
        palette = QPalette(self._base_palette)
        state = "invalid" if self._invalid else self._anim
        colour = COLORS.get(state)
        if colour:
            palette.setColor(QPalette.ColorRole.Base, QColor(colour))
            palette.setColor(QPalette.ColorRole.Text, QColor("#f0f0f0" if state != "locked" else "#9a9a9a"))
        self.setPalette(palette)

    def _update_tooltip(self) -> None:
        lines = []
        if self._invalid:
            lines.append(f"<b style='color:#c02020'>Not applied: {html.escape(self._invalid, quote=False)}</b>")
        if self._label:
            lines.append(f"<b>{html.escape(self._label)}</b>")
        if self._target:
            lines.append(f"<tt>{html.escape(self._target)}</tt>")
        state = {"keyed": "Keyed on this frame", "animated": "Animated",
                 "changed": "Changed, not keyed: I keys it; it reverts when the frame changes",
                 "locked": "Locked channel: not editable", "driven": "Driven"}.get(self._anim)
        if state:
            lines.append(state)
        keys = []
        if self._target:
            for command in ("insert_keyframe", "delete_keyframe"):
                keys.append(f"{PROPERTIES.label(command)}: {PROPERTIES.shortcut_text(command)}")
        keys.append("drag to scrub (Shift fine, Ctrl snap), click to type, Ctrl+wheel steps")
        lines.append("<small>" + html.escape(" · ".join(keys)) + "</small>")
        self.setToolTip("<br>".join(lines))

    def _set_invalid(self, reason: str) -> None:
        self._invalid = reason
        self._apply_colour()
        self._update_tooltip()
        if reason and self.isVisible():
            QToolTip.showText(self.mapToGlobal(QPoint(0, self.height())), self.toolTip(), self)

    # ------------------------------------------------------------------ typing
    def units(self) -> dict[str, float]:
        """The unit suffixes typed text may use, worth so many display units each."""
        if self._unit == "angle":
            return dict(ANGLE_UNITS)
        if self._unit == "length":
            return dict(LENGTH_UNITS)
        if self._unit in ("frames", "seconds"):
            fps = self._ctx.document.fps if self._ctx is not None else 24.0
            return frame_units(fps) if self._unit == "frames" else seconds_units(fps)
        return {}

    def evaluate(self, text: str) -> float:
        """The value ``text`` means in this field (ExpressionError when it means none)."""
        return evaluate_expression(text, units=self.units())

    def start_edit(self, initial: str | None = None) -> None:
        """Begin typing: the value as plain text, all selected (or ``initial`` typed already)."""
        if self._editing or self._locked():
            return
        self._editing = True
        self._edit_start = self._value
        self._set_invalid("")
        self.setReadOnly(False)
        self.setCursor(Qt.CursorShape.IBeamCursor)
        self.setAlignment(Qt.AlignmentFlag.AlignLeft)
        if initial is None:
            self.setText(plain_text(self._value, self._decimals))
            self.selectAll()
        else:
            self.setText(initial)
            self.setCursorPosition(len(initial))
        if not self.hasFocus():
            self.setFocus(Qt.FocusReason.OtherFocusReason)

    def _leave_edit(self) -> None:
        self._editing = False
        self.setReadOnly(True)
        self.setCursor(Qt.CursorShape.SizeHorCursor)
        self.setAlignment(Qt.AlignmentFlag.AlignRight)
        self.deselect()
        self._show_text()

    def commit_edit(self) -> bool:
        """Apply the typed text (one undo step). An invalid text changes nothing: the edit ends with
        the old value, the field red and its tooltip saying why (as Blender reverts and reports).
        True when the text was applied."""
        if not self._editing:
            return True
        try:
            value = self.evaluate(self.text())
        except ExpressionError as error:
            self.cancel_edit()
            self._set_invalid(str(error))
            return False
        self._set_invalid("")
        self._leave_edit()
        self.setValue(value)
        self._show_text()
        self._end_session()
        return True

    def cancel_edit(self) -> None:
        """Stop typing and show the value as it was."""
        if self._editing:
            self._value = self._edit_start
            self._leave_edit()
            self._set_invalid("")

    def _end_session(self) -> None:
        self.merge_id = new_merge_id()
        self.edit_finished.emit()

    def _locked(self) -> bool:
        return self._anim in ("locked", "driven")

    # ------------------------------------------------------------------ events
    def event(self, event: QEvent) -> bool:
        if event.type() == QEvent.Type.ShortcutOverride and isinstance(event, QKeyEvent):
            if self._editing:
                mods = event.modifiers() & ~Qt.KeyboardModifier.KeypadModifier
                ctrl = bool(mods & (Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.MetaModifier))
                if not ctrl or Qt.Key(event.key()) in _TEXT_KEYS_WITH_CTRL:
                    event.accept()   # typing keeps its keys: no window shortcut takes them
                    return True
            else:
                command = PROPERTIES.command_for(event)
                if command is not None and self.can_run(command):
                    event.accept()
                    return True
        return super().event(event)

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 - Qt override
        key = Qt.Key(event.key())
        if self._editing:
            if key in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
                self.commit_edit()
                event.accept()
                return
            if key == Qt.Key.Key_Escape:
                self.cancel_edit()
                event.accept()
                return
            super().keyPressEvent(event)
            return
        if key == Qt.Key.Key_Escape and self._dragging:
            self._cancel_drag()
            event.accept()
            return
        command = PROPERTIES.command_for(event)
        if command is not None and self.run_command(command):
            event.accept()
            return
        text = event.text()
        mods = event.modifiers() & ~(Qt.KeyboardModifier.ShiftModifier | Qt.KeyboardModifier.KeypadModifier)
        if text and text[0] in _TYPING_STARTS and mods == Qt.KeyboardModifier.NoModifier and self.hasFocus() \
                and not self._locked():   # only a focused field: a digit over a field does not start typing
            self.start_edit(text)
            event.accept()
            return
        event.ignore()   # not ours: the panel and the window see it

    def focusOutEvent(self, event) -> None:  # noqa: N802 - Qt override
        # A menu or another window (a tooltip the window system activates, an alt-tab) leaves the
        # edit open; a click elsewhere in the window, Tab or a programmatic focus change ends it.
        if self._editing and event.reason() not in (Qt.FocusReason.PopupFocusReason,
                                                    Qt.FocusReason.ActiveWindowFocusReason):
            self.commit_edit()   # an invalid text: nothing changes, the field turns red
        super().focusOutEvent(event)

    def mousePressEvent(self, event: QMouseEvent) -> None:  # noqa: N802 - Qt override
        if self._editing:
            super().mousePressEvent(event)
            return
        if event.button() == Qt.MouseButton.LeftButton:
            self._press = (event.position().toPoint(), self._value)
            self._dragging = False
            if not self.hasFocus():
                self.setFocus(Qt.FocusReason.MouseFocusReason)
            event.accept()
            return
        event.accept()   # right button: the context menu event follows

    def mouseMoveEvent(self, event: QMouseEvent) -> None:  # noqa: N802 - Qt override
        if self._editing:
            super().mouseMoveEvent(event)
            return
        if self._press is None or self._locked():
            return
        start, value = self._press
        dx = event.position().toPoint().x() - start.x()
        if not self._dragging:
            if abs(dx) < QApplication.startDragDistance():
                return
            self._dragging = True
            self.merge_id = new_merge_id()
        mods = event.modifiers()
        steps = dx * SCRUB_STEPS_PER_PX * (FINE if mods & Qt.KeyboardModifier.ShiftModifier else 1.0)
        new = value + steps * self._step
        if mods & Qt.KeyboardModifier.ControlModifier:
            snap = self._step * (FINE if mods & Qt.KeyboardModifier.ShiftModifier else 1.0)
            new = round(new / snap) * snap
        self.setValue(new)
        event.accept()

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:  # noqa: N802 - Qt override
        if self._editing:
            super().mouseReleaseEvent(event)
            return
        if event.button() != Qt.MouseButton.LeftButton or self._press is None:
            return
        dragged = self._dragging
        self._press, self._dragging = None, False
        if dragged:
            self._end_session()
        else:
            self.start_edit()
        event.accept()

    def mouseDoubleClickEvent(self, event: QMouseEvent) -> None:  # noqa: N802 - Qt override
        if self._editing:
            super().mouseDoubleClickEvent(event)
            return
        self.start_edit()
        event.accept()

    def _cancel_drag(self) -> None:
        if self._press is not None and self._dragging:
            start_value = self._press[1]
            self._press, self._dragging = None, False
            self.setValue(start_value)
            self._end_session()

    def wheelEvent(self, event: QWheelEvent) -> None:  # noqa: N802 - Qt override
        mods = event.modifiers()
        if self._editing or not mods & Qt.KeyboardModifier.ControlModifier or self._locked():
            event.ignore()   # the plain wheel scrolls the panel
            return
        notches = event.angleDelta().y() / 120.0
        if notches:
            fine = FINE if mods & Qt.KeyboardModifier.ShiftModifier else 1.0
            self.setValue(self._value + notches * self._step * fine)
            self._end_session()
        event.accept()

    # ------------------------------------------------------------------ commands
    def can_run(self, command: str) -> bool:
        """Whether ``command`` (of the ``"properties"`` table) means something for this field now."""
        if command in ("copy_value", "edit_value"):
            return command == "copy_value" or not self._locked()
        if command == "paste_value":
            return not self._locked()
        if self._target is None or self._ctx is None:
            return False
        if command in ("delete_keyframe",):
            return self._anim == "keyed"
        if command == "clear_keyframes":
            return self._anim in ("keyed", "animated", "changed") and self._has_keys()
        if command == "reset_value":
            return not self._locked() and self._default() is not None
        return command in ("insert_keyframe", "copy_data_path")

    def _has_keys(self) -> bool:
        found = self._ctx.document.curve_for(self._target) if self._ctx is not None and self._target else None
        return found is not None and len(found[1]) > 0

    def _default(self) -> float | None:
        from animeditor.core.properties import property_spec
        from animeditor.core.target import parse_target

        try:
            t = parse_target(self._target)
            default = property_spec(t.property).default
        except (KeyError, ValueError, TypeError):
            return None
        if isinstance(t.component, int) and t.component < len(default):
            return default[t.component] * self._scale
        return None

    def run_command(self, command: str) -> bool:
        """Run a ``"properties"`` table command on this field; True when it meant something."""
        from animeditor.gui import object_commands as oc

        if not self.can_run(command):
            return False
        clipboard = QGuiApplication.clipboard()
        if command == "insert_keyframe":
            oc.key_property(self._ctx, self._target, self._value / self._scale)
        elif command == "delete_keyframe":
            oc.delete_property_key(self._ctx, self._target)
        elif command == "clear_keyframes":
            oc.clear_property_keys(self._ctx, self._target)
        elif command == "copy_value":
            clipboard.setText(plain_text(self._value, self._decimals))
        elif command == "copy_data_path":
            clipboard.setText(self._target)
        elif command == "paste_value":
            try:
                value = self.evaluate(clipboard.text())
            except ExpressionError as error:
                self._set_invalid(f"the clipboard holds no number: {error}")
                return True
            self._set_invalid("")
            self.setValue(value)
            self._end_session()
        elif command == "reset_value":
            self.setValue(self._default())
            self._end_session()
        elif command == "edit_value":
            self.start_edit()
        return True

    def context_menu(self) -> QMenu:
        """The right-click menu (Blender's for a property), built now for the field's state."""
        menu = QMenu(self)
        for command in ("insert_keyframe", "delete_keyframe", "clear_keyframes", None,
                        "copy_value", "paste_value", "copy_data_path", None, "reset_value"):
            if command is None:
                menu.addSeparator()
                continue
            action = QAction(PROPERTIES.label(command), menu)
            action.setObjectName(command)
            action.setShortcuts(PROPERTIES.sequences(command))
            action.setShortcutVisibleInContextMenu(True)
            action.setShortcutContext(Qt.ShortcutContext.WidgetShortcut)  # shown only: the field runs them
            action.setToolTip(PROPERTIES.binding(command).tip)
            action.setEnabled(self.can_run(command))
            action.triggered.connect(lambda _checked=False, c=command: self.run_command(c))
            menu.addAction(action)
        return menu

    def contextMenuEvent(self, event: QContextMenuEvent) -> None:  # noqa: N802 - Qt override
        if self._editing:
            super().contextMenuEvent(event)   # the text menu while typing
            return
        if self._menu is not None:
            self._menu.deleteLater()
        self._menu = self.context_menu()
        self._menu.popup(event.globalPos())
        event.accept()


__all__ = ["COLORS", "NumberField", "new_merge_id", "plain_text", "units_for_suffix"]
