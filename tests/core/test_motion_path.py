"""Motion paths: positions are evaluate()'s world origins frame by frame, keys are the curves' and tracks' keys."""

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.paths.motion_path import key_frames_of, motion_path, motion_path_draw_data
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject

FPS = 24.0


def curve(target, frame_values, interp="bezier", **settings):
    return Curve.from_keys(target, [Key(f"k{i}", f / FPS, v, interp=interp) for i, (f, v) in enumerate(frame_values)],
                           **settings)


def scene() -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=48)
    doc.apply_patch({
        ("objects", "rig"): SceneObject("Rig", properties={"location": (0.0, 1.0, 0.0)}),
        ("objects", "ball"): SceneObject("Ball", parent="rig", rotation_mode="quaternion"),
        ("objects", "loop"): SceneObject("Loop", kind="path", data={"path": {
            "points": [[2, 0, 0], [0, 1, 2], [-2, 0, 0], [0, -1, -2]], "kind": "centripetal", "closed": True}}),
        ("objects", "plane"): SceneObject("Plane", data={"follow_path": {"path": "loop"}}),
        ("curves", "rig_spin"): curve("rig/rotation_euler[1]", [(0, 0.0), (48, 3.0)], "linear"),
        ("curves", "ball_x"): curve("ball/location[0]", [(0, 0.0), (10, 2.0), (30, -1.0), (60, 0.0)]),
        ("curves", "ball_y"): curve("ball/location[1]", [(5, 0.0), (20.5, 3.0)]),
        ("curves", "plane_p"): curve("plane/path_progress", [(0, 0.0), (48, 1.0)], "linear"),
    })
    doc.set_rotation_track("ball_rot", RotationTrack.from_keys("ball/rotation_quaternion", [
        ("a", 12 / FPS, (1, 0, 0, 0), "slerp"), ("b", 40 / FPS, (0, 1, 0, 0), "slerp")]))
    return doc


@pytest.mark.parametrize("object_id", ["ball", "plane", "rig"])
def test_positions_are_evaluated_world_origins(object_id):
    doc = scene()
    mp = motion_path(doc, object_id, 3, 45)
    np.testing.assert_array_equal(mp.frames, np.arange(3, 46))
    expected = np.array([evaluate(doc, f / FPS).objects[object_id].world_matrix[:3, 3] for f in range(3, 46)])
    np.testing.assert_allclose(mp.positions, expected, atol=1e-12)
    assert mp.positions.shape == (43, 3) and not mp.positions.flags.writeable


def test_key_frames_are_the_objects_keys_within_the_range():
    doc = scene()
    mp = motion_path(doc, "ball", 3, 45)
    # ball_x keys 0, 10, 30, 60; ball_y 5, 20.5; rotation track 12, 40; the parent's keys do not count
    np.testing.assert_allclose(mp.key_frames, [5, 10, 12, 20.5, 30, 40])
    expected = np.array([evaluate(doc, f / FPS).objects["ball"].world_matrix[:3, 3] for f in mp.key_frames])
    np.testing.assert_allclose(mp.key_positions, expected, atol=1e-12)
    np.testing.assert_allclose(key_frames_of(doc, "plane", 0, 48), [0, 48])
    assert key_frames_of(doc, "loop", 0, 48).shape == (0,)


def test_step_and_argument_errors():
    doc = scene()
    mp = motion_path(doc, "ball", 0, 48, step=8)
    np.testing.assert_array_equal(mp.frames, [0, 8, 16, 24, 32, 40, 48])
    np.testing.assert_allclose(mp.key_frames, [0, 5, 10, 12, 20.5, 30, 40])
    with pytest.raises(KeyError, match="no object 'ghost'"):
        motion_path(doc, "ghost", 0, 10)
    with pytest.raises(ValueError, match="frame_end must be ≥ frame_start"):
        motion_path(doc, "ball", 10, 0)
    with pytest.raises(ValueError, match="step must be"):
        motion_path(doc, "ball", 0, 10, step=0)


def test_draw_data_is_plain_float32_arrays():
    mp = motion_path(scene(), "ball", 0, 24)
    draw = motion_path_draw_data(mp, (1.0, 0.5, 0.0), 3.0, frame_numbers=True)
    assert draw.line_positions.dtype == np.float32 and draw.line_positions.shape == (25, 3)
    np.testing.assert_allclose(draw.line_positions, mp.positions, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(draw.tick_positions, mp.positions, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(draw.line_colors, np.tile([1.0, 0.5, 0.0, 1.0], (25, 1)))
    np.testing.assert_allclose(draw.key_positions, mp.key_positions, rtol=1e-6, atol=1e-6)
    assert draw.key_colors.shape == (len(mp.key_frames), 4)
    assert draw.tick_size_px == 3.0 and draw.key_size_px == 6.0
    assert draw.labels[:3] == ("0", "1", "2") and draw.label_positions.shape == (25, 3)
    assert not draw.line_positions.flags.writeable
    plain = motion_path_draw_data(mp, (0.2, 0.2, 0.9, 0.5), 2.0, key_color=(1, 0, 0), key_size=9)
    assert plain.labels == () and plain.label_positions.shape == (0, 3) and plain.key_size_px == 9.0
    np.testing.assert_allclose(plain.key_colors[0], [1, 0, 0, 1])
    with pytest.raises(ValueError, match="color must be 3 or 4 numbers in"):
        motion_path_draw_data(mp, (2.0, 0.0, 0.0), 2.0)
    with pytest.raises(ValueError, match="tick_size must be > 0"):
        motion_path_draw_data(mp, (1.0, 1.0, 1.0), 0.0)
