"""Mesh files: round trips through files trimesh writes, scene transforms, and every kind of bad file."""

import subprocess
import sys

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from animeditor.io.media.meshes import AssetError, load_mesh, load_meshes

FORMATS = ["obj", "ply", "stl", "off", "glb", "gltf"]
KEEPS_UVS = {"obj", "ply", "glb", "gltf"}   # STL and OFF have no texture coordinates


def _box_with_uvs() -> trimesh.Trimesh:
    box = trimesh.creation.box(extents=(1.0, 2.0, 3.0))
    box = trimesh.Trimesh(box.vertices[box.faces].reshape(-1, 3), np.arange(36).reshape(12, 3), process=False)
    uv = np.tile([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], (12, 1)) * 0.5 + np.repeat(np.arange(12), 3)[:, None] / 24
    box.visual = trimesh.visual.TextureVisuals(uv=uv)
    return box


def _export(geometry, path) -> None:
    """Write ``geometry`` to ``path`` through bytes: trimesh's own path writer leaks the .gltf file handle."""
    data = geometry.export(file_type=path.suffix[1:])
    if isinstance(data, dict):  # .gltf: the JSON plus the buffers it names
        for name, blob in data.items():
            (path if name.endswith(".gltf") else path.parent / name).write_bytes(blob)
    else:
        path.write_bytes(data if isinstance(data, bytes) else data.encode())


def _point_set(points: np.ndarray) -> set:
    return set(map(tuple, np.round(points, 6).tolist()))


@pytest.mark.parametrize("ext", FORMATS)
def test_round_trip_keeps_positions_faces_normals_and_uvs(tmp_path, ext):
    source = _box_with_uvs()
    path = tmp_path / f"box.{ext}"
    _export(source, path)
    mesh = load_mesh(path)
    assert mesh.name == "box"
    assert mesh.face_count == 12
    # Triangles as sets of corner points: the same surface whatever the vertex order.
    loaded = {frozenset(map(tuple, np.round(t, 6).tolist())) for t in mesh.positions[mesh.faces]}
    expected = {frozenset(map(tuple, np.round(t, 6).tolist())) for t in source.vertices[source.faces]}
    assert loaded == expected
    bmin, bmax = mesh.bounds()
    np.testing.assert_allclose(bmax - bmin, [1, 2, 3], atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-6)
    # Outward normals: each face's corners' normals agree with its winding.
    assert np.all(np.einsum("fij,fj->fi", mesh.normals[mesh.faces], mesh.face_normals()) > 0)
    if ext in KEEPS_UVS:
        assert mesh.uvs is not None
        # Every (corner point, uv) pair of the source survives, wherever the loader put the vertex.
        corner_uvs = {tuple(np.round(np.r_[mesh.positions[i], mesh.uvs[i]], 6)) for i in mesh.faces.reshape(-1)}
        source_uvs = {tuple(np.round(np.r_[p, u], 6)) for p, u in zip(source.vertices, source.visual.uv)}
        assert corner_uvs == source_uvs
    else:
        assert mesh.uvs is None


def test_obj_normals_come_from_the_file(tmp_path):
    path = tmp_path / "tilted.obj"
    path.write_text(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
        "vn 0.6 0 0.8\nvn 0 0.6 0.8\nvn 0 0 1\n"
        "f 1//1 2//2 3//3\n"
    )
    mesh = load_mesh(path)
    normals = {tuple(np.round(n, 6)) for n in mesh.normals}
    assert normals == {(0.6, 0.0, 0.8), (0.0, 0.6, 0.8), (0.0, 0.0, 1.0)}


def test_polygons_are_triangulated(tmp_path):
    path = tmp_path / "quad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
    mesh = load_mesh(path)
    assert mesh.face_count == 2
    tri = mesh.positions[mesh.faces]
    assert np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1).sum() / 2 == pytest.approx(1)


