"""The transport bar driven with real clicks and typing: play/stop/jump/step, the frame fields (undoable),
the fps field, loop and the auto-key toggle; playback backwards."""

from __future__ import annotations

import math

import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QUndoStack

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui.context import EditorContext
from animeditor.gui.selection import Selection
from animeditor.gui.transport import glyphs
from animeditor.gui.transport.playback import Playback
from animeditor.gui.transport.transport_bar import TransportBar

from .editor_fixtures import editor_env, make_window  # noqa: F401

pytestmark = pytest.mark.gui

FPS = 24.0
Left = Qt.MouseButton.LeftButton


class FakeClock:
    def __init__(self):
        self.now = 50.0

    def __call__(self):
        return self.now


def _tick(pb, clock, seconds):
    clock.now += seconds
    pb._on_timer_timeout()


@pytest.fixture
def bar(qtbot):
    doc = Document(fps=FPS, frame_start=0, frame_end=96)
    doc.apply_patch({("objects", "ball"): SceneObject(name="Ball"), ("objects", "cube"): SceneObject(name="Cube")})
    doc.apply_patch({
        ("curves", "bx"): Curve.from_keys("ball/location[0]", [Key(f"k{f}", f / FPS, 0.0) for f in (10, 30)]),
        ("curves", "cz"): Curve.from_keys("cube/location[2]", [Key(f"k{f}", f / FPS, 0.0) for f in (20, 50)]),
    })
    ctx = EditorContext(doc, QUndoStack(), Selection())
    pb = Playback(doc)
    clock = FakeClock()
    pb._clock = clock
    widget = TransportBar(ctx, pb)
    qtbot.addWidget(widget)
    widget.show()
    qtbot.waitExposed(widget)
    yield widget, ctx, pb, clock
    pb.pause()


def _type(qtbot, field, text):
    qtbot.mouseDClick(field, Left)
    field.lineEdit().selectAll()
    qtbot.keyClicks(field.lineEdit(), text)
    qtbot.keyClick(field.lineEdit(), Qt.Key.Key_Return)


def test_play_pause_and_stop_go_back_to_where_playback_started(bar, qtbot):
    widget, ctx, pb, clock = bar
    doc = ctx.document
    doc.set_frame(12)
    qtbot.mouseClick(widget.play_button, Left)
    assert pb.playing and not pb.reverse
    assert widget.play_button.icon().cacheKey() == glyphs.icon("pause").cacheKey()
    _tick(pb, clock, 0.5)
    assert math.isclose(doc.frame, 24)
    assert widget.frame_field.value() == 24             # the field follows the playhead
    qtbot.mouseClick(widget.play_button, Left)           # pause: stays where it is
    assert not pb.playing and math.isclose(doc.frame, 24)
    assert widget.play_button.icon().cacheKey() == glyphs.icon("play").cacheKey()
    qtbot.mouseClick(widget.play_button, Left)
    _tick(pb, clock, 0.25)
    assert math.isclose(doc.frame, 30)
    qtbot.mouseClick(widget.stop_button, Left)           # stop: back to where this playback started
    assert not pb.playing and math.isclose(doc.frame, 24)


def test_play_reverse_runs_backwards_wraps_with_loop_and_stops_without(bar, qtbot):
    widget, ctx, pb, clock = bar
    doc = ctx.document
    doc.set_frame(6)
    qtbot.mouseClick(widget.play_reverse_button, Left)
    assert pb.playing and pb.reverse
    assert widget.play_reverse_button.icon().cacheKey() == glyphs.icon("pause").cacheKey()
    _tick(pb, clock, 0.125)                               # 3 frames back
    assert math.isclose(doc.frame, 3)
    _tick(pb, clock, 0.25)                                # 9 frames back from 6: 0, then wraps to 96, 95, 94
    assert math.isclose(doc.frame, 94)
    qtbot.mouseClick(widget.play_button, Left)            # play forwards turns round in place
    assert pb.playing and not pb.reverse
    _tick(pb, clock, 0.125)                               # 3 frames on from 94: 95, 96, then 0 again
    assert math.isclose(doc.frame, 0)
    qtbot.mouseClick(widget.play_button, Left)
    qtbot.mouseClick(widget.loop_button, Left)            # loop off
    assert pb.loop is False and not widget.loop_button.isChecked()
    doc.set_frame(2)
    qtbot.mouseClick(widget.play_reverse_button, Left)
    with qtbot.waitSignal(pb.playing_changed, check_params_cb=lambda playing: playing is False):
        _tick(pb, clock, 1.0)
    assert math.isclose(doc.frame, 0) and not pb.playing


