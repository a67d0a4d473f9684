"""Derived handles against closed forms and identities (Blender itself is the oracle in
test_blender_fcurves.py)."""

from __future__ import annotations

import time

import numpy as np
import pytest

from animeditor.core import vocabulary as V
from animeditor.core.curves.bezier_eval import segment_polynomials
from animeditor.core.curves.bezier_handles import end_extends_constant, is_cyclic, recalc_handles
from animeditor.core.curves.curve import Curve, Key

AUTO_X = 1.0 / 2.5614  # Blender's classic auto handle: x size = interval / 2.5614


def curve_of(times, values, left="auto_clamped", right=None, hl=None, hr=None, **settings) -> Curve:
    right = left if right is None else right
    keys = []
    for i, (t, v) in enumerate(zip(times, values)):
        lt = left[i] if isinstance(left, list) else left
        rt = right[i] if isinstance(right, list) else right
        keys.append(Key(f"k{i}", t, v, handle_left_type=lt, handle_right_type=rt,
                        handle_left=None if hl is None else hl[i], handle_right=None if hr is None else hr[i]))
    return Curve.from_keys("c", keys, **settings)


def test_vector_handles_point_a_third_of_the_way_to_the_neighbours():
    c = curve_of([0.0, 1.0, 3.0], [0.0, 3.0, -3.0], "vector")
    np.testing.assert_allclose(c.handle_right[0], [1 / 3, 1.0])
    np.testing.assert_allclose(c.handle_left[1], [1 - 1 / 3, 2.0])
    np.testing.assert_allclose(c.handle_right[1], [1 + 2 / 3, 1.0])
    np.testing.assert_allclose(c.handle_left[2], [3 - 2 / 3, -1.0])
    # The first key's left handle mirrors the right one (Blender reflects the missing neighbour).
    np.testing.assert_allclose(c.handle_left[0], [-1 / 3, -1.0])


def test_auto_handles_follow_the_mean_slope_with_blenders_length():
    # On a straight ramp of equal intervals the auto handles lie on the line, dx/2.5614 long in x.
    c = curve_of([0.0, 1.0, 2.0], [0.0, 2.0, 4.0], "auto", extrapolation_before="linear",
                 extrapolation_after="linear")
    np.testing.assert_allclose(c.handle_left[1], [1 - AUTO_X, 2 - 2 * AUTO_X])
    np.testing.assert_allclose(c.handle_right[1], [1 + AUTO_X, 2 + 2 * AUTO_X])
    np.testing.assert_allclose(c.handle_right[0], [AUTO_X, 2 * AUTO_X])
    # Unequal intervals: the direction is the mean of the unit-time slopes, each side scaled by its interval.
    c = curve_of([0.0, 1.0, 3.0], [0.0, 1.0, 5.0], "auto")
    slope = (1.0 / 1.0 + 4.0 / 2.0) / 2
    np.testing.assert_allclose(c.handle_left[1], [1 - AUTO_X, 1 - slope * AUTO_X])
    np.testing.assert_allclose(c.handle_right[1], [1 + 2 * AUTO_X, 1 + slope * 2 * AUTO_X])


def test_auto_clamped_is_flat_at_extremes_and_peaks_exactly_at_the_key():
    c = curve_of([0.0, 1.0, 2.0], [0.0, 10.0, 0.0])
    assert c.handle_left[1, 1] == c.handle_right[1, 1] == 10.0
    t = np.linspace(0, 2, 20001)
    values = c.sample(t)
    assert values.max() == 10.0 and c.sample([1.0])[0] == 10.0
    # Plain auto overshoots neither here (symmetric), but does next to an unequal neighbour.
    auto = curve_of([0.0, 1.0, 2.0, 2.2], [0.0, 10.0, 9.0, 0.0], "auto")
    clamped = curve_of([0.0, 1.0, 2.0, 2.2], [0.0, 10.0, 9.0, 0.0])
    t = np.linspace(0, 2.2, 20001)
    assert auto.sample(t).max() > 10.0 + 1e-3
    assert clamped.sample(t).max() <= 10.0


