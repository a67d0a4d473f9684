"""Real-time playback: the frame shown follows the wall clock, never the number of timer ticks.

A QTimer only wakes us up; each tick computes the frame from ``time.perf_counter()`` elapsed since
play started, so a slow redraw skips frames instead of slowing the animation down (as Blender's
"frame dropping" sync does). Playback shows whole frames, loops over the preview range when one is
set (else the frame range), or stops at its end.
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

    def __init__(self, document: Document, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.loop = True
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
        self._clock = time.perf_counter  # a test may substitute a fake clock

    # ------------------------------------------------------------------ state
    @property
    def playing(self) -> bool:
        return self._timer.isActive()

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
    def play(self) -> None:
        if self.playing:
            return
        start, end = self.range_frames()
        frame = int(math.floor(self.document.frame + 1e-6))
        if frame < start or frame >= end:  # from outside the range, or parked at its end: start over
            frame = start
            self.document.set_frame(frame)
        self._start_frame = frame
        self._start_wall_s = self._window_wall_s = self._clock()
        self._shown = self._window_shown = 0
        self._last_frame = frame
        self._timer.start(max(_MIN_INTERVAL_MS, int(1000.0 / (self.document.fps * _TICKS_PER_FRAME))))
        self.playing_changed.emit(True)

    def pause(self) -> None:
        if not self.playing:
            return
        self._timer.stop()
        elapsed = self._clock() - self._start_wall_s
        if elapsed > 0 and self._shown:
            self.last_fps = self._shown / elapsed
            self.fps_measured.emit(self.last_fps)
        self.playing_changed.emit(False)

    def toggle(self) -> None:
        if self.playing:
            self.pause()
        else:
            self.play()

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
        frame = self._start_frame + int(math.floor(elapsed_s * self.document.fps + 1e-9))
        if frame <= end:
            return frame, False
        if not self.loop:
            return end, True
        length = end - start + 1  # frames start..end inclusive, then start again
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
