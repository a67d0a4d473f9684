"""The curve editor in an animator's hands (issue 17), with real key and mouse events:
G / S / R with X / Y constraints and typed amounts, the live readout, Escape and the right button
cancelling, one undo step each; the editor following the selection and framing it; channel names
elided with the full name in a tooltip; the mute / lock / hide / solo toggles; H / Shift+H / Alt+H;
the playhead moving without rebuilding the curves."""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QUndoStack

from animeditor.core import vocabulary as V
from animeditor.core.curves import edits
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui.curve_editor.bindings import TABLE
from animeditor.gui.curve_editor.curve_editor import CurveEditor
from animeditor.gui.curve_editor.rotate import RotateHandles
from animeditor.gui.selection import Selection
from animeditor.io.project.save import dumps_project

pytestmark = pytest.mark.gui

from .editor_fixtures import editor_env, make_window  # noqa: E402,F401

FPS = 24.0
Left, Right = Qt.MouseButton.LeftButton, Qt.MouseButton.RightButton
NoMod = Qt.KeyboardModifier.NoModifier


@pytest.fixture(autouse=True)
def every_mouse_move():
    old = pg.getConfigOption("mouseRateLimit")
    pg.setConfigOption("mouseRateLimit", -1)
    yield
    pg.setConfigOption("mouseRateLimit", old)


def k(frame, value, kid, **kw):
    return Key(kid, frame / FPS, value, **kw)


def make_document() -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=48)
    doc.apply_patch({("objects", "ball"): SceneObject(name="Ball"),
                     ("objects", "plane"): SceneObject(name="Airplane with a rather long name (Euler XYZ)")})
    doc.apply_patch({
        ("curves", "bx"): Curve.from_keys("ball/location[0]", [k(0, 0.0, "a"), k(24, 1.0, "b"), k(48, 0.25, "c")]),
        ("curves", "by"): Curve.from_keys("ball/location[1]", [k(0, -0.5, "a"), k(24, 0.5, "b"), k(48, -0.5, "c")]),
        ("curves", "px"): Curve.from_keys("plane/location[0]", [k(0, 100.0, "a"), k(30, 180.0, "b")]),
        ("curves", "pr"): Curve.from_keys("plane/rotation_euler[0]", [k(0, 0.0, "a"), k(30, math.radians(40), "b")]),
    })
    return doc


