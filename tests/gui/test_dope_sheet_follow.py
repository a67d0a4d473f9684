"""The dope sheet follows the selection (Only Selected, reveal), shows the whole frame range at first,
elides channel names with the full name on hover, and has per-channel and per-group mute/lock toggles;
real mouse events and key presses, assertions on the model."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QHelpEvent, QUndoStack, QWheelEvent
from PySide6.QtWidgets import QApplication, QToolTip

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui.commands import locked_channel_listeners
from animeditor.gui.dope_sheet.channels import ChannelList
from animeditor.gui.dope_sheet.dope_sheet import DopeSheet
from animeditor.gui.dope_sheet.paint import KEY_RADIUS_PX
from animeditor.gui.keys.time_ruler import RULER_HEIGHT_PX
from animeditor.gui.selection import Selection
from animeditor.io.project.load import load_project

from .editor_fixtures import editor_env, make_window  # noqa: F401

pytestmark = pytest.mark.gui

SHOWCASE = Path(__file__).resolve().parents[2] / "examples" / "showcase.animproj"
FPS = 24.0
Left = Qt.MouseButton.LeftButton
NoMod = Qt.KeyboardModifier.NoModifier


def _curve(target, frames):
    return Curve.from_keys(target, [Key(f"k{f}", f / FPS, float(i)) for i, f in enumerate(frames)])


@pytest.fixture
def small(qtbot):
    """Ball (location X, Y) and Cube (rotation Z), keys up to the last frame 96 of 0-96."""
    doc = Document(fps=FPS, frame_start=0, frame_end=96)
    doc.apply_patch({("objects", "ball"): SceneObject(name="Ball"), ("objects", "cube"): SceneObject(name="Cube")})
    doc.apply_patch({("curves", "bx"): _curve("ball/location[0]", [0, 48, 96]),
                     ("curves", "by"): _curve("ball/location[1]", [10, 96]),
                     ("curves", "cz"): _curve("cube/rotation_euler[2]", [5, 90])})
    stack, sel = QUndoStack(), Selection()
    widget = DopeSheet(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(900, 320)
    widget.show()
    qtbot.waitExposed(widget)
    return widget, doc, stack, sel


def _showcase_sheet(qtbot, height=300):
    doc = load_project(SHOWCASE)
    stack, sel = QUndoStack(), Selection()
    widget = DopeSheet(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(1000, height)
    widget.show()
    qtbot.waitExposed(widget)
    return widget, doc, stack, sel


def _groups(widget):
    return [r.group for r in widget.view.rows if r.kind == "object"]


def _visible(widget, row):
    y = RULER_HEIGHT_PX + row.top_px - widget.view.scroll_px
    return RULER_HEIGHT_PX <= y and y + row.height_px <= widget.canvas.height()


# ---------------------------------------------------------------- following the selection
def test_only_selected_is_on_by_default_and_shows_the_selected_objects_rows(qtbot):
    widget, doc, stack, sel = _showcase_sheet(qtbot)
    assert widget.only_selected_button.isChecked() and widget.view.only_selected
    everything = _groups(widget)
    assert "gimbal_euler" in everything and "ball" in everything   # nothing selected: every row
    sel.select_objects(["gimbal_euler"])                            # "Airplane (Euler XYZ)"
    assert _groups(widget) == ["gimbal_euler"]
    labels = [r.label for r in widget.view.rows]
    assert labels == ["Airplane (Euler XYZ)", "Rotation X", "Rotation Y", "Rotation Z"]
    qtbot.mouseClick(widget.only_selected_button, Left)             # filter off: every row again
    assert _groups(widget) == everything
    qtbot.mouseClick(widget.only_selected_button, Left)
    assert _groups(widget) == ["gimbal_euler"]


def test_selecting_an_object_expands_and_scrolls_to_its_rows(qtbot):
    widget, doc, stack, sel = _showcase_sheet(qtbot, height=220)
    qtbot.mouseClick(widget.only_selected_button, Left)             # filter off: the rows stay, we scroll
    widget.channels.toggle_collapsed("gimbal_euler")
    assert widget.view.index.find(next(c for c, cv in doc.curves.items() if cv.target.startswith("gimbal_euler/")))\
        is None
    group = next(r for r in widget.view.rows if r.group == "gimbal_euler")
    assert not _visible(widget, group)                               # far down the list
    sel.select_objects(["gimbal_euler"])
    rows = [r for r in widget.view.rows if r.group == "gimbal_euler"]
    assert len(rows) == 4                                           # expanded
    assert all(_visible(widget, r) for r in rows)                   # and in view
    assert widget.scrollbar.value() == widget.view.scroll_px > 0


def test_selecting_the_airplane_in_the_outliner_filters_the_window_dope_sheet(make_window, qtbot):
    window = make_window(load_project(SHOWCASE))
    sheet = window.dope_sheet
    tree = window.outliner.tree
    rect = tree.visualItemRect(window.outliner.item_for("gimbal_euler"))
    qtbot.mouseClick(tree.viewport(), Left, NoMod, rect.center())
    assert window.selection.objects == ("gimbal_euler",)
    assert _groups(sheet) == ["gimbal_euler"]
    assert all(_visible(sheet, r) for r in sheet.view.rows)


def test_selected_bones_show_only_their_groups(qtbot):
    doc = load_project(SHOWCASE)
    rig = "skin_arm_linear_rig"
    extra = {("curves", f"extra_{bone}"): _curve(f"{rig}/bones[{bone}]/location[0]", [0, 24])
             for bone in ("upper_arm", "hand")}
    doc.apply_patch(extra)   # keys on three bones of the rig: upper_arm, forearm (the showcase's), hand
    stack, sel = QUndoStack(), Selection()
    widget = DopeSheet(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(1000, 300)
    widget.show()
    bones = [r.bone for r in widget.view.rows if r.kind == "object" and r.object_id == rig and r.bone]
    assert sorted(bones) == ["forearm", "hand", "upper_arm"]
    sel.select_bones([(rig, "forearm")])
    shown = [r for r in widget.view.rows if r.kind == "object"]
    assert {r.object_id for r in shown} == {rig}
    assert [r.bone for r in shown if r.bone is not None] == ["forearm"]
    tops = [r.top_px for r in widget.view.rows]                      # laid out again, no gaps
    assert tops == list(np.cumsum([0] + [r.height_px for r in widget.view.rows][:-1]))
    sel.select_bones([(rig, "hand")], extend=True)
    assert [r.bone for r in widget.view.rows if r.kind == "object" and r.bone] == ["forearm", "hand"]


def test_an_object_without_listed_channels_says_so(qtbot):
    widget, doc, stack, sel = _showcase_sheet(qtbot)
    sel.select_objects(["plane"])   # the Airplane: a quaternion rotation track only, listed as its row
    assert [(r.kind, r.label) for r in widget.view.rows] == [("object", "Airplane"), ("track", "Rotation (Quaternion)")]
    sel.select_objects(["ground"])
    assert widget.view.rows == []
    assert "no keyed channels" in widget.view.empty_message()


# ---------------------------------------------------------------- the first view
def test_the_first_view_shows_the_whole_frame_range_with_its_last_keys(small, qtbot):
    widget, doc, stack, sel = small
    canvas = widget.canvas
    x96 = canvas.frame_to_x(96)
    assert canvas.frame_to_x(0) - KEY_RADIUS_PX >= 0
    assert x96 + KEY_RADIUS_PX <= canvas.width()
    hits = canvas.keys_at(QPointF(x96, canvas.row_y("bx")))
    assert hits == [("bx", "k96")]                                   # the key at 96 is there to click
    widget.resize(600, 320)                                          # a narrower dock: still the whole range
    qtbot.waitUntil(lambda: canvas.width() < 600)
    assert canvas.frame_to_x(96) + KEY_RADIUS_PX <= canvas.width()
    event = QWheelEvent(QPointF(200, 100), QPointF(canvas.mapToGlobal(QPoint(200, 100))), QPoint(0, 0),
                        QPoint(0, 120), Qt.MouseButton.NoButton, NoMod, Qt.ScrollPhase.NoScrollPhase, False)
    QApplication.sendEvent(canvas, event)                            # the user zooms: their view is kept
    zoomed = canvas.view.axis.px_per_frame
    widget.resize(1200, 320)
    qtbot.waitUntil(lambda: canvas.width() > 900)
    assert canvas.view.axis.px_per_frame == zoomed


def test_the_window_dope_sheet_shows_frame_96_of_the_showcase(make_window, qtbot):
    window = make_window(load_project(SHOWCASE))
    qtbot.wait(50)   # the default dock sizes are applied after the first show
    canvas = window.dope_sheet.canvas
    assert window.document.frame_end == 96
    assert canvas.frame_to_x(window.document.frame_start) >= KEY_RADIUS_PX
    assert canvas.frame_to_x(96) + KEY_RADIUS_PX <= canvas.width()


# ---------------------------------------------------------------- names
def test_long_names_are_elided_in_the_middle_with_the_full_name_on_hover(qtbot):
    widget, doc, stack, sel = _showcase_sheet(qtbot)
    widget.splitter.setSizes([150, 850])
    sel.select_objects(["gimbal_euler"])
    channels = widget.channels
    group = widget.view.rows[0]
    metrics = channels.fontMetrics()
    bold = type(metrics)(channels._bold)
    assert bold.horizontalAdvance(group.label) > channels.width() - 60    # too long for the column
    elided = bold.elidedText(group.label, Qt.TextElideMode.ElideMiddle, channels.width() - 60)
    assert elided.startswith("Airpl") and "…" in elided and elided.endswith("XYZ)")   # both ends kept
    y = round(RULER_HEIGHT_PX + group.center_px)
    help_event = QHelpEvent(QEvent.Type.ToolTip, QPoint(40, y), channels.mapToGlobal(QPoint(40, y)))
    QApplication.sendEvent(channels, help_event)
    qtbot.waitUntil(QToolTip.isVisible)
    assert QToolTip.text().startswith("Airplane (Euler XYZ)")
    row = widget.view.rows[1]
    assert channels.tooltip_at(QPointF(40, RULER_HEIGHT_PX + row.center_px)) == "Airplane (Euler XYZ) · Rotation X"
    QToolTip.hideText()


# ---------------------------------------------------------------- toggles
def _click_toggle(qtbot, channels: ChannelList, row, flag):
    qtbot.mouseClick(channels, Left, NoMod, channels.toggle_rect(row, flag).center().toPoint())


def test_mute_toggle_of_a_channel_is_one_undo_step(small, qtbot):
    widget, doc, stack, sel = small
    row = widget.view.index.find("bx")
    assert widget.channels.flag_state(row, "mute") is False
    _click_toggle(qtbot, widget.channels, row, "mute")
    assert doc.curves["bx"].mute is True and not doc.curves["by"].mute
    assert stack.count() == 1 and stack.text(0) == "Mute Ball · Location X"
    assert float(doc.curves["bx"].times[1]) * FPS == 48                   # keys untouched
    _click_toggle(qtbot, widget.channels, row, "mute")
    assert doc.curves["bx"].mute is False and stack.count() == 2
    stack.undo()
    assert doc.curves["bx"].mute is True
    stack.undo()
    assert doc.curves["bx"].mute is False


def test_group_lock_locks_every_channel_of_the_object_and_keys_stay(small, qtbot):
    widget, doc, stack, sel = small
    canvas = widget.canvas
    group = widget.view.index.find("bx", "object")
    _click_toggle(qtbot, widget.channels, group, "lock")
    assert doc.curves["bx"].lock and doc.curves["by"].lock and not doc.curves["cz"].lock
    assert stack.count() == 1
    assert widget.channels.flag_state(group, "lock") is True
    told = []
    locked_channel_listeners.append(told.append)
    try:
        sel.select_keys([("bx", "k48"), ("cz", "k5")])
        canvas.setFocus()
        qtbot.mouseMove(canvas, canvas.key_pos("bx", "k48"))
        qtbot.keyClick(canvas, Qt.Key.Key_G)                               # grab: only the unlocked key moves
        qtbot.mouseMove(canvas, canvas.key_pos("bx", "k48") + QPoint(round(4 * canvas.view.axis.px_per_frame), 0))
        qtbot.keyClick(canvas, Qt.Key.Key_Return)
        assert float(doc.curves["bx"].times[1]) * FPS == 48
        assert round(float(doc.curves["cz"].times[0]) * FPS) == 9
        assert told and "Ball · Location X is locked" in told[0]
        qtbot.keyClick(canvas, Qt.Key.Key_X)                               # delete: the locked key stays
        assert "k48" in doc.curves["bx"].key_ids
    finally:
        locked_channel_listeners.remove(told.append)
    _click_toggle(qtbot, widget.channels, group, "lock")                  # all locked: the click unlocks all
    assert not doc.curves["bx"].lock and not doc.curves["by"].lock


def test_a_group_of_mixed_channels_mutes_all_of_them(small, qtbot):
    widget, doc, stack, sel = small
    _click_toggle(qtbot, widget.channels, widget.view.index.find("by"), "mute")
    group = widget.view.index.find("bx", "object")
    assert widget.channels.flag_state(group, "mute") is None                # mixed
    _click_toggle(qtbot, widget.channels, group, "mute")
    assert doc.curves["bx"].mute and doc.curves["by"].mute and stack.count() == 2


def test_muted_and_locked_keys_are_drawn_dim_and_grey(small, qtbot):
    widget, doc, stack, sel = small
    canvas = widget.canvas

    def key_colour(cid, kid):
        image = canvas.grab().toImage()
        pos = canvas.key_pos(cid, kid)
        return image.pixelColor(pos.x(), pos.y())

    plain = key_colour("bx", "k48").lightness()
    _click_toggle(qtbot, widget.channels, widget.view.index.find("bx"), "mute")
    _click_toggle(qtbot, widget.channels, widget.view.index.find("by"), "lock")
    muted = key_colour("bx", "k48")
    locked = key_colour("by", "k96")
    assert muted.lightness() < plain - 80
    assert locked.lightness() < plain - 40 and abs(locked.red() - locked.blue()) < 12   # grey


def test_run_command_and_the_table(small, qtbot):
    from animeditor.gui.keymap import table

    widget, doc, stack, sel = small
    assert widget.keymap_editor == "dope_sheet" and "frame_selected" in table("dope_sheet")
    assert widget.run_command("select_all") and len(sel.keys) == 7
    assert widget.run_command("select_none") and not sel.keys
    sel.select_keys([("bx", "k48")])
    assert widget.run_command("frame_selected")
    assert abs(widget.canvas.frame_to_x(48) - widget.canvas.width() / 2) < 2
    assert widget.run_command("delete") and "k48" not in doc.curves["bx"].key_ids and stack.count() == 1
    assert widget.run_command("no_such_command") is False


def test_with_the_filter_on_the_newest_selected_object_is_scrolled_into_view(qtbot):
    widget, doc, stack, sel = _showcase_sheet(qtbot, height=200)
    animated = [r.group for r in widget.view.rows if r.kind == "object" and r.bone is None]
    sel.select_objects(animated[:4])
    widget.view.scroll_px = 0
    sel.select_objects([animated[-1]], extend=True)     # shown last, below the others
    assert _groups(widget) == animated[:4] + [animated[-1]]
    rows = [r for r in widget.view.rows if r.group == animated[-1]]
    assert all(_visible(widget, r) for r in rows)
    before = widget.view.index
    sel.select_keys([(rows[1].curve_id, doc.curves[rows[1].curve_id].key_ids[0])])
    assert widget.view.index is before                  # a key selection does not rebuild the rows
