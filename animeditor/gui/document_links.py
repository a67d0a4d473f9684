"""A view's connections to its document's signals (``core.signals``): the one way every view listens.

The links are undone when the view switches documents (``link`` again, in its ``set_document``) and
when Qt destroys the widget: the signals hold bound methods weakly, but a widget's C++ half can be
deleted (its parent closed) while the Python wrapper lives on, and a signal arriving then would
call into a deleted object. Slots are remembered weakly, so the links never keep a widget alive.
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
