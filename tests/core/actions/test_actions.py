"""Actions and clip layers: switching moves channels (nothing lost, one undo step), strips blend
as hand-computed, quaternion sign flips are harmless, an additive strip of its own first frame is
the identity, time mapping (scale, repeat, sub-range, blend ramps), solo sampling."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.actions import edits
from animeditor.core.actions.action import Action, action_channels, action_problems, active_action_of
from animeditor.core.actions.mixer import slerp_flat
from animeditor.core.actions.solo import solo_document
from animeditor.core.actions.strips import Strip, strip_timing
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject

FPS = 24.0


def line(target: str, v0: float, v1: float, t1: float = 1.0) -> Curve:
    return Curve.from_keys(target, [Key("a", 0.0, v0, interp="linear"), Key("b", t1, v1, interp="linear")])


def q_of(r: Rotation) -> tuple:
    x, y, z, w = r.as_quat()
    return (w, x, y, z)


def two_actions() -> Document:
    """Object 'ball' (quaternion mode) with action 'walk' active and 'run' stored."""
    doc = Document.from_parts(fps=FPS, frame_range=(0, 24), objects={
        "ball": SceneObject("Ball", kind="empty", rotation_mode="quaternion")})
    doc.apply_patch({("curves", "walk_x"): line("ball/location[0]", 0.0, 2.0),
                     ("rotation_tracks", "walk_rot"): RotationTrack.from_keys("ball/rotation_quaternion", [
                         ("a", 0.0, (1, 0, 0, 0), "slerp"), ("b", 1.0, q_of(Rotation.from_euler("z", 90, degrees=True)),
                                                            "slerp")])})
    patch, walk = edits.create_action_from(doc, "ball", "walk")
    doc.apply_patch(patch)
    run = Action("run", (0, 24), {"run_x": line("ball/location[0]", 0.0, 6.0), "run_y": line("ball/location[1]", 1.0, 1.0)},
                 {"run_rot": RotationTrack.from_keys("ball/rotation_quaternion", [
                     ("a", 0.0, (1, 0, 0, 0), "slerp"), ("b", 1.0, q_of(Rotation.from_euler("x", 90, degrees=True)), "slerp")])})
    doc.apply_patch({("actions", "run"): run})
    return doc


def test_switching_the_active_action_moves_channels_and_undoes_in_one_patch():
    doc = two_actions()
    assert active_action_of(doc.objects["ball"]) == "walk"
    assert evaluate(doc, 1.0).objects["ball"].location[0] == pytest.approx(2.0)
    inverse = doc.apply_patch(edits.set_active_action(doc, "ball", "run"))
    assert set(doc.curves) == {"run_x", "run_y"} and set(doc.rotation_tracks) == {"run_rot"}
    assert set(doc.actions["walk"].stored_curves) == {"walk_x"}
    assert evaluate(doc, 1.0).objects["ball"].location[0] == pytest.approx(6.0)
    assert action_problems(doc) == [] and doc.problems() == []
    doc.apply_patch(inverse)
    assert set(doc.curves) == {"walk_x"} and active_action_of(doc.objects["ball"]) == "walk"


def test_switching_away_from_scene_animation_keeps_it_in_a_new_action():
    doc = Document.from_parts(fps=FPS, objects={"o": SceneObject("Cube")}, curves={"c": line("o/location[2]", 0, 1)})
    doc.apply_patch({("actions", "other"): Action("other", (0, 24))})
    doc.apply_patch(edits.set_active_action(doc, "o", "other"))
    (stash,) = [a for a in doc.actions.values() if a.name == "CubeAction"]
    assert set(stash.stored_curves) == {"c"} and not doc.curves


def test_two_strips_at_half_influence_give_the_halfway_pose():
    doc = two_actions()
    doc.apply_patch(edits.set_active_action(doc, "ball", None))
    for action in ("walk", "run"):
        patch, _ = edits.add_strip(doc, "ball", action, start_s=0.0)
        doc.apply_patch(patch)
    obj = doc.objects["ball"]
    assert obj.component_names["strip_influence"] == ("walk", "run")
    # weights w and 1 − w (three.js's normal blending: each clip mixed in by weight / cumulative weight)
    doc.apply_patch({("objects", "ball"): _with_influences(obj, (0.5, 0.5))})
    pose = evaluate(doc, 1.0).objects["ball"]
    assert pose.location[0] == pytest.approx(0.5 * 2.0 + 0.5 * 6.0)
    # only run animates y: its weight 0.5 leaves half to the rest value 0 (three.js fills with the original)
    assert pose.location[1] == pytest.approx(0.5 * 1.0 + 0.5 * 0.0)
    want = Rotation.from_quat(np.roll(slerp_flat(np.array(q_of(Rotation.from_euler("z", 90, degrees=True))),
                                                 np.array(q_of(Rotation.from_euler("x", 90, degrees=True))), 0.5), -1))
    got = Rotation.from_quat(np.roll(pose.rotation_quaternion, -1))
    assert (want.inv() * got).magnitude() < 1e-12
    # halfway on the great circle between the two rotations: equal angles to each
    a = (Rotation.from_euler("z", 90, degrees=True).inv() * got).magnitude()
    b = (Rotation.from_euler("x", 90, degrees=True).inv() * got).magnitude()
    assert a == pytest.approx(b, abs=1e-12)


def _with_influences(obj, values):
    from dataclasses import replace

    props = dict(obj.properties)
    props["strip_influence"] = tuple(values)
    return replace(obj, properties=props)


def test_a_flipped_quaternion_key_blends_like_the_unflipped_one():
    doc = two_actions()
    doc.apply_patch(edits.set_active_action(doc, "ball", None))
    for action in ("walk", "run"):
        doc.apply_patch(edits.add_strip(doc, "ball", action, start_s=0.0)[0])
    doc.apply_patch({("objects", "ball"): _with_influences(doc.objects["ball"], (1.0, 0.5))})
    before = evaluate(doc, 1.0).objects["ball"].rotation_quaternion.copy()
    run = doc.actions["run"]
    q = np.array(q_of(Rotation.from_euler("x", 90, degrees=True)))
    flipped = RotationTrack.from_keys("ball/rotation_quaternion", [("a", 0.0, (-1, 0, 0, 0), "slerp"),
                                                                   ("b", 1.0, tuple(-q), "slerp")])
    doc.apply_patch({("actions", "run"): run.with_stored(tracks={"run_rot": flipped})})
    after = evaluate(doc, 1.0).objects["ball"].rotation_quaternion
    assert abs(abs(float(before @ after)) - 1.0) < 1e-12


def test_an_additive_strip_adds_its_difference_from_its_first_frame():
    doc = two_actions()
    doc.apply_patch(edits.set_active_action(doc, "ball", None))
    doc.apply_patch(edits.add_strip(doc, "ball", "walk", start_s=0.0)[0])
    doc.apply_patch(edits.add_strip(doc, "ball", "run", start_s=0.0, mode="add")[0])
    at0 = evaluate(doc, 0.0).objects["ball"]
    np.testing.assert_allclose(at0.location, (0.0, 0.0, 0.0), atol=1e-12)   # run's first frame adds nothing
    np.testing.assert_allclose(at0.rotation_quaternion, (1, 0, 0, 0), atol=1e-12)
    at1 = evaluate(doc, 1.0).objects["ball"]
    assert at1.location[0] == pytest.approx(2.0 + 6.0)
    want = Rotation.from_euler("z", 90, degrees=True) * Rotation.from_euler("x", 90, degrees=True)
    assert (want.inv() * Rotation.from_quat(np.roll(at1.rotation_quaternion, -1))).magnitude() < 1e-12


def test_strip_timing_scale_repeat_subrange_and_ramps():
    strip = Strip("s", "a", start_s=1.0, scale=2.0, repeat=3.0, action_range=(12, 36), blend_in_s=0.25, blend_out_s=0.5)
    timing = strip_timing(strip, (0, 48), FPS)
    assert timing.end_s == pytest.approx(1.0 + 3 * 1.0 / 2.0)
    assert timing.action_time(1.0) == pytest.approx(0.5)
    assert timing.action_time(1.25) == pytest.approx(1.0)
    assert timing.action_time(1.5) == pytest.approx(0.5)            # second cycle starts over
    assert timing.action_time(timing.end_s) == pytest.approx(1.5)   # the end holds the last frame
    assert timing.ramp(0.9) == 0.0 and timing.ramp(1.125) == pytest.approx(0.5)
    assert timing.ramp(timing.end_s - 0.25) == pytest.approx(0.5) and timing.ramp(timing.end_s + 0.1) == 0.0


def test_cross_fade_builds_two_overlapping_strips():
    doc = two_actions()
    patch, name = edits.cross_fade(doc, "ball", "run", at_s=0.5, duration_s=0.25)
    doc.apply_patch(patch)
    from animeditor.core.actions.strips import strips_of

    walk, run = strips_of(doc.objects["ball"])
    assert (walk.action, run.action, run.start_s, run.blend_in_s, walk.blend_out_s) == ("walk", "run", 0.5, 0.25, 0.25)
    assert active_action_of(doc.objects["ball"]) is None and not doc.curves
    assert evaluate(doc, 0.25).objects["ball"].location[0] == pytest.approx(0.5)    # walk alone
    mid = evaluate(doc, 0.625).objects["ball"].location[0]                          # halfway through the fade
    walk_x, run_x = 2.0 * 0.625, 6.0 * (0.625 - 0.5)
    assert mid == pytest.approx(0.5 * walk_x + 0.5 * run_x)


def test_solo_document_plays_one_action_alone():
    doc = two_actions()
    solo = solo_document(doc, "run")
    assert evaluate(solo, 1.0).objects["ball"].location[0] == pytest.approx(6.0)
    assert solo.frame_start == 0 and not solo.actions
    channels, tracks = action_channels(doc, "walk")
    assert set(channels) == {"walk_x"} and set(tracks) == {"walk_rot"}


def test_actions_and_strips_round_trip_through_the_project_file():
    from animeditor.io.project.load import loads_project
    from animeditor.io.project.save import dumps_project

    doc = two_actions()
    doc.apply_patch(edits.cross_fade(doc, "ball", "run", at_s=0.5, duration_s=0.25)[0])
    doc.apply_patch(edits.set_active_action(doc, "ball", "walk"))
    text = dumps_project(doc)
    again = loads_project(text)
    assert dumps_project(again) == text
    assert set(again.actions) == set(doc.actions) and active_action_of(again.objects["ball"]) == "walk"
    for t in (0.0, 0.3, 0.6, 0.9):
        np.testing.assert_allclose(evaluate(again, t).objects["ball"].world_matrix,
                                   evaluate(doc, t).objects["ball"].world_matrix, atol=1e-12)


def test_files_without_actions_save_as_before():
    from animeditor.io.project.save import dumps_project

    doc = Document.from_parts(objects={"o": SceneObject("Cube")}, curves={"c": line("o/location[2]", 0, 1)})
    assert '"actions"' not in dumps_project(doc)


def test_renaming_and_deleting_a_bone_follow_into_the_actions():
    from animeditor.core.skeleton import edits as bone_edits
    from animeditor.core.skeleton.armature import Armature, Bone, with_armature

    rig = with_armature(SceneObject("Rig", kind="armature"), Armature((Bone("a"), Bone("b", parent="a"))))
    doc = Document.from_parts(objects={"rig": rig})
    doc.apply_patch({("actions", "act"): Action("act", (0, 24), {"c": line("rig/bones[b]/location[0]", 0, 1)})})
    doc.apply_patch(bone_edits.rename_bone(doc, "rig", "b", "forearm")[0])
    assert doc.actions["act"].stored_curves["c"].target == "rig/bones[forearm]/location[0]"
    assert action_problems(doc) == []
    doc.apply_patch(bone_edits.delete_bone(doc, "rig", "forearm"))
    assert not doc.actions["act"].stored_curves and action_problems(doc) == []


def test_a_keyed_strip_influence_stays_with_the_object_when_its_action_changes():
    doc = two_actions()
    doc.apply_patch(edits.add_strip(doc, "ball", "run", start_s=0.0)[0])
    doc.apply_patch({("curves", "infl"): line("ball/strip_influence[run]", 0.0, 1.0)})
    doc.apply_patch(edits.set_active_action(doc, "ball", None))
    assert "infl" in doc.curves and not any("infl" in a.stored_curves for a in doc.actions.values())
    assert "infl" not in action_channels(doc, "walk")[0]
