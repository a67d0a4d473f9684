"""glTF import: export → import → export round-trips every example's animation (every frame, 1e-6);
CUBICSPLINE tangents become Bezier handles exactly; a hand-written foreign file (matrix node, no
normals, 30 fps, all three interpolations) imports as written; morph targets and textures come
back; broken files are refused with the reason."""

from __future__ import annotations

import json
import struct
from pathlib import Path

import numpy as np
import pytest

from animeditor.core.rotation import quaternion as quat
from animeditor.core.evaluate import evaluate
from animeditor.io.gltf.read import GltfFormatError, read_gltf
from animeditor.io.gltf.channels import evaluate_keys
from animeditor.io.gltf.export import export_gltf
from animeditor.io.gltf.importer import import_gltf, import_gltf_project
from tests.io.test_gltf_export import _channels as _file_channels
from animeditor.io.media.meshes import load_mesh
from animeditor.io.project.load import load_project

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _channels(path, name: str | None = None) -> dict:
    return _file_channels(*read_gltf(path), name)


def _animation_names(path) -> list[str]:
    return [a.get("name") for a in read_gltf(path)[0].get("animations", [])]


@pytest.mark.parametrize("project", sorted(EXAMPLES.glob("*.animproj")), ids=lambda p: p.stem)
def test_export_import_export_round_trips_the_animation_at_every_frame(project, tmp_path):
    a = load_project(project)
    first = tmp_path / "first.glb"
    export_gltf(a, first)
    import_gltf_project(first, tmp_path / "imported" / "project.animproj")
    b = load_project(tmp_path / "imported" / "project.animproj")
    second = tmp_path / "second.glb"
    export_gltf(b, second)
    # every animation of the first export comes back under its name (with actions, each is one)
    names = _animation_names(first)
    assert sorted(names) == sorted(_animation_names(second))
    frames = np.arange(a.frame_start, a.frame_end + 1) / a.fps
    for name in names:
        one, two = _channels(first, name), _channels(second, name)
        assert set(one) == set(two), name
        for key, keys in one.items():
            v1, v2 = evaluate_keys(keys, frames), evaluate_keys(two[key], frames)
            error = quat.angle_between(v1, v2) if key[1] == "rotation" else np.abs(v1 - v2).max(axis=1)
            assert error.max() < 1e-6, (name, key)
    # And the imported project itself moves like the original, frame by frame: every object's world
    # matrix, and every skinned mesh's vertices. A skinned mesh object's own transform comes back from the
    # export's extras (its node is at the root and identity: glTF ignores that transform), but its own
    # *animation* cannot be carried (the export drops it with a note), so such an object's world matrix is
    # left out when it is animated. None of the examples animates one (asserted, so the exclusion stays
    # honest); tests/io/test_gltf_skins.py checks that case on its own. Skinned vertices are compared
    # where glTF carries them exactly: linear skinning (dual quaternion exports as linear, with a note)
    # of an armature without IK (IK exports baked, sampled to a measured error in the report).
    from animeditor.core.skeleton.armature import armature_of
    from animeditor.render.skin_build import evaluated_vertices

    skinned = {oid for oid, o in a.objects.items() if "skin" in o.data}
    exact_skins = {oid for oid in skinned if a.objects[oid].data["skin"].get("method", "linear") == "linear"
                   and not any(bone.ik is not None
                               for bone in armature_of(a.objects[a.objects[oid].data["skin"]["armature"]]).bones)}
    checked = frames[:: max(1, frames.size // 24)]
    moving = {oid for oid in skinned
              if not all(np.allclose(evaluate(a, float(t)).objects[oid].local_matrix,
                                     evaluate(a, float(checked[0])).objects[oid].local_matrix) for t in checked)}
    assert not moving, moving
    for t in checked:
        pa, pb = evaluate(a, float(t)), evaluate(b, float(t))
        for oid in a.objects:
            if oid not in moving:
                np.testing.assert_allclose(pb.objects[oid].world_matrix, pa.objects[oid].world_matrix, atol=1e-5,
                                           err_msg=f"{oid} at {t}")
        for oid in exact_skins:
            np.testing.assert_allclose(evaluated_vertices(b, pb, oid), evaluated_vertices(a, pa, oid), atol=1e-5,
                                       err_msg=f"{oid} vertices at {t}")
    for oid in a.objects:
        assert b.objects[oid].parent == a.objects[oid].parent, oid
    if skinned:
        assert exact_skins, "no skinned mesh of this example is compared vertex by vertex"


def test_cubicspline_tangents_become_bezier_handles_a_third_of_the_interval_away(tmp_path):
    a = load_project(EXAMPLES / "gltf_demo.animproj")
    path = tmp_path / "demo.glb"
    export_gltf(a, path)
    doc, _ = import_gltf(path, tmp_path / "demo.animproj")
    keys = _channels(path)[("hopper", "translation")]
    imported = doc.curve_for("hopper/location[0]")[1]
    # Key times snap back onto the frame grid they were made on (x's keys and y's, merged in the file).
    np.testing.assert_array_equal(imported.times, np.round(keys.times * 24) / 24)
    d = np.diff(imported.times)
    np.testing.assert_allclose(imported.handle_right[:-1, 0], imported.times[:-1] + d / 3, atol=1e-12)
    np.testing.assert_allclose(imported.handle_right[:-1, 1], keys.values[:-1, 0] + keys.out_tangents[:-1, 0] * d / 3,
                               atol=1e-12)
    np.testing.assert_allclose(imported.handle_left[1:, 1], keys.values[1:, 0] - keys.in_tangents[1:, 0] * d / 3,
                               atol=1e-12)
    assert {k.interp for k in imported.keys()} == {"bezier"}
    # With the handles there, Blender's Bezier evaluation is the file's cubic Hermite, which is the original.
    t = np.linspace(0.0, 4.0, 1601)
    np.testing.assert_allclose(imported.sample(t), a.curves["hop_x"].sample(t), atol=2e-6)
    track = next(iter(t for t in doc.rotation_tracks.values() if t.target == "stage/rotation_quaternion"))
    assert {int(c) for c in track.interp} == {1}   # LINEAR rotation: slerp keys
    assert doc.objects["stage"].rotation_mode == "quaternion"


def _foreign_gltf(path: Path) -> None:
    """A small .gltf as another tool might write it: a node with a matrix, a mesh without normals,
    keys every 1/30 s, one channel of each interpolation, no animeditor extras."""
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float32)
    indices = np.array([0, 1, 2], dtype=np.uint16)
    times = (np.arange(4) / 30.0).astype(np.float32)
    step = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]], dtype=np.float32)
    half = np.sqrt(0.5)
    rot = np.array([[0, 0, 0, 1], [0, half, 0, half], [0, 1, 0, 0], [0, half, 0, -half]], dtype=np.float32)
    cubic = np.zeros((4, 3, 3), dtype=np.float32)          # [in, value, out] per key
    cubic[:, 1, 0] = [1, 2, 1, 2]
    cubic[:, 1, 1:] = 2.0                                  # y and z hold the node's scale
    cubic[:, 0, 0] = cubic[:, 2, 0] = [0, 3, -3, 0]
    blobs = [positions.tobytes(), indices.tobytes() + b"\0\0", times.tobytes(), step.tobytes(), rot.tobytes(),
             cubic.tobytes()]
    offsets = np.cumsum([0] + [len(x) for x in blobs])
    data = b"".join(blobs)
    views = [{"buffer": 0, "byteOffset": int(o), "byteLength": len(x)} for o, x in zip(offsets, blobs)]
    views[1]["byteLength"] = 6
    accessor = lambda view, count, kind, ctype=5126, **more: {"bufferView": view, "count": count, "type": kind,  # noqa: E731
                                                              "componentType": ctype, **more}
    gltf = {
        "asset": {"version": "2.0", "generator": "hand"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "Tri angle", "mesh": 0, "children": [1],
                   "matrix": [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 5, 6, 7, 1]}, {"name": "child"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [accessor(0, 3, "VEC3", min=[0, 0, 0], max=[1, 1, 0]), accessor(1, 3, "SCALAR", 5123),
                      accessor(2, 4, "SCALAR", min=[0.0], max=[float(times[-1])]), accessor(3, 4, "VEC3"),
                      accessor(4, 4, "VEC4"), accessor(5, 12, "VEC3")],
        "bufferViews": views,
        "buffers": [{"byteLength": len(data), "uri": "foreign.bin"}],
        "animations": [{"samplers": [{"input": 2, "output": 3, "interpolation": "STEP"},
                                     {"input": 2, "output": 4, "interpolation": "LINEAR"},
                                     {"input": 2, "output": 5, "interpolation": "CUBICSPLINE"}],
                        "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}},
                                     {"sampler": 1, "target": {"node": 1, "path": "rotation"}},
                                     {"sampler": 2, "target": {"node": 0, "path": "scale"}}]}],
    }
    (path.parent / "foreign.bin").write_bytes(data)
    path.write_text(json.dumps(gltf))


