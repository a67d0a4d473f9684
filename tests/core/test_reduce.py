"""Keyframe reduction (core.curves.reduce): the fewest Bezier keys within the error at every frame
and half-frame, checked here by sampling the result independently."""

import math

import numpy as np
import pytest

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve
from animeditor.core.curves.reduce import reduce_curve, reduce_curves, sample_grid

FPS = 24.0


def mocap_curve(n=600, seed=0, noise=0.002, target="o/location[0]", fps=FPS, start_frame=0):
    rng = np.random.default_rng(seed)
    t = (start_frame + np.arange(n)) / fps
    v = np.zeros(n)
    for _ in range(5):
        v += rng.normal() * np.sin(2 * np.pi * rng.uniform(0.05, 1.5) * t + rng.uniform(0, 6))
    v += noise * rng.normal(size=n)
    return Curve.from_arrays(target, key_ids=[f"k{i}" for i in range(n)], times=t, values=v)


def frames_and_halves(curve, fps=FPS):
    a, b = curve.time_range()
    return np.arange(round(a * fps * 2), round(b * fps * 2) + 1) / (2 * fps)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_result_stays_within_the_error_at_every_frame_and_half_frame(seed):
    curve = mocap_curve(seed=seed)
    error = 0.001 * np.ptp(curve.values)
    new, stats = reduce_curve(curve, error, fps=FPS)
    grid = frames_and_halves(curve)
    miss = np.abs(new.sample(grid, FPS) - curve.sample(grid, FPS))
    assert miss.max() <= error * (1 + 1e-9)
    assert stats.keys_before == 600 and stats.keys_after == len(new) < 400
    assert stats.max_error == pytest.approx(miss.max(), rel=1e-9, abs=1e-15)
    # Bezier keys with aligned handles inside their segments (no correction by the evaluator).
    assert np.all(new.interp == V.BEZIER)
    assert np.all(new.handle_left_type == V.H_ALIGNED) and np.all(new.handle_right_type == V.H_ALIGNED)
    dt = np.diff(new.times)
    assert np.all(new.handle_right[:-1, 0] - new.times[:-1] <= dt + 1e-12)
    assert np.all(new.times[1:] - new.handle_left[1:, 0] <= dt + 1e-12)
    # The ends keep their ids, times and values; keys landing on old keys keep theirs.
    assert new.key_ids[0] == "k0" and new.key_ids[-1] == "k599"
    for kid, t in zip(new.key_ids, new.times):
        if kid not in curve.key_ids:  # a key between frames (where a frame key could not do)
            assert abs(t * FPS * 2 - round(t * FPS * 2)) < 1e-6 and round(t * FPS * 2) % 2 == 1
        else:
            assert t == curve.times[curve.index_of(kid)]


def test_a_smooth_curve_needs_few_keys_and_fitting_beats_deleting():
    t = np.arange(241) / FPS
    curve = Curve.from_arrays("o/location[1]", key_ids=[f"k{i}" for i in range(241)], times=t,
                              values=np.sin(2 * np.pi * t / 5.0))
    new, stats = reduce_curve(curve, 1e-3, fps=FPS)
    # Two periods of a sine: a handful of fitted keys.
    assert stats.keys_after <= 20, stats
    grid = frames_and_halves(curve)
    assert np.abs(new.sample(grid, FPS) - curve.sample(grid, FPS)).max() <= 1e-3
    # Keeping as many of the old keys (evenly spaced, their auto-clamped handles) misses the error.
    keep = np.round(np.linspace(0, 240, len(new))).astype(int)
    deleted = Curve.from_arrays("o/location[1]", key_ids=[f"k{i}" for i in keep], times=t[keep],
                                values=curve.values[keep])
    assert np.abs(deleted.sample(grid, FPS) - curve.sample(grid, FPS)).max() > 3e-3


def test_a_straight_line_reduces_to_its_two_ends():
    t = np.arange(100) / FPS
    curve = Curve.from_arrays("o/location[0]", key_ids=[f"k{i}" for i in range(100)], times=t,
                              values=3.0 * t - 1.0, interp=np.full(100, V.LINEAR, dtype=np.int8))
    new, stats = reduce_curve(curve, 1e-9, fps=FPS)
    assert len(new) == 2 and stats.keys_after == 2
    assert np.allclose(new.sample(t, FPS), 3.0 * t - 1.0, atol=1e-9)


