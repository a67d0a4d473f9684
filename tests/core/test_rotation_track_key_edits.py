"""Key edits of rotation tracks (core.rotation.edits): delete, move/scale in time, merge (paste)."""

from __future__ import annotations

import numpy as np
import pytest

from animeditor.core.curves import edits as curve_edits
from animeditor.core.curves import retime
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.rotation.edits import delete_track_keys, merge_track_keys, retime_track_keys, retime_tracks
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack

FPS = 24.0
SLERP, CONSTANT, SQUAD = (ROTATION_INTERP_CODE[n] for n in ("slerp", "constant", "squad"))


def quats(n):
    angles = np.linspace(0.0, 1.5, n)
    return np.stack([np.cos(angles / 2), np.zeros(n), np.sin(angles / 2), np.zeros(n)], axis=1)


def track(frames, interp=None, **flags):
    n = len(frames)
    interp = [SLERP] * n if interp is None else interp
    return RotationTrack.from_arrays("plane/rotation_quaternion", [f"k{i}" for i in range(n)],
                                     np.array(frames, dtype=float) / FPS, quats(n), interp, **flags)


def frames(t):
    return list(np.round(np.asarray(t.times) * FPS, 9))


def curve_like(t):
    """A curve with keys at the track's times: the curve rules the track's edits must follow."""
    return Curve.from_keys("plane/location[0]", [Key(kid, float(s), float(i)) for i, (kid, s) in
                                                  enumerate(zip(t.key_ids, t.times))])


def test_delete_keeps_the_other_keys_with_their_values_and_flags():
    t = track([0, 10, 20, 30], [SLERP, CONSTANT, SQUAD, SLERP], lock=False, mute=True)
    out = delete_track_keys(t, ["k1", "nope"])
    assert out.key_ids == ("k0", "k2", "k3") and frames(out) == [0, 20, 30]
    np.testing.assert_array_equal(out.values, t.values[[0, 2, 3]])
    assert list(out.interp) == [SLERP, SQUAD, SLERP] and out.mute
    assert delete_track_keys(t, ["nope"]) is t


def test_a_whole_frame_move_lands_on_frames_and_keeps_values_with_their_keys():
    t = track([1, 10, 20])
    out = retime_track_keys(t, ["k0", "k1"], retime.Move(3 / FPS, fps=FPS))
    assert frames(out) == [4, 13, 20]
    assert out.times[1] == 13 / FPS  # exactly on the frame, as curve keys
    np.testing.assert_array_equal(out.values, t.values)
    assert retime_track_keys(t, ["k0"], retime.Move(0.0, fps=FPS)) is t


def test_passing_a_key_resorts_and_values_follow_their_ids():
    t = track([0, 10, 20])
    out = retime_track_keys(t, ["k0"], retime.Move(15 / FPS, fps=FPS))
    assert out.key_ids == ("k1", "k0", "k2") and frames(out) == [10, 15, 20]
    np.testing.assert_array_equal(out.values[1], t.values[0])


@pytest.mark.parametrize("moved, dt", [(["k0"], 10), (["k1"], -10), (["k0", "k1"], 10), (["k2"], -10)])
def test_collisions_behave_as_curve_keys(moved, dt):
    t = track([0, 10, 20])
    edit = retime.Move(dt / FPS, fps=FPS)
    out = retime_track_keys(t, moved, edit)
    expected = retime.retime({"c": curve_like(t)}, {"c": moved}, edit)["c"]
    assert out.key_ids == expected.key_ids
    np.testing.assert_array_equal(out.times, expected.times)
    assert np.all(np.diff(out.times) > 0)
    for i, kid in enumerate(out.key_ids):  # each kept key still has its own quaternion
        np.testing.assert_array_equal(out.values[i], t.values[t.index_of(kid)])


