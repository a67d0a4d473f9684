"""Quaternion algebra against scipy (10,000 random rotations) and algebraic identities (hypothesis)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from animeditor.core.rotation import quaternion as Q
N = 10_000


@pytest.fixture(scope="module")
def rotations():
    return Rotation.random(N, random_state=1234)


def _same_up_to_sign(a, b, tol):
    signs = np.where(np.sum(a * b, axis=-1) < 0.0, -1.0, 1.0)[..., None]
    return np.max(np.abs(a - b * signs)) <= tol


# Non-degenerate general quaternions: components in [-5, 5], norm >= 0.1.
component = st.floats(-5.0, 5.0, allow_nan=False)
quaternion = st.tuples(component, component, component, component).map(np.array).filter(
    lambda q: np.linalg.norm(q) >= 0.1)
unit_quaternion = quaternion.map(lambda q: q / np.linalg.norm(q))
vector = st.tuples(component, component, component).map(np.array)


# ------------------------------------------------------------------ against scipy

def test_product_matches_scipy_composition(rotations):
    other = Rotation.random(N, random_state=99)
    ours = Q.multiply(rotations.as_quat(scalar_first=True), other.as_quat(scalar_first=True))
    assert _same_up_to_sign(ours, (rotations * other).as_quat(scalar_first=True), 1e-12)


def test_to_matrix_matches_scipy(rotations):
    q = rotations.as_quat(scalar_first=True)
    assert np.max(np.abs(Q.to_matrix(q) - rotations.as_matrix())) <= 1e-12
    # Non-unit quaternions give the rotation of the normalised quaternion.
    assert np.max(np.abs(Q.to_matrix(q * 3.7) - rotations.as_matrix())) <= 1e-12


def test_from_matrix_matches_scipy(rotations):
    ours = Q.from_matrix(rotations.as_matrix())
    assert _same_up_to_sign(ours, rotations.as_quat(scalar_first=True), 1e-12)


@pytest.mark.parametrize("axis", [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1), (1, -2, 0.5)])
@pytest.mark.parametrize("angle", [0.0, 1e-9, 0.5, 2.0, np.pi - 1e-9, np.pi])
def test_from_matrix_every_trace_sign(axis, angle):
    # Near π about a coordinate axis the trace is −1 and only the matching diagonal branch is stable.
    rotvec = np.array(axis, dtype=float) / np.linalg.norm(axis) * angle
    r = Rotation.from_rotvec(rotvec)
    ours = Q.from_matrix(r.as_matrix())
    assert _same_up_to_sign(ours, r.as_quat(scalar_first=True), 1e-12)
    assert np.max(np.abs(Q.to_matrix(ours) - r.as_matrix())) <= 1e-12


def test_matrix4_round_trip(rotations):
    q = rotations.as_quat(scalar_first=True)[:100]
    m4 = Q.to_matrix4(q)
    assert m4.shape == (100, 4, 4)
    assert np.allclose(m4[:, :3, :3], rotations.as_matrix()[:100], atol=1e-12)
    assert np.all(m4[:, 3, :3] == 0) and np.all(m4[:, :3, 3] == 0) and np.all(m4[:, 3, 3] == 1)
    assert _same_up_to_sign(Q.from_matrix4(m4), q, 1e-12)


def test_rotate_vectors_matches_scipy_and_sandwich(rotations):
    rng = np.random.default_rng(5)
    v = rng.normal(size=(N, 3))
    q = rotations.as_quat(scalar_first=True)
    expected = rotations.apply(v)
    assert np.max(np.abs(Q.rotate_vectors(q, v) - expected)) <= 1e-12
    assert np.max(np.abs(Q.rotate_vectors_sandwich(q, v) - expected)) <= 1e-12
    scaled = q * rng.uniform(0.2, 5.0, size=(N, 1))
    assert np.max(np.abs(Q.rotate_vectors(scaled, v) - Q.rotate_vectors_sandwich(scaled, v))) <= 1e-12


def test_axis_angle_matches_scipy_rotvec(rotations):
    axis, angle = Q.to_axis_angle(rotations.as_quat(scalar_first=True))
    rotvec = rotations.as_rotvec()
    assert np.all((angle >= 0.0) & (angle <= np.pi))
    assert np.max(np.abs(axis * angle[:, None] - rotvec)) <= 1e-12
    back = Q.from_axis_angle(axis * 2.5, angle)  # the axis is normalised
    assert _same_up_to_sign(back, rotations.as_quat(scalar_first=True), 1e-12)


def test_half_angle_convention():
    q = Q.from_axis_angle([0, 0, 1], np.pi / 2)
    assert np.allclose(q, [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)], atol=1e-15)
    # A quarter turn about z takes x to y.
    assert np.allclose(Q.rotate_vectors(q, [1, 0, 0]), [0, 1, 0], atol=1e-15)


def test_log_of_unit_is_half_rotvec(rotations):
    q = rotations.as_quat(scalar_first=True)
    logq = Q.log(q)
    assert np.max(np.abs(logq[:, 0])) <= 1e-12
    # q and the rotvec agree for w >= 0 (scipy's rotvec angle is in [0, π]).
    canonical = Q.canonical(q)
    assert np.max(np.abs(Q.log(canonical)[:, 1:] - rotations.as_rotvec() / 2.0)) <= 1e-12


def test_exp_of_pure_is_axis_angle(rotations):
    rotvec = rotations.as_rotvec()
    pure = np.concatenate([np.zeros((N, 1)), rotvec / 2.0], axis=1)
    assert _same_up_to_sign(Q.exp(pure), rotations.as_quat(scalar_first=True), 1e-12)
    assert np.allclose(Q.exp([0.0, 0.0, 0.0, 0.0]), [1, 0, 0, 0])
    assert np.allclose(Q.exp([1.0, 0.0, 0.0, 0.0]), [np.e, 0, 0, 0])


def test_log_of_negative_real_and_zero():
    assert np.allclose(Q.log([-2.0, 0, 0, 0]), [np.log(2.0), np.pi, 0, 0])
    assert np.allclose(Q.exp(Q.log([-2.0, 0, 0, 0])), [-2.0, 0, 0, 0], atol=1e-15)
    with pytest.raises(ValueError, match="zero"):
        Q.log([0.0, 0.0, 0.0, 0.0])


def test_power_scales_the_rotation(rotations):
    q = Q.canonical(rotations.as_quat(scalar_first=True))
    t = np.linspace(-2.0, 2.0, N)
    expected = Rotation.from_rotvec(rotations.as_rotvec() * t[:, None]).as_quat(scalar_first=True)
    assert _same_up_to_sign(Q.power(q, t), expected, 1e-12)
    half = Q.power(q, 0.5)
    assert _same_up_to_sign(Q.multiply(half, half), q, 1e-12)


def test_angle_between_matches_scipy(rotations):
    other = Rotation.random(N, random_state=7)
    ours = Q.angle_between(rotations.as_quat(scalar_first=True), other.as_quat(scalar_first=True))
    assert np.max(np.abs(ours - (rotations.inv() * other).magnitude())) <= 1e-12


# ------------------------------------------------------------------ identities

@settings(max_examples=200)
@given(quaternion, quaternion)
def test_norm_is_multiplicative(p, q):
    assert np.isclose(Q.norm(Q.multiply(p, q)), Q.norm(p) * Q.norm(q), rtol=1e-12)


@settings(max_examples=200)
@given(quaternion)
def test_inverse_of_non_unit(q):
    assert np.allclose(Q.multiply(q, Q.inverse(q)), [1, 0, 0, 0], atol=1e-12)
    assert np.allclose(Q.multiply(Q.inverse(q), q), [1, 0, 0, 0], atol=1e-12)
    # q⁻¹ is q*/|q|², not q*/|q|: its norm is 1/|q|.
    assert np.isclose(Q.norm(Q.inverse(q)), 1.0 / Q.norm(q), rtol=1e-12)


@settings(max_examples=200)
@given(quaternion, vector)
def test_q_and_minus_q_rotate_alike(q, v):
    assert np.allclose(Q.rotate_vectors(q, v), Q.rotate_vectors(-q, v), atol=1e-12)
    assert np.allclose(Q.rotate_vectors_sandwich(q, v), Q.rotate_vectors(-q, v), atol=1e-11)


@settings(max_examples=200)
@given(unit_quaternion, unit_quaternion)
def test_matrix_of_product_is_product_of_matrices(p, q):
    assert np.allclose(Q.to_matrix(Q.multiply(p, q)), Q.to_matrix(p) @ Q.to_matrix(q), atol=1e-12)


@settings(max_examples=200)
@given(quaternion, quaternion, quaternion)
def test_product_is_associative(p, q, r):
    left = Q.multiply(Q.multiply(p, q), r)
    right = Q.multiply(p, Q.multiply(q, r))
    assert np.allclose(left, right, atol=1e-10 * max(1.0, np.max(np.abs(left))))


@settings(max_examples=200)
@given(quaternion, quaternion)
def test_commutator_is_twice_the_cross_product(p, q):
    # pq − qp = (0, 2 pv × qv): zero only when the vector parts are parallel.
    commutator = Q.multiply(p, q) - Q.multiply(q, p)
    assert np.allclose(commutator, np.concatenate([[0.0], 2.0 * np.cross(p[1:], q[1:])]), atol=1e-10)


def test_product_not_commutative():
    i, j, k = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3]
    assert np.array_equal(Q.multiply(i, j), k)
    assert np.array_equal(Q.multiply(j, i), -k)
    assert np.array_equal(Q.multiply(i, i), [-1, 0, 0, 0])


@settings(max_examples=200)
@given(quaternion)
def test_exp_log_round_trip(q):
    assert np.allclose(Q.exp(Q.log(q)), q, atol=1e-12 * max(1.0, np.max(np.abs(q))))


# ------------------------------------------------------------------ sign, norm, hemisphere

def test_canonical_identifies_q_and_minus_q(rotations):
    q = rotations.as_quat(scalar_first=True)
    c = Q.canonical(q)
    assert np.all(c[:, 0] >= 0)
    assert np.array_equal(Q.canonical(-q), c)
    assert np.array_equal(Q.canonical([0.0, 0.0, -1.0, 0.0]), [0.0, 0.0, 1.0, 0.0])


def test_align_hemisphere_is_cumulative():
    rng = np.random.default_rng(3)
    # A smooth path, then random sign flips: alignment must undo them (up to one global sign).
    path = Rotation.from_rotvec(np.linspace(0, 3.0, 50)[:, None] * [0.3, 0.9, -0.2]).as_quat(scalar_first=True)
    flipped = path * rng.choice([-1.0, 1.0], size=(50, 1))
    aligned = Q.align_hemisphere(flipped)
    assert np.all(np.sum(aligned[1:] * aligned[:-1], axis=-1) >= 0.0)
    assert np.allclose(aligned, path * np.sign(flipped[0, 0] * path[0, 0]))
    batch = Q.align_hemisphere(np.stack([flipped, -flipped]))
    assert np.allclose(batch[0], aligned) and np.allclose(batch[1], -aligned)


def test_norm_unit_normalize_and_identity():
    assert np.allclose(Q.norm([[1, 2, 2, 4], [0, 0, 0, 0]]), [5, 0])
    assert list(Q.is_unit([[1, 0, 0, 0], [1, 1e-3, 0, 0], [2, 0, 0, 0]], tol=1e-9)) == [True, False, False]
    assert np.allclose(Q.normalize([0, 3, 0, 4]), [0, 0.6, 0, 0.8])
    assert Q.identity((2, 3)).shape == (2, 3, 4)
    with pytest.raises(ValueError, match="zero"):
        Q.normalize([[1, 0, 0, 0], [0, 0, 0, 0]])
    with pytest.raises(ValueError, match=r"\(\.\.\., 4\)"):
        Q.multiply([1, 0, 0], [1, 0, 0, 0])


def test_broadcasting():
    rng = np.random.default_rng(0)
    p = rng.normal(size=(5, 1, 4))
    q = rng.normal(size=(1, 7, 4))
    pq = Q.multiply(p, q)
    assert pq.shape == (5, 7, 4)
    assert np.allclose(pq[3, 4], Q.multiply(p[3, 0], q[0, 4]))
    assert Q.to_matrix(rng.normal(size=(2, 3, 4))).shape == (2, 3, 3, 3)
    assert Q.from_matrix(np.broadcast_to(np.eye(3), (2, 3, 3, 3))).shape == (2, 3, 4)
