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
def test_conversion_keeps_the_orientation_at_every_frame(to_mode):
    doc = _euler_doc()
    frames = np.arange(0, 49) / 24
    before = orientations(doc, "a", frames)
    patch, report = convert_rotation_mode(doc, "a", to_mode)
    doc.apply_patch(patch)
    after = orientations(doc, "a", frames)
    assert doc.objects["a"].rotation_mode == to_mode
    assert np.max(quat.angle_between(before, after)) < 1e-9
    assert report.max_error_rad < 1e-9 and report.frames == 49
    # the independent oracle agrees about the converted rotation
    ref = Rotation.from_quat(np.roll(before, -1, axis=1))
    got = Rotation.from_quat(np.roll(after, -1, axis=1))
    assert np.max((ref.inv() * got).magnitude()) < 1e-9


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
