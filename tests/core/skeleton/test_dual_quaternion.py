"""Dual quaternions against 4x4 matrices and scipy's Rotation."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.skeleton import dual_quaternion as dq


def rigid_matrices(n, seed=0):
    rng = np.random.default_rng(seed)
    rot = Rotation.random(n, random_state=seed)
    m = np.tile(np.eye(4), (n, 1, 1))
    m[:, :3, :3] = rot.as_matrix()
    m[:, :3, 3] = rng.normal(scale=3.0, size=(n, 3))
    return m, rot


def test_from_matrices_real_part_is_scipys_quaternion_and_round_trips():
    m, rot = rigid_matrices(50)
    q = dq.from_matrices(m)
    assert q.shape == (50, 8)
    xyzw = rot.as_quat()
    scipy_wxyz = np.concatenate([xyzw[:, 3:], xyzw[:, :3]], axis=1)
    sign = np.sign(np.sum(q[:, :4] * scipy_wxyz, axis=1))[:, None]
    np.testing.assert_allclose(q[:, :4], sign * scipy_wxyz, atol=1e-12)
    assert np.all(dq.is_unit(q))
    np.testing.assert_allclose(dq.to_matrices(q), m, atol=1e-12)
    np.testing.assert_allclose(dq.translation(q), m[:, :3, 3], atol=1e-12)


def test_transform_points_is_the_matrix_and_ignores_sign_and_scale():
    m, rot = rigid_matrices(20, seed=1)
    q = dq.from_matrices(m)
    p = np.random.default_rng(2).normal(size=(20, 3))
    expected = rot.apply(p) + m[:, :3, 3]
    np.testing.assert_allclose(dq.transform_points(q, p), expected, atol=1e-12)
    np.testing.assert_allclose(dq.transform_points(-q, p), expected, atol=1e-12)
    np.testing.assert_allclose(dq.transform_points(2.5 * q, p), expected, atol=1e-12)
    np.testing.assert_allclose(dq.transform_vectors(-q, p), rot.apply(p), atol=1e-12)


def test_multiply_composes_like_matrices_and_conjugate_inverts():
    a, _ = rigid_matrices(10, seed=3)
    b, _ = rigid_matrices(10, seed=4)
    qa, qb = dq.from_matrices(a), dq.from_matrices(b)
    np.testing.assert_allclose(dq.to_matrices(dq.multiply(qa, qb)), a @ b, atol=1e-12)
    np.testing.assert_allclose(dq.to_matrices(dq.conjugate(qa)), np.linalg.inv(a), atol=1e-12)
    ident = dq.multiply(qa, dq.conjugate(qa))
    np.testing.assert_allclose(np.abs(ident[:, 0]), 1.0, atol=1e-12)
    np.testing.assert_allclose(ident[:, 1:], 0.0, atol=1e-12)


def test_normalize_makes_unit_and_keeps_the_transform():
    m, _ = rigid_matrices(8, seed=5)
    q = dq.from_matrices(m)
    rng = np.random.default_rng(6)
    messy = q * rng.uniform(0.5, 3.0, size=(8, 1))
    messy[:, 4:] += 0.7 * messy[:, :4]          # a dual part not orthogonal to the real part
    unit = dq.normalize(messy)
    assert np.all(dq.is_unit(unit))
    np.testing.assert_allclose(dq.to_matrices(unit), m, atol=1e-12)
    np.testing.assert_allclose(unit, q, atol=1e-12)
    real, dual = dq.norm(unit)
    np.testing.assert_allclose(real, 1.0, atol=1e-12)
    np.testing.assert_allclose(dual, 0.0, atol=1e-12)


def test_from_rotation_translation_rotates_then_translates():
    q = dq.from_rotation_translation([np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)], [1.0, 2.0, 3.0])
    np.testing.assert_allclose(dq.transform_points(q, [1.0, 0.0, 0.0]), [1.0, 3.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(dq.identity((2,)), [[1, 0, 0, 0, 0, 0, 0, 0]] * 2)


def test_bad_input_raises():
    with pytest.raises(ValueError, match=r"\(\.\.\., 8\)"):
        dq.normalize(np.zeros((3, 7)))
    with pytest.raises(ValueError, match="real part is zero"):
        dq.normalize(np.zeros(8))
    with pytest.raises(ValueError, match=r"\(\.\.\., 4, 4\)"):
        dq.from_matrices(np.eye(3))
