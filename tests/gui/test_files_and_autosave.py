"""Files and safety: broken files, the unsaved-changes prompt, failed saves, autosave and recovery,
recent files and drag & drop — driven through the window's own keys, menus and events."""

import errno
import json

import pytest
from PySide6.QtCore import QMimeData, QPointF, QStandardPaths, Qt, QUrl
from PySide6.QtGui import QDragEnterEvent, QDropEvent
from PySide6.QtWidgets import QApplication

from animeditor.gui.app.autosave import default_recovery_dir
from animeditor.gui.app.preferences import Preferences
from animeditor.io.project.load import load_project
from animeditor.io.project.save import dumps_project, save_project

from .editor_fixtures import answer_modal, editor_env, make_window, scene_document  # noqa: F401

pytestmark = pytest.mark.gui


def _saved(tmp_path, name="scene.animproj", document=None):
    doc = document or scene_document()
    path = tmp_path / name
    save_project(doc, path)
    return path


def _edit(window):
    """One undoable change through the outliner (adds a cube)."""
    return window.outliner.add("cube")


def test_broken_file_lists_its_json_paths_and_keeps_the_open_document(make_window, qtbot, tmp_path):
    window = make_window(scene_document())
    _edit(window)
    before = dumps_project(window.document)
    raw = json.loads(_saved(tmp_path).read_text())
    raw["objects"]["ball"]["kind"] = "blob"
    raw["fps"] = "fast"
    broken = tmp_path / "broken.animproj"
    broken.write_text(json.dumps(raw))
    window.file_actions.ask_unsaved = lambda: "discard"
    rows = {}

    def read_and_close(dialog):
        rows["rows"] = dialog.problem_rows()
        dialog.accept()

    seen = answer_modal(qtbot, read_and_close)
    assert window.file_actions.open(str(broken)) is False
    assert seen["dialog"].objectName() == "load_problems_dialog"
    paths = [r[0] for r in rows["rows"]]
    assert "objects.ball.kind" in paths and "fps" in paths
    assert dumps_project(window.document) == before and window.is_dirty()


def test_unsaved_changes_cancel_discard_and_save(make_window, qtbot, tmp_path):
    first = _saved(tmp_path, "first.animproj")
    other = _saved(tmp_path, "other.animproj")
    window = make_window(load_project(first))
    new_id = _edit(window)
    asked = []

    def answer(reply):
        window.file_actions.ask_unsaved = lambda: asked.append(reply) or reply

    answer("cancel")  # Ctrl+N: asked, cancelled, nothing changes
    qtbot.keyClick(window, Qt.Key.Key_N, Qt.KeyboardModifier.ControlModifier)
    assert asked == ["cancel"] and new_id in window.document.objects and window.is_dirty()
    assert window.close() is False and window.isVisible()  # closing is cancelled too

    answer("save")  # opening another project saves this one first
    assert window.file_actions.open(str(other))
    assert new_id in load_project(first).objects
    assert window.document.path == other.resolve() and not window.is_dirty()

    _edit(window)
    answer("discard")
    qtbot.keyClick(window, Qt.Key.Key_N, Qt.KeyboardModifier.ControlModifier)
    assert asked[-1] == "discard" and window.document.path is None and not window.is_dirty()
    assert len(load_project(other).objects) == 3  # discarded changes never reached the file


def test_title_shows_project_name_and_star_when_dirty(make_window, qtbot, tmp_path):
    window = make_window(load_project(_saved(tmp_path, "ballgame.animproj")))
    assert window.windowTitle().startswith("ballgame —")
    _edit(window)
    assert window.windowTitle().startswith("ballgame* —")
    qtbot.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert window.windowTitle().startswith("ballgame —")


