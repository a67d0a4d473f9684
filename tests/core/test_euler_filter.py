"""Euler filter: whole-turn and flip corrections keep every key's rotation and make the keys continuous."""

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.rotation.euler import EULER_ORDERS, parse_euler_order
from animeditor.core.rotation.euler_filter import filter_euler


def _rotations_equal(a, b, order, tol=1e-12):
    qa = Rotation.from_euler(order, a).as_quat()
    qb = Rotation.from_euler(order, b).as_quat()
    return np.max(1.0 - np.abs(np.sum(qa * qb, axis=-1))) <= tol


def test_170_to_minus_170_becomes_190():
    angles = np.radians([[170.0, 0.0, 0.0], [-170.0, 0.0, 0.0]])
    out = filter_euler(angles, "XYZ")
    assert np.allclose(np.degrees(out.angles), [[170.0, 0.0, 0.0], [190.0, 0.0, 0.0]])
    assert not out.flipped.any()


def test_whole_turns_shift_the_handles_with_the_key():
    angles = np.radians([[0.0, 10.0, 170.0], [0.0, 12.0, -170.0], [0.0, 15.0, -100.0]])
    left = np.stack([np.array([[t - 0.3] * 3, list(angles[i] - 0.05)]).T for i, t in enumerate([0, 1, 2])])
    right = left.copy()
    right[..., 0] += 0.6
    right[..., 1] += 0.1
    out = filter_euler(angles, "zyx", left, right)
    assert np.allclose(np.degrees(out.angles[:, 2]), [170.0, 190.0, 260.0])
    offset = out.angles - angles
    assert np.allclose(out.handles_left[..., 1], left[..., 1] + offset)
    assert np.allclose(out.handles_right[..., 1], right[..., 1] + offset)
    assert np.array_equal(out.handles_left[..., 0], left[..., 0])  # times never change
    assert not out.angles.flags.writeable


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_random_multi_turn_keys_keep_their_rotations(order):
    rng = np.random.default_rng(EULER_ORDERS.index(order))
    smooth = np.cumsum(rng.normal(scale=0.3, size=(60, 3)), axis=0)
    spec = parse_euler_order(order)
    keyed = smooth + 2.0 * np.pi * rng.integers(-3, 4, size=smooth.shape)
    # Replace random keys by their flipped equivalent triple.
    flip = rng.random(60) < 0.3
    keyed[flip] = keyed[flip] * [1, -1, 1] + [np.pi, 0.0 if spec.proper else np.pi, np.pi]
    out = filter_euler(keyed, order)
    assert _rotations_equal(out.angles, keyed, order)
    assert np.max(np.abs(np.diff(out.angles, axis=0))) <= np.pi + 1e-12
    # The filtered keys are the smooth path itself, up to one whole-turn offset per channel from the
    # first key (kept as keyed) — or its flipped equivalent if the first key was a flipped one.
    reference = smooth if not flip[0] else smooth * [1, -1, 1] + [np.pi, 0.0 if spec.proper else np.pi, np.pi]
    turns = (out.angles - reference) / (2.0 * np.pi)
    assert np.allclose(turns, np.round(turns[0]), atol=1e-9)


@pytest.mark.parametrize("order", ["XYZ", "zxy", "ZXZ", "yxy"])
def test_recovers_a_path_decomposed_across_the_flip(order):
    # scipy keeps the middle angle in [−π/2, π/2] (Tait-Bryan) or [0, π] (proper), so a path whose middle
    # angle crosses the boundary comes back flipped with a and c shifted by π. The filter undoes it.
    spec = parse_euler_order(order)
    t = np.linspace(0.0, 1.0, 40)
    middle = (np.pi / 2 if not spec.proper else np.pi) + 0.6 * (t - 0.5)
    truth = np.stack([0.4 + 1.5 * t, middle, -0.8 + 2.0 * t], axis=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        decomposed = Rotation.from_euler(order, truth).as_euler(order)
    assert np.max(np.abs(np.diff(decomposed, axis=0))) > 3.0  # the jump is there
    out = filter_euler(decomposed, order)
    assert np.allclose(out.angles, truth, atol=1e-9)
    assert out.flipped[t > 0.5].all() and not out.flipped[t < 0.5].any()


def test_flipped_middle_handles_are_mirrored():
    # Key 1 is the flipped form of a triple close to key 0; its handles are written for that form.
    order = "XYZ"
    keys = np.array([[0.1, 0.2, 0.3], [0.15 + np.pi, np.pi - 0.25, 0.35 + np.pi]])
    left = np.zeros((2, 3, 2))
    left[:, :, 0] = [[-0.5] * 3, [0.5] * 3]
    left[:, :, 1] = keys + [[-0.01, -0.02, -0.03], [-0.04, +0.05, -0.06]]
    out = filter_euler(keys, order, handles_left=left)
    assert out.flipped.tolist() == [False, True]
    assert np.allclose(out.angles[1], [0.15, 0.25, 0.35])
    # Channels a, c keep the handle's offset from the key; the middle channel's offset is negated.
    assert np.allclose(out.handles_left[1, :, 1] - out.angles[1], [-0.04, -0.05, -0.06])
    assert out.handles_right is None


def test_shape_errors():
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        filter_euler(np.zeros((4, 2)), "XYZ")
    with pytest.raises(ValueError, match=r"\(4, 3, 2\)"):
        filter_euler(np.zeros((4, 3)), "XYZ", handles_left=np.zeros((4, 3)))
    with pytest.raises(ValueError, match="Euler order"):
        filter_euler(np.zeros((4, 3)), "XYZW")
