"""Files and safety: broken files, the unsaved-changes prompt, failed saves, autosave and recovery,
recent files and drag & drop — driven through the window's own keys, menus and events."""

import errno
import json
import os
from pathlib import Path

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

    def full_disk(target, data, **kwargs):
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


# ---------------------------------------------------------------------- every failure of opening is said, nothing changes
def _state(window):
    """What must not change when opening fails: the document object, its revision and contents, the undo stack."""
    doc, stack = window.document, window.undo_stack
    return doc, doc.revision, dumps_project(doc), stack.count(), stack.index(), stack.isClean()


def _pick_in_open_dialog(monkeypatch, path):
    from PySide6.QtWidgets import QFileDialog

    monkeypatch.setattr(QFileDialog, "getOpenFileName", staticmethod(lambda *a, **k: (str(path), "")))


def _dirty_window(make_window):
    window = make_window(scene_document())
    _edit(window)
    window.file_actions.ask_unsaved = lambda: "discard"
    return window


def _record_errors(window):
    shown = []
    window.file_actions.show_error = lambda title, text, details=None: shown.append((title, text, details))
    return shown


def test_file_open_of_a_broken_project_shows_its_problems(make_window, monkeypatch, qtbot, tmp_path):
    window = _dirty_window(make_window)
    before = _state(window)
    broken = tmp_path / "broken.animproj"
    broken.write_text('{"format": "animeditor", "fps": ')
    _pick_in_open_dialog(monkeypatch, broken)
    seen = answer_modal(qtbot, lambda dialog: dialog.accept())
    window.actions_.open.trigger()  # File ▸ Open…
    assert seen["dialog"].objectName() == "load_problems_dialog"
    assert _state(window) == before


def test_file_open_of_a_folder_is_a_problem_not_a_crash(make_window, monkeypatch, qtbot, tmp_path):
    window = _dirty_window(make_window)
    before = _state(window)
    folder = tmp_path / "looks_like.animproj"
    folder.mkdir()
    _pick_in_open_dialog(monkeypatch, folder)
    rows = {}

    def read(dialog):
        rows["rows"] = dialog.problem_rows()
        dialog.accept()

    seen = answer_modal(qtbot, read)
    window.actions_.open.trigger()
    assert seen["dialog"].objectName() == "load_problems_dialog"
    assert rows["rows"][0][0] == "(file)" and "not a file" in rows["rows"][0][2]
    assert _state(window) == before


def test_an_unexpected_loader_error_is_an_error_dialog_with_the_traceback(make_window, monkeypatch, qtbot, qapp,
                                                                          tmp_path):
    from PySide6.QtWidgets import QMessageBox, QTextEdit

    from animeditor.gui.app.launch import apply_dark_theme

    apply_dark_theme(qapp)
    window = _dirty_window(make_window)
    before = _state(window)
    path = _saved(tmp_path, "fine.animproj")

    def surprise(path, **kwargs):
        raise TypeError("'NoneType' object is not subscriptable")

    monkeypatch.setattr("animeditor.io.project.load.load_project", surprise)
    _pick_in_open_dialog(monkeypatch, path)
    seen = {}

    def read(box):
        seen["text"], seen["details"] = box.text(), box.detailedText()
        details = [b for b in box.buttons() if box.buttonRole(b) == QMessageBox.ButtonRole.ActionRole]
        details[0].click()
        qtbot.waitUntil(lambda: box.findChild(QTextEdit).isVisible(), timeout=2000)
        seen["shot"] = box.grab()
        box.done(0)

    modal = answer_modal(qtbot, read)
    window.actions_.open.trigger()
    assert modal["dialog"].objectName() == "error_dialog"
    assert seen["text"].startswith(f"Could not open {path}: unexpected TypeError: 'NoneType' object is not subscriptable.")
    assert "the document you had open is still open" in seen["text"]
    assert seen["details"].startswith("Traceback") and "in surprise" in seen["details"]
    folder = os.environ.get("ANIMEDITOR_SHOT_DIR")
    assert seen["shot"].save(str(Path(folder) / "open_error_dialog.png" if folder else tmp_path / "open_error.png"))
    assert seen["shot"].width() >= 500
    assert _state(window) == before
    assert window.file_actions.recent_files() == []  # a file that did not open is not a recent file


def test_open_recent_and_drop_of_broken_files_keep_the_document(make_window, monkeypatch, qtbot, tmp_path):
    good = _saved(tmp_path, "recent.animproj")
    window = _dirty_window(make_window)
    window.file_actions.remember(str(good))
    good.unlink()  # gone since it was opened
    before = _state(window)
    shown = []
    window.file_actions.show_load_problems = lambda path, problems, note="": shown.append((path, problems))
    entry = [a for a in window.actions_.recent_menu.actions() if str(good.resolve()) in a.text()][0]
    entry.trigger()  # File ▸ Open Recent ▸ recent.animproj
    assert shown and "No such file" in shown[0][1][0].found
    assert _state(window) == before

    monkeypatch.setattr("animeditor.io.project.load.load_project",
                        lambda path, **kw: (_ for _ in ()).throw(RecursionError("maximum recursion depth exceeded")))
    errors = _record_errors(window)
    dropped = _saved(tmp_path, "dropped.animproj")
    assert _drop(window, [dropped])
    qtbot.waitUntil(lambda: bool(errors), timeout=3000)
    title, text, details = errors[0]
    assert title == "Could not open project" and str(dropped) in text and "unexpected RecursionError" in text
    assert "Traceback" in details
    assert _state(window) == before


