"""Crash safety: an exception in a slot writes the recovery file first, then shows what happened
(traceback behind Details) and the editor keeps running; the hook is the launch's, not an import's.

Screenshots of the dialogs go to ``ANIMEDITOR_SHOT_DIR`` when it is set (tmp_path otherwise).
"""

import os
import sys
import threading
from pathlib import Path

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QMessageBox, QPushButton, QTextEdit

from animeditor.gui.app.crash_guard import CrashGuard, install_crash_guard
from animeditor.gui.app.launch import apply_dark_theme
from animeditor.io.project.save import dumps_project

from .editor_fixtures import editor_env, make_window, scene_document  # noqa: F401

pytestmark = pytest.mark.gui


@pytest.fixture
def shot_dir(tmp_path):
    folder = os.environ.get("ANIMEDITOR_SHOT_DIR")
    if folder:
        Path(folder).mkdir(parents=True, exist_ok=True)
        return Path(folder)
    return tmp_path


@pytest.fixture
def guarded(make_window, qapp):
    """A window with unsaved changes and the crash guard installed (uninstalled afterwards)."""
    apply_dark_theme(qapp)
    window = make_window(scene_document())
    window.outliner.add("cube")
    guard = install_crash_guard(window)
    yield window, guard
    guard.uninstall()
    if guard.dialog is not None:
        guard.dialog.close()


def _details_button(box: QMessageBox) -> QPushButton:
    buttons = [b for b in box.buttons() if box.buttonRole(b) == QMessageBox.ButtonRole.ActionRole]
    assert len(buttons) == 1 and "Details" in buttons[0].text()
    return buttons[0]


def _crash_frame_all(window, monkeypatch, message="boom"):
    def broken():
        raise ZeroDivisionError(message)

    monkeypatch.setattr(window.viewport, "frame_all", broken)


def test_a_crashing_slot_saves_the_work_then_shows_the_traceback(guarded, monkeypatch, qtbot, shot_dir):
    window, guard = guarded
    assert not window.autosave.recovery_available()
    _crash_frame_all(window, monkeypatch)
    window.actions_.frame_all.trigger()  # View ▸ Frame All, whose slot now raises

    assert window.autosave.recovery_available()
    assert dumps_project(window.autosave.load_recovery()) == dumps_project(window.document)
    box = guard.dialog
    assert box is not None and box.objectName() == "crash_dialog"
    qtbot.waitUntil(box.isVisible, timeout=3000)
    assert box.text() == "An unexpected error happened: ZeroDivisionError: boom."
    assert str(window.autosave.recovery_path) in box.informativeText()
    assert "keeps running" in box.informativeText()
    details = box.findChild(QTextEdit)
    assert details is not None and not details.isVisible()
    assert box.grab().save(str(shot_dir / "crash_dialog_collapsed.png"))
    qtbot.mouseClick(_details_button(box), Qt.MouseButton.LeftButton)
    assert details.isVisible()
    text = details.toPlainText()
    assert text.startswith("Traceback") and "in broken" in text and "ZeroDivisionError: boom" in text
    qtbot.wait(50)
    shot = box.grab()
    assert shot.save(str(shot_dir / "crash_dialog.png"))
    assert shot.width() >= 420  # the summary and the recovery path are not squeezed into a column

    qtbot.mouseClick(box.button(QMessageBox.StandardButton.Close), Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: guard.dialog is None, timeout=3000)
    # Still running and usable: the window is open and takes an edit and an undo from the keyboard.
    assert window.isVisible()
    monkeypatch.undo()
    before = window.undo_stack.count()
    window.outliner.add("cube")
    assert window.undo_stack.count() == before + 1
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow, timeout=3000)
    qtbot.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert window.undo_stack.index() == before


