"""Connecting a widget to the document's signals (``core.signals``) for exactly the widget's lifetime.

The signals hold bound methods weakly, but a Qt widget's C++ half can be deleted (its parent closed)
while the Python wrapper lives on; a signal arriving then would call into a deleted object. So the
connections are undone when Qt destroys the widget. The slots are remembered weakly, so this does
not keep the widget alive either.
"""

from __future__ import annotations

import weakref
from typing import Callable, Iterable

from PySide6.QtWidgets import QWidget


def connect_model(widget: QWidget, pairs: Iterable[tuple[object, Callable]]) -> None:
    """Connect each ``(signal instance, bound method)`` until ``widget`` is destroyed."""
    remembered = []
    for signal, slot in pairs:
        signal.connect(slot)
        remembered.append((signal, weakref.WeakMethod(slot)))

    def disconnect(*_args) -> None:
        for signal, ref in remembered:
            slot = ref()
            if slot is not None:
                try:
                    signal.disconnect(slot)
                except (ValueError, RuntimeError):
                    pass  # the signal already dropped it

    widget.destroyed.connect(disconnect)
