"""Every fast evaluation path against the plain reference evaluator (``core.curves.reference``).

The paths: ``Curve.sample`` (empty and one-key curves, the all-linear ``np.interp`` path, the
tabulated all-Bezier path for dense samples, the general per-segment path for sparse samples and
single times, small and large batches of the iterative solver), the ``curve_eval`` functions
(``cycle_time``, ``extrapolation_slope``, ``evaluate_segments`` with and without precomputed
polynomials) and the packed per-frame evaluator (rows of every state: constant and linear rows,
Bezier pieces equal in time, pieces equal in s, solver rows, easing rows, cycling and linear
extrapolation, a pack that takes over an earlier pack's rows). Curves come from hypothesis (random
key times, values, handles and handle types, interpolations, easings and their parameters,
extrapolations, auto smoothing) and from hand-picked cases, including the Blender-checked ones.

Agreement is to 1e-9 of the curve's scale. Where a Bezier segment's x'(s) nearly vanishes,
float64 only fixes s up to the times that round to t; there the value must lie within the values
at t +- ``TIME_ERROR`` inside the same segment (:func:`reference.sample_range`), no wider.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from animeditor.core import vocabulary as V
from animeditor.core.curves import reference as R
from animeditor.core.curves.bezier_eval import segment_polynomials
from animeditor.core.curves.curve import Curve
from animeditor.core.curves.curve_eval import cycle_time, evaluate_segments, extrapolation_slope, sample_curve
from animeditor.core.curves.packed_curves import PackedCurves
from tests.core import test_blender_fcurves as blender_cases

TOLERANCE = 1e-9
TIME_ERROR = 1e-13  # seconds, times (1 + |t|): how well float64 pins x(s) = t


def scale_of(curve: Curve) -> float:
    if not len(curve):
        return 1.0
    heights = np.concatenate([curve.values, curve.handle_left[:, 1], curve.handle_right[:, 1]])
    return max(1.0, float(np.abs(heights).max()))


def assert_matches_reference(curve: Curve, times, got, what: str = "", fps: float = 24.0) -> None:
    """``got`` (values at ``times``) equals the reference evaluator (at ``fps``) to TOLERANCE of the curve's scale."""
    times = np.asarray(times, dtype=np.float64).reshape(-1)
    got = np.asarray(got, dtype=np.float64).reshape(-1)
    tol = TOLERANCE * scale_of(curve)
    for t, value in zip(times.tolist(), got.tolist()):
        low, high = R.sample_range(curve, t, TIME_ERROR * (1.0 + abs(t)), fps)
        ok = low - tol <= value <= high + tol
        assert ok, (f"{what}: at t={t!r} got {value!r}, reference {R.sample(curve, t, fps)!r} "
                    f"(range {low!r}..{high!r}, tolerance {tol:g}); curve {curve!r}")


