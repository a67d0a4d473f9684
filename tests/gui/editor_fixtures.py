"""Fixtures for tests that build the whole editor window.

Nothing may touch the real user's files: HOME points into tmp_path, QStandardPaths runs in test
mode under a test organisation name, and every window gets its own ini-file QSettings and
recovery folder inside tmp_path. Windows are closed at teardown without the unsaved-changes prompt.
"""

from __future__ import annotations

import os

# Qt's GL contexts through EGL on X11 too: PyOpenGL runs on its EGL platform (see render.gl), and
# it must find the context Qt made current (GLX contexts are invisible to eglGetCurrentContext).
# Must be set before the QApplication exists; this module is imported at collection time.
os.environ.setdefault("QT_XCB_GL_INTEGRATION", "xcb_egl")

from dataclasses import dataclass
from pathlib import Path

import pytest  # noqa: E402
from PySide6.QtCore import QSettings, QStandardPaths, QTimer
from PySide6.QtWidgets import QApplication

from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject


@dataclass
class EditorEnv:
    tmp: Path
    settings_path: Path
    recovery_dir: Path

    def settings(self) -> QSettings:
        return QSettings(str(self.settings_path), QSettings.Format.IniFormat)


@pytest.fixture
def editor_env(tmp_path, monkeypatch, qapp):
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    QStandardPaths.setTestModeEnabled(True)
    qapp.setOrganizationName("animeditor-tests")
    qapp.setApplicationName("animeditor-tests")
    return EditorEnv(tmp_path, tmp_path / "settings.ini", tmp_path / "appdata")


@pytest.fixture
def make_window(editor_env, qtbot):
    from animeditor.gui.app.main_window import MainWindow

    windows = []

    def make(document=None, *, show=True, **kwargs):
        kwargs.setdefault("settings", editor_env.settings())
        kwargs.setdefault("recovery_dir", editor_env.recovery_dir)
        window = MainWindow(document, **kwargs)
        windows.append(window)
        window.file_actions.ask_unsaved = _unexpected_prompt  # a test that expects one sets its answer
        if show:
            window.show()
            window.activateWindow()
            qtbot.waitUntil(window.isActiveWindow, timeout=5000)  # window shortcuts need it
        return window

    yield make
    for window in windows:
        window.undo_stack.setClean()  # no unsaved-changes prompt at teardown
        window.close()
        window.deleteLater()
    QApplication.processEvents()


def _unexpected_prompt() -> str:
    raise AssertionError("unexpected unsaved-changes prompt (set window.file_actions.ask_unsaved)")


def scene_document() -> Document:
    """Two mesh objects apart on X, and an empty."""
    doc = Document(fps=24.0, frame_start=0, frame_end=48)
    doc.set_object("ball", SceneObject(name="Ball", kind="mesh", data={"mesh": {"primitive": "uv_sphere"}},
                                       properties={"location": (-2.0, 0.5, 0.0)}))
    doc.set_object("box", SceneObject(name="Box", kind="mesh", data={"mesh": {"primitive": "cube"}},
                                      properties={"location": (2.0, 0.5, 0.0), "scale": (1.0, 1.0, 1.0)}))
    doc.set_object("pivot", SceneObject(name="Pivot", kind="empty", properties={"location": (0.0, 3.0, 0.0)}))
    return doc


def answer_modal(qtbot, respond, timeout_ms: int = 5000) -> dict:
    """Call ``respond(dialog)`` on the next modal dialog that opens (the test then continues
    after it closes). Returns a dict that gets ``dialog`` once one was seen."""
    seen: dict = {}
    timer = QTimer()
    timer.setInterval(20)

    def poll():
        dialog = QApplication.activeModalWidget()
        if dialog is not None:
            timer.stop()
            seen["dialog"] = dialog
            respond(dialog)

    timer.timeout.connect(poll)
    timer.start()
    seen["timer"] = timer  # keep it alive
    return seen
