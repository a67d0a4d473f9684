"""The lab's six schemes against scipy and closed forms, on the presets and on random pairs."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from animeditor.core.rotation import quaternion as Q
from animeditor.core.rotation.gimbal import lock_distance_rad
from animeditor.core.rotation.interpolation_compare import PRESETS, SCHEMES, compare_interpolations

PAIRS = Rotation.random(8, random_state=31)


def _preset(name):
    return next(p for p in PRESETS if p.name == name)


def _same_rotation(a, b, tol):
    return np.max(Q.angle_between(a, b)) <= tol


@pytest.mark.parametrize("i", range(4))
def test_slerp_and_euler_lerp_match_scipy(i):
    r0, r1 = PAIRS[2 * i], PAIRS[2 * i + 1]
    q0, q1 = r0.as_quat(scalar_first=True), r1.as_quat(scalar_first=True)
    for order in ("XYZ", "zxz", "yxz"):
        c = compare_interpolations(q0, q1, order, samples=41)
        assert [p.name for p in c.paths] == list(SCHEMES)
        t = c.path("slerp").t
        expected = Slerp([0.0, 1.0], Rotation.concatenate([r0, r1]))(t).as_quat(scalar_first=True)
        assert _same_rotation(c.path("slerp").quaternions, expected, 1e-9)
        e0, e1 = r0.as_euler(order), r1.as_euler(order)
        lerped = Rotation.from_euler(order, e0[None] + (e1 - e0)[None] * t[:, None]).as_quat(scalar_first=True)
        assert _same_rotation(c.path("euler_lerp").quaternions, lerped, 1e-9)
        assert _same_rotation(c.path("matrix_decompose_lerp").quaternions, lerped, 1e-9)
        assert np.isclose(c.geodesic_rad, (r0.inv() * r1).magnitude())


def test_slerp_is_flat_and_euler_lerp_is_not_on_the_gimbal_preset():
    p = _preset("Near gimbal lock")
    q0, q1, before, after = p.quaternions()
    assert lock_distance_rad(q1, p.order) < np.radians(3.0)  # it really is next to the lock
    c = compare_interpolations(q0, q1, p.order, q_before=before, q_after=after)
    slerp, euler = c.path("slerp"), c.path("euler_lerp")
    assert slerp.speed_spread < 1e-6
    assert np.allclose(slerp.angular_speed, c.geodesic_rad, rtol=1e-6)  # rad per unit t = the arc
    assert euler.speed_spread > 0.5
    assert euler.path_angle_rad > 1.5 * c.geodesic_rad  # the detour
    assert np.isclose(slerp.path_angle_rad, c.geodesic_rad, rtol=1e-9)
    # nlerp: the same arc, so the same total angle, but not at constant speed.
    nlerp = c.path("nlerp")
    assert np.isclose(nlerp.path_angle_rad, c.geodesic_rad, rtol=1e-9) and nlerp.speed_spread > 0.01
    # squad through neighbours leaves the arc but keeps its ends.
    squad = c.path("squad")
    assert _same_rotation(squad.quaternions[[0, -1]], np.stack([q0, q1]), 1e-12)
    assert squad.speed_spread > 0.05


def test_matrix_lerp_shrinks_by_the_closed_form_on_the_half_turn():
    p = _preset("Half turn")
    q0, q1, _, _ = p.quaternions()
    c = compare_interpolations(q0, q1, p.order, samples=101)
    m = c.path("matrix_lerp")
    r0 = Rotation.from_quat(q0, scalar_first=True).as_matrix()
    r1 = Rotation.from_quat(q1, scalar_first=True).as_matrix()
    assert np.allclose(m.matrices, (1 - m.t)[:, None, None] * r0 + m.t[:, None, None] * r1, atol=1e-14)
    # Halfway between I and a turn by θ about Y the matrix is (I + R_y(θ)) / 2, of determinant cos²(θ/2).
    theta = np.radians(170.0)
    assert np.isclose(m.determinant[50], np.cos(theta / 2) ** 2, atol=1e-12)
    assert m.orthonormality_error[50] > 1.0 and m.orthonormality_error[0] < 1e-12
    tips = m.tip_traces([[0, 0, -1], [0, 1, 0]])
    assert tips.shape == (2, 101, 3)
    assert np.min(np.linalg.norm(tips[0], axis=-1)) < 0.2  # the forward tip falls deep inside the sphere
    slerp_tips = c.path("slerp").tip_traces([[0, 0, -1], [0, 1, 0]])
    assert np.allclose(np.linalg.norm(slerp_tips, axis=-1), 1.0, atol=1e-12)
    # Its rotation part still turns from start to end.
    assert _same_rotation(m.quaternions[[0, -1]], np.stack([q0, q1]), 1e-9)


def test_squad_without_neighbours_is_slerp_and_bad_input_is_refused():
    q0, q1 = PAIRS[0].as_quat(scalar_first=True), PAIRS[1].as_quat(scalar_first=True)
    c = compare_interpolations(q0, -q1, "XYZ", samples=21)
    assert _same_rotation(c.path("squad").quaternions, c.path("slerp").quaternions, 1e-9)
    with pytest.raises(ValueError, match="Euler order"):
        compare_interpolations(q0, q1, "XYX_", samples=21)
    with pytest.raises(ValueError, match="samples"):
        compare_interpolations(q0, q1, "XYZ", samples=2)
    with pytest.raises(KeyError, match="expected one of"):
        c.path("bogus")


def test_every_preset_runs_and_all_but_matrix_lerp_stay_rotations():
    for p in PRESETS:
        q0, q1, before, after = p.quaternions()
        c = compare_interpolations(q0, q1, p.order, q_before=before, q_after=after)
        for path in c.paths:
            assert path.matrices.shape == (121, 3, 3) and path.angular_speed.shape == (120,)
            if path.name != "matrix_lerp":
                assert np.max(path.orthonormality_error) < 1e-9
                assert np.allclose(path.determinant, 1.0)
