"""Pure armature edits (core.skeleton.edits): names, parents, renames that tracks follow, deletes
that keep the children where they were, binding with automatic weights; undo via the inverse patch."""

from __future__ import annotations

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.mesh.primitives import make_primitive
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.core.skeleton import edits
from animeditor.core.skeleton.armature import armature_of
from animeditor.core.skeleton.skin import skin_of, skeleton_problems


def _curve(target: str) -> Curve:
    return Curve.from_keys(target, [Key(id="a", time_s=0.0, value=0.0), Key(id="b", time_s=1.0, value=0.5)])


def rig() -> Document:
    bones = [
        {"name": "upper", "parent": None, "rest": {"location": [0, -1, 0], "rotation_quaternion": [0.9659258, 0, 0, 0.2588190]}, "length": 1.0},
        {"name": "lower", "parent": "upper", "rest": {"location": [0, 1, 0], "rotation_quaternion": [0.9848078, 0.1736482, 0, 0]}, "length": 1.0,
         "rotation_mode": "xyz"},
        {"name": "hand", "parent": "lower", "rest": {"location": [0, 1, 0]}, "length": 0.5,
         "ik": {"target": "goal", "chain_length": 2, "limits": {"lower": {"max_angle": 1.0}}}},
    ]
    objects = {
        "rig": SceneObject(name="Rig", kind="armature", properties={"location": (0.5, 0.0, 0.0)},
                           data={"armature": {"bones": bones}}),
        "goal": SceneObject(name="Goal"),
        "arm": SceneObject(name="Arm", kind="mesh", data={"mesh": {"primitive": "cylinder", "radius": 0.25, "depth": 2.0,
                                                                     "sides": 8, "rings": 4}}),
    }
    curves = {"c1": _curve("rig/bones[lower]/rotation_euler[2]"), "c2": _curve("rig/bones[upper]/location[0]"),
              "c3": _curve("goal/location[1]")}
    tracks = {"t1": RotationTrack.from_keys("rig/bones[upper]/rotation_quaternion",
                                                [("k0", 0.0, (1.0, 0, 0, 0), "slerp"), ("k1", 1.0, (0.0, 1, 0, 0), "slerp")])}
    return Document.from_parts(objects=objects, curves=curves, rotation_tracks=tracks)


def _mesh(doc):
    return make_primitive("cylinder", radius=0.25, depth=2.0, sides=8, rings=4)


def _snapshot(doc: Document):
    return ({k: v for k, v in doc.objects.items()}, dict(doc.curves), dict(doc.rotation_tracks),
            list(doc.objects), list(doc.curves))


def _apply_and_undo(doc: Document, patch):
    before = _snapshot(doc)
    inverse = doc.apply_patch(patch)
    after = _snapshot(doc)
    doc.apply_patch(inverse)
    assert _snapshot(doc) == before
    doc.apply_patch(patch)
    return after


def test_add_bone_gets_blender_names_and_starts_at_the_parent_tail():
    doc = rig()
    patch, name = edits.add_bone(doc, "rig", "lower", parent="lower")
    assert name == "lower.001"
    _apply_and_undo(doc, patch)
    arm = armature_of(doc.objects["rig"])
    assert arm.bone("lower.001").parent == "lower" and arm.bone("lower.001").rest_location == (0.0, 1.0, 0.0)
    patch, name2 = edits.add_bone(doc, "rig", "lower")
    assert name2 == "lower.002"
    assert doc.problems() == [] and skeleton_problems(doc) == []


def test_add_armature_is_an_armature_object_with_one_bone():
    doc = rig()
    patch, oid = edits.add_armature(doc, "Rig")
    doc.apply_patch(patch)
    obj = doc.objects[oid]
    assert oid != "rig" and obj.kind == "armature" and obj.name == "Rig.001"
    assert armature_of(obj).names == ("Bone",)
    assert "rig" in evaluate(doc, 0.0).armatures and oid in evaluate(doc, 0.0).armatures


def test_set_parent_refuses_cycles_and_keeps_the_rest_in_place():
    doc = rig()
    with pytest.raises(ValueError, match="cycle"):
        edits.set_bone_parent(doc, "rig", "upper", "hand")
    with pytest.raises(ValueError, match="cycle"):
        edits.set_bone_parent(doc, "rig", "lower", "lower")
    before = evaluate(doc, 0.0).armatures["rig"]
    _apply_and_undo(doc, edits.set_bone_parent(doc, "rig", "hand", "upper"))
    after = evaluate(doc, 0.0).armatures["rig"]
    assert armature_of(doc.objects["rig"]).bone("hand").parent == "upper"
    np.testing.assert_allclose(after.rest_world_matrix[after.index["hand"]],
                               before.rest_world_matrix[before.index["hand"]], atol=1e-12)
    assert edits.set_bone_parent(doc, "rig", "hand", "upper") == {}


