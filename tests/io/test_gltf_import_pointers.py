"""glTF import of the rest of glTF: KHR_animation_pointer channels addressing node TRS and node or
mesh weights import as the ordinary channels would (AnimateAllTheThings animates every node that
way); other pointers are still reported by pointer."""

from __future__ import annotations

import numpy as np

from animeditor.core.evaluate import evaluate
from animeditor.io.gltf.importer import import_gltf
from tests.io.gltf_build import GltfFile, pointer_target, quad_primitive

TIMES = np.array([0.0, 0.5, 1.0, 1.5])


def _trs_file(path, pointers: bool, interpolation: str = "LINEAR"):
    f = GltfFile()
    parent = f.node(name="parent", translation=[1.0, 0.0, 0.0])
    child = f.node(root=False, name="child")
    f.gltf["nodes"][parent]["children"] = [child]
    animation: dict = {"name": "all", "channels": []}
    angle = np.array([0.0, 1.0, 2.5, 0.3])
    rot = np.stack([np.zeros(4), np.sin(angle / 2), np.zeros(4), np.cos(angle / 2)], axis=1)   # x y z w
    channels = {
        (parent, "translation"): np.array([[0, 0, 0], [1, 2, 3], [-1, 0, 2], [0.5, 0.5, 0.5]]),
        (parent, "rotation"): rot,
        (child, "scale"): np.array([[1, 1, 1], [2, 1, 1], [1, 3, 1], [0.5, 0.5, 2]]),
        (child, "translation"): np.array([[0, 1, 0], [0, 2, 0], [1, 1, 1], [0, 0, 0]]),
    }
    for (node, path_name), values in channels.items():
        if interpolation == "CUBICSPLINE":
            values = np.stack([values * 0.3, values, -values * 0.2], axis=1).reshape(-1, values.shape[1])
        s = f.sampler(animation, TIMES, values, interpolation)
        target = pointer_target(f"/nodes/{node}/{path_name}") if pointers else {"node": node, "path": path_name}
        animation["channels"].append({"sampler": s, "target": target})
    f.add("animations", animation)
    if pointers:
        f.gltf["extensionsUsed"] = ["KHR_animation_pointer"]
    return f.write(path)


def _assert_same_motion(a, b, objects):
    for t in np.linspace(-0.2, 1.8, 81):
        pa, pb = evaluate(a, float(t)), evaluate(b, float(t))
        for oid in objects:
            np.testing.assert_allclose(pb.objects[oid].world_matrix, pa.objects[oid].world_matrix, atol=1e-9,
                                       err_msg=f"{oid} at {t}")


def test_pointer_node_trs_equals_the_same_animation_as_ordinary_channels(tmp_path):
    for interpolation in ("LINEAR", "STEP", "CUBICSPLINE"):
        ordinary, _ = import_gltf(_trs_file(tmp_path / f"o{interpolation}.gltf", False, interpolation))
        pointed, report = import_gltf(_trs_file(tmp_path / f"p{interpolation}.gltf", True, interpolation))
        assert not [w for w in report.warnings if "not imported" in w], report.warnings
        assert len(pointed.curves) == len(ordinary.curves) > 0
        assert len(pointed.rotation_tracks) == len(ordinary.rotation_tracks)
        _assert_same_motion(ordinary, pointed, ("parent", "child"))


def _weights_file(path, how: str):
    """Two nodes sharing a two-target morph mesh; weights animated by ``how``: "ordinary" (one channel
    per node), "node" (a /nodes/N/weights pointer per node) or "mesh" (one /meshes/0/weights pointer)."""
    f = GltfFile()
    mesh = f.add("meshes", {"name": "m", "primitives": [quad_primitive(f, 0.0, targets=2)], "weights": [0.0, 0.0],
                            "extras": {"targetNames": ["up", "upper"]}})
    nodes = [f.node(name="a", mesh=mesh), f.node(name="b", mesh=mesh, translation=[3.0, 0.0, 0.0])]
    animation: dict = {"channels": []}
    values = np.array([[0.0, 0.0], [1.0, 0.2], [0.5, 0.9], [0.0, 1.0]]).reshape(-1, 1)
    if how == "mesh":
        animation["channels"].append({"sampler": f.sampler(animation, TIMES, values),
                                      "target": pointer_target(f"/meshes/{mesh}/weights")})
    else:
        for n in nodes:
            target = {"node": n, "path": "weights"} if how == "ordinary" else pointer_target(f"/nodes/{n}/weights")
            animation["channels"].append({"sampler": f.sampler(animation, TIMES, values), "target": target})
    f.add("animations", animation)
    return f.write(path)


def test_pointer_node_and_mesh_weights_are_morph_weight_curves(tmp_path):
    ordinary, _ = import_gltf(_weights_file(tmp_path / "o.gltf", "ordinary"))
    for how in ("node", "mesh"):
        doc, report = import_gltf(_weights_file(tmp_path / f"{how}.gltf", how))
        assert not [w for w in report.warnings if "not imported" in w], report.warnings
        assert sorted(c.target for c in doc.curves.values()) == sorted(c.target for c in ordinary.curves.values())
        assert {c.target for c in doc.curves.values()} == {"a/morph_weight[up]", "a/morph_weight[upper]",
                                                            "b/morph_weight[up]", "b/morph_weight[upper]"}
        for t in np.linspace(0.0, 1.5, 31):
            pa, pb = evaluate(ordinary, float(t)), evaluate(doc, float(t))
            for oid in ("a", "b"):
                np.testing.assert_allclose(pb.objects[oid].value("morph_weight"),
                                           pa.objects[oid].value("morph_weight"), atol=1e-9)


def test_other_pointers_are_still_reported_by_pointer(tmp_path):
    f = GltfFile()
    f.node(name="n")
    animation: dict = {"channels": []}
    for pointer in ("/cameras/0/perspective/yfov", "/nodes/7/translation", "/extensions/KHR_lights_punctual/lights/0/intensity"):
        animation["channels"].append({"sampler": f.sampler(animation, TIMES, np.arange(4.0)),
                                      "target": pointer_target(pointer)})
    f.add("animations", animation)
    _, report = import_gltf(f.write(tmp_path / "other.gltf"))
    for pointer in ("/cameras/0/perspective/yfov", "/nodes/7/translation", "/extensions/KHR_lights_punctual/lights/0/intensity"):
        assert any(repr(pointer) in w and "not imported" in w for w in report.warnings), (pointer, report.warnings)
