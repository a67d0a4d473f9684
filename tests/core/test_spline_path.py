"""Spline paths against independent oracles: the Barry–Goldman pyramid, de Casteljau, closed-form
curvature, and arc length measured on a dense polyline (with a KD-tree to locate points on it)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from animeditor.core.scene_object import SceneObject
from animeditor.core.paths.spline_path import PATH_KINDS, SplinePath, path_from_object

RNG = np.random.default_rng(7)


def wavy_loop(n=9):
    """n points on a wavy, non-self-intersecting loop."""
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.stack([3.0 * np.cos(a), 0.4 * np.sin(3 * a), 2.0 * np.sin(a) + 0.3 * np.cos(2 * a)], axis=1)


def barry_goldman(p0, p1, p2, p3, s, alpha):
    """The Barry–Goldman pyramid on [t1, t2] with knot intervals |ΔP|^alpha (alpha 0: uniform)."""
    t0 = 0.0
    t1 = t0 + np.linalg.norm(p1 - p0) ** alpha
    t2 = t1 + np.linalg.norm(p2 - p1) ** alpha
    t3 = t2 + np.linalg.norm(p3 - p2) ** alpha
    t = t1 + s * (t2 - t1)

    def lerp(a, b, ta, tb):
        return (tb - t) / (tb - ta) * a + (t - ta) / (tb - ta) * b

    a1, a2, a3 = lerp(p0, p1, t0, t1), lerp(p1, p2, t1, t2), lerp(p2, p3, t2, t3)
    b1, b2 = lerp(a1, a2, t0, t2), lerp(a2, a3, t1, t3)
    return lerp(b1, b2, t1, t2)


def de_casteljau(control, s):
    pts = [np.asarray(c, dtype=float) for c in control]
    while len(pts) > 1:
        pts = [(1 - s) * a + s * b for a, b in zip(pts, pts[1:])]
    return pts[0]


def dense(path, n=400_000):
    """Dense samples (n + 1, 3) and cumulative polyline length (n + 1,), u on a grid hitting every joint."""
    m = path.segment_count
    n = (n // m) * m
    pts = path.point(np.linspace(0.0, 1.0, n + 1))
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    return pts, cum


@pytest.mark.parametrize("kind,alpha", [("catmull_rom", 0.0), ("centripetal", 0.5)])
@pytest.mark.parametrize("closed", [False, True])
def test_catmull_rom_matches_barry_goldman_and_passes_through_points(kind, alpha, closed):
    pts = RNG.normal(size=(7, 3)) * [3.0, 1.0, 2.0]
    path = SplinePath(pts, kind, closed)
    n = len(pts)
    m = n if closed else n - 1
    assert path.segment_count == m
    # through every control point
    np.testing.assert_allclose(path.point(np.arange(n) / m), pts if closed else pts, atol=1e-12)
    ext = np.concatenate([pts[-1:], pts, pts[:2]]) if closed else \
        np.concatenate([2 * pts[:1] - pts[1:2], pts, 2 * pts[-1:] - pts[-2:-1]])
    for i in range(m):
        for s in (0.0, 0.13, 0.5, 0.77, 0.999):
            expected = barry_goldman(*ext[i:i + 4], s, alpha)
            np.testing.assert_allclose(path.point((i + s) / m), expected, atol=1e-12)


def test_bezier_matches_de_casteljau_and_interpolates_its_end_points():
    pts = RNG.normal(size=(10, 3))  # 3 segments
    path = SplinePath(pts, "bezier")
    assert path.segment_count == 3
    np.testing.assert_allclose(path.point([0.0, 1 / 3, 2 / 3, 1.0]), pts[[0, 3, 6, 9]], atol=1e-12)
    for i in range(3):
        for s in (0.1, 0.5, 0.9):
            np.testing.assert_allclose(path.point((i + s) / 3), de_casteljau(pts[3 * i:3 * i + 4], s), atol=1e-12)
    # the end tangents point at the first and last handles: dP/du = 3 m (H − P)
    np.testing.assert_allclose(path.derivative(0.0), 9.0 * (pts[1] - pts[0]), atol=1e-12)
    np.testing.assert_allclose(path.derivative(1.0), 9.0 * (pts[9] - pts[8]), atol=1e-12)
    closed = SplinePath(pts[:9], "bezier", closed=True)
    np.testing.assert_allclose(closed.point(1.0 - 1e-13), pts[0], atol=1e-9)
    np.testing.assert_allclose(closed.point(5 / 6), de_casteljau([pts[6], pts[7], pts[8], pts[0]], 0.5), atol=1e-12)


@pytest.mark.parametrize("kind", PATH_KINDS)
def test_closed_paths_are_continuous_at_the_seam(kind):
    pts = wavy_loop(9 if kind == "bezier" else 8)
    path = SplinePath(pts, kind, closed=True)
    np.testing.assert_allclose(path.point(1.0), path.point(0.0), atol=1e-12)
    np.testing.assert_allclose(path.point(1.0 - 1e-12), path.point(0.0), atol=1e-9)
    np.testing.assert_allclose(path.point(-0.25), path.point(0.75), atol=1e-12)
    if kind in ("catmull_rom", "centripetal"):  # G1 too (centripetal is C1 only in its own knots)
        np.testing.assert_allclose(path.tangent(1.0 - 1e-12), path.tangent(0.0), atol=1e-9)
    if kind == "catmull_rom":
        np.testing.assert_allclose(path.derivative(1.0 - 1e-12), path.derivative(0.0), rtol=1e-6, atol=1e-6)


def test_uniform_catmull_rom_is_c1_at_joints_and_open_ends_clamp():
    path = SplinePath(RNG.normal(size=(6, 3)), "catmull_rom")
    for j in range(1, 5):
        np.testing.assert_allclose(path.derivative(j / 5 - 1e-12), path.derivative(j / 5), rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(path.point(-3.0), path.points[0])
    np.testing.assert_allclose(path.point(7.0), path.points[-1])


@pytest.mark.parametrize("kind", PATH_KINDS)
def test_derivatives_match_finite_differences_and_tangents_are_unit(kind):
    path = SplinePath(wavy_loop(10), kind)
    m = path.segment_count
    u = (np.arange(m) + RNG.uniform(0.05, 0.95, m)) / m  # away from joints (polyline kinks)
    h = 1e-6
    fd = (path.point(u + h) - path.point(u - h)) / (2 * h)
    np.testing.assert_allclose(path.derivative(u), fd, rtol=1e-6, atol=1e-5)
    fd2 = (path.derivative(u + h) - path.derivative(u - h)) / (2 * h)
    np.testing.assert_allclose(path.second_derivative(u), fd2, rtol=1e-5, atol=1e-3)
    t = path.tangent(u)
    np.testing.assert_allclose(np.linalg.norm(t, axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(np.cross(t, path.derivative(u)), 0.0, atol=1e-9)


def test_curvature_of_a_parabola():
    # y = x² on [-1, 1] as a cubic Bezier (a degree-elevated quadratic): κ = 2 / (1 + 4x²)^1.5
    path = SplinePath([[-1, 1, 0], [-1 / 3, -1 / 3, 0], [1 / 3, -1 / 3, 0], [1, 1, 0]], "bezier")
    u = np.linspace(0.0, 1.0, 11)
    x = -1.0 + 2.0 * u
    np.testing.assert_allclose(path.point(u)[:, 1], x * x, atol=1e-14)
    np.testing.assert_allclose(path.curvature(u), 2.0 / (1.0 + 4.0 * x * x) ** 1.5, rtol=1e-12)


@pytest.mark.parametrize("kind", PATH_KINDS)
@pytest.mark.parametrize("closed", [False, True])
def test_arc_length_matches_a_dense_polyline(kind, closed):
    pts = wavy_loop(9 if (kind == "bezier" and closed) else 10)
    path = SplinePath(pts, kind, closed)
    samples, cum = dense(path)
    assert abs(path.length() - cum[-1]) <= 1e-7 * cum[-1]
    if kind == "polyline":
        ring = np.concatenate([pts, pts[:1]]) if closed else pts
        assert path.length() == pytest.approx(np.sum(np.linalg.norm(np.diff(ring, axis=0), axis=1)), rel=1e-13)


@pytest.mark.parametrize("kind", PATH_KINDS)
def test_constant_speed_progress_gives_equal_arc_steps(kind):
    path = SplinePath(wavy_loop(9 if kind == "bezier" else 8), kind, closed=True)
    samples, cum = dense(path)
    total = cum[-1]
    tree = cKDTree(samples[:-1])  # the seam point once
    steps = 97
    progress = np.arange(steps) / steps
    _, nearest = tree.query(path.point_at_progress(progress))
    along = cum[nearest]
    arc_steps = np.diff(np.concatenate([along, [total]]))
    np.testing.assert_allclose(arc_steps, total / steps, atol=1e-4 * total)
    # and without constant speed, progress is the plain parameter (unequal steps on this path)
    np.testing.assert_allclose(path.point_at_progress(progress, constant_speed=False), path.point(progress))
    _, nearest = tree.query(path.point_at_progress(progress, constant_speed=False))
    assert np.ptp(np.diff(cum[nearest])) > 1e-2 * total / steps


def test_progress_clamps_on_open_paths_and_wraps_on_closed_ones():
    open_path = SplinePath(wavy_loop(6), "centripetal")
    np.testing.assert_allclose(open_path.point_at_progress([-0.5, 1.5]), open_path.points[[0, -1]], atol=1e-12)
    closed = SplinePath(wavy_loop(6), "centripetal", closed=True)
    np.testing.assert_allclose(closed.point_at_progress(1.25), closed.point_at_progress(0.25), atol=1e-12)
    np.testing.assert_allclose(closed.point_at_progress(-0.25), closed.point_at_progress(0.75), atol=1e-12)


def test_distance_and_parameter_are_inverse_and_vectorised():
    path = SplinePath(wavy_loop(7), "catmull_rom")
    s = RNG.uniform(0.0, path.length(), size=(4, 5))
    u = path.u_at_distance(s)
    assert u.shape == (4, 5)
    np.testing.assert_allclose(path.distance_at_u(u), s, atol=1e-10)
    assert path.point(u).shape == (4, 5, 3) and path.tangent(u).shape == (4, 5, 3)


@settings(max_examples=25)
@given(st.lists(st.tuples(*[st.floats(-10, 10, allow_nan=False)] * 3), min_size=2, max_size=8),
       st.sampled_from(["polyline", "catmull_rom", "centripetal"]), st.booleans())
def test_random_paths_are_finite_and_measure_like_dense_polylines(points, kind, closed):
    pts = np.array(points)
    if np.all(pts == pts[0]):
        with pytest.raises(ValueError, match="coincide"):
            SplinePath(pts, kind, closed)
        return
    path = SplinePath(pts, kind, closed)
    samples, cum = dense(path, 200_000)
    assert np.all(np.isfinite(samples)) and np.all(np.isfinite(path.tangent(np.linspace(0, 1, 101))))
    # a dense polyline under-measures where the curve turns sharply; 1e-5 covers near-cusps
    assert path.length() == pytest.approx(cum[-1], rel=1e-5, abs=1e-9)


def test_coincident_points_give_no_nan_for_centripetal():
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [2, 1, 0], [2, 1, 0], [3, 0, 1]], dtype=float)
    for closed in (False, True):
        path = SplinePath(pts, "centripetal", closed)
        u = np.linspace(0.0, 1.0, 1001)
        for values in (path.point(u), path.tangent(u), path.derivative(u)):
            assert np.all(np.isfinite(values))
        np.testing.assert_allclose(np.linalg.norm(path.tangent(u), axis=1), 1.0)
        np.testing.assert_allclose(path.point(np.arange(6) / path.segment_count), pts, atol=1e-12)
        assert np.isfinite(path.length())
        s = np.linspace(0.0, path.length(), 50)
        assert np.all(np.isfinite(path.u_at_distance(s)))


def test_clear_errors():
    with pytest.raises(ValueError, match="at least 2 points; got 1"):
        SplinePath([[0, 0, 0]], "polyline")
    with pytest.raises(ValueError, match=r"3k \+ 1 points .* got 5"):
        SplinePath(np.arange(15.0).reshape(5, 3), "bezier")
    with pytest.raises(ValueError, match="closed Bezier path needs 3k points"):
        SplinePath(np.arange(12.0).reshape(4, 3), "bezier", closed=True)
    with pytest.raises(ValueError, match="kind must be one of"):
        SplinePath(np.arange(6.0).reshape(2, 3), "nurbs")
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        SplinePath(np.zeros((3, 2)), "polyline")
    with pytest.raises(ValueError, match="coincide"):
        SplinePath(np.ones((4, 3)), "catmull_rom")


def path_object(name="Loop", **path):
    spec = {"points": wavy_loop(6).tolist(), "kind": "centripetal", "closed": True}
    spec.update(path)
    return SceneObject(name, kind="path", data={"path": spec})


def test_path_from_object_caches_by_data():
    a = path_from_object(path_object())
    b = path_from_object(path_object("Other name, same data"))
    assert a is b
    length = a.length()
    assert b.arc_length_table() is a.arc_length_table() and b.length() == length
    c = path_from_object(path_object(closed=False))
    assert c is not a and c.closed is False and c != a
    same = SplinePath(wavy_loop(6), "centripetal", closed=True)
    assert a == same and hash(a) == hash(same)


@pytest.mark.parametrize("obj,message", [
    (SceneObject("Cube", kind="mesh"), "object 'Cube' is a 'mesh' object; expected a 'path'"),
    (SceneObject("Bare", kind="path"), "path object 'Bare' needs data\\['path'\\]"),
    (path_object("Short", points=[[0, 0, 0]]), "path object 'Short': a path needs at least 2 points"),
    (path_object("Flat", points=[[0, 0], [1, 1]]), "path object 'Flat': every point must be \\[x, y, z\\]"),
    (path_object("Words", points="abc"), "path object 'Words': 'points' must be a list"),
    (path_object("Odd", kind="spiral"), "path object 'Odd': kind must be one of"),
    (path_object("Loopy", closed="yes"), "path object 'Loopy': 'closed' must be true or false"),
    (path_object("Bez", kind="bezier", closed=False), "path object 'Bez': an open Bezier path needs 3k \\+ 1"),
])
def test_path_from_object_errors_name_the_object(obj, message):
    with pytest.raises(ValueError, match=message):
        path_from_object(obj)


def test_gauss_legendre_rule_matches_numpy():
    from animeditor.core.paths.spline_path import _gauss_legendre

    nodes, weights = _gauss_legendre(8)
    x, w = np.polynomial.legendre.leggauss(8)
    np.testing.assert_allclose(nodes, (x + 1.0) / 2.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(weights, w / 2.0, rtol=0, atol=1e-15)