def test_reverse_from_the_start_plays_from_the_end(qtbot):
    doc = Document(fps=10.0, frame_start=5, frame_end=20)
    pb = Playback(doc)
    clock = FakeClock()
    pb._clock = clock
    doc.set_frame(5)
    pb.play_reverse()
    assert math.isclose(doc.frame, 20)
    _tick(pb, clock, 0.55)
    assert math.isclose(doc.frame, 15)
    pb.toggle_reverse()
    assert not pb.playing


def test_jump_buttons_and_key_jumps_follow_the_selection(bar, qtbot):
    widget, ctx, pb, clock = bar
    doc = ctx.document
    doc.set_frame(40)
    qtbot.mouseClick(widget.jump_start_button, Left)
    assert doc.frame == 0
    qtbot.mouseClick(widget.jump_end_button, Left)
    assert doc.frame == 96
    qtbot.mouseClick(widget.prev_key_button, Left)        # no selection: every object's keys
    assert math.isclose(doc.frame, 50)
    qtbot.mouseClick(widget.prev_key_button, Left)
    assert math.isclose(doc.frame, 30)
    ctx.selection.select_objects(["ball"])
    qtbot.mouseClick(widget.prev_key_button, Left)        # the ball's keys only: 10, not the cube's 20
    assert math.isclose(doc.frame, 10)
    qtbot.mouseClick(widget.next_key_button, Left)
    assert math.isclose(doc.frame, 30)
    with qtbot.waitSignal(widget.status_message) as said:
        qtbot.mouseClick(widget.next_key_button, Left)    # no later key of the ball: stays, and says so
    assert math.isclose(doc.frame, 30) and "No later key" in said.args[0]


def test_typing_a_frame_jumps_there(bar, qtbot):
    widget, ctx, pb, clock = bar
    _type(qtbot, widget.frame_field, "42")
    assert ctx.document.frame == 42
    assert ctx.undo_stack.count() == 0   # moving the playhead is not an edit


def test_start_and_end_fields_edit_the_frame_range_one_undo_step_each(bar, qtbot):
    widget, ctx, pb, clock = bar
    doc, stack = ctx.document, ctx.undo_stack
    _type(qtbot, widget.end_field, "120")
    assert (doc.frame_start, doc.frame_end) == (0, 120)
    assert stack.count() == 1 and stack.text(0) == "Frame range 0–120"
    _type(qtbot, widget.start_field, "10")
    assert (doc.frame_start, doc.frame_end) == (10, 120) and stack.count() == 2
    _type(qtbot, widget.start_field, "150")                 # past the end: the end goes along
    assert (doc.frame_start, doc.frame_end) == (150, 150)
    assert widget.end_field.value() == 150 and stack.count() == 3
    stack.undo()
    assert (doc.frame_start, doc.frame_end) == (10, 120)
    assert (widget.start_field.value(), widget.end_field.value()) == (10, 120)   # the fields follow undo
    stack.undo()
    stack.undo()
    assert (doc.frame_start, doc.frame_end) == (0, 96)
    _type(qtbot, widget.end_field, "96")                    # unchanged: nothing pushed
    assert stack.count() == 3 and stack.index() == 0


def test_fps_field_takes_a_typed_rate_and_refuses_nonsense(bar, qtbot):
    widget, ctx, pb, clock = bar
    doc, stack = ctx.document, ctx.undo_stack
    _type(qtbot, widget.fps_field, "30 fps")
    assert doc.fps == 30.0 and stack.count() == 1 and stack.text(0) == "Frame rate 30 fps"
    with qtbot.waitSignal(widget.status_message) as said:
        _type(qtbot, widget.fps_field, "fast")
    assert doc.fps == 30.0 and stack.count() == 1
    assert widget.fps_field.property("invalid") is True
    assert "not a number" in widget.fps_field.toolTip() and "not changed" in said.args[0]
    _type(qtbot, widget.fps_field, "0")
    assert doc.fps == 30.0 and "above 0" in widget.fps_field.toolTip()
    index = widget.fps_field.findData(25.0)
    widget.fps_field.setCurrentIndex(index)
    widget.fps_field.activated.emit(index)                  # chosen from the list
    assert doc.fps == 25.0 and stack.count() == 2
    assert widget.fps_field.property("invalid") is False
    stack.undo()
    assert doc.fps == 30.0 and widget.fps_field.currentText() == "30 fps"


