"""Blender 3.4 imports every exported example without errors, with every object, its shape keys,
and (for objects moved only by LINEAR/STEP translation keys, which Blender interpolates exactly as
glTF does) the same world positions at every frame. One Blender process imports all examples."""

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


@pytest.fixture(scope="module")
def blender_results(exported, tmp_path_factory):
    blender = shutil.which("blender")
    if blender is None:
        pytest.skip("blender is not installed (scripts/install-test-deps.sh installs Debian's Blender 3.4)")
    out = tmp_path_factory.mktemp("blender") / "results.json"
    files = [str(glb) for _, glb in exported.values()]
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
    CUBICSPLINE tangents, see README 'glTF')."""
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
        if all(moving.get(k, True) for k in chain):
            out.add(node["extras"]["animeditor"]["id"])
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
