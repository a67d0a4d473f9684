"""Channel toggles as editor commands: one undo step each, readable labels, locked channels refused."""

from __future__ import annotations

import pytest
from PySide6.QtGui import QUndoStack

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.scene_object import SceneObject
from animeditor.gui import commands
from animeditor.gui.context import EditorContext
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.keys.channel_flags import flag_state, toggle_channel_flag, visible_curve_ids
from animeditor.gui.object_commands import set_property
from animeditor.gui.selection import Selection
from animeditor.io.project.save import dumps_project

pytestmark = pytest.mark.gui


@pytest.fixture
def ctx(qapp):
    doc = Document(fps=24, frame_start=0, frame_end=48)
    doc.apply_patch({("objects", "ball"): SceneObject(name="Ball", properties={"location": (1.0, 2.0, 3.0)})})
    doc.apply_patch({
        ("curves", "bx"): Curve.from_keys("ball/location[0]", [Key("a", 0.0, 0.0), Key("b", 1.0, 10.0)]),
        ("curves", "bz"): Curve.from_keys("ball/location[2]", [Key("a", 0.0, 1.0), Key("b", 1.0, 3.0)]),
    })
    return EditorContext(doc, QUndoStack(), Selection())


@pytest.fixture
def messages():
    got: list[str] = []
    commands.locked_channel_listeners.append(got.append)
    yield got
    commands.locked_channel_listeners.remove(got.append)


def test_toggling_mute_is_one_undo_step_with_a_readable_label(ctx):
    doc, stack = ctx.document, ctx.undo_stack
    before = dumps_project(doc)
    assert toggle_channel_flag(ctx, [("curves", "bz")], "mute") is True
    assert stack.count() == 1 and stack.text(0) == "Mute Ball · Location Z"
    assert evaluate(doc, 0.5).objects["ball"].location[2] == 3.0
    stack.undo()
    assert dumps_project(doc) == before
    stack.redo()
    # the object group: mixed → all on, then all off
    assert flag_state(doc, ["ball"], "mute") is None
    assert toggle_channel_flag(ctx, ["ball"], "mute") is True and flag_state(doc, ["ball"], "mute") is True
    assert stack.text(stack.count() - 1) == "Mute Ball · Location X"   # the one that changed
    assert toggle_channel_flag(ctx, ["ball"], "mute") is False
    assert stack.text(stack.count() - 1) == "Unmute Ball (2 channels)"
    assert toggle_channel_flag(ctx, ["ball/location[0]"], "hide") is True
    assert visible_curve_ids(doc, ["bx", "bz"]) == ["bz"]
    with pytest.raises(ValueError):
        toggle_channel_flag(ctx, ["ball"], "solo")


def test_locked_channels_refuse_key_edits_and_say_so(ctx, messages):
    doc, stack, sel = ctx.document, ctx.undo_stack, ctx.selection
    toggle_channel_flag(ctx, [("curves", "bz")], "lock")
    locked = doc.curves["bz"]
    count = stack.count()
    sel.select_keys([("bx", "a"), ("bz", "a")])
    assert key_actions.delete_selected_keys(ctx) == 1
    assert doc.curves["bz"] is locked and len(doc.curves["bx"]) == 1
    assert messages == ["Ball · Location Z is locked"]
    assert stack.count() == count + 1
    # moving, typing into the field of an animated locked property, inserting keys: all refused
    sel.select_keys([("bz", "b")])
    key_actions.move_selected_keys(doc, stack, sel, 0.25, 1.0)
    set_property(ctx, "ball", "location", {2: 42.0}, time_s=0.5)
    sel.select_objects(["ball"])
    doc.set_time(0.5)
    inserted = key_actions.insert_keys(ctx)
    assert doc.curves["bz"] is locked
    assert inserted == 8   # location x, y, rotation and scale: every keyed channel but the locked z
    assert len(messages) == 4 and all(m == "Ball · Location Z is locked" for m in messages)
    # unlocking is allowed, and then edits work again
    toggle_channel_flag(ctx, [("curves", "bz")], "lock")
    set_property(ctx, "ball", "location", {2: 42.0}, time_s=0.5)
    assert doc.curves["bz"].sample([0.5])[0] == pytest.approx(42.0)