@pytest.fixture
def editor(qtbot):
    doc, stack, sel = make_document(), QUndoStack(), Selection()
    widget = CurveEditor(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(1000, 520)
    widget.show()
    qtbot.waitExposed(widget)
    sel.select_objects(["ball"])
    widget.view_box.setRange(xRange=(-4, 52), yRange=(-1.0, 1.5), padding=0)
    widget.plot.setFocus()
    return widget, doc, stack, sel


def press(qtbot, widget, *keys):
    for key in keys:
        qtbot.keyClick(widget.plot, key)


def start_at(qtbot, widget, frame=30.0, value=0.9):
    """Put the mouse over the plot (where G / S / R start)."""
    pos = widget.plot_pos(frame, value)
    qtbot.mouseMove(widget.plot.viewport(), pos)
    return pos


def values(doc, cid):
    return doc.curves[cid].values.tolist()


def frames(doc, cid):
    return list(np.round(doc.curves[cid].times * FPS, 9))


def test_g_y_typed_moves_values_by_exactly_that_one_undo_step(editor, qtbot):
    widget, doc, stack, sel = editor
    before = dumps_project(doc)
    old_bx, old_by = values(doc, "bx"), values(doc, "by")
    sel.select_keys([("bx", "b"), ("by", "a"), ("by", "b")])
    start_at(qtbot, widget)
    press(qtbot, widget, Qt.Key.Key_G)
    assert widget.tool.modal() and widget.readout.isVisible()
    qtbot.mouseMove(widget.plot.viewport(), widget.plot_pos(36.0, 0.2))   # the mouse moved: typed wins
    press(qtbot, widget, Qt.Key.Key_Y, Qt.Key.Key_0, Qt.Key.Key_Period, Qt.Key.Key_5)
    text = widget.readout.text()
    assert "Δv +0.5" in text and "Δt +0 frames" in text and "typed 0.5" in text and "value (Y)" in text
    assert stack.count() == 0 and doc.curves["bx"].values.tolist() == old_bx   # a preview only
    press(qtbot, widget, Qt.Key.Key_Return)
    assert not widget.tool.modal() and not widget.readout.isVisible()
    assert values(doc, "bx") == [old_bx[0], old_bx[1] + 0.5, old_bx[2]]
    assert values(doc, "by") == [old_by[0] + 0.5, old_by[1] + 0.5, old_by[2]]
    assert frames(doc, "bx") == [0, 24, 48] and frames(doc, "by") == [0, 24, 48]
    assert stack.count() == 1
    stack.undo()
    assert dumps_project(doc) == before


def test_g_x_typed_moves_by_frames_and_minus_and_backspace_edit_the_amount(editor, qtbot):
    widget, doc, stack, sel = editor
    sel.select_keys([("bx", "b")])
    old = values(doc, "bx")
    start_at(qtbot, widget)
    press(qtbot, widget, Qt.Key.Key_G, Qt.Key.Key_X, Qt.Key.Key_1, Qt.Key.Key_7, Qt.Key.Key_Backspace,
          Qt.Key.Key_0, Qt.Key.Key_Minus)
    assert "Δt -10 frames" in widget.readout.text()
    press(qtbot, widget, Qt.Key.Key_Minus, Qt.Key.Key_Enter)      # the sign toggles back: +10
    assert frames(doc, "bx") == [0, 34, 48]
    assert doc.curves["bx"].times[1] == 34 / FPS                  # exactly on the frame
    assert values(doc, "bx") == old
    assert stack.count() == 1


def test_g_with_the_mouse_and_an_axis_constraint(editor, qtbot):
    widget, doc, stack, sel = editor
    sel.select_keys([("bx", "b")])
    start = start_at(qtbot, widget, 24.0, 1.0)
    press(qtbot, widget, Qt.Key.Key_G, Qt.Key.Key_X)
    qtbot.mouseMove(widget.plot.viewport(), widget.plot_pos(30.2, 0.3))
    assert "Δt +6 frames   Δv +0" in widget.readout.text()
    qtbot.mouseClick(widget.plot.viewport(), Left, NoMod, widget.plot_pos(30.2, 0.3))
    assert frames(doc, "bx")[1] == 30 and values(doc, "bx")[1] == 1.0
    assert stack.count() == 1 and start is not None


def test_s_typed_scales_time_about_the_playhead_and_values_about_the_keys_middle(editor, qtbot):
    widget, doc, stack, sel = editor
    doc.set_frame(12)
    sel.select_keys([("bx", "b"), ("bx", "c")])
    start_at(qtbot, widget)
    press(qtbot, widget, Qt.Key.Key_S, Qt.Key.Key_2)
    assert "time ×2.000 about frame 12" in widget.readout.text()
    press(qtbot, widget, Qt.Key.Key_Return)
    # frames 24 and 48 about 12 by 2: 36 and 84; values 1.0 and 0.25 about their middle 0.625 by 2
    assert frames(doc, "bx") == [0, 36, 84]
    assert values(doc, "bx") == pytest.approx([0.0, 1.375, -0.125])
    assert stack.count() == 1
    stack.undo()
    sel.select_keys([("bx", "b"), ("bx", "c")])
    press(qtbot, widget, Qt.Key.Key_S, Qt.Key.Key_X, Qt.Key.Key_0, Qt.Key.Key_Period, Qt.Key.Key_5,
          Qt.Key.Key_Return)
    assert frames(doc, "bx") == [0, 18, 30] and values(doc, "bx") == [0.0, 1.0, 0.25]   # X: time only
    press(qtbot, widget, Qt.Key.Key_S, Qt.Key.Key_Y, Qt.Key.Key_3, Qt.Key.Key_Return)
    assert frames(doc, "bx") == [0, 18, 30] and values(doc, "bx") == pytest.approx([0.0, 1.75, -0.5])
    assert stack.count() == 2   # the undone scale was replaced by the two new ones


def _screen_vector(widget, cid, kid, side):
    key = QPointF(widget.key_pos(cid, kid))
    handle = QPointF(widget.handle_pos(cid, kid, side))
    return np.array([handle.x() - key.x(), handle.y() - key.y()])


def test_r_typed_rotates_the_handles_on_screen_and_makes_auto_handles_aligned(editor, qtbot):
    widget, doc, stack, sel = editor
    sel.select_keys([("bx", "b")])
    before = dumps_project(doc)
    left, right = _screen_vector(widget, "bx", "b", "left"), _screen_vector(widget, "bx", "b", "right")
    start_at(qtbot, widget)
    press(qtbot, widget, Qt.Key.Key_R, Qt.Key.Key_9, Qt.Key.Key_0)
    assert "Rotate handles   +90°" in widget.readout.text()
    press(qtbot, widget, Qt.Key.Key_Return)
    c = doc.curves["bx"]
    assert c.times.tolist() == [0.0, 1.0, 2.0] and c.values.tolist() == [0.0, 1.0, 0.25]   # keys stay
    # +90° counter-clockwise on screen (y down): (x, y) -> (y, -x), to within a pixel's rounding
    for side, old in (("left", left), ("right", right)):
        new = _screen_vector(widget, "bx", "b", side)
        assert new == pytest.approx(np.array([old[1], -old[0]]), abs=1.01)
    i = c.index_of("b")
    assert [V.HANDLE_TYPES[c.handle_left_type[i]], V.HANDLE_TYPES[c.handle_right_type[i]]] == ["aligned", "aligned"]
    assert stack.count() == 1 and stack.undoText() == "Rotate Handles"
    stack.undo()
    assert dumps_project(doc) == before


def test_rotate_handles_edit_is_exact_and_keeps_vector_handles_free():
    c = Curve.from_keys("o/location[0]", [Key("a", 0.0, 0.0), Key("b", 1.0, 1.0, handle_left_type="vector",
                                                                    handle_right_type="vector"), Key("c", 2.0, 0.0)])
    i = c.index_of("b")
    d_left = c.handle_left[i] - (1.0, 1.0)
    out = RotateHandles(math.radians(30), {"x": 2.0}).apply(c, ["b"], "x")
    d_new = out.handle_left[i] - (1.0, 1.0)
    # on screen (x = dt * 2, y = dv) the vector turned by 30°
    a = np.array([d_left[0] * 2.0, d_left[1]])
    b = np.array([d_new[0] * 2.0, d_new[1]])
    assert np.hypot(*a) == pytest.approx(np.hypot(*b))
    assert math.degrees(math.atan2(b[1], b[0]) - math.atan2(a[1], a[0])) == pytest.approx(30.0)
    assert V.HANDLE_TYPES[out.handle_left_type[i]] == "free" and V.HANDLE_TYPES[out.handle_right_type[i]] == "free"
    assert out.handle_left[0].tolist() == c.handle_left[0].tolist()    # other keys untouched
    assert RotateHandles(0.0).is_identity and not RotateHandles(0.1).is_identity


def test_escape_and_the_right_button_cancel_everything(editor, qtbot):
    widget, doc, stack, sel = editor
    before = dumps_project(doc)
    sel.select_keys([("bx", "b"), ("by", "b")])
    for kind in (Qt.Key.Key_G, Qt.Key.Key_S, Qt.Key.Key_R):
        start_at(qtbot, widget)
        press(qtbot, widget, kind)
        qtbot.mouseMove(widget.plot.viewport(), widget.plot_pos(40.0, -0.5))
        press(qtbot, widget, Qt.Key.Key_Y, Qt.Key.Key_3)
        assert widget.curve("bx") is not doc.curves["bx"]             # previewing
        press(qtbot, widget, Qt.Key.Key_Escape)
        assert not widget.tool.modal() and not widget.readout.isVisible()
        assert widget.curve("bx") is doc.curves["bx"] and dumps_project(doc) == before
    start_at(qtbot, widget)
    press(qtbot, widget, Qt.Key.Key_G)
    qtbot.mouseMove(widget.plot.viewport(), widget.plot_pos(40.0, -0.5))
    qtbot.mouseClick(widget.plot.viewport(), Right, NoMod, widget.plot_pos(40.0, -0.5))
    assert not widget.tool.modal() and dumps_project(doc) == before and stack.count() == 0


def test_a_plain_key_drag_shows_the_readout(editor, qtbot):
    widget, doc, stack, sel = editor
    vp = widget.plot.viewport()
    start = widget.key_pos("bx", "b")
    end = widget.plot_pos(30.0, 1.25)
    seen = []
    qtbot.mousePress(vp, Left, NoMod, start)
    for i in range(1, 6):
        qtbot.mouseMove(vp, start + (end - start) * (i / 5))
    seen.append((widget.readout.isVisible(), widget.readout.text()))
    qtbot.mouseRelease(vp, Left, NoMod, end)
    visible, text = seen[0]
    assert visible and text.startswith("Move   Δt +6 frames   Δv +0.2")
    assert not widget.readout.isVisible() and stack.count() == 1


def test_locked_curves_keys_cannot_be_picked_or_moved(editor, qtbot):
    widget, doc, stack, sel = editor
    doc.apply_patch({("curves", "bx"): doc.curves["bx"].replace(lock=True)})
    qtbot.mouseClick(widget.plot.viewport(), Left, NoMod, widget.key_pos("bx", "b"))
    assert ("bx", "b") not in sel.keys
    assert widget.marks("bx").locked                               # drawn greyed
    sel.select_keys([("bx", "b"), ("by", "b")])
    start_at(qtbot, widget)
    press(qtbot, widget, Qt.Key.Key_G, Qt.Key.Key_Y, Qt.Key.Key_1, Qt.Key.Key_Return)
    assert values(doc, "bx") == [0.0, 1.0, 0.25] and values(doc, "by") == [-0.5, 1.5, -0.5]


def test_the_editor_follows_the_selection_and_frames_its_curves(editor, qtbot):
    widget, doc, stack, sel = editor
    assert widget.displayed_ids() == ["bx", "by"]
    sel.select_objects(["plane"])
    assert set(widget.displayed_ids()) == {"px", "pr"}
    (x0, x1), (y0, y1) = widget.view_box.viewRange()
    assert x0 <= 0 and x1 >= 30 and x1 < 60                       # the plane's keys, not the scene's range
    assert y0 <= 0 and 180 <= y1 < 260                             # 100...180 and 0...40°
    sel.select_objects(["ball"])
    (x0, x1), (y0, y1) = widget.view_box.viewRange()
    assert y1 < 5 and y0 > -5                                      # back on the ball's small values
    # Home frames the shown curves with their handles, even of unselected keys (zoomed away first)
    doc.apply_patch({("curves", "bx"): edits.set_handles(doc.curves["bx"], "b", right=(27 / FPS, 4.0))})
    assert float(np.max(doc.curves["bx"].sample(np.linspace(0, 2, 400)))) < 3.0   # the curve stays lower
    widget.view_box.setRange(xRange=(200, 300), yRange=(50, 60))
    qtbot.mouseMove(widget.plot.viewport(), QPoint(300, 200))
    press(qtbot, widget, Qt.Key.Key_Home)
    (x0, x1), (y0, y1) = widget.view_box.viewRange()
    assert x0 <= 0 and x1 >= 48 and y0 <= -0.5 and y1 >= 4.0


def test_channel_names_elide_in_the_middle_with_the_full_name_in_the_tooltip(editor, qtbot):
    widget, doc, stack, sel = editor
    sel.select_objects(["plane"])
    lst = widget.channel_list
    item = lst.item_for("pr")
    full = "Airplane with a rather long name (Euler XYZ) · Rotation X (°)"
    assert item.text() == full and item.toolTip().startswith(full)
    assert lst.textElideMode() == Qt.TextElideMode.ElideMiddle
    # under its group row the channel reads by its own name; the group's long name elides in the middle
    from PySide6.QtGui import QFontMetrics
    from PySide6.QtWidgets import QStyleOptionViewItem
    option = QStyleOptionViewItem()
    lst.itemDelegate().initStyleOption(option, lst.indexFromItem(item))
    assert option.text == "Rotation X (°)"
    group = lst.item_for("plane")
    name = "Airplane with a rather long name (Euler XYZ)"
    assert group.text() == name and group.toolTip().startswith(name)
    width = lst.viewport().width() - lst.toggles_width()
    elided = QFontMetrics(group.font()).elidedText(name, Qt.TextElideMode.ElideMiddle, width)
    assert elided != name and elided.startswith("Airplane") and elided.endswith("(Euler XYZ)")
    # every row is as wide as the list and its toggles inside it (no sideways scrolling)
    for row in (item, group):
        assert lst.viewport().rect().contains(lst.toggle_rect(lst.visualItemRect(row), "solo"))


def test_solo_shows_only_the_soloed_channels(editor, qtbot):
    widget, doc, stack, sel = editor
    lst = widget.channel_list
    qtbot.mouseClick(lst.viewport(), Left, NoMod, lst.toggle_pos("by", "solo"))
    assert widget.displayed_ids() == ["by"] and lst.states(lst.item_for("by"))["solo"] is True
    assert lst.states(lst.item_for("ball"))["solo"] is None         # the group's channels differ
    qtbot.mouseClick(lst.viewport(), Left, NoMod, lst.toggle_pos("ball", "solo"))  # a mixed group: all on
    assert widget.displayed_ids() == ["bx", "by"] and lst.solo == {"bx", "by"}
    qtbot.mouseClick(lst.viewport(), Left, NoMod, lst.toggle_pos("ball", "solo"))
    assert lst.solo == set() and widget.displayed_ids() == ["bx", "by"]
    assert stack.count() == 0                                     # a view state, not an edit
    assert not lst.selectedItems()                                # the click did not pick the row


def test_the_bindings_table_has_the_new_keys_and_run_command_runs_them(editor, qtbot):
    widget, doc, stack, sel = editor
    for command, key in (("rotate", "R"), ("hide_selected", "H"), ("hide_unselected", "Shift+H"),
                         ("reveal", "Alt+H"), ("grab", "G"), ("scale", "S"), ("frame_all", "Home")):
        assert TABLE.command_for(key) == command
    assert widget.keymap_editor == "curve_editor"
    sel.select_keys([("by", "b")])
    start_at(qtbot, widget)
    assert widget.run_command("grab") and widget.tool.modal()
    # a router that turns X into its command ("delete") during a grab still constrains it
    assert widget.run_command("delete") and widget.tool.transform.input.axis == "x"
    press(qtbot, widget, Qt.Key.Key_Escape)
    assert not widget.run_command("no_such_command")


def test_moving_the_time_does_not_rebuild_the_curves(editor, qtbot, monkeypatch):
    widget, doc, stack, sel = editor
    calls = []
    for item in (widget.static_curves, widget.active_curves):
        original = item.set_curves
        monkeypatch.setattr(item, "set_curves", lambda curves, original=original: (calls.append(1), original(curves)))
    monkeypatch.setattr(widget, "refresh", lambda *a, **kw: calls.append("refresh"))
    for frame in (3, 10, 40):
        doc.set_frame(frame)
        assert widget.playhead.value() == frame
    assert calls == []


def test_hide_lock_and_mute_toggles_are_one_undo_step_each(editor, qtbot):
    widget, doc, stack, sel = editor
    lst = widget.channel_list
    click = lambda key, name: qtbot.mouseClick(lst.viewport(), Left, NoMod, lst.toggle_pos(key, name))  # noqa: E731
    click("bx", "hide")
    assert doc.curves["bx"].hide and widget.displayed_ids() == ["by"] and stack.count() == 1
    assert lst.item_for("bx") is not None                          # still listed, to show it again
    click("bx", "hide")
    assert not doc.curves["bx"].hide and widget.displayed_ids() == ["bx", "by"] and stack.count() == 2
    click("ball", "lock")                                          # a group row: all of its channels
    assert doc.curves["bx"].lock and doc.curves["by"].lock and stack.count() == 3
    assert lst.states(lst.item_for("ball"))["lock"] is True and not widget.editable("by")
    click("by", "mute")
    assert doc.curves["by"].mute and not doc.curves["bx"].mute and stack.count() == 4
    pen, _dashed, _thick = widget._pens_for("by")
    assert pen.style() == Qt.PenStyle.DashLine                     # a muted curve is drawn dashed
    assert lst.states(lst.item_for("ball"))["mute"] is None        # mixed
    stack.undo()
    stack.undo()
    assert not doc.curves["by"].mute and not doc.curves["bx"].lock


def test_h_hides_the_selected_curves_shift_h_the_others_alt_h_reveals(editor, qtbot):
    widget, doc, stack, sel = editor
    sel.select_keys([("by", "b")])
    qtbot.mouseMove(widget.plot.viewport(), QPoint(300, 200))
    press(qtbot, widget, Qt.Key.Key_H)
    assert doc.curves["by"].hide and not doc.curves["bx"].hide and widget.displayed_ids() == ["bx"]
    assert stack.count() == 1
    qtbot.keyClick(widget.plot, Qt.Key.Key_H, Qt.KeyboardModifier.AltModifier)
    assert not doc.curves["by"].hide and widget.displayed_ids() == ["bx", "by"] and stack.count() == 2
    qtbot.keyClick(widget.plot, Qt.Key.Key_H, Qt.KeyboardModifier.ShiftModifier)
    assert doc.curves["bx"].hide and not doc.curves["by"].hide and widget.displayed_ids() == ["by"]
    assert stack.count() == 3


def test_in_the_window_g_y_typed_over_the_curve_editor_works_whatever_has_focus(make_window, qtbot):
    """The key router sends G to the curve editor under the mouse (focus in the outliner); the grab
    then takes every key (Y, digits, Enter), even X, which the editor's table binds to delete."""
    from pathlib import Path

    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QApplication

    from animeditor.io.project.load import load_project

    window = make_window(load_project(Path(__file__).resolve().parents[2] / "examples" / "showcase.animproj"))
    window.curve_editor_dock.raise_()
    editor = window.curve_editor
    qtbot.waitUntil(lambda: editor.isVisible())
    doc = window.document
    window.selection.select_objects(["gimbal_euler"])
    qtbot.waitUntil(lambda: "gimbal_euler_rotx" in editor.displayed_ids())
    cid = "gimbal_euler_rotx"
    kid = doc.curves[cid].key_ids[1]
    window.selection.select_keys([(cid, kid)])
    before_t, before_v = doc.curves[cid].times.tolist(), doc.curves[cid].values.tolist()
    window.outliner.tree.setFocus()
    qtbot.waitUntil(lambda: window.outliner.tree.hasFocus())
    steps = window.undo_stack.count()

    def press(key):
        qtbot.keyClick(QApplication.focusWidget() or QApplication.activeWindow(), key)

    QTest.mouseMove(editor.plot.viewport(), editor.plot.viewport().rect().center())
    qtbot.wait(20)
    press(Qt.Key.Key_G)
    assert editor.tool.modal()
    for key in (Qt.Key.Key_X, Qt.Key.Key_X, Qt.Key.Key_Y, Qt.Key.Key_1, Qt.Key.Key_0):   # X on, off; Y
        press(key)
    assert "Δv +10°" in editor.readout.text()
    press(Qt.Key.Key_Return)
    assert not editor.tool.modal()
    i = doc.curves[cid].index_of(kid)
    assert doc.curves[cid].times.tolist() == before_t and len(doc.curves[cid]) == len(before_v)   # nothing deleted
    assert math.degrees(doc.curves[cid].values[i]) == pytest.approx(math.degrees(before_v[i]) + 10.0, abs=1e-9)
    assert window.undo_stack.count() == steps + 1
    # Escape cancels a routed R as well, and the keyboard is given back
    press(Qt.Key.Key_R)
    assert editor.tool.modal()
    press(Qt.Key.Key_4)
    press(Qt.Key.Key_Escape)
    assert not editor.tool.modal() and window.undo_stack.count() == steps + 1
    from PySide6.QtWidgets import QWidget
    assert QWidget.keyboardGrabber() is None


def _move_with(widget, pos, modifiers):
    """A real mouse move carrying keyboard modifiers (QTest's mouseMove has none)."""
    from PySide6.QtGui import QMouseEvent
    from PySide6.QtWidgets import QApplication

    vp = widget.plot.viewport()
    event = QMouseEvent(QMouseEvent.Type.MouseMove, QPointF(pos), QPointF(vp.mapToGlobal(pos)),
                        Qt.MouseButton.NoButton, Qt.MouseButton.NoButton, modifiers)
    QApplication.sendEvent(vp, event)


def test_ctrl_snaps_rotation_to_5_degrees_and_a_move_to_frames_and_the_grid(editor, qtbot):
    widget, doc, stack, sel = editor
    sel.select_keys([("bx", "b")])
    center = widget.key_pos("bx", "b")
    start = center + QPoint(100, 0)
    qtbot.mouseMove(widget.plot.viewport(), start)
    press(qtbot, widget, Qt.Key.Key_R)
    aim = center + QPoint(int(100 * math.cos(math.radians(33))), -int(100 * math.sin(math.radians(33))))
    _move_with(widget, aim, NoMod)
    free = widget.tool.transform.edit.angle_rad
    assert math.degrees(free) == pytest.approx(33.0, abs=1.0) and abs(math.degrees(free) - 35.0) > 0.5
    _move_with(widget, aim, Qt.KeyboardModifier.ControlModifier)
    assert math.degrees(widget.tool.transform.edit.angle_rad) == pytest.approx(35.0, abs=1e-9)
    press(qtbot, widget, Qt.Key.Key_Escape)
    # G with Alt is free in time; Ctrl snaps the time to frames and the value to the grid's minor step
    qtbot.mouseMove(widget.plot.viewport(), widget.key_pos("bx", "b"))
    press(qtbot, widget, Qt.Key.Key_G)
    target = widget.plot_pos(27.4, 1.13)
    _move_with(widget, target, Qt.KeyboardModifier.AltModifier)
    edit = widget.tool.transform.edit
    assert abs(edit.dt_s * FPS - round(edit.dt_s * FPS)) > 0.05
    _move_with(widget, target, Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.AltModifier)
    edit = widget.tool.transform.edit
    step = widget.value_grid_step()
    assert edit.dt_s * FPS == round(edit.dt_s * FPS)
    assert edit.dvalue["bx"] / step == pytest.approx(round(edit.dvalue["bx"] / step), abs=1e-9)
    press(qtbot, widget, Qt.Key.Key_Escape)
    assert stack.count() == 0


def test_an_empty_plot_says_why(editor, qtbot):
    widget, doc, stack, sel = editor
    from animeditor.core.rotation.track import RotationTrack
    doc.apply_patch({("objects", "quat"): SceneObject(name="Spinner"),
                     ("rotation_tracks", "qt"): RotationTrack.from_arrays("quat/rotation_quaternion", ["a"], [0.0],
                                                                          [[1.0, 0.0, 0.0, 0.0]], [V.LINEAR])})
    assert widget.empty_hint() == "" and not widget.empty_label.isVisible()
    sel.select_objects(["quat"])   # a quaternion track is drawn as its W X Y Z (gui.curve_editor.tracks)
    assert widget.displayed_ids() == [] and widget.displayed_tracks() == [("qt", k) for k in range(4)]
    assert widget.empty_hint() == "" and not widget.empty_label.isVisible()
    doc.apply_patch({("objects", "still"): SceneObject(name="Still")})
    sel.select_objects(["still"])
    assert widget.empty_label.isVisible()
    assert widget.empty_label.text() == "No curves for Still · key a property with I to make one"
    sel.select_objects(["ball"])
    assert not widget.empty_label.isVisible()
    press(qtbot, widget, Qt.Key.Key_A)
    qtbot.mouseMove(widget.plot.viewport(), QPoint(300, 200))
    qtbot.keyClick(widget.plot, Qt.Key.Key_H, Qt.KeyboardModifier.ShiftModifier)   # nothing unselected
    press(qtbot, widget, Qt.Key.Key_H)
    assert widget.displayed_ids() == [] and "hidden" in widget.empty_label.text()


def test_free_g_and_s_take_a_time_and_a_value_amount_with_tab(editor, qtbot):
    widget, doc, stack, sel = editor
    sel.select_keys([("bx", "b")])
    start_at(qtbot, widget)
    press(qtbot, widget, Qt.Key.Key_G, Qt.Key.Key_4)
    assert "Δt +4 frames   Δv +0" in widget.readout.text() and "Tab" in widget.readout.text()
    press(qtbot, widget, Qt.Key.Key_Tab, Qt.Key.Key_0, Qt.Key.Key_Period, Qt.Key.Key_2, Qt.Key.Key_5)
    assert "Δt +4 frames   Δv +0.25" in widget.readout.text() and "typed 4, 0.25◂" in widget.readout.text()
    press(qtbot, widget, Qt.Key.Key_Return)
    assert frames(doc, "bx") == [0, 28, 48] and values(doc, "bx") == [0.0, 1.25, 0.25]
    doc.set_frame(28)
    sel.select_keys([("bx", "b"), ("bx", "c")])
    press(qtbot, widget, Qt.Key.Key_S, Qt.Key.Key_2, Qt.Key.Key_Tab, Qt.Key.Key_3, Qt.Key.Key_Return)
    # time ×2 about frame 28 (28, 48 -> 28, 68), values ×3 about their middle 0.75 (1.25, 0.25 -> 2.25, -0.75)
    assert frames(doc, "bx") == [0, 28, 68] and values(doc, "bx") == pytest.approx([0.0, 2.25, -0.75])
    assert stack.count() == 2


def test_selecting_a_bone_shows_and_frames_only_that_bones_channels(qtbot):
    from animeditor.core.document import Document as Doc

    bones = [{"name": "upper", "parent": None, "length": 1.0},
             {"name": "lower", "parent": "upper", "rest": {"location": [0, 1, 0]}, "length": 1.0,
              "rotation_mode": "xyz"}]
    curves = {
        "rig_x": Curve.from_keys("rig/location[0]", [k(0, 0.0, "a"), k(10, 1.0, "b")]),
        "up_z": Curve.from_keys("rig/bones[upper]/location[2]", [k(0, 0.0, "a"), k(10, 0.1, "b")]),
        "low_z": Curve.from_keys("rig/bones[lower]/rotation_euler[2]", [k(0, 0.0, "a"), k(40, math.radians(300), "b")]),
    }
    doc = Doc.from_parts(fps=FPS, frame_range=(0, 48), curves=curves, objects={
        "rig": SceneObject(name="Rig", kind="armature", data={"armature": {"bones": bones}})})
    stack, sel = QUndoStack(), Selection()
    widget = CurveEditor(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(1000, 500)
    widget.show()
    qtbot.waitExposed(widget)
    sel.select_objects(["rig"])
    assert widget.displayed_ids() == ["rig_x", "up_z", "low_z"]
    sel.select_bones([("rig", "lower")])
    assert widget.displayed_ids() == ["low_z"]
    assert widget.channel_list.item_for("rig/bones[lower]").text() == "Rig ▸ lower"
    (x0, x1), (y0, y1) = widget.view_box.viewRange()
    assert x0 <= 0 and 40 <= x1 < 60 and y0 <= 0 and 300 <= y1 < 400     # framed on the bone's curve (degrees)
    sel.select_bones([("rig", "upper")])
    assert widget.displayed_ids() == ["up_z"]
    assert widget.view_box.viewRange()[1][1] < 5
