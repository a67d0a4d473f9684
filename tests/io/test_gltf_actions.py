"""glTF and actions: every animation of a file imports as an action (the first one animating an
object plays on it, as Blender's importer does), every action exports as its own animation baked
over its own frame range, clip layers as one more baked animation with a report line, and import →
export → import keeps every action with the same ``sample --action`` values (1e-6): a small
multi-action project made here, and the Khronos Fox."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.cli.sample import sample_report
from animeditor.core.actions import edits
from animeditor.core.actions.action import Action, action_by_name, action_problems
from animeditor.core.actions.solo import solo_document
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.io.gltf.export import build_gltf, export_gltf
from animeditor.io.gltf.importer import import_gltf, import_gltf_project
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project

FPS = 24.0
FOX = Path(__file__).resolve().parents[1] / "data" / "gltf_samples" / "Fox.gltf"


def _line(target: str, keys: list[tuple[float, float]]) -> Curve:
    return Curve.from_keys(target, [Key(f"k{i}", t, v, interp="linear") for i, (t, v) in enumerate(keys)])


def _turn(target: str, axis: str, keys: list[tuple[float, float]]) -> RotationTrack:
    rows = []
    for i, (t, deg) in enumerate(keys):
        x, y, z, w = Rotation.from_euler(axis, deg, degrees=True).as_quat()
        rows.append((f"k{i}", t, (w, x, y, z), "slerp"))
    return RotationTrack.from_keys(target, rows)


def multi_action_project() -> Document:
    """root (parent) and kid (child) with actions Walk (active on both), Run and Nod (stored; Nod
    starts at frame 10; Run holds root's y at 1, away from its rest), and a lamp with the scene's
    own animation."""
    objects = {
        "root": SceneObject("Root", kind="empty", rotation_mode="quaternion",
                            data={"animation": {"action": "walk"}}),
        "kid": SceneObject("Kid", kind="empty", parent="root", rotation_mode="quaternion",
                           properties={"location": (0.0, 1.0, 0.0)}, data={"animation": {"action": "walk"}}),
        "lamp": SceneObject("Lamp", kind="empty", rotation_mode="quaternion"),
    }
    curves = {"walk_x": _line("root/location[0]", [(0.0, 0.0), (1.0, 2.0)]),
              "lamp_z": _line("lamp/location[2]", [(0.0, 0.0), (0.5, 1.0), (1.0, 0.25)])}
    tracks = {"walk_kid": _turn("kid/rotation_quaternion", "z", [(0.0, 0.0), (0.5, 60.0), (1.0, 90.0)])}
    actions = {
        "walk": Action("Walk", (0, 24)),
        "run": Action("Run", (0, 12), {
            "run_x": _line("root/location[0]", [(0.0, 0.0), (0.5, 4.0)]),
            "run_y": _line("root/location[1]", [(0.0, 1.0), (0.5, 1.0)]),
            "run_kid_scale": _line("kid/scale[1]", [(0.0, 1.0), (0.25, 1.5), (0.5, 1.0)])},
            {"run_kid": _turn("kid/rotation_quaternion", "x", [(0.0, 0.0), (0.5, 45.0)])}),
        "nod": Action("Nod", (10, 20), {}, {"nod_kid": _turn("kid/rotation_quaternion", "x",
                                                               [(10 / FPS, 0.0), (20 / FPS, 30.0)])}),
    }
    doc = Document.from_parts(fps=FPS, frame_range=(0, 24), objects=objects, curves=curves, rotation_tracks=tracks,
                              actions=actions)
    assert not action_problems(doc)
    return doc


def _frames(doc: Document, aid: str | None) -> np.ndarray:
    start, end = doc.actions[aid].frame_range if aid else (doc.frame_start, doc.frame_end)
    return np.arange(start, end + 1) / doc.fps


def _assert_same_samples(a: dict, b: dict, path: str = "") -> None:
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            _assert_same_samples(a[k], b[k], f"{path}/{k}")
    else:
        np.testing.assert_allclose(np.asarray(b, dtype=float), np.asarray(a, dtype=float), atol=1e-6, err_msg=path)


def _action_samples(doc: Document, name: str, times: np.ndarray) -> dict:
    """What ``animeditor sample --action NAME --objects`` prints (its objects)."""
    return sample_report(solo_document(doc, action_by_name(doc, name)), times, objects=True)["objects"]


def _round_trip(doc: Document, tmp_path: Path) -> tuple[Document, dict]:
    glb = tmp_path / "out.glb"
    export_gltf(doc, glb)
    (tmp_path / "back").mkdir()
    import_gltf_project(glb, tmp_path / "back" / "back.animproj")
    return load_project(tmp_path / "back" / "back.animproj"), _gltf(glb)


def _gltf(path: Path) -> dict:
    from animeditor.io.gltf.read import read_gltf

    return read_gltf(path)[0]


def test_every_action_exports_as_its_own_animation_over_its_own_range():
    doc = multi_action_project()
    gltf, _, report = build_gltf(doc)
    names = [a["name"] for a in gltf["animations"]]
    # what plays comes first (viewers start each object on the first animation that moves it): the
    # the scene's own animation (Blender 3.4 leaves what the first animation does not move at rest),
    # active Walk, then the actions waiting to be assigned
    assert names == ["Animation", "Walk", "Run", "Nod"]
    extras = [a["extras"]["animeditor"] for a in gltf["animations"]]
    assert extras[1] == {"id": "walk", "frame_range": [0, 24], "active": ["kid", "root"]}
    assert extras[2]["active"] == [] and extras[0] == {"role": "scene"}
    accessors = gltf["accessors"]
    by_name = {a["name"]: a for a in gltf["animations"]}
    for animation, (f0, f1) in zip([by_name["Walk"], by_name["Run"], by_name["Nod"]], [(0, 24), (0, 12), (10, 20)]):
        lows = [accessors[s["input"]]["min"][0] for s in animation["samplers"]]
        highs = [accessors[s["input"]]["max"][0] for s in animation["samplers"]]
        assert min(lows) == pytest.approx(f0 / FPS, abs=1e-6) and max(highs) == pytest.approx(f1 / FPS, abs=1e-6)
    # Run's constant y (1, away from the rest 0) is kept: the nodes hold rest values, not Walk's.
    run_paths = {(gltf["nodes"][c["target"]["node"]]["name"], c["target"]["path"]) for c in by_name["Run"]["channels"]}
    assert ("Root", "translation") in run_paths and ("Kid", "scale") in run_paths
    node_of = {n["name"]: n for n in gltf["nodes"]}
    assert node_of["Root"].get("translation", [0, 0, 0]) == [0, 0, 0]
    assert not any("layers" in n for n in report.notes)


def test_the_multi_action_project_round_trips_every_action(tmp_path):
    doc = multi_action_project()
    back, _ = _round_trip(doc, tmp_path)
    assert [a.name for a in back.actions.values()] == ["Walk", "Run", "Nod"]
    assert {aid: a.frame_range for aid, a in back.actions.items()} == {aid: a.frame_range for aid, a in doc.actions.items()}
    assert back.objects["root"].data["animation"] == {"action": "walk"}
    assert back.objects["kid"].data["animation"] == {"action": "walk"}
    assert "animation" not in back.objects["lamp"].data    # the scene's own animation stays the scene's
    assert not action_problems(back)
    for name in ("Walk", "Run", "Nod"):
        times = _frames(doc, action_by_name(doc, name))
        times = np.unique(np.concatenate([times, np.linspace(times[0], times[-1], 37)]))
        _assert_same_samples(_action_samples(doc, name, times), _action_samples(back, name, times))
    times = np.linspace(0.0, 1.0, 49)
    _assert_same_samples(sample_report(doc, times, objects=True)["objects"],
                         sample_report(back, times, objects=True)["objects"])


def test_a_file_with_one_animation_per_object_plays_every_object(tmp_path):
    """As Blender writes a parent and a child each with its own action (no animeditor extras)."""
    import json

    doc = multi_action_project()
    patch = edits.set_active_action(doc, "kid", "nod")
    doc.apply_patch(patch)
    gltf, binary, _ = build_gltf(doc)
    for animation in gltf["animations"]:
        animation.pop("extras", None)
    gltf["asset"].pop("extras")
    for node in gltf["nodes"]:
        node.pop("extras", None)
    path = tmp_path / "blender.gltf"
    (tmp_path / "blender.bin").write_bytes(binary)
    gltf["buffers"] = [{"byteLength": len(binary), "uri": "blender.bin"}]
    path.write_text(json.dumps(gltf))
    back, report = import_gltf(path, tmp_path / "b" / "b.animproj")
    assert sorted(a.name for a in back.actions.values()) == sorted(["Walk", "Run", "Nod", "Animation"])
    # Walk is the first to animate Root and Kid (Nod is not: Blender's rule, the file's order).
    assert back.objects["Root"].data["animation"] == {"action": "Walk"}
    assert back.objects["Kid"].data["animation"] == {"action": "Walk"}
    assert back.objects["Lamp"].data["animation"] == {"action": "Animation"}
    assert (back.actions["Nod"].frame_range, back.actions["Run"].frame_range) == ((10, 20), (0, 12))
    assert (back.frame_start, back.frame_end) == (0, 24)
    assert any("4 animations" in n and "'Run' (ready to assign)" in n for n in report.notes), report.notes
    times = np.linspace(10 / FPS, 20 / FPS, 11)
    a, b = _action_samples(doc, "Nod", times), _action_samples(back, "Nod", times)
    for oid, name in (("root", "Root"), ("kid", "Kid"), ("lamp", "Lamp")):
        _assert_same_samples(a[oid], b[name])


def test_clip_layers_export_as_one_more_baked_animation_with_a_report_line():
    doc = multi_action_project()
    patch, _ = edits.push_down(doc, "kid")
    doc.apply_patch(patch)
    patch, _ = edits.add_strip(doc, "kid", "nod", start_s=0.0, mode="add")
    doc.apply_patch(patch)
    gltf, _, report = build_gltf(doc)
    names = [a["name"] for a in gltf["animations"]]
    # what plays comes before the actions waiting to be assigned
    assert "Kid layers" in names and names.index("Kid layers") < min(names.index(n) for n in ("Run", "Nod")), names
    assert gltf["animations"][names.index("Kid layers")]["extras"]["animeditor"]["role"] == "layers"
    assert any("Kid layers" in n and "no blending" in n for n in report.notes), report.notes
    first_action = next(a for a in gltf["animations"] if "active" in a["extras"]["animeditor"])
    assert "kid" not in first_action["extras"]["animeditor"]["active"]


def test_fox_imports_with_survey_playing_and_round_trips_every_action(tmp_path):
    doc, report = import_gltf(FOX, tmp_path / "fox" / "fox.animproj")
    assert [a.name for a in doc.actions.values()] == ["Survey", "Walk", "Run"]
    arm = next(oid for oid, o in doc.objects.items() if o.kind == "armature")
    assert doc.objects[arm].data["animation"] == {"action": "Survey"}
    assert doc.fps == 24.0 and (doc.frame_start, doc.frame_end) == doc.actions["Survey"].frame_range == (0, 82)
    assert doc.actions["Walk"].stored_tracks and doc.actions["Run"].stored_tracks
    assert not report.warnings or not any("animations" in w for w in report.warnings)
    (tmp_path / "fox").mkdir(exist_ok=True)
    save_project(doc, tmp_path / "fox" / "fox.animproj")
    doc = load_project(tmp_path / "fox" / "fox.animproj")
    back, _ = _round_trip(doc, tmp_path)
    assert [a.name for a in back.actions.values()] == ["Survey", "Walk", "Run"]
    assert back.objects[arm].data["animation"] == {"action": "Survey"}
    for aid, action in doc.actions.items():
        assert back.actions[aid].frame_range == action.frame_range
        times = np.linspace(*(np.array(action.frame_range) / doc.fps), 64)
        _assert_same_samples(_action_samples(doc, action.name, times), _action_samples(back, action.name, times))
