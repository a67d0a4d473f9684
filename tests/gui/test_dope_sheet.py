"""The dope sheet driven with real mouse and key events; assertions on the model."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QUndoStack, QWheelEvent
from PySide6.QtWidgets import QApplication

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui.dope_sheet.dope_sheet import DopeSheet
from animeditor.gui.selection import Selection
from animeditor.gui.keys.time_ruler import RULER_HEIGHT_PX
from animeditor.io.project.save import dumps_project

from .key_editor_samples import sample_document

pytestmark = pytest.mark.gui

FPS = 24.0
PX_PER_FRAME = 10.0
LEFT_FRAME = -2.0
Left = Qt.MouseButton.LeftButton
NoMod = Qt.KeyboardModifier.NoModifier


def frames_curve(target, frames, values=None, interp="bezier"):
    values = values if values is not None else [float(i) for i in range(len(frames))]
    return Curve.from_keys(target, [Key(f"k{i}", f / FPS, v, interp=interp) for i, (f, v) in enumerate(zip(frames, values))])


@pytest.fixture
def sheet(qtbot):
    doc = Document(fps=FPS, frame_start=0, frame_end=60)
    doc.apply_patch({("objects", "ball"): SceneObject(name="Ball"), ("objects", "cube"): SceneObject(name="Cube")})
    doc.apply_patch({
        ("curves", "bx"): frames_curve("ball/location[0]", [10, 20, 30]),
        ("curves", "by"): frames_curve("ball/location[1]", [10, 25], interp="linear"),
        ("curves", "cz"): frames_curve("cube/rotation_euler[2]", [5, 40], [0.0, math.pi]),
    })
    stack, sel = QUndoStack(), Selection()
    widget = DopeSheet(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(900, 360)
    widget.show()
    qtbot.waitExposed(widget)
    widget.view.axis.left_frame = LEFT_FRAME   # frame f at x = (f + 2) * 10: whole pixels
    widget.view.axis.px_per_frame = PX_PER_FRAME
    widget.canvas.update()
    widget.canvas.setFocus()
    return widget, doc, stack, sel


def frames_of(doc, cid):
    return list(np.round(doc.curves[cid].times * FPS, 9))


def drag(qtbot, widget, start: QPoint, end: QPoint, steps=4, release_modifier=NoMod, press_modifier=NoMod,
         before_release=None):
    qtbot.mousePress(widget, Left, press_modifier, start)
    for i in range(1, steps + 1):
        qtbot.mouseMove(widget, start + (end - start) * (i / steps))
    if before_release is not None:
        before_release()
    qtbot.mouseRelease(widget, Left, release_modifier, end)


def test_drag_a_key_two_frames_right_then_undo(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    before = dumps_project(doc)
    start = canvas.key_pos("bx", "k1")
    assert start.x() == (20 - LEFT_FRAME) * PX_PER_FRAME

    def during():
        assert stack.count() == 0 and frames_of(doc, "bx") == [10, 20, 30]  # a preview, not an edit

    drag(qtbot, canvas, start, start + QPoint(21, 3), before_release=during)  # 2.1 frames: snaps to 2
    assert frames_of(doc, "bx") == [10, 22, 30]
    assert doc.curves["bx"].times[1] == 22 / FPS
    assert stack.count() == 1
    stack.undo()
    assert doc.curves["bx"].times[1] == 20 / FPS
    assert dumps_project(doc) == before


def test_escape_during_a_drag_restores(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    original = doc.curves["bx"]
    start = canvas.key_pos("bx", "k0")
    drag(qtbot, canvas, start, start + QPoint(50, 0),
         before_release=lambda: qtbot.keyClick(canvas, Qt.Key.Key_Escape))
    assert doc.curves["bx"] is original
    assert stack.count() == 0
    assert widget.view.preview is None


def test_an_undo_during_a_drag_cancels_it(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    sel.select_keys([("bx", "k2")])
    qtbot.keyClick(canvas, Qt.Key.Key_Delete)
    start = canvas.key_pos("bx", "k0")
    drag(qtbot, canvas, start, start + QPoint(40, 0), before_release=stack.undo)  # brings k2 back
    assert frames_of(doc, "bx") == [10, 20, 30]
    assert stack.count() == 1 and stack.index() == 0


def test_alt_drag_does_not_snap(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    start = canvas.key_pos("bx", "k0")
    drag(qtbot, canvas, start, start + QPoint(15, 0), release_modifier=Qt.KeyboardModifier.AltModifier)
    assert doc.curves["bx"].times[0] * FPS == pytest.approx(11.5, abs=1e-9)


def test_click_selects_shift_extends_ctrl_toggles(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    qtbot.mouseClick(canvas, Left, NoMod, canvas.key_pos("bx", "k0"))
    assert sel.keys == {("bx", "k0")}
    qtbot.mouseClick(canvas, Left, Qt.KeyboardModifier.ShiftModifier, canvas.key_pos("by", "k1"))
    assert sel.keys == {("bx", "k0"), ("by", "k1")}
    qtbot.mouseClick(canvas, Left, Qt.KeyboardModifier.ControlModifier, canvas.key_pos("bx", "k0"))
    assert sel.keys == {("by", "k1")}
    empty = QPoint(canvas.key_pos("bx", "k0").x() + 45, canvas.key_pos("bx", "k0").y())
    qtbot.mouseClick(canvas, Left, NoMod, empty)
    assert sel.keys == frozenset()


def test_click_on_a_summary_diamond_selects_the_keys_under_it(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    x = round(canvas.frame_to_x(10))
    y = round(canvas.row_y("bx", kind="object"))
    qtbot.mouseClick(canvas, Left, NoMod, QPoint(x, y))
    assert sel.keys == {("bx", "k0"), ("by", "k0")}


def test_box_select_two_keys_and_delete(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    before = dumps_project(doc)
    a, b = canvas.key_pos("bx", "k1"), canvas.key_pos("by", "k1")   # frames 20 and 25, two rows
    drag(qtbot, canvas, QPoint(a.x() - 20, a.y() - 8), QPoint(b.x() + 20, b.y() + 8))
    assert sel.keys == {("bx", "k1"), ("by", "k1")}
    qtbot.keyClick(canvas, Qt.Key.Key_Delete)
    assert frames_of(doc, "bx") == [10, 30] and frames_of(doc, "by") == [10]
    assert stack.count() == 1
    stack.undo()
    assert dumps_project(doc) == before


def test_click_and_drag_on_the_ruler_scrub(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    y = RULER_HEIGHT_PX // 2
    qtbot.mouseClick(canvas, Left, NoMod, QPoint(round(canvas.frame_to_x(7)) + 3, y))  # 0.3 frame off: snaps
    assert doc.time_s == 7 / FPS
    drag(qtbot, canvas, QPoint(round(canvas.frame_to_x(7)), y), QPoint(round(canvas.frame_to_x(33)), y))
    assert doc.time_s == 33 / FPS
    assert stack.count() == 0


def test_copy_and_paste_at_the_playhead(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    qtbot.mouseClick(canvas, Left, NoMod, canvas.key_pos("bx", "k0"))
    qtbot.mouseClick(canvas, Left, Qt.KeyboardModifier.ShiftModifier, canvas.key_pos("bx", "k1"))
    qtbot.keyClick(canvas, Qt.Key.Key_C, Qt.KeyboardModifier.ControlModifier)
    qtbot.mouseClick(canvas, Left, NoMod, QPoint(round(canvas.frame_to_x(40)), 5))
    qtbot.keyClick(canvas, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    assert frames_of(doc, "bx") == [10, 20, 30, 40, 50]
    assert list(doc.curves["bx"].values[3:]) == [0.0, 1.0]
    assert stack.count() == 1


def test_i_inserts_keys_for_the_selected_object(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    sel.select_objects(["cube"])
    doc.set_time(12 / FPS)
    value_there = float(doc.curves["cz"].sample(np.array([12 / FPS]))[0])
    qtbot.keyClick(canvas, Qt.Key.Key_I)
    assert stack.count() == 1
    assert frames_of(doc, "cz") == [5, 12, 40]
    assert doc.curves["cz"].values[1] == pytest.approx(value_there)
    assert all(doc.curve_for(f"cube/{p}[{i}]") is not None for p in ("location", "scale") for i in range(3))
    # the new channels appear as rows
    assert widget.view.index.find(doc.curve_for("cube/scale[2]")[0]) is not None


def test_g_grabs_selected_keys_and_esc_cancels(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    sel.select_keys([("bx", "k0"), ("by", "k0")])
    start = QPoint(300, 150)
    qtbot.mouseMove(canvas, start)
    qtbot.keyClick(canvas, Qt.Key.Key_G)
    qtbot.mouseMove(canvas, start + QPoint(20, 0))
    qtbot.mouseMove(canvas, start + QPoint(31, 9))
    assert stack.count() == 0
    qtbot.mouseClick(canvas, Left, NoMod, start + QPoint(31, 9))
    assert frames_of(doc, "bx")[0] == 13 and frames_of(doc, "by")[0] == 13
    assert stack.count() == 1
    qtbot.keyClick(canvas, Qt.Key.Key_G)
    qtbot.mouseMove(canvas, start + QPoint(80, 0))
    qtbot.keyClick(canvas, Qt.Key.Key_Escape)
    qtbot.mouseClick(canvas, Left, NoMod, start + QPoint(80, 0))  # after Esc, a click is just a click
    assert frames_of(doc, "bx")[0] == 13 and stack.count() == 1


def test_an_undo_during_g_cancels_it(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    sel.select_keys([("bx", "k2")])
    qtbot.keyClick(canvas, Qt.Key.Key_Delete)
    sel.select_keys([("bx", "k0")])
    start = QPoint(300, 150)
    qtbot.mouseMove(canvas, start)
    qtbot.keyClick(canvas, Qt.Key.Key_G)
    qtbot.mouseMove(canvas, start + QPoint(40, 0))
    assert canvas.transform is not None and widget.view.preview is not None
    stack.undo()                                    # brings k2 back: the grab's curves are stale
    assert canvas.transform is None and widget.view.preview is None
    qtbot.mouseClick(canvas, Left, NoMod, start + QPoint(40, 0))   # a click, not a confirmation
    assert frames_of(doc, "bx") == [10, 20, 30]
    assert stack.count() == 1 and stack.index() == 0


def test_s_scales_selected_keys_about_the_playhead(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    doc.set_time(10 / FPS)
    sel.select_keys([("bx", "k1"), ("bx", "k2")])    # frames 20, 30
    y = round(canvas.row_y("bx"))
    qtbot.mouseMove(canvas, QPoint(round(canvas.frame_to_x(20)), y))
    qtbot.keyClick(canvas, Qt.Key.Key_S)
    qtbot.mouseMove(canvas, QPoint(round(canvas.frame_to_x(25)), y))   # (25 - 10) / (20 - 10) = 1.5
    qtbot.keyClick(canvas, Qt.Key.Key_Return)
    assert frames_of(doc, "bx") == [10, 25, 40]   # 10 + (t - 10) * 1.5
    assert stack.count() == 1
    qtbot.keyClick(canvas, Qt.Key.Key_S)
    qtbot.mousePress(canvas, Qt.MouseButton.RightButton, NoMod, QPoint(round(canvas.frame_to_x(60)), y))
    assert frames_of(doc, "bx") == [10, 25, 40] and stack.count() == 1


def test_wheel_zooms_about_the_cursor_and_home_frames_all(sheet, qtbot):
    widget, doc, stack, sel = sheet
    canvas = widget.canvas
    x = 250.0
    frame_under = canvas.x_to_frame(x)
    event = QWheelEvent(QPointF(x, 100), QPointF(canvas.mapToGlobal(QPoint(250, 100))), QPoint(0, 0), QPoint(0, 120),
                        Qt.MouseButton.NoButton, NoMod, Qt.ScrollPhase.NoScrollPhase, False)
    QApplication.sendEvent(canvas, event)
    assert widget.view.axis.px_per_frame == pytest.approx(PX_PER_FRAME * 1.2)
    assert canvas.x_to_frame(x) == pytest.approx(frame_under)
    qtbot.keyClick(canvas, Qt.Key.Key_Home)
    assert canvas.frame_to_x(5) == pytest.approx(30.0)                      # first key, after the margin
    assert canvas.frame_to_x(40) == pytest.approx(canvas.width() - 30.0)    # last key


def test_collapsing_a_group_hides_its_channels(sheet, qtbot):
    widget, doc, stack, sel = sheet
    rows_before = len(widget.view.rows)
    y = round(RULER_HEIGHT_PX + widget.view.index.find("bx", "object").center_px)
    qtbot.mouseClick(widget.channels, Left, NoMod, QPoint(8, y))
    assert len(widget.view.rows) == rows_before - 2
    assert widget.view.index.find("bx") is None


def _close(color, expected, tolerance=40):
    return all(abs(a - b) <= tolerance for a, b in zip((color.red(), color.green(), color.blue()),
                                                       (expected.red(), expected.green(), expected.blue())))


def test_screenshot_of_a_sample_document(qtbot, tmp_path):
    import os

    from animeditor.gui.keys import theme
    doc = sample_document()
    stack, sel = QUndoStack(), Selection()
    sel.select_objects(["ball"])
    sel.select_keys([("ball/location[1]", "k2"), ("cube/scale[0]", "k1")])
    doc.set_frame(30)
    widget = DopeSheet(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(1100, 330)
    widget.show()
    qtbot.waitExposed(widget)
    image = widget.canvas.grab().toImage()
    out = os.environ.get("ANIMEDITOR_SCREENSHOTS", str(tmp_path))
    widget.grab().save(os.path.join(out, "dope_sheet.png"))
    canvas = widget.canvas
    selected = canvas.key_pos("ball/location[1]", "k2")
    assert _close(image.pixelColor(selected), theme.SELECTED)
    bezier = canvas.key_pos("ball/location[1]", "k4")
    assert _close(image.pixelColor(bezier), theme.KEY_FILL[0])
    constant = canvas.key_pos("ball/scale[1]", "k1")
    assert _close(image.pixelColor(constant), theme.KEY_FILL[2])
    outside = QPoint(round(canvas.frame_to_x(-2)), round(canvas.row_y("ball/location[1]")))
    inside = QPoint(round(canvas.frame_to_x(2)), outside.y())
    assert image.pixelColor(outside).value() < image.pixelColor(inside).value()   # frame range shading
