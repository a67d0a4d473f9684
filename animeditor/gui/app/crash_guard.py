"""The crash guard: an unexpected exception never loses work and never ends the editor.

:func:`install_crash_guard` (called by ``launch.run_editor`` only, never at import) replaces
``sys.excepthook``, which PySide6 calls for an exception raised in a slot or an event handler, and
``threading.excepthook``. On an exception the guard first writes the recovery file
(:meth:`Autosave.rescue`: the document as it is, if it has unsaved changes), then shows a dialog
with a one-sentence summary, what happened to the work, and the traceback behind "Show Details…";
the editor keeps running. The traceback is printed to stderr as well.

An exception on another thread is handed to the GUI thread (a queued signal) before anything is
written or shown. An exception raised while one is being handled (re-entrancy: a slot run by the
dialog, say) is only printed. The same error again (same type at the same line) is counted, not
shown again: while its dialog is open the dialog says how often it happened, afterwards the status
bar does; a different error while the dialog is open is added to its details.
"""

from __future__ import annotations

import sys
import threading
import traceback
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING

from PySide6.QtCore import QObject, Qt, Signal
from PySide6.QtGui import QFontDatabase
from PySide6.QtWidgets import QApplication, QLabel, QMessageBox, QTextEdit

if TYPE_CHECKING:
    from animeditor.gui.app.window import EditorWindow

_SUMMARY_CHARS = 160
_MIN_WIDTH_PX = 540


def _signature(exc_type: type[BaseException], exc: BaseException, tb: TracebackType | None) -> tuple:
    """What makes two errors 'the same': the type and the innermost line (or the message without one)."""
    frames = traceback.extract_tb(tb) if tb is not None else []
    if frames:
        return (exc_type.__qualname__, frames[-1].filename, frames[-1].lineno)
    return (exc_type.__qualname__, str(exc))


def summary_of(exc_type: type[BaseException], exc: BaseException, where: str = "") -> str:
    """One sentence: ``An unexpected error happened: ZeroDivisionError: division by zero.``"""
    message = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    if len(message) > _SUMMARY_CHARS:
        message = message[:_SUMMARY_CHARS - 1] + "…"
    what = f"{exc_type.__name__}: {message}" if message else exc_type.__name__
    return f"An unexpected error happened{where}: {what.rstrip('.')}."


