import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.rotation import quaternion as quat
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.rotation.conversion import convert_rotation_mode, orientations
from animeditor.core.scene_object import SceneObject


def _euler_doc(order="xyz"):
    doc = Document(fps=24, frame_start=0, frame_end=48)
    rng = np.random.default_rng(3)
    patch = {("objects", "a"): SceneObject("A", rotation_mode=order)}
    for axis in range(3):
        keys = [Key(f"k{i}", t, float(v)) for i, (t, v) in enumerate(zip([0, 0.7, 1.3, 2.0], rng.uniform(-4, 4, 4)))]
        patch[("curves", f"r{axis}")] = Curve.from_keys(f"a/rotation_euler[{axis}]", keys)
    # a multi-turn spin on one axis to check continuity survives
    doc.apply_patch(patch)
    return doc


@pytest.mark.parametrize("to_mode", ["quaternion", "ZXZ", "yxz", "XYZ"])
def test_baking_keeps_the_orientation_at_every_frame(to_mode):
    doc = _euler_doc()
    frames = np.arange(0, 49) / 24
    before = orientations(doc, "a", frames)
    patch, report = convert_rotation_mode(doc, "a", to_mode, bake=True)
    doc.apply_patch(patch)
    after = orientations(doc, "a", frames)
    assert doc.objects["a"].rotation_mode == to_mode
    assert np.max(quat.angle_between(before, after)) < 1e-9
    assert report.max_error_rad < 1e-9 and report.frames == 49 and report.baked
    # the independent oracle agrees about the converted rotation
    ref = Rotation.from_quat(np.roll(before, -1, axis=1))
    got = Rotation.from_quat(np.roll(after, -1, axis=1))
    assert np.max((ref.inv() * got).magnitude()) < 1e-9


TOLERANCE = math.radians(0.1)


def _half_frames(doc):
    return np.arange(doc.frame_start * 2, doc.frame_end * 2 + 1) / (2 * doc.fps)


@pytest.mark.parametrize("to_mode", ["quaternion", "ZXZ", "yxz", "XYZ"])
def test_conversion_keeps_the_keys_and_the_orientation_within_the_tolerance(to_mode):
    doc = _euler_doc()
    t = _half_frames(doc)
    before = orientations(doc, "a", t)
    patch, report = convert_rotation_mode(doc, "a", to_mode)
    doc.apply_patch(patch)
    after = orientations(doc, "a", t)
    err = quat.angle_between(before, after)
    assert np.max(err) <= TOLERANCE and np.max(err) - 1e-12 <= report.max_error_rad <= TOLERANCE
    channels = list(doc.rotation_tracks.values()) + list(doc.curves.values())
    assert all(len(c) == report.keys for c in channels)
    keys = channels[0].times
    assert set(np.round([0, 0.7, 1.3, 2.0], 9)) <= set(np.round(keys, 9))     # the original keys are kept
    assert report.added == len(keys) - 4 and not report.baked


def test_a_tighter_tolerance_adds_keys_a_looser_one_fewer():
    doc = _euler_doc()
    counts = [convert_rotation_mode(doc, "a", "quaternion", tolerance_rad=math.radians(d))[1].keys
              for d in (1.0, 0.1, 0.01)]
    assert counts[0] <= counts[1] <= counts[2] and counts[0] < counts[2]
    with pytest.raises(ValueError):
        convert_rotation_mode(doc, "a", "quaternion", tolerance_rad=0.0)


def test_an_animation_the_new_mode_can_say_exactly_needs_no_new_keys():
    doc = Document(fps=24, frame_start=0, frame_end=48)
    doc.apply_patch({("objects", "a"): SceneObject("A", rotation_mode="xyz")})
    doc.apply_patch({("curves", "z"): Curve.from_keys("a/rotation_euler[2]", [Key("k0", 0.0, 0.0, interp="linear"),
                                                                              Key("k1", 2.0, 1.0, interp="linear")])})
    patch, report = convert_rotation_mode(doc, "a", "quaternion")   # a linear turn about one axis is a slerp
    assert report.keys == 2 and report.added == 0 and report.max_error_rad < 1e-9


def test_locked_rotation_channels_refuse_the_conversion():
    from animeditor.core.channel_flags import set_channel_flags

    doc = _euler_doc()
    doc.apply_patch(set_channel_flags(doc, [("curves", "r1")], lock=True))
    with pytest.raises(ValueError, match="A · Rotation Y is locked"):
        convert_rotation_mode(doc, "a", "quaternion")


def test_showcase_euler_airplane_to_quaternion_and_back():
    from animeditor.io.project.load import load_project
    from pathlib import Path

    doc = load_project(Path(__file__).resolve().parents[2] / "examples" / "showcase.animproj")
    oid = "gimbal_euler"
    t = _half_frames(doc)
    original = orientations(doc, oid, t)
    patch, report = convert_rotation_mode(doc, oid, "quaternion")
    doc.apply_patch(patch)
    (track,) = [tr for tr in doc.rotation_tracks.values() if tr.target == f"{oid}/rotation_quaternion"]
    assert len(track) == report.keys == 3 + report.added and report.keys < 97
    assert np.all(np.sum(track.values[1:] * track.values[:-1], axis=1) >= 0)     # hemisphere-continuous
    assert np.max(quat.angle_between(orientations(doc, oid, t), original)) <= TOLERANCE
    assert report.max_error_rad <= TOLERANCE
    quaternion = orientations(doc, oid, t)
    patch, back = convert_rotation_mode(doc, oid, "XYZ")
    doc.apply_patch(patch)
    curves = [c for c in doc.curves.values() if c.target.startswith(f"{oid}/rotation_euler")]
    assert len(curves) == 3 and all(len(c) == back.keys for c in curves) and back.keys >= report.keys
    assert np.max(quat.angle_between(orientations(doc, oid, t), quaternion)) <= TOLERANCE
    for c in curves:   # Euler-filtered: no jump of a turn between keys
        assert np.all(np.abs(np.diff(c.values)) < math.pi)


def test_quaternion_keys_are_hemisphere_continuous_and_euler_curves_continuous():
    doc = _euler_doc()
    patch, _ = convert_rotation_mode(doc, "a", "quaternion")
    doc.apply_patch(patch)
    (track,) = doc.rotation_tracks.values()
    assert np.all(np.sum(track.values[1:] * track.values[:-1], axis=1) >= 0)
    patch, _ = convert_rotation_mode(doc, "a", "zyx")
    doc.apply_patch(patch)
    for c in doc.curves.values():
        assert np.all(np.abs(np.diff(c.values)) < math.pi)


def test_undoing_the_patch_restores_the_animation():
    doc = _euler_doc()
    curves = dict(doc.curves)
    patch, _ = convert_rotation_mode(doc, "a", "quaternion")
    inverse = doc.apply_patch(patch)
    assert not doc.curves and doc.rotation_tracks
    doc.apply_patch(inverse)
    assert doc.curves == curves and not doc.rotation_tracks and doc.objects["a"].rotation_mode == "xyz"


def test_rest_rotation_converts_without_animation():
    doc = Document()
    doc.apply_patch({("objects", "a"): SceneObject("A", rotation_mode="XYZ", properties={"rotation_euler": (0.3, 1.2, -2)})})
    patch, report = convert_rotation_mode(doc, "a", "quaternion")
    doc.apply_patch(patch)
    expect = Rotation.from_euler("XYZ", [0.3, 1.2, -2]).as_quat()
    got = np.array(doc.objects["a"].rotation_quaternion)
    assert abs(abs(np.dot(np.roll(got, -1), expect)) - 1) < 1e-12 and report.max_error_rad < 1e-12