def test_auto_clamped_handles_never_pass_the_neighbouring_values():
    c = curve_of([0.0, 1.0, 1.1, 3.0], [0.0, 1.0, 5.0, 5.2])
    # Key 2 rises from 1 to 5.2 but its steep mean slope is clamped at the next key's value.
    assert c.handle_right[2, 1] == pytest.approx(5.2)
    # ... and the left handle stays on the same line through the key.
    d_right = (c.handle_right[2] - [1.1, 5.0])
    d_left = ([1.1, 5.0] - c.handle_left[2])
    assert d_right[0] * d_left[1] == pytest.approx(d_right[1] * d_left[0])


@pytest.mark.parametrize("mode", ["constant", "linear"])
def test_end_keys_are_flat_only_with_constant_extrapolation(mode):
    c = curve_of([0.0, 1.0, 2.0], [0.0, 1.0, 3.0], "auto", extrapolation_before=mode, extrapolation_after=mode)
    flat = mode == "constant"
    assert (c.handle_right[0, 1] == 0.0) == flat
    assert (c.handle_left[2, 1] == 3.0) == flat


def test_blenders_single_extend_setting_is_reproduced_per_side():
    assert end_extends_constant("cycle", "linear") == (False, False)
    assert end_extends_constant("ping_pong", "constant") == (True, True)
    assert end_extends_constant("ping_pong", "cycle") == (True, True)
    assert end_extends_constant("constant", "linear") == (True, False)
    assert is_cyclic("cycle", "cycle_offset") and not is_cyclic("cycle", "ping_pong")


def test_free_handles_are_kept_but_clamped_to_their_side_of_the_key():
    hl = [(-0.5, 1.0), (1.5, 2.0), (1.5, 0.0)]   # key 1's left handle crosses to the right
    hr = [(0.5, -1.0), (1.75, 3.0), (2.5, 0.5)]
    c = curve_of([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], "free", hl=hl, hr=hr)
    np.testing.assert_array_equal(c.handle_left[0], hl[0])
    np.testing.assert_array_equal(c.handle_left[1], [1.0, 2.0])  # time clamped, value kept
    np.testing.assert_array_equal(c.handle_right[1], hr[1])
    # Both handles on the wrong side: Blender swaps them.
    c = curve_of([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], "free", hl=[(-1, 0), (1.5, 4.0), (1.5, 0)],
                 hr=[(1, 0), (0.5, -4.0), (3, 0)])
    np.testing.assert_array_equal(c.handle_left[1], [0.5, -4.0])
    np.testing.assert_array_equal(c.handle_right[1], [1.5, 4.0])


def test_aligned_right_handle_follows_the_left_keeping_its_length_in_frames():
    hl = [(-1, 0), (0.5, 0.0), (3, 0)]
    hr = [(1, 0), (1.25, 3.0), (5, 0)]
    c = curve_of([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], "aligned", hl=hl, hr=hr)
    np.testing.assert_allclose(c.handle_left[1], [0.5, 0.0], atol=1e-15)
    fps = 24.0
    right = c.handle_right[1] - [1.0, 1.0]
    left = c.handle_left[1] - [1.0, 1.0]
    assert right[0] * left[1] == pytest.approx(right[1] * left[0])  # collinear, opposite
    assert right[0] > 0 > left[0]
    given = np.subtract(hr[1], [1.0, 1.0])
    assert np.hypot(right[0] * fps, right[1]) == pytest.approx(np.hypot(given[0] * fps, given[1]))
    # Measured in seconds instead (fps = 1) the length, hence the handle, differs.
    _, at_1fps_right = recalc_handles(c.times, c.values, np.array(hl, float), np.array(hr, float),
                                      c.handle_left_type, c.handle_right_type, fps=1.0)
    right1 = at_1fps_right[1] - [1.0, 1.0]
    assert np.hypot(*right1) == pytest.approx(np.hypot(*given))
    assert not np.allclose(right1, right)