def test_dropped_files_that_fail_to_import_are_said_and_the_others_still_go_in(make_window, monkeypatch, qtbot,
                                                                               tmp_path):
    window = _dirty_window(make_window)
    errors = _record_errors(window)
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nf 1 2 3\n")
    good = tmp_path / "tri.obj"
    good.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    before = _state(window)
    assert _drop(window, [bad])
    qtbot.waitUntil(lambda: bool(errors), timeout=5000)
    assert errors[0][0] == "Could not import mesh" and "bad.obj" in errors[0][1] and errors[0][2] is None
    assert _state(window) == before

    import animeditor.gui.app.file_actions as file_actions

    real = file_actions.add_mesh_object
    calls = []

    def first_call_breaks(ctx, path):
        calls.append(path)
        if len(calls) == 1:
            raise RuntimeError("the outliner was busy")
        return real(ctx, path)

    monkeypatch.setattr(file_actions, "add_mesh_object", first_call_breaks)
    second = tmp_path / "tri_b.obj"
    second.write_text(good.read_text())
    assert _drop(window, [good, second])
    qtbot.waitUntil(lambda: len(errors) == 2 and "tri_b" in window.document.objects, timeout=5000)
    assert "unexpected RuntimeError: the outliner was busy" in errors[1][1] and "Traceback" in errors[1][2]
    assert "tri" not in window.document.objects and window.undo_stack.count() == before[3] + 1


def test_imports_that_raise_leave_the_document_as_it_was(make_window, monkeypatch, tmp_path):
    from PySide6.QtWidgets import QFileDialog

    window = _dirty_window(make_window)
    errors = _record_errors(window)
    before = _state(window)
    mesh = tmp_path / "m.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")

    monkeypatch.setattr("animeditor.io.media.morph_import.morph_import_patch",
                        lambda doc, paths: (_ for _ in ()).throw(IndexError("index 3 is out of bounds")))
    monkeypatch.setattr(QFileDialog, "getOpenFileNames", staticmethod(lambda *a, **k: ([str(mesh)], "")))
    window.actions_.import_morph.trigger()  # File ▸ Import Morph…
    assert errors[-1][0] == "Could not import morph" and "unexpected IndexError" in errors[-1][1]
    assert "Nothing was added." in errors[-1][1] and errors[-1][2].startswith("Traceback")

    def no_permission(window, paths):
        raise PermissionError(13, "Permission denied", "/somewhere/.atlas.tmp")

    monkeypatch.setattr("animeditor.gui.app.file_actions.import_flipbook_into", no_permission)
    assert window.file_actions.import_image_sequence([str(tmp_path / "fire_001.png")]) is None
    assert errors[-1][1].startswith(f"Cannot import {tmp_path / 'fire_001.png'}: Permission denied.")
    assert ".tmp" not in errors[-1][1] and errors[-1][2] is None  # the user's file, not a temporary one

    from animeditor.gui.app.gltf_actions import import_gltf_dialog

    monkeypatch.setattr("animeditor.io.gltf.importer.import_gltf_project",
                        lambda source, project: (_ for _ in ()).throw(AttributeError("no 'nodes'")))
    assert not import_gltf_dialog(window, str(tmp_path / "a.glb"), str(tmp_path / "a.animproj"))
    assert errors[-1][0] == "glTF import failed" and "unexpected AttributeError: no 'nodes'" in errors[-1][1]
    assert _state(window) == before


def test_a_view_that_cannot_take_the_opened_project_keeps_the_old_one(make_window, monkeypatch, tmp_path):
    window = _dirty_window(make_window)
    errors = _record_errors(window)
    old = window.document
    path = _saved(tmp_path, "other.animproj")
    real = window.outliner.set_document

    def picky(document):
        if document is not old:
            raise ValueError("cannot show this one")
        real(document)

    monkeypatch.setattr(window.outliner, "set_document", picky)
    assert window.file_actions.open(str(path)) is False
    assert window.document is old and window.is_dirty() and "*" in window.windowTitle()
    assert "unexpected ValueError: cannot show this one" in errors[0][1]