def test_a_snapped_scale_about_the_playhead_matches_the_curve_rule():
    t = track([0, 7, 10, 13, 30])
    ids = ["k1", "k2", "k3"]
    edit = retime.Scale(10 / FPS, 0.34, snap_fps=FPS)  # 7 -> 8.98 -> 9, 13 -> 11.02 -> 11
    out = retime_track_keys(t, ids, edit)
    expected = retime.retime({"c": curve_like(t)}, {"c": ids}, edit)["c"]
    assert frames(out) == [0, 9, 10, 11, 30]
    assert out.key_ids == expected.key_ids
    np.testing.assert_array_equal(out.times, expected.times)
    squeezed = retime_track_keys(t, ids, retime.Scale(10 / FPS, 0.01, snap_fps=FPS))  # all land on 10
    assert frames(squeezed) == [0, 10, 30]
    assert squeezed.key_ids == retime.retime({"c": curve_like(t)}, {"c": ids},
                                             retime.Scale(10 / FPS, 0.01, snap_fps=FPS))["c"].key_ids


def test_retime_tracks_leaves_out_unchanged_tracks():
    a, b = track([0, 10]), track([0, 10])
    out = retime_tracks({"a": a, "b": b}, {"a": ["k1"], "b": []}, retime.Move(2 / FPS, fps=FPS))
    assert list(out) == ["a"] and frames(out["a"]) == [0, 12]
    assert retime_tracks({"a": a}, {"a": ["k1"]}, retime.Move()) == {}


def test_merge_replaces_a_key_on_the_same_time_and_adds_the_others():
    t = track([0, 10, 20])
    q = quats(3)[::-1]
    out, ids = merge_track_keys(t, np.array([10, 15, 40]) / FPS, q, [CONSTANT, SQUAD, SLERP], ["k0", "k1", "k9"])
    assert frames(out) == [0, 10, 15, 20, 40]
    assert ids == ["k1", "k3", "k9"]  # k1 kept its id; the wished k1 was taken -> k3; k9 free
    np.testing.assert_allclose(out.values[1], q[0])
    assert int(out.interp[1]) == CONSTANT and int(out.interp[2]) == SQUAD
    assert len(set(out.key_ids)) == len(out)


def test_merge_of_two_keys_on_one_new_time_keeps_the_later():
    t = track([0])
    q = quats(2)
    out, ids = merge_track_keys(t, [5 / FPS, 5 / FPS], q, [SLERP, CONSTANT])
    assert frames(out) == [0, 5] and len(ids) == 1
    np.testing.assert_allclose(out.values[1], q[1])
    with pytest.raises(ValueError, match="interpolation codes"):
        merge_track_keys(t, [1.0], q[:1], [7])
    with pytest.raises(ValueError, match="key ids"):
        merge_track_keys(t, [1.0], q[:1], [SLERP], ["a", "b"])


def test_curve_edits_rule_is_what_the_track_follows():
    # the reference the collision tests compare against: moved keys win, unmoved ones go
    c = curve_like(track([0, 10, 20]))
    assert curve_edits.move_keys(c, ["k0"], 10 / FPS).key_ids == ("k0", "k2")


def test_edits_keep_the_stored_quaternions_bit_for_bit():
    # a quaternion a conversion stored may be unit only to an ulp; normalising again on every edit drifts
    q = quats(3) * (1 + 2e-16)
    t = RotationTrack(track([0, 10, 20]).target, ("k0", "k1", "k2"), np.array([0, 10, 20]) / FPS, q,
                      np.full(3, SLERP, dtype=np.int8))
    moved = retime_track_keys(t, ["k1"], retime.Move(2 / FPS, fps=FPS))
    np.testing.assert_array_equal(moved.values, q)
    np.testing.assert_array_equal(delete_track_keys(t, ["k0"]).values, q[1:])
    merged, _ = merge_track_keys(t, [5 / FPS], [[2.0, 0.0, 0.0, 0.0]], [SLERP])
    np.testing.assert_array_equal(merged.values[[0, 2, 3]], q)
    np.testing.assert_array_equal(merged.values[1], [1.0, 0.0, 0.0, 0.0])  # a new key is normalised
    assert not moved.values.flags.writeable and moved.sample([1 / FPS]).shape == (1, 4)