# ----------------------------------------------------------------------------- generated curves
@st.composite
def curves(draw, min_keys: int = 0, max_keys: int = 7, interps=None):
    """Random curves: every interpolation, easing, handle type, extrapolation and smoothing; free and
    aligned handles anywhere (steep, flat, reaching past their neighbours, near-stationary x(s))."""
    n = draw(st.integers(min_keys, max_keys))
    gaps = draw(st.lists(st.floats(0.01, 2.0), min_size=n, max_size=n))
    times = np.cumsum(gaps) - draw(st.floats(0.0, 3.0)) if n else np.zeros(0)
    values = np.array(draw(st.lists(st.floats(-10, 10), min_size=n, max_size=n)))
    codes = interps if interps is not None else range(len(V.INTERPOLATIONS))
    interp = draw(st.lists(st.sampled_from(codes), min_size=n, max_size=n))
    easing = draw(st.lists(st.sampled_from(range(len(V.EASINGS))), min_size=n, max_size=n))
    types = st.sampled_from(range(len(V.HANDLE_TYPES)))
    left_type = draw(st.lists(types, min_size=n, max_size=n))
    right_type = left_type if draw(st.booleans()) else draw(st.lists(types, min_size=n, max_size=n))
    reach, lift = st.floats(0.0, 3.0), st.floats(-20, 20)
    hl = np.stack([times - np.array(draw(st.lists(reach, min_size=n, max_size=n))),
                   values + np.array(draw(st.lists(lift, min_size=n, max_size=n)))], axis=1).reshape(n, 2)
    hr = np.stack([times + np.array(draw(st.lists(reach, min_size=n, max_size=n))),
                   values + np.array(draw(st.lists(lift, min_size=n, max_size=n)))], axis=1).reshape(n, 2)
    floats = lambda lo, hi: np.array(draw(st.lists(st.floats(lo, hi), min_size=n, max_size=n)))  # noqa: E731
    return Curve.from_arrays(
        "o/location[0]", key_ids=[f"k{i}" for i in range(n)], times=times, values=values,
        handle_left=hl, handle_right=hr, handle_left_type=left_type, handle_right_type=right_type,
        interp=interp, easing=easing, back=floats(0.0, 3.0), amplitude=floats(0.0, 3.0),
        period_s=floats(0.0, 0.5) * draw(st.sampled_from([0.0, 1.0])),
        extrapolation_before=draw(st.sampled_from(V.EXTRAPOLATIONS)),
        extrapolation_after=draw(st.sampled_from(V.EXTRAPOLATIONS)),
        auto_smoothing=draw(st.sampled_from(V.AUTO_SMOOTHINGS)))


def probe_times(curve: Curve, fractions) -> np.ndarray:
    """Times across the keys and well beyond them on both sides, and every key time."""
    lo, hi = curve.time_range()
    span = max(hi - lo, 0.5)
    spread = [lo - 2.5 * span + f * 6.0 * span for f in fractions]
    return np.array(spread + curve.times.tolist())


fractions = st.lists(st.floats(0.0, 1.0), min_size=1, max_size=12)


@settings(max_examples=150, deadline=None)
@given(curves(), fractions)
def test_sample_of_single_times_and_sparse_batches(curve, fs):
    t = probe_times(curve, fs)
    for ti in t.tolist():  # one time per call: the general per-segment path, the solver on floats
        assert_matches_reference(curve, [ti], curve.sample(ti), "single time")
    assert_matches_reference(curve, t, curve.sample(t), "sparse batch")
    assert_matches_reference(curve, t, sample_curve(curve, t), "sample_curve")
    shuffled = t[::-1].reshape(-1, 1)  # any order and shape
    assert_matches_reference(curve, shuffled, curve.sample(shuffled), "reversed 2-D batch")


@settings(max_examples=60, deadline=None)
@given(curves(min_keys=2), fractions)
def test_sample_of_dense_batches(curve, fs):
    # >= 64 samples per segment: the tabulated path for all-Bezier curves; > 32 roots: the vectorised solver
    lo, hi = curve.time_range()
    span = hi - lo
    dense = np.linspace(lo - span, hi + span, 192 * len(curve) + 40)
    t = np.concatenate([dense, probe_times(curve, fs)])
    assert_matches_reference(curve, t, curve.sample(t), "dense batch")


@settings(max_examples=60, deadline=None)
@given(curves(min_keys=2, interps=[V.BEZIER]), fractions)
def test_all_bezier_curves_dense_and_again_from_the_cached_table(curve, fs):
    lo, hi = curve.time_range()
    t = np.concatenate([np.linspace(lo - 0.5, hi + 0.5, 160 * len(curve)), probe_times(curve, fs)])
    first = curve.sample(t)
    assert_matches_reference(curve, t, first, "all-Bezier, dense")
    np.testing.assert_array_equal(curve.sample(t), first)  # the cached table gives the same values


@settings(max_examples=60, deadline=None)
@given(curves(min_keys=2, interps=[V.LINEAR]), fractions)
def test_all_linear_curves(curve, fs):
    t = probe_times(curve, fs)
    assert_matches_reference(curve, t, curve.sample(t), "all-linear")


