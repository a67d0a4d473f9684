"""slerp against scipy's Slerp, nlerp/squad properties, and the naive schemes against closed forms."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from animeditor.core.rotation import quaternion as Q
from animeditor.core.rotation import interpolation as I
from animeditor.core.rotation.euler import matrix_from_euler, quat_from_euler

N = 10_000


def _same_up_to_sign(a, b, tol):
    signs = np.where(np.sum(a * b, axis=-1) < 0.0, -1.0, 1.0)[..., None]
    return np.max(np.abs(a - b * signs)) <= tol


@pytest.fixture(scope="module")
def keys():
    return Rotation.random(N + 1, random_state=77)


def test_slerp_matches_scipy_on_the_shorter_arc(keys):
    q = keys.as_quat(scalar_first=True)
    # Random signs must not matter with shortest=True: scipy's Slerp always takes the shorter arc.
    q = q * np.random.default_rng(1).choice([-1.0, 1.0], size=(N + 1, 1))
    times = np.arange(N) + np.random.default_rng(2).uniform(0.0, 1.0, N)
    times[:3] = [0.0, 2.0, 2.5]
    expected = Slerp(np.arange(N + 1.0), keys)(times).as_quat(scalar_first=True)
    segment = np.minimum(np.floor(times), N - 1).astype(int)
    # The parameter scipy sees within each segment (k + t rounds at about 1e-12 for k ~ 10⁴).
    t = times - segment
    ours = I.slerp(q[segment], q[segment + 1], t)
    assert _same_up_to_sign(ours, expected, 1e-12)
    assert np.allclose(np.linalg.norm(ours, axis=-1), 1.0, atol=1e-12)


def test_slerp_two_keys_many_t(keys):
    q = keys.as_quat(scalar_first=True)[:2]
    t = np.linspace(0.0, 1.0, 101)
    ours = I.slerp(q[0], q[1], t)
    assert ours.shape == (101, 4)
    expected = Slerp([0.0, 1.0], keys[:2])(t).as_quat(scalar_first=True)
    assert _same_up_to_sign(ours, expected, 1e-12)


def test_slerp_long_arc_is_the_classic_formula():
    q0 = Q.from_axis_angle([0, 0, 1], 0.3)
    q1 = -Q.from_axis_angle([1, 1, 0], 1.1)  # dot < 0: the keyed arc is the long one
    assert Q.dot(q0, q1) < 0
    t = np.linspace(0.0, 1.0, 21)
    omega = np.arccos(Q.dot(q0, q1))
    classic = (np.sin((1 - t) * omega)[:, None] * q0 + np.sin(t * omega)[:, None] * q1) / np.sin(omega)
    assert np.allclose(I.slerp(q0, q1, t, shortest=False), classic, atol=1e-12)
    # The default takes the other (shorter) arc: a different path with the same ends up to sign.
    short = I.slerp(q0, q1, t)
    assert _same_up_to_sign(short[[0, -1]], classic[[0, -1]], 1e-12)
    assert np.max(Q.angle_between(short, classic)) > 1.0


def test_slerp_degenerate_arcs():
    q = Q.from_axis_angle([0.2, 0.3, 0.9], 0.7)
    t = np.linspace(-0.5, 1.5, 9)
    assert np.allclose(I.slerp(q, q, t), q, atol=1e-15)
    # Below the threshold nlerp is used; it is still unit and between the keys.
    near = Q.normalize(q + [0, 1e-9, 0, 0])
    mid = I.slerp(q, near, 0.5)
    assert np.isclose(np.linalg.norm(mid), 1.0) and np.allclose(mid, Q.normalize(q + near))
    # q1 = −q0 with shortest=False: a full turn about an arbitrary (fixed) axis, unit throughout.
    full = I.slerp(q, -q, np.linspace(0, 1, 11), shortest=False)
    assert np.allclose(np.linalg.norm(full, axis=-1), 1.0, atol=1e-12)
    assert np.allclose(full[-1], -q, atol=1e-12)
    assert np.isclose(Q.angle_between(q, full[5]), np.pi)


def test_nlerp_follows_slerps_arc_at_varying_speed(keys):
    q = keys.as_quat(scalar_first=True)[:2]
    t = np.linspace(0.0, 1.0, 201)
    n = I.nlerp(q[0], q[1], t)
    s = I.slerp(q[0], q[1], t)
    assert np.allclose(np.linalg.norm(n, axis=-1), 1.0)
    assert _same_up_to_sign(n[[0, -1]], q, 1e-12)
    # Same great circle: every nlerp point is a slerp point at some other parameter.
    omega = np.arccos(abs(Q.dot(q[0], q[1])))
    along = np.arctan2(np.abs(Q.dot(n, s[-1] - np.cos(omega) * s[0])) / np.sin(omega), np.abs(Q.dot(n, s[0])))
    assert _same_up_to_sign(n, I.slerp(q[0], q[1], along / omega), 1e-12)
    speed = I.angular_speed(n, t)
    assert speed.max() / speed.min() > 1.0 + omega ** 2 / 4  # faster in the middle


def test_squad_control_points_match_shoemake_formula(keys):
    q = Q.align_hemisphere(keys.as_quat(scalar_first=True)[:6])
    ours = I.squad_control_points(q)
    r = Rotation.from_quat(q, scalar_first=True)
    for i in range(1, 5):
        # log(q_i⁻¹ q_j) is half the rotation vector of r_i⁻¹ r_j, so exp(−(L+M)/4) turns by −(rv+rv')/4.
        to_next = (r[i].inv() * r[i + 1]).as_rotvec()
        to_prev = (r[i].inv() * r[i - 1]).as_rotvec()
        expected = r[i] * Rotation.from_rotvec(-(to_next + to_prev) / 4.0)
        assert _same_up_to_sign(ours[i], expected.as_quat(scalar_first=True), 1e-12)
    assert np.allclose(ours[[0, -1]], q[[0, -1]], atol=1e-15)


def _velocity_jumps(quats_fn, n_keys, h=1e-6):
    """|ω(key⁺) − ω(key⁻)| at each interior key from one-sided finite differences."""
    jumps = []
    for i in range(1, n_keys - 1):
        before = quats_fn(i - 1, np.array([1.0 - h, 1.0]))
        after = quats_fn(i, np.array([0.0, h]))
        w_in = I.angular_velocity(before, [0.0, h])[0]
        w_out = I.angular_velocity(after, [0.0, h])[0]
        jumps.append(np.linalg.norm(w_in - w_out) / max(np.linalg.norm(w_in), 1e-12))
    return np.array(jumps)


def test_squad_is_c1_at_keys_and_piecewise_slerp_is_not(keys):
    q = Q.align_hemisphere(keys.as_quat(scalar_first=True)[:6])
    s = I.squad_control_points(q)
    t = np.linspace(0.0, 1.0, 11)
    for i in range(5):
        path = I.squad(q[i], q[i + 1], s[i], s[i + 1], t)
        assert _same_up_to_sign(path[[0, -1]], q[i:i + 2], 1e-12)  # passes through its keys
    squad_jumps = _velocity_jumps(lambda i, u: I.squad(q[i], q[i + 1], s[i], s[i + 1], u), 6)
    slerp_jumps = _velocity_jumps(lambda i, u: I.slerp(q[i], q[i + 1], u), 6)
    assert np.all(squad_jumps < 1e-4)
    assert np.all(slerp_jumps > 1e-2)


def test_squad_between_wrappers(keys):
    q = Q.align_hemisphere(keys.as_quat(scalar_first=True)[:4])
    t = np.linspace(0, 1, 9)
    assert np.allclose(I.squad_between(q[1], q[2], t), I.slerp(q[1], q[2], t, shortest=False), atol=1e-12)
    s = I.squad_control_points(q)
    assert np.allclose(I.squad_between(q[1], q[2], t, q_before=q[0], q_after=q[3]),
                       I.squad(q[1], q[2], s[1], s[2], t), atol=1e-12)


def test_euler_lerp_is_per_angle_lerp():
    e0, e1 = np.array([0.3, -1.2, 2.9]), np.array([-2.8, 0.4, -0.1])
    q0, q1 = (Rotation.from_euler("ZYX", e).as_quat(scalar_first=True) for e in (e0, e1))
    t = np.linspace(0, 1, 7)
    expected = Rotation.from_euler("ZYX", e0 + t[:, None] * (e1 - e0)).as_quat(scalar_first=True)
    assert _same_up_to_sign(I.euler_lerp(q0, q1, t, "ZYX"), expected, 1e-12)


def test_matrix_lerp_leaves_the_rotation_group():
    r0 = np.eye(3)
    r1 = matrix_from_euler([0.0, 0.0, np.pi], "xyz")
    r_t, err, det = I.matrix_lerp(r0, r1, np.array([0.0, 0.5, 1.0]))
    assert np.allclose(r_t[1], np.diag([0.0, 0.0, 1.0]))
    assert np.allclose(err, [0.0, np.sqrt(2.0), 0.0]) and np.allclose(det, [1.0, 0.0, 1.0])
    # A quarter turn: the midpoint is a rotation scaled by cos 45°.
    _, err, det = I.matrix_lerp(r0, matrix_from_euler([0.0, 0.0, np.pi / 2], "xyz"), 0.5)
    assert np.isclose(det, 0.5) and np.isclose(err, np.sqrt(2.0) * 0.5)


def test_matrix_decompose_lerp_recomposes_lerped_angles():
    e0, e1 = np.array([0.1, 0.2, 0.3]), np.array([1.0, 2.5, -2.0])
    r0, r1 = (Rotation.from_euler("XZX", e).as_matrix() for e in (e0, e1))
    t = np.linspace(0, 1, 5)
    expected = Rotation.from_euler("XZX", e0 + t[:, None] * (e1 - e0)).as_matrix()
    assert np.allclose(I.matrix_decompose_lerp(r0, r1, t, "XZX"), expected, atol=1e-12)


def test_angular_velocity_closed_form_and_slerp_constant_speed(keys):
    t = np.linspace(0.0, 2.0, 401)
    axis = np.array([0.0, 0.6, 0.8])
    path = Q.from_axis_angle(axis, 1.5 * t)  # constant 1.5 rad/s about the axis
    omega = I.angular_velocity(path, t)
    assert np.allclose(omega, 1.5 * axis, atol=1e-9)
    q = keys.as_quat(scalar_first=True)[:2]
    speed = I.angular_speed(I.slerp(q[0], q[1], t / 2.0), t)
    assert (speed.max() - speed.min()) / speed.mean() < 1e-6
    with pytest.raises(ValueError, match="times_s"):
        I.angular_velocity(path, t[:-1])


def test_schemes_agree_at_the_keys(keys):
    q = keys.as_quat(scalar_first=True)[:2]
    ends = np.array([0.0, 1.0])
    r = Q.to_matrix(q)
    assert _same_up_to_sign(I.euler_lerp(q[0], q[1], ends, "yzy"), q, 1e-12)
    assert np.allclose(I.matrix_lerp(r[0], r[1], ends)[0], r)
    assert np.allclose(I.matrix_decompose_lerp(r[0], r[1], ends, "YZX"), r, atol=1e-12)
    assert _same_up_to_sign(I.nlerp(q[0], q[1], ends), q, 1e-12)
    assert _same_up_to_sign(quat_from_euler(np.zeros(3), "XYZ"), np.array([1.0, 0, 0, 0]), 0.0)
