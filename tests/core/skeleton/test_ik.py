"""IK solvers on points: targets reached, lengths kept, poles and bend directions obeyed, no flips along
a moving target, cone limits kept, and bone swings that carry the old directions onto the new ones."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from animeditor.core.rotation import quaternion as Q
from animeditor.core.skeleton.ik import any_perpendicular, fabrik, swing_rotations, two_bone_ik

STEPS = 240                       # samples of the target's circle
TURN_BOUND = 10 * 2 * np.pi / STEPS   # largest joint-direction turn allowed per step


def _unit(v):
    return v / np.linalg.norm(v)


def _random_direction(rng):
    return _unit(rng.normal(size=3))


def _random_chain(rng, n):
    root = rng.uniform(-3, 3, 3)
    lengths = rng.uniform(0.3, 2.0, n)
    steps = np.array([length * _random_direction(rng) for length in lengths])
    return np.vstack([root, root + np.cumsum(steps, axis=0)]), lengths


def _reachable_target(rng, root, lengths, margin=0.02):
    total = lengths.sum()
    nearest = max(0.0, 2 * lengths.max() - total)
    radius = nearest + (total - nearest) * rng.uniform(margin, 1 - margin)
    return root + radius * _random_direction(rng)


def _bone_lengths(points):
    return np.linalg.norm(np.diff(points, axis=0), axis=1)


def _perp(v, axis):
    axis = _unit(axis)
    return v - np.dot(v, axis) * axis


def _angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))


def _largest_turn(chains):
    """Largest angle any bone's direction turns between consecutive chains (m, n+1, 3)."""
    dirs = np.diff(chains, axis=1)
    return max(_angle(a, b) for k in range(len(dirs) - 1) for a, b in zip(dirs[k], dirs[k + 1]))


def _circle(centre, radius, normal_axis_a, normal_axis_b):
    t = np.linspace(0.0, 2 * np.pi, STEPS + 1)
    return centre + radius * (np.cos(t)[:, None] * normal_axis_a + np.sin(t)[:, None] * normal_axis_b)


# ------------------------------------------------------------------ two-bone IK

coordinate = st.floats(-4.0, 4.0, allow_nan=False)
point = st.tuples(coordinate, coordinate, coordinate).map(np.array)


@settings(max_examples=300, deadline=None)
@given(point, point, point, point, st.floats(0.0, 1.0))
def test_two_bone_reaches_reachable_targets_and_keeps_lengths(root, mid, end, direction, fraction):
    l1, l2 = np.linalg.norm(mid - root), np.linalg.norm(end - mid)
    if min(l1, l2) < 1e-3 or np.linalg.norm(direction) < 1e-3:
        return
    reach = abs(l1 - l2) + fraction * (l1 + l2 - abs(l1 - l2))
    target = root + reach * _unit(direction)
    new_mid, new_end = two_bone_ik(root, mid, end, target)
    scale = l1 + l2
    assert np.linalg.norm(new_end - target) <= 1e-9 * scale
    assert abs(np.linalg.norm(new_mid - root) - l1) <= 1e-9 * scale
    assert abs(np.linalg.norm(new_end - new_mid) - l2) <= 1e-9 * scale


def test_two_bone_unreachable_target_gives_the_straight_chain_pointing_at_it():
    rng = np.random.default_rng(1)
    for _ in range(200):
        (root, mid, end), (l1, l2) = _random_chain(rng, 2)
        u = _random_direction(rng)
        target = root + (l1 + l2) * rng.uniform(1.001, 5.0) * u
        new_mid, new_end = two_bone_ik(root, mid, end, target, pole=rng.normal(size=3))
        np.testing.assert_allclose(new_mid, root + l1 * u, rtol=0, atol=1e-9)
        np.testing.assert_allclose(new_end, root + (l1 + l2) * u, rtol=0, atol=1e-9)


