"""Keys go to the editor under the mouse, as in Blender: the window's application event filter.

:class:`KeyRouter` is installed on the QApplication by the main window. On a key press
(``ShortcutOverride`` first, then ``KeyPress``) in the main window, unless a text field is being
edited, it finds the widget under the mouse, walks up its parents to the first *editor* (a widget
with ``keymap_editor``, its ``gui.keymap`` table's name, and ``run_command(command) -> bool``), looks
the key up in that editor's table and runs the command, consuming the event; a key the editor does
not bind falls back to the ``"window"`` table (``gui.app.bindings``: Space, Ctrl+Z, Ctrl+S...), run
through the window's ``run_window_command``. Keys over no editor, in dialogs and menus, or while
a widget grabs the keyboard keep Qt's behaviour (the focus widget and the menus' shortcuts).
A key bound nowhere, pressed over an editor that does not have focus, is sent to that editor (its
focus proxy), so a modal tool started by a key there (G, S) gets its Enter, Escape, digits and axis
keys wherever focus was.

*Being edited*: the focus widget (or the key's receiver) is an editable text field (a QLineEdit,
QAbstractSpinBox, QTextEdit or QPlainTextEdit that is not read-only); a widget may say otherwise
with a ``text_editing`` attribute (bool, or a method returning one). Such a field keeps every key.
Enter and Escape end the edit: the field handles the key (Enter commits, its own Escape handling
reverts) and loses focus; a click anywhere else in the window ends it too (focus leaves the field,
which commits what was typed). Afterwards Ctrl+Z undoes the edit like any other, as the field no
longer has focus to do its own text undo.

*The mouse*: the router remembers where the last mouse move in the window was (a window shown
under a still pointer has had none; keys then keep Qt's behaviour, which is also what keeps a test
that never moves the mouse independent of where an earlier test left it) and uses
``QApplication.widgetAt`` there; the move is forgotten when the pointer leaves the window.

Editors that are not this package's classes (the viewport, the action list...) get their
``keymap_editor`` and ``run_command`` with :func:`attach`.

Imports Qt and ``gui.keymap`` only; the main window gives it the window and its command runner.
"""

from __future__ import annotations

import weakref
from typing import Callable

from PySide6.QtCore import QEvent, QObject, QPoint, Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import (QAbstractSpinBox, QApplication, QLineEdit, QPlainTextEdit, QTextEdit, QWidget)

from animeditor.gui import keymap

_KEY_EVENTS = (QEvent.Type.ShortcutOverride, QEvent.Type.KeyPress)
_END_EDIT_KEYS = (Qt.Key.Key_Return, Qt.Key.Key_Enter, Qt.Key.Key_Escape)


def attach(widget: QWidget, table: keymap.KeyTable, run_command: Callable[[str], bool]) -> QWidget:
    """Make ``widget`` an editor for the router: keys over it look up ``table`` and run ``run_command``."""
    widget.keymap_editor = table.editor
    widget.run_command = run_command
    return widget


def is_text_editing(widget: QWidget | None) -> bool:
    """Whether ``widget`` is a text field a person is typing into (see the module docstring)."""
    if widget is None:
        return False
    flag = getattr(widget, "text_editing", None)
    if flag is not None:
        return bool(flag() if callable(flag) else flag)
    if isinstance(widget, QLineEdit):
        return not widget.isReadOnly()
    if isinstance(widget, QAbstractSpinBox):
        return not widget.isReadOnly()
    if isinstance(widget, (QTextEdit, QPlainTextEdit)):
        return not widget.isReadOnly()
    return False


def editor_of(widget: QWidget | None) -> QWidget | None:
    """The first of ``widget`` and its parents that is an editor with a registered table."""
    while widget is not None:
        name = getattr(widget, "keymap_editor", None)
        if name is not None and callable(getattr(widget, "run_command", None)):
            try:
                keymap.table(name)
            except KeyError:
                pass
            else:
                return widget
        widget = widget.parentWidget()
    return None


