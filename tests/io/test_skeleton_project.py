"""Armatures, skins and IK in project files: they round-trip, and every bad one is a clear problem
naming where it is (never a traceback)."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest

from animeditor.io.project.errors import ProjectError
from animeditor.io.project.load import loads_project
from animeditor.io.project.save import dumps_project

ROOT = Path(__file__).resolve().parents[2]


def rig_project() -> dict:
    bones = [{"name": "upper", "parent": None, "rest": {"location": [0, -1, 0]}, "length": 1.0},
             {"name": "lower", "parent": "upper", "rest": {"location": [0, 1, 0]}, "length": 1.0,
              "rotation_mode": "xyz", "ik": {"target": "goal", "chain_length": 2}}]
    return {"format": "animeditor-project", "format_version": 1, "fps": 24, "frame_range": [0, 24],
            "objects": {
                "rig": {"name": "Rig", "kind": "armature", "data": {"armature": {"bones": bones}}},
                "goal": {"name": "Goal", "kind": "empty", "properties": {"location": [0.5, 0.5, 0.0]}},
                "arm": {"name": "Arm", "kind": "mesh", "data": {
                    "mesh": {"primitive": "cube"},
                    "skin": {"armature": "rig", "joints": ["upper", "lower"], "influences": 1,
                             "vertex_joints": [0] * 12 + [1] * 12, "vertex_weights": [1.0] * 24}}}},
            "curves": {"c": {"target": "rig/bones[lower]/rotation_euler[0]", "keys": [
                {"id": "a", "t": 0.0, "value": 0.0, "interp": "linear", "handle_left": [0, 0], "handle_right": [0, 0],
                 "handle_left_type": "vector", "handle_right_type": "vector"}]}},
            "rotation_tracks": {"r": {"target": "rig/bones[upper]/rotation_quaternion", "keys": [
                {"id": "a", "t": 0.0, "value": [1, 0, 0, 0], "interp": "slerp"}]}}}


def test_an_armature_project_round_trips_byte_for_byte():
    doc = loads_project(json.dumps(rig_project()))
    text = dumps_project(doc)
    again = loads_project(text)
    assert dumps_project(again) == text
    assert set(again.objects) == {"rig", "goal", "arm"}


def _problems(raw: dict) -> list[str]:
    with pytest.raises(ProjectError) as info:
        loads_project(json.dumps(raw))
    return [str(p) for p in info.value.problems]


def _edit(change) -> dict:
    raw = rig_project()
    change(raw)
    return raw


BONES = lambda raw: raw["objects"]["rig"]["data"]["armature"]["bones"]  # noqa: E731
SKIN = lambda raw: raw["objects"]["arm"]["data"]["skin"]  # noqa: E731

CASES = {
    "two bones with one name": (lambda r: BONES(r)[1].update(name="upper"), "objects.rig.data.armature", "two bones"),
    "a missing parent": (lambda r: BONES(r)[1].update(parent="nope"), "objects.rig.data.armature", "'nope'"),
    "a parent cycle": (lambda r: BONES(r)[0].update(parent="lower"), "objects.rig.data.armature", "own ancestor"),
    "a slash in a bone name": (lambda r: BONES(r)[0].update(name="up/per"), "objects.rig.data.armature.bones[0].name",
                               "without '/'"),
    "a bad rotation mode": (lambda r: BONES(r)[0].update(rotation_mode="XYZW"), "bones[0].rotation_mode", "XYZW"),
    "a zero rest quaternion": (lambda r: BONES(r)[0]["rest"].update(rotation_quaternion=[0, 0, 0, 0]),
                               "objects.rig.data.armature", "not a rotation"),
    "an IK target that is not an object": (lambda r: BONES(r)[1]["ik"].update(target="ghost"),
                                           "objects.rig.data.armature.bones[1].ik.target", "ghost"),
    "an unknown IK solver": (lambda r: BONES(r)[1]["ik"].update(solver="magic"), "ik.solver", "magic"),
    "a skin of a missing armature": (lambda r: SKIN(r).update(armature="ghost"), "objects.arm.data.skin.armature",
                                     "ghost"),
    "a skin of a non-armature": (lambda r: SKIN(r).update(armature="goal"), "objects.arm.data.skin.armature",
                                 "an empty"),
    "a joint that is not a bone": (lambda r: SKIN(r).update(joints=["upper", "elbow"]), "objects.arm.data.skin.joints",
                                   "'elbow'"),
    "a joint index past the joints": (lambda r: SKIN(r).update(vertex_joints=[0] * 23 + [2]),
                                      "objects.arm.data.skin", "vertex_joints[23] = 2"),
    "weights and joints of different lengths": (lambda r: SKIN(r).update(vertex_weights=[1.0] * 23),
                                                "objects.arm.data.skin", "must match"),
    "nine influences": (lambda r: SKIN(r).update(influences=9), "objects.arm.data.skin.influences", "9"),
    "a negative weight": (lambda r: SKIN(r).update(vertex_weights=[1.0] * 23 + [-1.0]),
                          "objects.arm.data.skin.vertex_weights", "-1"),
    "a wrong number of inverse bind matrices": (lambda r: SKIN(r).update(inverse_bind_matrices=[[1, 0, 0, 0] * 4]),
                                                "objects.arm.data.skin", "1 inverse_bind_matrices for 2 joints"),
    "a channel of a missing bone": (lambda r: r["curves"]["c"].update(target="rig/bones[elbow]/location[0]"),
                                    "curves.c.target", "no such bone"),
    "bones of something that is no armature": (lambda r: r["curves"]["c"].update(target="goal/bones[a]/location[0]"),
                                               "curves.c.target", "only armatures have bones"),
    "a bone property that bones do not have": (lambda r: r["curves"]["c"].update(target="rig/bones[lower]/color[0]"),
                                               "curves.c.target", "'color'"),
    "a rotation track of a missing bone": (lambda r: r["rotation_tracks"]["r"].update(
        target="rig/bones[elbow]/rotation_quaternion"), "rotation_tracks.r.target", "no such bone"),
}


@pytest.mark.parametrize("name", list(CASES))
def test_a_bad_armature_or_skin_is_a_problem_at_its_json_path(name):
    change, where, found = CASES[name]
    problems = _problems(_edit(change))
    assert any(where in p and found in p for p in problems), problems


def test_weights_that_do_not_sum_to_one_are_normalised_with_a_warning():
    raw = _edit(lambda r: SKIN(r).update(vertex_weights=[0.5] * 24))
    warnings: list = []
    doc = loads_project(json.dumps(raw), warnings=warnings)
    assert any("objects.arm.data.skin.vertex_weights" in str(w) and "normalised" in str(w) for w in warnings)
    from animeditor.core.skeleton.skin import skin_of

    assert skin_of(doc.objects["arm"]).vertex_weights.sum(axis=1) == pytest.approx([1.0] * 24)
    quiet: list = []
    loads_project(json.dumps(rig_project()), warnings=quiet)
    assert quiet == []


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "animeditor", *args], capture_output=True, text=True, timeout=120)


def test_sample_vertices_refuses_what_has_no_vertices_with_a_clear_error(tmp_path):
    path = tmp_path / "rig.animproj"
    path.write_text(json.dumps(rig_project()))
    for oid, message in (("ghost", "no such object"), ("rig", "armature, which has no vertices")):
        result = _cli("sample", str(path), "--times", "0", "--vertices", oid)
        assert result.returncode != 0 and message in result.stderr, result.stderr
        assert "Traceback" not in result.stderr
    good = _cli("sample", str(path), "--times", "0,0.5", "--vertices", "arm", "--objects")
    assert good.returncode == 0, good.stderr
    report = json.loads(good.stdout)
    assert len(report["vertices"]["arm"]) == 2 and len(report["vertices"]["arm"][0]) == 24
    assert set(report["objects"]["rig"]["bones"]) == {"upper", "lower"}

def test_old_projects_without_skeletons_load_unchanged():
    for name in ("gimbal_lock", "gltf_demo", "morph_demo", "path_demo", "texture_demo"):   # made before skeletons
        project = ROOT / "examples" / f"{name}.animproj"
        doc = loads_project(project.read_text(), base_dir=project.parent)
        assert not any(o.kind == "armature" for o in doc.objects.values())
