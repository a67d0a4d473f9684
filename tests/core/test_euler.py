"""Euler conversions in all 24 sequences against scipy on 10,000 random rotations, and the lock convention."""

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.rotation import quaternion as Q
from animeditor.core.rotation.euler import (
    EULER_ORDERS, euler_from_matrix, matrix_from_euler, parse_euler_order, quat_from_euler, quat_to_euler,
    quat_to_euler_and_lock,
)

N = 10_000


def _scipy_euler(rotation, order):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # scipy warns about gimbal lock
        return rotation.as_euler(order)


def _wrapped_difference(a, b):
    return np.abs((a - b + np.pi) % (2.0 * np.pi) - np.pi)


def _same_up_to_sign(a, b, tol):
    signs = np.where(np.sum(a * b, axis=-1) < 0.0, -1.0, 1.0)[..., None]
    return np.max(np.abs(a - b * signs)) <= tol


@pytest.fixture(scope="module")
def angles():
    rng = np.random.default_rng(2024)
    return rng.uniform(-np.pi, np.pi, size=(N, 3))


@pytest.fixture(scope="module")
def rotations():
    return Rotation.random(N, random_state=42)


def test_all_24_orders_listed():
    assert len(EULER_ORDERS) == len(set(EULER_ORDERS)) == 24
    assert set(EULER_ORDERS) == {o for o in EULER_ORDERS if o.isupper()} | {o.lower() for o in EULER_ORDERS}


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_euler_to_quat_and_matrix_match_scipy(order, angles):
    expected = Rotation.from_euler(order, angles)
    assert _same_up_to_sign(quat_from_euler(angles, order), expected.as_quat(scalar_first=True), 1e-12)
    assert np.max(np.abs(matrix_from_euler(angles, order) - expected.as_matrix())) <= 1e-12


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_quat_to_euler_matches_scipy(order, rotations):
    q = rotations.as_quat(scalar_first=True)
    ours, locked = quat_to_euler_and_lock(q, order)
    assert not np.any(locked)  # random rotations are never within 1e-7 of the lock
    # Away from the lock the angles themselves agree (modulo the ±π wrap).
    assert np.max(_wrapped_difference(ours, _scipy_euler(rotations, order))) <= 1e-12
    # And they reproduce the rotation.
    assert np.max(Q.angle_between(quat_from_euler(ours, order), q)) <= 1e-12
    spec = parse_euler_order(order)
    middle = ours[:, 1]
    if spec.proper:
        assert np.all((middle >= 0.0) & (middle <= np.pi))
    else:
        assert np.all(np.abs(middle) <= np.pi / 2)
    assert np.all((ours >= -np.pi) & (ours < np.pi))


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_euler_from_matrix_matches_scipy(order, rotations):
    ours, locked = euler_from_matrix(rotations.as_matrix(), order)
    assert not np.any(locked)
    assert np.max(_wrapped_difference(ours, _scipy_euler(rotations, order))) <= 1e-12


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_locked_convention_matches_scipy(order):
    spec = parse_euler_order(order)
    rng = np.random.default_rng(8)
    n = 2000
    a = rng.uniform(-np.pi, np.pi, size=(n, 3))
    lock_values = [0.0, np.pi] if spec.proper else [-np.pi / 2, np.pi / 2]
    a[:, 1] = rng.choice(lock_values, size=n)
    r = Rotation.from_euler(order, a)
    for ours, locked in (quat_to_euler_and_lock(r.as_quat(scalar_first=True), order),
                         euler_from_matrix(r.as_matrix(), order)):
        assert np.all(locked)
        # One angle is set to 0 (the third, as scipy does) and the first carries the rotation.
        assert np.all(ours[:, 2] == 0.0)
        assert np.max(_wrapped_difference(ours, _scipy_euler(r, order))) <= 1e-9
        assert np.max(Q.angle_between(quat_from_euler(ours, order), r.as_quat(scalar_first=True))) <= 1e-9


def test_lock_tolerance_parameter():
    q = Rotation.from_euler("XYZ", [0.3, np.pi / 2 - 1e-5, 0.2]).as_quat(scalar_first=True)
    _, locked = quat_to_euler_and_lock(q, "XYZ")
    assert not locked
    angles, locked = quat_to_euler_and_lock(q, "XYZ", lock_tol_rad=1e-4)
    assert locked and angles[2] == 0.0
    # Within the tolerance the result reproduces the rotation to about the distance from the lock.
    assert Q.angle_between(quat_from_euler(angles, "XYZ"), q) <= 1e-4


def test_intrinsic_is_reversed_extrinsic(angles):
    # "XYZ" with (a, b, c) is "zyx" with (c, b, a): an independent check of the letter convention.
    assert _same_up_to_sign(quat_from_euler(angles, "XYZ"), quat_from_euler(angles[:, ::-1], "zyx"), 1e-12)
    assert np.allclose(matrix_from_euler([0.4, 0.0, 0.0], "XYZ"),
                       [[1, 0, 0], [0, np.cos(0.4), -np.sin(0.4)], [0, np.sin(0.4), np.cos(0.4)]])


def test_non_unit_quaternions_and_broadcasting(rotations):
    q = rotations.as_quat(scalar_first=True)[:12].reshape(3, 4, 4)
    ours = quat_to_euler(q * 2.5, "ZXY")
    assert ours.shape == (3, 4, 3)
    assert np.allclose(ours, quat_to_euler(q, "ZXY"), atol=1e-12)
    assert quat_from_euler(np.zeros((2, 5, 3)), "xyx").shape == (2, 5, 4)
    assert matrix_from_euler(np.zeros((2, 5, 3)), "xyx").shape == (2, 5, 3, 3)


@pytest.mark.parametrize("bad", ["xyz ", "XyZ", "xxy", "XYX_", "", "abc", None, "xy"])
def test_invalid_orders_raise(bad):
    with pytest.raises(ValueError, match="Euler order"):
        quat_from_euler([0.0, 0.0, 0.0], bad)


def test_wrong_angle_shape_raises():
    with pytest.raises(ValueError, match=r"\(\.\.\., 3\)"):
        quat_from_euler([0.0, 0.0], "XYZ")