def test_a_recovery_file_that_cannot_be_opened_is_said_and_kept(make_window, monkeypatch, tmp_path):
    crashed = make_window(scene_document())
    _edit(crashed)
    assert crashed.autosave.save_now()
    autosaved = crashed.autosave.recovery_path.read_text()
    crashed.autosave.stop()

    from animeditor.gui.app.autosave import Autosave
    from animeditor.gui.app.file_actions import FileActions
    from animeditor.gui.app.main_window import MainWindow

    monkeypatch.setattr(MainWindow, "ask_recover", lambda self, original: True)
    monkeypatch.setattr(Autosave, "load_recovery", lambda self: (_ for _ in ()).throw(KeyError("objects")))
    errors = []
    monkeypatch.setattr(FileActions, "show_error",
                        lambda self, title, text, details=None: errors.append((title, text, details)))
    window = make_window()
    assert not window.recovered and list(window.document.objects) == ["cube"]
    title, text, details = errors[0]
    assert title == "Could not recover" and "unexpected KeyError" in text and "Traceback" in details
    kept = window.autosave.recovery_dir / "recovery-unopened-1.animproj"
    assert f"kept as {kept}" in text and kept.read_text() == autosaved
    window.close()  # a clean close deletes recovery.animproj, not the copy set aside
    assert kept.read_text() == autosaved


def _project_with_an_outside_image(tmp_path):
    from PySide6.QtGui import QColor, QImage

    (tmp_path / "outside").mkdir()
    image = QImage(4, 4, QImage.Format.Format_RGB32)
    image.fill(QColor("teal"))
    assert image.save(str(tmp_path / "outside" / "sky.png"))
    (tmp_path / "proj").mkdir()
    path = _saved(tmp_path / "proj", "scene.animproj")
    raw = json.loads(path.read_text())
    raw["assets"]["sky"] = {"kind": "image", "path": "../outside/sky.png"}
    path.write_text(json.dumps(raw))
    return path


def test_a_project_with_an_outside_asset_opens_and_says_so_once(make_window, monkeypatch, qtbot, qapp, tmp_path):
    from animeditor.gui.app.launch import apply_dark_theme

    apply_dark_theme(qapp)
    path = _project_with_an_outside_image(tmp_path)
    window = make_window()
    _pick_in_open_dialog(monkeypatch, path)
    window.actions_.open.trigger()
    assert window.document.path == path.resolve() and "sky" in window.document.assets
    assert QApplication.activeModalWidget() is None  # no "could not open" dialog, nothing to click away
    button = window.file_actions.warnings_button
    assert button is not None and button.isVisible() and button.text() == "1 warning"
    message = window.statusBar().currentMessage()
    assert message == "Opened scene.animproj with 1 warning: assets.sky.path is not a file inside the project's folder"

    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    dialog = window.file_actions.warnings_dialog
    qtbot.waitUntil(dialog.isVisible, timeout=2000)
    assert dialog.objectName() == "load_warnings_dialog" and not dialog.isModal()
    from PySide6.QtWidgets import QLabel

    words = " ".join([label.text() for label in dialog.findChildren(QLabel)] + [dialog.text.toPlainText()])
    assert "could not" not in words.lower() and "is open" in words
    lines = dialog.warning_lines()
    assert len(lines) == 1 and lines[0].startswith("assets.sky.path: '../outside/sky.png'")
    assert "outside the project's folder" in dialog.text.toPlainText()
    qtbot.wait(50)
    folder = Path(os.environ.get("ANIMEDITOR_SHOT_DIR") or tmp_path)
    assert dialog.grab().save(str(folder / "load_warnings_dialog.png"))
    assert window.grab().save(str(folder / "window_with_load_warnings.png"))
    dialog.close()

    window.file_actions.open(str(_saved(tmp_path, "clean.animproj")))  # a project without warnings
    assert not button.isVisible()


def test_save_as_into_a_missing_folder_says_so_in_a_sentence(make_window, monkeypatch, qtbot, qapp, tmp_path):
    import shutil

    from PySide6.QtWidgets import QFileDialog

    from animeditor.gui.app.launch import apply_dark_theme

    apply_dark_theme(qapp)
    (tmp_path / "work").mkdir()
    path = _saved(tmp_path / "work")
    window = make_window(load_project(path))
    _edit(window)
    missing = tmp_path / "gone"
    target = missing / "copy.animproj"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(lambda *a, **k: (str(target), "")))
    seen = {}

    def read(box):
        seen["title"], seen["text"] = box.windowTitle(), box.text()
        seen["shot"] = box.grab()
        box.done(0)

    answer_modal(qtbot, read)
    window.actions_.save_as.trigger()  # File ▸ Save As…
    assert seen["title"] == "Could not save"
    assert seen["text"] == (f"Cannot save {target}: the folder {missing} does not exist.\n\n"
                            "Nothing was written; your changes are still open and unsaved.")
    folder = Path(os.environ.get("ANIMEDITOR_SHOT_DIR") or tmp_path)
    assert seen["shot"].save(str(folder / "save_error_dialog.png"))
    assert window.is_dirty() and "*" in window.windowTitle()
    assert window.document.path == path.resolve() and not missing.exists()

    shutil.rmtree(tmp_path / "work")  # the project's own folder went away: Ctrl+S says so the same way
    errors = _record_errors(window)
    qtbot.keyClick(window, Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    assert errors == [("Could not save", f"Cannot save {path.resolve()}: the folder {path.parent.resolve()} does not "
                       "exist.\n\nNothing was written; your changes are still open and unsaved.", None)]
    assert window.is_dirty() and window.document.path == path.resolve()
