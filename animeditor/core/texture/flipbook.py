"""Flipbook playback: which atlas frames an object shows at a time, and how far to blend to the next.

An object with a texture atlas plays it through ``data["flipbook"]`` (:class:`Flipbook`):

- ``timing="fps"`` (default): the playhead runs at the flipbook's own ``fps``, independent of the
  document's, from ``start_time_s``: position = (t − start_time_s) · fps frames;
- ``timing="flipbook_frame"``: the position is the object's animatable ``flipbook_frame`` property,
  for hand-timed frames (key it with constant interpolation; a linear key blends between frames).

The position becomes a frame pair by the ``loop`` mode, with n = frame count and s = ⌊position⌋:

- ``"once"``: frames 0, 1, …, n−1, then n−1 for ever (and 0 before the start);
- ``"loop"``: frame s mod n, then round again;
- ``"ping_pong"``: 0, 1, …, n−1, n−2, …, 1, 0, 1, … — the end frames are not shown twice, so a
  cycle is 2(n−1) steps.

The pair is (frame a = the frame of step s, frame b = the frame of step s+1, blend = position − s):
**frame blending** cross-fades a → b by the fractional frame (smooth slow motion); with
``blend_frames`` false the blend is 0 and frames switch crisply (pixel art). Everything is
vectorised: one call gives the frames of a thousand billboards, each with its own settings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

LOOP_MODES: tuple[str, ...] = ("once", "loop", "ping_pong")
LOOP_CODE: dict[str, int] = {name: i for i, name in enumerate(LOOP_MODES)}
TIMINGS: tuple[str, ...] = ("fps", "flipbook_frame")
FLIPBOOK_SETTING_NAMES: tuple[str, ...] = ("fps", "start_time_s", "loop", "timing", "blend_frames")
# Positions within this many frames below a whole frame count as that frame: t · fps is rarely exact.
_FRAME_EPSILON = 1e-6


@dataclass(frozen=True, slots=True)
class Flipbook:
    """The playback settings of ``data["flipbook"]``; see the module docstring."""

    fps: float = 12.0
    start_time_s: float = 0.0
    loop: str = "loop"
    timing: str = "fps"
    blend_frames: bool = True

    def __post_init__(self) -> None:
        for name in ("fps", "start_time_s"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"flipbook: {name!r} must be a finite number; got {value!r}")
            object.__setattr__(self, name, float(value))
        if not self.fps > 0:
            raise ValueError(f"flipbook: 'fps' must be > 0; got {self.fps!r}")
        if self.loop not in LOOP_MODES:
            raise ValueError(f"flipbook: 'loop' must be one of {', '.join(LOOP_MODES)}; got {self.loop!r}")
        if self.timing not in TIMINGS:
            raise ValueError(f"flipbook: 'timing' must be one of {', '.join(TIMINGS)}; got {self.timing!r}")
        if not isinstance(self.blend_frames, bool):
            raise ValueError(f"flipbook: 'blend_frames' must be true or false; got {self.blend_frames!r}")

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any] | None, owner: str = "flipbook") -> Flipbook:
        """Parse ``data["flipbook"]`` (None = defaults); ValueError naming the setting that is wrong."""
        data = {} if data is None else data
        if not isinstance(data, Mapping):
            raise ValueError(f"{owner}: expected an object of flipbook settings; got {data!r}")
        extra = [k for k in data if k not in FLIPBOOK_SETTING_NAMES]
        if extra:
            raise ValueError(f"{owner}: unknown setting {extra[0]!r}; expected some of "
                             f"{', '.join(FLIPBOOK_SETTING_NAMES)}")
        try:
            return cls(**dict(data))
        except ValueError as exc:
            raise ValueError(f"{owner}: {str(exc).removeprefix('flipbook: ')}") from None

    def to_mapping(self) -> dict[str, Any]:
        return {"fps": self.fps, "start_time_s": self.start_time_s, "loop": self.loop, "timing": self.timing,
                "blend_frames": self.blend_frames}


@dataclass(frozen=True, slots=True)
class FramePairs:
    """Frames to show: ``frame_a``, ``frame_b`` (n,) int64 and ``blend`` (n,) float64 in [0, 1)
    (0 shows frame a alone; 0.5 is an even mix of a and b)."""

    frame_a: np.ndarray
    frame_b: np.ndarray
    blend: np.ndarray


def playhead_frames(times_s, fps, start_time_s=0.0) -> np.ndarray:
    """Returns the (n,) flipbook positions in frames, (t − start_time_s) · fps; all arguments broadcast."""
    return (np.asarray(times_s, dtype=np.float64) - np.asarray(start_time_s, dtype=np.float64)) \
        * np.asarray(fps, dtype=np.float64)


def _loop_codes(loop) -> np.ndarray:
    if isinstance(loop, str):
        if loop not in LOOP_CODE:
            raise ValueError(f"loop mode must be one of {', '.join(LOOP_MODES)}; got {loop!r}")
        return np.array(LOOP_CODE[loop])
    codes = np.asarray(loop)
    if codes.size and (codes.min() < 0 or codes.max() >= len(LOOP_MODES)):
        raise ValueError(f"loop codes must be in 0..{len(LOOP_MODES) - 1} ({', '.join(LOOP_MODES)}); "
                         f"got {codes.min()}..{codes.max()}")
    return codes


def _step_frames(steps: np.ndarray, n: np.ndarray, loop: np.ndarray) -> np.ndarray:
    """The frame shown at integer steps ``steps`` ((2, m): this step and the next) for each loop mode."""
    last = n - 1
    if loop.ndim == 0 and int(loop) == LOOP_CODE["once"]:
        return np.minimum(np.maximum(steps, 0), last)
    if loop.ndim == 0 and int(loop) == LOOP_CODE["loop"]:
        return np.mod(steps, n)
    period = np.maximum(2 * last, 1)                    # one frame: period 1, always frame 0
    p = np.mod(steps, period)
    ping_pong = np.minimum(p, period - p)               # up to the last frame, then back down
    if loop.ndim == 0:
        return ping_pong
    return np.where(loop == LOOP_CODE["once"], np.minimum(np.maximum(steps, 0), last),
                    np.where(loop == LOOP_CODE["loop"], np.mod(steps, n), ping_pong))


def frame_pairs(position_frames, frame_count, loop, blend_frames=True) -> FramePairs:
    """The frame pair for each position ((n,) frames, fractional) of a flipbook of ``frame_count``
    frames. ``loop``: a loop-mode name, or (n,) codes into LOOP_MODES; ``frame_count`` and
    ``blend_frames`` may be scalars or (n,) arrays. See the module docstring for the rules."""
    position = np.asarray(position_frames, dtype=np.float64)
    n = np.asarray(frame_count, dtype=np.int64)
    if n.size and n.min() < 1:
        raise ValueError(f"a flipbook needs at least 1 frame; got frame_count {int(n.min())}")
    if not np.isfinite(position).all():
        raise ValueError("flipbook positions must be finite numbers; got NaN or infinity")
    codes = _loop_codes(loop)
    blend_on = np.asarray(blend_frames, dtype=bool)
    shape = np.broadcast_shapes(position.shape, n.shape, codes.shape, blend_on.shape)
    step = np.floor(position + _FRAME_EPSILON)
    frac = np.clip(position - step, 0.0, 1.0)
    step = np.broadcast_to(step.astype(np.int64), shape)
    # This step's frame and the next one's in one pass: half the numpy calls.
    a, b = _step_frames(np.stack([step, step + 1]), n, codes)
    # "once" holds its end frames: no fade into (or out of) the held frame. Equal frames need no fade.
    fade = blend_on & (a != b)
    if codes.ndim or int(codes) == LOOP_CODE["once"]:
        fade &= ~((codes == LOOP_CODE["once"]) & ((step >= n - 1) | (step < 0)))
    blend = np.where(fade, frac, 0.0)
    return FramePairs(a.reshape(-1), b.reshape(-1), np.broadcast_to(blend, shape).reshape(-1))


def flipbook_frame_pairs(flipbook: Flipbook, frame_count: int, times_s, flipbook_frame=0.0) -> FramePairs:
    """Frame pairs of one object's flipbook at ``times_s`` ((n,) seconds); ``flipbook_frame`` ((n,)
    or scalar) is the evaluated property, used when ``flipbook.timing == "flipbook_frame"``."""
    times = np.asarray(times_s, dtype=np.float64).reshape(-1)
    if flipbook.timing == "fps":
        position = playhead_frames(times, flipbook.fps, flipbook.start_time_s)
    else:
        position = np.broadcast_to(np.asarray(flipbook_frame, dtype=np.float64), times.shape)
    return frame_pairs(position, frame_count, flipbook.loop, flipbook.blend_frames)


__all__ = ["FLIPBOOK_SETTING_NAMES", "FramePairs", "Flipbook", "LOOP_CODE", "LOOP_MODES", "TIMINGS",
           "flipbook_frame_pairs", "frame_pairs", "playhead_frames"]
