"""The quaternion key-track sampler against scipy's Slerp and the two-key interpolation functions."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from animeditor.core.rotation import quaternion as Q
from animeditor.core.rotation import interpolation as I
from animeditor.core.rotation.quaternion_keys import (
    QUAT_CONSTANT, QUAT_NLERP, QUAT_SLERP, QUAT_SQUAD, sample_quaternion_keys,
)


def _same_up_to_sign(a, b, tol):
    signs = np.where(np.sum(a * b, axis=-1) < 0.0, -1.0, 1.0)[..., None]
    return np.max(np.abs(a - b * signs)) <= tol


@pytest.fixture(scope="module")
def track():
    rng = np.random.default_rng(4)
    n = 200
    times = np.cumsum(rng.uniform(0.1, 2.0, n))
    rotations = Rotation.random(n, random_state=5)
    q = rotations.as_quat(scalar_first=True) * rng.choice([-1.0, 1.0], size=(n, 1))
    return times, q, rotations


def test_slerp_track_matches_scipy(track):
    times, q, rotations = track
    t = np.random.default_rng(6).uniform(times[0], times[-1], 20_000)
    t = np.concatenate([t, times])  # exactly at every key too
    ours = sample_quaternion_keys(times, q, np.full(len(times), QUAT_SLERP, np.int8), t)
    expected = Slerp(times, rotations)(t).as_quat(scalar_first=True)
    # Compare rotations: scipy's local parameter (t − t_i)/Δt rounds like ours, not identically.
    assert np.max(Q.angle_between(ours, expected)) <= 1e-12
    assert np.allclose(np.linalg.norm(ours, axis=-1), 1.0, atol=1e-12)


def test_clamped_outside_and_unsorted_shaped_t(track):
    times, q, _ = track
    codes = np.full(len(times), QUAT_SLERP, np.int8)
    t = np.array([[times[0] - 5.0, times[-1] + 3.0], [times[-1], times[0]]])
    ours = sample_quaternion_keys(times, q, codes, t)
    assert ours.shape == (2, 2, 4)
    aligned = Q.align_hemisphere(q)
    assert np.allclose(ours[0, 0], aligned[0]) and np.allclose(ours[1, 1], aligned[0])
    assert np.allclose(ours[0, 1], aligned[-1]) and np.allclose(ours[1, 0], aligned[-1])
    rng = np.random.default_rng(1)
    shuffled = rng.uniform(times[0], times[-1], 500)
    order = np.argsort(shuffled)
    assert np.array_equal(sample_quaternion_keys(times, q, codes, shuffled)[order],
                          sample_quaternion_keys(times, q, codes, shuffled[order]))


def test_each_code_matches_its_two_key_function(track):
    times, q, _ = track
    n = 12
    times, q = times[:n], Q.align_hemisphere(q[:n])
    codes = np.array([QUAT_CONSTANT, QUAT_SLERP, QUAT_NLERP, QUAT_SQUAD] * 3, dtype=np.int8)
    s = I.squad_control_points(q, times)
    u = np.linspace(0.0, 1.0, 9, endpoint=False)
    for i in range(n - 1):
        t = times[i] + u * (times[i + 1] - times[i])
        ours = sample_quaternion_keys(times, q, codes, t)
        if codes[i] == QUAT_CONSTANT:
            expected = np.broadcast_to(q[i], ours.shape)
        elif codes[i] == QUAT_SLERP:
            expected = I.slerp(q[i], q[i + 1], u)
        elif codes[i] == QUAT_NLERP:
            expected = I.nlerp(q[i], q[i + 1], u)
        else:
            expected = I.squad(q[i], q[i + 1], s[i], s[i + 1], u)
        assert np.allclose(ours, expected, atol=1e-12), f"segment {i} code {codes[i]}"


def test_constant_holds_until_the_next_key():
    times = np.array([0.0, 1.0, 2.0])
    q = Rotation.random(3, random_state=2).as_quat(scalar_first=True)
    out = sample_quaternion_keys(times, q, np.zeros(3, np.int8), [0.0, 0.999, 1.0, 1.5, 2.0, 9.0],
                                 shortest=False)
    assert np.array_equal(out, Q.normalize(q)[[0, 0, 1, 1, 2, 2]])


def test_shortest_false_follows_the_keyed_arc():
    q0 = Q.from_axis_angle([0, 0, 1], 0.0)
    q1 = -Q.from_axis_angle([0, 0, 1], 0.5)  # same rotation as +0.5 rad, keyed on the far side
    times = np.array([0.0, 1.0])
    t = np.linspace(0.0, 1.0, 101)
    codes = np.array([QUAT_SLERP, QUAT_SLERP], np.int8)
    short = sample_quaternion_keys(times, [q0, q1], codes, t)
    long = sample_quaternion_keys(times, [q0, q1], codes, t, shortest=False)
    # Total turn: 0.5 rad the short way, 2π − 0.5 the long way.
    assert np.isclose(np.sum(I.angular_speed(short, t) * np.diff(t)), 0.5)
    assert np.isclose(np.sum(I.angular_speed(long, t) * np.diff(t)), 2 * np.pi - 0.5)
    assert np.allclose(long, I.slerp(q0, q1, t, shortest=False), atol=1e-12)


def test_squad_track_is_c1_with_uneven_key_times():
    rng = np.random.default_rng(12)
    times = np.cumsum(rng.uniform(0.3, 3.0, 7))
    q = Rotation.random(7, random_state=13).as_quat(scalar_first=True)
    h = 1e-6
    for code, expect_smooth in ((QUAT_SQUAD, True), (QUAT_SLERP, False)):
        codes = np.full(7, code, np.int8)
        for i in range(1, 6):
            t = times[i] + np.array([-h, 0.0, h])
            path = sample_quaternion_keys(times, q, codes, t)
            w_in, w_out = I.angular_velocity(path, t)
            jump = np.linalg.norm(w_in - w_out) / np.linalg.norm(w_in)
            assert (jump < 1e-4) if expect_smooth else (jump > 1e-2), (code, i, jump)
        at_keys = sample_quaternion_keys(times, q, codes, times)
        assert _same_up_to_sign(at_keys, Q.normalize(q), 1e-12)


def test_tiny_segments_and_single_key():
    q = Q.from_axis_angle([1, 2, 3], 0.4)
    times = np.array([0.0, 1.0, 2.0])
    keys = np.stack([q, q, Q.normalize(q + [0, 0, 1e-10, 0])])
    out = sample_quaternion_keys(times, keys, np.ones(3, np.int8), np.linspace(-1, 3, 41))
    assert np.all(np.isfinite(out)) and np.allclose(out, q, atol=1e-9)
    single = sample_quaternion_keys([0.5], [q], [QUAT_SQUAD], [0.0, 0.5, 7.0])
    assert np.allclose(single, q)


def test_invalid_keys_raise():
    q = np.tile([1.0, 0, 0, 0], (3, 1))
    codes = np.ones(3, np.int8)
    with pytest.raises(ValueError, match="strictly increasing"):
        sample_quaternion_keys([0.0, 1.0, 1.0], q, codes, [0.5])
    with pytest.raises(ValueError, match=r"\(3, 4\)"):
        sample_quaternion_keys([0.0, 1.0, 2.0], q[:2], codes, [0.5])
    with pytest.raises(ValueError, match="0..3"):
        sample_quaternion_keys([0.0, 1.0, 2.0], q, np.array([0, 1, 7], np.int8), [0.5])
    with pytest.raises(ValueError, match="integer"):
        sample_quaternion_keys([0.0, 1.0, 2.0], q, np.array([0.0, 1.0, 1.0]), [0.5])
