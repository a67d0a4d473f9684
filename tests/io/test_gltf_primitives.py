"""A mesh with several primitives and materials keeps every primitive with its own material: the
object's ``data["materials"]`` face ranges; drawn with them; exported back as primitives."""

from __future__ import annotations

import numpy as np

from animeditor.io.gltf.export import build_gltf
from animeditor.io.gltf.importer import import_gltf, import_gltf_project
from animeditor.io.project.load import load_project
from animeditor.render.build import build_frame
from animeditor.render.camera import Camera
from tests.io.gltf_build import GltfFile, quad_primitive

RED, BLUE = [1.0, 0.0, 0.0, 1.0], [0.0, 0.2, 1.0, 1.0]


def two_material_file(path):
    f = GltfFile()
    red = f.add("materials", {"name": "red", "pbrMetallicRoughness": {"baseColorFactor": RED}})
    blue = f.add("materials", {"name": "blue", "pbrMetallicRoughness": {"baseColorFactor": BLUE}})
    mesh = f.add("meshes", {"name": "pair", "primitives": [quad_primitive(f, 0.0, red), quad_primitive(f, 2.0, blue)]})
    f.node(name="pair", mesh=mesh)
    return f.write(path)


def _colors(doc):
    frame = build_frame(doc, 0.0, Camera())
    return [(d.color, d.mesh.faces) for d in frame.meshes if d.object_id == "pair"]


def test_two_primitives_keep_their_materials_and_round_trip(tmp_path):
    doc, report = import_gltf(two_material_file(tmp_path / "pair.gltf"))
    assert not report.warnings, report.warnings
    obj = doc.objects["pair"]
    assert obj.value("color") == tuple(RED)
    assert obj.data["materials"] == [{"faces": 2}, {"faces": 2, "color": BLUE}]
    draws = _colors(doc)
    assert [c for c, _ in draws] == [tuple(RED), tuple(BLUE)]
    assert [f.shape[0] for _, f in draws] == [2, 2] and draws[0][1].max() < 4 <= draws[1][1].min()
    assert _colors(doc)[0][1] is draws[0][1]          # the same sub-mesh every frame (no re-upload)
    import_gltf_project(tmp_path / "pair.gltf", tmp_path / "pair.animproj")
    loaded = load_project(tmp_path / "pair.animproj")
    gltf, _, _ = build_gltf(loaded)
    primitives = gltf["meshes"][0]["primitives"]
    assert len(primitives) == 2
    colors = [gltf["materials"][p["material"]]["pbrMetallicRoughness"]["baseColorFactor"] for p in primitives]
    assert colors == [RED, BLUE]
    assert [gltf["accessors"][p["indices"]]["count"] for p in primitives] == [6, 6]
    from animeditor.io.gltf.export import export_gltf

    export_gltf(loaded, tmp_path / "again.glb")
    again, report = import_gltf(tmp_path / "again.glb")
    assert again.objects["pair"].data["materials"] == obj.data["materials"]
    assert again.objects["pair"].value("color") == tuple(RED)


def test_objects_without_materials_draw_as_one(tmp_path):
    doc, _ = import_gltf(two_material_file(tmp_path / "pair.gltf"))
    from dataclasses import replace

    plain = replace(doc.objects["pair"], data={k: v for k, v in doc.objects["pair"].data.items() if k != "materials"})
    doc.apply_patch({("objects", "pair"): plain})
    assert [c for c, _ in _colors(doc)] == [tuple(RED)]
