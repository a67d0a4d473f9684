"""Rotation matrices against scipy (Rotation, linalg.polar, stats.kstest) and closed forms."""

import numpy as np
import pytest
from scipy.linalg import polar
from scipy.spatial.transform import Rotation
from scipy.stats import kstest

from animeditor.core.rotation import quaternion as Q
from animeditor.core.rotation import matrix as M
N = 10_000


@pytest.mark.parametrize("axis", ["x", "y", "z", "X", 1])
def test_axis_rotation_matches_scipy(axis):
    angles = np.linspace(-7.0, 7.0, 101)
    letter = "xyz"[M.axis_index(axis)]
    expected = Rotation.from_euler(letter, angles[:, None]).as_matrix()
    assert np.max(np.abs(M.axis_rotation_matrix(axis, angles) - expected)) <= 1e-12


def test_axis_index_rejects_junk():
    for bad in ("w", 3, -1, True, 1.0):
        with pytest.raises(ValueError, match="axis"):
            M.axis_index(bad)


def test_orthonormalize_is_scipy_polar_factor():
    rng = np.random.default_rng(0)
    base = Rotation.random(200, random_state=3).as_matrix()
    noisy = base + rng.normal(scale=0.05, size=base.shape)
    ours = M.orthonormalize(noisy)
    for a, b in zip(ours, noisy):
        u, _ = polar(b)  # nearest orthogonal matrix; det +1 for this small noise
        assert np.linalg.det(u) > 0
        assert np.allclose(a, u, atol=1e-12)
    assert np.max(M.orthonormality_error(ours)) <= 1e-12
    assert np.allclose(np.linalg.det(ours), 1.0, atol=1e-12)


def test_orthonormalize_turns_reflections_into_rotations():
    reflection = np.diag([1.0, 1.0, -1.0]) @ Rotation.from_euler("xyz", [0.3, 0.2, 0.1]).as_matrix()
    fixed = M.orthonormalize(reflection * 2.0)
    assert np.isclose(np.linalg.det(fixed), 1.0)
    assert M.orthonormality_error(fixed) <= 1e-12


def test_orthonormality_error_closed_form():
    assert np.isclose(M.orthonormality_error(np.diag([1.0, 1.0, 2.0])), 3.0)  # ‖diag(0, 0, 4 − 1)‖
    assert np.isclose(M.orthonormality_error(np.zeros((3, 3))), np.sqrt(3.0))
    assert M.orthonormality_error(Rotation.random(5, random_state=1).as_matrix()).shape == (5,)


def test_angle_between_matches_scipy_including_extremes():
    r0 = Rotation.random(N, random_state=11)
    rotvec = Rotation.random(N, random_state=12).as_rotvec()
    rotvec /= np.linalg.norm(rotvec, axis=1, keepdims=True)
    angles = np.concatenate([np.full(10, 1e-9), np.full(10, np.pi - 1e-9), np.linspace(0, np.pi, N - 20)])
    r1 = r0 * Rotation.from_rotvec(rotvec * angles[:, None])
    ours = M.angle_between(r0.as_matrix(), r1.as_matrix())
    assert np.max(np.abs(ours - angles)) <= 1e-12
    assert np.max(np.abs(ours - (r0.inv() * r1).magnitude())) <= 1e-12


def test_random_quaternions_are_uniform():
    rng = np.random.default_rng(123)
    q = M.random_quaternions(N, rng)
    assert q.shape == (N, 4)
    assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    # The rotation angle of a uniform rotation has density (1 − cos θ)/π on [0, π].
    angle = 2.0 * np.arctan2(np.linalg.norm(q[:, 1:], axis=1), np.abs(q[:, 0]))
    assert kstest(angle, lambda x: (x - np.sin(x)) / np.pi).pvalue > 1e-3
    # And the rotated x axis is uniform on the sphere: each coordinate uniform in [−1, 1].
    x_axis = Q.rotate_vectors(q, [1.0, 0.0, 0.0])
    for k in range(3):
        assert kstest(x_axis[:, k], "uniform", args=(-1.0, 2.0)).pvalue > 1e-3
    # The axis-angle parametrisation is not uniform: its angle fails the same test.
    bad = Q.from_axis_angle(rng.normal(size=(N, 3)), rng.uniform(0, np.pi, N))
    bad_angle = 2.0 * np.arctan2(np.linalg.norm(bad[:, 1:], axis=1), np.abs(bad[:, 0]))
    assert kstest(bad_angle, lambda x: (x - np.sin(x)) / np.pi).pvalue < 1e-6


def test_random_is_reproducible_and_checks_rng():
    a = M.random_quaternions(10, np.random.default_rng(5))
    b = M.random_quaternions(10, np.random.default_rng(5))
    assert np.array_equal(a, b)
    assert M.random_rotation_matrices(3, np.random.default_rng(1)).shape == (3, 3, 3)
    with pytest.raises(TypeError, match="Generator"):
        M.random_quaternions(3, 5)


def test_compose_trs_matches_explicit_product():
    rng = np.random.default_rng(9)
    loc = rng.normal(size=(50, 3))
    rot = Rotation.random(50, random_state=4)
    scale = rng.uniform(0.1, 3.0, size=(50, 3))
    ours = M.compose_trs(loc, rot.as_quat(scalar_first=True), scale)
    points = rng.normal(size=(50, 3))
    expected = rot.apply(points * scale) + loc
    homogeneous = np.concatenate([points, np.ones((50, 1))], axis=1)
    assert np.allclose(np.einsum("nij,nj->ni", ours, homogeneous)[:, :3], expected, atol=1e-12)
    assert np.allclose(ours, M.translation_matrix(loc) @ M.matrix4_from_matrix3(rot.as_matrix())
                       @ M.scale_matrix(scale), atol=1e-12)
    location, quaternion, s = M.decompose_trs(ours)
    assert np.allclose(location, loc) and np.allclose(s, scale)
    assert np.max(Q.angle_between(quaternion, rot.as_quat(scalar_first=True))) <= 1e-12


def test_trs_broadcasting_and_uniform_scale():
    m = M.compose_trs([1.0, 2.0, 3.0], Q.identity((4,)), 2.0)
    assert m.shape == (4, 4, 4)
    assert np.allclose(m[0], [[2, 0, 0, 1], [0, 2, 0, 2], [0, 0, 2, 3], [0, 0, 0, 1]])
    _, _, s = M.decompose_trs(M.scale_matrix([-1.0, 2.0, 3.0]))
    assert np.allclose(s, [-1.0, 2.0, 3.0])


def test_matrix3_matrix4_embedding():
    r = Rotation.random(6, random_state=2).as_matrix()
    m4 = M.matrix4_from_matrix3(r)
    assert m4.shape == (6, 4, 4) and np.all(m4[:, 3, 3] == 1.0)
    assert np.array_equal(M.matrix3_from_matrix4(m4), r)
    with pytest.raises(ValueError, match=r"\(\.\.\., 4, 4\)"):
        M.matrix3_from_matrix4(r)
