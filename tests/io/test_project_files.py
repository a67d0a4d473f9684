import json
import math
import os
import stat
import subprocess
import sys
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Asset, Document
from animeditor.core.scene_object import SceneObject
from animeditor.io import atomic_write
from animeditor.io.project.json_schema import project_schema
from animeditor.io.project.errors import ProjectError
from animeditor.io.project.load import check_project, load_project, loads_project
from animeditor.io.project.migrations import MIGRATIONS
from animeditor.io.project.save import dumps_project, save_project

ROOT = Path(__file__).resolve().parents[2]


def _doc() -> Document:
    doc = Document(fps=30, frame_start=1, frame_end=60)
    doc.apply_patch({
        ("objects", "ball"): SceneObject("Ball", kind="mesh", properties={"location": (0.1, 0.2, 1 / 3)},
                                         data={"mesh": {"primitive": "uv_sphere"}}),
        ("curves", "c1"): Curve.from_keys("ball/location[1]", [
            Key("a", 0.0, 0.1, interp="bezier"), Key("b", 1 / 3, math.pi, interp="elastic", easing="ease_in"),
            Key("c", 2.0, -1e-300, interp="back", back=2.5, handle_left_type="vector")],
            extrapolation_after="cycle_offset", auto_smoothing="continuous_acceleration"),
    })
    return doc


def test_save_load_save_is_byte_identical_and_floats_round_trip(tmp_path):
    doc = _doc()
    p = tmp_path / "a.animproj"
    save_project(doc, p)
    first = p.read_bytes()
    loaded = load_project(p)
    assert loaded.curves["c1"] == doc.curves["c1"]
    assert loaded.objects["ball"] == doc.objects["ball"]
    save_project(loaded, p)
    assert p.read_bytes() == first


def test_saved_files_validate_against_the_published_schema(tmp_path):
    raw = json.loads(dumps_project(_doc()))
    jsonschema.validate(raw, project_schema())
    assert raw["curves"]["c1"]["keys"][1].keys() >= {"id", "t", "value", "interp", "easing", "handle_left",
                                                      "handle_right", "handle_left_type", "handle_right_type"}


def _raw():
    return json.loads(dumps_project(_doc()))


def _problems(raw, base_dir=None):
    with pytest.raises(ProjectError) as info:
        loads_project(json.dumps(raw, allow_nan=True), base_dir=base_dir)
    return info.value.problems


@pytest.mark.parametrize("mutate, path, expected", [
    (lambda r: r["curves"]["c1"]["keys"][1].__setitem__("t", "soon"), "curves.c1.keys[1].t", "finite number"),
    (lambda r: r["curves"]["c1"]["keys"][1].__setitem__("t", float("nan")), "curves.c1.keys[1].t", "finite number"),
    (lambda r: r["curves"]["c1"]["keys"][2].__setitem__("value", float("inf")), "curves.c1.keys[2].value", "finite"),
    (lambda r: r["curves"]["c1"]["keys"][0].__setitem__("interp", "smooth"), "curves.c1.keys[0].interp", "one of"),
    (lambda r: r["curves"]["c1"]["keys"][2].__setitem__("t", r["curves"]["c1"]["keys"][1]["t"]),
     "curves.c1.keys[2].t", "different"),
    (lambda r: r["curves"]["c1"].__setitem__("target", "ghost/location[0]"), "curves.c1.target", "object"),
    (lambda r: r.__setitem__("format_version", 99), "format_version", "newer"),
    (lambda r: r["curves"]["c1"]["keys"][0].pop("handle_left"), "curves.c1.keys[0].handle_left", "required"),
    (lambda r: r["objects"]["ball"].__setitem__("rotation_mode", "XYZW"), "objects.ball.rotation_mode", "one of"),
    (lambda r: r["curves"]["c1"]["keys"][0].__setitem__("colour", 1), "curves.c1.keys[0].colour", "only the fields"),
])
def test_every_problem_names_its_json_path(mutate, path, expected):
    raw = _raw()
    mutate(raw)
    problems = _problems(raw)
    assert any(p.path == path and expected in (p.expected + p.found) for p in problems), problems


def test_missing_asset_file_is_a_problem(tmp_path):
    doc = _doc()
    doc.apply_patch({("assets", "m"): Asset("mesh", "meshes/gone.obj")})
    p = tmp_path / "a.animproj"
    save_project(doc, p)
    problems = check_project(p)
    assert [pr.path for pr in problems] == ["assets.m.path"]


def test_not_json_and_not_a_project():
    with pytest.raises(ProjectError, match="line 1 column"):
        loads_project(b"{ not json")
    with pytest.raises(ProjectError, match="expected 'animeditor-project'"):
        loads_project(b'{"format": "blend"}')
    with pytest.raises(ProjectError, match="UTF-8"):
        loads_project(b"\xff\xfe{}")


def test_all_problems_are_reported_at_once():
    raw = _raw()
    raw["curves"]["c1"]["keys"][0]["t"] = "x"
    raw["curves"]["c1"]["keys"][1]["interp"] = "y"
    raw["fps"] = -1
    assert len(_problems(raw)) == 3


