"""Long work on a worker thread behind a cancellable progress dialog (export, render).

The GUI thread keeps painting and polls the worker; the work learns of a cancel through the
``cancelled`` callable it is given and stops at its next check, keeping what it finished.
"""

from __future__ import annotations

import threading
from typing import Callable

from PySide6.QtWidgets import QApplication, QProgressDialog


def run_with_progress(progress: QProgressDialog, work: Callable[[Callable[[], bool]], None],
                      value: Callable[[], int], name: str) -> None:
    """Run ``work(cancelled)`` on a thread named ``name`` until it returns, showing ``value()`` in
    ``progress`` (closed at the end); the dialog's Cancel makes ``cancelled()`` true."""
    cancel = [False]
    worker = threading.Thread(target=lambda: work(lambda: cancel[0]), name=name, daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(0.02)
            progress.setValue(value())
            QApplication.processEvents()
            cancel[0] = cancel[0] or progress.wasCanceled()
    finally:
        progress.close()
