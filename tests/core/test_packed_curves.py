import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from animeditor.core import vocabulary as V
from animeditor.core.curve import Curve
from animeditor.core.packed_curves import PackedCurves

_EXTRAPOLATIONS = st.sampled_from(V.EXTRAPOLATIONS)


@st.composite
def curves(draw):
    n = draw(st.integers(0, 6))
    times = np.cumsum(draw(st.lists(st.floats(0.05, 2.0), min_size=n, max_size=n))) - 1.0 if n else np.zeros(0)
    values = draw(st.lists(st.floats(-10, 10), min_size=n, max_size=n))
    interp = draw(st.lists(st.sampled_from(range(len(V.INTERPOLATIONS))), min_size=n, max_size=n))
    handles = draw(st.lists(st.sampled_from(range(len(V.HANDLE_TYPES))), min_size=n, max_size=n))
    return Curve.from_arrays(f"o/location[0]", key_ids=[f"k{i}" for i in range(n)], times=times, values=values,
                             interp=interp, handle_left_type=handles, handle_right_type=handles,
                             extrapolation_before=draw(_EXTRAPOLATIONS), extrapolation_after=draw(_EXTRAPOLATIONS))


@settings(max_examples=60)
@given(st.lists(curves(), min_size=1, max_size=8), st.lists(st.floats(-6, 8), min_size=1, max_size=5))
def test_packed_sampling_equals_each_curve_sampled_alone(cs, times):
    packed = PackedCurves(cs)
    for t in times + [float(c.times[0]) for c in cs if len(c)]:
        got = packed.sample_at(t)
        expect = np.array([c.sample(np.array([t]))[0] for c in cs])
        np.testing.assert_allclose(got, expect, rtol=0, atol=1e-9)


def test_constant_keys_switch_exactly_at_their_time():
    a = Curve.from_arrays("o/location[0]", key_ids=["a", "b"], times=[0.0, 1 / 3], values=[1.0, 2.0], interp=[0, 0])
    b = Curve.from_arrays("o/location[1]", key_ids=["a", "b"], times=[1 / 3, 0.5], values=[5.0, 6.0], interp=[0, 0])
    packed = PackedCurves([a, b])
    assert packed.sample_at(1 / 3).tolist() == [2.0, 5.0]
    assert packed.sample_at(np.nextafter(1 / 3, 0)).tolist() == [1.0, 5.0]