@pytest.mark.parametrize("ext", ["glb", "gltf"])
def test_scene_nodes_are_placed_by_their_transforms(tmp_path, ext):
    rotation = Rotation.from_euler("xyz", [0.4, 0.0, 1.2])
    placed = np.eye(4)
    placed[:3, :3] = rotation.as_matrix()
    placed[:3, 3] = (5, 0, 0)
    moved = np.eye(4)
    moved[:3, 3] = (-5, 1, 0)
    scene = trimesh.Scene()
    box = trimesh.creation.box(extents=(1, 1, 1))
    scene.add_geometry(box, node_name="rotated", geom_name="box_a", transform=placed)
    scene.add_geometry(box.copy(), node_name="moved", geom_name="box_b", transform=moved)
    path = tmp_path / f"scene.{ext}"
    _export(scene, path)

    parts = {m.name: m for m in load_meshes(path)}
    assert set(parts) == {"rotated", "moved"}
    expected = rotation.apply(np.array(box.vertices)) + (5, 0, 0)
    assert _point_set(parts["rotated"].positions) == _point_set(expected)
    np.testing.assert_allclose(parts["moved"].bounds()[0], [-5.5, 0.5, -0.5], atol=1e-6)
    # Normals turn with the node: each loaded normal is the rotated normal of the same source corner.
    source_normal = {tuple(np.round(rotation.apply(np.array(p)) + (5, 0, 0), 6)): rotation.apply(np.array(n))
                     for p, n in zip(box.vertices, box.vertex_normals)}
    rotated = parts["rotated"]
    for p, n in zip(rotated.positions, rotated.normals):
        np.testing.assert_allclose(n, source_normal[tuple(np.round(p, 6))], atol=1e-6)

    merged = load_mesh(path)
    assert merged.face_count == 24 and merged.name == "scene"
    assert _point_set(merged.positions) == _point_set(parts["rotated"].positions) | _point_set(parts["moved"].positions)


def test_missing_file(tmp_path):
    with pytest.raises(AssetError, match=r"mesh file '.*nothere\.obj' does not exist"):
        load_mesh(tmp_path / "nothere.obj")


@pytest.mark.parametrize("name", ["model.fbx", "model", "model.txt"])
def test_unsupported_extension_lists_the_supported_ones(tmp_path, name):
    path = tmp_path / name
    path.write_text("v 0 0 0\n")
    with pytest.raises(AssetError, match=r"unsupported format .*; expected one of \.obj, \.ply, \.stl, \.off, \.gltf, \.glb"):
        load_mesh(path)


@pytest.mark.parametrize("ext", FORMATS)
def test_empty_file(tmp_path, ext):
    path = tmp_path / f"empty.{ext}"
    path.write_bytes(b"")
    with pytest.raises(AssetError, match=r"is empty \(0 bytes\)"):
        load_mesh(path)


@pytest.mark.parametrize("ext", FORMATS)
def test_garbage_bytes(tmp_path, ext):
    path = tmp_path / f"garbage.{ext}"
    path.write_bytes(np.random.default_rng(7).integers(0, 256, 400, dtype=np.uint8).tobytes())
    with pytest.raises(AssetError, match=r"mesh file '.*garbage\.\w+' (could not be read as|contains no triangles)"):
        load_mesh(path)


def test_points_only_file_has_no_triangles(tmp_path):
    path = tmp_path / "cloud.ply"
    _export(trimesh.PointCloud(np.random.default_rng(1).random((20, 3))), path)
    with pytest.raises(AssetError, match="contains no triangles; found only PointCloud geometry"):
        load_mesh(path)


def test_lines_only_obj_has_no_triangles(tmp_path):
    path = tmp_path / "wire.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n")
    with pytest.raises(AssetError, match="contains no triangles"):
        load_mesh(path)


def test_asset_error_is_a_value_error():
    assert issubclass(AssetError, ValueError)


def test_importing_the_module_does_not_import_trimesh():
    code = "import sys, animeditor.io.media.meshes; print('trimesh' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