def test_a_foreign_file_imports_as_written(tmp_path):
    source = tmp_path / "foreign.gltf"
    _foreign_gltf(source)
    doc, report = import_gltf(source, tmp_path / "out" / "foreign.animproj")
    assert doc.fps == 30.0 and (doc.frame_start, doc.frame_end) == (0, 3)
    tri, child = doc.objects["Tri angle"], doc.objects["child"]
    assert child.parent == "Tri angle" and tri.kind == "mesh"
    assert tri.value("location") == (5.0, 6.0, 7.0) and tri.value("scale") == (2.0, 2.0, 2.0)
    mesh = load_mesh(doc.resolve_asset(tri.data["mesh"]["asset"]))
    np.testing.assert_allclose(np.abs(mesh.normals), [[0, 0, 1]] * 3, atol=1e-6)   # computed: the file had none
    step = doc.curve_for("child/location[0]")[1]
    assert step.key(0).interp == "constant" and np.allclose(step.times * 30, [0, 1, 2, 3])
    assert np.allclose(step.sample([0.5 / 30, 1.5 / 30, 2.5 / 30]), [0, 1, 2])
    track = next(iter(doc.rotation_tracks.values()))
    # Slerp halfway between 0° and 90° about y is 45° about y.
    np.testing.assert_allclose(track.sample([0.5 / 30])[0], [np.cos(np.pi / 8), 0, np.sin(np.pi / 8), 0], atol=1e-6)
    scale = doc.curve_for("Tri angle/scale[0]")[1]
    # The cubic Hermite between keys 0 and 1: values 1 → 2, tangents 0 and 3 per second over 1/30 s.
    s = 0.5
    h = 1 / 30
    hermite = (2 * s**3 - 3 * s**2 + 1) * 1 + (s**3 - 2 * s**2 + s) * h * 0 + (3 * s**2 - 2 * s**3) * 2 + (s**3 - s**2) * h * 3
    assert scale.sample([0.5 / 30])[0] == pytest.approx(hermite, abs=1e-6)
    assert report.files_written and all(p.exists() for p in report.files_written)


