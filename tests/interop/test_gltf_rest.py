"""The rest of glTF import, checked against the outside tools: an orthographic camera's projection in
three.js equals ours, a two-material mesh shows two materials in three.js, and both exports pass the
Khronos validator with no errors and no warnings."""

from __future__ import annotations

import json
import subprocess

import numpy as np

from animeditor.io.gltf.export import export_gltf
from animeditor.io.gltf.importer import import_gltf_project
from animeditor.io.project.load import load_project
from animeditor.render.offline import scene_camera
from tests.interop.conftest import HERE, node_or_skip
from tests.interop.test_gltf_validator import _validate
from tests.io.test_gltf_cameras import ORTHO, ortho_file
from tests.io.test_gltf_primitives import BLUE, RED, two_material_file


def _three_scene(node: str, path) -> dict:
    result = subprocess.run([node, str(HERE / "three_scene.mjs"), str(path)], capture_output=True, text=True,
                            timeout=300, cwd=HERE)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def _exported(tmp_path, source, name):
    import_gltf_project(source, tmp_path / f"{name}.animproj")
    doc = load_project(tmp_path / f"{name}.animproj")
    out = tmp_path / f"{name}.glb"
    export_gltf(doc, out)
    return doc, out


def test_threejs_orthographic_projection_equals_ours(tmp_path):
    node = node_or_skip()
    doc, glb = _exported(tmp_path, ortho_file(tmp_path / "cams.gltf"), "cams")
    three = _three_scene(node, glb)["cameras"]
    assert three["top"]["type"] == "OrthographicCamera"
    theirs = np.array(three["top"]["projection"]).reshape(4, 4).T    # three.js stores column-major
    ours = scene_camera(doc, "top", 0.0).projection_matrix(ORTHO["xmag"] / ORTHO["ymag"])
    np.testing.assert_allclose(theirs, ours, atol=1e-6)
    assert three["persp"]["type"] == "PerspectiveCamera"


def test_threejs_shows_both_materials_of_a_two_primitive_mesh(tmp_path):
    node = node_or_skip()
    _, glb = _exported(tmp_path, two_material_file(tmp_path / "pair.gltf"), "pair")
    meshes = [m for ms in _three_scene(node, glb)["meshes"].values() for m in ms]
    # three.js keeps colours in linear space as glTF's factors are: compare the factors.
    assert sorted(tuple(np.round(m["color"], 6)) for m in meshes) == sorted([tuple(RED[:3]), tuple(BLUE[:3])])
    assert [m["triangles"] for m in meshes] == [2, 2]


def test_exports_validate_without_errors_or_warnings(tmp_path):
    node = node_or_skip()
    files = [_exported(tmp_path, ortho_file(tmp_path / "cams.gltf"), "cams")[1],
             _exported(tmp_path, two_material_file(tmp_path / "pair.gltf"), "pair")[1]]
    for path, report in _validate(node, files).items():
        problems = [m for m in report["messages"] if m["severity"] <= 1]
        assert report["errors"] == 0 and report["warnings"] == 0, (path, problems)
