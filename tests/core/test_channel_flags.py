"""Channel toggles (mute, lock, hide): evaluation, sample, export, edits, project files."""

import json
from pathlib import Path

import numpy as np
import pytest

from animeditor.cli import main
from animeditor.core.channel_flags import (channel_name, locked_message, resolve_channels, set_channel_flags,
                                           skip_locked, without_muted)
from animeditor.core.curves import edits
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate, sample_channels
from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.edits import insert_rotation_keys_patch, set_euler_patch, set_orientation_patch
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.load import load_project, loads_project
from animeditor.io.project.save import dumps_project, save_project

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _doc():
    doc = Document(fps=10, frame_start=0, frame_end=10)
    doc.apply_patch({
        ("objects", "ball"): SceneObject("Ball", properties={"location": (5.0, 6.0, 7.0)}),
        ("objects", "plane"): SceneObject("Plane", rotation_mode="quaternion"),
        ("curves", "x"): Curve.from_keys("ball/location[0]", [Key("a", 0.0, 0.0, interp="linear"),
                                                              Key("b", 1.0, 2.0, interp="linear")]),
        ("curves", "z"): Curve.from_keys("ball/location[2]", [Key("a", 0.0, 1.0, interp="linear"),
                                                              Key("b", 1.0, 3.0, interp="linear")]),
        ("rotation_tracks", "r"): RotationTrack.from_keys("plane/rotation_quaternion", [
            ("a", 0.0, (1, 0, 0, 0), "slerp"), ("b", 1.0, tuple(quat.from_axis_angle([0, 1, 0], 1.0)), "slerp")]),
    })
    return doc


def test_a_muted_curve_leaves_its_property_at_rest_and_the_others_play():
    doc = _doc()
    assert evaluate(doc, 0.5).objects["ball"].location.tolist() == pytest.approx([1.0, 6.0, 2.0])
    doc.apply_patch(set_channel_flags(doc, ["ball/location[2]"], mute=True))
    assert doc.curves["z"].mute and not doc.curves["x"].mute
    pose = evaluate(doc, 0.5)
    assert pose.objects["ball"].location.tolist() == pytest.approx([1.0, 6.0, 7.0])
    assert pose.channels["ball/location[2]"] == 7.0 and pose.channels["ball/location[0]"] == pytest.approx(1.0)
    channels = sample_channels(doc, [0.0, 0.5])
    assert channels["ball/location[2]"].tolist() == [7.0, 7.0]
    assert channels["ball/location[0]"].tolist() == pytest.approx([0.0, 1.0])
    doc.apply_patch(set_channel_flags(doc, ["ball/location[2]"], mute=False))
    assert evaluate(doc, 0.5).objects["ball"].location[2] == pytest.approx(2.0)


def test_a_muted_rotation_track_keeps_the_rest_rotation():
    doc = _doc()
    assert float(quat.angle_between(evaluate(doc, 1.0).objects["plane"].rotation_quaternion, [1, 0, 0, 0])) == \
        pytest.approx(1.0)
    doc.apply_patch(set_channel_flags(doc, [("rotation_tracks", "r")], mute=True))
    assert np.allclose(evaluate(doc, 1.0).objects["plane"].rotation_quaternion, [1, 0, 0, 0])


def test_an_owner_names_all_its_channels_and_unknown_names_are_errors():
    doc = _doc()
    assert resolve_channels(doc, ["ball"]) == [("curves", "x"), ("curves", "z")]
    assert resolve_channels(doc, ["plane/rotation_quaternion", ("curves", "x")]) == [("rotation_tracks", "r"),
                                                                                     ("curves", "x")]
    with pytest.raises(ValueError, match="nothing|no curve"):
        resolve_channels(doc, ["nobody"])
    with pytest.raises(ValueError, match="no channel"):
        resolve_channels(doc, [("curves", "missing")])
    patch = set_channel_flags(doc, ["ball"], lock=True, hide=True)
    assert set(patch) == {("curves", "x"), ("curves", "z")}
    doc.apply_patch(patch)
    assert all(c.lock and c.hide and not c.mute for c in doc.curves.values())
    assert set_channel_flags(doc, ["ball"], lock=True) == {}  # already locked: nothing to do
    # keys and settings are untouched by a flag change
    assert np.array_equal(doc.curves["x"].values, [0.0, 2.0])


