"""Actions and clip layers in the editor, driven with real mouse and key events: a click in the
action list makes an action active (the dope sheet's rows change), undo; dragging a strip moves
it, dragging its right end repeats it, its left end trims it, its blend handle sets the blend-in,
each one undo step; Esc cancels a drag; the strip's fields and its keyable influence (I over the
field); Edit Action (tweak) makes the strip's action active; Animation ▸ Cross-fade to… builds two
overlapping strips in one step; new, rename (F2), duplicate, delete, push down."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt, QTimer
from PySide6.QtWidgets import QApplication

from animeditor.core.actions.action import active_action_of
from animeditor.core.actions.strips import strips_of
from animeditor.core.evaluate import evaluate

from .clip_samples import FPS, cross_faded, two_actions
from .editor_fixtures import editor_env, make_window  # noqa: F401

pytestmark = pytest.mark.gui

LEFT = Qt.MouseButton.LeftButton
NO_MOD = Qt.KeyboardModifier.NoModifier


def _click_item(qtbot, tree, item):
    qtbot.mouseClick(tree.viewport(), LEFT, NO_MOD, tree.visualItemRect(item).center())


def _drag(qtbot, widget, start: QPointF, end: QPointF, steps: int = 5, before_release=None):
    a, b = start.toPoint(), end.toPoint()
    qtbot.mousePress(widget, LEFT, NO_MOD, a)
    for i in range(1, steps + 1):
        qtbot.mouseMove(widget, a + (b - a) * (i / steps))
    if before_release is not None:
        before_release()
    qtbot.mouseRelease(widget, LEFT, NO_MOD, b)


def _dope_targets(window) -> set[str]:
    doc = window.document
    out = set()
    for row in window.dope_sheet.view.rows:
        for cid in row.curve_ids:
            if cid in doc.curves:
                out.add(doc.curves[cid].target)
    return out


def _strip(window, name):
    return next(s for s in strips_of(window.document.objects["ball"]) if s.name == name)


@pytest.fixture
def window(make_window, qtbot):
    win = make_window(two_actions())
    win.selection.select_objects(["ball"])
    return win


@pytest.fixture
def clip_window(make_window, qtbot):
    win = make_window(cross_faded())
    win.selection.select_objects(["ball"])
    win.clip_dock.raise_()
    # floating, on screen (Xvfb's screen may be smaller than the window): hover and clicks must land
    win.clip_dock.setFloating(True)
    win.clip_dock.setGeometry(QApplication.primaryScreen().availableGeometry().adjusted(0, 0, 0, 0))
    canvas = win.clip_editor.canvas
    qtbot.waitExposed(canvas)
    canvas.axis.left_frame = -2.0     # frame f at x = GUTTER + (f + 2) * 10 px
    canvas.axis.px_per_frame = 10.0
    canvas.update()
    return win


def test_a_click_on_an_action_makes_it_active_and_the_dope_sheet_shows_its_channels_then_undo(window, qtbot):
    listing = window.action_list
    assert _dope_targets(window) == {"ball/location[0]"}
    assert listing.item_for("walk").font(0).bold() and not listing.item_for("run").font(0).bold()
    steps = window.undo_stack.index()
    _click_item(qtbot, listing.tree, listing.item_for("run"))
    assert active_action_of(window.document.objects["ball"]) == "run"
    assert window.undo_stack.index() == steps + 1           # one step
    assert _dope_targets(window) == {"ball/location[0]", "ball/location[1]"}
    assert set(window.document.curves) == {"run_x", "run_y"}
    assert listing.item_for("run").font(0).bold()            # highlighted as the active one
    assert evaluate(window.document, 1.0).objects["ball"].location[0] == pytest.approx(6.0)
    window.undo_stack.undo()
    assert active_action_of(window.document.objects["ball"]) == "walk"
    assert set(window.document.curves) == {"walk_x"} and _dope_targets(window) == {"ball/location[0]"}
    assert listing.item_for("walk").font(0).bold()


def test_new_rename_with_f2_duplicate_and_delete_actions(window, qtbot):
    listing = window.action_list
    doc = window.document
    # rename "run" in place with F2
    _click_item(qtbot, listing.tree, listing.item_for("run"))
    window.undo_stack.undo()          # the click made it active; only the rename is tested here
    listing.tree.setCurrentItem(listing.item_for("run"))
    listing.tree.setFocus()
    qtbot.keyClick(listing.tree, Qt.Key.Key_F2)
    editor = listing.tree.focusWidget()
    editor.selectAll()
    qtbot.keyClicks(editor, "sprint")
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: doc.actions["run"].name == "sprint", timeout=3000)
    # duplicate copies its channels under new ids, assigned to nothing
    steps = window.undo_stack.index()
    copy = listing.duplicate_current()
    assert window.undo_stack.index() == steps + 1
    assert doc.actions[copy].name.startswith("sprint") and len(doc.actions[copy].stored_curves) == 2
    assert not set(doc.actions[copy].stored_curves) & set(doc.actions["run"].stored_curves)
    # Delete with the list focused deletes the chosen action (the window's Delete)
    listing.tree.setCurrentItem(listing.item_for(copy))
    listing.tree.setFocus()
    qtbot.keyClick(listing.tree, Qt.Key.Key_Delete)
    assert copy not in doc.actions
    window.undo_stack.undo()
    assert copy in doc.actions
    # New on an object playing an action: an empty action made active, one step; undo restores walk
    steps = window.undo_stack.index()
    new = listing.new()
    assert window.undo_stack.index() == steps + 1
    assert active_action_of(doc.objects["ball"]) == new and not doc.curves
    window.undo_stack.undo()
    assert active_action_of(doc.objects["ball"]) == "walk" and set(doc.curves) == {"walk_x"}


def test_push_down_turns_the_active_action_into_a_strip(window, qtbot):
    qtbot.mouseClick(window.action_list.tool_bar.widgetForAction(window.action_list.push_down_action), LEFT)
    doc = window.document
    assert active_action_of(doc.objects["ball"]) is None
    assert [s.action for s in strips_of(doc.objects["ball"])] == ["walk"]
    assert evaluate(doc, 0.5).objects["ball"].location[0] == pytest.approx(1.0)   # the strip plays walk
    window.undo_stack.undo()
    assert active_action_of(doc.objects["ball"]) == "walk" and not strips_of(doc.objects["ball"])


def test_drag_a_strip_to_move_it_then_undo(clip_window, qtbot):
    canvas = clip_window.clip_editor.canvas
    assert _strip(clip_window, "run").start_s == pytest.approx(1.0)
    steps = clip_window.undo_stack.index()
    start = canvas.handle_pos("ball", "run", "body")
    _drag(qtbot, canvas, start, start + QPointF(60, 0))      # six frames right
    assert _strip(clip_window, "run").start_s == pytest.approx(1.0 + 6 / FPS)
    assert clip_window.undo_stack.index() == steps + 1
    assert canvas.selected == ("ball", "run")
    assert clip_window.clip_editor.start.value() == pytest.approx(30.0)   # the field shows it (frames)
    clip_window.undo_stack.undo()
    assert _strip(clip_window, "run").start_s == pytest.approx(1.0)


def test_escape_cancels_a_strip_drag(clip_window, qtbot):
    canvas = clip_window.clip_editor.canvas
    steps = clip_window.undo_stack.index()
    start = canvas.handle_pos("ball", "run", "body")
    canvas.setFocus()
    _drag(qtbot, canvas, start, start + QPointF(80, 0),
          before_release=lambda: qtbot.keyClick(canvas, Qt.Key.Key_Escape))
    assert clip_window.undo_stack.index() == steps and _strip(clip_window, "run").start_s == pytest.approx(1.0)


def test_drag_the_right_end_to_repeat_and_the_left_end_to_trim_then_undo(clip_window, qtbot):
    canvas = clip_window.clip_editor.canvas
    # run: 24 frames from frame 24; its right end 24 frames further makes it play twice
    _drag(qtbot, canvas, canvas.handle_pos("ball", "run", "right"), canvas.handle_pos("ball", "run", "right")
          + QPointF(240, 0))
    assert _strip(clip_window, "run").repeat == pytest.approx(2.0)
    assert clip_window.clip_editor.repeat.value() == pytest.approx(2.0)
    clip_window.undo_stack.undo()
    assert _strip(clip_window, "run").repeat == pytest.approx(1.0)
    # the left end 6 frames right: the action's first 6 frames are trimmed, the end stays
    _drag(qtbot, canvas, canvas.handle_pos("ball", "run", "left"), canvas.handle_pos("ball", "run", "left")
          + QPointF(60, 0))
    run = _strip(clip_window, "run")
    assert run.start_s == pytest.approx(30 / FPS) and run.action_range == pytest.approx((6.0, 24.0))
    clip_window.undo_stack.undo()
    assert _strip(clip_window, "run").action_range is None


def test_drag_the_blend_in_handle(clip_window, qtbot):
    canvas = clip_window.clip_editor.canvas
    assert _strip(clip_window, "run").blend_in_s == pytest.approx(0.5)
    grab = canvas.handle_pos("ball", "run", "blend_in")
    _drag(qtbot, canvas, grab, grab + QPointF(60, 0))
    assert _strip(clip_window, "run").blend_in_s == pytest.approx(0.5 + 6 / FPS)
    clip_window.undo_stack.undo()
    assert _strip(clip_window, "run").blend_in_s == pytest.approx(0.5)


def test_strip_fields_and_influence_keyed_with_i(clip_window, qtbot):
    editor = clip_window.clip_editor
    canvas = editor.canvas
    qtbot.mouseClick(canvas, LEFT, NO_MOD, canvas.handle_pos("ball", "walk", "body").toPoint())
    assert canvas.selected == ("ball", "walk")
    steps = clip_window.undo_stack.index()
    editor.scale.setFocus()
    editor.scale.selectAll()
    qtbot.keyClicks(editor.scale, "2")
    qtbot.keyClick(editor.scale, Qt.Key.Key_Return)
    assert _strip(clip_window, "walk").scale == pytest.approx(2.0)
    assert clip_window.undo_stack.index() == steps + 1
    editor.mode.setCurrentIndex(editor.mode.findData("add"))
    assert _strip(clip_window, "walk").mode == "add"
    # influence: rest value by typing, then I over the field keys it at the playhead
    editor.influence.setFocus()
    editor.influence.selectAll()
    qtbot.keyClicks(editor.influence, "0.25")
    qtbot.keyClick(editor.influence, Qt.Key.Key_Return)
    obj = clip_window.document.objects["ball"]
    assert obj.value("strip_influence")[obj.component_names["strip_influence"].index("walk")] == pytest.approx(0.25)
    canvas.setFocus()
    editor.fields_scroll.ensureWidgetVisible(editor.influence)
    field = editor.influence.lineEdit()
    qtbot.waitUntil(lambda: QApplication.widgetAt(field.mapToGlobal(field.rect().center())) is field, timeout=3000)
    qtbot.mouseMove(field, QPoint(1, 1))      # from beside: Qt drops a move to where the cursor already is
    qtbot.mouseMove(field, field.rect().center())
    before = clip_window.undo_stack.index()
    qtbot.keyClick(canvas, Qt.Key.Key_I)
    found = clip_window.document.curve_for("ball/strip_influence[walk]")
    assert found is not None and len(found[1]) == 1 and found[1].values[0] == pytest.approx(0.25)
    assert clip_window.undo_stack.index() == before + 1
    assert editor.influence.styleSheet()   # tinted: keyed on this frame


def test_edit_action_makes_the_strips_action_active_for_the_dope_sheet(clip_window, qtbot):
    editor = clip_window.clip_editor
    canvas = editor.canvas
    assert active_action_of(clip_window.document.objects["ball"]) is None and _dope_targets(clip_window) == set()
    qtbot.mouseClick(canvas, LEFT, NO_MOD, canvas.handle_pos("ball", "run", "body").toPoint())
    qtbot.mouseClick(editor.edit_button, LEFT)
    assert active_action_of(clip_window.document.objects["ball"]) == "run"
    assert _dope_targets(clip_window) == {"ball/location[0]", "ball/location[1]"}
    assert "active" in editor.strip_label.text()
    clip_window.undo_stack.undo()
    assert active_action_of(clip_window.document.objects["ball"]) is None


def test_cross_fade_from_the_menu_builds_two_overlapping_strips(window, qtbot):
    doc = window.document
    doc.set_time(1.0)
    steps = window.undo_stack.index()

    def fill_dialog():
        dialog = QApplication.activeModalWidget()
        assert dialog is not None and dialog.objectName() == "cross_fade_dialog"
        assert dialog.duration.value() == pytest.approx(0.5) and dialog.at.value() == pytest.approx(24.0)
        assert dialog.action.currentData() == "run"
        dialog.duration.setFocus()
        dialog.duration.selectAll()
        qtbot.keyClicks(dialog.duration, "0.25")
        qtbot.keyClick(dialog.duration, Qt.Key.Key_Return)   # Enter accepts

    QTimer.singleShot(100, fill_dialog)
    qtbot.keyClick(window, Qt.Key.Key_F, Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    strips = strips_of(doc.objects["ball"])
    assert [s.action for s in strips] == ["walk", "run"]
    walk, run = strips
    assert run.start_s == pytest.approx(1.0) and run.blend_in_s == pytest.approx(0.25)
    assert walk.blend_out_s == pytest.approx(0.25)
    # they overlap over the fade: walk lasts until 1.25 s
    assert walk.start_s + walk.repeat * 1.0 == pytest.approx(1.25)
    assert window.undo_stack.index() == steps + 1
    assert window.clip_editor.canvas.selected == ("ball", run.name)
    window.undo_stack.undo()
    assert not strips_of(doc.objects["ball"]) and active_action_of(doc.objects["ball"]) == "walk"


def test_the_shortcuts_help_lists_the_clip_keys(window):
    rows = window.actions_.shortcut_rows()   # generated from the key-binding tables (gui.keymap)
    clips = [(label, keys) for editor, label, keys in rows if editor == "Actions and Clip Editor"]
    assert ("Cross-fade the selected object to another action", "Ctrl+Shift+F") in clips
    assert ("Rename the chosen action (action list)", "F2") in clips
    assert window.actions_.cross_fade.shortcuts()[0].toString() == "Ctrl+Shift+F"
    assert window.editor_context.key_bindings["clips"]["cross_fade"] == "Ctrl+Shift+F"


def test_delete_with_the_clip_editor_focused_deletes_the_chosen_strip_and_a_new_document_empties_both(
        clip_window, qtbot):
    canvas = clip_window.clip_editor.canvas
    clip_window.clip_dock.activateWindow()        # floating: its own window (the main window's shortcuts work in it)
    qtbot.waitUntil(clip_window.clip_dock.isActiveWindow, timeout=3000)
    qtbot.mouseClick(canvas, LEFT, NO_MOD, canvas.handle_pos("ball", "walk", "body").toPoint())
    assert canvas.hasFocus() and canvas.selected == ("ball", "walk")
    qtbot.keyClick(canvas, Qt.Key.Key_Delete)
    assert [s.name for s in strips_of(clip_window.document.objects["ball"])] == ["run"]
    clip_window.undo_stack.undo()
    assert [s.name for s in strips_of(clip_window.document.objects["ball"])] == ["walk", "run"]
    clip_window.set_document(two_actions())
    assert canvas.selected is None and [r.object_id for r in canvas.rows] == ["ball"]
    assert clip_window.action_list.tree.topLevelItemCount() == 2
