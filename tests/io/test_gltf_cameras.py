"""Orthographic cameras stay orthographic: glTF import gives ``projection: "orthographic"`` with
xmag/ymag/near/far, the export writes them back, ``render --camera`` looks through them; files
without a projection are perspective as before."""

from __future__ import annotations

import math

import numpy as np

from animeditor.io.gltf.export import build_gltf, export_gltf
from animeditor.io.gltf.importer import import_gltf, import_gltf_project
from animeditor.io.project.load import load_project
from animeditor.render.offline import scene_camera
from tests.io.gltf_build import GltfFile

ORTHO = {"xmag": 3.0, "ymag": 1.5, "znear": 0.0, "zfar": 40.0}


def ortho_file(path):
    f = GltfFile()
    f.add("cameras", {"name": "top", "type": "orthographic", "orthographic": dict(ORTHO)})
    f.add("cameras", {"name": "persp", "type": "perspective",
                      "perspective": {"yfov": 0.7, "znear": 0.5, "zfar": 90.0}})
    half = math.sqrt(0.5)
    f.node(name="top", camera=0, translation=[0.0, 10.0, 0.0], rotation=[-half, 0.0, 0.0, half])
    f.node(name="persp", camera=1, translation=[0.0, 0.0, 5.0])
    return f.write(path)


def test_an_orthographic_camera_round_trips(tmp_path):
    source = ortho_file(tmp_path / "cams.gltf")
    doc, report = import_gltf(source)
    assert not report.warnings, report.warnings
    assert doc.objects["top"].data["camera"] == {"projection": "orthographic", "xmag": 3.0, "ymag": 1.5,
                                                 "near": 0.0, "far": 40.0}
    assert doc.objects["persp"].data["camera"] == {"fov_y_rad": doc.objects["persp"].data["camera"]["fov_y_rad"],
                                                   "near": 0.5, "far": 90.0}
    # import -> save -> load -> export -> import
    import_gltf_project(source, tmp_path / "cams.animproj")
    loaded = load_project(tmp_path / "cams.animproj")
    gltf, _, _ = build_gltf(loaded)
    cameras = {c["name"]: c for c in gltf["cameras"]}
    assert cameras["top"] == {"name": "top", "type": "orthographic", "orthographic": ORTHO}
    assert cameras["persp"]["type"] == "perspective"
    export_gltf(loaded, tmp_path / "again.glb")
    again, _ = import_gltf(tmp_path / "again.glb")
    assert again.objects["top"].data["camera"] == doc.objects["top"].data["camera"]


def test_render_looks_through_an_orthographic_camera(tmp_path):
    doc, _ = import_gltf(ortho_file(tmp_path / "cams.gltf"))
    camera = scene_camera(doc, "top", 0.0)
    assert camera.ortho and camera.near == 0.0 and camera.far == 40.0
    p = camera.projection_matrix(ORTHO["xmag"] / ORTHO["ymag"])
    n, f = 0.0, 40.0
    want = np.array([[1 / 3.0, 0, 0, 0], [0, 1 / 1.5, 0, 0], [0, 0, 2 / (n - f), (f + n) / (n - f)], [0, 0, 0, 1]])
    np.testing.assert_allclose(p, want, atol=1e-12)   # glTF's orthographic projection
    # It looks straight down from y = 10: a point below it is in the middle, its depth in [-1, 1].
    clip = p @ camera.view_matrix() @ np.array([1.0, 0.0, -0.75, 1.0])
    np.testing.assert_allclose(clip[:2], [1.0 / 3.0, 0.75 / 1.5], atol=1e-12)
    assert -1.0 < clip[2] < 1.0
    right, up, forward = camera.basis()
    np.testing.assert_allclose(forward, [0, -1, 0], atol=1e-12)
    origin, direction = camera.ray_from_pixel(50, 50, 100, 100)
    np.testing.assert_allclose(direction, [0, -1, 0], atol=1e-12)
    np.testing.assert_allclose(origin, [0, 10, 0], atol=1e-12)
    persp = scene_camera(doc, "persp", 0.0)
    assert not persp.ortho and persp.near == 0.5 and abs(persp.fov_y_rad - 0.7) < 1e-6
