"""Gimbal lock: detection at the closed-form lock angles, world axes by finite differences, and the
lecture's comparison of an Euler-interpolated path through the lock with slerp."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.rotation import quaternion as Q
from animeditor.core.rotation import interpolation as I
from animeditor.core.rotation.euler import EULER_ORDERS, euler_from_matrix, parse_euler_order, quat_to_euler
from animeditor.core.rotation.gimbal import (
    coinciding_axes, gimbal_nesting, is_locked, lock_closeness, lock_distance_rad, rotation_axes_world,
)


def _lock_angles(order, n, rng):
    a = rng.uniform(-np.pi, np.pi, size=(n, 3))
    values = [0.0, np.pi] if parse_euler_order(order).proper else [-np.pi / 2, np.pi / 2]
    a[:, 1] = rng.choice(values, size=n)
    return a


@pytest.mark.parametrize("order", ["XYZ", "xyz"])
@pytest.mark.parametrize("pitch", [np.pi / 2, -np.pi / 2])
def test_xyz_locks_at_plus_minus_90(order, pitch):
    angles = np.array([0.4, pitch, -1.1])
    q = Rotation.from_euler(order, angles).as_quat(scalar_first=True)
    assert is_locked(angles, order) and is_locked(q, order)
    assert np.isclose(lock_closeness(angles, order), 1.0) and np.isclose(lock_closeness(q, order), 1.0)
    assert coinciding_axes(angles, order) == ((("X", "Z")) if order == "XYZ" else ("x", "z"))
    axes = rotation_axes_world(angles, order)
    assert np.isclose(abs(axes[0] @ axes[2]), 1.0)  # the X and Z rings turn about one world axis
    off = np.array([0.4, pitch * 0.5, -1.1])
    assert not is_locked(off, order) and coinciding_axes(off, order) is None
    assert np.isclose(lock_closeness(off, order), np.sin(abs(pitch) * 0.5))


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_lock_detection_agrees_with_euler_conversion(order):
    rng = np.random.default_rng(3)
    locked_angles = _lock_angles(order, 300, rng)
    r = Rotation.from_euler(order, locked_angles)
    q = r.as_quat(scalar_first=True)
    assert np.all(is_locked(locked_angles, order)) and np.all(is_locked(q, order))
    assert np.all(euler_from_matrix(r.as_matrix(), order)[1])
    free = Rotation.random(300, random_state=4)
    assert not np.any(is_locked(free.as_quat(scalar_first=True), order))
    name = coinciding_axes(locked_angles[0], order)
    assert name == (order[0], order[2])


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_closeness_from_quaternion_matches_closeness_from_angles(order):
    # Two different formulas: |sin|/|cos| of the middle angle vs the half-angle terms of the quaternion.
    r = Rotation.random(2000, random_state=9)
    q = r.as_quat(scalar_first=True)
    angles = quat_to_euler(q, order)
    expected = np.abs(np.cos(angles[:, 1]) if parse_euler_order(order).proper else np.sin(angles[:, 1]))
    assert np.allclose(lock_closeness(q, order), expected, atol=1e-12)
    assert np.allclose(lock_closeness(angles, order), expected, atol=1e-12)
    assert np.allclose(lock_distance_rad(q, order), np.arccos(np.clip(expected, 0, 1)), atol=1e-6)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_world_axes_are_the_derivatives_of_the_rotation(order):
    # Changing angle k by h rotates by h about world axis k: R(a + h e_k) R(a)ᵀ ≈ I + h [axis_k]×.
    rng = np.random.default_rng(21)
    h = 1e-6
    for a in rng.uniform(-np.pi, np.pi, size=(20, 3)):
        axes = rotation_axes_world(a, order)
        base = Rotation.from_euler(order, a)
        for k in range(3):
            step = a.copy()
            step[k] += h
            rotvec = (Rotation.from_euler(order, step) * base.inv()).as_rotvec() / h
            assert np.allclose(rotvec, axes[k], atol=1e-6), (order, k)
        outer = gimbal_nesting(order)[0]
        assert np.allclose(axes[outer], np.eye(3)[parse_euler_order(order).axes[outer]])


def test_gimbal_nesting():
    assert gimbal_nesting("ZXY") == (0, 1, 2)
    assert gimbal_nesting("zxy") == (2, 1, 0)
    assert rotation_axes_world(np.zeros((4, 2, 3)), "YXY").shape == (4, 2, 3, 3)
    with pytest.raises(ValueError, match=r"\(3,\)"):
        coinciding_axes(np.zeros((2, 3)), "XYZ")


def _spread(path, t):
    speed = I.angular_speed(path, t)
    return (speed.max() - speed.min()) / speed.mean()


def test_euler_path_into_the_lock_is_uneven_where_slerp_is_not():
    order = "XYZ"
    # The second key is 0.06° short of the lock, so its principal triple is kept as written.
    e0, e1 = np.array([-1.0, 0.2, 1.0]), np.array([1.0, np.pi / 2 - 1e-3, -1.0])
    q0, q1 = (Rotation.from_euler(order, e).as_quat(scalar_first=True) for e in (e0, e1))
    assert np.allclose(quat_to_euler(q1, order), e1)
    t = np.linspace(0.0, 1.0, 2001)
    slerp_path = I.slerp(q0, q1, t)
    euler_path = I.euler_lerp(q0, q1, t, order)
    assert _close_to(euler_path[[0, -1]], np.stack([q0, q1]))
    assert np.max(lock_closeness(euler_path, order)) > 0.999999
    # |ω|² = ȧ² + ḃ² + ċ² + 2ȧċ sin b for XYZ: as b nears 90° the X and Z turns (ȧ = −ċ) cancel.
    expected_speed = np.sqrt(8.0 + (e1[1] - e0[1]) ** 2 - 8.0 * np.sin(e0[1] + t * (e1[1] - e0[1])))
    assert np.allclose(I.angular_speed(euler_path, t), 0.5 * (expected_speed[1:] + expected_speed[:-1]), rtol=1e-3)
    assert _spread(slerp_path, t) < 1e-6
    assert _spread(euler_path, t) > 0.5


def test_slerp_through_the_lock_versus_lerped_principal_angles():
    order = "XYZ"
    # The slerp from pitch 1.2 to 1.9 rad is exactly Rx(0.5) Ry(1.2 + 0.7t) Rz(0.3): it crosses the lock.
    q0 = Rotation.from_euler(order, [0.5, 1.2, 0.3]).as_quat(scalar_first=True)
    q1 = Rotation.from_euler(order, [0.5, 1.9, 0.3]).as_quat(scalar_first=True)
    t = np.linspace(0.0, 1.0, 2001)
    slerp_path = I.slerp(q0, q1, t)
    assert np.max(lock_closeness(slerp_path, order)) > 0.999999
    assert _spread(slerp_path, t) < 1e-6
    # q1's principal triple is (0.5 − π, π − 1.9, 0.3 − π): lerping it swings the long way round.
    euler_path = I.euler_lerp(q0, q1, t, order)
    assert _close_to(euler_path[[0, -1]], np.stack([q0, q1]))
    assert np.isclose(np.sum(I.angular_speed(slerp_path, t) * np.diff(t)), 0.7, atol=1e-9)
    assert np.sum(I.angular_speed(euler_path, t) * np.diff(t)) > 3 * 0.7


def _close_to(a, b):
    return np.max(Q.angle_between(a, b)) <= 1e-12