@settings(max_examples=80, deadline=None)
@given(curves(min_keys=2), fractions)
def test_curve_eval_functions(curve, fs):
    t = probe_times(curve, fs)
    tau, offset = cycle_time(curve, t)
    expect = [R.cycle_time(curve, ti) for ti in t.tolist()]
    assert tau.tolist() == [e[0] for e in expect]  # the same arithmetic: the same bits
    assert (np.zeros(t.shape) if offset is None else offset).tolist() == [e[1] for e in expect]
    for side, (end, towards) in enumerate(((0, 1), (len(curve) - 1, -1))):
        x = float(curve.times[end])
        slope = R.extrapolate(curve, x + 1.0, end, towards, linear=True) - float(curve.values[end])
        assert extrapolation_slope(curve, side) == pytest.approx(slope, rel=1e-12, abs=1e-12)
    # evaluate_segments: any segment at any time inside it, with and without precomputed polynomials
    inside = (t >= curve.times[0]) & (t <= curve.times[-1])
    ti = t[inside]
    seg = np.clip(np.searchsorted(curve.times, ti, side="right") - 1, 0, len(curve) - 2)
    polynomials = segment_polynomials(curve.times, curve.values, curve.handle_left, curve.handle_right)
    # (a time on the segment's end key is the segment's own value there, not the next key's)
    tol = TOLERANCE * scale_of(curve)
    expect = [R.interpolate_range(curve, int(i), x, TIME_ERROR * (1.0 + abs(x))) for i, x in zip(seg, ti.tolist())]
    for got in (evaluate_segments(curve, ti, seg), evaluate_segments(curve, ti, seg, polynomials)):
        for value, x, (ref, low, high) in zip(got.tolist(), ti.tolist(), expect):
            assert low - tol <= value <= high + tol, (x, value, ref, curve)


def test_empty_and_one_key_curves():
    empty = Curve.from_arrays("o/location[0]", key_ids=[], times=[], values=[])
    one = Curve.from_arrays("o/location[0]", key_ids=["a"], times=[1.0], values=[3.0], extrapolation_after="linear")
    t = np.array([-1.0, 1.0, 5.0])
    assert_matches_reference(empty, t, empty.sample(t), "empty")
    assert_matches_reference(one, t, one.sample(t), "one key")
    assert R.sample(empty, 1.0) == 0.0 and R.sample(one, 9.0) == 3.0


# ----------------------------------------------------------------------------- hand-picked
def _bezier(x1, x2, target="o/location[0]", **settings):
    """One segment from (0, 0) to (1, 1) with free handles at times x1 and x2."""
    free = V.HANDLE_CODE["free"]
    return Curve.from_arrays(target, key_ids=["a", "b"], times=[0.0, 1.0], values=[0.0, 1.0], interp=[V.BEZIER] * 2,
                             handle_left=[[-0.3, 0.0], [x2, 0.2]], handle_right=[[x1, 0.9], [1.3, 1.0]],
                             handle_left_type=[free] * 2, handle_right_type=[free] * 2, **settings)


def _keys(interp, target, **settings):
    n = len(interp)
    rng = np.random.default_rng(n)
    return Curve.from_arrays(target, key_ids=[f"k{i}" for i in range(n)], times=np.cumsum(rng.uniform(0.1, 0.6, n)) - 1,
                             values=rng.normal(size=n) * 3, interp=interp, **settings)