def test_migrations_run_before_validation(monkeypatch):
    """A file of an older version is migrated, then validated: simulate a format 2 whose keys
    renamed 'interpolation' (version 1) to 'interp'."""
    from animeditor.io.project import load as project_load
    from animeditor.io.project import migrations as project_migrations
    raw = _raw()
    for k in raw["curves"]["c1"]["keys"]:
        k["interpolation"] = k.pop("interp")
    with pytest.raises(ProjectError, match="interpolation"):
        loads_project(json.dumps(raw))  # no such migration in this build: validation names the field

    def v1_to_v2(r):
        for c in r["curves"].values():
            for k in c["keys"]:
                k["interp"] = k.pop("interpolation")
        return r

    monkeypatch.setattr(project_migrations, "FORMAT_VERSION", 2)
    monkeypatch.setattr(project_load, "FORMAT_VERSION", 2)
    monkeypatch.setitem(MIGRATIONS, 1, v1_to_v2)
    schema = json.loads(json.dumps(project_schema()))
    schema["properties"]["format_version"]["maximum"] = 2
    monkeypatch.setattr(project_load, "project_schema", lambda: schema)
    doc = loads_project(json.dumps(raw))
    assert [k.interp for k in doc.curves["c1"].keys()] == ["bezier", "elastic", "back"]


def test_failed_save_leaves_the_old_file_intact(tmp_path, monkeypatch):
    p = tmp_path / "a.animproj"
    save_project(_doc(), p)
    old = p.read_bytes()

    def boom(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic_write.os, "fsync", boom)
    doc = _doc()
    doc.apply_patch({("objects", "other"): SceneObject("Other")})
    with pytest.raises(OSError, match="space"):
        save_project(doc, p)
    assert p.read_bytes() == old
    assert [f.name for f in tmp_path.iterdir()] == ["a.animproj"]  # no temporary left behind


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write into read-only folders")
def test_save_into_a_read_only_folder_fails_cleanly(tmp_path):
    p = tmp_path / "a.animproj"
    save_project(_doc(), p)
    tmp_path.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        with pytest.raises(OSError):
            save_project(_doc(), p)
    finally:
        tmp_path.chmod(stat.S_IRWXU)


def test_save_as_elsewhere_rebases_relative_asset_paths(tmp_path):
    (tmp_path / "a" / "meshes").mkdir(parents=True)
    (tmp_path / "a" / "meshes" / "m.obj").write_text("v 0 0 0\n")
    doc = _doc()
    doc.apply_patch({("assets", "m"): Asset("mesh", "meshes/m.obj")})
    save_project(doc, tmp_path / "a" / "p.animproj")
    (tmp_path / "b" / "c").mkdir(parents=True)
    save_project(doc, tmp_path / "b" / "c" / "p.animproj")
    again = load_project(tmp_path / "b" / "c" / "p.animproj")
    assert again.assets["m"].path == "../../a/meshes/m.obj"
    assert again.resolve_asset("m").resolve() == (tmp_path / "a" / "meshes" / "m.obj").resolve()


def test_saving_elsewhere_rebases_the_assets_through_a_patch(tmp_path):
    """The rebased paths reach the document as a change (revision, signal), not behind its back."""
    (tmp_path / "a" / "meshes").mkdir(parents=True)
    (tmp_path / "a" / "meshes" / "m.obj").write_text("v 0 0 0\n")
    (tmp_path / "b").mkdir()
    doc = _doc()
    doc.apply_patch({("assets", "m"): Asset("mesh", "meshes/m.obj")})
    save_project(doc, tmp_path / "a" / "p.animproj")
    heard = []
    doc.assets_changed.connect(lambda: heard.append(doc.resolve_asset("m").resolve()))
    revision = doc.revision
    save_project(doc, tmp_path / "a" / "p.animproj")  # the same folder: nothing to rebase
    assert doc.revision == revision and heard == []
    save_project(doc, tmp_path / "b" / "p.animproj")
    assert doc.assets["m"].path == "../a/meshes/m.obj"
    assert doc.revision != revision
    # the listener saw the new path already resolved from the new folder: the same file
    assert heard == [(tmp_path / "a" / "meshes" / "m.obj").resolve()]


def test_saved_key_times_and_values_are_exact():
    doc = loads_project(dumps_project(_doc()))
    assert doc.curves["c1"].times[1] == 1 / 3
    assert doc.curves["c1"].values[2] == -1e-300


def test_the_schema_and_the_core_name_the_same_things():
    from animeditor.core import vocabulary as V
    from animeditor.core.mesh.primitives import PRIMITIVES
    from animeditor.core.properties import ROTATION_MODES
    from animeditor.core.rotation.track import ROTATION_INTERPOLATIONS

    d = project_schema()["$defs"]
    key = d["key"]["properties"]
    assert tuple(key["interp"]["enum"]) == V.INTERPOLATIONS
    assert tuple(key["easing"]["enum"]) == V.EASINGS
    assert tuple(key["handle_left_type"]["enum"]) == V.HANDLE_TYPES == tuple(key["handle_right_type"]["enum"])
    assert tuple(d["curve"]["properties"]["extrapolation"]["properties"]["before"]["enum"]) == V.EXTRAPOLATIONS
    assert tuple(d["curve"]["properties"]["auto_smoothing"]["enum"]) == V.AUTO_SMOOTHINGS
    assert tuple(d["object"]["properties"]["rotation_mode"]["enum"]) == ROTATION_MODES
    assert tuple(d["mesh_ref"]["oneOf"][0]["properties"]["primitive"]["enum"]) == tuple(PRIMITIVES)
    assert d["rotation_track"]["properties"]["keys"]["items"] == {"$ref": "#/$defs/rotation_key"}
    assert tuple(d["rotation_key"]["properties"]["interp"]["enum"]) == ROTATION_INTERPOLATIONS
