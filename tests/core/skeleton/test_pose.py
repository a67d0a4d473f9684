"""Bone evaluation against matrices composed by hand (scipy for the rotations)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject


def trs(loc, q_wxyz, scale) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = Rotation.from_quat([q_wxyz[1], q_wxyz[2], q_wxyz[3], q_wxyz[0]]).as_matrix() @ np.diag(scale)
    m[:3, 3] = loc
    return m


def q_of(rot: Rotation) -> list[float]:
    x, y, z, w = rot.as_quat()
    return [w, x, y, z]


REST = {
    "root": ([0.0, 1.0, 0.0], q_of(Rotation.from_euler("z", 30, degrees=True)), [1.0, 1.0, 1.0], None),
    "mid": ([0.0, 2.0, 0.0], q_of(Rotation.from_euler("x", -20, degrees=True)), [1.0, 1.0, 1.0], "root"),
    "tip": ([0.0, 1.5, 0.0], [1.0, 0.0, 0.0, 0.0], [2.0, 2.0, 2.0], "mid"),
}


def rig_document(*, curves=(), tracks=(), bone_modes=None, armature_props=None) -> Document:
    bones = []
    for name, (loc, q, s, parent) in REST.items():
        bone = {"name": name, "parent": parent, "rest": {"location": loc, "rotation_quaternion": q, "scale": s},
                "length": 1.0}
        if bone_modes and name in bone_modes:
            bone["rotation_mode"] = bone_modes[name]
        bones.append(bone)
    rig = SceneObject("Rig", "armature", properties=armature_props or {"location": (1.0, 0.0, -2.0)},
                      data={"armature": {"bones": bones}})
    return Document.from_parts(objects={"rig": rig}, curves={c.target: c for c in curves},
                               rotation_tracks={t.target: t for t in tracks})


def linear_curve(target: str, v0: float, v1: float) -> Curve:
    return Curve.from_keys(target, [Key("a", 0.0, v0, interp="linear"), Key("b", 1.0, v1, interp="linear")])


def test_rest_pose_world_matrices_compose_the_chain_by_hand():
    doc = rig_document()
    pose = evaluate(doc, 0.0).armatures["rig"]
    arm = np.eye(4)
    arm[:3, 3] = (1.0, 0.0, -2.0)
    expected = {}
    for name, (loc, q, s, parent) in REST.items():
        parent_m = arm if parent is None else expected[parent]
        expected[name] = parent_m @ trs(loc, q, s)
    for name, m in expected.items():
        np.testing.assert_allclose(pose.world_matrix[pose.index[name]], m, atol=1e-12)
        np.testing.assert_allclose(pose.rest_world_matrix[pose.index[name]], m, atol=1e-12)


def test_animated_bone_channels_pose_relative_to_rest():
    angle = 0.7
    curves = [linear_curve("rig/bones[mid]/rotation_euler[2]", 0.0, angle),
              linear_curve("rig/bones[root]/location[0]", 0.0, 0.5)]
    q_tip = q_of(Rotation.from_euler("y", 50, degrees=True))
    track = RotationTrack.from_keys("rig/bones[tip]/rotation_quaternion",
                                    [("a", 0.0, (1, 0, 0, 0), "slerp"), ("b", 1.0, q_tip, "slerp")])
    doc = rig_document(curves=curves, tracks=[track], bone_modes={"mid": "xyz"})
    pose = evaluate(doc, 1.0).armatures["rig"]
    arm = np.eye(4)
    arm[:3, 3] = (1.0, 0.0, -2.0)
    pose_m = {
        "root": trs([0.5, 0, 0], [1, 0, 0, 0], [1, 1, 1]),
        "mid": trs([0, 0, 0], q_of(Rotation.from_euler("z", angle)), [1, 1, 1]),
        "tip": trs([0, 0, 0], q_tip, [1, 1, 1]),
    }
    expected = {}
    for name, (loc, q, s, parent) in REST.items():
        parent_m = arm if parent is None else expected[parent]
        expected[name] = parent_m @ trs(loc, q, s) @ pose_m[name]   # uniform rest scales: rest ∘ pose
    for name, m in expected.items():
        np.testing.assert_allclose(pose.world_matrix[pose.index[name]], m, atol=1e-12)
    # the local TRS is what a glTF joint node would hold
    i = pose.index["mid"]
    rest_loc, rest_q, _, _ = REST["mid"]
    np.testing.assert_allclose(pose.local_location[i], rest_loc, atol=1e-12)
    want = Rotation.from_quat(np.roll(rest_q, -1)) * Rotation.from_euler("z", angle)
    got = Rotation.from_quat(np.roll(pose.local_rotation[i], -1))
    assert (want.inv() * got).magnitude() < 1e-12


def test_bone_channels_do_not_move_the_armature_object():
    doc = rig_document(curves=[linear_curve("rig/bones[root]/location[1]", 0.0, 3.0)])
    pose = evaluate(doc, 1.0)
    np.testing.assert_allclose(pose.objects["rig"].location, (1.0, 0.0, -2.0))
    # the pose location is in the bone's rest frame (turned 30° about z)
    assert pose.armatures["rig"].world_matrix[0, 1, 3] == pytest.approx(1.0 + 3.0 * np.cos(np.radians(30)))


def test_bone_targets_are_checked_by_the_document():
    doc = rig_document(curves=[linear_curve("rig/bones[nope]/location[0]", 0, 1),
                               linear_curve("rig/bones[mid]/colour[0]", 0, 1)])
    problems = doc.problems()
    assert any("nope" in p[2] and "no such bone" in p[2] for p in problems)
    assert any("colour" in p[2] for p in problems)