def test_lock_refuses_key_edits_and_says_which_channel():
    doc = _doc()
    doc.apply_patch(set_channel_flags(doc, ["ball/location[2]"], lock=True))
    z = doc.curves["z"]
    patch = {("curves", "x"): edits.move_keys(doc.curves["x"], ["a"], 0.0, 1.0),
             ("curves", "z"): edits.move_keys(z, ["a"], 0.0, 1.0)}
    kept, skipped = skip_locked(doc, patch)
    assert list(kept) == [("curves", "x")] and skipped == [("curves", "z")]
    assert locked_message(doc, skipped) == "Ball · Location Z is locked"
    assert skip_locked(doc, {("curves", "z"): None})[1] == [("curves", "z")]      # deleting it is refused
    # changing only flags of a locked channel (unlocking) is allowed
    assert skip_locked(doc, set_channel_flags(doc, ["ball/location[2]"], lock=False, mute=True))[1] == []
    # the flags survive key edits
    assert edits.insert_value(z, 0.5, 9.0).lock and edits.delete_keys(z, ["a"]).lock


def test_rotation_edits_leave_locked_channels_alone():
    doc = Document(fps=24)
    doc.apply_patch({("objects", "a"): SceneObject("A", rotation_mode="XYZ")})
    for axis in range(3):
        doc.apply_patch({("curves", f"r{axis}"): Curve.from_keys(f"a/rotation_euler[{axis}]", [Key("k", 0.0, 0.0)],
                                                                 lock=axis == 1)})
    skipped = []
    patch = set_euler_patch(doc, "a", [0.1, 0.2, 0.3], 0.5, skipped)
    assert set(patch) == {("curves", "r0"), ("curves", "r2")} and skipped == [("curves", "r1")]
    skipped = []
    insert_rotation_keys_patch(doc, "a", 1.0, skipped)
    assert skipped == [("curves", "r1")]
    assert channel_name(doc, ("curves", "r1")) == "A · Rotation Y"
    q = quat.from_axis_angle([0, 0, 1], 0.4)
    qdoc = _doc()
    qdoc.apply_patch(set_channel_flags(qdoc, ["plane"], lock=True))
    skipped = []
    assert set_orientation_patch(qdoc, "plane", q, 0.5, skipped) == {} and skipped == [("rotation_tracks", "r")]
    assert locked_message(qdoc, skipped) == "Plane · Quaternion Rotation is locked"


def test_flags_round_trip_and_are_absent_when_off():
    doc = _doc()
    plain = dumps_project(doc)
    assert '"mute"' not in plain and '"lock"' not in plain and '"hide"' not in plain
    doc.apply_patch(set_channel_flags(doc, ["ball/location[0]"], mute=True))
    doc.apply_patch(set_channel_flags(doc, ["ball/location[2]"], lock=True, hide=True))
    doc.apply_patch(set_channel_flags(doc, ["plane"], hide=True, lock=True, mute=True))
    text = dumps_project(doc)
    data = json.loads(text)
    assert data["curves"]["x"]["mute"] is True and "lock" not in data["curves"]["x"]
    assert data["curves"]["z"]["lock"] is True and data["curves"]["z"]["hide"] is True
    assert all(data["rotation_tracks"]["r"][f] is True for f in ("mute", "lock", "hide"))
    back = loads_project(text)
    assert back.curves["x"].mute and back.curves["z"].lock and back.curves["z"].hide and not back.curves["z"].mute
    assert back.rotation_tracks["r"].mute and back.rotation_tracks["r"].lock and back.rotation_tracks["r"].hide
    assert dumps_project(back) == text
    # clearing the flags saves the bytes of before
    back.apply_patch(set_channel_flags(back, ["ball", "plane"], mute=False, lock=False, hide=False))
    assert dumps_project(back) == plain


