"""Long work on a worker thread behind a cancellable progress dialog (export, render), and the
message that says it is done (:func:`show_done`, with "Open Folder").

The GUI thread keeps painting and polls the worker; the work learns of a cancel through the
``cancelled`` callable it is given and stops at its next check, keeping what it finished. The
progress dialog stays up until the work has returned (the file written and closed), whatever its
value says.
"""

from __future__ import annotations

import threading
from pathlib import Path
from typing import Callable

from PySide6.QtCore import Qt, QUrl
from PySide6.QtGui import QDesktopServices
from PySide6.QtWidgets import QApplication, QMessageBox, QProgressDialog, QWidget


def run_with_progress(progress: QProgressDialog, work: Callable[[Callable[[], bool]], None],
                      value: Callable[[], int], name: str) -> None:
    """Run ``work(cancelled)`` on a thread named ``name`` until it returns, showing ``value()`` in
    ``progress`` (closed at the end); the dialog's Cancel makes ``cancelled()`` true."""
    cancel = [False]
    # A dialog at its maximum would close itself (autoClose) while the work still writes the file.
    progress.setAutoClose(False)
    progress.setAutoReset(False)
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


def show_done(parent: QWidget, title: str, text: str, folder: str | Path, *, details: str = "",
              informative: str = "", name: str = "export_done") -> QMessageBox:
    """The message that an export finished, with an "Open Folder" button showing ``folder`` in the
    file manager (``QDesktopServices.openUrl``). Window-modal, without blocking the caller."""
    box = QMessageBox(QMessageBox.Icon.Information, title, text, QMessageBox.StandardButton.Ok, parent)
    box.setObjectName(name)
    if informative:
        box.setInformativeText(informative)
    if details:
        box.setDetailedText(details)
    open_folder = box.addButton("Open Folder", QMessageBox.ButtonRole.ActionRole)
    open_folder.setObjectName("open_folder")
    url = QUrl.fromLocalFile(str(Path(folder)))
    open_folder.clicked.connect(lambda: QDesktopServices.openUrl(url))
    box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
    box.open()
    return box