def test_two_bone_too_close_target_gives_the_chain_folded_pointing_at_it():
    rng = np.random.default_rng(2)
    for _ in range(200):
        (root, mid, end), (l1, l2) = _random_chain(rng, 2)
        u = _random_direction(rng)
        target = root + abs(l1 - l2) * rng.uniform(0.01, 0.99) * u
        new_mid, new_end = two_bone_ik(root, mid, end, target)
        np.testing.assert_allclose(new_end, root + abs(l1 - l2) * u, rtol=0, atol=1e-9)
        np.testing.assert_allclose(new_mid, root + np.sign(l1 - l2) * l1 * u, rtol=0, atol=1e-9)


def test_two_bone_puts_the_mid_joint_in_the_pole_plane_on_the_pole_side():
    rng = np.random.default_rng(3)
    for _ in range(300):
        (root, mid, end), lengths = _random_chain(rng, 2)
        target = _reachable_target(rng, root, lengths)
        pole = root + rng.uniform(-5, 5, 3)
        new_mid, _ = two_bone_ik(root, mid, end, target, pole=pole)
        axis = target - root
        normal = _unit(np.cross(axis, pole - root))
        assert abs(np.dot(new_mid - root, normal)) <= 1e-9 * lengths.sum()
        assert np.dot(_perp(new_mid - root, axis), _perp(pole - root, axis)) > 0.0


def test_pole_angle_turns_the_bend_plane_about_root_to_target_right_handed():
    root, mid, end = np.zeros(3), np.array([0.0, 1.0, 0.0]), np.array([0.0, 2.0, 0.0])
    target, pole = np.array([1.5, 0.0, 0.0]), np.array([0.0, 3.0, 0.0])
    mid_0, _ = two_bone_ik(root, mid, end, target, pole=pole)
    assert mid_0[1] > 0.0 and abs(mid_0[2]) < 1e-12        # towards the pole (+Y)
    mid_90, end_90 = two_bone_ik(root, mid, end, target, pole=pole, pole_angle=np.pi / 2)
    assert mid_90[2] > 0.0 and abs(mid_90[1]) < 1e-12      # +X × +Y = +Z
    np.testing.assert_allclose(end_90, target, rtol=0, atol=1e-12)
    rng = np.random.default_rng(4)
    for _ in range(200):
        (root, mid, end), lengths = _random_chain(rng, 2)
        target = _reachable_target(rng, root, lengths)
        pole, angle = root + rng.uniform(-5, 5, 3), rng.uniform(-np.pi, np.pi)
        u = _unit(target - root)
        base = _unit(_perp(two_bone_ik(root, mid, end, target, pole=pole)[0] - root, u))
        turned = _unit(_perp(two_bone_ik(root, mid, end, target, pole=pole, pole_angle=angle)[0] - root, u))
        expected = np.cos(angle) * base + np.sin(angle) * np.cross(u, base)
        np.testing.assert_allclose(turned, expected, rtol=0, atol=1e-8)


def test_two_bone_bends_towards_bend_direction_without_a_pole():
    rng = np.random.default_rng(5)
    for _ in range(200):
        (root, mid, end), lengths = _random_chain(rng, 2)
        target = _reachable_target(rng, root, lengths)
        bend = rng.normal(size=3)
        new_mid, new_end = two_bone_ik(root, mid, end, target, bend_direction=bend)
        u = target - root
        np.testing.assert_allclose(_unit(_perp(new_mid - root, u)), _unit(_perp(bend, u)), rtol=0, atol=1e-8)
        np.testing.assert_allclose(new_end, target, rtol=0, atol=1e-9)
    # a pole wins over the bend direction
    new_mid, _ = two_bone_ik(np.zeros(3), [0, 1, 0], [0, 2, 0], [1.5, 0, 0], pole=[0, 0, -4],
                             bend_direction=[0, 1, 0])
    assert new_mid[2] < 0.0 and abs(new_mid[1]) < 1e-12