def test_rename_makes_tracks_skins_children_and_limits_follow_and_undoes():
    doc = rig()
    doc.apply_patch(edits.bind_with_automatic_weights(doc, "arm", "rig", _mesh(doc)))
    patch, name = edits.rename_bone(doc, "rig", "lower", "forearm")
    assert name == "forearm"
    _apply_and_undo(doc, patch)
    arm = armature_of(doc.objects["rig"])
    assert arm.names == ("upper", "forearm", "hand")
    assert arm.bone("hand").parent == "forearm"
    assert dict(arm.bone("hand").ik.max_angles) == {"forearm": 1.0}
    assert doc.curves["c1"].target == "rig/bones[forearm]/rotation_euler[2]"
    assert doc.curves["c2"].target == "rig/bones[upper]/location[0]"
    assert doc.curves["c3"].target == "goal/location[1]"
    assert skin_of(doc.objects["arm"]).joints == ("upper", "forearm", "hand")
    assert doc.problems() == [] and skeleton_problems(doc) == []
    # a taken name gets a suffix; the rotation track follows too
    patch, name = edits.rename_bone(doc, "rig", "upper", "hand")
    assert name == "hand.001"
    doc.apply_patch(patch)
    assert doc.rotation_tracks["t1"].target == "rig/bones[hand.001]/rotation_quaternion"
    assert edits.rename_bone(doc, "rig", "hand", "hand") == ({}, "hand")
    assert edits.rename_bone(doc, "rig", "hand", "  ") == ({}, "hand")
    assert edits.rename_bone(doc, "rig", "hand", "a/b[c]")[1] == "abc"


def test_delete_bone_removes_its_channels_and_keeps_the_children_world_rest():
    doc = rig()
    doc.apply_patch(edits.bind_with_automatic_weights(doc, "arm", "rig", _mesh(doc)))
    before = evaluate(doc, 0.0).armatures["rig"]
    skin_before = skin_of(doc.objects["arm"])
    after_state = _apply_and_undo(doc, edits.delete_bone(doc, "rig", "lower"))
    objects, curves, tracks = after_state[:3]
    assert "c1" not in curves and "c2" in curves and "t1" in tracks
    arm = armature_of(doc.objects["rig"])
    assert arm.names == ("upper", "hand")
    assert arm.bone("hand").parent == "upper"
    assert dict(arm.bone("hand").ik.max_angles) == {}
    after = evaluate(doc, 0.0).armatures["rig"]
    np.testing.assert_allclose(after.rest_world_matrix[after.index["hand"]],
                               before.rest_world_matrix[before.index["hand"]], atol=1e-9)
    skin = skin_of(doc.objects["arm"])
    assert skin.joints == ("upper", "hand")
    np.testing.assert_allclose(skin.vertex_weights.sum(axis=1), 1.0)
    # the weight of 'lower' went to 'upper' (joint 0 before and after)
    old_upper = np.where(skin_before.vertex_joints == 0, skin_before.vertex_weights, 0).sum(axis=1)
    old_lower = np.where(skin_before.vertex_joints == 1, skin_before.vertex_weights, 0).sum(axis=1)
    new_upper = np.where(skin.vertex_joints == 0, skin.vertex_weights, 0).sum(axis=1)
    np.testing.assert_allclose(new_upper, old_upper + old_lower, atol=1e-12)
    assert doc.problems() == [] and skeleton_problems(doc) == []


def test_delete_root_bone_renormalises_and_children_become_roots_in_place():
    doc = rig()
    doc.apply_patch(edits.bind_with_automatic_weights(doc, "arm", "rig", _mesh(doc)))
    before = evaluate(doc, 0.0).armatures["rig"]
    _apply_and_undo(doc, edits.delete_bone(doc, "rig", "upper"))
    assert "c2" not in doc.curves and "t1" not in doc.rotation_tracks and "c1" in doc.curves
    after = evaluate(doc, 0.0).armatures["rig"]
    assert armature_of(doc.objects["rig"]).bone("lower").parent is None
    for name in ("lower", "hand"):
        np.testing.assert_allclose(after.rest_world_matrix[after.index[name]],
                                   before.rest_world_matrix[before.index[name]], atol=1e-9)
    skin = skin_of(doc.objects["arm"])
    assert skin.joints == ("lower", "hand")
    np.testing.assert_allclose(skin.vertex_weights.sum(axis=1), 1.0)
    assert skeleton_problems(doc) == []


