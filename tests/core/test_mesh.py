"""Mesh: validation, immutability, flat/smooth normals (closed forms) and transforms (scipy oracle)."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.mesh.mesh import Mesh, concatenate

TWO_TRIANGLES = dict(
    positions=[(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 2), (0, 2, 0)],
    faces=[(0, 1, 2), (0, 4, 3)],
)


def _mesh(**overrides):
    args = dict(positions=TWO_TRIANGLES["positions"], normals=np.tile([0.0, 0.0, 1.0], (5, 1)), uvs=None,
                faces=TWO_TRIANGLES["faces"], name="x")
    args.update(overrides)
    return Mesh(**args)


def test_face_index_out_of_range_names_mesh_index_and_vertex_count():
    with pytest.raises(ValueError, match=r"mesh 'x': face index 7 out of range for 5 vertices"):
        _mesh(faces=[(0, 1, 7)])
    with pytest.raises(ValueError, match=r"face index -1 out of range"):
        _mesh(faces=[(0, 1, -1)])


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (dict(positions=np.zeros((5, 2))), r"positions must have shape \(n, 3\); got \(5, 2\)"),
        (dict(normals=np.zeros((4, 3))), r"4 normals given for 5 vertices"),
        (dict(uvs=np.zeros((3, 2))), r"3 uvs given for 5 vertices"),
        (dict(faces=[(0, 1)]), r"faces must have shape \(n, 3\)"),
        (dict(faces=[(0.0, 1.0, 2.0)]), r"faces must be integer indices"),
        (dict(positions=np.full((5, 3), np.nan)), r"positions contain NaN"),
    ],
)
def test_invalid_arrays_are_rejected_with_what_was_expected(overrides, message):
    with pytest.raises(ValueError, match=message):
        _mesh(**overrides)


def test_arrays_are_read_only_and_independent_of_the_callers_arrays():
    positions = np.array(TWO_TRIANGLES["positions"], dtype=float)
    mesh = _mesh(positions=positions)
    positions[0] = 99.0
    assert mesh.positions[0].tolist() == [0, 0, 0]
    for array in (mesh.positions, mesh.normals, mesh.faces):
        assert not array.flags.writeable
        with pytest.raises(ValueError):
            array[0, 0] = 1
    assert mesh.faces.dtype == np.int32 and mesh.positions.dtype == np.float64


def test_uids_are_unique_and_meshes_compare_by_identity():
    a, b = _mesh(), _mesh()
    assert a.uid != b.uid
    assert a != b and a == a
    assert len({a, b}) == 2


def test_bounds():
    bmin, bmax = _mesh().bounds()
    assert bmin.tolist() == [0, 0, 0] and bmax.tolist() == [1, 2, 2]


def test_smooth_normals_are_area_weighted():
    # Vertex 0 is shared by a triangle of area 1/2 facing +Z and one of area 2 facing +X.
    mesh = _mesh().with_smooth_normals()
    expected = 0.5 * np.array([0, 0, 1.0]) + 2.0 * np.array([1.0, 0, 0])
    np.testing.assert_allclose(mesh.normals[0], expected / np.linalg.norm(expected))
    np.testing.assert_allclose(mesh.normals[1], [0, 0, 1])
    np.testing.assert_allclose(mesh.normals[3], [1, 0, 0])


def test_flat_normals_split_vertices_per_face():
    mesh = _mesh(uvs=np.arange(10.0).reshape(5, 2)).with_flat_normals()
    assert mesh.vertex_count == 6 and mesh.faces.tolist() == [[0, 1, 2], [3, 4, 5]]
    np.testing.assert_allclose(mesh.normals[:3], np.tile([0, 0, 1.0], (3, 1)))
    np.testing.assert_allclose(mesh.normals[3:], np.tile([1.0, 0, 0], (3, 1)))
    np.testing.assert_allclose(mesh.positions[4], [0, 2, 0])
    np.testing.assert_allclose(mesh.uvs[4], [8, 9])


def test_from_triangles_computes_normals():
    mesh = Mesh.from_triangles([(0, 0, 0), (1, 0, 0), (0, 0, -1)], [(0, 1, 2)])
    np.testing.assert_allclose(mesh.normals, np.tile([0, 1.0, 0], (3, 1)))


def test_transformed_matches_scipy_rotation_and_flips_winding_when_mirrored():
    mesh = _mesh().with_smooth_normals()
    rotation = Rotation.from_euler("XYZ", [0.3, -1.1, 2.0])
    matrix = np.eye(4)
    matrix[:3, :3] = rotation.as_matrix()
    matrix[:3, 3] = (1, 2, 3)
    moved = mesh.transformed(matrix)
    np.testing.assert_allclose(moved.positions, rotation.apply(np.array(mesh.positions)) + (1, 2, 3), atol=1e-12)
    np.testing.assert_allclose(moved.normals, rotation.apply(np.array(mesh.normals)), atol=1e-12)

    mirrored = mesh.transformed(np.diag([-1.0, 1.0, 1.0, 1.0]))
    face_normals = mirrored.face_normals()
    # After mirroring, each face's winding must still agree with its vertices' normals.
    for face, normal in zip(mirrored.faces, face_normals):
        assert np.all(mirrored.normals[face] @ normal > 0)


def test_transformed_normals_use_the_inverse_transpose_under_non_uniform_scale():
    mesh = Mesh.from_triangles([(0, 0, 0), (1, 0, 0), (0, 1, 1)], [(0, 1, 2)])
    scaled = mesh.transformed(np.diag([1.0, 1.0, 3.0, 1.0]))
    np.testing.assert_allclose(scaled.normals[0], scaled.face_normals()[0], atol=1e-12)


def test_concatenate_offsets_faces_and_drops_uvs_unless_all_have_them():
    a = _mesh(uvs=np.zeros((5, 2)))
    b = _mesh()
    both = concatenate([a, b])
    assert both.vertex_count == 10 and both.faces[2:].min() == 5 and both.uvs is None
    assert concatenate([a, a]).uvs.shape == (10, 2)