def hand_picked():
    ease = V.INTERP_CODE
    return [
        _bezier(0.3, 0.7, "a/location[0]"),                        # pieces equal in time
        _bezier(0.99, 0.0, "a/location[1]"),                       # pieces equal in s
        _bezier(1.0, 0.0, "a/location[2]"),                        # x'(s) vanishes inside: the solver
        _bezier(0.0, 1.0, "b/location[0]"),                        # zero-length handles at both keys
        _bezier(0.0, 0.5, "b/location[1]", extrapolation_before="linear", extrapolation_after="cycle_offset"),
        _bezier(2.5, -1.5, "b/location[2]", extrapolation_before="ping_pong", extrapolation_after="cycle"),
        _keys([V.CONSTANT] * 5, "c/location[0]", extrapolation_before="cycle", extrapolation_after="ping_pong"),
        _keys([V.LINEAR] * 5, "c/location[1]", extrapolation_before="linear", extrapolation_after="linear"),
        _keys([ease["elastic"], ease["bounce"], ease["back"], ease["expo"], V.BEZIER, 0], "c/location[2]",
              easing=[3, 1, 2, 0, 0, 0], extrapolation_after="cycle_offset"),
        _keys([ease[k] for k in ("sine", "quad", "cubic", "quart", "quint", "circ")] + [V.LINEAR], "d/location[0]",
              easing=[1, 2, 3, 1, 2, 3, 0], extrapolation_before="linear"),
        _keys([V.BEZIER, V.CONSTANT, V.LINEAR, V.BEZIER], "d/location[1]", extrapolation_after="linear"),
        Curve.from_arrays("d/location[2]", key_ids=[], times=[], values=[]),
        Curve.from_arrays("e/location[0]", key_ids=["a"], times=[0.25], values=[-2.0], extrapolation_after="linear"),
    ]


def test_hand_picked_curves_on_every_path():
    for curve in hand_picked():
        lo, hi = curve.time_range()
        t = np.concatenate([np.linspace(lo - 2.0, hi + 2.0, 257), curve.times])
        assert_matches_reference(curve, t, curve.sample(t), curve.target)
        dense = np.linspace(lo - 2.0, hi + 2.0, 200 * max(len(curve), 1) + 1)
        assert_matches_reference(curve, dense, curve.sample(dense), curve.target + " dense")
        for ti in t[::16].tolist():
            assert_matches_reference(curve, [ti], curve.sample(ti), curve.target + " single")


# ----------------------------------------------------------------------------- edges
FPS_CHOICES = st.sampled_from([12.0, 23.976, 24.0, 30.0, 60.0])


def edge_times(curve: Curve, fps: float, cycles) -> np.ndarray:
    """Every key's image ``cycles`` periods away, and 0.5e-4 / 1.5e-4 / 2^-17 frames either side."""
    period = float(curve.times[-1] - curve.times[0])
    images = np.concatenate([curve.times + k * period for k in cycles])
    offsets = np.array([0.0, 0.5e-4, -0.5e-4, 1.5e-4, -1.5e-4, 2.0 ** -17, -(2.0 ** -17)]) / fps
    return np.sort((images[:, None] + offsets[None, :]).reshape(-1))


@settings(max_examples=80, deadline=None)
@given(curves(min_keys=2), FPS_CHOICES, st.lists(st.integers(-4, 4), min_size=1, max_size=3, unique=True))
def test_key_bands_and_cycle_seams_on_every_path(curve, fps, cycles):
    """Times on cycle seams, within 1e-4 frames of keys (and of their images in other cycles) and
    just outside: one time, sorted and shuffled batches, dense batches and the packed frame equal
    the reference at the same fps."""
    t = edge_times(curve, fps, cycles)
    for ti in t.tolist():
        assert_matches_reference(curve, [ti], curve.sample(ti, fps=fps), "single time", fps)
    assert_matches_reference(curve, t, curve.sample(t, fps=fps), "sorted batch", fps)
    assert_matches_reference(curve, t[::-1], curve.sample(t[::-1], fps=fps), "reversed batch", fps)
    reps = 256 * len(curve) // len(t) + 1
    assert_matches_reference(curve, t, curve.sample(np.repeat(t, reps), fps=fps)[::reps], "dense", fps)
    packed = PackedCurves([curve], fps=fps)
    assert_matches_reference(curve, t, [packed.sample_at(x)[0] for x in t.tolist()], "packed", fps)


