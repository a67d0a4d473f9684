import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from animeditor.core.curves.bezier_eval import segment_polynomials, solve_s
from animeditor.core.curves.bezier_inverse import BezierInverse
from animeditor.core.curves.curve import Curve


@settings(max_examples=40)
@given(st.integers(0, 2**32 - 1), st.sampled_from(["auto", "auto_clamped", "free", "vector"]))
def test_tabulated_inverse_agrees_with_the_solver(seed, handle):
    rng = np.random.default_rng(seed)
    n = 12
    times = np.cumsum(rng.uniform(0.01, 2.0, n))
    from animeditor.core import vocabulary as V

    code = V.HANDLE_CODE[handle]
    hl = np.stack([times - rng.uniform(0, 1.5, n), rng.normal(size=n)], axis=1)
    hr = np.stack([times + rng.uniform(0, 1.5, n), rng.normal(size=n)], axis=1)
    c = Curve.from_arrays("o/location[0]", key_ids=[f"k{i}" for i in range(n)], times=times,
                          values=rng.normal(size=n), handle_left=hl, handle_right=hr,
                          handle_left_type=[code] * n, handle_right_type=[code] * n)
    cx, _ = segment_polynomials(c.times, c.values, c.handle_left, c.handle_right)
    inverse = BezierInverse(cx, np.ones(n - 1, dtype=bool))
    segs = np.flatnonzero(inverse.fast)
    if not segs.size:
        return
    seg = np.repeat(segs, 50)
    t = c.times[seg] + rng.uniform(0, 1, seg.size) * (c.times[seg + 1] - c.times[seg])
    np.testing.assert_allclose(inverse.solve(seg, t), solve_s(cx[:, seg], t, c.times[seg + 1]), rtol=0, atol=1e-12)


def test_ill_conditioned_segments_are_left_to_the_solver():
    # handles clipped to the full segment length make x'(1/2) = 0: not tabulated
    cx = np.array([[0.0], [3.0], [-6.0], [4.0]])  # x(s) = 3s - 6s^2 + 4s^3 = ((2s-1)^3 + 1)/2
    assert not BezierInverse(cx, np.array([True])).fast[0]
    assert not BezierInverse(np.array([[0.0], [1.0], [0.0], [0.0]]), np.array([False])).fast[0]


def test_nearly_stationary_segments_are_cut_equal_in_s():
    # x(s) = ((2s-1)^3 + 1)/2 + a s: x'(1/2) = a, a thousandth of the mean slope and below
    for a in (3e-3, 2e-4):
        cx = np.array([[0.0], [3.0 + a], [-6.0], [4.0]])
        inverse = BezierInverse(cx, np.array([True]))
        assert inverse.fast[0] and inverse.by_parameter[0]
        t = np.linspace(0.0, 1.0 + a, 2001)
        seg = np.zeros(t.size, dtype=np.intp)
        s = inverse.solve(seg, t)
        np.testing.assert_allclose(s, solve_s(np.repeat(cx, t.size, axis=1), t, np.full(t.size, 1.0 + a)),
                                   rtol=0, atol=1e-12)