def test_bind_with_automatic_weights_keeps_the_mesh_in_place_at_rest():
    doc = rig()
    doc.apply_patch({("objects", "arm"): SceneObject(name="Arm", kind="mesh", properties={"location": (0.5, 0.0, 0.0)},
                                                     data=dict(doc.objects["arm"].data))})
    mesh = _mesh(doc)
    patch = edits.bind_with_automatic_weights(doc, "arm", "rig", mesh)
    _apply_and_undo(doc, patch)
    skin = skin_of(doc.objects["arm"])
    assert skin.joints == ("upper", "lower", "hand") and skin.influences == 4 and skin.method == "linear"
    np.testing.assert_allclose(skin.vertex_weights.sum(axis=1), 1.0)
    pose = evaluate(doc, 0.0).armatures["rig"]
    mats = np.asarray(pose.rest_world_matrix) @ skin.inverse_bind
    p = np.c_[mesh.positions, np.ones(len(mesh.positions))]
    skinned = np.einsum("nk,nkij,nj->ni", skin.vertex_weights, mats[skin.vertex_joints], p)[:, :3]
    np.testing.assert_allclose(skinned, mesh.positions + [0.5, 0.0, 0.0], atol=1e-9)
    # the vertices nearest the bottom follow the upper bone
    bottom = np.argmin(mesh.positions[:, 1])
    assert skin.joints[skin.vertex_joints[bottom, 0]] == "upper"
    assert doc.problems() == [] and skeleton_problems(doc) == []


def test_settings_edits():
    doc = rig()
    doc.apply_patch(edits.set_armature_settings(doc, "rig", display="stick", show_rest=True))
    arm = armature_of(doc.objects["rig"])
    assert arm.display == "stick" and arm.show_rest
    assert edits.set_armature_settings(doc, "rig", display="stick") == {}
    doc.apply_patch(edits.set_bone(doc, "rig", "upper", rotation_mode="ZXY"))
    doc.apply_patch(edits.set_bone_property(doc, "rig", "upper", "location", (1, 2, 3)))
    b = armature_of(doc.objects["rig"]).bone("upper")
    assert b.rotation_mode == "ZXY" and b.value("location") == (1.0, 2.0, 3.0)
    with pytest.raises(ValueError):
        edits.set_bone(doc, "rig", "upper", name="x")
    with pytest.raises(ValueError):
        edits.add_bone(doc, "goal")


def test_rotation_edits_and_mode_conversion_work_on_a_bone_owner():
    from animeditor.core.rotation.conversion import convert_rotation_mode, orientations
    from animeditor.core.rotation.edits import insert_rotation_keys_patch, orientation_at, set_orientation_patch
    from animeditor.core.rotation import quaternion as quat

    doc = rig()
    owner = "rig/bones[lower]"
    times = np.linspace(0.0, 1.0, 5)
    before = orientations(doc, owner, times)
    patch, report = convert_rotation_mode(doc, owner, "quaternion", bake=True)
    doc.apply_patch(patch)
    assert armature_of(doc.objects["rig"]).bone("lower").rotation_mode == "quaternion"
    assert "c1" not in doc.curves
    (track,) = edits.owner_tracks(doc, owner).values()
    assert track.target == "rig/bones[lower]/rotation_quaternion"
    assert np.max(quat.angle_between(orientations(doc, owner, times), before)) < 1e-9
    assert report.max_error_rad < 1e-9
    # the pose evaluated from the new track equals the old one
    q = quat.from_axis_angle([0, 0, 1], 0.3)
    doc.apply_patch(set_orientation_patch(doc, "rig/bones[hand]", q, 0.0))
    assert float(quat.angle_between(orientation_at(doc, "rig/bones[hand]", 0.0), q)) < 1e-12
    assert armature_of(doc.objects["rig"]).bone("hand").value("rotation_quaternion") != (1.0, 0.0, 0.0, 0.0)
    doc.apply_patch(insert_rotation_keys_patch(doc, "rig/bones[hand]", 0.5))
    assert "rig/bones[hand]/rotation_quaternion" in {t.target for t in doc.rotation_tracks.values()}
    assert doc.problems() == []
