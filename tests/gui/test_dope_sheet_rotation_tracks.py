"""Quaternion rotation tracks in the dope sheet: their rows, and every key tool on their keys.

The showcase's "Airplane (Euler XYZ)" converted to quaternions (Object ▸ Rotation Mode) has a
rotation track of 65 keys, every 1.5 frames from 0 to 96; real mouse and key events, assertions on
the document's ``rotation_tracks``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QUndoStack

from animeditor.core.curves.edits import TIME_EPSILON_S
from animeditor.gui.commands import locked_channel_listeners
from animeditor.gui.context import EditorContext
from animeditor.gui.dope_sheet.dope_sheet import DopeSheet
from animeditor.gui.keys.time_ruler import RULER_HEIGHT_PX
from animeditor.gui.rotation_mode_command import convert_rotation
from animeditor.gui.selection import Selection
from animeditor.io.project.load import load_project
from animeditor.io.project.save import dumps_project

pytestmark = pytest.mark.gui

SHOWCASE = Path(__file__).resolve().parents[2] / "examples" / "showcase.animproj"
FPS = 24.0
PX_PER_FRAME = 8.0
LEFT_FRAME = -2.0
TRACK = "gimbal_euler_rotation"
Left = Qt.MouseButton.LeftButton
NoMod = Qt.KeyboardModifier.NoModifier
Shift = Qt.KeyboardModifier.ShiftModifier


@pytest.fixture
def sheet(qtbot):
    """The showcase in a dope sheet, the Euler airplane selected and then converted to quaternions."""
    doc = load_project(SHOWCASE)
    stack, sel = QUndoStack(), Selection()
    widget = DopeSheet(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(1000, 320)
    widget.show()
    qtbot.waitExposed(widget)
    sel.select_objects(["gimbal_euler"])
    assert [r.label for r in widget.view.rows] == ["Airplane (Euler XYZ)", "Rotation X", "Rotation Y", "Rotation Z"]
    assert convert_rotation(EditorContext(doc, stack, sel), "gimbal_euler", "quaternion") is not None
    stack.clear()
    widget.view.axis.left_frame = LEFT_FRAME      # frame f at x = (f + 2) * 8
    widget.view.axis.px_per_frame = PX_PER_FRAME
    widget.canvas.update()
    widget.canvas.setFocus()
    return widget, doc, stack, sel


def frames(doc, tid=TRACK):
    return list(np.round(np.asarray(doc.rotation_tracks[tid].times) * FPS, 9))


def track_keys_between(doc, first, last, tid=TRACK):
    t = doc.rotation_tracks[tid]
    return [kid for kid, s in zip(t.key_ids, t.times) if first - 1e-9 <= s * FPS <= last + 1e-9]


def box_select(qtbot, canvas, first_frame, last_frame, tid=TRACK, modifier=NoMod):
    """Drag a box over the track row's keys from ``first_frame`` to ``last_frame``, starting in the
    empty space below the row (keys every 1.5 frames leave no empty spot in it to press on)."""
    y = round(canvas.row_y(tid, "track"))
    start = QPoint(round(canvas.frame_to_x(first_frame - 0.5)), y + 14)
    end = QPoint(round(canvas.frame_to_x(last_frame + 0.4)), y - 8)
    qtbot.mousePress(canvas, Left, modifier, start)
    for i in range(1, 5):
        qtbot.mouseMove(canvas, start + (end - start) * (i / 4))
    qtbot.mouseRelease(canvas, Left, modifier, end)


def grab_by(qtbot, canvas, dx_px: int, key=Qt.Key.Key_G, start=None):
    start = start or QPoint(400, 150)
    qtbot.mouseMove(canvas, start)
    qtbot.keyClick(canvas, key)
    qtbot.mouseMove(canvas, start + QPoint(dx_px // 2, 0))
    qtbot.mouseMove(canvas, start + QPoint(dx_px, 3))
    qtbot.mouseClick(canvas, Left, NoMod, start + QPoint(dx_px, 3))


def expected_after(before_frames, moved):
    """The curve keys' rule: the keys ``moved`` (``{index: new frame}``) land where they go, an unmoved
    key on a moved key's frame goes."""
    landed = sorted(moved.values())
    kept = [f for i, f in enumerate(before_frames) if i not in moved and
            not any(abs(f - m) / FPS <= TIME_EPSILON_S for m in landed)]
    return sorted(kept + landed)


