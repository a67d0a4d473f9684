"""The memory allocator's settings for an animeditor process (the ``animeditor`` command and the editor).

Evaluation, reduction and export work on numpy arrays of a few hundred KiB to a few MiB that are
made and dropped many times a second. glibc's malloc hands such blocks out as fresh ``mmap``
regions (above its dynamic threshold) and gives freed heap memory back to the system at once (its
trim threshold), so the same memory is faulted in again and again: measured here, reducing 100 x
10,000 keys took 2.4 s with the defaults and 1.5 s with the threshold and trim raised
(``benchmarks/bench_reduce.py`` prints both). :func:`tune_allocator` raises them: blocks up to
32 MiB come from the heap, and up to 256 MiB of freed heap is kept for reuse. Elsewhere than glibc
(or when the library cannot be found) it does nothing. Imports only the standard library.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import sys

M_TRIM_THRESHOLD = -1
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD = 32 << 20    # glibc's largest allowed mmap threshold on 64-bit systems
TRIM_THRESHOLD = 256 << 20

_done: bool | None = None


def tune_allocator() -> bool:
    """Raise glibc malloc's mmap and trim thresholds for this process (once); True when applied."""
    global _done
    if _done is not None:
        return _done
    _done = False
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    _done = bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD))
    return _done


def allocator_tuned() -> bool:
    """Whether :func:`tune_allocator` has changed this process's settings."""
    return _done is True