def test_two_bone_without_pole_keeps_the_hinge_axis_as_near_as_it_can():
    rng = np.random.default_rng(6)
    for _ in range(200):
        (root, mid, end), lengths = _random_chain(rng, 2)
        target = _reachable_target(rng, root, lengths)
        new_mid, new_end = two_bone_ik(root, mid, end, target)
        old_hinge = np.cross(mid - root, end - mid)
        new_hinge = np.cross(new_mid - root, new_end - new_mid)
        # the new bend plane contains root→target; its normal is the old one made perpendicular to that
        np.testing.assert_allclose(_unit(new_hinge), _unit(_perp(old_hinge, target - root)), rtol=0, atol=1e-7)
    # a target in the current plane leaves the plane alone
    new_mid, _ = two_bone_ik(np.zeros(3), [0.6, 0.8, 0], [1.6, 0.8, 0], [0.3, 1.5, 0])
    assert abs(new_mid[2]) < 1e-12


def test_two_bone_straight_chain_without_pole_is_deterministic_and_reaches():
    root, mid, end = np.zeros(3), np.array([0.0, 1.0, 0.0]), np.array([0.0, 2.0, 0.0])
    for target in ([0.0, 1.2, 0.0], [0.5, 1.0, 0.3], [0.0, 0.0, 0.0]):
        a = two_bone_ik(root, mid, end, target)
        b = two_bone_ik(root, mid, end, target)
        np.testing.assert_array_equal(a[0], b[0])
        assert abs(np.linalg.norm(a[0]) - 1.0) < 1e-12 and abs(np.linalg.norm(a[1] - a[0]) - 1.0) < 1e-12
        np.testing.assert_allclose(a[1], target, rtol=0, atol=1e-12)


@pytest.mark.parametrize("how", ["pole", "bend_direction", "current_plane"])
def test_two_bone_moving_target_never_flips(how):
    root, mid, end = np.zeros(3), np.array([0.3, 0.9, 0.2]), np.array([1.1, 1.4, 0.0])
    # a circle inside the reach, which stays off the root→pole line and off the hinge axis
    targets = _circle(np.array([0.9, 0.8, 0.0]), 0.5, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    options = {"pole": {"pole": [0.0, 0.0, 3.0]}, "bend_direction": {"bend_direction": [0.0, 0.0, -1.0]},
               "current_plane": {}}[how]
    chains = []
    for t in targets:
        new_mid, new_end = two_bone_ik(root, mid, end, t, **options)
        np.testing.assert_allclose(new_end, t, rtol=0, atol=1e-12)
        chains.append([root, new_mid, new_end])
    assert _largest_turn(np.array(chains)) <= TURN_BOUND


def test_the_flip_measure_sees_a_target_crossing_the_pole_line():
    # the measure above can fail: a target crossing the root→pole line flips the knee
    root, mid, end = np.zeros(3), np.array([0.0, 1.0, 0.0]), np.array([0.0, 2.0, 0.0])
    targets = _circle(np.array([0.0, 0.0, 0.0]), 1.2, np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]))
    chains = [[root, *two_bone_ik(root, mid, end, t, pole=[0.0, 0.0, 3.0])] for t in targets]
    assert _largest_turn(np.array(chains)) > 4 * TURN_BOUND


# ------------------------------------------------------------------ FABRIK

@pytest.mark.parametrize("n", [1, 2, 3, 5, 8])
def test_fabrik_reaches_reachable_targets_and_keeps_lengths(n):
    rng = np.random.default_rng(10 + n)
    for _ in range(60):
        points, lengths = _random_chain(rng, n)
        target = _reachable_target(rng, points[0], lengths)
        # FABRIK converges slowly for targets near the reach limits: 32 iterations get within 1e-2 of
        # the chain length there (1e-9 elsewhere), 300 within 1e-6 everywhere
        new = fabrik(points, target, iterations=300)
        np.testing.assert_array_equal(new[0], points[0])
        assert np.linalg.norm(new[-1] - target) <= 1e-6 * lengths.sum()
        assert np.linalg.norm(fabrik(points, target)[-1] - target) <= 1e-2 * lengths.sum()
        np.testing.assert_allclose(_bone_lengths(new), lengths, rtol=0, atol=1e-9)


@pytest.mark.parametrize("n", [1, 2, 4])
def test_fabrik_unreachable_target_gives_the_straight_chain_pointing_at_it(n):
    rng = np.random.default_rng(20 + n)
    for _ in range(50):
        points, lengths = _random_chain(rng, n)
        u = _random_direction(rng)
        new = fabrik(points, points[0] + lengths.sum() * rng.uniform(1.001, 4.0) * u)
        expected = points[0] + np.concatenate([[0.0], np.cumsum(lengths)])[:, None] * u
        np.testing.assert_allclose(new, expected, rtol=0, atol=1e-9)


