"""Real-time playback: the frame shown follows the wall clock, never the number of timer ticks.

A QTimer only wakes us up; each tick computes the frame from ``time.perf_counter()`` elapsed since
play started, so a slow redraw skips frames instead of slowing the animation down (as Blender's
"frame dropping" sync does). Playback shows whole frames, loops over the preview range when one is
set (else the frame range), or stops at its end. It plays forwards (``play``, Space) or backwards
(``play_reverse``, Shift+Ctrl+Space, as Blender): backwards it wraps from the range's start to its end,
or stops at the start. ``stop`` is Blender's Esc during playback: it pauses and puts the playhead back
where playback started; ``pause`` leaves it where it is. The transport bar (``gui.transport``) shows
``playing``, ``reverse`` and ``loop`` and listens to ``playing_changed`` and ``loop_changed``.
"""

from __future__ import annotations

import math
import time

from PySide6.QtCore import QObject, Qt, QTimer, Signal

from animeditor.core.document import Document

# Wake up twice per frame so a frame is never shown more than half a frame late.
_TICKS_PER_FRAME = 2
_MIN_INTERVAL_MS = 4


class Playback(QObject):
    """Plays a document's animation in real time; ``playing_changed(bool)``, ``fps_measured(float)``."""

    playing_changed = Signal(bool)
    fps_measured = Signal(float)   # frames actually shown per wall-clock second, about once a second
    loop_changed = Signal(bool)

    def __init__(self, document: Document, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self._loop = True
        self.reverse = False           # the direction of the running (or last) playback
        self.last_fps: float | None = None
        self._timer = QTimer(self)
        self._timer.setTimerType(Qt.TimerType.PreciseTimer)
        self._timer.timeout.connect(self._on_timer_timeout)
        self._start_wall_s = 0.0
        self._start_frame = 0
        self._shown = 0
        self._window_wall_s = 0.0
        self._window_shown = 0
        self._last_frame: int | None = None
        self._origin_frame: float | None = None  # where play started (``stop`` goes back there)
        self._clock = time.perf_counter  # a test may substitute a fake clock

    # ------------------------------------------------------------------ state
    @property
    def playing(self) -> bool:
        return self._timer.isActive()

    @property
    def loop(self) -> bool:
        """Loop over the range (True) or stop at its end (its start, playing backwards)."""
        return self._loop

    @loop.setter
    def loop(self, on: bool) -> None:
        on = bool(on)
        if on != self._loop:
            self._loop = on
            self.loop_changed.emit(on)

    def set_document(self, document: Document) -> None:
        self.pause()
        self.document = document

    def range_frames(self) -> tuple[int, int]:
        """(first, last) frame played: the preview range if one is set, else the frame range."""
        doc = self.document
        if doc.preview_range is not None:
            start, end = doc.preview_range
        else:
            start, end = doc.frame_start, doc.frame_end
        return int(start), max(int(start), int(end))

    # ------------------------------------------------------------------ control
    def play(self, reverse: bool = False) -> None:
        """Play forwards (``reverse``: backwards) from the playhead; from outside the range, or parked
        at the end it plays towards, from the other end. Playing the other way turns round in place."""
        reverse = bool(reverse)
        if self.playing:
            if reverse == self.reverse:
                return
            self._timer.stop()  # turn round where we are, without a paused state in between
            self._begin(int(round(self.document.frame)), reverse)
            self.playing_changed.emit(True)
            return
        start, end = self.range_frames()
        self._origin_frame = self.document.frame
        frame = int(math.floor(self.document.frame + 1e-6))
        if reverse:
            frame = int(math.ceil(self.document.frame - 1e-6))
            if frame <= start or frame > end:  # from outside the range, or parked at its start
                frame = end
                self.document.set_frame(frame)
        elif frame < start or frame >= end:  # from outside the range, or parked at its end: start over
            frame = start
            self.document.set_frame(frame)
        self._begin(frame, reverse)
        self.playing_changed.emit(True)

    def play_reverse(self) -> None:
        """Play backwards (Blender's Shift+Ctrl+Space)."""
        self.play(reverse=True)

    def _begin(self, frame: int, reverse: bool) -> None:
        self.reverse = reverse
        self._start_frame = frame
        self._start_wall_s = self._window_wall_s = self._clock()
        self._shown = self._window_shown = 0
        self._last_frame = frame
        self._timer.start(max(_MIN_INTERVAL_MS, int(1000.0 / (self.document.fps * _TICKS_PER_FRAME))))

    def pause(self) -> None:
        if not self.playing:
            return
        self._timer.stop()
        elapsed = self._clock() - self._start_wall_s
        if elapsed > 0 and self._shown:
            self.last_fps = self._shown / elapsed
            self.fps_measured.emit(self.last_fps)
        self.playing_changed.emit(False)

    def stop(self) -> None:
        """Stop playing and put the playhead back where playback started (Blender's Esc)."""
        was_playing = self.playing
        self.pause()
        if was_playing and self._origin_frame is not None:
            self.document.set_frame(self._origin_frame)
        self._origin_frame = None

    def toggle(self) -> None:
        """Space: pause while playing, else play forwards."""
        if self.playing:
            self.pause()
        else:
            self.play()

    def toggle_reverse(self) -> None:
        """Shift+Ctrl+Space: pause while playing, else play backwards."""
        if self.playing:
            self.pause()
        else:
            self.play_reverse()

    def step(self, frames: int) -> None:
        """Move the playhead by whole frames (stopping playback), clamped to the frame range."""
        self.pause()
        doc = self.document
        frame = round(doc.frame) + int(frames)
        doc.set_frame(min(max(frame, doc.frame_start), doc.frame_end))

    def jump_to_start(self) -> None:
        self.pause()
        self.document.set_frame(self.range_frames()[0])

    def jump_to_end(self) -> None:
        self.pause()
        self.document.set_frame(self.range_frames()[1])

    # ------------------------------------------------------------------ ticking
    def frame_at(self, elapsed_s: float) -> tuple[int, bool]:
        """The frame to show ``elapsed_s`` wall seconds after play started, and whether to stop there."""
        start, end = self.range_frames()
        steps = int(math.floor(elapsed_s * self.document.fps + 1e-9))
        length = end - start + 1  # frames start..end inclusive, then round again
        if self.reverse:
            frame = self._start_frame - steps
            if frame >= start:
                return frame, False
            if not self.loop:
                return start, True
            return end - (start - 1 - frame) % length, False
        frame = self._start_frame + steps
        if frame <= end:
            return frame, False
        if not self.loop:
            return end, True
        return start + (frame - start) % length, False

    def _on_timer_timeout(self) -> None:
        now = self._clock()
        frame, stop = self.frame_at(now - self._start_wall_s)
        if frame != self._last_frame:
            self._last_frame = frame
            self._shown += 1
            self._window_shown += 1
            self.document.set_frame(frame)
        if now - self._window_wall_s >= 1.0:
            self.last_fps = self._window_shown / (now - self._window_wall_s)
            self.fps_measured.emit(self.last_fps)
            self._window_wall_s, self._window_shown = now, 0
        if stop:
            self.pause()