@settings(max_examples=80, deadline=None)
@given(curves(min_keys=2), FPS_CHOICES, st.integers(-6, 6))
def test_reference_seams_land_on_the_end_keys(curve, fps, k):
    """A whole number of periods from a cycling end (computed from frames, as a caller would) maps
    exactly onto the key Blender's fcm_cycles_time takes, with cycle_offset's whole rises."""
    first, last = float(curve.times[0]), float(curve.times[-1])
    period = last - first
    rise = float(curve.values[-1] - curve.values[0])
    for side, home, away, mode in ((1, last, first, curve.extrapolation_after),
                                   (-1, first, last, curve.extrapolation_before)):
        if mode not in ("cycle", "cycle_offset", "ping_pong") or k == 0:
            continue
        n = abs(k)
        t = (home * fps + side * n * period * fps) / fps
        mapped, offset = R.cycle_time(curve, t)
        expect = away if mode == "ping_pong" and n % 2 else home
        assert mapped == expect, (mode, side, n, t, mapped, expect)
        assert offset == (side * n * rise if mode == "cycle_offset" else 0.0)
        tau, fast_offset = cycle_time(curve, np.array([t]))
        assert tau[0] == mapped and (0.0 if fast_offset is None else fast_offset[0]) == offset


# ----------------------------------------------------------------------------- packed
def assert_packed_matches_reference(packed: PackedCurves, cs, times) -> None:
    for t in times:
        got = packed.sample_at(float(t))
        for curve, value in zip(cs, got.tolist()):
            assert_matches_reference(curve, [t], [value], f"packed {curve.target}")


@settings(max_examples=60, deadline=None)
@given(st.lists(curves(), min_size=1, max_size=6), st.lists(st.floats(-6, 8), min_size=1, max_size=6))
def test_packed_curves_at_single_times(cs, times):
    packed = PackedCurves(cs)
    probe = times + [float(t) for c in cs for t in c.times]
    assert_packed_matches_reference(packed, cs, probe)
    # a later pack takes over the rows (and pieces) of the curves it shares with this one
    again = PackedCurves(cs[::-1], previous=packed)
    assert_packed_matches_reference(again, cs[::-1], probe)


def test_packed_rows_of_every_state():
    cs = hand_picked()
    packed = PackedCurves(cs)
    probe = np.concatenate([np.linspace(-3.0, 4.0, 141), np.concatenate([c.times for c in cs])])
    assert_packed_matches_reference(packed, cs, probe)
    states = {s for row in packed.segment_states() for s in row}
    assert states >= {"ready", "searched", "solved", "eased"}, states
    stats = packed.stats()
    assert stats["untabulated"] == 0 and stats["stored_pieces"] > 2
    # the same pack again after an edit of one curve: shared rows and a fresh one
    edited = list(cs)
    edited[0] = _bezier(0.2, 0.6, "a/location[0]")
    second = PackedCurves(edited, previous=packed)
    assert second.segment_states()[0] == ("untabulated",) and second.segment_states()[1] == ("searched",)
    assert_packed_matches_reference(second, edited, probe)


# ----------------------------------------------------------------------------- Blender's cases
def test_blender_checked_cases_agree_with_the_reference():
    """The curves of test_blender_fcurves (fixture answers from Blender 3.4): the fast paths equal
    the reference (that test checks both against Blender's values)."""
    specs = blender_cases.all_cases()
    packed_curves = []
    for spec in specs:
        curve = blender_cases.to_curve(spec)
        t = np.array(spec["frames"]) / blender_cases.FPS
        assert_matches_reference(curve, t, curve.sample(t), spec["name"])
        reps = 256 * len(curve) // max(len(t), 1) + 1  # dense: the tabulated path for all-Bezier curves
        assert_matches_reference(curve, t, curve.sample(np.repeat(t, reps))[::reps], spec["name"] + " dense")
        packed_curves.append((curve, t))
    packed = PackedCurves([c for c, _ in packed_curves])
    frames = sorted({float(x) for _, t in packed_curves for x in t[::3]})
    assert_packed_matches_reference(packed, [c for c, _ in packed_curves], frames[::4])
