"""Quaternion rotation tracks in the curve editor (issue #17): each listed track is four component
curves W X Y Z sampled from the track, framed with the curves, read-only (clicks, box selects and G
leave them; a click on one says where they are edited), with the channel toggles. Real events."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pyqtgraph as pg
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QUndoStack

from animeditor.gui import commands
from animeditor.gui.curve_editor.curve_editor import CurveEditor
from animeditor.gui.curve_editor.tracks import READ_ONLY_MESSAGE
from animeditor.gui.keys import theme
from animeditor.gui.selection import Selection
from animeditor.io.project.load import load_project

from .rotation_helpers import dark_theme, screenshot_dir  # noqa: F401 - fixtures

pytestmark = pytest.mark.gui

SHOWCASE = Path(__file__).resolve().parents[2] / "examples" / "showcase.animproj"
Left = Qt.MouseButton.LeftButton
NoMod = Qt.KeyboardModifier.NoModifier
TRACK = "plane_rot"   # the showcase's airplane, converted to quaternion mode: a rotation track, no curves


@pytest.fixture(autouse=True)
def every_mouse_move():
    old = pg.getConfigOption("mouseRateLimit")
    pg.setConfigOption("mouseRateLimit", -1)
    yield
    pg.setConfigOption("mouseRateLimit", old)


@pytest.fixture
def editor(qtbot, qapp):
    doc = load_project(SHOWCASE)
    stack, sel = QUndoStack(), Selection()
    sel.select_objects(["plane"])
    widget = CurveEditor(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(1100, 460)
    widget.show()
    qtbot.waitExposed(widget)
    yield widget, doc, stack, sel
    widget.close()
    widget.deleteLater()
    qapp.processEvents()


@pytest.fixture
def told():
    said: list[str] = []

    def listen(_stack, text):
        said.append(text)

    commands.status_listeners.append(listen)
    yield said
    commands.status_listeners.remove(listen)


def test_the_converted_airplane_lists_w_x_y_z_and_the_plot_draws_the_sampled_track(editor):
    widget, doc, stack, sel = editor
    lst = widget.channel_list
    assert [lst.item(i).text() for i in range(lst.count())] == [
        "Airplane", "Airplane · Quaternion W", "Airplane · Quaternion X", "Airplane · Quaternion Y",
        "Airplane · Quaternion Z"]
    assert widget.displayed_ids() == [] and widget.displayed_tracks() == [(TRACK, k) for k in range(4)]
    assert widget.empty_hint() == "" and not widget.empty_label.isVisible()
    track, fps = doc.rotation_tracks[TRACK], doc.fps
    (x0, x1), _ = widget.view_box.viewRange()
    for k in range(4):
        samples = widget.track_samples((TRACK, k))
        assert samples.solid_x.size > widget.view_box.width() / 4          # the plot's resolution
        assert np.array_equal(samples.solid_y, track.sample(samples.solid_x / fps)[:, k])
        finite = np.isfinite(samples.dashed_x)
        assert np.array_equal(samples.dashed_y[finite], track.sample(samples.dashed_x[finite] / fps)[:, k])
        assert samples.solid_x[0] == track.times[0] * fps and samples.solid_x[-1] == track.times[-1] * fps
        marks = widget.track_marks((TRACK, k))
        assert np.array_equal(marks.x, track.times * fps)
        assert np.array_equal(marks.y, track.sample(track.times)[:, k]) and not marks.selected.any()
    # the static layer holds their paths (four, one per component) and draws the keys
    assert len(widget.static_curves._curves) == 4
    image = widget.plot.grab().toImage()
    for k in range(4):
        marks = widget.track_marks((TRACK, k))
        pos = widget.plot_pos(float(marks.x[1]), float(marks.y[1]))
        color = image.pixelColor(widget.plot.viewport().mapTo(widget.plot, pos))
        assert all(abs(a - b) <= 40 for a, b in zip(color.getRgb()[:3], theme.CURVE_KEY.getRgb()[:3]))


def test_home_and_follow_selection_frame_the_components(editor, qtbot):
    widget, doc, stack, sel = editor
    track, fps = doc.rotation_tracks[TRACK], doc.fps
    values = track.sample(np.linspace(track.times[0], track.times[-1], 200))
    widget.view_box.setRange(xRange=(300, 320), yRange=(5, 6), padding=0)
    widget.plot.setFocus()
    qtbot.keyClick(widget.plot, Qt.Key.Key_Home)
    (x0, x1), (y0, y1) = widget.view_box.viewRange()
    assert x0 <= track.times[0] * fps and x1 >= track.times[-1] * fps
    assert y0 <= values.min() and y1 >= values.max() and y1 - y0 < 3 * (values.max() - values.min())
    sel.select_objects(["ball"])                                           # follows the selection
    assert widget.displayed_tracks() == [] and widget.displayed_ids() == ["ball_x", "ball_y"]
    (_, _), (b0, b1) = widget.view_box.viewRange()
    assert b1 - b0 > 5                                                     # the ball's ±3
    sel.select_objects(["plane"])
    (_, _), (p0, p1) = widget.view_box.viewRange()
    assert (p0, p1) == pytest.approx((y0, y1))


def test_track_keys_are_read_only_a_click_says_where_they_are_edited(editor, qtbot, told):
    widget, doc, stack, sel = editor
    sel.select_objects(["plane", "ball"])
    widget.frame_all()
    track = doc.rotation_tracks[TRACK]
    chosen = (TRACK, track.key_ids[1])
    sel.select_keys([chosen])                                              # as the dope sheet selects them
    marks = widget.track_marks((TRACK, 0))
    assert marks.selected.tolist() == [i == 1 for i in range(len(track))]   # shown selected here too
    viewport = widget.plot.viewport()
    qtbot.mouseClick(viewport, Left, NoMod, widget.plot_pos(float(marks.x[2]), float(marks.y[2])))
    assert sel.keys == {chosen} and told[-1] == READ_ONLY_MESSAGE           # the click selected nothing
    # a box over everything selects the curves' keys only, and G moves only those
    (x0, x1), (y0, y1) = widget.view_box.viewRange()
    first, last = widget.plot_pos(x0 + 0.01 * (x1 - x0), y1 - 0.01 * (y1 - y0)), \
        widget.plot_pos(x1 - 0.01 * (x1 - x0), y0 + 0.01 * (y1 - y0))
    qtbot.mousePress(viewport, Left, NoMod, first)
    for i in range(1, 6):
        qtbot.mouseMove(viewport, first + (last - first) * (i / 5))
    qtbot.mouseRelease(viewport, Left, NoMod, last)
    assert sel.keys and {cid for cid, _ in sel.keys} == {"ball_x", "ball_y"}
    before = doc.curves["ball_x"]
    start = widget.plot_pos(30.0, 0.5)
    qtbot.mouseMove(viewport, start)
    qtbot.keyClick(widget.plot, Qt.Key.Key_G)
    qtbot.mouseMove(viewport, start + QPoint(40, 0))
    qtbot.mouseClick(viewport, Left, NoMod, start + QPoint(40, 0))
    assert doc.curves["ball_x"] is not before and stack.count() == 1
    assert doc.rotation_tracks[TRACK] is track                            # untouched


def test_the_toggles_hide_mute_and_solo_the_components(editor, qtbot):
    widget, doc, stack, sel = editor
    lst = widget.channel_list
    qtbot.mouseClick(lst.viewport(), Left, NoMod, lst.toggle_pos((TRACK, 2), "solo"))
    assert widget.displayed_tracks() == [(TRACK, 2)] and stack.count() == 0
    qtbot.mouseClick(lst.viewport(), Left, NoMod, lst.toggle_pos((TRACK, 2), "solo"))
    assert widget.displayed_tracks() == [(TRACK, k) for k in range(4)]
    qtbot.mouseClick(lst.viewport(), Left, NoMod, lst.toggle_pos((TRACK, 0), "hide"))   # the track's flag
    assert doc.rotation_tracks[TRACK].hide and stack.count() == 1 and widget.displayed_tracks() == []
    assert all(lst.states(item)["hide"] is True for item in lst.track_items())
    assert "hidden" in widget.empty_label.text()
    widget.plot.setFocus()
    qtbot.keyClick(widget.plot, Qt.Key.Key_H, Qt.KeyboardModifier.AltModifier)          # Alt+H shows it again
    assert not doc.rotation_tracks[TRACK].hide and len(widget.displayed_tracks()) == 4
    qtbot.mouseClick(lst.viewport(), Left, NoMod, lst.toggle_pos("plane", "mute"))      # the group's toggle
    assert doc.rotation_tracks[TRACK].mute and stack.count() == 3
    # picking a component row narrows the plot to it
    lst.item_for((TRACK, 3)).setSelected(True)
    assert widget.displayed_tracks() == [(TRACK, 3)]


def test_screenshot_of_the_quaternion_components(editor, qtbot, dark_theme, screenshot_dir):
    widget, doc, stack, sel = editor
    sel.select_objects(["plane", "ball"])
    doc.set_frame(40)
    widget.frame_all()
    qtbot.wait(50)
    path = os.path.join(screenshot_dir, "curve_editor_quaternion.png")
    assert widget.grab().save(path) and os.path.getsize(path) > 0
    assert len(widget.displayed_tracks()) == 4 and widget.displayed_ids() == ["ball_x", "ball_y"]


def test_a_bones_track_is_listed_under_the_bone_and_normalize_scales_the_components(qtbot, qapp):
    from animeditor.core.document import Document
    from animeditor.core.rotation.euler import quat_from_euler
    from animeditor.core.rotation.track import RotationTrack
    from animeditor.core.scene_object import SceneObject

    doc = Document(fps=24.0, frame_start=0, frame_end=48)
    doc.set_object("rig", SceneObject("Rig", kind="armature", data={"armature": {"bones": [
        {"name": "arm", "parent": None, "length": 1.0, "rotation_mode": "quaternion"},
        {"name": "hand", "parent": "arm", "length": 0.5, "rotation_mode": "quaternion"}]}}))
    for bone, turn in (("arm", 60.0), ("hand", 120.0)):
        keys = [(f"k{i}", t, tuple(quat_from_euler(np.radians([0.0, turn * i, 0.0]), "XYZ")), "slerp")
                for i, t in enumerate((0.0, 1.0, 2.0))]
        doc.set_rotation_track(f"{bone}_rot", RotationTrack.from_keys(f"rig/bones[{bone}]/rotation_quaternion", keys))
    stack, sel = QUndoStack(), Selection()
    sel.select_bones([("rig", "hand")])
    widget = CurveEditor(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(900, 400)
    widget.show()
    qtbot.waitExposed(widget)
    try:
        lst = widget.channel_list
        assert [lst.item(i).text() for i in range(lst.count())] == ["Rig ▸ hand"] + [
            f"Rig ▸ hand · Quaternion {c}" for c in "WXYZ"]
        assert widget.displayed_tracks() == [("hand_rot", k) for k in range(4)]
        qtbot.mouseClick(widget.normalize_button, Left)
        for k in (0, 2):   # the components that move (x and z stay 0: flat, drawn at 0)
            y = widget.track_samples(("hand_rot", k)).solid_y
            assert y.min() == pytest.approx(-1.0) and y.max() == pytest.approx(1.0)
        sel.select_objects(["rig"])   # the armature: both bones' tracks, in bone order
        assert [c[0] for c in widget.displayed_tracks()] == ["arm_rot"] * 4 + ["hand_rot"] * 4
    finally:
        widget.close()
        widget.deleteLater()
        qapp.processEvents()
