"""Setting an orientation at a time in every rotation mode, checked by evaluating the document (and scipy)."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.rotation import quaternion as Q
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.rotation.edits import (
    euler_angles_at, insert_rotation_keys_patch, nearest_euler, orientation_at, quaternion_at,
    rotation_track_of, set_euler_patch, set_orientation_patch, set_quaternion_patch,
)
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject

FPS = 24.0


def _doc(mode="XYZ", **props):
    doc = Document(fps=FPS, frame_start=0, frame_end=48)
    doc.apply_patch({("objects", "a"): SceneObject("A", rotation_mode=mode, properties=props)})
    return doc


def _scipy_q(order, degrees):
    return Rotation.from_euler(order, degrees, degrees=True).as_quat(scalar_first=True)


def _angle(a, b):
    return float(Q.angle_between(a, b))


@pytest.mark.parametrize("order", ["XYZ", "zxz", "yzx"])
def test_setting_an_orientation_on_a_static_euler_object_writes_rest_angles(order):
    doc = _doc(order)
    target = _scipy_q(order, [30.0, -40.0, 75.0])
    doc.apply_patch(set_orientation_patch(doc, "a", target, 0.0))
    assert not doc.curves
    angles = np.array(doc.objects["a"].value("rotation_euler"))
    assert _angle(Rotation.from_euler(order, angles).as_quat(scalar_first=True), target) < 1e-12
    assert _angle(evaluate(doc, 0.0).objects["a"].rotation_quaternion, target) < 1e-12


def test_animated_euler_components_get_keys_and_the_rest_changes_elsewhere():
    doc = _doc("xyz")
    doc.apply_patch({("curves", "rx"): Curve.from_keys("a/rotation_euler[0]", [
        Key("k0", 0.0, 0.0, interp="linear"), Key("k1", 1.0, 1.0, interp="linear")])})
    t = 12 / FPS
    patch = set_euler_patch(doc, "a", [0.2, 0.3, -0.4], t)
    doc.apply_patch(patch)
    curve = doc.curves["rx"]
    assert len(curve) == 3 and np.isclose(curve.sample([t])[0], 0.2)
    assert doc.objects["a"].value("rotation_euler")[1:] == (0.3, -0.4)
    assert np.allclose(euler_angles_at(doc, "a", t), [0.2, 0.3, -0.4])
    # A second edit at the same time changes that key's value, it adds no key.
    doc.apply_patch(set_euler_patch(doc, "a", [0.25, 0.3, -0.4], t))
    assert len(doc.curves["rx"]) == 3 and np.isclose(doc.curves["rx"].sample([t])[0], 0.25)
    with pytest.raises(ValueError, match="quaternion mode"):
        set_euler_patch(_doc("quaternion"), "a", [0, 0, 0], 0.0)


def test_converted_angles_stay_next_to_the_current_ones():
    # 190° about X reads as −170° when converted; next to a current 170° it must stay 190°.
    doc = _doc("XYZ", rotation_euler=(math.radians(170.0), 0.0, 0.0))
    q = _scipy_q("XYZ", [190.0, 0.0, 0.0])
    doc.apply_patch(set_orientation_patch(doc, "a", q, 0.0))
    assert np.allclose(np.degrees(doc.objects["a"].value("rotation_euler")), [190.0, 0.0, 0.0])
    # The flipped triple (a + 180, 180 − b, c + 180) is chosen when it is the nearer one.
    current = np.radians([175.0, 100.0, 170.0])
    new = np.radians([-3.0, 82.0, -8.0])  # the same rotation as (177, 98, 172)
    got = nearest_euler(new, current, "XYZ")
    assert np.allclose(np.degrees(got), [177.0, 98.0, 172.0])
    assert _angle(_scipy_q("XYZ", np.degrees(got)), _scipy_q("XYZ", np.degrees(new))) < 1e-12


def test_quaternion_objects_with_and_without_a_track():
    doc = _doc("quaternion")
    q = _scipy_q("xyz", [10.0, 20.0, 30.0])
    doc.apply_patch(set_orientation_patch(doc, "a", -q, 0.0))  # −q: stored on the current hemisphere
    assert np.allclose(doc.objects["a"].value("rotation_quaternion"), q)
    raw = np.array([2.0, 0.0, 0.0, 0.0])
    doc.apply_patch(set_quaternion_patch(doc, "a", raw, 0.0))
    assert np.allclose(quaternion_at(doc, "a", 0.0), raw)  # kept as typed; evaluation normalises
    assert _angle(orientation_at(doc, "a", 0.0), [1, 0, 0, 0]) < 1e-15

    q0, q1 = _scipy_q("xyz", [0, 0, 0]), _scipy_q("xyz", [0, 90, 0])
    doc.apply_patch({("rotation_tracks", "tr"): RotationTrack.from_keys(
        "a/rotation_quaternion", [("k0", 0.0, q0, "slerp"), ("k1", 1.0, q1, "slerp")])})
    mid = _scipy_q("xyz", [45.0, 0.0, 0.0])
    doc.apply_patch(set_orientation_patch(doc, "a", mid, 0.5))
    track = doc.rotation_tracks["tr"]
    assert len(track) == 3 and track.key_ids[1] not in ("k0", "k1")
    assert _angle(evaluate(doc, 0.5).objects["a"].rotation_quaternion, mid) < 1e-12
    doc.apply_patch(set_orientation_patch(doc, "a", q1, 1.0))  # on a key: replaces it
    assert len(doc.rotation_tracks["tr"]) == 3


def test_inserting_rotation_keys_keeps_the_orientation_in_every_mode():
    doc = _doc("ZXZ", rotation_euler=(0.3, 0.4, 0.5))
    t = 6 / FPS
    doc.apply_patch(insert_rotation_keys_patch(doc, "a", t))
    assert sorted(doc.curves) == ["a/rotation_euler[0]", "a/rotation_euler[1]", "a/rotation_euler[2]"]
    assert np.allclose(euler_angles_at(doc, "a", t), [0.3, 0.4, 0.5])

    doc = _doc("quaternion", rotation_quaternion=tuple(_scipy_q("xyz", [0, 30, 0])))
    doc.apply_patch(insert_rotation_keys_patch(doc, "a", 0.0))
    tid, track = rotation_track_of(doc, "a")
    assert len(track) == 1 and tid == "a_rotation"
    q1 = _scipy_q("xyz", [80, 30, -20])
    doc.apply_patch({("rotation_tracks", tid): RotationTrack.from_keys(
        track.target, [("k0", 0.0, track.values[0], "slerp"), ("k1", 2.0, q1, "slerp")])})
    before = [orientation_at(doc, "a", s) for s in (0.3, 0.7, 1.6)]
    doc.apply_patch(insert_rotation_keys_patch(doc, "a", 0.7))
    assert len(doc.rotation_tracks[tid]) == 3
    # A key placed on a slerp arc at its own value splits the arc without changing it.
    after = [orientation_at(doc, "a", s) for s in (0.3, 0.7, 1.6)]
    assert max(_angle(a, b) for a, b in zip(before, after)) < 1e-12


def test_keys_around_the_playhead_in_both_modes():
    from animeditor.core.rotation.edits import keys_around, rotation_key_times

    doc = _doc("xyz")
    assert keys_around(doc, "a", 0.0) is None
    doc.apply_patch({
        ("curves", "rx"): Curve.from_keys("a/rotation_euler[0]", [Key(f"k{i}", t, 0.3 * i, interp="linear")
                                                                   for i, t in enumerate((0.0, 1.0, 2.0))]),
        ("curves", "rz"): Curve.from_keys("a/rotation_euler[2]", [Key("k0", 0.5, 0.2), Key("k1", 3.0, -0.4)]),
    })
    assert np.allclose(rotation_key_times(doc, "a"), [0.0, 0.5, 1.0, 2.0, 3.0])
    t0, t1, q0, q1, before, after = keys_around(doc, "a", 1.2)
    assert (t0, t1) == (1.0, 2.0)
    assert _angle(q0, orientation_at(doc, "a", 1.0)) < 1e-15 and _angle(after, orientation_at(doc, "a", 3.0)) < 1e-15
    assert _angle(before, orientation_at(doc, "a", 0.5)) < 1e-15
    assert keys_around(doc, "a", -1.0)[:2] == (0.0, 0.5) and keys_around(doc, "a", -1.0)[4] is None
    last = keys_around(doc, "a", 5.0)
    assert last[:2] == (2.0, 3.0) and last[5] is None
    qdoc = _doc("quaternion")
    qdoc.apply_patch({("rotation_tracks", "tr"): RotationTrack.from_keys("a/rotation_quaternion", [
        ("k0", 0.0, _scipy_q("xyz", [0, 0, 0]), "slerp"), ("k1", 1.0, _scipy_q("xyz", [0, 90, 0]), "slerp")])})
    t0, t1, q0, q1, before, after = keys_around(qdoc, "a", 0.4)
    assert (t0, t1) == (0.0, 1.0) and before is None and after is None
    assert _angle(q1, _scipy_q("xyz", [0, 90, 0])) < 1e-12
