"""Curve evaluation against closed forms (Blender itself is the oracle in test_blender_fcurves.py)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from animeditor.core import vocabulary as V
from animeditor.core.curves.bezier_eval import BezierTable, horner, segment_polynomials, solve_s
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.curves.curve_eval import dense_sampler, evaluate_segments, sample_curve
from animeditor.core.curves.easing import ease, resolve_easing


def curve(times, values, interp="linear", **kw) -> Curve:
    n = len(times)
    interps = interp if isinstance(interp, list) else [interp] * n
    return Curve.from_arrays("c", key_ids=[f"k{i}" for i in range(n)], times=times, values=values,
                             interp=[V.INTERP_CODE[k] for k in interps], **kw)


def dense(c: Curve, t: np.ndarray) -> np.ndarray:
    """Sample through the tabulated fast path (enough samples per segment), return values at t."""
    reps = 64 * len(c) // len(t) + 1
    return replace(c).sample(np.repeat(t, reps))[::reps]


def test_empty_and_single_key_curves():
    t = np.array([-1.0, 0.0, 3.0])
    assert np.array_equal(curve([], []).sample(t), np.zeros(3))
    assert np.array_equal(curve([1.0], [4.5], "bezier", extrapolation_after="linear").sample(t), np.full(3, 4.5))


def test_linear_is_lerp_in_any_order_and_constant_outside():
    rng = np.random.default_rng(0)
    times, values = np.cumsum(rng.uniform(0.1, 1, 20)), rng.normal(size=20)
    c = curve(times, values)
    t = rng.uniform(times[0] - 2, times[-1] + 2, 500)  # unsorted
    np.testing.assert_allclose(c.sample(t), np.interp(t, times, values), rtol=0, atol=1e-14)
    # The general (mixed-kind) path computes the same lerp.
    mixed = curve(np.append(times, times[-1] + 1), np.append(values, 0.0), ["linear"] * 20 + ["constant"])
    inside = t[t < times[-1]]
    np.testing.assert_allclose(mixed.sample(inside), np.interp(inside, times, values), atol=1e-14)


def test_constant_holds_the_left_key_and_keys_are_exact():
    c = curve([0.0, 1.0, 2.0], [3.0, -1.0, 7.0], "constant")
    just_outside = 1.0 - 1.5e-4 / 24  # 1.5e-4 frames before the key at 24 fps: still the left key's
    t = np.array([-1.0, 0.0, 0.5, just_outside, 1.0, 1.5, 2.0, 9.0])
    assert c.sample(t).tolist() == [3.0, 3.0, 3.0, 3.0, -1.0, -1.0, 7.0, 7.0]
    # Within 1e-4 frames of a key (Blender's snap) it is the key's value, on either side.
    near = np.array([np.nextafter(1.0, 0.0), 1.0 - 0.9e-4 / 24, 1.0 + 0.9e-4 / 24, 2.0 - 0.9e-4 / 24])
    assert c.sample(near).tolist() == [-1.0, -1.0, -1.0, 7.0]
    # The band is in frames: 1.5e-4 / 24 s is 1.5e-4 frames at 24 fps (outside), 0.75e-4 at 12 (inside).
    assert c.sample([just_outside], fps=24.0).tolist() == [3.0]
    assert c.sample([just_outside], fps=12.0).tolist() == [-1.0]
    assert c.sample([1.0 - 1.5e-4 / 12, 1.0 + 0.9e-4 / 12], fps=12.0).tolist() == [3.0, -1.0]


def test_bezier_with_handles_at_thirds_of_a_straight_line_is_linear():
    times, values = np.array([0.0, 1.0, 3.0, 3.5]), np.array([0.0, 2.0, -1.0, 4.0])
    seg = np.diff(times)
    rise = np.diff(values)
    hl = np.stack([times, values], 1).astype(float)
    hr = hl.copy()
    hr[:-1] += np.stack([seg, rise], 1)[:] / 3
    hl[1:] -= np.stack([seg, rise], 1) / 3
    c = Curve.from_arrays("c", key_ids=list("abcd"), times=times, values=values, handle_left=hl, handle_right=hr,
                          handle_left_type=np.zeros(4, np.int8), handle_right_type=np.zeros(4, np.int8))
    t = np.linspace(-0.5, 4, 1001)
    np.testing.assert_allclose(c.sample(t), np.interp(t, times, values), atol=1e-12)
    np.testing.assert_allclose(dense(c, t), np.interp(t, times, values), atol=1e-12)


def test_handles_past_the_neighbour_are_shortened_keeping_direction():
    # Right handle of key 0 reaches 3 s past key 1 at 1 s: Blender scales it to the segment length.
    hl = np.array([[0.0, 0.0], [1.0, 1.0]])
    hr = np.array([[3.0, 3.0], [1.0, 1.0]])
    cx, cy = segment_polynomials(np.array([0.0, 1.0]), np.array([0.0, 1.0]), hl, hr)
    # Corrected control points (0,0), (1,1), (1,1), (1,1): x = 3s - 3s^2 + s^3, same for y.
    np.testing.assert_allclose(cx[:, 0], [0, 3, -3, 1], atol=1e-15)
    np.testing.assert_allclose(cy[:, 0], [0, 3, -3, 1], atol=1e-15)


def test_solve_s_inverts_x_to_better_than_1e_9():
    rng = np.random.default_rng(1)
    n = 2000
    x0 = rng.uniform(-5, 5, n)
    length = rng.uniform(0.01, 10, n)
    h1, h2 = rng.uniform(0, 1, (2, n)) * length
    # Include the extremes: zero-length and full-length handles.
    h1[:50], h2[50:100], h1[100:150], h2[100:150] = 0.0, 0.0, length[100:150], length[100:150]
    pts = np.stack([x0, x0 + h1, x0 + length - h2, x0 + length])
    cx = np.stack([pts[0], 3 * (pts[1] - pts[0]), 3 * (pts[0] - 2 * pts[1] + pts[2]), pts[3] - pts[0] + 3 * (pts[1] - pts[2])])
    s_true = rng.uniform(0, 1, n)
    s_true[:20] = 0.0
    s_true[20:40] = 1.0
    t = horner(cx, s_true)
    s = solve_s(cx, t)
    x_prime = (3 * cx[3] * s_true + 2 * cx[2]) * s_true + cx[1]
    well_posed = x_prime > 1e-3 * length
    assert np.abs(s - s_true)[well_posed].max() < 1e-9
    assert np.abs(horner(cx, s) - t).max() <= 1e-12 * np.abs(t).max()


def test_solve_s_keeps_precision_at_an_end_where_x_prime_vanishes():
    # Right handle clipped to the full length, next key's left handle of zero length:
    # x(s) = x3 - L (1 - s)^3, so 1 - s is a cube root of x3 - t (exact in floating point here).
    for x0, length in ((0.0, 0.21875), (3.5, 1.75)):
        cx = np.array([[x0], [3 * length], [-3 * length], [length]]).repeat(5, axis=1)
        x3 = x0 + length
        t = x3 - length * np.array([1e-2, 1e-3, 1e-4, 1e-5, 3e-6]) ** 3
        r_exact = np.cbrt((x3 - t) / length)
        s = solve_s(cx, t, np.full(5, x3))
        np.testing.assert_allclose(1.0 - s, r_exact, rtol=1e-9, atol=1e-15)


def test_tabulated_path_agrees_with_the_solver_including_degenerate_segments():
    rng = np.random.default_rng(2)
    times = np.cumsum(rng.uniform(0.1, 1.0, 30))
    values = rng.normal(size=30)
    hl = np.stack([times - rng.uniform(0, 1.5, 30), values + rng.normal(size=30)], 1)
    hr = np.stack([times + rng.uniform(0, 1.5, 30), values + rng.normal(size=30)], 1)
    hr[3, 0] = times[3]          # vertical handle: x'(0) = 0
    hl[8, 0], hr[7, 0] = times[6], times[9]  # both clipped: x'(1/2) = 0
    free = np.zeros(30, np.int8)
    c = Curve.from_arrays("c", key_ids=[str(i) for i in range(30)], times=times, values=values,
                          handle_left=hl, handle_right=hr, handle_left_type=free, handle_right_type=free)
    cx, cy = segment_polynomials(times, values, c.handle_left, c.handle_right)
    table = BezierTable(times, values, cx, cy)
    assert table.hard.any()  # the degenerate segments go to the solver
    t = np.sort(rng.uniform(times[0], times[-1], 200_000))
    seg = np.clip(np.searchsorted(times, t, side="right") - 1, 0, 28)
    s = solve_s(cx[:, seg], t, times[seg + 1])
    exact = horner(cy[:, seg], s)
    # As good as y(s) with s to 1e-9: bounded by 1e-9 times a bound of |dy/ds| on the segment.
    slope_bound = (np.abs(cy[1]) + 2 * np.abs(cy[2]) + 3 * np.abs(cy[3]))[seg]
    assert (np.abs(table.evaluate(t) - exact) <= 1e-9 * slope_bound + 1e-15).all()
    np.testing.assert_allclose(evaluate_segments(c, t, seg), exact, rtol=0, atol=1e-12)


def test_a_dense_sampler_gives_sample_curve_at_few_times_per_call_including_cycles_and_key_snaps():
    # An export's refinement asks a few hundred times per call: the curve's table is built once, and
    # every answer is sample_curve's (the per-sample solver's) to the table's accuracy, with the
    # key snap, cycle seams and cycle offset as sample_curve applies them.
    rng = np.random.default_rng(5)
    times = np.cumsum(rng.uniform(0.05, 0.4, 40))
    values = np.cumsum(rng.normal(size=40))
    keys = [Key(str(i), float(t), float(v)) for i, (t, v) in enumerate(zip(times, values))]
    fps = 30.0
    for before, after in (("constant", "constant"), ("cycle", "cycle_offset"), ("ping_pong", "linear")):
        c = Curve.from_keys("o/location[0]", keys, extrapolation_before=before, extrapolation_after=after)
        sample = dense_sampler(c, fps)
        span = times[-1] - times[0]
        for _ in range(5):
            t = np.sort(rng.uniform(times[0] - span, times[-1] + span, 300))
            t[:5] = times[[0, 3, 9, 20, 39]] + rng.uniform(-0.5e-4, 0.5e-4, 5) / fps   # within the key snap
            got, want = sample(t), sample_curve(c, t, fps)
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
            np.testing.assert_array_equal(got[:5], want[:5])   # snapped: the keys' own values
    linear = Curve.from_keys("o/location[1]", [Key("a", 0.0, 1.0, interp="linear"), Key("b", 1.0, 3.0)])
    np.testing.assert_array_equal(dense_sampler(linear, fps)(np.array([0.25, 2.0])), [1.5, 3.0])


def test_bezier_peak_auto_clamped():
    c = Curve.from_keys("c", [Key("a", 0, 0), Key("b", 1, 10), Key("c", 2, 0)])
    assert c.sample([1.0])[0] == 10.0
    t = np.linspace(0, 2, 100_001)
    assert dense(c, t).max() <= 10.0 and c.sample(t).max() <= 10.0


# ----------------------------------------------------------------------------- easing
def penner(kind, easing, t, o=1.70158):
    """Closed forms of Robert Penner's equations on [0, 1] from 0 to 1 (Blender's variants)."""
    lo = 2.0 ** -10
    forms = {
        ("quad", "in"): t ** 2, ("quad", "out"): 1 - (1 - t) ** 2,
        ("cubic", "in"): t ** 3, ("cubic", "out"): 1 + (t - 1) ** 3,
        ("quart", "in"): t ** 4, ("quart", "out"): 1 - (t - 1) ** 4,
        ("quint", "in"): t ** 5, ("quint", "out"): 1 + (t - 1) ** 5,
        ("sine", "in"): 1 - np.cos(t * np.pi / 2), ("sine", "out"): np.sin(t * np.pi / 2),
        ("circ", "in"): 1 - np.sqrt(1 - t * t), ("circ", "out"): np.sqrt(1 - (t - 1) ** 2),
        ("expo", "in"): np.where(t == 0, 0, (2 ** (10 * (t - 1)) - lo) / (1 - lo)),
        ("expo", "out"): np.where(t == 0, 0, 1 - (2 ** (-10 * t) - lo) / (1 - lo)),
        ("back", "in"): t * t * ((o + 1) * t - o), ("back", "out"): 1 + (t - 1) ** 2 * ((o + 1) * (t - 1) + o),
    }
    if easing == "in_out":
        a = penner(kind, "in", np.minimum(2 * t, 1), o * 1.525 if kind == "back" else o) / 2
        b = 0.5 + penner(kind, "out", np.maximum(2 * t - 1, 0), o * 1.525 if kind == "back" else o) / 2
        return np.where(t < 0.5, a, b)
    return forms[(kind, easing)]


@pytest.mark.parametrize("kind", ["quad", "cubic", "quart", "quint", "sine", "circ", "expo", "back"])
@pytest.mark.parametrize("easing", ["in", "out", "in_out"])
def test_easing_matches_the_closed_forms(kind, easing):
    t = np.linspace(0, 1, 1001)
    code = V.EASING_CODE["ease_" + easing]
    got = ease(V.INTERP_CODE[kind], code, t, 2.0, 3.0)
    np.testing.assert_allclose(got, 2.0 + 3.0 * penner(kind, easing, t), rtol=0, atol=1e-12)
    assert got[0] == pytest.approx(2.0, abs=1e-12) and got[-1] == pytest.approx(5.0, abs=1e-12)
    if easing == "in_out":
        assert got[500] == pytest.approx(3.5, abs=1e-12)


def test_bounce_closed_form_and_continuity():
    t = np.linspace(0, 1, 2001)
    out = ease(V.BOUNCE, V.EASE_OUT, t, 0.0, 1.0)
    k = 7.5625
    expected = np.select([t < 1 / 2.75, t < 2 / 2.75, t < 2.5 / 2.75],
                         [k * t * t, k * (t - 1.5 / 2.75) ** 2 + 0.75, k * (t - 2.25 / 2.75) ** 2 + 0.9375],
                         k * (t - 2.625 / 2.75) ** 2 + 0.984375)
    np.testing.assert_allclose(out, expected, atol=1e-12)
    np.testing.assert_allclose(ease(V.BOUNCE, V.EASE_IN, t, 0.0, 1.0), 1 - expected[::-1], atol=1e-12)
    assert np.abs(np.diff(out)).max() < 0.01  # no jumps at the bounces


def test_elastic_endpoints_blend_and_period():
    t = np.linspace(0, 1, 4001)
    out = ease(V.ELASTIC, V.EASE_OUT, t, 0.0, 1.0, amplitude=1.0, period=0.3)
    assert out[0] == 0.0 and out[-1] == 1.0
    # Strong amplitude (>= change): s = p/(2 pi) asin(1) = p/4, value 1 + 2^(-10t) sin((t - p/4) 2 pi / p).
    np.testing.assert_allclose(out[1:-1], (1 + 2 ** (-10 * t) * np.sin((t - 0.075) * 2 * np.pi / 0.3))[1:-1], atol=1e-12)
    # Default period: 0.3 of the duration (0.45 for in-out), selected by period 0.
    np.testing.assert_array_equal(ease(V.ELASTIC, V.EASE_OUT, t, 0.0, 1.0, amplitude=1.0, period=0.0), out)
    # Weak amplitude is blended towards the crossing point; at amplitude 0 only the blend remains.
    weak = ease(V.ELASTIC, V.EASE_IN, t, 0.0, 2.0, amplitude=0.0, period=0.3)
    assert np.abs(weak[t < 0.9]).max() < 1e-12


def test_auto_easing_defaults():
    for kind in V.EASING_INTERPOLATIONS:
        code = V.INTERP_CODE[kind]
        expected = V.EASE_OUT if kind in ("back", "bounce", "elastic") else V.EASE_IN
        assert resolve_easing(code, V.EASE_AUTO) == expected
        t = np.linspace(0, 1, 11)
        np.testing.assert_array_equal(ease(code, V.EASE_AUTO, t, 0.0, 1.0), ease(code, expected, t, 0.0, 1.0))


def test_easing_segments_use_each_keys_parameters():
    keys = [Key("a", 0.0, 0.0, interp="back", easing="ease_in", back=3.0), Key("b", 2.0, 1.0, interp="elastic",
            amplitude=2.0, period_s=0.5), Key("c", 4.0, -1.0)]
    c = Curve.from_keys("c", keys)
    t = np.array([0.5, 3.0])
    assert c.sample(t)[0] == pytest.approx(ease(V.BACK, V.EASE_IN, 0.25, 0.0, 1.0, back=3.0))
    assert c.sample(t)[1] == pytest.approx(ease(V.ELASTIC, V.EASE_OUT, 0.5, 1.0, -2.0, amplitude=2.0, period=0.25))


def test_easing_rejects_unknown_codes():
    with pytest.raises(ValueError, match="easing kind code"):
        ease(V.BEZIER, V.EASE_IN, 0.5, 0, 1)
    with pytest.raises(ValueError, match="easing code"):
        ease(V.QUAD, 9, 0.5, 0, 1)


# ----------------------------------------------------------------------------- extrapolation
def test_linear_extrapolation_slopes():
    # Bezier end keys: along the handle on that side; linear: towards the neighbour; constant: flat.
    keys = [Key("a", 0.0, 1.0, handle_left=(-1.0, 0.5), handle_right=(0.5, 1.0), handle_left_type="free",
                handle_right_type="free"), Key("b", 2.0, 3.0, interp="linear")]
    c = Curve.from_keys("c", keys, extrapolation_before="linear", extrapolation_after="linear")
    assert c.sample([-2.0])[0] == pytest.approx(1.0 - 2 * 0.5)
    keys[1] = Key("b", 2.0, 3.0, interp="linear")
    keys[0] = replace(keys[0], interp="linear")
    c = Curve.from_keys("c", keys, extrapolation_before="linear", extrapolation_after="linear")
    np.testing.assert_allclose(c.sample([-1.0, 3.0]), [0.0, 4.0])
    keys[1] = Key("b", 2.0, 3.0, interp="constant")
    c = Curve.from_keys("c", keys, extrapolation_before="linear", extrapolation_after="linear")
    assert c.sample([5.0])[0] == 3.0


@pytest.mark.parametrize("path", [sample_curve, None])
def test_cycle_identities(path):
    times, values = np.array([0.0, 0.4, 1.0, 1.5]), np.array([0.0, 1.0, -0.5, 0.5])
    period, rise = 1.5, 0.5
    t = np.linspace(-0.7, 1.3, 97) + 1e-7
    for mode in ("cycle", "cycle_offset", "ping_pong"):
        c = curve(times, values, "bezier", extrapolation_before=mode, extrapolation_after=mode)
        f = (lambda x: c.sample(x)) if path else (lambda x: dense(c, x))
        base = f(t)
        if mode == "cycle":
            for k in (-3, -1, 1, 4):
                np.testing.assert_allclose(f(t + k * period), base, atol=1e-9)
        elif mode == "cycle_offset":
            for k in (-3, -1, 1, 4):
                np.testing.assert_allclose(f(t + k * period), base + k * rise, atol=1e-9)
        else:
            d = np.linspace(0.01, period - 0.01, 50)
            np.testing.assert_allclose(f(times[-1] + d), f(times[-1] - d), atol=1e-9)
            np.testing.assert_allclose(f(times[0] - d), f(times[0] + d), atol=1e-9)
            np.testing.assert_allclose(f(t + 2 * period), base, atol=1e-9)


def test_sides_extrapolate_independently():
    c = curve([0.0, 1.0], [0.0, 2.0], extrapolation_before="constant", extrapolation_after="linear")
    np.testing.assert_allclose(c.sample([-5.0, 3.0]), [0.0, 6.0])
    c = curve([0.0, 1.0], [0.0, 2.0], extrapolation_before="ping_pong", extrapolation_after="cycle_offset")
    np.testing.assert_allclose(c.sample([-0.25, 1.25]), [0.5, 2.5])


def test_nan_times_give_nan_and_shapes_are_checked():
    c = curve([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], "bezier")
    assert np.isnan(c.sample([np.nan])[0])
    assert np.isnan(dense(c, np.array([0.5, np.nan]))[1])
    with pytest.raises(ValueError, match="1-D array"):
        sample_curve(c, np.zeros((2, 2)))
    assert c.sample(np.zeros((2, 3))).shape == (2, 3)


def test_sampling_no_times_gives_no_values_even_after_dense_sampling():
    from animeditor.core.curves.curve import Curve

    c = Curve.from_arrays("o/location[0]", key_ids=["a", "b", "c"], times=[0.0, 1.0, 2.0], values=[0.0, 1.0, 0.0])
    c.sample(np.linspace(0, 2, 100_000))  # builds the cached dense table
    assert c.sample(np.empty(0)).shape == (0,)


def test_a_dense_sampler_whose_table_would_be_too_large_samples_per_call(monkeypatch):
    # The table has a node budget (hostile handles could ask for hundreds of nodes per segment):
    # past it, the sampler is sample_curve itself.
    import animeditor.core.curves.curve_eval as curve_eval

    rng = np.random.default_rng(8)
    times = np.cumsum(rng.uniform(0.05, 0.2, 3000))
    keys = [Key(str(i), float(t), float(v)) for i, (t, v) in enumerate(zip(times, rng.normal(size=3000)))]
    curve = Curve.from_keys("o/location[0]", keys)
    t = np.sort(rng.uniform(times[0], times[-1], 500))
    monkeypatch.setattr(curve_eval, "_DENSE_NODES_PER_SEGMENT", 0)   # budget: 4,096 nodes for 2,999 segments
    np.testing.assert_array_equal(dense_sampler(curve, 30.0)(t), sample_curve(curve, t, 30.0))