def test_morph_targets_come_back_as_a_morph_mesh(tmp_path):
    from animeditor.render.morph_build import evaluated_morph_mesh

    a = load_project(EXAMPLES / "morph_demo.animproj")
    path = tmp_path / "m.glb"
    export_gltf(a, path)
    import_gltf_project(path, tmp_path / "m.animproj")
    b = load_project(tmp_path / "m.animproj")
    assert b.objects["face"].kind == "morph_mesh"
    assert b.objects["face"].component_names["morph_weight"] == ("smile", "blink", "puff")
    assert b.objects["shifter"].component_names["morph_weight"] == ("cube", "star")
    for t in (0.4, 1.3, 2.9):
        for oid in ("face", "shifter"):
            np.testing.assert_allclose(evaluated_morph_mesh(b, oid, t).positions,
                                       evaluated_morph_mesh(a, oid, t).positions, atol=2e-4, err_msg=f"{oid} {t}")


def test_textures_and_their_transforms_come_back(tmp_path):
    a = load_project(EXAMPLES / "gltf_demo.animproj")
    path = tmp_path / "t.glb"
    export_gltf(a, path)
    import_gltf_project(path, tmp_path / "t.animproj")
    b = load_project(tmp_path / "t.animproj")
    sea = b.objects["sea"]
    assert sea.data["texture"]["wrap"] == "repeat" and b.assets[sea.data["texture"]["asset"]].kind == "image"
    np.testing.assert_allclose(b.curve_for("sea/uv_offset[0]")[1].sample([1.0, 3.0]), [0.5, 1.5], atol=1e-6)
    flame = b.objects["flame"]
    assert flame.data["texture"].get("lit") is False
    assert b.assets[b.objects["sign"].data["texture"]["asset"]].settings == {"filter": "nearest"}