def test_fabrik_two_bones_with_a_pole_agrees_with_the_analytic_solver():
    rng = np.random.default_rng(30)
    for _ in range(100):
        points, lengths = _random_chain(rng, 2)
        target = _reachable_target(rng, points[0], lengths, margin=0.1)
        pole = points[0] + rng.uniform(-5, 5, 3)
        if np.linalg.norm(np.cross(_unit(pole - points[0]), _unit(target - points[0]))) < 0.2:
            continue  # a pole nearly on the root→target line decides nothing
        new = fabrik(points, target, pole=pole, iterations=300)
        analytic_mid, _ = two_bone_ik(*points, target, pole=pole)
        np.testing.assert_allclose(new[1], analytic_mid, rtol=0, atol=1e-4)


def test_fabrik_pole_bends_the_chain_towards_the_pole():
    points = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 2.0, 0.0], [0.0, 3.0, 0.0]])
    target = np.array([1.0, 1.5, 0.0])
    for side in (1.0, -1.0):
        new = fabrik(points, target, pole=[0.5, 1.0, 4.0 * side], iterations=300)
        assert np.linalg.norm(new[-1] - target) <= 1e-6
        assert np.all(side * new[1:3, 2] > 0.1)
        np.testing.assert_allclose(_bone_lengths(new), 1.0, rtol=0, atol=1e-9)
    # random chains: inner joints end up on the pole's side of the line through their neighbours in
    # nearly every case (the pole step is sequential, so a joint can be pushed off it again)
    rng = np.random.default_rng(31)
    on_side = []
    for _ in range(100):
        points, lengths = _random_chain(rng, 4)
        target = _reachable_target(rng, points[0], lengths, margin=0.1)
        pole = points[0] + rng.uniform(-6, 6, 3)
        new = fabrik(points, target, pole=pole, iterations=300)
        assert np.linalg.norm(new[-1] - target) <= 1e-6 * lengths.sum()
        lines = [new[j + 1] - new[j - 1] for j in range(1, 4)]
        on_side.append(all(np.dot(_perp(new[j] - new[j - 1], line), _perp(pole - new[j - 1], line)) >= -1e-6
                           for j, line in zip(range(1, 4), lines)))
    assert np.mean(on_side) >= 0.9


@pytest.mark.parametrize("pole", [None, [0.0, 0.0, 4.0]])
def test_fabrik_moving_target_never_flips(pole):
    points = np.array([[0.0, 0.0, 0.0], [0.2, 0.8, 0.1], [0.7, 1.4, 0.1], [1.4, 1.5, 0.0]])
    targets = _circle(np.array([1.0, 0.9, 0.0]), 0.6, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    chains = []
    for t in targets:
        new = fabrik(points, t, pole=pole, iterations=300)  # the chain folds here: FABRIK converges slowly
        assert np.linalg.norm(new[-1] - t) <= 1e-4
        chains.append(new)
    assert _largest_turn(np.array(chains)) <= TURN_BOUND


def test_fabrik_keeps_every_bone_in_its_cone():
    rng = np.random.default_rng(40)
    bound_somewhere = False
    for _ in range(100):
        points, lengths = _random_chain(rng, 4)
        limits = rng.uniform(0.1, 0.8, 4)
        target = points[0] + lengths.sum() * rng.uniform(0.2, 1.3) * _random_direction(rng)
        new = fabrik(points, target, max_angles=limits)
        np.testing.assert_array_equal(new[0], points[0])
        np.testing.assert_allclose(_bone_lengths(new), lengths, rtol=0, atol=1e-9)
        dirs, parents = np.diff(new, axis=0), np.vstack([points[1] - points[0], np.diff(new, axis=0)[:-1]])
        angles = np.array([_angle(d, p) for d, p in zip(dirs, parents)])
        assert np.all(angles <= limits + 1e-9)
        free = fabrik(points, target)
        free_dirs = np.diff(free, axis=0)
        free_parents = np.vstack([points[1] - points[0], free_dirs[:-1]])
        bound_somewhere |= any(_angle(d, p) > lim for d, p, lim in zip(free_dirs, free_parents, limits))
    assert bound_somewhere  # the limits did change some answers


def test_fabrik_zero_cones_keep_the_chain_straight_along_its_first_bone():
    points = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0]])
    new = fabrik(points, [2.0, 0.0, 0.0], max_angles=[0.0, 0.0, 0.0])
    np.testing.assert_allclose(new, [[0, 0, 0], [0, 1, 0], [0, 2, 0], [0, 3, 0]], rtol=0, atol=1e-12)
    # None entries are unlimited
    free = fabrik(points, [1.0, 1.5, 0.0], max_angles=[0.0, None, None])
    np.testing.assert_allclose(free[1], [0.0, 1.0, 0.0], rtol=0, atol=1e-12)
    assert np.linalg.norm(free[-1] - [1.0, 1.5, 0.0]) < 1e-6