def test_the_same_error_again_is_counted_not_shown_again(guarded, monkeypatch, qtbot):
    window, guard = guarded
    _crash_frame_all(window, monkeypatch)
    shown = []
    guard.shown.connect(shown.append)
    for _ in range(3):
        window.actions_.frame_all.trigger()
    assert len(shown) == 1 and "It happened 3 times." in guard.dialog.informativeText()
    assert QApplication.activeModalWidget() in (None, guard.dialog)

    guard.dialog.done(0)
    qtbot.waitUntil(lambda: guard.dialog is None, timeout=3000)
    window.actions_.frame_all.trigger()
    assert len(shown) == 1
    assert "happened again (4 times)" in window.statusBar().currentMessage()

    def other():
        raise KeyError("other")

    monkeypatch.setattr(window.viewport, "frame_selected", other)
    window.actions_.frame_selected.trigger()  # a different error is shown
    assert len(shown) == 2 and "KeyError" in guard.dialog.text()
    window.actions_.frame_all.trigger()  # ...and one seen before, while it is open, goes into its details
    assert len(shown) == 2


def test_an_error_while_the_dialog_is_being_shown_is_not_handled_again(guarded, monkeypatch, capsys):
    window, guard = guarded
    _crash_frame_all(window, monkeypatch)
    calls = []

    def also_broken(_box):
        calls.append(1)
        raise RuntimeError("inside the handler")

    guard.shown.connect(also_broken)
    window.actions_.frame_all.trigger()
    assert calls == [1]  # the re-entrant error was printed, not handled (no second dialog, no loop)
    assert guard.dialog is not None and "ZeroDivisionError" in guard.dialog.text()
    assert "RuntimeError: inside the handler" in capsys.readouterr().err
    assert window.isVisible()


def test_a_recovery_file_that_cannot_be_written_is_said_so(guarded, monkeypatch):
    window, guard = guarded

    def full_disk(_doc):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(window.autosave, "_write", full_disk)
    _crash_frame_all(window, monkeypatch)
    window.actions_.frame_all.trigger()
    info = guard.dialog.informativeText()
    assert "could not be written" in info and "No space left on device" in info and "Save As" in info


def test_nothing_unsaved_means_no_recovery_file(make_window, monkeypatch):
    window = make_window(scene_document())
    guard = install_crash_guard(window)
    try:
        _crash_frame_all(window, monkeypatch)
        window.actions_.frame_all.trigger()
        assert not window.autosave.recovery_available()
        assert "Nothing was unsaved" in guard.dialog.informativeText()
    finally:
        guard.uninstall()
        guard.dialog.close()


def test_an_exception_on_a_worker_thread_is_shown_on_the_gui_thread(guarded, qtbot):
    window, guard = guarded

    def work():
        raise ValueError("bad frame")

    worker = threading.Thread(target=work, name="render-worker")
    worker.start()
    worker.join()
    qtbot.waitUntil(lambda: guard.dialog is not None, timeout=3000)
    assert guard.dialog.text() == ("An unexpected error happened in the background task 'render-worker': "
                                   "ValueError: bad frame.")
    assert window.autosave.recovery_available()


def test_the_hook_is_installed_by_the_launch_only(editor_env, monkeypatch):
    import animeditor.gui.app.main_window  # noqa: F401
    from animeditor.gui.app import launch

    def guard_hooks():
        return [h for h in (sys.excepthook, threading.excepthook) if isinstance(getattr(h, "__self__", None), CrashGuard)]

    assert guard_hooks() == []  # importing the editor installs nothing
    seen = {}

    def fake_exec(app):
        seen["hooks"] = guard_hooks()
        for widget in QApplication.topLevelWidgets():
            if widget.objectName() == "main_window":
                widget.undo_stack.setClean()
                widget.close()
                widget.deleteLater()
        return 0

    monkeypatch.setattr(QApplication, "exec", fake_exec)
    app = QApplication.instance()
    names = app.organizationName(), app.applicationName(), app.applicationDisplayName()
    try:
        assert launch.run_editor(None) == 0
    finally:
        app.setOrganizationName(names[0])
        app.setApplicationName(names[1])
        app.setApplicationDisplayName(names[2])
    assert len(seen["hooks"]) == 2  # sys.excepthook and threading.excepthook, while the editor runs
    assert guard_hooks() == []      # and put back afterwards
