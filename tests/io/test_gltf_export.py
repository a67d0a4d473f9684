"""glTF export: file structure (read back with trimesh too), determinism, the interpolation mapping of
every channel of the demo, the report's measured errors, morph targets, texture transforms, and
the exporter's fallbacks (pose modifiers, unknown modifiers, cancel)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.scene_object import SceneObject
from animeditor.io.gltf.read import read_accessor, read_gltf
from animeditor.io.gltf.channels import evaluate_keys
from animeditor.io.gltf.export import ExportCancelled, GltfExportError, build_gltf, export_gltf
from animeditor.io.gltf.import_animation import read_sampler
from animeditor.io.project.load import load_project

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def demo():
    return load_project(EXAMPLES / "gltf_demo.animproj")


@pytest.fixture(scope="module")
def demo_file(demo, tmp_path_factory):
    path = tmp_path_factory.mktemp("export") / "demo.glb"
    report = export_gltf(demo, path)
    gltf, buffers = read_gltf(path)
    return path, report, gltf, buffers


def _channels(gltf, buffers, name: str | None = None) -> dict:
    """{(object id or pointer, path): SamplerKeys} of the file's first animation, or of the one called
    ``name`` (rotations back to w-first)."""
    out = {}
    animation = gltf["animations"][0] if name is None else next(a for a in gltf["animations"] if a["name"] == name)
    for channel in animation["channels"]:
        target = channel["target"]
        if target["path"] == "pointer":
            key = (target["extensions"]["KHR_animation_pointer"]["pointer"], "pointer")
        else:
            mine = gltf["nodes"][target["node"]]["extras"]["animeditor"]
            # an object's node has its id; a bone's joint node its armature and bone
            owner = mine["id"] if "id" in mine else f"{mine['armature']}/bones[{mine['bone']}]"
            key = (owner, target["path"])
        out[key] = read_sampler(gltf, buffers, animation["samplers"][channel["sampler"]],
                                target["path"] == "rotation", str(key))
    return out


def test_the_same_document_gives_the_same_bytes(demo, tmp_path):
    a, b = tmp_path / "a.glb", tmp_path / "b.glb"
    export_gltf(demo, a)
    export_gltf(load_project(EXAMPLES / "gltf_demo.animproj"), b)
    assert a.read_bytes() == b.read_bytes()
    c, d = tmp_path / "c.gltf", tmp_path / "d.gltf"
    export_gltf(demo, c)
    export_gltf(demo, d)
    assert c.read_bytes() == d.read_bytes()
    assert json.loads(c.read_text())["buffers"][0]["uri"].startswith("data:application/octet-stream;base64,")


def test_trimesh_reads_the_scene_graph_at_the_first_frame(demo, demo_file):
    import trimesh

    path, _, gltf, _ = demo_file
    scene = trimesh.load_scene(str(path), process=False)
    pose = evaluate(demo, 0.0)
    names = {o.name: oid for oid, o in demo.objects.items()}
    for node_name in scene.graph.nodes_geometry:
        oid = names[node_name]
        world, _ = scene.graph[node_name]
        np.testing.assert_allclose(world, pose.objects[oid].world_matrix, atol=1e-6, err_msg=oid)
    assert len(gltf["nodes"]) == len(demo.objects)
    hopper = gltf["nodes"][[n["name"] for n in gltf["nodes"]].index("Hopper")]
    stage = gltf["nodes"][[n["name"] for n in gltf["nodes"]].index("Stage")]
    assert gltf["nodes"].index(hopper) in stage["children"]


def test_nodes_hold_rest_rotations_in_gltf_order_and_meshes_normals_and_uvs(demo, demo_file):
    _, _, gltf, buffers = demo_file
    camera = next(n for n in gltf["nodes"] if n["name"] == "Camera")
    w, x, y, z = demo.objects["camera"].value("rotation_quaternion")
    np.testing.assert_allclose(camera["rotation"], [x, y, z, w], atol=1e-12)
    assert gltf["cameras"][camera["camera"]]["perspective"]["yfov"] == pytest.approx(math.radians(55.0))
    ball = gltf["meshes"][next(n for n in gltf["nodes"] if n["name"] == "Blinker")["mesh"]]
    attributes = ball["primitives"][0]["attributes"]
    normals = read_accessor(gltf, buffers, attributes["NORMAL"])
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6)
    uv = read_accessor(gltf, buffers, attributes["TEXCOORD_0"])
    assert uv.min() >= 0.0 and uv.max() <= 1.0
    material = gltf["materials"][ball["primitives"][0]["material"]]
    np.testing.assert_allclose(material["pbrMetallicRoughness"]["baseColorFactor"],
                               evaluate(demo, 0.0).objects["blinker"].value("color"), atol=1e-12)


def test_every_channel_of_the_demo_takes_the_expected_interpolation(demo_file):
    _, _, gltf, buffers = demo_file
    got = {k: v.interpolation for k, v in _channels(gltf, buffers).items() if k[1] != "pointer"}
    assert got == {
        ("stage", "rotation"): "LINEAR",           # slerp track
        ("hopper", "translation"): "CUBICSPLINE",   # 1/3-handle Bezier x, quad easing y
        ("hopper", "scale"): "STEP",                # constant keys
        ("turner", "rotation"): "LINEAR",           # squad / nlerp: sampled slerp keys
        ("long_way", "rotation"): "LINEAR",         # long arc split into short ones
        ("tumbler", "translation"): "LINEAR",       # sine easing, ping-pong: sampled
        ("tumbler", "rotation"): "LINEAR",          # Euler: sampled
        ("stepper", "rotation"): "STEP",            # Euler with constant keys
        ("swinger", "rotation"): "CUBICSPLINE",     # quaternion components
    }


def test_cubicspline_tangents_are_the_bezier_handles(demo, demo_file):
    _, _, gltf, buffers = demo_file
    keys = _channels(gltf, buffers)[("hopper", "translation")]
    curve = demo.curves["hop_x"]
    # Closed form: a Bezier segment with handles at 1/3 has slope 3 (handle - key) / duration at its ends.
    for i in range(len(curve) - 1):
        d = curve.times[i + 1] - curve.times[i]
        at = np.flatnonzero(np.isclose(keys.times, curve.times[i], atol=1e-6))[0]
        slope = 3.0 * (curve.handle_right[i, 1] - curve.values[i]) / d
        assert keys.out_tangents[at, 0] == pytest.approx(slope, abs=1e-5)


def test_reported_errors_bound_the_real_ones_and_exact_channels_are_exact(demo, demo_file):
    _, report, gltf, buffers = demo_file
    channels = _channels(gltf, buffers)
    times = np.linspace(0.0, 4.0, 577) + 0.0011   # 6 per frame, off the frames
    pose = [evaluate(demo, float(t)) for t in times]
    approximated = {a.target for a in report.approximations}
    for (oid, path), keys in channels.items():
        if path not in ("translation", "rotation", "scale"):
            continue
        got = evaluate_keys(keys, times)
        if path == "rotation":
            from animeditor.core.rotation.quaternion import angle_between

            error = angle_between(np.array([p.objects[oid].rotation_quaternion for p in pose]), got)
        else:
            want = np.array([p.objects[oid].value("location" if path == "translation" else "scale") for p in pose])
            error = np.abs(want - got).max(axis=1)
        bound = 1e-4 if f"{oid}/{path}" in approximated else 1e-5
        assert error.max() < bound, (oid, path, error.max())
    assert all(a.max_error < 1e-4 for a in report.approximations)
    assert any("ping_pong" in w for w in report.warnings)


def test_rotation_keys_are_unit_and_hemisphere_continuous(demo_file):
    _, _, gltf, buffers = demo_file
    for (oid, path), keys in _channels(gltf, buffers).items():
        if path == "rotation" and keys.interpolation != "CUBICSPLINE":
            np.testing.assert_allclose(np.linalg.norm(keys.values, axis=1), 1.0, atol=1e-6)
            assert np.all(np.sum(keys.values[1:] * keys.values[:-1], axis=1) >= 0.0), oid


def test_flipbook_and_scrolling_uvs_become_texture_transform_keys(demo, demo_file):
    _, report, gltf, buffers = demo_file
    channels = _channels(gltf, buffers)
    sign = next(m for m in gltf["materials"] if m["name"] == "Sign")
    index = gltf["materials"].index(sign)
    offset = channels[(f"/materials/{index}/pbrMetallicRoughness/baseColorTexture/extensions/"
                       f"KHR_texture_transform/offset", "pointer")]
    assert offset.interpolation == "STEP"
    # 4 frames per second through a 2 x 2 sheet, read left to right from the top (glTF's v runs down).
    np.testing.assert_allclose(offset.values[:5], [[0, 0], [0.5, 0], [0, 0.5], [0.5, 0.5], [0, 0]], atol=1e-7)
    np.testing.assert_allclose(offset.times[:5], [0, 0.25, 0.5, 0.75, 1.0], atol=1e-6)
    assert sign["pbrMetallicRoughness"]["baseColorTexture"]["extensions"]["KHR_texture_transform"]["scale"] == [0.5, 0.5]
    assert {"KHR_animation_pointer", "KHR_texture_transform"} <= set(gltf["extensionsUsed"])
    assert "extensionsRequired" not in gltf
    assert any("first frame" in n for n in report.notes)


def test_texture_lookups_match_the_editors_uv_transform(demo):
    """Where the editor samples the texture (core.texture.uv_transform + the atlas cell) is where glTF's
    KHR_texture_transform samples it, for flipbook cells and rotated, scaled, offset uvs."""
    from animeditor.core.texture.texture import AtlasGrid
    from animeditor.core.texture.uv_transform import transform_uvs, uv_matrices
    from animeditor.io.gltf.texture_export import gltf_transforms, transform_matrices

    rng = np.random.default_rng(3)
    uv = rng.uniform(0.2, 0.8, (50, 2))
    for grid, frame, offset, scale, angle in ((AtlasGrid(2, 2), 3, (0.0, 0.0), (1.0, 1.0), 0.0),
                                              (AtlasGrid(1, 1), 0, (0.1, -0.2), (0.7, 1.3), 0.4),
                                              (AtlasGrid(2, 2), 2, (0.05, 0.02), (0.8, 0.8), 0.3)):
        st = transform_uvs(uv_matrices(offset, scale, angle), uv)
        rect = grid.frame_rects([frame])[0]
        texel_ours = rect[:2] + rect[2:] * st                          # v up
        g = gltf_transforms(transform_matrices(grid, np.array([frame]), np.array([offset]), np.array([scale]),
                                               np.array([angle])))[0]
        c, s = math.cos(g[2]), math.sin(g[2])
        uv_gltf = np.stack([uv[:, 0], 1.0 - uv[:, 1]], axis=1) * g[3:5]
        texel_gltf = uv_gltf @ np.array([[c, s], [-s, c]]).T + g[:2]  # glTF: T · R · S, v down
        np.testing.assert_allclose(np.stack([texel_gltf[:, 0], 1.0 - texel_gltf[:, 1]], axis=1), texel_ours,
                                   atol=1e-12)


def test_morph_targets_and_their_weights(tmp_path):
    from animeditor.core.mesh.morph_objects import morph_mesh_spec
    from animeditor.io.media.morph_import import morph_ref_mesh

    doc = load_project(EXAMPLES / "morph_demo.animproj")
    path = tmp_path / "morph.glb"
    export_gltf(doc, path)
    gltf, buffers = read_gltf(path)
    face = next(n for n in gltf["nodes"] if n["extras"]["animeditor"]["id"] == "face")
    mesh = gltf["meshes"][face["mesh"]]
    spec = morph_mesh_spec(doc.objects["face"])
    assert mesh["extras"]["targetNames"] == list(spec.names)
    primitive = mesh["primitives"][0]
    base = read_accessor(gltf, buffers, primitive["attributes"]["POSITION"])
    smile = morph_ref_mesh(spec.targets[0].mesh, doc.resolve_asset)
    np.testing.assert_allclose(base + read_accessor(gltf, buffers, primitive["targets"][0]["POSITION"]),
                               smile.positions, atol=1e-6)
    weights = _channels(gltf, buffers)[("face", "weights")]
    assert weights.values.shape[1] == 3
    # The keyed states: two later states, one-hot at whole states; the channel of three states has 2 weights.
    shifter = _channels(gltf, buffers)[("shifter", "weights")]
    assert shifter.values.shape[1] == 2
    x = doc.curve_for("shifter/morph_state")[1].sample(shifter.times)
    whole = np.isclose(x, np.round(x), atol=1e-9) & (x > 0.5)
    onehot = np.zeros((int(whole.sum()), 2))
    onehot[np.arange(onehot.shape[0]), np.round(x[whole]).astype(int) - 1] = 1.0
    np.testing.assert_allclose(shifter.values[whole], onehot, atol=1e-6)


def _doc_with(obj: SceneObject, curves: dict) -> Document:
    doc = Document(fps=24.0, frame_start=0, frame_end=48)
    doc.apply_patch({("objects", "o"): obj, **{("curves", k): v for k, v in curves.items()}})
    return doc


def test_an_object_a_pose_modifier_moves_is_baked_from_the_evaluated_model(tmp_path, monkeypatch):
    from animeditor.core import pose_modifiers
    from animeditor.core.pose_modifiers import register_pose_modifier

    # The registry is the test's own: a modifier left registered would make every later range
    # evaluation of the session take the per-time path.
    monkeypatch.setattr(pose_modifiers, "_REGISTERED", list(pose_modifiers._REGISTERED))

    @register_pose_modifier
    def wiggle(document, time_s, values):  # a modifier the exporter knows nothing about
        for oid, obj in document.objects.items():
            if obj.data.get("test_wiggle") and oid in values:
                values[oid]["location"][1] += 0.2 * math.sin(3.0 * time_s)

    doc = _doc_with(SceneObject("O", kind="mesh", data={"mesh": {"primitive": "cube"}, "test_wiggle": True}),
                    {"x": Curve.from_keys("o/location[0]", [Key("a", 0.0, 0.0, interp="linear"), Key("b", 1.0, 4.0)])})
    doc.apply_patch({("settings", "frame_end"): 24})
    path = tmp_path / "w.glb"
    report = export_gltf(doc, path)
    assert any("pose modifier" in w for w in report.warnings)
    keys = _channels(*read_gltf(path))[("o", "translation")]
    times = np.linspace(0.0, 1.0, 201)
    want = np.array([evaluate(doc, float(t)).objects["o"].location for t in times])
    np.testing.assert_allclose(evaluate_keys(keys, times), want, atol=1e-4)


def test_cancel_writes_nothing_and_progress_reaches_one(demo, tmp_path):
    seen = []
    with pytest.raises(ExportCancelled):
        export_gltf(demo, tmp_path / "x.glb", progress=seen.append, cancel=lambda: len(seen) >= 2)
    assert not (tmp_path / "x.glb").exists()
    seen.clear()
    export_gltf(demo, tmp_path / "y.glb", progress=seen.append)
    assert seen == sorted(seen) and seen[-1] == 1.0


def test_a_bad_suffix_says_what_it_expected(demo, tmp_path):
    with pytest.raises(GltfExportError, match=r"expected a \.glb or \.gltf file; got '\.fbx'"):
        export_gltf(demo, tmp_path / "x.fbx")


def test_negative_times_are_shifted_and_said(tmp_path):
    doc = Document(fps=24.0, frame_start=-24, frame_end=24)
    doc.apply_patch({("objects", "o"): SceneObject("O"),
                     ("curves", "x"): Curve.from_keys("o/location[0]", [Key("a", -1.0, 0.0, interp="linear"),
                                                                        Key("b", 1.0, 2.0)])})
    gltf, binary, report = build_gltf(doc)
    assert any("shifted by 1 s" in n for n in report.notes)
    accessor = gltf["accessors"][gltf["animations"][0]["samplers"][0]["input"]]
    assert accessor["min"] == [0.0] and accessor["max"] == [2.0]
