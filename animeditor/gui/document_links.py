"""A widget's connections to its document's signals (``core.signals``), undone on a document swap or when Qt
destroys the widget (a signal reaching a deleted C++ widget would raise RuntimeError).

Slots are remembered weakly (the signals hold bound methods weakly too), so the links never keep a
widget alive.
"""

from __future__ import annotations

import weakref
from typing import Callable, Iterable

from PySide6.QtCore import QObject


class DocumentLinks:
    """``link(document, [("changed", self._on_changed), ...])``; ``unlink()`` before the next one."""

    def __init__(self, owner: QObject) -> None:
        self._links: list[tuple[object, weakref.WeakMethod]] = []
        owner.destroyed.connect(self._on_owner_destroyed)

    def link(self, document: object, pairs: Iterable[tuple[str, Callable]]) -> None:
        self.unlink()
        for name, slot in pairs:
            signal = getattr(document, name)
            signal.connect(slot)
            self._links.append((signal, weakref.WeakMethod(slot)))

    def unlink(self) -> None:
        for signal, ref in self._links:
            slot = ref()
            if slot is not None:
                try:
                    signal.disconnect(slot)
                except (ValueError, RuntimeError):
                    pass  # the signal already dropped it with its dead receiver
        self._links = []

    def _on_owner_destroyed(self, *_args) -> None:
        self.unlink()