def test_a_flag_that_is_not_a_boolean_is_a_problem_at_its_path():
    data = json.loads(dumps_project(_doc()))
    data["curves"]["x"]["mute"] = "yes"
    from animeditor.io.project.errors import ProjectError

    with pytest.raises(ProjectError, match=r"curves\.x\.mute"):
        loads_project(json.dumps(data))


@pytest.mark.parametrize("name", ["showcase", "gimbal_lock", "path_demo", "skinning_demo"])
def test_example_files_load_without_flags_and_toggling_them_off_again_saves_the_same_bytes(name):
    doc = load_project(EXAMPLES / f"{name}.animproj")
    channels = list(doc.curves.values()) + list(doc.rotation_tracks.values())
    assert channels and not any(c.mute or c.lock or c.hide for c in channels)
    before = dumps_project(doc)
    assert '"mute"' not in before and '"lock"' not in before and '"hide"' not in before
    owners = sorted({c.target.split("/")[0] for c in channels})
    doc.apply_patch(set_channel_flags(doc, owners, mute=True, lock=True, hide=True))
    assert dumps_project(doc) != before
    doc.apply_patch(set_channel_flags(doc, owners, mute=False, lock=False, hide=False))
    assert dumps_project(doc) == before


def test_sample_cli_honours_mute(tmp_path, capsys):
    doc = _doc()
    path = tmp_path / "p.animproj"
    save_project(doc, path)
    assert main(["sample", str(path), "--times", "0.5", "--objects"]) == 0
    before = json.loads(capsys.readouterr().out)
    doc.apply_patch(set_channel_flags(doc, ["ball/location[2]"], mute=True))
    save_project(doc, path)
    assert main(["sample", str(path), "--times", "0.5", "--objects"]) == 0
    after = json.loads(capsys.readouterr().out)
    assert before["channels"]["ball/location[2]"] == pytest.approx([2.0])
    assert after["channels"]["ball/location[2]"] == [7.0]
    assert after["objects"]["ball"]["location"][0] == pytest.approx([1.0, 6.0, 7.0])
    assert after["channels"]["ball/location[0]"] == before["channels"]["ball/location[0]"]


def test_gltf_export_leaves_muted_channels_out():
    from animeditor.io.gltf.export import build_gltf

    doc = _doc()
    gltf, _, _ = build_gltf(doc)
    paths = sorted(ch["target"]["path"] for a in gltf["animations"] for ch in a["channels"])
    assert "rotation" in paths and "translation" in paths
    doc.apply_patch(set_channel_flags(doc, ["plane/rotation_quaternion"], mute=True))
    gltf, _, _ = build_gltf(doc)
    paths = sorted(ch["target"]["path"] for a in gltf.get("animations", []) for ch in a["channels"])
    assert "rotation" not in paths and "translation" in paths
    assert without_muted(doc) is not doc and "r" not in without_muted(doc).rotation_tracks
    clean = _doc()
    assert without_muted(clean) is clean


def test_channels_stored_in_actions_keep_their_flags_through_save_load_and_switching():
    from animeditor.core.actions.edits import set_active_action

    doc = load_project(EXAMPLES / "actions_demo.animproj")
    walk = doc.actions["walk"]
    cid = "character_walk_thigh_l"
    muted = walk.with_stored({**walk.stored_curves, cid: walk.stored_curves[cid].replace(mute=True, lock=True)})
    doc.apply_patch({("actions", "walk"): muted})
    text = dumps_project(doc)
    assert json.loads(text)["actions"]["walk"]["curves"][cid]["mute"] is True
    back = loads_project(text)
    stored = back.actions["walk"].stored_curves[cid]
    assert stored.mute and stored.lock and not stored.hide
    assert dumps_project(back) == text
    # made active, the channel moves into the document's curves with its flags
    owner = stored.target.split("/")[0]
    back.apply_patch(set_active_action(back, owner, "walk"))
    live = [c for c in back.curves.values() if c.target == stored.target]
    assert len(live) == 1 and live[0].mute and live[0].lock