def test_broken_files_are_refused_with_the_reason(tmp_path):
    bad = tmp_path / "bad.glb"
    bad.write_bytes(b"glTF" + struct.pack("<II", 1, 20) + b"\0" * 8)
    with pytest.raises(GltfFormatError, match="expected GLB version 2; found 1"):
        import_gltf(bad)
    text = tmp_path / "bad.gltf"
    text.write_text('{"asset": {"version": "1.0"}}')
    with pytest.raises(GltfFormatError, match="expected glTF version 2.x; found '1.0'"):
        import_gltf(text)
    text.write_text("not json")
    with pytest.raises(GltfFormatError, match="expected a GLB container or glTF JSON"):
        import_gltf(text)


def test_an_import_that_fails_late_leaves_nothing_behind(tmp_path, monkeypatch):
    # The meshes are written before the images: an image that turns out unusable must take them back.
    from animeditor.io.gltf import importer as importer_module

    source = tmp_path / "in" / "demo.glb"
    source.parent.mkdir()
    export_gltf(load_project(EXAMPLES / "gltf_demo.animproj"), source)
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("the user's own file")

    def unusable(*args, **kwargs):
        raise GltfFormatError("/images/0: not an image (made to fail by the test)")

    monkeypatch.setattr(importer_module, "image_file", unusable)
    with pytest.raises(GltfFormatError, match="made to fail"):
        import_gltf_project(source, out / "demo.animproj")
    assert sorted(p.name for p in out.iterdir()) == ["keep.txt"]
    monkeypatch.undo()
    report = import_gltf_project(source, out / "demo.animproj")  # and a good import still writes them all
    assert report.files_written and all(p.is_file() for p in report.files_written)


def _split_animations(path: Path, groups: list[list[int]]) -> None:
    """Rewrite the foreign file's one animation as one animation per group of its channels
    (each with its own copies of the samplers it uses)."""
    gltf = json.loads(path.read_text())
    (source,) = gltf["animations"]
    out = []
    for g, group in enumerate(groups):
        channels = [dict(source["channels"][c]) for c in group]
        samplers = []
        for ch in channels:
            samplers.append(source["samplers"][ch["sampler"]])
            ch["sampler"] = len(samplers) - 1
        out.append({"name": f"part{g}", "samplers": samplers, "channels": channels})
    gltf["animations"] = out
    path.write_text(json.dumps(gltf))


