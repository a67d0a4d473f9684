"""glTF skins: the Khronos sample characters import as armatures with skinned meshes and bone
animation; export → import → export keeps every bone's local transform and world matrix and every
skinned vertex (``animeditor sample --objects / --vertices``) to 1e-6; the export validates with the
Khronos validator with 0 errors and 0 warnings. Samples missing from tests/data/gltf_samples skip,
saying so (see the README there)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from animeditor.io.gltf.export import export_gltf
from animeditor.io.gltf.importer import import_gltf_project
from animeditor.io.gltf.read import read_gltf
from animeditor.io.project.load import load_project

SAMPLES = Path(__file__).resolve().parent.parent / "data" / "gltf_samples"
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
INTEROP = Path(__file__).resolve().parent.parent / "interop"
CHARACTERS = ["SimpleSkin", "RiggedSimple", "RiggedFigure", "CesiumMan", "Fox", "BrainStem"]


def sample_file(name: str) -> Path:
    for suffix in (".glb", ".gltf"):
        if (SAMPLES / f"{name}{suffix}").is_file():
            return SAMPLES / f"{name}{suffix}"
    pytest.skip(f"{name} is not in tests/data/gltf_samples (it could not be obtained on this machine; see the README)")


def run_sample(project: Path, times, objects: bool = True, vertices=()) -> dict:
    args = [sys.executable, "-m", "animeditor", "sample", str(project), "--times", ",".join(repr(float(t)) for t in times)]
    args += ["--objects"] if objects else []
    for oid in vertices:
        args += ["--vertices", oid]
    result = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def skinned_ids(doc) -> list[str]:
    return [oid for oid, o in doc.objects.items() if "skin" in o.data]


def clip_times(doc, count: int) -> np.ndarray:
    t0, t1 = doc.time_range_s()
    return t0 + (t1 - t0) * (np.arange(count) + 0.4321) / count


@pytest.mark.parametrize("name", CHARACTERS)
def test_sample_characters_import_with_skins_and_animation(name, tmp_path):
    path = sample_file(name)
    gltf, buffers = read_gltf(path)
    report = import_gltf_project(path, tmp_path / "c.animproj")
    assert not any("skins are not imported" in w for w in report.warnings)
    doc = load_project(tmp_path / "c.animproj")
    armatures = {oid: o for oid, o in doc.objects.items() if o.kind == "armature"}
    assert armatures
    joints = set().union(*(set(s["joints"]) for s in gltf["skins"]))
    bones = [b for o in armatures.values() for b in o.data["armature"]["bones"]]
    assert len(bones) == len(joints)
    bone_targets = [c.target for c in doc.curves.values()] + [t.target for t in doc.rotation_tracks.values()]
    assert any("/bones[" in t for t in bone_targets), "the joint animation did not become bone channels"
    skinned = skinned_ids(doc)
    assert len(skinned) == sum(1 for n in gltf["nodes"] if "skin" in n and "mesh" in n)
    from animeditor.core.skeleton.skin import skin_of
    from animeditor.render.skin_build import evaluated_vertices
    from animeditor.core.evaluate import evaluate

    pose = evaluate(doc, 0.0)
    for oid in skinned:
        skin = skin_of(doc.objects[oid])
        assert skin.armature in armatures
        assert evaluated_vertices(doc, pose, oid).shape == (skin.vertex_count, 3)
        np.testing.assert_allclose(skin.vertex_weights.sum(axis=1), 1.0, atol=1e-12)


def _bones(report: dict) -> dict:
    return {oid: entry["bones"] for oid, entry in report["objects"].items() if "bones" in entry}


@pytest.mark.parametrize("name", CHARACTERS)
def test_round_trip_keeps_bones_and_skinned_vertices(name, tmp_path):
    path = sample_file(name)
    import_gltf_project(path, tmp_path / "a.animproj")
    first = load_project(tmp_path / "a.animproj")
    export_gltf(first, tmp_path / "a.glb")
    import_gltf_project(tmp_path / "a.glb", tmp_path / "b.animproj")
    second = load_project(tmp_path / "b.animproj")
    export_gltf(second, tmp_path / "b.glb")
    import_gltf_project(tmp_path / "b.glb", tmp_path / "c.animproj")
    times = clip_times(first, 16)
    ids = skinned_ids(first)
    assert ids == skinned_ids(second)
    reports = [run_sample(tmp_path / f"{p}.animproj", times, vertices=ids) for p in "abc"]
    for later in reports[1:]:
        assert _bones(later).keys() == _bones(reports[0]).keys()
        for aid, bones in _bones(reports[0]).items():
            assert bones.keys() == _bones(later)[aid].keys()
            for bone, want in bones.items():
                got = _bones(later)[aid][bone]
                np.testing.assert_allclose(got["world_matrix"], want["world_matrix"], atol=1e-6, err_msg=bone)
                np.testing.assert_allclose(got["location"], want["location"], atol=1e-6, err_msg=bone)
                np.testing.assert_allclose(got["scale"], want["scale"], atol=1e-6, err_msg=bone)
                q0, q1 = np.array(want["rotation_quaternion"]), np.array(got["rotation_quaternion"])
                sign = np.where(np.sum(q0 * q1, axis=1) < 0, -1.0, 1.0)[:, None]
                np.testing.assert_allclose(q1 * sign, q0, atol=1e-6, err_msg=bone)
        for oid in ids:
            np.testing.assert_allclose(later["vertices"][oid], reports[0]["vertices"][oid], atol=1e-6, err_msg=oid)


@pytest.mark.parametrize("name", CHARACTERS)
def test_skinned_export_validates_without_warnings(name, tmp_path):
    path = sample_file(name)
    node = shutil.which("node")
    if node is None or not (INTEROP / "node_modules" / "gltf-validator").is_dir():
        pytest.skip("node and tests/interop/node_modules are needed (scripts/install-test-deps.sh)")
    import_gltf_project(path, tmp_path / "a.animproj")
    report = export_gltf(load_project(tmp_path / "a.animproj"), tmp_path / "a.glb")
    gltf, _ = read_gltf(tmp_path / "a.glb")
    assert gltf["skins"] and all("JOINTS_0" in p["attributes"] for m in gltf["meshes"] for p in m["primitives"])
    assert all(n.get("skin") is None or not any(k in n for k in ("translation", "rotation", "scale", "matrix"))
               for n in gltf["nodes"])
    result = subprocess.run([node, str(INTEROP / "validate.mjs"), str(tmp_path / "a.glb")], capture_output=True,
                            text=True, timeout=300, cwd=INTEROP)
    assert result.returncode == 0, result.stderr
    found = json.loads(result.stdout)[str(tmp_path / "a.glb")]
    assert (found["errors"], found["warnings"]) == (0, 0), found["messages"]
    assert report.channel_count >= 1


def test_dual_quaternion_skin_exports_as_linear_with_a_note(tmp_path):
    import dataclasses

    from animeditor.io.gltf.export import build_gltf

    import_gltf_project(sample_file("SimpleSkin"), tmp_path / "a.animproj")
    doc = load_project(tmp_path / "a.animproj")
    oid = skinned_ids(doc)[0]
    obj = doc.objects[oid]
    doc.apply_patch({("objects", oid): dataclasses.replace(obj, data={**obj.data, "skin": {**obj.data["skin"],
                                                                                             "method": "dual_quaternion"}})})
    _, _, report = build_gltf(doc)
    assert any("dual-quaternion" in n for n in report.notes)


def test_unnormalised_weights_are_normalised_with_a_warning(tmp_path):
    gltf = json.loads((SAMPLES / "SimpleSkin.gltf").read_text())
    # WEIGHTS_0 is accessor 3 (bufferView 2 at byte 160): scale every weight by 2 in buffer 1.
    import base64

    uri = gltf["buffers"][1]["uri"]
    head, data = uri.split(",", 1)
    raw = bytearray(base64.b64decode(data))
    weights = np.frombuffer(bytes(raw[160:320]), "<f4") * 2.0
    raw[160:320] = weights.astype("<f4").tobytes()
    gltf["buffers"][1]["uri"] = head + "," + base64.b64encode(bytes(raw)).decode()
    gltf["accessors"][3]["max"] = [2.0, 2.0, 0.0, 0.0]
    (tmp_path / "w.gltf").write_text(json.dumps(gltf))
    report = import_gltf_project(tmp_path / "w.gltf", tmp_path / "w.animproj")
    assert any("normalised" in w for w in report.warnings)
    doc = load_project(tmp_path / "w.animproj")
    w = np.array(doc.objects[skinned_ids(doc)[0]].data["skin"]["vertex_weights"]).reshape(-1, 4)
    np.testing.assert_allclose(w.sum(axis=1), 1.0, atol=1e-12)


def test_a_skinned_mesh_objects_own_transform_and_parent_come_back_its_animation_is_dropped_with_a_note(tmp_path):
    """glTF ignores a skinned mesh node's transform (the export puts the node at the root and identity,
    as the validator wants); the object's first-frame transform and its parent travel in the node's
    extras.animeditor and come back on import. Its own animation cannot be said in glTF at all: the
    export leaves it out and the report says so; the skinned vertices do not depend on it."""
    import dataclasses

    from animeditor.core.curves.curve import Curve, Key
    from animeditor.core.evaluate import evaluate
    from animeditor.core.scene_object import SceneObject
    from animeditor.io.gltf.importer import import_gltf
    from animeditor.render.skin_build import evaluated_vertices

    doc = load_project(EXAMPLES / "skinning_demo.animproj")
    doc.apply_patch({("objects", "holder"): SceneObject(name="holder", kind="empty", parent=None,
                                                        rotation_mode="xyz",
                                                        properties={"location": (0.5, -0.25, 2.0)}, data={}),
                     ("objects", "arm_linear"): dataclasses.replace(doc.objects["arm_linear"], parent="holder")})
    path = tmp_path / "s.glb"
    report = export_gltf(doc, path)
    assert not any("arm_linear" in n and "animated" in n for n in report.notes)
    gltf, _ = read_gltf(path)
    node = next(n for n in gltf["nodes"] if n.get("extras", {}).get("animeditor", {}).get("id") == "arm_linear")
    assert not any(k in node for k in ("translation", "rotation", "scale"))
    assert node["extras"]["animeditor"]["parent"] == "holder"
    back, _ = import_gltf(path, tmp_path / "s.animproj")
    assert back.objects["arm_linear"].parent == "holder"
    for oid in ("arm_linear", "holder"):
        np.testing.assert_allclose(evaluate(back, 0.5).objects[oid].world_matrix,
                                   evaluate(doc, 0.5).objects[oid].world_matrix, atol=1e-6, err_msg=oid)

    # Now animate the skinned object's own location: glTF cannot carry it.
    keys = [Key(id=f"k{i}", time_s=t, value=v, interp="linear") for i, (t, v) in enumerate(((0.0, 0.0), (2.0, 3.0)))]
    doc.apply_patch({("curves", "arm_x"): Curve.from_keys("arm_linear/location[0]", keys)})
    report = export_gltf(doc, path)
    assert any(n.startswith("arm_linear:") and "animated" in n for n in report.notes), report.notes
    gltf, _ = read_gltf(path)
    index = next(i for i, n in enumerate(gltf["nodes"]) if n.get("extras", {}).get("animeditor", {}).get("id") == "arm_linear")
    assert not any(c["target"].get("node") == index for a in gltf.get("animations", []) for c in a["channels"])
    back, _ = import_gltf(path, tmp_path / "s2.animproj")
    assert back.curve_for("arm_linear/location[0]") is None
    assert back.objects["arm_linear"].value("location")[0] == pytest.approx(0.0)   # the first frame's
    for t in (0.0, 1.25):   # at frames (where sampled bone rotations are exact) the skinned vertices, which
        # follow the bones only, are unchanged
        np.testing.assert_allclose(evaluated_vertices(back, evaluate(back, t), "arm_linear"),
                                   evaluated_vertices(doc, evaluate(doc, t), "arm_linear"), atol=1e-5)


def test_a_foreign_skinned_node_keeps_identity_and_no_parent(tmp_path):
    """A file we did not make has no extras: the skinned mesh object is at identity, at the root, as before."""
    from animeditor.io.gltf.importer import import_gltf

    doc, _ = import_gltf(SAMPLES / "SimpleSkin.gltf", tmp_path / "f.animproj")
    for oid in skinned_ids(doc):
        o = doc.objects[oid]
        assert o.parent is None
        assert (o.value("location"), o.value("rotation_quaternion"), o.value("scale")) == \
            ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
