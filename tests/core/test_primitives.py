"""Primitives against closed forms: volumes (divergence theorem), areas, analytic normals, closed surfaces."""

import math

import numpy as np
import pytest

from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.primitives import (
    PRIMITIVES, airplane, arrow, cube, icosphere, make_primitive, plane, uv_sphere,
)


def signed_volume(mesh: Mesh) -> float:
    """Divergence theorem: sum of signed tetrahedra (origin, a, b, c); positive for outward winding."""
    tri = mesh.positions[mesh.faces]
    return float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6.0)


def area(mesh: Mesh) -> float:
    tri = mesh.positions[mesh.faces]
    return float(np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1).sum() / 2.0)


def directed_edges_after_welding(mesh: Mesh) -> np.ndarray:
    """Directed edges (m*3, 2) with vertices merged by position (split UV/normal seams joined)."""
    _, weld = np.unique(np.round(mesh.positions, 9), axis=0, return_inverse=True)
    faces = weld.reshape(-1)[mesh.faces]
    return np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])


def assert_closed_and_consistently_wound(mesh: Mesh) -> None:
    edges = directed_edges_after_welding(mesh)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    assert counts.max() == 1, "a directed edge appears twice: neighbouring faces disagree on winding"
    reverse = {tuple(e) for e in unique[:, ::-1].tolist()}
    assert reverse == {tuple(e) for e in unique.tolist()}, "an edge has no opposite: the surface has a hole"


def assert_windings_agree_with_normals(mesh: Mesh) -> None:
    face_normals = mesh.face_normals()
    dots = np.einsum("fij,fj->fi", mesh.normals[mesh.faces], face_normals)
    assert np.all(dots > 0), f"{np.sum(dots <= 0)} face corners have normals against the winding"


@pytest.mark.parametrize("name", sorted(PRIMITIVES))
def test_every_primitive_has_unit_normals_and_valid_faces(name):
    mesh = make_primitive(name)
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-12)
    assert mesh.face_count > 0 and mesh.faces.max() < mesh.vertex_count
    assert_windings_agree_with_normals(mesh)
    assert area(mesh) > 0


@pytest.mark.parametrize("size", [1.0, 2.5])
def test_cube_volume_area_and_extent(size):
    mesh = cube(size)
    assert mesh.vertex_count == 24 and mesh.face_count == 12
    assert signed_volume(mesh) == pytest.approx(size**3)
    assert area(mesh) == pytest.approx(6 * size**2)
    bmin, bmax = mesh.bounds()
    np.testing.assert_allclose(bmin, [-size / 2] * 3)
    np.testing.assert_allclose(bmax, [size / 2] * 3)
    assert_closed_and_consistently_wound(mesh)
    assert len(np.unique(mesh.normals, axis=0)) == 6


def test_uv_sphere_is_closed_with_analytic_normals_and_volume():
    r = 1.7
    mesh = uv_sphere(r, segments=64, rings=32)
    np.testing.assert_allclose(np.linalg.norm(mesh.positions, axis=1), r)
    np.testing.assert_allclose(mesh.normals, mesh.positions / r, atol=1e-12)
    assert_closed_and_consistently_wound(mesh)
    # An inscribed polyhedron: slightly smaller than the sphere, within 1%.
    volume = signed_volume(mesh)
    assert 0.99 * 4 / 3 * math.pi * r**3 < volume < 4 / 3 * math.pi * r**3
    assert mesh.vertex_count == 33 * 65 and mesh.face_count == 2 * 64 * 31


def test_uv_sphere_uvs_put_v1_at_north_pole_and_are_not_mirrored():
    mesh = uv_sphere(1.0, 16, 8)
    north = mesh.positions[:, 1] > 1 - 1e-12
    assert np.all(mesh.uvs[north, 1] == 1.0) and np.all(mesh.uvs[mesh.positions[:, 1] < -1 + 1e-12, 1] == 0)
    assert mesh.uvs.min() == 0.0 and mesh.uvs.max() == 1.0
    assert_uv_orientation_matches_winding(mesh)


def assert_uv_orientation_matches_winding(mesh: Mesh) -> None:
    """A texture seen from the front is not mirrored: CCW faces are CCW in UV space too."""
    uv = mesh.uvs[mesh.faces]
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    signed = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    assert np.all(signed > 0)


@pytest.mark.parametrize("subdivisions", [0, 1, 3])
def test_icosphere_counts_radius_and_volume(subdivisions):
    r = 0.8
    mesh = icosphere(r, subdivisions)
    assert mesh.vertex_count == 10 * 4**subdivisions + 2
    assert mesh.face_count == 20 * 4**subdivisions
    np.testing.assert_allclose(np.linalg.norm(mesh.positions, axis=1), r)
    np.testing.assert_allclose(mesh.normals, mesh.positions / r, atol=1e-12)
    assert_closed_and_consistently_wound(mesh)
    assert mesh.uvs is None


def test_icosahedron_volume_closed_form():
    # Regular icosahedron with circumradius R: edge a = R / sin(2 pi / 5), V = 5 (3 + sqrt 5) a^3 / 12.
    R = 1.0
    a = R / math.sin(2 * math.pi / 5)
    assert signed_volume(icosphere(R, 0)) == pytest.approx(5 * (3 + math.sqrt(5)) * a**3 / 12)
    assert signed_volume(icosphere(R, 4)) == pytest.approx(4 / 3 * math.pi, rel=5e-3)