# ---------------------------------------------------------------- rows
def test_the_converted_airplane_has_a_quaternion_row_with_its_keys(sheet):
    widget, doc, stack, sel = sheet
    view = widget.view
    assert [(r.kind, r.label) for r in view.rows] == [("object", "Airplane (Euler XYZ)"),
                                                      ("track", "Rotation (Quaternion)")]
    group, row = view.rows
    track = doc.rotation_tracks[TRACK]
    assert len(track) == 65 and row.track_ids == (TRACK,) and group.track_ids == (TRACK,)
    assert len(view.keys_in_frames(row, -1e9, 1e9)) == 65
    unselected, selected = view.summary_split(group)                       # the summary has its keys
    np.testing.assert_allclose(unselected, np.asarray(track.times) * FPS)
    assert not selected.size
    assert view.key_frame_range() == (0.0, 96.0)
    assert "does not list" not in view.empty_message()
    tip = widget.channels.tooltip_at(widget.channels.toggle_rect(row, "mute").center() - QPoint(150, 0))
    assert tip.startswith("Airplane (Euler XYZ) · Quaternion Rotation — 65 keys")


def test_an_object_animated_only_by_a_track_gets_its_group_and_frame_all_fits_it(sheet, qtbot):
    widget, doc, stack, sel = sheet
    sel.select_objects(["plane"])                                            # the Airplane: a track only
    assert [(r.kind, r.label) for r in widget.view.rows] == [("object", "Airplane"), ("track", "Rotation (Quaternion)")]
    qtbot.keyClick(widget.canvas, Qt.Key.Key_Home)
    assert widget.canvas.frame_to_x(0) == pytest.approx(30.0)
    assert widget.canvas.frame_to_x(96) == pytest.approx(widget.canvas.width() - 30.0)
    qtbot.mouseClick(widget.only_selected_button, Left)                      # every row: both tracks listed
    kinds = {r.track_ids[0] for r in widget.view.rows if r.kind == "track"}
    assert {"plane_rot", "gimbal_quaternion_rotation", TRACK} <= kinds


