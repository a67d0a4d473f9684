import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve
from animeditor.core.curves.packed_curves import PackedCurves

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
    # Blender: a time inside the keys within 1e-4 frames of a key is on it (a's last key), one
    # before the first key is extrapolated (b's); 1.5e-4 frames before, a holds its left key.
    assert packed.sample_at(np.nextafter(1 / 3, 0)).tolist() == [2.0, 5.0]
    assert packed.sample_at(1 / 3 - 0.9e-4 / 24).tolist() == [2.0, 5.0]
    assert packed.sample_at(1 / 3 - 1.5e-4 / 24).tolist() == [1.0, 5.0]
    assert PackedCurves([a, b], fps=12.0).sample_at(1 / 3 - 1.5e-4 / 24).tolist() == [2.0, 5.0]  # 0.75e-4 frames


@st.composite
def free_handle_curves(draw):
    """Bezier curves with free handles anywhere: steep, flat and near-stationary x(s) included."""
    n = draw(st.integers(2, 7))
    times = np.cumsum(draw(st.lists(st.floats(0.05, 2.0), min_size=n, max_size=n)))
    values = np.array(draw(st.lists(st.floats(-10, 10), min_size=n, max_size=n)))
    reach = st.floats(0.0, 3.0)
    left = np.array(draw(st.lists(reach, min_size=n, max_size=n)))
    right = np.array(draw(st.lists(reach, min_size=n, max_size=n)))
    lift = st.floats(-20, 20)
    hl = np.stack([times - left, values + np.array(draw(st.lists(lift, min_size=n, max_size=n)))], axis=1)
    hr = np.stack([times + right, values + np.array(draw(st.lists(lift, min_size=n, max_size=n)))], axis=1)
    free = V.HANDLE_CODE["free"]
    return Curve.from_arrays("o/location[0]", key_ids=[f"k{i}" for i in range(n)], times=times, values=values,
                             interp=[V.BEZIER] * n, handle_left=hl, handle_right=hr,
                             handle_left_type=[free] * n, handle_right_type=[free] * n)


@settings(max_examples=80)
@given(st.lists(free_handle_curves(), min_size=1, max_size=5), st.lists(st.floats(0, 1), min_size=1, max_size=8))
def test_packed_bezier_sampling_matches_to_float_resolution(cs, fractions):
    packed = PackedCurves(cs)
    end = max(float(c.times[-1]) for c in cs)
    for t in [f * end for f in fractions] + [float(t) for c in cs for t in c.times]:
        expect = np.array([c.sample(np.array([t]))[0] for c in cs])
        np.testing.assert_allclose(packed.sample_at(t), expect, rtol=0, atol=1e-10)


def _bezier(x1, x2, target="o/location[0]"):
    """One segment from (0, 0) to (1, 1) with free handles at times x1 and x2."""
    free = V.HANDLE_CODE["free"]
    return Curve.from_arrays(target, key_ids=["a", "b"], times=[0.0, 1.0], values=[0.0, 1.0], interp=[V.BEZIER] * 2,
                             handle_left=[[-0.3, 0.0], [x2, 0.2]], handle_right=[[x1, 0.9], [1.3, 1.0]],
                             handle_left_type=[free] * 2, handle_right_type=[free] * 2)


def test_each_kind_of_segment_takes_its_path_and_agrees():
    # x(s) = 3 x1 s (1-s)^2 + 3 x2 s^2 (1-s) + s^3: min x' = 3(x1 + x2 - ...) — from steep to stationary
    easy, flat, stationary = _bezier(0.3, 0.7), _bezier(0.99, 0.0), _bezier(1.0, 0.0)
    eased = Curve.from_arrays("o/location[1]", key_ids=["a", "b"], times=[0.0, 1.0], values=[2.0, 5.0],
                              interp=[V.INTERP_CODE["bounce"], 0])
    packed = PackedCurves([easy, flat, stationary, eased])
    for t in np.linspace(0.0, 1.0, 41):
        got = packed.sample_at(float(t))
        expect = np.array([c.sample(np.array([t]))[0] for c in (easy, flat, stationary, eased)])
        np.testing.assert_allclose(got, expect, rtol=0, atol=1e-12)
        assert got[2] == expect[2] and got[3] == expect[3]  # the solver's own code: the same bits
    assert packed.segment_states() == [("ready",), ("searched",), ("solved",), ("eased",)]


def test_rows_of_unchanged_curves_survive_an_edit():
    from animeditor.core.document import Document
    from animeditor.core.curves.packed_curves import packed_curves_for
    from animeditor.core.scene_object import SceneObject

    doc = Document(fps=24, frame_start=0, frame_end=48)
    doc.apply_patch({("objects", "o"): SceneObject("O"), ("curves", "a"): _bezier(0.3, 0.7),
                     ("curves", "b"): _bezier(0.99, 0.0, "o/location[1]")})
    first = packed_curves_for(doc)
    first.sample_at(0.5)  # tabulates both segments
    assert first.segment_states() == [("ready",), ("searched",)]
    doc.apply_patch({("curves", "a"): _bezier(0.2, 0.6)})
    second = packed_curves_for(doc)
    assert second is not first
    assert second.segment_states() == [("untabulated",), ("searched",)]
    for t in (0.25, 0.5, 0.9):
        expect = [c.sample(np.array([t]))[0] for c in doc.curves.values()]
        np.testing.assert_allclose(second.sample_at(t), expect, rtol=0, atol=1e-12)