def test_plane_lies_in_xz_faces_up_and_maps_uvs():
    mesh = plane(3.0, subdivisions=2)
    assert mesh.vertex_count == 16 and mesh.face_count == 18
    assert np.all(mesh.positions[:, 1] == 0)
    np.testing.assert_allclose(mesh.normals, np.tile([0, 1.0, 0], (16, 1)))
    np.testing.assert_allclose(mesh.face_normals(), np.tile([0, 1.0, 0], (18, 1)))
    assert area(mesh) == pytest.approx(9.0)
    # u grows toward +X, v toward -Z: an image reads upright from above with -Z at the top.
    np.testing.assert_allclose(mesh.uvs[:, 0], mesh.positions[:, 0] / 3 + 0.5)
    np.testing.assert_allclose(mesh.uvs[:, 1], 0.5 - mesh.positions[:, 2] / 3)
    assert_uv_orientation_matches_winding(mesh)


def test_cube_uvs_are_not_mirrored():
    assert_uv_orientation_matches_winding(cube())


def test_arrow_points_along_minus_z_with_exact_polyhedral_volume():
    L = 2.0
    mesh = arrow(L)
    tip = mesh.positions[np.argmin(mesh.positions[:, 2])]
    np.testing.assert_allclose(tip, [0, 0, -L], atol=1e-12)
    assert mesh.positions[:, 2].max() == pytest.approx(0.0)
    assert_closed_and_consistently_wound(mesh)

    def polygon_area(r):  # regular 24-gon inscribed in a circle of radius r
        return 12 * r**2 * math.sin(2 * math.pi / 24)

    shaft = polygon_area(0.04 * L) * 0.75 * L
    head = polygon_area(0.1 * L) * 0.25 * L / 3
    assert signed_volume(mesh) == pytest.approx(shaft + head, rel=1e-9)


def test_airplane_nose_points_minus_z_wings_along_x_fin_up():
    span = 3.0
    mesh = airplane(span)
    p = mesh.positions
    nose = p[np.argmin(p[:, 2])]
    assert abs(nose[0]) < 1e-9 and abs(nose[1]) < 0.05 * span, "the nose is on the centre line"
    bmin, bmax = mesh.bounds()
    assert bmax[0] == pytest.approx(span / 2) and bmin[0] == pytest.approx(-span / 2)
    length = bmax[2] - bmin[2]
    assert 0.6 * span < length < span, "shorter than the wingspan, like most airplanes"
    top = p[np.argmax(p[:, 1])]
    assert top[2] > 0.25 * span and abs(top[0]) < 0.02 * span, "the fin stands at the tail, on the centre line"
    assert bmax[1] > 2 * -bmin[1], "the fin rises well above the belly"
    wing_tip = p[np.argmax(p[:, 0])]
    assert abs(wing_tip[2]) < 0.15 * span, "the wings sit mid-body"
    # Four closed, outward-wound pieces: positive volume, and a low-poly (flat-shaded) look.
    assert signed_volume(mesh) > 0
    assert mesh.vertex_count == 3 * mesh.face_count
    np.testing.assert_allclose(np.repeat(mesh.face_normals(), 3, axis=0), mesh.normals, atol=1e-12)


def test_airplane_is_left_right_symmetric():
    p = airplane(2.0).positions
    mirrored = p * [-1, 1, 1]
    key = lambda a: set(map(tuple, np.round(a, 9).tolist()))  # noqa: E731
    assert key(p) == key(mirrored)


def test_make_primitive_dispatches_by_name_with_params():
    mesh = make_primitive("uv_sphere", radius=2.0, segments=8, rings=4)
    assert mesh.vertex_count == 5 * 9
    np.testing.assert_allclose(np.linalg.norm(mesh.positions, axis=1), 2.0)
    assert make_primitive("cube", size=3.0).bounds()[1].tolist() == [1.5, 1.5, 1.5]


def test_make_primitive_unknown_name_lists_the_names():
    with pytest.raises(ValueError, match="unknown primitive 'torus'; expected one of cube, uv_sphere, icosphere"):
        make_primitive("torus")


def test_make_primitive_wrong_parameter_names_the_parameters():
    with pytest.raises(ValueError, match=r"primitive 'cube' takes parameters \(size\); got \(radius\)"):
        make_primitive("cube", radius=1.0)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: cube(0), "cube size must be a positive finite number; got 0"),
        (lambda: uv_sphere(1, segments=2), r"uv_sphere segments must be an integer in \[3, 4096\]; got 2"),
        (lambda: icosphere(1, subdivisions=9), r"icosphere subdivisions must be an integer in \[0, 7\]"),
        (lambda: plane(1, subdivisions=1.5), "plane subdivisions must be an integer"),
        (lambda: arrow(-1), "arrow length must be a positive"),
        (lambda: airplane(float("inf")), "airplane span must be a positive finite"),
    ],
)
def test_bad_parameters_are_rejected(call, message):
    with pytest.raises(ValueError, match=message):
        call()
