"""key_actions: each action on a small document, one undo step each, undo restoring the saved bytes."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from PySide6.QtGui import QUndoStack

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui.context import EditorContext
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.selection import Selection
from animeditor.io.project.save import dumps_project

pytestmark = pytest.mark.gui

FPS = 24.0


def linear_curve(target, points, interp="linear"):
    return Curve.from_keys(target, [Key(f"k{i}", t, v, interp=interp) for i, (t, v) in enumerate(points)])


@pytest.fixture
def env(qapp):
    doc = Document(fps=FPS, frame_start=0, frame_end=48)
    doc.apply_patch({
        ("objects", "ball"): SceneObject(name="Ball", properties={"location": (1.0, 2.0, 3.0)}),
        ("objects", "cube"): SceneObject(name="Cube"),
        ("objects", "spinner"): SceneObject(name="Spinner", rotation_mode="quaternion"),
    })
    doc.apply_patch({
        ("curves", "bx"): linear_curve("ball/location[0]", [(0.0, 0.0), (1.0, 10.0), (2.0, 4.0)]),
        ("curves", "bz"): linear_curve("ball/location[2]", [(0.5, 1.0), (1.5, 3.0)]),
        ("curves", "cr"): Curve.from_keys("cube/rotation_euler[2]", [Key("a", 0.0, 0.0), Key("b", 1.0, math.pi)]),
    })
    return doc, QUndoStack(), Selection()


def test_insert_keys_uses_evaluated_values_and_rest_values(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    doc.set_time(0.25)
    before = dumps_project(doc)
    sel.select_objects(["ball", "spinner"])
    n = key_actions.insert_keys(ctx)
    # ball: location, rotation_euler, scale x 3 components; spinner (quaternion mode): location and
    # scale, and its rotation into a new rotation track
    assert n == 9 + 6 + 1
    assert stack.count() == 1
    bx = doc.curves["bx"]
    i = int(np.flatnonzero(np.isclose(bx.times, 0.25))[0])
    assert bx.values[i] == pytest.approx(2.5)          # on the line from (0, 0) to (1, 10)
    by = doc.curve_for("ball/location[1]")[1]
    assert list(by.times) == [0.25] and list(by.values) == [2.0]   # the rest value
    assert doc.curve_for("ball/scale[2]")[1].values[0] == 1.0
    assert doc.curve_for("spinner/rotation_euler[0]") is None
    assert doc.curve_for("spinner/location[0]") is not None
    (track,) = [t for t in doc.rotation_tracks.values() if t.target == "spinner/rotation_quaternion"]
    assert list(track.times) == [0.25] and np.allclose(track.values[0], [1.0, 0.0, 0.0, 0.0])
    stack.undo()
    assert dumps_project(doc) == before
    stack.redo()
    assert len(doc.curves) == 3 + 13


def test_insert_keys_keys_a_quaternion_objects_rotation_into_its_track(env):
    """I on a quaternion-mode object keys its orientation at the playhead into its rotation track,
    as Blender keys a quaternion rotation with LocRotScale."""
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    sel.select_objects(["spinner"])
    half_turn = np.array([math.cos(0.5), 0.0, 0.0, math.sin(0.5)])   # 1 rad about z
    doc.set_time(0.0)
    key_actions.insert_keys(ctx)
    (tid,) = [k for k, t in doc.rotation_tracks.items() if t.target == "spinner/rotation_quaternion"]
    from animeditor.core.rotation.edits import set_quaternion_patch
    doc.apply_patch(set_quaternion_patch(doc, "spinner", half_turn, 0.0))   # the key at 0 turned
    doc.set_time(1.0)
    key_actions.insert_keys(ctx)
    track = doc.rotation_tracks[tid]
    assert list(track.times) == [0.0, 1.0]
    assert np.allclose(track.values[1], half_turn)   # held from the key before: the orientation there
    stack.undo()
    assert list(doc.rotation_tracks[tid].times) == [0.0]


def test_insert_keys_at_an_existing_key_replaces_it(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    sel.select_objects(["ball"])
    key_actions.insert_keys(ctx, time_s=1.0)
    bx = doc.curves["bx"]
    assert len(bx) == 3 and bx.key_ids[1] == "k1" and bx.values[1] == pytest.approx(10.0)


def test_insert_keys_without_selected_objects_does_nothing(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    assert key_actions.insert_keys(ctx) == 0
    assert stack.count() == 0


def test_delete_selected_keys(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    before = dumps_project(doc)
    sel.select_keys([("bx", "k1"), ("bz", "k0")])
    assert key_actions.delete_selected_keys(ctx) == 2
    assert stack.count() == 1
    assert doc.curves["bx"].key_ids == ("k0", "k2") and doc.curves["bz"].key_ids == ("k1",)
    assert sel.keys == frozenset()
    stack.undo()
    assert dumps_project(doc) == before
    assert sel.keys == {("bx", "k1"), ("bz", "k0")}   # undoing a delete selects the keys again
    stack.redo()
    assert sel.keys == frozenset()
    stack.undo()
    sel.select_keys([])
    assert key_actions.delete_selected_keys(ctx) == 0
    assert stack.count() == 1


def test_deleting_every_key_of_a_curve_removes_the_curve(env):
    # An empty curve would still drive its property (to 0), so it goes, as Blender removes empty F-curves.
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    before = json.loads(dumps_project(doc))
    sel.select_keys([("bz", "k0"), ("bz", "k1")])
    assert key_actions.delete_selected_keys(ctx) == 2
    assert "bz" not in doc.curves
    stack.undo()
    # Document.apply_patch re-inserts a removed curve last, so compare content, not key order.
    assert json.loads(dumps_project(doc)) == before


def test_set_interpolation_easing_and_handle_type_touch_only_selected_keys(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    before = dumps_project(doc)
    sel.select_keys([("bx", "k0"), ("cr", "b")])
    key_actions.set_interpolation(ctx, "bounce")
    key_actions.set_easing(ctx, "ease_in_out")
    key_actions.set_handle_type(ctx, "vector")
    assert stack.count() == 3
    bx, cr = doc.curves["bx"], doc.curves["cr"]
    assert [V.INTERPOLATIONS[c] for c in bx.interp] == ["bounce", "linear", "linear"]
    assert [V.EASINGS[c] for c in cr.easing] == ["auto", "ease_in_out"]
    assert [V.HANDLE_TYPES[c] for c in bx.handle_left_type] == ["vector", "auto_clamped", "auto_clamped"]
    assert V.HANDLE_TYPES[cr.handle_right_type[1]] == "vector"
    # Blender's bounce ease-in-out (Penner's) passes through the segment's midpoint at half time.
    assert bx.sample(np.array([0.5]))[0] == pytest.approx(5.0)
    for _ in range(3):
        stack.undo()
    assert dumps_project(doc) == before
    with pytest.raises(ValueError, match="interpolation"):
        key_actions.set_interpolation(ctx, "smooth")


def test_set_extrapolation_on_curves_of_keys_or_of_objects(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    before = dumps_project(doc)
    sel.select_keys([("bz", "k0")])
    key_actions.set_extrapolation(ctx, None, "linear")
    bz = doc.curves["bz"]
    assert (bz.extrapolation_before, bz.extrapolation_after) == ("constant", "linear")
    # linear extrapolation of a linear end key continues towards the neighbour: slope 2 per second
    assert bz.sample(np.array([2.5]))[0] == pytest.approx(5.0)
    assert doc.curves["bx"].extrapolation_after == "constant"
    sel.select_keys([])
    sel.select_objects(["cube"])
    key_actions.set_extrapolation(ctx, "cycle", "cycle")
    assert doc.curves["cr"].extrapolation_before == "cycle"
    assert doc.curves["bx"].extrapolation_before == "constant"
    assert stack.count() == 2
    key_actions.set_extrapolation(ctx, "cycle", "cycle")  # no change: no command
    assert stack.count() == 2
    stack.undo()
    stack.undo()
    assert dumps_project(doc) == before


def test_select_all_keys(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    key_actions.select_all_keys(ctx)
    assert len(sel.keys) == 3 + 2 + 2
    key_actions.select_all_keys(ctx, ["cube"])
    assert sel.keys == {("cr", "a"), ("cr", "b")}


def test_move_selected_keys_in_time_and_value(env):
    doc, stack, sel = env
    before = dumps_project(doc)
    sel.select_keys([("bx", "k1"), ("bz", "k1")])
    key_actions.move_selected_keys(doc, stack, sel, 0.25, 1.5)
    assert stack.count() == 1
    bx, bz = doc.curves["bx"], doc.curves["bz"]
    assert list(bx.times) == [0.0, 1.25, 2.0] and list(bx.values) == [0.0, 11.5, 4.0]
    assert list(bz.times) == [0.5, 1.75] and list(bz.values) == [1.0, 4.5]
    stack.undo()
    assert dumps_project(doc) == before
    key_actions.move_selected_keys(doc, stack, sel, 0.0, 0.0)
    assert (stack.count(), stack.index()) == (1, 0)   # nothing pushed for a zero move


def test_moving_by_whole_frames_lands_exactly_on_frames(env):
    doc, stack, sel = env
    sel.select_keys([("bz", "k0"), ("bz", "k1")])     # frames 12 and 36
    for _ in range(7):
        key_actions.move_selected_keys(doc, stack, sel, 1 / FPS)
    assert list(doc.curves["bz"].times) == [19 / FPS, 43 / FPS]


def test_scale_selected_keys_about_a_pivot(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    before = dumps_project(doc)
    key_actions.select_all_keys(ctx, ["ball"])
    key_actions.scale_selected_keys(doc, stack, sel, 0.5, 2.0)
    assert list(doc.curves["bx"].times) == [0.5 + (t - 0.5) * 2 for t in (0.0, 1.0, 2.0)]
    assert list(doc.curves["bz"].times) == [0.5, 2.5]
    assert list(doc.curves["cr"].times) == [0.0, 1.0]
    stack.undo()
    assert dumps_project(doc) == before
    with pytest.raises(ValueError, match="> 0"):
        key_actions.scale_selected_keys(doc, stack, sel, 0.5, 0.0)


def test_scale_patch_snaps_each_key_to_a_frame(env):
    doc, stack, sel = env
    keys = {"bx": ["k0", "k1", "k2"]}
    patch = key_actions.scale_patch(doc, keys, 0.0, 1.3, snap_fps=FPS)
    times = patch[("curves", "bx")].times
    assert list(times) == [0.0, round(24 * 1.3) / FPS, round(48 * 1.3) / FPS]


def test_copy_and_paste_onto_the_same_channels(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    before = dumps_project(doc)
    sel.select_keys([("bx", "k1"), ("bx", "k2"), ("bz", "k1")])
    clip = key_actions.copy_selected_keys(ctx)
    assert clip.key_count == 3
    n = key_actions.paste_keys(ctx, 3.0)
    assert n == 3 and stack.count() == 1
    bx, bz = doc.curves["bx"], doc.curves["bz"]
    # the earliest copied key (bx k1 at 1.0 s) lands on 3.0 s, the others keep their offsets
    assert list(bx.times) == [0.0, 1.0, 2.0, 3.0, 4.0] and list(bx.values[3:]) == [10.0, 4.0]
    assert list(bz.times) == [0.5, 1.5, 3.5] and bz.values[2] == 3.0
    assert len(sel.keys) == 3 and all(doc.curves[c].times[doc.curves[c].index_of(k)] >= 3.0 for c, k in sel.keys)
    stack.undo()
    assert dumps_project(doc) == before


def test_paste_onto_the_selected_objects_same_properties(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    sel.select_keys([("bx", "k0"), ("bx", "k1")])
    clip = key_actions.copy_selected_keys(ctx)
    sel.select_objects(["cube"])
    assert key_actions.paste_keys(ctx, 0.5) == 2
    cid, curve = doc.curve_for("cube/location[0]")
    assert list(curve.times) == [0.5, 1.5] and list(curve.values) == [0.0, 10.0]
    assert len(doc.curves["bx"]) == 3


def test_paste_over_existing_keys_replaces_them(env):
    doc, stack, sel = env
    ctx = EditorContext(doc, stack, sel)
    sel.select_keys([("bx", "k0")])
    clip = key_actions.copy_selected_keys(ctx)
    assert key_actions.paste_keys(ctx, 2.0) == 1
    bx = doc.curves["bx"]
    assert bx.key_ids == ("k0", "k1", "k2") and list(bx.values) == [0.0, 10.0, 0.0]
    assert sel.keys == {("bx", "k2")}


def test_jump_to_key(env):
    doc, stack, sel = env
    doc.set_time(0.6)
    key_actions.jump_to_key(doc, +1)
    assert doc.time_s == 1.0
    key_actions.jump_to_key(doc, +1)
    assert doc.time_s == 1.5
    key_actions.jump_to_key(doc, -1)
    assert doc.time_s == 1.0
    sel.select_objects(["cube"])
    key_actions.jump_to_key(doc, +1, selection=sel)
    assert doc.time_s == 1.0  # cube has no key after 1.0 s
    key_actions.jump_to_key(doc, -1, selection=sel)
    assert doc.time_s == 0.0
