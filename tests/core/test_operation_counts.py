"""Counted scalar formulas: each agrees with the vectorised core function (and scipy), and the counts
agree with the published closed forms; the quaternion-vs-matrix measurements behave as the lecture says."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.rotation import operation_counts as ops
from animeditor.core.rotation import quaternion as Q
from animeditor.core.rotation import costs
from animeditor.core.rotation.matrix import orthonormality_error, orthonormalize

RNG = np.random.default_rng(5)
ROTATIONS = Rotation.random(12, random_state=8)


def _t(a):
    return tuple(float(x) for x in a)


def _m(a):
    return tuple(_t(row) for row in a)


def test_counted_numbers_tally_each_operation_once():
    def f(a, b, c):
        return (a * b + c - 2.0 * a) / b, -a, ops.sqrt(c)

    (value, neg, root), count = ops.count_operations(f, 3.0, 4.0, 9.0)
    assert value == pytest.approx((3.0 * 4.0 + 9.0 - 6.0) / 4.0)
    assert neg == -3.0 and root == 3.0
    assert (count.mul, count.add, count.div, count.sqrt) == (2, 2, 1, 1)
    assert str(count) == "2 mul, 2 add, 1 div, 1 sqrt"


@pytest.mark.parametrize("i", range(6))
def test_quaternion_product_matches_core_and_scipy_in_16_mul_12_add(i):
    p, q = ROTATIONS[2 * i].as_quat(scalar_first=True), ROTATIONS[2 * i + 1].as_quat(scalar_first=True)
    got, count = ops.count_operations(ops.quat_multiply, _t(p), _t(q))
    assert np.allclose(got, Q.multiply(p, q), atol=1e-15)
    expected = (ROTATIONS[2 * i] * ROTATIONS[2 * i + 1]).as_quat(scalar_first=True)
    assert np.allclose(np.abs(np.dot(got, expected)), 1.0, atol=1e-12)
    assert (count.mul, count.add, count.div, count.sqrt) == (16, 12, 0, 0)


@pytest.mark.parametrize("n", [3, 4])
def test_matrix_product_is_n_cubed_mul_and_n_squared_n_minus_1_add(n):
    a, b = RNG.normal(size=(n, n)), RNG.normal(size=(n, n))
    got, count = ops.count_operations(ops.matrix_multiply, _m(a), _m(b))
    assert np.allclose(got, a @ b, atol=1e-13)
    assert (count.mul, count.add) == (n ** 3, n * n * (n - 1))
    assert (n, count.mul, count.add) in ((3, 27, 18), (4, 64, 48))


def test_rotating_a_vector_three_ways_agrees_with_scipy_and_counts():
    v = RNG.normal(size=3)
    for r in ROTATIONS:
        q = r.as_quat(scalar_first=True)
        expected = r.apply(v)
        fast, fast_count = ops.count_operations(ops.quat_rotate_vector, _t(q), _t(v))
        sandwich, sandwich_count = ops.count_operations(ops.quat_rotate_sandwich, _t(q), _t(v))
        mat, mat_count = ops.count_operations(ops.matrix_vector, _m(r.as_matrix()), _t(v))
        for got in (fast, sandwich, mat):
            assert np.allclose(got, expected, atol=1e-13)
        assert np.allclose(fast, Q.rotate_vectors(q, v), atol=1e-14)
        assert np.allclose(sandwich, Q.rotate_vectors_sandwich(q, v), atol=1e-14)
    assert (fast_count.mul, fast_count.add) == (15, 15)
    assert (sandwich_count.mul, sandwich_count.add) == (32, 24)
    assert (mat_count.mul, mat_count.add) == (9, 6)


def test_quaternion_to_matrix_and_normalisation_match_the_core():
    for r in ROTATIONS:
        q = r.as_quat(scalar_first=True)
        got, count = ops.count_operations(ops.quat_to_matrix, _t(q))
        assert np.allclose(got, r.as_matrix(), atol=1e-14)
        assert np.allclose(got, Q.to_matrix(q), atol=1e-14)
        scaled = q * 1.7
        unit, n_count = ops.count_operations(ops.quat_normalize, _t(scaled))
        assert np.allclose(unit, Q.normalize(scaled), atol=1e-15)
    assert (count.mul, count.add) == (9, 15)
    assert (n_count.mul, n_count.add, n_count.div, n_count.sqrt) == (8, 3, 1, 1)


def test_gram_schmidt_repairs_a_drifted_matrix_to_the_nearest_rotation():
    r = ROTATIONS[0].as_matrix()
    drifted = r + 1e-7 * RNG.normal(size=(3, 3))
    fixed, count = ops.count_operations(ops.matrix_gram_schmidt, _m(drifted))
    fixed = np.array(fixed)
    assert orthonormality_error(fixed) < 1e-14 and np.linalg.det(fixed) == pytest.approx(1.0)
    # Not the nearest rotation in general, but within the size of the drift of it.
    assert np.max(np.abs(fixed - orthonormalize(drifted))) < 1e-6
    assert count.sqrt == 2 and count.div == 2 and count.mul > 20


def test_storage_is_what_the_core_returns():
    s = costs.storage()
    r = Rotation.identity()
    assert (s.quaternion, s.matrix3, s.matrix4) == (r.as_quat().size, r.as_matrix().size, 16)


def test_operation_costs_table_has_the_known_counts():
    c = costs.operation_costs()
    assert (c.quat_compose.mul, c.quat_compose.add) == (16, 12)
    assert (c.matrix3_compose.mul, c.matrix3_compose.add) == (27, 18)
    assert c.quat_compose.total < c.matrix3_compose.total < c.matrix4_compose.total
    assert c.matrix3_rotate.total < c.quat_rotate.total  # rotating many vectors: convert to a matrix first
    assert c.quat_normalize.total < c.matrix3_gram_schmidt.total


def test_small_rotations_compose_to_what_scipy_composes():
    dq = costs.small_rotations(500, 0.02, seed=3)
    angles = Q.to_axis_angle(dq)[1]
    assert np.all((angles >= 0.01 - 1e-12) & (angles <= 0.03 + 1e-12))
    product = Rotation.from_quat(dq[0], scalar_first=True)
    for q in dq[1:]:
        product = product * Rotation.from_quat(q, scalar_first=True)
    ours = Q.identity()
    for q in dq:
        ours = Q.multiply(ours, q)
    assert Q.angle_between(ours, product.as_quat(scalar_first=True)) < 1e-12


@pytest.mark.parametrize("dtype, tiny, visible", [(np.float64, 1e-10, 1e-16), (np.float32, 1e-3, 1e-7)])
def test_both_products_drift_and_renormalising_repairs_them(dtype, tiny, visible):
    report = costs.composition_drift(10_000, 0.01, dtype=dtype, seed=1)
    assert report.steps == 10_000 and report.dtype == np.dtype(dtype).name
    # Rounding accumulates in both, far above a single rounding and far below anything visible.
    for error in (report.matrix_orthonormality_error, report.quaternion_norm_error):
        assert visible < error < tiny
    assert report.disagreement_rad < 100 * tiny
    # One renormalisation brings each back to a few roundings of its dtype.
    eps = np.finfo(dtype).eps
    assert report.matrix_error_after_repair < 10 * eps < report.matrix_orthonormality_error
    assert report.quaternion_error_after_repair < 10 * eps
