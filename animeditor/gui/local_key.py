"""A key that means something inside one panel, taken before the window's shortcuts see it.

The window's menu actions own single-key shortcuts (``I`` inserts keys); a panel where the same key
means something more specific (the rotation inspector's ``I`` keys just the rotation) must accept the
``ShortcutOverride`` event first, or Qt would find two shortcuts for one key and run neither.
A number field (``gui.fields.NumberField``) inside the panel keeps its own keys: all of them while
it is typed into, and ``I`` (its table's keys) over a field that edits one property.
"""

from __future__ import annotations

from typing import Callable

from PySide6.QtCore import QEvent, QObject, Qt
from PySide6.QtWidgets import QWidget


class LocalKey(QObject):
    """Runs ``callback`` when ``key`` (no modifiers) is pressed while ``panel`` or a child has focus.

    Call :meth:`install` after the panel's children exist.
    """

    def __init__(self, panel: QWidget, key: Qt.Key, callback: Callable[[], None]) -> None:
        super().__init__(panel)
        self._panel = panel
        self._key = key
        self._callback = callback

    def install(self) -> None:
        for widget in [self._panel, *self._panel.findChildren(QWidget)]:
            widget.installEventFilter(self)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802 - Qt override
        if event.type() in (QEvent.Type.ShortcutOverride, QEvent.Type.KeyPress):
            if _field_takes(watched, event):
                return False
            if event.key() == self._key and event.modifiers() == Qt.KeyboardModifier.NoModifier:
                event.accept()
                if event.type() == QEvent.Type.KeyPress and not event.isAutoRepeat():
                    self._callback()
                return True
        return False


def _field_takes(watched: QObject, event: QEvent) -> bool:
    """A number field (``gui.fields``) being typed into keeps every key, and one over a property
    keeps the keys of its own table (``I`` keys just that property)."""
    editing = getattr(watched, "is_editing", None)
    if editing is None:
        return False
    if editing():
        return True
    from animeditor.gui.fields.bindings import PROPERTIES

    command = PROPERTIES.command_for(event)
    return command is not None and watched.can_run(command)


__all__ = ["LocalKey"]
