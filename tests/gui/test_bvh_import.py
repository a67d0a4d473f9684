"""BVH in the editor: File ▸ Import BVH… and a .bvh dropped on the window open the motion capture
file as a new document (an armature, its action, the file's frame rate); a bad file is an error
dialog naming its line, and the open document stays."""

from pathlib import Path

import pytest
from PySide6.QtCore import QMimeData, QPointF, Qt, QUrl
from PySide6.QtGui import QDragEnterEvent, QDropEvent
from PySide6.QtWidgets import QApplication

from .editor_fixtures import editor_env, make_window, scene_document  # noqa: F401

pytestmark = pytest.mark.gui
DATA = Path(__file__).resolve().parent.parent / "data" / "bvh"


def _drop(window, paths):
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(p)) for p in paths])
    pos = QPointF(window.width() / 2, window.height() / 2)
    enter = QDragEnterEvent(pos, Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                            Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, enter)
    accepted = enter.isAccepted()
    drop = QDropEvent(pos, Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, drop)
    return accepted


def test_file_import_bvh_opens_the_clip_as_a_new_document(make_window, qtbot, monkeypatch):
    window = make_window(scene_document())
    monkeypatch.setattr(window.file_actions, "ask_bvh_path", lambda: str(DATA / "cmu_01_03.bvh"))
    monkeypatch.setattr(window.file_actions, "ask_unsaved", lambda: "discard")
    action = window.actions_.import_bvh
    assert action.text() == "Import &BVH…" and action in window.menuBar().actions()[0].menu().actions()
    action.trigger()
    doc = window.document
    assert doc.fps == 120.0 and (doc.frame_start, doc.frame_end) == (0, 119)
    assert doc.objects["cmu_01_03"].kind == "armature" and [a.name for a in doc.actions.values()] == ["cmu_01_03"]
    assert len(doc.curves) == 96
    assert "31 bones, 120 frames at 120 fps" in window.statusBar().currentMessage()


def test_dropping_a_bvh_file_opens_it_and_a_bad_one_says_where(make_window, qtbot, tmp_path, monkeypatch):
    window = make_window(scene_document())
    monkeypatch.setattr(window.file_actions, "ask_unsaved", lambda: "discard")
    errors = []
    monkeypatch.setattr(window.file_actions, "show_error", lambda title, text, details=None: errors.append(text))
    bad = tmp_path / "bad.bvh"
    bad.write_text((DATA / "partial_channels.bvh").read_text().replace("CHANNELS 1 Zrotation", "CHANNELS 2 Zrotation"))
    assert _drop(window, [bad])
    qtbot.waitUntil(lambda: bool(errors), timeout=3000)
    assert f"{bad}:9: CHANNELS 2 names 1 channel(s)" in errors[0]
    assert "ball" in window.document.objects          # the open document stayed
    assert _drop(window, [DATA / "all_orders.bvh"])
    qtbot.waitUntil(lambda: "all_orders" in window.document.objects, timeout=5000)
    assert window.document.fps == 30.0
