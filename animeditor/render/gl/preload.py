"""Importing the drawing stack (PyOpenGL, Pillow) on a worker thread while the editor's window is
being shown.

``import OpenGL.GL`` is ~150 modules and the largest single cost of the editor's start-up; the
viewport needs it only in ``initializeGL``. Between ``QWidget.show()`` and that call the main
thread runs Qt's event loop (window mapping, the other panels' first paint, the GL context) with
the GIL released, so the import can run then. ``start`` is called when the viewport is first
shown, after every module the main thread imports at start-up, so the two threads never import
the same module at once; ``wait`` (before the first use) joins it. A failed import is left for the
main thread's own import to report.
"""

from __future__ import annotations

import threading

_thread: threading.Thread | None = None


def _run() -> None:
    try:
        import OpenGL.GL  # noqa: F401

        from animeditor.io.textures import import_decoder

        import_decoder()
    except Exception:  # noqa: BLE001 - the main thread imports them again and reports
        pass


def start() -> None:
    """Begin importing the stack (once per process; a no-op when it is already imported)."""
    global _thread
    import sys

    if _thread is None and "OpenGL.GL" not in sys.modules:
        _thread = threading.Thread(target=_run, name="animeditor-preload-gl", daemon=True)
        _thread.start()


def wait() -> None:
    """Until the worker's imports are done."""
    if _thread is not None:
        _thread.join()