def test_aligned_next_to_a_derived_handle_aligns_to_it():
    c = curve_of([0.0, 1.0, 2.0], [0.0, 1.0, 3.0], ["auto", "aligned", "auto"], ["auto", "auto", "auto"],
                 hl=[(-1, 0), (0.5, 5.0), (1.5, 0)], hr=[(1, 0), (1.5, 0.0), (3, 0)])
    auto = curve_of([0.0, 1.0, 2.0], [0.0, 1.0, 3.0], "auto")
    np.testing.assert_allclose(c.handle_right[1], auto.handle_right[1])
    direction = auto.handle_right[1] - [1.0, 1.0]
    left = c.handle_left[1] - [1.0, 1.0]
    assert left[0] * direction[1] == pytest.approx(left[1] * direction[0])


def test_missing_free_handles_start_where_auto_clamped_puts_them():
    times, values = [0.0, 1.0, 2.5, 3.0], [0.0, 2.0, 1.0, 4.0]
    keys = [Key(f"k{i}", t, v, handle_left_type="free", handle_right_type="free") if i == 1 else Key(f"k{i}", t, v)
            for i, (t, v) in enumerate(zip(times, values))]
    c = Curve.from_keys("c", keys)
    reference = curve_of(times, values)
    np.testing.assert_allclose(c.handle_left[1], reference.handle_left[1])
    np.testing.assert_allclose(c.handle_right[1], reference.handle_right[1])
    assert V.HANDLE_TYPES[c.handle_left_type[1]] == "free"


def test_cyclic_handles_see_the_neighbours_one_period_away():
    # A cyclic curve's end keys get the handles the same keys have in the middle of the curve
    # unrolled over several periods (classic handles are local, so equality is exact).
    times = np.array([0.0, 0.7, 1.5, 2.0])
    values = np.array([0.0, 1.0, -0.5, 0.25])
    for mode, rise in (("cycle", 0.0), ("cycle_offset", 0.25)):
        c = curve_of(times, values, "auto_clamped", extrapolation_before=mode, extrapolation_after=mode)
        t_un = np.concatenate([times[:-1] + 2.0 * k for k in range(3)] + [[6.0]])
        v_un = np.concatenate([values[:-1] + rise * k for k in range(3)] + [[values[-1] + 2 * rise]])
        if mode == "cycle":
            v_un = np.concatenate([values[:-1]] * 3 + [[values[0]]])
            values_c = values.copy()
            values_c[-1] = values[0]
            c = curve_of(times, values_c, extrapolation_before=mode, extrapolation_after=mode)
        unrolled = curve_of(t_un, v_un)
        np.testing.assert_allclose(c.handle_right[0], unrolled.handle_right[3] - [2.0, rise], atol=1e-12)
        np.testing.assert_allclose(c.handle_left[-1], unrolled.handle_left[6] - [2.0, rise], atol=1e-12)


def _derivatives_at_keys(c: Curve):
    """dy/dx and d2y/dx2 of the Bezier segments at both ends of each (x is linear in s here)."""
    cx, cy = segment_polynomials(c.times, c.values, c.handle_left, c.handle_right)
    dx = cx[1]  # x(s) = x0 + dx s exactly when handle x sizes are a third
    assert np.allclose(cx[2:], 0.0, atol=1e-12)
    d1_start, d1_end = cy[1] / dx, (cy[1] + 2 * cy[2] + 3 * cy[3]) / dx
    d2_start, d2_end = 2 * cy[2] / dx ** 2, (2 * cy[2] + 6 * cy[3]) / dx ** 2
    return d1_start, d1_end, d2_start, d2_end


def test_continuous_acceleration_makes_the_second_derivative_continuous():
    rng = np.random.default_rng(3)
    times = np.cumsum(rng.uniform(0.2, 1.0, 12))
    values = rng.normal(size=12)
    c = curve_of(times, values, "auto", auto_smoothing="continuous_acceleration",
                 extrapolation_before="linear", extrapolation_after="linear")
    d1s, d1e, d2s, d2e = _derivatives_at_keys(c)
    np.testing.assert_allclose(d1e[:-1], d1s[1:], rtol=1e-9)
    np.testing.assert_allclose(d2e[:-1], d2s[1:], rtol=1e-9, atol=1e-9)
    # Natural ends: zero acceleration at the first and last key.
    assert abs(d2s[0]) < 1e-9 and abs(d2e[-1]) < 1e-9
    # Auto-clamped gives up acceleration continuity where a bound engages, never velocity continuity.
    c = curve_of(times, values, "auto_clamped", auto_smoothing="continuous_acceleration")
    d1s, d1e, d2s, d2e = _derivatives_at_keys(c)
    np.testing.assert_allclose(d1e[:-1], d1s[1:], rtol=1e-9, atol=1e-12)
    assert not np.allclose(d2e[:-1], d2s[1:], rtol=1e-6)


