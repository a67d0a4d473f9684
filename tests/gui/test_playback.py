"""Playback follows the wall clock: time advances as real time does, and slow frames are skipped."""

import math
import time

import pytest

from animeditor.core.document import Document
from animeditor.gui.transport.playback import Playback

pytestmark = pytest.mark.gui


def _doc(fps=24.0, start=0, end=240):
    return Document(fps=fps, frame_start=start, frame_end=end)


def test_play_for_half_a_second_follows_wall_time(qtbot):
    doc = _doc()
    pb = Playback(doc)
    t0 = time.perf_counter()
    pb.play()
    qtbot.wait(500)
    elapsed = time.perf_counter() - t0
    shown = doc.time_s
    pb.pause()
    # The frame shown is floor(elapsed * fps) frames in: within one frame (plus a tick) of wall time.
    assert shown > 0.3
    assert elapsed - 2.0 / doc.fps - 0.02 <= shown <= elapsed + 1e-9
    assert pb.last_fps is not None and 0.6 * doc.fps < pb.last_fps <= doc.fps * 1.05


def test_slow_drawing_skips_frames_instead_of_slowing_down(qtbot):
    doc = _doc()
    frames_seen = []

    def slow_redraw(time_s):  # a viewport taking 80 ms per frame: ~12 fps can be drawn
        frames_seen.append(round(time_s * doc.fps))
        time.sleep(0.08)

    doc.time_changed.connect(slow_redraw)
    pb = Playback(doc)
    t0 = time.perf_counter()
    pb.play()
    qtbot.wait(600)
    elapsed = time.perf_counter() - t0
    pb.pause()
    assert abs(doc.time_s - elapsed) < 0.08 + 2.0 / doc.fps  # still in step with the clock
    steps = [b - a for a, b in zip(frames_seen[1:], frames_seen[2:])]
    assert steps and max(steps) >= 2                       # frames were dropped, not slowed
    assert pb.last_fps < 16.0                               # and the measured rate says so


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def _tick(pb, clock, seconds):
    clock.now += seconds
    pb._on_timer_timeout()


def test_loop_wraps_over_the_preview_range(qtbot):
    doc = _doc(fps=10.0, start=0, end=100)
    doc.preview_range = (20, 29)  # ten frames: 20..29 inclusive
    pb = Playback(doc)
    clock = FakeClock()
    pb._clock = clock
    pb.loop = True
    pb.play()
    assert doc.frame == 20  # started outside the preview range: jumps to its start
    _tick(pb, clock, 0.95)
    assert math.isclose(doc.frame, 29)
    _tick(pb, clock, 0.1)   # 1.05 s = 10.5 frames after 20 → wraps to 20
    assert math.isclose(doc.frame, 20)
    _tick(pb, clock, 0.37)  # 1.42 s → 14 frames → 20 + 4
    assert math.isclose(doc.frame, 24)
    assert pb.playing
    pb.pause()


def test_without_loop_playback_stops_at_the_end(qtbot):
    doc = _doc(fps=24.0, start=0, end=12)
    pb = Playback(doc)
    clock = FakeClock()
    pb._clock = clock
    pb.loop = False
    with qtbot.waitSignal(pb.playing_changed):
        pb.play()
    _tick(pb, clock, 0.25)
    assert math.isclose(doc.frame, 6)
    with qtbot.waitSignal(pb.playing_changed, check_params_cb=lambda playing: playing is False):
        _tick(pb, clock, 5.0)
    assert math.isclose(doc.frame, 12) and not pb.playing


def test_step_and_jumps_stay_in_range(qtbot):
    doc = _doc(fps=24.0, start=5, end=20)
    pb = Playback(doc)
    doc.set_frame(5)
    pb.step(1)
    assert math.isclose(doc.frame, 6)
    pb.step(-10)
    assert math.isclose(doc.frame, 5)
    pb.jump_to_end()
    assert math.isclose(doc.frame, 20)
    pb.step(3)
    assert math.isclose(doc.frame, 20)
    pb.jump_to_start()
    assert math.isclose(doc.frame, 5)