def test_auto_key_toggle_flips_the_context_and_turns_red(bar, qtbot):
    widget, ctx, pb, clock = bar
    assert ctx.auto_key is False and not widget.auto_key_button.isChecked()   # off by default, as Blender
    off = widget.auto_key_button.grab().toImage()
    qtbot.mouseClick(widget.auto_key_button, Left)
    assert ctx.auto_key is True and widget.auto_key_button.isChecked()
    on = widget.auto_key_button.grab().toImage()
    corner_on, corner_off = on.pixelColor(3, on.height() // 2), off.pixelColor(3, off.height() // 2)
    assert corner_on.red() > 150 and corner_on.red() > 2 * corner_on.green()   # the recording red
    assert corner_off.red() < 100
    qtbot.mouseClick(widget.auto_key_button, Left)
    assert ctx.auto_key is False
    ctx.auto_key = True            # changed elsewhere (a menu): the button shows it when synced
    widget.sync_auto_key()
    assert widget.auto_key_button.isChecked()


def test_loop_follows_the_playback_setting(bar, qtbot):
    widget, ctx, pb, clock = bar
    assert widget.loop_button.isChecked() is pb.loop is True
    pb.loop = False                  # the Playback menu's Loop
    assert not widget.loop_button.isChecked()


def test_a_new_document_is_shown(bar, qtbot):
    widget, ctx, pb, clock = bar
    other = Document(fps=30.0, frame_start=5, frame_end=40)
    ctx.set_document(other)
    pb.set_document(other)
    widget.set_document(other)
    assert (widget.start_field.value(), widget.end_field.value()) == (5, 40)
    assert widget.fps_field.currentText() == "30 fps"
    _type(qtbot, widget.end_field, "50")
    assert other.frame_end == 50


def test_the_bars_own_keys(bar, qtbot):
    from animeditor.gui.keymap import table

    widget, ctx, pb, clock = bar
    assert widget.keymap_editor == "timeline" and table("timeline").command_for("Escape") == "stop"
    doc = ctx.document
    doc.set_frame(10)
    assert widget.run_command("stop") is False          # not playing: Esc is left to others
    pb.play()
    _tick(pb, clock, 0.5)
    assert widget.run_command("stop") is True and not pb.playing and math.isclose(doc.frame, 10)
    assert widget.run_command("toggle_auto_key") and ctx.auto_key is True
    assert widget.run_command("toggle_loop") and pb.loop is False
    assert widget.run_command("no_such_command") is False


def test_the_window_has_the_bar_along_its_bottom(make_window, qtbot):
    from PySide6.QtCore import Qt as _Qt

    window = make_window()
    bar = window.transport
    assert window.toolBarArea(window.transport_toolbar) == _Qt.ToolBarArea.BottomToolBarArea
    assert bar.isVisible() and bar.mapTo(window, bar.rect().topLeft()).y() > window.height() // 2
    _type(qtbot, bar.end_field, "120")
    assert window.document.frame_end == 120 and window.undo_stack.count() == 1
    assert "range 0–120" in window.time_label.text()
    qtbot.mouseClick(bar.loop_button, Left)                    # the bar and the Playback menu agree
    assert window.playback.loop is False and not window.actions_.loop.isChecked()
    window.actions_.loop.trigger()
    assert bar.loop_button.isChecked()
    qtbot.mouseClick(bar.auto_key_button, Left)
    assert window.editor_context.auto_key is True


def test_screenshot_of_the_dope_sheet_and_the_transport_bar(make_window, qapp, qtbot, tmp_path):
    """docs/screenshots/dope_sheet_transport.png (with ANIMEDITOR_SCREENSHOTS=1): the bottom of the
    window on the showcase, the Ball selected (Only Selected), Location X muted and Location Z locked,
    auto-key on, playing."""
    import os
    from pathlib import Path

    from PySide6.QtCore import QRect

    from animeditor.core.channel_flags import set_channel_flags
    from animeditor.gui.app.launch import apply_dark_theme
    from animeditor.io.project.load import load_project

    root = Path(__file__).resolve().parents[2]
    apply_dark_theme(qapp)
    doc = load_project(root / "examples" / "showcase.animproj")
    window = make_window(doc, show=False)
    window.resize(1400, 900)
    window.show()
    qtbot.waitExposed(window)
    qtbot.wait(200)
    window.selection.select_objects(["ball", "wobbler"])
    by_target = {c.target: cid for cid, c in doc.curves.items()}
    doc.apply_patch(set_channel_flags(doc, [("curves", by_target["ball/location[0]"])], mute=True))
    locked = by_target.get("ball/location[2]") or by_target["ball/location[1]"]
    doc.apply_patch(set_channel_flags(doc, [("curves", locked)], lock=True))
    window.selection.select_keys([(locked, doc.curves[locked].key_ids[-1])])
    window.transport.set_auto_key(True)
    doc.set_frame(30)
    window.playback._clock = lambda: 0.0     # "playing" but held still on frame 30 for the picture
    window.playback.play()
    qtbot.wait(100)
    top = window.dope_sheet_dock.mapTo(window, window.dope_sheet_dock.rect().topLeft()).y()
    bottom = window.transport_toolbar.mapTo(window, window.transport_toolbar.rect().bottomLeft()).y()
    image = window.grab(QRect(0, top, window.width(), bottom - top + 1)).toImage()
    window.playback.pause()
    out = root / "docs" / "screenshots" if os.environ.get("ANIMEDITOR_SCREENSHOTS") == "1" else tmp_path
    image.save(str(out / "dope_sheet_transport.png"))
    channels = window.dope_sheet.channels
    assert [r.group for r in window.dope_sheet.view.rows if r.kind == "object"] == ["ball", "wobbler"]
    assert channels.flag_state(window.dope_sheet.view.index.find(locked), "lock") is True
    red = image.pixelColor(window.transport.auto_key_button.mapTo(window, QPoint(3, 8)) - QPoint(0, top))
    assert red.red() > 150 and red.red() > 2 * red.green()


def _drag_field(qtbot, field, dx, steps=5):
    start = field.rect().center()
    qtbot.mousePress(field, Left, Qt.KeyboardModifier.NoModifier, start)
    for i in range(1, steps + 1):
        qtbot.mouseMove(field, start + QPoint(round(dx * i / steps), 0))
    qtbot.mouseRelease(field, Left, Qt.KeyboardModifier.NoModifier, start + QPoint(dx, 0))


def test_dragging_the_frame_fields_scrubs_and_a_range_drag_is_one_undo_step(bar, qtbot):
    widget, ctx, pb, clock = bar
    doc, stack = ctx.document, ctx.undo_stack
    doc.set_frame(20)
    _drag_field(qtbot, widget.frame_field, 50)            # 5 px a frame, as Blender's fields
    assert doc.frame > 25 and doc.frame == widget.frame_field.value()
    assert stack.count() == 0
    _drag_field(qtbot, widget.end_field, -40)
    assert doc.frame_end < 96
    assert stack.count() == 1 and stack.text(0) == f"Frame range 0–{doc.frame_end}"   # says where it ended
    stack.undo()
    assert doc.frame_end == 96 and widget.end_field.value() == 96
    _type(qtbot, widget.start_field, "2*12")              # an expression
    assert doc.frame_start == 24


def test_a_frame_field_refuses_text_that_is_not_a_frame(bar, qtbot):
    widget, ctx, pb, clock = bar
    _type(qtbot, widget.end_field, "abc")
    assert ctx.document.frame_end == 96 and ctx.undo_stack.count() == 0
    assert widget.end_field.invalid_reason()                         # red, with the reason in its tooltip
    assert "abc" in widget.end_field.toolTip() or widget.end_field.invalid_reason() in widget.end_field.toolTip()
