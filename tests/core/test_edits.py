import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from animeditor.core.curves import edits
from animeditor.core.curves.curve import Curve, Key


def _curve(*points, interp="bezier"):
    return Curve.from_keys("a/location[0]", [Key(f"k{i}", t, v, interp=interp) for i, (t, v) in enumerate(points)])


def test_insert_at_an_existing_time_replaces_and_keeps_the_id():
    c = edits.insert_value(_curve((0, 0), (1, 1)), 1.0, 5.0, key_id="new")
    assert c.key_ids == ("k0", "k1") and c.values.tolist() == [0, 5]
    c2 = edits.insert_value(c, 0.5, 2.0, key_id="mid")
    assert c2.key_ids == ("k0", "mid", "k1")


def test_move_keys_resorts_and_overwrites_keys_landed_on():
    c = _curve((0, 0), (1, 1), (2, 2))
    moved = edits.move_keys(c, ["k0"], dt_s=1.5)
    assert moved.key_ids == ("k1", "k0", "k2") and moved.times.tolist() == [1, 1.5, 2]
    landed = edits.move_keys(c, ["k0"], dt_s=1.0)  # k0 lands on k1: the moved key wins
    assert landed.key_ids == ("k0", "k2") and landed.values.tolist() == [0, 2]


def test_moving_a_key_moves_its_handles():
    c = edits.set_handle_types(_curve((0, 0), (1, 1)), ["k0", "k1"], "free")
    c = edits.set_handles(c, "k0", right=(0.3, 0.5))
    m = edits.move_keys(c, ["k0"], 0.1, 2.0)
    np.testing.assert_allclose(m.handle_right[0], [0.4, 2.5])


def test_dragging_an_auto_handle_turns_it_aligned_and_a_vector_handle_free():
    c = _curve((0, 0), (1, 1), (2, 0))
    a = edits.set_handles(c, "k1", right=(1.3, 1.2))
    assert a.key(1).handle_left_type == "aligned" and a.key(1).handle_right_type == "aligned"
    # the partner stays collinear, on the other side, with its own length
    key = np.array([1.0, 1.0])
    d_r = a.handle_right[1] - key
    d_l = a.handle_left[1] - key
    assert abs(d_r[0] * d_l[1] - d_r[1] * d_l[0]) < 1e-12 and np.dot(d_r, d_l) < 0
    v = edits.set_handles(edits.set_handle_types(c, ["k1"], "vector"), "k1", left=(0.8, 0.7))
    assert v.key(1).handle_left_type == "free" and v.key(1).handle_right_type == "vector"


def test_settings_edits():
    c = _curve((0, 0), (1, 1))
    c = edits.set_interpolation(c, ["k0"], "elastic")
    c = edits.set_easing(c, ["k0"], "ease_in_out", amplitude=2.0)
    c = edits.set_extrapolation(c, before="cycle", after="ping_pong")
    k = c.key(0)
    assert (k.interp, k.easing, k.amplitude) == ("elastic", "ease_in_out", 2.0)
    assert (c.extrapolation_before, c.extrapolation_after) == ("cycle", "ping_pong")
    with pytest.raises(ValueError, match="expected one of"):
        edits.set_interpolation(c, ["k0"], "smooth")


def test_scale_keys_about_the_playhead():
    c = edits.scale_keys(_curve((0, 0), (1, 1), (2, 2)), ["k1", "k2"], pivot_s=1.0, factor=2.0)
    assert c.times.tolist() == [0, 1, 3]


_ops = st.lists(st.tuples(st.sampled_from(["move", "insert", "delete", "interp", "handles", "scale"]),
                          st.floats(-2, 2), st.floats(-5, 5), st.integers(0, 20)), max_size=15)


@given(_ops)
def test_edits_keep_ids_unique_and_keys_sorted(ops):
    c = _curve((0, 0), (0.5, 1), (1, 0), (1.5, 2))
    counter = 0
    for op, a, b, i in ops:
        ids = list(c.key_ids)
        pick = [ids[i % len(ids)]] if ids else []
        before_ids = set(ids)
        if op == "move" and pick:
            c = edits.move_keys(c, pick, a, b)
        elif op == "insert":
            counter += 1
            c = edits.insert_value(c, a + 1, b, key_id=f"n{counter}")
        elif op == "delete" and pick:
            c = edits.delete_keys(c, pick)
        elif op == "interp" and pick:
            c = edits.set_interpolation(c, pick, ["constant", "linear", "bezier", "back"][i % 4])
        elif op == "handles" and pick:
            c = edits.set_handle_types(c, pick, ["free", "aligned", "vector", "auto", "auto_clamped"][i % 5])
        elif op == "scale" and pick:
            c = edits.scale_keys(c, pick, a, 1.0 + abs(b))
        assert len(set(c.key_ids)) == len(c)
        assert np.all(np.diff(c.times) > 0)
        if op in ("interp", "handles"):
            assert set(c.key_ids) == before_ids  # ids survive settings edits
        if op == "move" and pick:
            assert pick[0] in c.key_ids  # the moved key survives (others it lands on give way)


def test_replace_is_the_one_copy_constructor():
    c = Curve.from_keys("a/location/0", [Key("k0", 0.0, 0.0), Key("k1", 1.0, 2.0)])
    moved = c.replace(target="b/location/0", extrapolation_after="linear", values=[1.0, 3.0])
    assert moved.target == "b/location/0" and moved.extrapolation_after == "linear"
    assert moved.key_ids == c.key_ids and moved.values.tolist() == [1.0, 3.0]
    assert not moved.values.flags.writeable
    with pytest.raises(TypeError, match="unknown field"):
        c.replace(tims=[0.0, 1.0])
    with pytest.raises(ValueError, match="strictly increasing"):
        c.replace(times=[1.0, 0.0])
