"""Blender 3.4 imports every exported example without errors, with every object, its shape keys,
and (for objects moved only by LINEAR/STEP translation keys, which Blender interpolates exactly as
glTF does) the same world positions at every frame; skinned exports (the skinning demo, and the
RiggedSimple sample imported and exported again) come in with their armatures, bones posed where the
editor poses them and linear-skinned vertices where the editor puts them. One Blender process
imports all files."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from animeditor.core.evaluate import evaluate
from animeditor.io.gltf.read import read_gltf
from animeditor.io.project.load import load_project
from tests.interop.conftest import HERE

pytestmark = pytest.mark.blender


SAMPLES = HERE.parent / "data" / "gltf_samples"


@pytest.fixture(scope="module")
def skinned_exports(exported, tmp_path_factory) -> dict[str, tuple[Path, Path]]:
    """Skinned projects and their exports: the skinning demo, and the RiggedSimple sample imported
    and exported again."""
    from animeditor.io.gltf.export import export_gltf
    from animeditor.io.gltf.importer import import_gltf_project

    out = {"skinning_demo": exported["skinning_demo"]}
    where = tmp_path_factory.mktemp("blender_sample")
    project = where / "RiggedSimple.animproj"
    import_gltf_project(SAMPLES / "RiggedSimple.gltf", project)
    export_gltf(load_project(project), where / "RiggedSimple.glb")
    out["RiggedSimple"] = (project, where / "RiggedSimple.glb")
    return out


@pytest.fixture(scope="module")
def blender_results(exported, skinned_exports, tmp_path_factory):
    blender = shutil.which("blender")
    if blender is None:
        pytest.skip("blender is not installed (scripts/install-test-deps.sh installs Debian's Blender 3.4)")
    out = tmp_path_factory.mktemp("blender") / "results.json"
    files = sorted({str(glb) for _, glb in [*exported.values(), *skinned_exports.values()]})
    # Blender's embedded Python takes its prefix from the first python3 on PATH: under a pyenv or
    # venv interpreter that is the wrong one (no numpy for the importer), so Blender's own folder
    # goes first.
    env = {**os.environ, "PATH": str(Path(blender).resolve().parent) + os.pathsep + os.environ.get("PATH", "")}
    result = subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                             str(HERE / "blender_import.py"), "--", str(out), *files],
                            capture_output=True, text=True, timeout=600, env=env)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    problems = [line for line in (result.stdout + result.stderr).splitlines()
                if line.startswith(("Error", "Traceback")) or "Exception" in line]
    assert not problems, problems
    return json.loads(out.read_text())


def _exact_in_blender(gltf: dict) -> set[str]:
    """Objects whose world position Blender must reproduce: they and their parents are animated by
    LINEAR or STEP translation keys at most (Blender lerps rotations per component and ignores
    CUBICSPLINE tangents, see README 'glTF'). Skinned mesh objects are left out (their node's transform
    means nothing in glTF: see test_blender_imports_skinned_exports_with_their_armatures)."""
    samplers = gltf["animations"][0]["samplers"] if gltf.get("animations") else []
    channels = gltf["animations"][0]["channels"] if gltf.get("animations") else []
    moving = {}
    for channel in channels:
        target = channel["target"]
        if target.get("path") in ("translation", "rotation", "scale"):
            ok = target["path"] == "translation" and samplers[channel["sampler"]]["interpolation"] in ("LINEAR", "STEP")
            moving[target["node"]] = moving.get(target["node"], True) and ok
    parent = {c: i for i, n in enumerate(gltf["nodes"]) for c in n.get("children", [])}
    out = set()
    for i, node in enumerate(gltf["nodes"]):
        chain, j = [i], i
        while j in parent:
            j = parent[j]
            chain.append(j)
        oid = node.get("extras", {}).get("animeditor", {}).get("id")
        if "skin" in node:   # glTF ignores a skinned mesh node's transform; Blender puts it under its armature
            continue
        if oid is not None and all(moving.get(k, True) for k in chain):   # (joint nodes are bones, no objects)
            out.add(oid)
    return out


def test_blender_imports_every_example(exported, blender_results):
    for name, (project, glb) in exported.items():
        got = blender_results[str(glb)]
        assert got["result"] == ["FINISHED"], name
        doc = load_project(project)
        assert set(got["objects"]) == set(doc.objects), name
        gltf, _ = read_gltf(glb)
        for oid, obj in doc.objects.items():
            if obj.kind == "morph_mesh":
                names = list(obj.component_names["morph_weight"])
                assert got["objects"][oid]["shape_keys"][1:] == names, (name, oid)
        node_channels = [c for a in gltf.get("animations", []) for c in a["channels"] if "node" in c["target"]]
        if node_channels:   # (Blender 3.4 ignores KHR_animation_pointer channels)
            assert got["actions"] >= 1, name


def test_blender_places_linearly_keyed_objects_where_the_editor_does(exported, blender_results):
    checked = 0
    for name, (project, glb) in exported.items():
        doc = load_project(project)
        assert doc.fps == 24.0  # the script imports at Blender's default 24 fps
        got = blender_results[str(glb)]
        gltf, _ = read_gltf(glb)
        for oid in sorted(_exact_in_blender(gltf)):
            blender = np.array(got["objects"][oid]["world_translation"])
            for frame, position in zip(got["frames"], blender):
                if not doc.frame_start <= frame <= doc.frame_end:
                    continue
                want = np.array(evaluate(doc, frame / doc.fps).objects[oid].world_matrix)[:3, 3]
                np.testing.assert_allclose(position, want, atol=1e-4, err_msg=f"{name} {oid} frame {frame}")
                checked += 1
    assert checked > 100


def _blender_point(frame: int, gltf: dict) -> float:
    """The project time of Blender frame ``frame`` (the script imports at 24 fps; glTF times are the
    project's shifted by the export's ``time_shift_s``)."""
    return frame / 24.0 - float(gltf["asset"]["extras"]["animeditor"]["time_shift_s"])


def test_blender_imports_skinned_exports_with_their_armatures(skinned_exports, blender_results):
    """Blender's armatures have as many bones as we export; at three frames (0, 3/8 and 6/8 of the
    range) its posed bone heads in world space (``arm.matrix_world @ pose_bone.head``) are ours to
    1e-4 of the model's size (heads do not depend on how Blender's importer re-orients bones, its
    "Bone Dir" option); the linear-skinned meshes' depsgraph-evaluated vertices (world space) are
    ``render.skin_build.evaluated_vertices`` to 1e-3 of the size, vertex by vertex (Blender keeps the
    exported vertex order; the count is asserted). Dual-quaternion meshes export as linear (a note in
    the export report), so their Blender vertices are not ours and are not compared. Blender
    interpolates quaternion keys per component, not by slerp: between keys far apart (RiggedSimple's
    1 s intervals) its vertices are off by some 1e-4 of the size, hence the 1e-3."""
    from animeditor.core.skeleton.armature import armature_of
    from animeditor.render.skin_build import evaluated_vertices

    for name, (project, glb) in skinned_exports.items():
        doc = load_project(project)
        gltf, _ = read_gltf(glb)
        got = blender_results[str(glb)]
        assert got["result"] == ["FINISHED"], name
        skinned = [oid for oid, o in doc.objects.items() if "skin" in o.data]
        armatures = [oid for oid, o in doc.objects.items() if o.kind == "armature"]
        assert skinned and armatures, name
        pose0 = evaluate(doc, doc.time_range_s()[0])
        points = np.concatenate([evaluated_vertices(doc, pose0, oid) for oid in skinned])
        size = float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
        assert set(got["armatures"]) == set(armatures), name
        frames = got["skinned"][skinned[0]]["frames"]
        assert len(frames) == 3, (name, frames)
        for aid in armatures:
            blender = got["armatures"][aid]
            bones = [b.name for b in armature_of(doc.objects[aid]).bones]
            exported_joints = [n for n in gltf["nodes"] if n.get("extras", {}).get("animeditor", {}).get("armature") == aid]
            assert blender["bone_count"] == len(bones) == len(exported_joints), (name, aid)
            assert set(blender["heads"]) == set(bones), (name, aid)
            for frame in frames:
                k = got["frames"].index(frame)
                pose = evaluate(doc, _blender_point(frame, gltf)).armatures[aid]
                for bone in bones:
                    np.testing.assert_allclose(blender["heads"][bone][k], pose.heads()[pose.index[bone]],
                                               atol=1e-4 * size, rtol=0, err_msg=f"{name} {aid} {bone} frame {frame}")
        assert set(got["skinned"]) == set(skinned), name
        linear = [oid for oid in skinned if doc.objects[oid].data["skin"].get("method", "linear") == "linear"]
        assert linear, name
        for oid in linear:
            entry = got["skinned"][oid]
            for frame, vertices in zip(entry["frames"], entry["vertices"]):
                ours = evaluated_vertices(doc, evaluate(doc, _blender_point(frame, gltf)), oid)
                assert np.shape(vertices) == ours.shape, (name, oid)
                np.testing.assert_allclose(vertices, ours, atol=1e-3 * size, rtol=0, err_msg=f"{name} {oid} frame {frame}")