def test_save_writes_the_file_and_clears_dirty(make_window, qtbot, tmp_path):
    path = _saved(tmp_path)
    window = make_window(load_project(path))
    new_id = _edit(window)
    qtbot.keyClick(window, Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    assert not window.is_dirty()
    assert new_id in load_project(path).objects


def test_failed_save_shows_error_and_keeps_dirty(make_window, monkeypatch, tmp_path):
    path = _saved(tmp_path)
    original = path.read_bytes()
    window = make_window(load_project(path))
    _edit(window)

    def full_disk(target, data):
        raise OSError(errno.ENOSPC, "No space left on device", str(target))

    monkeypatch.setattr("animeditor.io.project.save.write_atomic", full_disk)
    errors = []
    window.file_actions.show_error = lambda title, text: errors.append(text)
    window.actions_.save.trigger()
    assert errors and "No space left on device" in errors[0]
    assert window.is_dirty() and "*" in window.windowTitle()
    assert path.read_bytes() == original
    assert window.file_actions.save_as(str(tmp_path / "elsewhere.animproj")) is False
    assert window.document.path == path.resolve()  # still pointing at the real project


def test_recovery_after_a_crash(make_window, monkeypatch, tmp_path):
    path = _saved(tmp_path)
    crashed = make_window(load_project(path))
    _edit(crashed)
    crashed.document.set_frame(7)
    assert crashed.autosave.save_now()
    autosaved = dumps_project(crashed.document)
    assert path.read_text() != autosaved  # autosave never writes over the project
    # The crash: the process dies, closeEvent never runs, the recovery file stays.
    crashed.autosave.stop()

    offered = []

    def accept_offer(self, original):
        offered.append(original)
        return True

    from animeditor.gui.app.main_window import MainWindow

    monkeypatch.setattr(MainWindow, "ask_recover", accept_offer)
    window = make_window()
    assert offered == [path.resolve()] and window.recovered
    assert dumps_project(window.document) == autosaved
    assert window.document.path == path.resolve() and window.is_dirty()
    window.file_actions.ask_unsaved = lambda: "discard"
    assert window.close()  # a clean close removes the recovery file
    assert not window.autosave.recovery_available()


def test_declined_recovery_starts_fresh(make_window, monkeypatch):
    first = make_window(scene_document())
    _edit(first)
    first.autosave.save_now()
    from animeditor.gui.app.main_window import MainWindow

    monkeypatch.setattr(MainWindow, "ask_recover", lambda self, original: False)
    window = make_window()
    assert not window.recovered and list(window.document.objects) == ["cube"]


def test_autosave_timer_writes_the_recovery_file(make_window, qtbot, tmp_path):
    path = _saved(tmp_path)
    window = make_window(load_project(path))
    window.apply_preferences(Preferences(autosave_interval_s=0.05))
    assert not window.autosave.recovery_available()
    _edit(window)
    qtbot.waitUntil(window.autosave.recovery_available, timeout=3000)
    assert load_project(window.autosave.recovery_path).objects.keys() == window.document.objects.keys()
    assert len(load_project(path).objects) == 3


def test_settings_and_app_data_are_redirected(editor_env):
    assert QStandardPaths.isTestModeEnabled()
    assert str(default_recovery_dir()).startswith(str(editor_env.tmp))


def test_open_recent_remembers_opened_files(make_window, qtbot, tmp_path):
    a, b = _saved(tmp_path, "a.animproj"), _saved(tmp_path, "b.animproj")
    window = make_window()
    window.file_actions.open(str(a))
    window.file_actions.open(str(b))
    assert window.file_actions.recent_files()[:2] == [str(b.resolve()), str(a.resolve())]
    entries = [act for act in window.actions_.recent_menu.actions() if str(a.resolve()) in act.text()]
    entries[0].trigger()
    assert window.document.path == a.resolve()
    again = make_window(show=False)  # a new window reads the same settings
    assert again.file_actions.recent_files()[0] == str(a.resolve())


def _drop(window, paths):
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(p)) for p in paths])
    pos = QPointF(window.width() / 2, window.height() / 2)
    enter = QDragEnterEvent(pos, Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                            Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, enter)
    accepted = enter.isAccepted()
    drop = QDropEvent(pos, Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                      Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(window, drop)
    return accepted


def test_dropping_a_project_file_opens_it(make_window, qtbot, tmp_path):
    path = _saved(tmp_path, "dropped.animproj")
    window = make_window()
    assert _drop(window, [path])
    qtbot.waitUntil(lambda: window.document.path == path.resolve(), timeout=2000)
    assert set(window.document.objects) == {"ball", "box", "pivot"}
    assert not _drop(window, [tmp_path / "notes.txt"])


def test_dropping_a_mesh_imports_it(make_window, qtbot, tmp_path):
    obj = tmp_path / "tri.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    window = make_window()
    assert _drop(window, [obj])
    qtbot.waitUntil(lambda: "tri" in window.document.objects, timeout=5000)
    asset_id = window.document.objects["tri"].data["mesh"]["asset"]
    assert window.document.assets[asset_id].kind == "mesh"
    assert window.selection.active_object == "tri" and window.is_dirty()


def test_import_image_registers_an_asset(make_window, tmp_path):
    from PySide6.QtGui import QColor, QImage

    image = QImage(8, 4, QImage.Format.Format_RGB32)
    image.fill(QColor("orange"))
    path = tmp_path / "sky.png"
    assert image.save(str(path))
    window = make_window(load_project(_saved(tmp_path)))
    asset_id = window.file_actions.import_image(str(path))
    asset = window.document.assets[asset_id]
    assert asset.kind == "image" and window.document.resolve_asset(asset_id) == path.resolve()
    assert asset.path == "sky.png"  # relative to the project's folder
    errors = []
    window.file_actions.show_error = lambda title, text: errors.append(text)
    (tmp_path / "fake.png").write_text("not an image")
    assert window.file_actions.import_image(str(tmp_path / "fake.png")) is None and errors


def test_preferences_persist_and_set_the_autosave_interval(make_window):
    window = make_window()
    window.apply_preferences(Preferences(autosave_interval_s=300.0, loop_playback=False))
    again = make_window(show=False)
    assert again.autosave.interval_s == 300.0 and again.playback.loop is False


def test_saving_removes_the_recovery_file(make_window, tmp_path):
    path = _saved(tmp_path)
    window = make_window(load_project(path))
    _edit(window)
    assert window.autosave.save_now() and window.autosave.recovery_available()
    assert window.file_actions.save()
    assert not window.autosave.recovery_available()
    assert not window.autosave.save_now()  # clean: nothing to autosave