def test_clicks_select_track_keys_and_the_channel_row_selects_them_all(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    track = doc.rotation_tracks[TRACK]
    k30, k45 = track_keys_between(doc, 30, 30)[0], track_keys_between(doc, 45, 45)[0]
    qtbot.mouseClick(canvas, Left, NoMod, canvas.key_pos(TRACK, k30))
    assert sel.keys == {(TRACK, k30)}
    qtbot.mouseClick(canvas, Left, Shift, canvas.key_pos(TRACK, k45))
    assert sel.keys == {(TRACK, k30), (TRACK, k45)}
    group_y = round(canvas.row_y(TRACK, "object"))                            # the summary diamond at 30
    qtbot.mouseClick(canvas, Left, NoMod, QPoint(round(canvas.frame_to_x(30)), group_y))
    assert sel.keys == {(TRACK, k30)}
    row = widget.view.index.find(TRACK, "track")
    qtbot.mouseClick(widget.channels, Left, NoMod, QPoint(60, round(RULER_HEIGHT_PX + row.center_px)))
    assert sel.keys == {(TRACK, k) for k in track.key_ids}
    qtbot.keyClick(canvas, Qt.Key.Key_A, Qt.KeyboardModifier.AltModifier)
    assert not sel.keys
    qtbot.keyClick(canvas, Qt.Key.Key_A)                                     # A: every key of the rows
    assert sel.keys == {(TRACK, k) for k in track.key_ids}


# ---------------------------------------------------------------- moving
def test_box_select_and_g_move_the_track_keys_and_undo_restores(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    before, before_frames = dumps_project(doc), frames(doc)
    box_select(qtbot, canvas, 30, 45)
    chosen = track_keys_between(doc, 30, 45)
    assert len(chosen) == 11 and sel.keys == {(TRACK, k) for k in chosen}
    track = doc.rotation_tracks[TRACK]
    moved_from = {track.index_of(k): float(track.times[track.index_of(k)]) * FPS for k in chosen}
    values = {k: track.values[track.index_of(k)].copy() for k in chosen}
    grab_by(qtbot, canvas, round(3.2 * PX_PER_FRAME))                        # 3.2 frames: snaps to 3
    expected = expected_after(before_frames, {i: f + 3 for i, f in moved_from.items()})
    assert frames(doc) == expected                                           # 46.5 and 48 were overwritten
    assert len(doc.rotation_tracks[TRACK]) == 63 and stack.count() == 1 and stack.text(0) == "Move Keys"
    after = doc.rotation_tracks[TRACK]
    for k in chosen:                                                         # each key took its quaternion along
        np.testing.assert_array_equal(after.values[after.index_of(k)], values[k])
    assert after.times[after.index_of(track_keys_between(doc, 33, 33)[0])] == 33 / FPS   # on the frame exactly
    stack.undo()
    assert dumps_project(doc) == before


def test_dragging_a_track_key_moves_it_by_whole_frames(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    kid = track_keys_between(doc, 60, 60)[0]
    start = canvas.key_pos(TRACK, kid)
    qtbot.mousePress(canvas, Left, NoMod, start)
    for i in range(1, 5):
        qtbot.mouseMove(canvas, start + QPoint(round(2.1 * PX_PER_FRAME * i / 4), 2))
        assert stack.count() == 0 or i == 0
    qtbot.mouseRelease(canvas, Left, NoMod, start + QPoint(round(2.1 * PX_PER_FRAME), 2))
    track = doc.rotation_tracks[TRACK]
    assert track.times[track.index_of(kid)] == 62 / FPS                      # past the key at 61.5: re-sorted
    assert np.all(np.diff(track.times) > 0) and len(track) == 65 and stack.count() == 1


def test_s_scales_track_keys_about_the_playhead_snapping_to_frames(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    doc.set_frame(48)
    before_frames = frames(doc)
    box_select(qtbot, canvas, 49.5, 57)
    chosen = track_keys_between(doc, 49.5, 57)
    track = doc.rotation_tracks[TRACK]
    y = round(canvas.row_y(TRACK, "track"))
    qtbot.mouseMove(canvas, QPoint(round(canvas.frame_to_x(58)), y))
    qtbot.keyClick(canvas, Qt.Key.Key_S)
    qtbot.mouseMove(canvas, QPoint(round(canvas.frame_to_x(68)), y))       # (68 - 48) / (58 - 48) = 2
    qtbot.keyClick(canvas, Qt.Key.Key_Return)
    scaled = {track.index_of(k): float(round(48 + (track.times[track.index_of(k)] * FPS - 48) * 2)) for k in chosen}
    assert frames(doc) == expected_after(before_frames, scaled)            # 51, 54, ..., 66; 60, 63, 66 overwritten
    assert stack.count() == 1 and stack.text(0) == "Scale Keys"


def test_one_g_moves_curve_keys_and_track_keys_in_one_undo_step(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    sel.select_objects(["gimbal_euler", "ball"])
    ball = [cid for cid, c in doc.curves.items() if c.target.startswith("ball/")]
    before = dumps_project(doc)
    curve_frames = {cid: np.asarray(doc.curves[cid].times) * FPS for cid in ball}
    qtbot.keyClick(canvas, Qt.Key.Key_A)
    assert any(c == TRACK for c, _ in sel.keys) and any(c in ball for c, _ in sel.keys)
    grab_by(qtbot, canvas, round(PX_PER_FRAME))                              # +1 frame, everything
    assert stack.count() == 1
    np.testing.assert_allclose(np.asarray(doc.rotation_tracks[TRACK].times) * FPS, np.arange(65) * 1.5 + 1)
    for cid in ball:
        np.testing.assert_allclose(np.asarray(doc.curves[cid].times) * FPS, curve_frames[cid] + 1)
    stack.undo()
    assert dumps_project(doc) == before


# ---------------------------------------------------------------- deleting, copying
def test_delete_removes_the_selected_track_keys_and_an_emptied_track(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    before = dumps_project(doc)
    box_select(qtbot, canvas, 30, 45)
    qtbot.keyClick(canvas, Qt.Key.Key_X)
    assert len(doc.rotation_tracks[TRACK]) == 54 and not track_keys_between(doc, 30, 45)
    assert stack.count() == 1 and stack.text(0) == "Delete 11 Keys · Airplane (Euler XYZ) · Quaternion Rotation"
    assert not sel.keys
    stack.undo()
    assert dumps_project(doc) == before and len(sel.keys) == 11             # undo reselects them
    qtbot.keyClick(canvas, Qt.Key.Key_A)
    qtbot.keyClick(canvas, Qt.Key.Key_Delete)                                # every key: the track goes
    assert TRACK not in doc.rotation_tracks
    assert widget.view.index.find(TRACK, "track") is None
    stack.undo()
    assert dumps_project(doc) == before and widget.view.index.find(TRACK, "track") is not None


def test_copy_and_paste_track_keys_at_the_playhead(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    box_select(qtbot, canvas, 0, 3)
    copied = [doc.rotation_tracks[TRACK].values[i].copy() for i in range(3)]
    qtbot.keyClick(canvas, Qt.Key.Key_C, Qt.KeyboardModifier.ControlModifier)
    qtbot.mouseClick(canvas, Left, NoMod, QPoint(round(canvas.frame_to_x(50)), 5))   # the ruler: frame 50
    qtbot.keyClick(canvas, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    track = doc.rotation_tracks[TRACK]
    assert len(track) == 68 and {50.0, 51.5, 53.0} <= set(frames(doc))
    for f, q in zip((50, 51.5, 53), copied):
        np.testing.assert_allclose(track.values[track.index_of(track_keys_between(doc, f, f)[0])], q)
    assert stack.count() == 1
    assert sel.keys == {(TRACK, k) for f in (50, 51.5, 53) for k in track_keys_between(doc, f, f)}


# ---------------------------------------------------------------- lock
def test_the_lock_toggle_blocks_edits_of_the_track(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    row = widget.view.index.find(TRACK, "track")
    assert widget.channels.flag_state(row, "lock") is False
    qtbot.mouseClick(widget.channels, Left, NoMod, widget.channels.toggle_rect(row, "lock").center().toPoint())
    assert doc.rotation_tracks[TRACK].lock and stack.count() == 1
    assert stack.text(0) == "Lock Airplane (Euler XYZ) · Quaternion Rotation"
    locked = doc.rotation_tracks[TRACK]
    told = []
    locked_channel_listeners.append(told.append)
    try:
        box_select(qtbot, canvas, 30, 45)
        assert len(sel.keys) == 11
        grab_by(qtbot, canvas, round(3 * PX_PER_FRAME))
        assert doc.rotation_tracks[TRACK] is locked and canvas.transform is None
        assert told and "Airplane (Euler XYZ) · Quaternion Rotation is locked" in told[-1]
        qtbot.keyClick(canvas, Qt.Key.Key_X)
        assert doc.rotation_tracks[TRACK] is locked
        start = canvas.key_pos(TRACK, track_keys_between(doc, 30, 30)[0])    # a drag does not move it either
        qtbot.mousePress(canvas, Left, NoMod, start)
        qtbot.mouseMove(canvas, start + QPoint(20, 0))
        qtbot.mouseRelease(canvas, Left, NoMod, start + QPoint(20, 0))
        assert doc.rotation_tracks[TRACK] is locked
    finally:
        locked_channel_listeners.remove(told.append)
    assert stack.count() == 1
    qtbot.mouseClick(widget.channels, Left, NoMod, widget.channels.toggle_rect(row, "lock").center().toPoint())
    assert not doc.rotation_tracks[TRACK].lock
    grab_by(qtbot, canvas, round(3 * PX_PER_FRAME))                          # unlocked: it moves
    assert stack.count() == 3 and 48.0 in frames(doc) and 30.0 not in frames(doc)


def test_pasting_onto_another_selected_quaternion_object_keys_its_track(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    box_select(qtbot, canvas, 0, 1.5)
    qtbot.keyClick(canvas, Qt.Key.Key_C, Qt.KeyboardModifier.ControlModifier)
    copied = doc.rotation_tracks[TRACK].values[:2].copy()
    sel.select_objects(["plane"])
    doc.set_frame(10)
    qtbot.keyClick(canvas, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    assert frames(doc, "plane_rot") == [0, 10, 11.5, 24, 48, 72, 96] and len(doc.rotation_tracks[TRACK]) == 65
    np.testing.assert_allclose(doc.rotation_tracks["plane_rot"].values[1:3], copied)
    assert stack.count() == 1 and stack.text(0).startswith("Paste 2 Keys · Airplane · Quaternion Rotation")
    sel.select_objects(["ball"])                            # an Euler object: its rotation takes no quaternion keys
    qtbot.keyClick(canvas, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    assert stack.count() == 1 and not any(t.target.startswith("ball/") for t in doc.rotation_tracks.values())


# ---------------------------------------------------------------- bones, mute, following the selection
def test_a_bone_in_quaternion_mode_has_its_row_in_the_bone_group(sheet, qtbot):
    widget, doc, stack, sel = sheet
    rig = "skin_arm_linear_rig"
    assert convert_rotation(EditorContext(doc, stack, sel), f"{rig}/bones[forearm]", "quaternion") is not None
    sel.select_bones([(rig, "forearm")])
    rows = [(r.kind, r.label) for r in widget.view.rows]
    assert ("object", "Arm rig (linear) ▸ forearm") in rows and rows[rows.index(("object", "Arm rig (linear) ▸ forearm"))
                                                                      + 1] == ("track", "Rotation (Quaternion)")
    row = next(r for r in widget.view.rows if r.kind == "track")
    assert row.bone == "forearm" and row.owner == f"{rig}/bones[forearm]"
    track = widget.view.row_channel(row)
    qtbot.mouseClick(widget.channels, Left, NoMod, QPoint(60, round(RULER_HEIGHT_PX + row.center_px - widget.view.scroll_px)))
    assert len(sel.keys) == len(track)
    qtbot.keyClick(widget.canvas, Qt.Key.Key_X)
    assert row.channel_id not in doc.rotation_tracks
    assert stack.text(stack.count() - 1).startswith(f"Delete {len(track)} Keys · Arm rig (linear) ▸ forearm")


def test_mute_toggle_of_a_track_row_is_one_undo_step_and_dims_its_keys(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    row = widget.view.index.find(TRACK, "track")
    kid = track_keys_between(doc, 60, 60)[0]

    def lightness():
        pos = canvas.key_pos(TRACK, kid)
        return canvas.grab().toImage().pixelColor(pos.x(), pos.y()).lightness()

    plain = lightness()
    qtbot.mouseClick(widget.channels, Left, NoMod, widget.channels.toggle_rect(row, "mute").center().toPoint())
    assert doc.rotation_tracks[TRACK].mute and stack.count() == 1
    assert stack.text(0) == "Mute Airplane (Euler XYZ) · Quaternion Rotation"
    assert lightness() < plain - 40
    group = widget.view.index.find(TRACK, "object")
    assert widget.channels.flag_state(group, "mute") is True                 # the group's only channel


def test_selecting_a_track_only_object_scrolls_its_rows_into_view(sheet, qtbot):
    widget, doc, stack, sel = sheet
    widget.resize(1000, 200)
    qtbot.mouseClick(widget.only_selected_button, Left)                      # every row: the list is long
    widget.view.scroll_px = widget.view.index.height_px                     # scrolled to the end
    widget.view.clamp_scroll(widget.canvas.height() - RULER_HEIGHT_PX)
    sel.select_objects(["plane"])
    rows = [r for r in widget.view.rows if r.group == "plane"]
    assert [r.kind for r in rows] == ["object", "track"]
    visible = widget.canvas.height() - RULER_HEIGHT_PX
    assert all(widget.view.scroll_px <= r.top_px and r.top_px + r.height_px <= widget.view.scroll_px + visible
               for r in rows)


def test_the_context_menu_copies_pastes_and_deletes_track_keys(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    box_select(qtbot, canvas, 0, 3)                      # track keys only: no curve key selected
    assert sel.keys and all(cid == TRACK for cid, _ in sel.keys)

    def menu_action(text):
        qtbot.mouseClick(canvas, Qt.MouseButton.RightButton, NoMod, QPoint(round(canvas.frame_to_x(70)), 120))
        menu = canvas._menu
        action = next(a for a in menu.actions() if a.text() == text)
        menu.close()
        return action

    copy = menu_action("Copy Keys")
    assert copy.isEnabled() and menu_action("Delete Keys").isEnabled()
    copy.trigger()
    qtbot.mouseClick(canvas, Left, NoMod, QPoint(round(canvas.frame_to_x(50)), 5))   # the ruler: frame 50
    paste = menu_action("Paste Keys at Playhead")
    assert paste.isEnabled()
    paste.trigger()
    assert len(doc.rotation_tracks[TRACK]) == 68 and {50.0, 51.5, 53.0} <= set(frames(doc))
    menu_action("Delete Keys").trigger()                 # the pasted keys are the selection
    assert len(doc.rotation_tracks[TRACK]) == 65 and not {50.0, 51.5, 53.0} & set(frames(doc))
    assert stack.count() == 2
    menu_action("Select All Keys").trigger()             # the track's keys with the curves'
    assert {(TRACK, k) for k in doc.rotation_tracks[TRACK].key_ids} <= sel.keys
