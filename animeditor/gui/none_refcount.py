"""Work around PySide6 6.12 dropping a reference to ``None`` on every void call under CPython 3.11.

PySide6 6.12.0 returns ``None`` from void methods (``QPainter.setPen``, ``fillRect``, ...) without
taking a reference, which is only harmless where ``None`` is immortal (CPython >= 3.12, PEP 683).
On 3.11 each call lowers ``None``'s reference count by one, and a painting widget makes ~10^5 such
calls a second, so the process dies within seconds with "Fatal Python error: none_dealloc".
Measured here: ``sys.getrefcount(None)`` falls by exactly 1000 over 1000 ``QPainter.setRenderHint``
calls. The cure is what 3.12 does: give ``None`` a reference count nothing can exhaust.
"""

from __future__ import annotations

import ctypes
import sys

_FLOOR = 1 << 40
_TOP_UP = 1 << 60


def keep_none_alive() -> None:
    """Raise ``None``'s reference count far out of reach (CPython < 3.12 only; idempotent)."""
    if sys.implementation.name != "cpython" or sys.version_info >= (3, 12):
        return  # None is immortal there, and its count field must not be touched
    count = ctypes.c_ssize_t.from_address(id(None))
    if count.value < _FLOOR:
        count.value += _TOP_UP


keep_none_alive()