def test_many_keys_and_a_compacted_store():
    rng = np.random.default_rng(3)
    n = 3000
    times = np.cumsum(rng.uniform(0.001, 0.01, n))
    long = Curve.from_arrays("o/location[0]", key_ids=[f"k{i}" for i in range(n)], times=times,
                             values=rng.normal(size=n), interp=rng.integers(0, 3, n))
    short = _bezier(0.3, 0.7, "o/location[1]")
    first = PackedCurves([long, short])
    # garbage of past edits (pieces of curves no pack uses any more), put straight into the store
    first._store.append(np.zeros((9, 70_000)), np.zeros(70_000), np.zeros(70_000))
    assert first.stats()["stored_pieces"] >= 70_000
    probe = np.concatenate([rng.uniform(-0.5, times[-1] + 0.5, 300), times[::37]])
    for t in probe[:100]:
        first.sample_at(float(t))
    second = PackedCurves([long, short], previous=first)
    assert second.stats()["stored_pieces"] < 70_000 <= first.stats()["stored_pieces"]  # compacted, not shared
    for t in probe:
        expect = [long.sample(np.array([t]))[0], short.sample(np.array([t]))[0]]
        np.testing.assert_allclose(second.sample_at(float(t)), expect, rtol=0, atol=1e-12)


@settings(max_examples=60)
@given(st.lists(curves(), min_size=1, max_size=8), st.lists(st.floats(-6, 8), min_size=1, max_size=12))
def test_sample_many_is_sample_at_at_each_time_to_the_bit(cs, times):
    times = times + [float(c.times[0]) for c in cs if len(c)] + [float(c.times[-1]) for c in cs if len(c)]
    times += [float(np.nextafter(c.times[0], 9.0)) + 0.5e-4 / 24 for c in cs if len(c)]   # inside the key snap
    many = PackedCurves(cs, fps=24.0).sample_many(times)
    single = PackedCurves(cs, fps=24.0)     # a fresh pack: tabulated in another order
    assert many.shape == (len(times), len(cs))
    for j, t in enumerate(times):
        assert np.array_equal(many[j], single.sample_at(t)), t


def test_sample_many_covers_every_row_kind_and_non_finite_times():
    easy, flat, stationary = _bezier(0.3, 0.7), _bezier(0.99, 0.0), _bezier(1.0, 0.0)
    eased = Curve.from_arrays("o/location[1]", key_ids=["a", "b"], times=[0.0, 1.0], values=[2.0, 5.0],
                              interp=[V.INTERP_CODE["bounce"], 0], extrapolation_after="cycle")
    cs = [easy, flat, stationary, eased, Curve.from_arrays("o/location[2]", key_ids=[], times=[], values=[])]
    times = np.linspace(-0.5, 2.5, 61)
    many = PackedCurves(cs).sample_many(times)
    single = PackedCurves(cs)
    for j, t in enumerate(times):
        assert np.array_equal(many[j], single.sample_at(float(t)))
    assert PackedCurves(cs).sample_many([]).shape == (0, 5)
    held = cs[:3]      # non-finite times go through sample_at (each curve's own code)
    odd = [np.inf, 0.5, -np.inf]
    assert np.array_equal(PackedCurves(held).sample_many(odd), np.stack([PackedCurves(held).sample_at(t) for t in odd]))


def test_sample_many_takes_linear_curves_on_shared_key_times_together_to_the_bit():
    """Dense, baked clips key every channel on the same frames: sample_many samples such linear
    curves as one group (one search per time), with sample_at's values to the bit."""
    rng = np.random.default_rng(4)
    times = np.arange(40) / 24.0
    columns = np.cumsum(rng.normal(0, 1, (3, 40)), axis=1)
    columns[1, ::5] = -0.0   # signed zeros come out the same way on both paths
    shared = [Curve.from_arrays(f"o/location[{i}]", key_ids=[f"k{j}" for j in range(40)], times=times,
                                values=columns[i], interp=np.full(40, V.LINEAR, np.int8)) for i in range(3)]
    other = _bezier(0.3, 0.7)
    cs = [shared[0], other, shared[1], shared[2]]
    probe = np.concatenate([np.linspace(-0.3, 2.0, 97), times, times + 0.5e-4 / 24, times - 0.2e-4 / 24])
    pack = PackedCurves(cs, fps=24.0)
    many = pack.sample_many(probe)
    assert len(pack._linear_groups()) == 1 and list(pack._linear_groups()[0].columns) == [0, 2, 3]
    single = PackedCurves(cs, fps=24.0)
    for j, t in enumerate(probe):
        assert np.array_equal(many[j], single.sample_at(float(t))), t
        assert all(np.signbit(many[j]) == np.signbit(single.sample_at(float(t))))
    for i in (0, 2, 3):   # and the curve's own code agrees
        np.testing.assert_allclose(many[:, i], cs[i].sample(probe, 24.0), rtol=0, atol=1e-12)
