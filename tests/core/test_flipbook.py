"""Flipbook frame math against the sequences each loop mode must show (written out by hand)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from animeditor.core.texture.flipbook import LOOP_CODE, Flipbook, flipbook_frame_pairs, frame_pairs, playhead_frames


def frames_at_steps(n, loop, steps):
    return frame_pairs(np.arange(steps, dtype=float), n, loop).frame_a.tolist()


def test_once_plays_every_frame_then_holds_the_last():
    assert frames_at_steps(4, "once", 8) == [0, 1, 2, 3, 3, 3, 3, 3]


def test_loop_starts_over_after_the_last_frame():
    assert frames_at_steps(4, "loop", 10) == [0, 1, 2, 3, 0, 1, 2, 3, 0, 1]


def test_ping_pong_turns_at_the_ends_without_showing_them_twice():
    assert frames_at_steps(4, "ping_pong", 14) == [0, 1, 2, 3, 2, 1, 0, 1, 2, 3, 2, 1, 0, 1]
    assert frames_at_steps(2, "ping_pong", 6) == [0, 1, 0, 1, 0, 1]


@pytest.mark.parametrize("loop", ["once", "loop", "ping_pong"])
def test_a_single_frame_flipbook_always_shows_it(loop):
    pairs = frame_pairs(np.linspace(-3, 7, 23), 1, loop)
    assert set(pairs.frame_a) == {0} and set(pairs.frame_b) == {0} and not pairs.blend.any()


def test_before_the_start_once_shows_the_first_frame_and_loops_run_backwards():
    assert frame_pairs([-1.0, -0.5], 4, "once").frame_a.tolist() == [0, 0]
    assert frame_pairs([-1.0, -0.5], 4, "once").blend.tolist() == [0.0, 0.0]
    assert frame_pairs([-1.0, -2.0], 4, "loop").frame_a.tolist() == [3, 2]
    assert frame_pairs([-1.0, -2.0], 4, "ping_pong").frame_a.tolist() == [1, 2]


def test_the_blend_factor_is_the_fractional_frame_towards_the_next_frame():
    pairs = frame_pairs([1.25, 2.5, 3.75], 4, "loop")
    assert pairs.frame_a.tolist() == [1, 2, 3]
    assert pairs.frame_b.tolist() == [2, 3, 0]       # the last frame fades into the first
    assert pairs.blend == pytest.approx([0.25, 0.5, 0.75])


def test_ping_pong_blends_towards_the_frame_it_is_heading_for():
    pairs = frame_pairs([3.25, 5.5], 4, "ping_pong")   # steps 3 -> 4 show frames 3 -> 2; 5 -> 6 show 1 -> 0
    assert pairs.frame_a.tolist() == [3, 1] and pairs.frame_b.tolist() == [2, 0]
    assert pairs.blend == pytest.approx([0.25, 0.5])


def test_once_does_not_fade_out_of_its_held_last_frame():
    pairs = frame_pairs([2.5, 3.0, 3.5, 9.9], 4, "once")
    assert pairs.frame_a.tolist() == [2, 3, 3, 3]
    assert pairs.blend.tolist() == [0.5, 0.0, 0.0, 0.0]


def test_without_frame_blending_frames_switch_crisply():
    pairs = frame_pairs([0.2, 0.99, 1.5], 4, "loop", blend_frames=False)
    assert pairs.frame_a.tolist() == [0, 0, 1] and not pairs.blend.any()


def test_a_time_that_lands_on_a_frame_shows_it_despite_rounding():
    # 0.1 s at 30 fps is 3.0000000000000004 frames and 0.7 s at 10 fps 6.999999999999999.
    pairs = frame_pairs(playhead_frames([0.1, 0.7], [30.0, 10.0]), 8, "loop", blend_frames=False)
    assert pairs.frame_a.tolist() == [3, 7]


def test_the_flipbook_has_its_own_fps_and_start_time():
    book = Flipbook(fps=8.0, start_time_s=0.5, loop="once")
    pairs = flipbook_frame_pairs(book, 16, [0.0, 0.5, 0.625, 1.0, 10.0])
    assert pairs.frame_a.tolist() == [0, 0, 1, 4, 15]


def test_hand_timed_frames_come_from_the_flipbook_frame_property():
    book = Flipbook(timing="flipbook_frame", loop="loop")
    pairs = flipbook_frame_pairs(book, 2, [0.0, 1.0, 2.0], [1.0, 0.0, 3.0])   # 3 wraps to 1
    assert pairs.frame_a.tolist() == [1, 0, 1] and not pairs.blend.any()


def test_mixed_settings_in_one_call_match_one_call_per_flipbook():
    rng = np.random.default_rng(7)
    n = 200
    position = rng.uniform(-5, 40, n)
    count = rng.integers(1, 9, n)
    loops = rng.integers(0, 3, n)
    blend = rng.random(n) < 0.5
    together = frame_pairs(position, count, loops, blend)
    names = {code: name for name, code in LOOP_CODE.items()}
    for i in range(n):
        alone = frame_pairs([position[i]], int(count[i]), names[int(loops[i])], bool(blend[i]))
        assert (together.frame_a[i], together.frame_b[i]) == (alone.frame_a[0], alone.frame_b[0])
        assert together.blend[i] == alone.blend[0]


@given(st.integers(2, 12), st.integers(-50, 200))
def test_ping_pong_moves_one_frame_per_step_and_repeats_every_two_n_minus_two_steps(n, step):
    a = frame_pairs([step, step + 1, step + 2 * (n - 1)], n, "ping_pong").frame_a
    assert abs(int(a[1]) - int(a[0])) == 1
    assert a[2] == a[0]


def test_settings_are_checked_with_messages_naming_the_setting():
    with pytest.raises(ValueError, match="'loop' must be one of once, loop, ping_pong; got 'bounce'"):
        Flipbook.from_mapping({"loop": "bounce"})
    with pytest.raises(ValueError, match="'fps' must be > 0"):
        Flipbook.from_mapping({"fps": 0})
    with pytest.raises(ValueError, match="unknown setting 'speed'"):
        Flipbook.from_mapping({"speed": 2})
    with pytest.raises(ValueError, match="at least 1 frame"):
        frame_pairs([0.0], 0, "loop")
    assert Flipbook.from_mapping(Flipbook(fps=5, loop="once").to_mapping()) == Flipbook(fps=5, loop="once")
