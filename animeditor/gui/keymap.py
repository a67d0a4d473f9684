"""Key-binding tables: one per editor, the single source of its keys.

Each editor package declares one :class:`KeyTable` (``gui/curve_editor/bindings.py``,
``gui/dope_sheet/bindings.py``, ...) and registers it with :func:`register`. The table binds the
keys (the window's key router sends a key pressed over an editor to that editor's table, whatever
has focus: Blender's rule), fills the menus' shortcut labels (:meth:`KeyTable.sequences`) and
generates Help ▸ Keyboard Shortcuts (:func:`tables`), so the three cannot disagree.

An editor widget that takes routed keys has ``keymap_editor`` (its table's ``editor`` name) and
``run_command(command: str) -> bool`` (True when it handled the command). The ``"window"`` table holds
the keys that work everywhere (Space, Ctrl+Z, Ctrl+S, ...).

Imports only Qt's key types: every gui package may import this module.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator

from PySide6.QtCore import QKeyCombination, Qt
from PySide6.QtGui import QKeyEvent, QKeySequence


@dataclass(frozen=True)
class Binding:
    """``command`` (an identifier the editor's ``run_command`` knows), its ``keys`` (Qt's portable
    text: ``"G"``, ``"Shift+E"``, ``"Ctrl+Shift+F"``; the first is the one menus show), the ``label``
    a person reads in Help and menus, and an optional ``tip``."""

    command: str
    keys: tuple[str, ...]
    label: str
    tip: str = ""

    def __post_init__(self) -> None:
        if isinstance(self.keys, str):
            object.__setattr__(self, "keys", (self.keys,))
        for text in self.keys:
            if QKeySequence(text).isEmpty():
                raise ValueError(f"binding {self.command!r}: {text!r} is not a key sequence")


def event_sequence(event: QKeyEvent) -> QKeySequence:
    """The key sequence of a key event (keypad modifier dropped, so keypad digits equal the row's)."""
    mods = event.modifiers() & ~Qt.KeyboardModifier.KeypadModifier
    key = Qt.Key(event.key())
    if key in (Qt.Key.Key_Shift, Qt.Key.Key_Control, Qt.Key.Key_Alt, Qt.Key.Key_Meta):
        return QKeySequence()
    if key == Qt.Key.Key_Backtab:  # Shift+Tab arrives as Backtab
        key = Qt.Key.Key_Tab
    return QKeySequence(QKeyCombination(mods, key))


def _portable(text: str) -> str:
    return QKeySequence(text).toString(QKeySequence.SequenceFormat.PortableText)


class KeyTable:
    """The bindings of one editor: ``KeyTable("curve_editor", "Curve Editor", [Binding(...), ...])``."""

    def __init__(self, editor: str, title: str, bindings: list[Binding] | tuple[Binding, ...]) -> None:
        self.editor = editor
        self.title = title
        self._bindings: dict[str, Binding] = {}
        self._by_key: dict[str, str] = {}
        for b in bindings:
            self.add(b)

    def add(self, binding: Binding) -> None:
        """Add (or replace) a binding; two commands of one table may not share a key."""
        old = self._bindings.pop(binding.command, None)
        if old is not None:
            for text in old.keys:
                self._by_key.pop(_portable(text), None)
        for text in binding.keys:
            key = _portable(text)
            other = self._by_key.get(key)
            if other is not None and other != binding.command:
                raise ValueError(f"{self.title}: {text} is bound to both {other!r} and {binding.command!r}")
            self._by_key[key] = binding.command
        self._bindings[binding.command] = binding

    def __iter__(self) -> Iterator[Binding]:
        return iter(self._bindings.values())

    def __len__(self) -> int:
        return len(self._bindings)

    def __contains__(self, command: str) -> bool:
        return command in self._bindings

    def binding(self, command: str) -> Binding:
        return self._bindings[command]

    def keys(self, command: str) -> tuple[str, ...]:
        return self._bindings[command].keys

    def sequences(self, command: str) -> list[QKeySequence]:
        """The command's keys as QKeySequences (for ``QAction.setShortcuts`` and menu labels)."""
        return [QKeySequence(k) for k in self._bindings[command].keys]

    def label(self, command: str) -> str:
        return self._bindings[command].label

    def shortcut_text(self, command: str) -> str:
        """The command's keys as a person reads them (``"Shift+E, X"``)."""
        return ", ".join(QKeySequence(k).toString(QKeySequence.SequenceFormat.NativeText)
                         for k in self._bindings[command].keys)

    def command_for(self, event_or_sequence: QKeyEvent | QKeySequence | str) -> str | None:
        """The command bound to a key event (or sequence), or None."""
        if isinstance(event_or_sequence, QKeyEvent):
            seq = event_sequence(event_or_sequence)
        else:
            seq = QKeySequence(event_or_sequence)
        if seq.isEmpty():
            return None
        return self._by_key.get(seq.toString(QKeySequence.SequenceFormat.PortableText))

    def __repr__(self) -> str:
        return f"KeyTable({self.editor!r}, {len(self)} bindings)"


_TABLES: dict[str, KeyTable] = {}


def register(table: KeyTable) -> KeyTable:
    """Make ``table`` the one for its editor (Help lists the registered tables in registration order)."""
    _TABLES[table.editor] = table
    return table


def table(editor: str) -> KeyTable:
    return _TABLES[editor]


def tables() -> list[KeyTable]:
    """Every registered table (import the editors' ``bindings`` modules first: ``gui.app`` does)."""
    return list(_TABLES.values())
