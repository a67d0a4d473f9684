"""Motion paths: the world-space trajectory of an object's origin over a frame range, as in Blender.

:func:`motion_path` evaluates the document at every frame (so parents, follow-path bindings and
every other pose modifier are accounted for) and marks the frames where the object has keys.
:func:`motion_path_draw_data` turns one into plain arrays the renderer draws: the trajectory as a
line strip, a tick (small dot) at every frame, a larger dot at every key, and optionally the frame
numbers as labels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate

_SAME_FRAME = 1e-6  # frames: a key this close to a whole frame is drawn at that frame's position


def _readonly(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, slots=True, eq=False)
class MotionPath:
    """Trajectory of ``object_id``: ``frames`` (k,) float64 frame numbers, ``positions`` (k, 3) world
    origins at those frames, ``key_frames`` (j,) sorted frames (within the range) at which one of the
    object's curves or rotation tracks has a key, ``key_positions`` (j, 3) the origins there."""

    object_id: str
    frames: np.ndarray
    positions: np.ndarray
    key_frames: np.ndarray
    key_positions: np.ndarray


def key_frames_of(document: Document, object_id: str, frame_start: float, frame_end: float) -> np.ndarray:
    """Sorted unique frames (j,) in [frame_start, frame_end] at which the object's curves or tracks have keys."""
    times = [c.times for c in document.curves_of(object_id).values()]
    times += [t.times for t in document.tracks_of(object_id).values()]
    if not times:
        return np.zeros(0)
    frames = np.unique(np.concatenate(times) * document.fps)
    inside = (frames >= frame_start - _SAME_FRAME) & (frames <= frame_end + _SAME_FRAME)
    return frames[inside]


def motion_path(document: Document, object_id: str, frame_start: int, frame_end: int, step: int = 1) -> MotionPath:
    """The trajectory of ``object_id`` at frames frame_start, frame_start + step, ..., frame_end.

    Each frame is one :func:`evaluate` of the whole document, so every pose modifier is honoured
    (250 frames of a ten-object scene take about half a second); keys off the frame grid are
    evaluated at their own times, keys on it reuse the frame's position.
    """
    if object_id not in document.objects:
        raise KeyError(f"no object {object_id!r}; the document has {', '.join(document.objects) or 'no objects'}")
    if not frame_end >= frame_start:
        raise ValueError(f"frame_end must be ≥ frame_start; got {frame_start!r} .. {frame_end!r}")
    if not (isinstance(step, int) and step >= 1):
        raise ValueError(f"step must be a whole number of frames ≥ 1; got {step!r}")
    frames = np.arange(frame_start, frame_end + 1, step, dtype=np.float64)
    positions = _origins(document, object_id, frames)
    keys = key_frames_of(document, object_id, frame_start, frame_end)
    key_positions = np.empty((keys.shape[0], 3))
    nearest = np.clip(np.rint((keys - frame_start) / step).astype(np.intp), 0, max(len(frames) - 1, 0))
    on_grid = np.abs(frames[nearest] - keys) <= _SAME_FRAME if len(frames) else np.zeros(len(keys), bool)
    key_positions[on_grid] = positions[nearest[on_grid]]
    key_positions[~on_grid] = _origins(document, object_id, keys[~on_grid])
    return MotionPath(object_id, _readonly(frames), _readonly(positions), _readonly(keys), _readonly(key_positions))


def _origins(document: Document, object_id: str, frames: np.ndarray) -> np.ndarray:
    out = np.empty((frames.shape[0], 3))
    for i, frame in enumerate(frames.tolist()):
        out[i] = evaluate(document, frame / document.fps).objects[object_id].world_matrix[:3, 3]
    return out


@dataclass(frozen=True, slots=True, eq=False)
class MotionPathDrawData:
    """What to draw for a motion path; float32 arrays, read-only.

    ``line_positions`` (k, 3) and ``line_colors`` (k, 4): a line strip through the frames;
    ``tick_positions`` (k, 3), ``tick_colors`` (k, 4), ``tick_size_px``: a dot at every frame;
    ``key_positions`` (j, 3), ``key_colors`` (j, 4), ``key_size_px``: a larger dot at every key;
    ``label_positions`` (l, 3) and ``labels`` (l strings): frame numbers (empty unless asked for).
    """

    line_positions: np.ndarray
    line_colors: np.ndarray
    tick_positions: np.ndarray
    tick_colors: np.ndarray
    tick_size_px: float
    key_positions: np.ndarray
    key_colors: np.ndarray
    key_size_px: float
    label_positions: np.ndarray
    labels: tuple[str, ...]


def _rgba(name: str, value) -> np.ndarray:
    c = np.asarray(value, dtype=np.float64).reshape(-1)
    if c.shape == (3,):
        c = np.append(c, 1.0)
    if c.shape != (4,) or not np.all((c >= 0.0) & (c <= 1.0)):
        raise ValueError(f"{name} must be 3 or 4 numbers in [0, 1] (RGB or RGBA); got {value!r}")
    return c


def motion_path_draw_data(mp: MotionPath, color, tick_size: float, *, key_color=None, key_size: float | None = None,
                          frame_numbers: bool = False) -> MotionPathDrawData:
    """Arrays for drawing ``mp``: strip and ticks in ``color`` (RGB or RGBA in [0, 1]), ticks
    ``tick_size`` px across, key dots ``key_size`` px (default twice the tick size) in ``key_color``
    (default white), and frame-number labels at every frame when ``frame_numbers``."""
    if not tick_size > 0:
        raise ValueError(f"tick_size must be > 0 pixels; got {tick_size!r}")
    key_size = 2.0 * float(tick_size) if key_size is None else float(key_size)
    if not key_size > 0:
        raise ValueError(f"key_size must be > 0 pixels; got {key_size!r}")
    line_rgba = _rgba("color", color)
    key_rgba = _rgba("key_color", (1.0, 1.0, 1.0, 1.0) if key_color is None else key_color)
    k, j = mp.positions.shape[0], mp.key_positions.shape[0]

    def f32(a) -> np.ndarray:
        return _readonly(np.array(a, dtype=np.float32))

    if frame_numbers:
        labels = tuple(f"{f:g}" for f in mp.frames.tolist())
        label_positions = f32(mp.positions)
    else:
        labels, label_positions = (), f32(np.zeros((0, 3)))
    return MotionPathDrawData(
        line_positions=f32(mp.positions), line_colors=f32(np.tile(line_rgba, (k, 1))),
        tick_positions=f32(mp.positions), tick_colors=f32(np.tile(line_rgba, (k, 1))), tick_size_px=float(tick_size),
        key_positions=f32(mp.key_positions), key_colors=f32(np.tile(key_rgba, (j, 1))), key_size_px=key_size,
        label_positions=label_positions, labels=labels)


__all__ = ["MotionPath", "MotionPathDrawData", "key_frames_of", "motion_path", "motion_path_draw_data"]
