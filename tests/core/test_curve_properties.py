"""Properties of F-curve evaluation over random curves (hypothesis)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from animeditor.core import vocabulary as V
from animeditor.core.curves.bezier_eval import segment_polynomials, solve_s
from animeditor.core.curves.curve import Curve, Key

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
values_st = st.floats(-100, 100, allow_nan=False)


@st.composite
def curves(draw, interps=V.INTERPOLATIONS, handle_types=V.HANDLE_TYPES, extrapolations=V.EXTRAPOLATIONS,
           min_keys=2):
    n = draw(st.integers(min_keys, 7))
    gaps = draw(st.lists(st.floats(0.05, 3.0), min_size=n - 1, max_size=n - 1))
    times = np.concatenate([[draw(st.floats(-10, 10))], gaps]).cumsum()
    keys = []
    for i, t in enumerate(times):
        gap = gaps[min(i, n - 2)]
        hl = (t - draw(st.floats(0, 2.5)) * gap, draw(values_st))
        hr = (t + draw(st.floats(0, 2.5)) * gap, draw(values_st))
        keys.append(Key(f"k{i}", float(t), draw(values_st), interp=draw(st.sampled_from(interps)),
                        easing=draw(st.sampled_from(V.EASINGS)), handle_left=hl, handle_right=hr,
                        handle_left_type=draw(st.sampled_from(handle_types)),
                        handle_right_type=draw(st.sampled_from(handle_types)),
                        back=draw(st.floats(0, 3)), amplitude=draw(st.floats(0, 3)),
                        period_s=draw(st.sampled_from([0.0, 0.05, 0.2, 1.0]))))
    return Curve.from_keys("c", keys, extrapolation_before=draw(st.sampled_from(extrapolations)),
                           extrapolation_after=draw(st.sampled_from(extrapolations)),
                           auto_smoothing=draw(st.sampled_from(V.AUTO_SMOOTHINGS)))


def both_paths(c: Curve, t: np.ndarray) -> list[np.ndarray]:
    """Values by per-sample solving and by the tabulated path (a fresh curve, many samples)."""
    reps = 64 * len(c) // max(len(t), 1) + 1
    return [c.sample(t), replace(c).sample(np.repeat(t, reps))[::reps]]


def scale(c: Curve) -> float:
    return max(1.0, np.abs(c.values).max(), np.abs(c.handle_left[:, 1]).max(), np.abs(c.handle_right[:, 1]).max())


@SETTINGS
@given(curves(interps=tuple(k for k in V.INTERPOLATIONS if k not in ("constant", "elastic")), min_keys=3))
def test_continuous_at_keys(c):
    # Constant segments jump by design; Blender's elastic easing starts or ends 2^-10 * amplitude
    # off its key (its exponential envelope is not rescaled like expo's), see test_elastic_jump.
    eps = 1e-12
    inner = c.times[1:-1]
    # Where a Bezier handle has (nearly) no time length, x'(s) vanishes at the key and the value
    # approaches the key like a square or cube root of the distance: continuous, but not Lipschitz;
    # so does circ easing (a quarter circle) at its vertical end.
    cx, _ = segment_polynomials(c.times, c.values, c.handle_left, c.handle_right)
    length = np.diff(c.times)
    bezier = c.interp[:-1] == V.BEZIER
    circ = c.interp[:-1] == V.CIRC
    steep_end = (bezier & ((cx[1] + 2 * cx[2] + 3 * cx[3]) < 1e-2 * length)) | circ
    steep_start = (bezier & (cx[1] < 1e-2 * length)) | circ
    tol_left = np.where(steep_end[:-1], 1e-3, 1e-6) * scale(c)
    tol_right = np.where(steep_start[1:], 1e-3, 1e-6) * scale(c)
    for f in both_paths(c, np.concatenate([inner - eps, inner, inner + eps])):
        left, at, right = np.split(f, 3)
        np.testing.assert_array_equal(at, c.values[1:-1])
        assert (np.abs(left - at) <= tol_left).all() and (np.abs(right - at) <= tol_right).all()


def test_elastic_jump_is_bounded_by_blenders_envelope():
    c = Curve.from_keys("c", [Key("a", 0, 0, interp="elastic", easing="ease_out", amplitude=2.0),
                              Key("b", 1, 1, interp="elastic", easing="ease_in", amplitude=2.0), Key("c", 2, 0)])
    # 1.5e-4 frames either side (24 fps): just outside Blender's 1e-4-frame key snap, where the jump
    # shows; within the band Blender 3.4.1 gives the key's value (checked: 1.0 at 24 -+ 2^-17 frames).
    d = 1.5e-4 / 24
    near = c.sample([1 - d, 1 + d])
    assert 0 < abs(near[0] - 1.0) <= 2.0 * 2 ** -10 and 0 < abs(near[1] - 1.0) <= 2.0 * 2 ** -10
    assert c.sample([1 - 1e-12, 1 + 1e-12]).tolist() == [1.0, 1.0]


@SETTINGS
@given(curves(interps=("bezier",)))
def test_corrected_segments_are_functions_of_time(c):
    cx, _ = segment_polynomials(c.times, c.values, c.handle_left, c.handle_right)
    s = np.linspace(0, 1, 257)[:, None]
    x_prime = (3 * cx[3] * s + 2 * cx[2]) * s + cx[1]
    assert (x_prime >= -1e-9 * (c.times[-1] - c.times[0])).all()
    # Solving dense sorted times gives non-decreasing parameters within every segment.
    for i in range(len(c) - 1):
        t = np.linspace(c.times[i], c.times[i + 1], 301)
        s_i = solve_s(np.repeat(cx[:, i:i + 1], t.size, axis=1), t, np.full(t.size, c.times[i + 1]))
        assert s_i[0] == 0.0 and s_i[-1] == 1.0
        assert (np.diff(s_i) >= -1e-9).all()


@SETTINGS
@given(curves(interps=("bezier",), handle_types=("auto_clamped",)))
def test_auto_clamped_never_overshoots_its_neighbours(c):
    for i in range(len(c) - 1):
        t = np.linspace(c.times[i], c.times[i + 1], 97)
        lo, hi = sorted(c.values[i:i + 2])
        tol = 1e-12 * scale(c)
        for f in both_paths(c, t):
            assert lo - tol <= f.min() and f.max() <= hi + tol


def offsets(c: Curve, rng, k=40):
    """Times inside the key range, away from keys (constant steps and elastic ends jump there)."""
    t = rng.uniform(c.times[0], c.times[-1], 4 * k)
    far = np.min(np.abs(t[:, None] - c.times[None, :]), axis=1) > 1e-6
    return t[far][:k]


@SETTINGS
@given(curves(extrapolations=("cycle",)), st.integers(0, 2 ** 31))
def test_cycle_repeats_the_key_range(c, seed):
    period = c.times[-1] - c.times[0]
    t = offsets(c, np.random.default_rng(seed))
    for k in (-2, -1, 1, 3):
        np.testing.assert_allclose(c.sample(t + k * period), c.sample(t), atol=1e-9 * scale(c))


@SETTINGS
@given(curves(extrapolations=("cycle_offset",)), st.integers(0, 2 ** 31))
def test_cycle_offset_repeats_shifted_by_the_rise(c, seed):
    period = c.times[-1] - c.times[0]
    rise = c.values[-1] - c.values[0]
    t = offsets(c, np.random.default_rng(seed))
    for k in (-2, -1, 1, 3):
        np.testing.assert_allclose(c.sample(t + k * period), c.sample(t) + k * rise, atol=1e-9 * scale(c) * (1 + abs(k)))


@SETTINGS
@given(curves(extrapolations=("ping_pong",)), st.integers(0, 2 ** 31))
def test_ping_pong_mirrors_at_both_ends(c, seed):
    d = offsets(c, np.random.default_rng(seed)) - c.times[0]  # 0 < d < period
    tol = 1e-9 * scale(c)
    np.testing.assert_allclose(c.sample(c.times[-1] + d), c.sample(c.times[-1] - d), atol=tol)
    np.testing.assert_allclose(c.sample(c.times[0] - d), c.sample(c.times[0] + d), atol=tol)


@SETTINGS
@given(curves(extrapolations=("constant", "linear")), st.integers(0, 2 ** 31))
def test_outside_the_keys_constant_is_flat_and_linear_is_straight(c, seed):
    rng = np.random.default_rng(seed)
    for side, key in ((c.extrapolation_before, 0), (c.extrapolation_after, -1)):
        direction = -1.0 if key == 0 else 1.0
        d = rng.uniform(0, 10, 20)
        f = c.sample(c.times[key] + direction * d)
        if side == "constant":
            np.testing.assert_array_equal(f, np.full(20, c.values[key]))
        else:
            slope = (f - c.values[key]) / (direction * d)
            np.testing.assert_allclose(slope, slope[0], rtol=1e-9, atol=1e-9 * scale(c))


@SETTINGS
@given(curves(), st.integers(0, 2 ** 31))
def test_tabulated_and_solved_paths_agree_and_order_does_not_matter(c, seed):
    rng = np.random.default_rng(seed)
    span = c.times[-1] - c.times[0]
    t = rng.uniform(c.times[0] - span, c.times[-1] + span, 200)
    solved, tabulated = both_paths(c, t)
    np.testing.assert_allclose(tabulated, solved, atol=1e-8 * scale(c))
    order = np.argsort(t)
    np.testing.assert_array_equal(c.sample(t[order]), solved[order])
