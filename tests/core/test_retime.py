"""core.curves.retime: moving and scaling keys in time and value, frame landing and snapping, collisions."""

from __future__ import annotations

import numpy as np
import pytest

from animeditor.core.curves import edits
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.curves.retime import (Move, Scale, is_whole_frames, land_on_frames, retime, scale_values,
                                           snap_keys_to_frames, snap_time)

FPS = 24.0


def curve(frames, values=None, target="o/location[0]"):
    values = values if values is not None else [float(i) for i in range(len(frames))]
    return Curve.from_keys(target, [Key(f"k{i}", f / FPS, v) for i, (f, v) in enumerate(zip(frames, values))])


def frames(c):
    return list(np.round(c.times * FPS, 9))


def test_snap_time_and_whole_frames():
    assert snap_time(10.4 / FPS, FPS) == 10 / FPS
    assert is_whole_frames(3 / FPS, FPS) and not is_whole_frames(3.5 / FPS, FPS)


def test_move_by_whole_frames_lands_exactly_on_frames():
    c = {"a": curve([12, 36])}
    for _ in range(7):
        c = retime(c, {"a": ["k0", "k1"]}, Move(1 / FPS, fps=FPS))
    assert list(c["a"].times) == [19 / FPS, 43 / FPS]


def test_move_without_fps_is_the_plain_edit():
    c = curve([12, 36], [1.0, 2.0])
    out = retime({"a": c}, {"a": ["k1"]}, Move(0.25, 1.5))["a"]
    assert out == edits.move_keys(c, ["k1"], 0.25, 1.5)


def test_move_value_per_curve():
    a, b = curve([0, 10], [0.0, 1.0]), curve([0, 10], [0.0, 1.0], "o/location[1]")
    out = retime({"a": a, "b": b}, {"a": ["k1"], "b": ["k1"]}, Move(0.0, {"a": 2.0, "b": -1.0}))
    assert out["a"].values[1] == 3.0 and out["b"].values[1] == 0.0


def test_identity_edits_and_no_keys_give_no_curves():
    c = {"a": curve([0, 10])}
    assert retime(c, {"a": ["k0"]}, Move()) == {}
    assert retime(c, {"a": ["k0"]}, Move(0.0, {"a": 0.0})) == {}
    assert retime(c, {"a": ["k0"]}, Scale(0.0, 1.0)) == {}
    assert retime(c, {"a": []}, Move(1.0)) == {}


def test_moved_keys_overwrite_the_keys_they_land_on():
    c = curve([10, 20, 30])
    out = retime({"a": c}, {"a": ["k0"]}, Move(10 / FPS, fps=FPS))["a"]
    assert out.key_ids == ("k0", "k2") and frames(out) == [20, 30]


def test_scale_about_a_pivot_and_snap_each_key():
    c = curve([0, 24, 48])
    out = retime({"a": c}, {"a": ["k0", "k1", "k2"]}, Scale(0.0, 1.3, snap_fps=FPS))["a"]
    assert list(out.times) == [0.0, round(24 * 1.3) / FPS, round(48 * 1.3) / FPS]
    free = retime({"a": c}, {"a": ["k1", "k2"]}, Scale(0.5, 2.0))["a"]
    assert list(free.times) == [0.0, 0.5 + 0.5 * 2, 0.5 + 1.5 * 2]


def test_scale_snapping_merges_keys_landing_on_one_frame():
    c = curve([10, 11, 12])
    out = retime({"a": c}, {"a": ["k0", "k1", "k2"]}, Scale(0.0, 0.2, snap_fps=FPS))["a"]
    assert frames(out) == [2]


def test_scale_rejects_a_non_positive_factor():
    with pytest.raises(ValueError, match="> 0"):
        Scale(0.0, 0.0)


def test_map_times_agrees_with_the_edit():
    c = curve([10, 17, 30])
    for edit in (Move(3 / FPS, fps=FPS), Scale(10 / FPS, 1.37, snap_fps=FPS), Scale(10 / FPS, 0.8)):
        out = retime({"a": c}, {"a": ["k1", "k2"]}, edit)["a"]
        assert np.allclose(edit.map_times(c.times[1:]), out.times[1:], atol=1e-12)


def test_scale_values_about_a_pivot_keeps_handles_with_their_keys():
    c = Curve.from_keys("o/location[0]", [Key("a", 0.0, 0.0, handle_left_type="free", handle_right_type="free"),
                                          Key("b", 1.0, 2.0, handle_left_type="free", handle_right_type="free",
                                              handle_left=(0.8, 1.5), handle_right=(1.2, 2.5))])
    out = scale_values(c, ["b"], 1.0, 2.0)
    assert out.values[1] == 3.0
    assert list(out.handle_left[1]) == [0.8, 2.0] and list(out.handle_right[1]) == [1.2, 4.0]
    assert out.values[0] == 0.0
    both = retime({"c": c}, {"c": ["b"]}, Scale(0.0, 2.0, value_factor=2.0, value_pivot={"c": 1.0}))["c"]
    assert both.times[1] == 2.0 and both.values[1] == 3.0


def test_land_on_frames_and_snap_keys_leave_other_keys_alone():
    c = Curve.from_keys("o/location[0]", [Key("a", 10 / FPS + 1e-12, 0.0), Key("b", 20.4 / FPS, 1.0)])
    landed = land_on_frames(c, ["a", "b"], FPS)
    assert landed.times[0] == 10 / FPS and landed.times[1] == 20.4 / FPS
    snapped = snap_keys_to_frames(c, ["b"], FPS)
    assert snapped.times[1] == 20 / FPS and snapped.times[0] == c.times[0]
