"""Keys go to the editor under the mouse (gui.app.key_router), whatever has focus; the binding tables
label the menus and generate Help ▸ Keyboard Shortcuts. Real key and mouse events under Xvfb."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QKeySequence
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QComboBox, QLineEdit, QMenu

from animeditor.core.document import Document
from animeditor.gui import keymap
from animeditor.gui.app.key_router import is_text_editing
from animeditor.gui.app.shortcuts_help import ShortcutsDialog, table_rows
from animeditor.io.project.load import load_project

from .editor_fixtures import editor_env, make_window, scene_document  # noqa: F401

SHOWCASE = Path(__file__).resolve().parents[2] / "examples" / "showcase.animproj"


def _hover(qtbot, widget, pos: QPoint | None = None) -> None:
    QTest.mouseMove(widget, pos if pos is not None else widget.rect().center())
    qtbot.wait(20)


def _press(qtbot, key, modifier=Qt.KeyboardModifier.NoModifier) -> None:
    """A key press as the keyboard makes it: to the focus widget (or the window when none has focus)."""
    target = QApplication.focusWidget() or QApplication.activeWindow()
    qtbot.keyClick(target, key, modifier)


@pytest.fixture
def showcase_window(make_window):
    window = make_window(load_project(SHOWCASE))
    window.dope_sheet_dock.raise_()
    return window


def test_home_over_the_viewport_frames_the_viewport_while_focus_is_in_the_dope_sheet(showcase_window, qtbot):
    w = showcase_window
    w.dope_sheet.canvas.setFocus()
    qtbot.waitUntil(lambda: w.dope_sheet.canvas.hasFocus())
    span_before = (w.dope_sheet.canvas.view.axis.px_per_frame)
    w.viewport.set_camera(w.viewport.camera.dolly(3.0))
    far = w.viewport.camera
    _hover(qtbot, w.viewport)
    _press(qtbot, Qt.Key.Key_Home)
    assert w.key_router.last_route == ("viewport", "frame_all")
    assert w.viewport.camera != far
    assert w.dope_sheet.canvas.view.axis.px_per_frame == span_before   # the focused editor did nothing


def test_home_over_the_curve_editor_frames_the_curves_while_focus_is_in_its_channel_list(showcase_window, qtbot):
    w = showcase_window
    w.curve_editor_dock.raise_()
    editor = w.curve_editor
    qtbot.waitUntil(lambda: editor.isVisible())
    w.selection.select_objects(["ball"] if "ball" in w.document.objects else [next(iter(w.document.objects))])
    from PySide6.QtWidgets import QListWidget

    channel_list = editor.findChildren(QListWidget)
    assert channel_list, "the curve editor has a channel list"
    channel_list[0].setFocus()
    qtbot.waitUntil(lambda: channel_list[0].hasFocus())
    camera = w.viewport.camera
    plot = editor.plot
    plot.getViewBox().setRange(xRange=(500.0, 501.0), yRange=(500.0, 501.0), padding=0)
    _hover(qtbot, plot)
    _press(qtbot, Qt.Key.Key_Home)
    assert w.key_router.last_route == ("curve_editor", "frame_all")
    (x0, x1), _ = plot.getViewBox().viewRange()
    assert x0 < 500.0 / w.document.fps or x1 > 501.0   # reframed onto the curves
    assert w.viewport.camera == camera                  # not the viewport


def test_space_and_I_over_the_viewport_after_typing_into_a_field(make_window, qtbot):
    w = make_window(scene_document())
    w.selection.select_objects([next(iter(w.document.objects))])
    field = next(f for f in w.properties.findChildren(QLineEdit) if f.isVisible() and f.isEnabled())
    QTest.mouseDClick(field, Qt.MouseButton.LeftButton, pos=field.rect().center())
    field.setFocus()
    qtbot.waitUntil(field.hasFocus)
    steps = w.undo_stack.count()
    if field.isReadOnly():   # a number field: typing a digit starts the edit
        qtbot.keyClick(field, Qt.Key.Key_2)
    field.selectAll()
    qtbot.keyClicks(field, "2")
    assert is_text_editing(QApplication.focusWidget())
    _hover(qtbot, w.viewport)
    qtbot.keyClick(field, Qt.Key.Key_I)      # still typing: the field keeps its keys
    assert w.undo_stack.count() == steps
    qtbot.keyClick(field, Qt.Key.Key_Return)  # the edit ends, focus leaves the field
    assert not field.hasFocus()
    edited = w.undo_stack.count()
    assert edited == steps + 1
    _press(qtbot, Qt.Key.Key_I)
    assert w.key_router.last_route == ("window", "insert_key")
    assert w.undo_stack.count() == edited + 1
    _press(qtbot, Qt.Key.Key_Space)
    assert w.playback.playing
    _press(qtbot, Qt.Key.Key_Space)
    assert not w.playback.playing


def test_ctrl_z_after_a_field_edit_undoes_it(make_window, qtbot):
    w = make_window(scene_document())
    oid = next(iter(w.document.objects))
    w.selection.select_objects([oid])
    field = next(f for f in w.properties.findChildren(QLineEdit) if f.isVisible() and f.isEnabled())
    before = dict(w.document.objects[oid].properties)
    field.setFocus()
    qtbot.waitUntil(field.hasFocus)
    if field.isReadOnly():
        qtbot.keyClick(field, Qt.Key.Key_Return)   # Enter starts typing in a number field
    field.selectAll()
    qtbot.keyClicks(field, "3")
    qtbot.keyClick(field, Qt.Key.Key_Return)
    steps = w.undo_stack.index()
    assert steps >= 1 and not field.hasFocus()
    _hover(qtbot, w.properties)
    _press(qtbot, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert w.undo_stack.index() == steps - 1
    assert dict(w.document.objects[oid].properties) == before


def test_keys_over_the_outliner_go_to_it_whatever_has_focus(make_window, qtbot):
    w = make_window(scene_document())
    ids = list(w.document.objects)
    w.viewport.setFocus()
    qtbot.waitUntil(w.viewport.hasFocus)
    _hover(qtbot, w.outliner.tree.viewport())
    _press(qtbot, Qt.Key.Key_A)
    assert w.key_router.last_route == ("outliner", "select_all")
    assert set(w.selection.objects) == set(ids)
    _press(qtbot, Qt.Key.Key_A, Qt.KeyboardModifier.AltModifier)
    assert not w.selection.objects
    w.selection.select_objects([ids[0]])
    _press(qtbot, Qt.Key.Key_X)
    assert ids[0] not in w.document.objects and len(w.document.objects) == len(ids) - 1


def test_x_over_the_viewport_deletes_objects_while_focus_is_in_the_outliner(make_window, qtbot):
    w = make_window(scene_document())
    ids = list(w.document.objects)
    w.outliner.tree.setFocus()
    w.selection.select_objects([ids[1]])
    _hover(qtbot, w.viewport)
    _press(qtbot, Qt.Key.Key_X)
    assert w.key_router.last_route == ("viewport", "delete")
    assert ids[1] not in w.document.objects


def test_a_combo_box_with_focus_does_not_keep_the_keys(make_window, qtbot):
    w = make_window(scene_document())
    w.selection.select_objects([next(iter(w.document.objects))])
    combos = [c for c in w.properties.findChildren(QComboBox) if c.isVisible()]
    assert combos
    combos[0].setFocus()
    qtbot.waitUntil(combos[0].hasFocus)
    _hover(qtbot, w.viewport)
    _press(qtbot, Qt.Key.Key_Space)
    assert w.playback.playing
    w.playback.pause()


def test_without_a_mouse_move_keys_keep_qts_behaviour(make_window, qtbot):
    # A window shown under a still pointer has had no mouse move: the focus widget and the window's
    # shortcuts take the keys, as before the router.
    w = make_window(scene_document())
    assert w.key_router.widget_under_mouse() is None
    w.viewport.setFocus()
    qtbot.waitUntil(w.viewport.hasFocus)
    far = w.viewport.camera.dolly(3.0)
    w.viewport.set_camera(far)
    qtbot.keyClick(w.viewport, Qt.Key.Key_Home)   # View ▸ Frame All's key while the viewport has focus
    assert w.viewport.camera != far


def test_the_shortcuts_dialog_lists_every_binding_of_every_table_and_searches(make_window, qtbot):
    w = make_window(Document())
    tables = keymap.tables()
    names = {t.editor for t in tables}
    assert {"window", "viewport", "outliner", "dope_sheet", "curve_editor", "clips", "inspector"} <= names
    dialog = ShortcutsDialog(w)
    qtbot.addWidget(dialog)
    expected = [(t.title, b.label, t.shortcut_text(b.command)) for t in tables for b in t]
    assert dialog.visible_rows() == expected == table_rows()
    assert len(dialog.groups) == len(tables)
    assert [g.childCount() for g in dialog.groups] == [len(t) for t in tables]
    qtbot.keyClicks(dialog.search, "frame all")
    shown = dialog.visible_rows()
    assert shown and all("frame all" in label.lower() for _e, label, _k in shown)
    assert {e for e, _l, _k in shown} >= {"3D Viewport", "Dope Sheet", "Curve Editor"}
    dialog.search.clear()
    qtbot.keyClicks(dialog.search, "ctrl+z")
    assert [(label, keys) for _e, label, keys in dialog.visible_rows()] == [("Undo", "Ctrl+Z")]
    dialog.search.clear()
    assert dialog.visible_rows() == expected


def test_help_menu_opens_the_generated_dialog(make_window, qtbot, monkeypatch):
    w = make_window(Document())
    monkeypatch.setattr(ShortcutsDialog, "exec", lambda self: 0)
    w.actions_.shortcuts.trigger()
    assert w.actions_.shortcuts_dialog.visible_rows() == table_rows()


def test_menu_shortcut_labels_are_the_tables_keys(make_window):
    w = make_window(Document())
    bound = []
    for menu in w.menuBar().findChildren(QMenu):
        for action in menu.actions():
            if action.menu() is None and action.shortcuts():
                bound.append(action)
    assert bound
    by_keys = {}
    for table in keymap.tables():
        for b in table:
            by_keys.setdefault(tuple(QKeySequence(k).toString() for k in b.keys), []).append((table.editor, b.command))
    for action in bound:
        keys = tuple(s.toString() for s in action.shortcuts())
        assert keys in by_keys, f"{action.text()}: {keys} is in no binding table"
    window_table = keymap.table("window")
    for command, action in w.actions_.window_commands.items():
        assert action.shortcuts() == window_table.sequences(command)
    assert w.actions_.frame_all.shortcuts() == keymap.table("viewport").sequences("frame_all")
    assert w.actions_.cross_fade.shortcuts() == keymap.table("clips").sequences("cross_fade")
    assert w.actions_.undo.shortcuts() == window_table.sequences("undo")


# ----------------------------------------------------------------------------- words a person reads
def _ball_x_keys(doc):
    cid = next(c for c, curve in doc.curves.items() if curve.target == "ball/location[0]")
    return cid, [(cid, k) for k in doc.curves[cid].key_ids]


def test_copy_paste_delete_say_what_they_did_and_undo_of_delete_reselects(showcase_window, qtbot):
    w = showcase_window
    doc = w.document
    cid, keys = _ball_x_keys(doc)
    w.selection.select_keys(keys[:2])
    w.actions_.copy.trigger()
    assert w.statusBar().currentMessage() == "Copied 2 keys of Ball · Location X"
    doc.set_time(doc.time_s + 200.0 / doc.fps)   # past the last key: pasting adds keys
    w.actions_.paste.trigger()
    message = w.statusBar().currentMessage()
    assert message.startswith("Pasted 2 keys on Ball · Location X at frame "), message
    assert w.undo_stack.text(w.undo_stack.index() - 1) == "Paste 2 Keys · Ball · Location X"
    keys = [(cid, k) for k in doc.curves[cid].key_ids]    # the two and the two pasted
    assert len(keys) == 4
    w.selection.select_keys(keys[:3])
    n_before = len(doc.curves[cid])
    w.actions_.delete_key.trigger()
    assert w.statusBar().currentMessage() == "Deleted 3 keys on Ball · Location X"
    assert w.undo_stack.undoText() == "Delete 3 Keys · Ball · Location X"
    assert len(doc.curves[cid]) == n_before - 3 and not w.selection.keys
    w.undo_stack.undo()
    assert len(doc.curves[cid]) == n_before
    assert set(w.selection.keys) == set(keys[:3])          # the deleted keys come back selected
    w.undo_stack.redo()
    assert not w.selection.keys


def test_undo_entries_and_messages_never_show_target_paths(showcase_window, qtbot):
    import re

    w = showcase_window
    doc = w.document
    _cid, keys = _ball_x_keys(doc)
    w.selection.select_objects(["ball"])
    w.actions_.insert_key.trigger()
    w.selection.select_keys(keys[:1])
    w.actions_.copy.trigger()
    w.actions_.paste.trigger()
    w.actions_.delete_key.trigger()
    texts = [w.undo_stack.text(i) for i in range(w.undo_stack.count())] + [w.statusBar().currentMessage()]
    path = re.compile(r"\w+/\w+|\w+\[\d+\]")
    assert texts and not [t for t in texts if path.search(t)], texts
    assert any("Ball ·" in t for t in texts)