def test_animations_on_different_nodes_become_actions_that_all_play(tmp_path):
    # As COLLADA2GLTF writes RiggedFigure (one clip split into one animation per node) and Blender
    # writes one animation per action: each object plays the first animation that animates it.
    one = tmp_path / "one" / "foreign.gltf"
    one.parent.mkdir()
    _foreign_gltf(one)
    split = tmp_path / "split" / "foreign.gltf"
    split.parent.mkdir()
    _foreign_gltf(split)
    _split_animations(split, [[0, 1], [2]])   # node 1's translation and rotation; node 0's scale
    want, _ = import_gltf(one, tmp_path / "one" / "out" / "f.animproj")
    doc, report = import_gltf(split, tmp_path / "split" / "out" / "f.animproj")
    assert any("2 animations" in n and "'part0' (playing on child)" in n and "'part1' (playing on Tri angle)" in n
               for n in report.notes), report.notes
    assert not any("animations" in w for w in report.warnings), report.warnings
    assert [a.name for a in doc.actions.values()] == ["part0", "part1"]
    assert doc.objects["child"].data["animation"] == {"action": "part0"}
    assert doc.objects["Tri angle"].data["animation"] == {"action": "part1"}
    assert all(not a.stored_curves and not a.stored_tracks for a in doc.actions.values())
    assert doc.fps == want.fps and (doc.frame_start, doc.frame_end) == (want.frame_start, want.frame_end)
    assert {c.target for c in want.curves.values()} <= {c.target for c in doc.curves.values()}
    assert [t.target for t in doc.rotation_tracks.values()] == ["child/rotation_quaternion"]
    for t in np.linspace(0.0, 0.1, 31):
        a, b = evaluate(want, float(t)), evaluate(doc, float(t))
        for oid in want.objects:
            np.testing.assert_allclose(b.objects[oid].world_matrix, a.objects[oid].world_matrix, atol=1e-12)


def test_animations_on_the_same_channels_become_actions_the_first_playing(tmp_path):
    path = tmp_path / "foreign.gltf"
    _foreign_gltf(path)
    # part0: node 1's translation and node 0's scale; part1: node 1's translation again and its rotation.
    _split_animations(path, [[0, 2], [0, 1]])
    doc, report = import_gltf(path, tmp_path / "out" / "f.animproj")
    assert not report.warnings, report.warnings
    assert doc.objects["child"].data["animation"] == {"action": "part0"}
    assert doc.objects["Tri angle"].data["animation"] == {"action": "part0"}
    assert doc.curve_for("child/location[0]") is not None and doc.curve_for("Tri angle/scale[0]") is not None
    assert not doc.rotation_tracks   # part1 plays nowhere: its channels are stored in it
    part1 = doc.actions["part1"]
    assert {t.target for t in part1.stored_tracks.values()} == {"child/rotation_quaternion"}
    assert "child/location[0]" in {c.target for c in part1.stored_curves.values()}


def test_a_last_key_just_past_its_frame_in_float32_ends_the_range_on_that_frame(tmp_path):
    # Fox's last key, 82/24 s, is stored as 82.0000019/24: its range ends at frame 82, not 83.
    path = tmp_path / "foreign.gltf"
    _foreign_gltf(path)
    frame = next(k for k in range(3000, 4000) if float(np.float32(k / 30)) * 30 > k + 1e-5)
    times = np.array([0, 1 / 30, 2 / 30, frame / 30], dtype=np.float32)
    raw = bytearray((tmp_path / "foreign.bin").read_bytes())
    raw[44:60] = times.tobytes()                  # the times follow the positions (36 B) and indices (8 B)
    (tmp_path / "foreign.bin").write_bytes(bytes(raw))
    gltf = json.loads(path.read_text())
    gltf["accessors"][2]["max"] = [float(times[-1])]
    path.write_text(json.dumps(gltf))
    doc, _ = import_gltf(path, tmp_path / "out" / "f.animproj")
    assert doc.fps == 30.0 and (doc.frame_start, doc.frame_end) == (0, frame)