class CrashGuard(QObject):
    """The exception hooks of one editor window (see the module docstring)."""

    shown = Signal(object)  # the QMessageBox just shown
    _from_thread = Signal(object)  # (type, value, traceback, thread name), raised on another thread

    def __init__(self, window: "EditorWindow") -> None:
        super().__init__(window)  # type: ignore[arg-type]  # MainWindow is a QObject
        self.window = window
        self.dialog: QMessageBox | None = None
        self.counts: dict[tuple, int] = {}
        self._dialog_key: tuple | None = None
        self._dialog_others = 0
        self._dialog_rescue = ""
        self._handling = False
        self._rescued: tuple[int, int] | None = None
        self._previous_hook = None
        self._previous_thread_hook = None
        self._from_thread.connect(self._on_thread_exception, Qt.ConnectionType.QueuedConnection)

    # ------------------------------------------------------------------ installing
    def install(self) -> "CrashGuard":
        self._previous_hook = sys.excepthook
        self._previous_thread_hook = threading.excepthook
        sys.excepthook = self.excepthook
        threading.excepthook = self.thread_excepthook
        return self

    def uninstall(self) -> None:
        """Put the hooks back as they were (if nobody replaced them since)."""
        if sys.excepthook == self.excepthook:
            sys.excepthook = self._previous_hook or sys.__excepthook__
        if threading.excepthook == self.thread_excepthook:
            threading.excepthook = self._previous_thread_hook or threading.__excepthook__

    # ------------------------------------------------------------------ the hooks
    def excepthook(self, exc_type: type[BaseException], exc: BaseException, tb: TracebackType | None) -> None:
        if not issubclass(exc_type, Exception):  # KeyboardInterrupt, SystemExit: not ours to swallow
            (self._previous_hook or sys.__excepthook__)(exc_type, exc, tb)
            return
        if threading.current_thread() is not threading.main_thread():  # (Qt's GUI thread is the main one)
            self._print(exc_type, exc, tb)
            self._hand_over((exc_type, exc, tb, threading.current_thread().name))
            return
        self.handle(exc_type, exc, tb)

    def thread_excepthook(self, args: threading.ExceptHookArgs) -> None:
        if args.exc_type is SystemExit or not issubclass(args.exc_type, Exception):
            (self._previous_thread_hook or threading.__excepthook__)(args)
            return
        name = args.thread.name if args.thread is not None else "a worker thread"
        self._print(args.exc_type, args.exc_value, args.exc_traceback)
        self._hand_over((args.exc_type, args.exc_value, args.exc_traceback, name))

    def _hand_over(self, info: tuple) -> None:
        """To the GUI thread (printed already); nothing more if the window is gone."""
        try:
            self._from_thread.emit(info)
        except RuntimeError:  # the guard's C++ object was deleted with its window
            pass

    def _on_thread_exception(self, info: tuple) -> None:
        exc_type, exc, tb, name = info
        self.handle(exc_type, exc, tb, where=f" in the background task '{name}'", printed=True)

    # ------------------------------------------------------------------ handling
    @staticmethod
    def _print(exc_type, exc, tb) -> None:
        try:
            traceback.print_exception(exc_type, exc, tb, file=sys.stderr)
        except Exception:  # noqa: BLE001 - stderr closed or broken: nothing else to do
            pass

    def handle(self, exc_type: type[BaseException], exc: BaseException, tb: TracebackType | None,
               where: str = "", printed: bool = False) -> None:
        """Save the work, then tell the user (once per distinct error); never raises."""
        if not printed:
            self._print(exc_type, exc, tb)
        if self._handling:  # an error while handling one: printed above, nothing more
            return
        self._handling = True
        try:
            rescue = self._rescue()  # first: whatever fails next, the work is on disk
            key = _signature(exc_type, exc, tb)
            count = self.counts[key] = self.counts.get(key, 0) + 1
            details = "".join(traceback.format_exception(exc_type, exc, tb))
            if self.dialog is not None:
                self._add_to_dialog(key, details, rescue)
            elif count > 1:
                self.window.statusBar().showMessage(
                    f"The same unexpected error happened again ({count} times): "
                    f"{summary_of(exc_type, exc, where)} {rescue}", 15000)
            else:
                self._show(summary_of(exc_type, exc, where), rescue, details, key)
        except Exception:  # noqa: BLE001 - the guard itself must never raise out of a hook
            self._print(*sys.exc_info())
        finally:
            self._handling = False

    def _rescue(self) -> str:
        """Write the recovery file; a sentence saying what happened to the work."""
        autosave = self.window.autosave
        try:
            doc = self.window.document
            stamp = (id(doc), doc.revision)
            if stamp == self._rescued and autosave.recovery_available():
                return f"Your unsaved work is in the recovery file {autosave.recovery_path}."
            path: Path | None = autosave.rescue()
        except Exception as exc:  # noqa: BLE001 - say so, and let the user save by hand
            self._print(type(exc), exc, exc.__traceback__)
            return (f"The recovery file could not be written ({exc}): save your project now, "
                    "under a new name to be safe (File ▸ Save As…).")
        if path is None:
            return "Nothing was unsaved, so nothing is lost."
        self._rescued = stamp
        return f"Your unsaved work was written to the recovery file {path}."

    def _informative(self) -> str:
        repeats = self.counts.get(self._dialog_key, 1) if self._dialog_key is not None else 1
        lines = [self._dialog_rescue]
        if repeats > 1:
            lines.append(f"It happened {repeats} times.")
        if self._dialog_others:
            n = self._dialog_others
            lines.append(f"{n} other error{'s' * (n != 1)} since (see the details).")
        lines.append("The editor keeps running; save your project when you can.")
        return "\n\n".join(lines)

    def _show(self, summary: str, rescue: str, details: str, key: tuple) -> None:
        parent = QApplication.activeModalWidget() or self.window
        box = QMessageBox(QMessageBox.Icon.Critical, "Unexpected error", summary,
                          QMessageBox.StandardButton.Close, parent)
        box.setObjectName("crash_dialog")
        box.setTextFormat(Qt.TextFormat.PlainText)
        self._dialog_key, self._dialog_others, self._dialog_rescue = key, 0, rescue
        box.setInformativeText(self._informative())
        box.setDetailedText(details)
        make_roomy(box)
        box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        box.finished.connect(self._on_dialog_finished)
        self.dialog = box
        box.open()  # window-modal, without a nested event loop: the hook returns at once
        self.shown.emit(box)

    def _add_to_dialog(self, key: tuple, details: str, rescue: str) -> None:
        box = self.dialog
        self._dialog_rescue = rescue
        if key != self._dialog_key and self.counts[key] == 1:
            self._dialog_others += 1
            box.setDetailedText(box.detailedText() + "\n\nThen another error:\n\n" + details)
        box.setInformativeText(self._informative())

    def _on_dialog_finished(self, _result: int) -> None:
        self.dialog = None
        self._dialog_key = None


def make_roomy(box: QMessageBox) -> None:
    """Wide enough for a path on one line; the traceback in a fixed font, unwrapped, a dozen lines tall."""
    for name in ("qt_msgbox_label", "qt_msgbox_informativelabel"):  # QMessageBox sizes itself narrow
        label = box.findChild(QLabel, name)
        if label is not None:
            label.setMinimumWidth(_MIN_WIDTH_PX)
    details = box.findChild(QTextEdit)
    if details is not None:
        details.setFont(QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont))
        details.setLineWrapMode(QTextEdit.LineWrapMode.NoWrap)
        details.setFixedHeight(details.fontMetrics().lineSpacing() * 14)


def install_crash_guard(window: "EditorWindow") -> CrashGuard:
    """Install the exception hooks for ``window`` (the application launch does this, once)."""
    return CrashGuard(window).install()


__all__ = ["CrashGuard", "install_crash_guard", "make_roomy", "summary_of"]