def test_fabrik_starts_from_the_given_pose():
    points = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
    np.testing.assert_allclose(fabrik(points, [1.0, 1.0, 0.0]), points, rtol=0, atol=1e-15)
    bent_other_way = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 1.0]])
    a, b = fabrik(points, [1.0, 0.5, 0.0]), fabrik(bent_other_way, [1.0, 0.5, 0.0])
    assert not np.allclose(a[1], b[1], atol=1e-3)  # the FK pose decides which solution
    np.testing.assert_array_equal(fabrik(points, [1.0, 0.5, 0.0]), a)  # and the same pose, the same answer


# ------------------------------------------------------------------ swing rotations

def test_swing_rotations_carry_old_directions_onto_new_ones_along_the_shortest_arc():
    rng = np.random.default_rng(50)
    for n in (1, 3, 6):
        old, _ = _random_chain(rng, n)
        new = fabrik(old, _reachable_target(rng, old[0], _bone_lengths(old)))
        swings = swing_rotations(old, new)
        assert swings.shape == (n, 4)
        np.testing.assert_allclose(np.linalg.norm(swings, axis=1), 1.0, rtol=0, atol=1e-12)
        a = np.diff(old, axis=0) / _bone_lengths(old)[:, None]
        b = np.diff(new, axis=0) / _bone_lengths(new)[:, None]
        np.testing.assert_allclose(Q.rotate_vectors(swings, a), b, rtol=0, atol=1e-12)
        axes, angles = Q.to_axis_angle(swings)
        expected = np.array([_angle(x, y) for x, y in zip(a, b)])
        np.testing.assert_allclose(angles, expected, rtol=0, atol=1e-9)        # the shortest arc
        np.testing.assert_allclose(np.sum(axes * a, axis=1), 0.0, rtol=0, atol=1e-9)


def test_swing_rotations_are_identity_for_unchanged_bones_and_a_fixed_half_turn_for_opposite_ones():
    old = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 2.0, 0.0], [1.0, 2.0, 0.0]])
    new = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.5, 0.0, 0.0]])
    swings = swing_rotations(old, new)
    np.testing.assert_array_equal(swings[0], [1.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(Q.rotate_vectors(swings[1], [0.0, 1.0, 0.0]), [0.0, -1.0, 0.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(swings[1], [0.0, *any_perpendicular(np.array([0.0, 1.0, 0.0]))], atol=0)
    np.testing.assert_allclose(swings[2], [1.0, 0.0, 0.0, 0.0], rtol=0, atol=1e-15)  # direction kept, length not
    np.testing.assert_array_equal(swing_rotations(old, new), swings)


def test_bad_shapes_are_refused():
    with pytest.raises(ValueError):
        fabrik(np.zeros((1, 3)), np.zeros(3))
    with pytest.raises(ValueError):
        fabrik(np.zeros((3, 3)), np.zeros(3), max_angles=[0.1])
    with pytest.raises(ValueError):
        two_bone_ik(np.zeros(2), np.zeros(3), np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError):
        swing_rotations(np.zeros((3, 3)), np.zeros((4, 3)))
