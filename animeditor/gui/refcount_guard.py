"""Work around PySide6 6.12 dropping references to ``None`` and ``True`` under CPython 3.11.

PySide6 6.12.0 returns ``None`` from void methods (``QPainter.setPen``, ``fillRect``, ...) and
``True`` from ``Signal.emit()`` without taking a reference, which is only harmless where those
objects are immortal (CPython >= 3.12, PEP 683). On 3.11 each call lowers the object's reference
count by one: a painting widget makes ~10^5 void calls a second, and ``True`` starts near 3,000
references, so the process soon dies with "Fatal Python error: none_dealloc" (or "bool_dealloc").
Measured here: ``sys.getrefcount(None)`` falls by exactly 1000 over 1000 ``QPainter.setRenderHint``
calls, ``sys.getrefcount(True)`` by 100 over 100 ``Signal.emit()`` calls. The cure is what 3.12
does: give these singletons reference counts nothing can exhaust. Importing this module applies
it (the editors import it; the application should import it first thing).
"""

from __future__ import annotations

import ctypes
import sys

_FLOOR = 1 << 40
_TOP_UP = 1 << 60


def keep_singletons_alive() -> None:
    """Raise the reference counts of None, True and False far out of reach (CPython < 3.12 only;
    idempotent)."""
    if sys.implementation.name != "cpython" or sys.version_info >= (3, 12):
        return  # immortal there, and their count fields must not be touched
    for singleton in (None, True, False):
        count = ctypes.c_ssize_t.from_address(id(singleton))
        if count.value < _FLOOR:
            count.value += _TOP_UP


keep_singletons_alive()
