"""Selection: ephemeral state shared by the views (neither saved nor undoable).

Objects are selected by id (one of them active); keys by ``(curve_id, key_id)`` pairs, which survive
re-sorting and undo because they are ids, not indices. Views listen to ``changed``.
"""

from __future__ import annotations

from typing import Iterable

from PySide6.QtCore import QObject, Signal


class Selection(QObject):
    """Selected objects (with an active one) and selected keys."""

    changed = Signal()
    objects_changed = Signal()
    keys_changed = Signal()

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._objects: list[str] = []
        self._keys: set[tuple[str, str]] = set()

    # objects
    @property
    def objects(self) -> tuple[str, ...]:
        return tuple(self._objects)

    @property
    def active_object(self) -> str | None:
        return self._objects[-1] if self._objects else None

    def select_objects(self, ids: Iterable[str], *, extend: bool = False) -> None:
        ids = list(ids)
        new = [o for o in self._objects if o not in ids] + ids if extend else ids
        if new != self._objects:
            self._objects = new
            self.objects_changed.emit()
            self.changed.emit()

    # keys
    @property
    def keys(self) -> frozenset[tuple[str, str]]:
        return frozenset(self._keys)

    def keys_of(self, curve_id: str) -> set[str]:
        return {k for c, k in self._keys if c == curve_id}

    def select_keys(self, pairs: Iterable[tuple[str, str]], *, extend: bool = False, toggle: bool = False) -> None:
        pairs = set(pairs)
        if toggle:
            new = self._keys ^ pairs
        elif extend:
            new = self._keys | pairs
        else:
            new = pairs
        if new != self._keys:
            self._keys = new
            self.keys_changed.emit()
            self.changed.emit()

    def prune(self, document) -> None:
        """Forget selected objects and keys that no longer exist (after undo, delete, load)."""
        objects = [o for o in self._objects if o in document.objects]
        keys = {(c, k) for c, k in self._keys if c in document.curves and k in document.curves[c].key_ids}
        if objects != self._objects:
            self._objects = objects
            self.objects_changed.emit()
        if keys != self._keys:
            self._keys = keys
            self.keys_changed.emit()
        self.changed.emit()
