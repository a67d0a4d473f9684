"""Changing a rotation mode from the editor converts the animation, one undo step, and says what it did."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtGui import QUndoStack

from animeditor.core.channel_flags import set_channel_flags
from animeditor.gui.context import EditorContext
from animeditor.gui.rotation_mode_command import convert_rotation, preferences, status_listeners
from animeditor.gui.selection import Selection
from animeditor.io.project.load import load_project
from animeditor.io.project.save import dumps_project

pytestmark = pytest.mark.gui

SHOWCASE = Path(__file__).resolve().parents[2] / "examples" / "showcase.animproj"


@pytest.fixture
def messages():
    got: list[str] = []
    status_listeners.append(got.append)
    yield got
    status_listeners.remove(got.append)


def test_the_showcase_airplane_converts_keeping_its_keys(qapp, messages):
    doc = load_project(SHOWCASE)
    ctx = EditorContext(doc, QUndoStack(), Selection())
    before = dumps_project(doc)
    report = convert_rotation(ctx, "gimbal_euler", "quaternion")
    assert report is not None and ctx.undo_stack.count() == 1
    assert ctx.undo_stack.text(0) == "Convert rotation of Airplane (Euler XYZ) to Quaternion"
    assert messages == [f"Converted Airplane (Euler XYZ) to Quaternion: {report.keys} keys ({report.added} added), "
                        f"largest error {messages[0].rsplit(' ', 1)[1]}"]
    assert report.keys < 97 and float(messages[0].rsplit(" ", 1)[1].rstrip("°")) <= 0.1
    assert convert_rotation(ctx, "gimbal_euler", "quaternion") is None      # already quaternion
    ctx.undo_stack.undo()
    assert dumps_project(doc) == before
    preferences.bake_every_frame = True
    try:
        baked = convert_rotation(ctx, "gimbal_euler", "quaternion")
    finally:
        preferences.bake_every_frame = False
    assert baked.baked and baked.keys == 97 and "every frame baked" in messages[-1]


def test_a_locked_rotation_is_not_converted_and_the_user_is_told(qapp, messages):
    doc = load_project(SHOWCASE)
    doc.apply_patch(set_channel_flags(doc, ["gimbal_euler"], lock=True))
    ctx = EditorContext(doc, QUndoStack(), Selection())
    assert convert_rotation(ctx, "gimbal_euler", "quaternion") is None
    assert ctx.undo_stack.count() == 0 and doc.objects["gimbal_euler"].rotation_mode == "XYZ"
    assert messages[-1].startswith("Cannot convert the rotation mode: Airplane (Euler XYZ) · Rotation X")