def test_selected_keys_reduce_only_their_span():
    curve = mocap_curve(n=300, seed=4)
    chosen = [f"k{i}" for i in (120, 50, 200, 77)]  # span k50..k200
    new, stats = reduce_curve(curve, 0.002, fps=FPS, key_ids=chosen)
    assert stats.keys_before == 151
    assert new.key_ids[:51] == curve.key_ids[:51] and new.key_ids[-100:] == curve.key_ids[-100:]
    np.testing.assert_array_equal(new.times[:50], curve.times[:50])
    np.testing.assert_array_equal(new.handle_left[:51], curve.handle_left[:51])
    np.testing.assert_array_equal(new.handle_right[-100:], curve.handle_right[-100:])
    # The span's ends keep their outer handles (free now); the curve outside is unchanged.
    i = new.index_of("k50")
    assert new.handle_left_type[i] == V.H_FREE
    outside = np.concatenate([np.arange(0, 50 * 2 + 1), np.arange(200 * 2, 299 * 2 + 1)]) / (2 * FPS)
    np.testing.assert_allclose(new.sample(outside, FPS), curve.sample(outside, FPS), atol=1e-12)
    inside = np.arange(100, 401) / (2 * FPS)
    assert np.abs(new.sample(inside, FPS) - curve.sample(inside, FPS)).max() <= 0.002 * (1 + 1e-9)
    assert len(new) < len(curve)


def test_euler_curves_take_the_error_in_degrees():
    curve = mocap_curve(n=400, seed=5, target="o/rotation_euler[2]")
    new, stats = reduce_curve(curve, 0.5, fps=FPS)  # half a degree
    grid = frames_and_halves(curve)
    miss = np.abs(new.sample(grid, FPS) - curve.sample(grid, FPS)).max()
    assert miss <= math.radians(0.5) * (1 + 1e-9)
    assert miss > math.radians(0.05)  # it used the room it had: the error was not taken as radians
    assert stats.max_error == pytest.approx(math.degrees(miss))


def test_many_curves_at_once_equal_each_reduced_alone():
    curves = {f"c{i}": mocap_curve(n=200, seed=10 + i) for i in range(4)}
    errors = {cid: 0.002 * np.ptp(c.values) for cid, c in curves.items()}
    together, stats = reduce_curves(curves, errors, fps=FPS)
    total = 0
    for cid, curve in curves.items():
        alone, s = reduce_curve(curve, errors[cid], fps=FPS)
        assert together[cid] == alone
        total += s.keys_after
    assert stats.keys_after == total and stats.channels == 4


def test_keys_off_the_frame_grid_and_other_fps():
    curve = mocap_curve(n=120, seed=3, fps=30.0, start_frame=-7)
    curve = curve.replace(times=curve.times + 0.3 / 30.0)
    new, _ = reduce_curve(curve, 0.003, fps=30.0)
    a, b = curve.time_range()
    grid, _ = sample_grid(a, b, 30.0)
    assert np.abs(new.sample(grid, 30.0) - curve.sample(grid, 30.0)).max() <= 0.003 * (1 + 1e-9)
    assert new.times[0] == a and new.times[-1] == b


def test_short_curves_and_bad_errors():
    short = Curve.from_arrays("o/location[0]", key_ids=["a", "b"], times=[0, 1], values=[0, 1])
    assert reduce_curves({"s": short}, 0.1, fps=FPS)[0] == {}
    with pytest.raises(ValueError, match="error must be a finite number"):
        reduce_curves({"s": mocap_curve(n=10)}, -1.0, fps=FPS)
    with pytest.raises(ValueError, match="fps"):
        reduce_curves({"s": mocap_curve(n=10)}, 1.0, fps=0.0)


def test_a_step_curve_keeps_its_steps_within_the_error():
    t = np.arange(60) / FPS
    v = np.where(t < 1.2, 0.0, 1.0)
    curve = Curve.from_arrays("o/location[0]", key_ids=[f"k{i}" for i in range(60)], times=t, values=v,
                              interp=np.full(60, V.CONSTANT, dtype=np.int8))
    new, _ = reduce_curve(curve, 0.01, fps=FPS)
    grid = frames_and_halves(curve)
    assert np.abs(new.sample(grid, FPS) - curve.sample(grid, FPS)).max() <= 0.01
    assert len(new) <= 8