def test_continuous_acceleration_with_clamping_never_overshoots():
    rng = np.random.default_rng(4)
    times = np.cumsum(rng.uniform(0.2, 1.0, 40))
    values = rng.normal(size=40)
    c = curve_of(times, values, auto_smoothing="continuous_acceleration")
    for i in range(39):
        t = np.linspace(times[i], times[i + 1], 101)
        v = c.sample(t)
        lo, hi = sorted(values[i:i + 2])
        assert lo - 1e-12 <= v.min() and v.max() <= hi + 1e-12


def test_continuous_acceleration_on_a_cycle_matches_a_long_unrolled_curve():
    times = np.array([0.0, 0.5, 1.25, 2.0])
    values = np.array([0.0, 1.0, 0.25, 0.0])
    c = curve_of(times, values, "auto", auto_smoothing="continuous_acceleration",
                 extrapolation_before="cycle", extrapolation_after="cycle")
    copies = 9
    t_un = np.concatenate([times[:-1] + 2.0 * k for k in range(copies)] + [[2.0 * copies]])
    v_un = np.concatenate([values[:-1]] * copies + [[0.0]])
    unrolled = curve_of(t_un, v_un, "auto", auto_smoothing="continuous_acceleration")
    mid = 3 * (copies // 2)
    np.testing.assert_allclose(c.handle_right[0], unrolled.handle_right[mid] - [2.0 * (copies // 2), 0], atol=1e-7)
    np.testing.assert_allclose(c.handle_left[1], unrolled.handle_left[mid + 1] - [2.0 * (copies // 2), 0], atol=1e-7)


def test_ten_thousand_keys_of_continuous_acceleration_take_well_under_a_second():
    rng = np.random.default_rng(5)
    n = 10_000
    times, values, ids = np.cumsum(rng.uniform(0.01, 0.1, n)), rng.normal(size=n), [str(i) for i in range(n)]
    elapsed = []
    for _ in range(2):  # best of two: other processes may share the machine
        start = time.perf_counter()
        c = Curve.from_arrays("c", key_ids=ids, times=times, values=values, auto_smoothing="continuous_acceleration")
        elapsed.append(time.perf_counter() - start)
    assert min(elapsed) < 1.0, f"{min(elapsed):.2f} s"
    assert np.isfinite(c.handle_left).all() and np.isfinite(c.handle_right).all()


def test_one_key_and_no_keys():
    empty = Curve.from_arrays("c", key_ids=[], times=[], values=[])
    assert empty.handle_left.shape == (0, 2)
    one = curve_of([2.0], [5.0])
    np.testing.assert_allclose(one.handle_left[0], [2.0 - 1 / 24, 5.0])
    np.testing.assert_allclose(one.handle_right[0], [2.0 + 1 / 24, 5.0])


def test_results_are_read_only_and_validated():
    c = curve_of([0.0, 1.0], [0.0, 1.0])
    assert not c.handle_left.flags.writeable and not c.handle_right.flags.writeable
    with pytest.raises(ValueError, match="missing_handles has 3 entries for 2 keys"):
        recalc_handles(c.times, c.values, c.handle_left, c.handle_right, c.handle_left_type,
                       c.handle_right_type, missing_handles=np.zeros(3, bool))
    with pytest.raises(ValueError, match="curve 'x': missing_handles has 3 entries for 2 keys"):
        Curve.from_arrays("x", key_ids=["a", "b"], times=[0.0, 1.0], values=[0.0, 1.0],
                          missing_handles=np.zeros(3, bool))