class KeyRouter(QObject):
    """``KeyRouter(window, run_window_command)``; ``install()`` puts it on the application.

    ``run_window_command(command) -> bool`` runs a command of the ``"window"`` table."""

    def __init__(self, window: QWidget, run_window_command: Callable[[str], bool]) -> None:
        super().__init__(window)
        self._window = window
        self._run_window_command = run_window_command
        self._pointer: QPoint | None = None     # global position of the last mouse move in the window
        self._claimed: tuple | None = None      # what the last ShortcutOverride decided, for its KeyPress
        self._forwarding = False
        self.last_route: tuple[str, str] | None = None   # (editor or "window", command): for tests and status

    def install(self) -> None:
        QApplication.instance().installEventFilter(self)

    def uninstall(self) -> None:
        app = QApplication.instance()
        if app is not None:
            app.removeEventFilter(self)

    # ------------------------------------------------------------------ where the mouse is
    def _in_window(self, obj: QObject) -> bool:
        if isinstance(obj, QWidget):
            return obj.window() is self._window
        # the QWidgetWindow (a QWindow) of the main window receives the window-level mouse events
        handle = self._window.windowHandle()
        return handle is not None and obj is handle

    def widget_under_mouse(self) -> QWidget | None:
        """The widget of this window under the mouse (None: the mouse has not moved in the window)."""
        if self._pointer is None:
            return None
        widget = QApplication.widgetAt(self._pointer)
        if widget is None or widget.window() is not self._window:
            return None
        return widget

    def editor_under_mouse(self) -> QWidget | None:
        return editor_of(self.widget_under_mouse())

    # ------------------------------------------------------------------ the filter
    def eventFilter(self, obj: QObject, event: QEvent) -> bool:  # noqa: N802 - Qt override
        kind = event.type()
        if kind == QEvent.Type.MouseMove:
            if self._in_window(obj):
                self._pointer = event.globalPosition().toPoint()
            return False
        if kind == QEvent.Type.Leave and obj is self._window:
            self._pointer = None
            return False
        if kind == QEvent.Type.MouseButtonPress:
            self._end_edit_on_click(obj)
            return False
        if kind not in _KEY_EVENTS or self._forwarding or not isinstance(obj, QWidget):
            return False
        try:
            return self._route_key(obj, event)
        except RuntimeError:  # a widget deleted under us (a document swap): Qt's behaviour
            return False

    def _end_edit_on_click(self, obj: QObject) -> None:
        focus = QApplication.focusWidget()
        if not isinstance(obj, QWidget) or focus is None or not is_text_editing(focus):
            return
        if obj.window() is not self._window or focus.window() is not self._window:
            return
        if obj is focus or focus.isAncestorOf(obj) or obj.isAncestorOf(focus) and obj.focusProxy() is focus:
            return
        if obj.focusPolicy() & Qt.FocusPolicy.ClickFocus:
            return  # the click gives focus to what was clicked anyway
        focus.clearFocus()   # commits what was typed (editingFinished)

    def _route_key(self, receiver: QWidget, event: QKeyEvent) -> bool:
        if receiver.window() is not self._window:
            return False  # dialogs, popups, other windows (they receive the keys while open): Qt's behaviour
        if QWidget.keyboardGrabber() is not None:
            return False
        focus = QApplication.focusWidget()
        if is_text_editing(receiver) or is_text_editing(focus):
            if event.type() == QEvent.Type.KeyPress and event.key() in _END_EDIT_KEYS:
                return self._end_edit(receiver, event)
            return False
        press = event.type() == QEvent.Type.KeyPress
        sequence = keymap.event_sequence(event)
        if sequence.isEmpty():
            return False
        identity = (event.key(), int(event.modifiers().value), event.isAutoRepeat())
        editor = self.editor_under_mouse()
        if not press:  # ShortcutOverride: decide, and claim the key if it is ours
            self._claimed = None
            target = self._lookup(editor, event)
            if target is not None:
                self._claimed = (identity, target)
                event.accept()
                return True
            return False
        claimed, self._claimed = self._claimed, None
        target = claimed[1] if claimed is not None and claimed[0] == identity else self._lookup(editor, event)
        if target is not None:
            self._run(target, event)
            return True
        if editor is not None and not (focus is not None and (focus is editor or editor.isAncestorOf(focus))):
            return self._forward(editor, event)
        return False

    def _lookup(self, editor: QWidget | None, event: QKeyEvent):
        """(editor widget or None for the window, command) the key runs, or None."""
        if editor is not None:
            command = keymap.table(editor.keymap_editor).command_for(event)
            if command is not None:
                return (weakref.ref(editor), command)
            command = _window_table().command_for(event) if _window_table() is not None else None
            if command is not None:
                return (None, command)
        return None

    def _run(self, target, event: QKeyEvent) -> None:
        ref, command = target
        if event.isAutoRepeat() and command not in _REPEATING:
            return
        if ref is not None:
            editor = ref()
            if editor is not None and editor.run_command(command):
                self.last_route = (editor.keymap_editor, command)
                return
            # not handled by the editor: the window's command of the same key, if any
            window_command = _window_table().command_for(event) if _window_table() is not None else None
            if window_command is None:
                return
            command = window_command
        if self._run_window_command(command):
            self.last_route = ("window", command)

    def _forward(self, editor: QWidget, event: QKeyEvent) -> bool:
        target = editor.focusProxy() or editor
        while target.focusProxy() is not None and target.focusProxy() is not target:
            target = target.focusProxy()
        copy = QKeyEvent(event.type(), event.key(), event.modifiers(), event.text(), event.isAutoRepeat(),
                         event.count())
        self._forwarding = True
        try:
            QApplication.sendEvent(target, copy)
        finally:
            self._forwarding = False
        return copy.isAccepted()

    def _end_edit(self, field: QWidget, event: QKeyEvent) -> bool:
        """Let the field take Enter/Escape, then take its focus away: the edit is over."""
        focus = QApplication.focusWidget()
        self._forwarding = True
        try:
            QApplication.sendEvent(field, QKeyEvent(event.type(), event.key(), event.modifiers(), event.text(),
                                                    event.isAutoRepeat(), event.count()))
        finally:
            self._forwarding = False
        for widget in (focus, field):
            try:
                if widget is not None and widget.hasFocus():
                    widget.clearFocus()
            except RuntimeError:  # the field went away with the edit (an in-place rename)
                pass
        return True


# Commands that act again while their key is held (stepping frames); the others once per press.
_REPEATING = frozenset({"prev_frame", "next_frame", "undo", "redo"})


def _window_table() -> keymap.KeyTable | None:
    try:
        return keymap.table("window")
    except KeyError:
        return None


__all__ = ["KeyRouter", "attach", "editor_of", "is_text_editing"]
