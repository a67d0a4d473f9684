"""Quaternion rotation tracks in the curve editor: each track drawn as four component curves, W X Y Z.

A rotation track (``core.rotation.track.RotationTrack``) is not a set of curves: its keys are whole
quaternions interpolated together (slerp, squad...). The curve editor shows what it evaluates to,
as Blender's Graph Editor shows a quaternion's four F-curves: each component is the track sampled at
the plot's resolution (``RotationTrack.sample`` at the same frames a curve is sampled at, plus the
key frames in view), solid between the first and last key and dashed outside (the track holds its
end keys), with its keys as points at the key times (drawn selected when the dope sheet selected
them). They are read-only here: their keys are not picked, moved or selected (a click on one says
where they are edited: the dope sheet or the rotation inspector); the channel toggles (mute, lock,
hide: the track's own flags; solo) apply.

A component is named by ``(track id, index)``, index 0..3 for w, x, y, z (``COMPONENTS``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from PySide6.QtGui import QColor

from animeditor.core.rotation.track import RotationTrack
from animeditor.gui.curve_editor.display import CurveSamples, DisplayMap, view_frames
from animeditor.gui.curve_editor.layers import HandleMarks, KeyMarks
from animeditor.gui.keys import theme

COMPONENTS = "WXYZ"
READ_ONLY_MESSAGE = ("Quaternion rotation keys are edited in the dope sheet or the rotation inspector; "
                     "the curve editor shows their W X Y Z read-only")

TrackComponent = tuple[str, int]   # (rotation track id, 0..3 for w, x, y, z)

_EMPTY = np.empty(0)
_NO_HANDLES = HandleMarks(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0, dtype=np.int8), np.zeros(0, dtype=np.intp))


def component_label(k: int) -> str:
    """``"Quaternion W"`` ... ``"Quaternion Z"`` (the dope sheet's row is "Quaternion Rotation")."""
    return f"Quaternion {COMPONENTS[k]}"


def component_color(document, track_id: str, k: int) -> QColor:
    """W nearly white, X Y Z the colours of Rotation X Y Z, shifted per object as curves are."""
    from animeditor.core.target import target_object_id

    objects = list(document.objects)
    try:
        oid = target_object_id(document.rotation_tracks[track_id].target)
    except (KeyError, ValueError):
        return theme.TEXT_DIM
    index = objects.index(oid) if oid in objects else 0
    if k == 0:   # nearly white: no axis
        return QColor.fromHsvF((0.14 + 0.045 * (index % 5)) % 1.0, 0.12, 0.95)
    return theme.channel_color("rotation_euler", k - 1, index)


@dataclass(frozen=True, slots=True)
class TrackSamples:
    """A track sampled over one view: ``solid_x`` (k,) frames with ``solid_q`` (k, 4), between the
    first and last key; ``dashed_x`` (m,) the frames before and after (NaN between the sides) with
    ``dashed_q`` (m, 4) (NaN rows there)."""

    solid_x: np.ndarray
    solid_q: np.ndarray
    dashed_x: np.ndarray
    dashed_q: np.ndarray


def sample_track(track: RotationTrack, fps: float, first_frame: float, last_frame: float, count: int) -> TrackSamples:
    """Sample ``track`` at ``count`` frames evenly over ``[first_frame, last_frame]`` plus its key
    frames in that range, as ``display.sample_curve`` samples a curve (one ``sample`` call for all)."""
    if len(track) == 0:
        return TrackSamples(_EMPTY, np.zeros((0, 4)), _EMPTY, np.zeros((0, 4)))
    solid_x, dashed_x = view_frames(np.asarray(track.times) * fps, first_frame, last_frame, count)
    finite = np.isfinite(dashed_x)
    q = track.sample(np.concatenate([solid_x, dashed_x[finite]]) / fps)
    dashed_q = np.full((dashed_x.size, 4), np.nan)
    dashed_q[finite] = q[solid_x.size:]
    return TrackSamples(solid_x, q[:solid_x.size], dashed_x, dashed_q)


def component_samples(samples: TrackSamples, k: int, mapping: DisplayMap) -> CurveSamples:
    """One component of sampled track as a curve's samples (plot coordinates and paths)."""
    return CurveSamples.build(samples.solid_x, mapping.to_display(samples.solid_q[:, k]),
                              samples.dashed_x, mapping.to_display(samples.dashed_q[:, k]))


def key_values(track: RotationTrack) -> np.ndarray:
    """(n, 4) the track's value at each key time: the keys on the curves drawn (the track's own
    hemisphere-aligned keys, so a key's sign matches the segments on both sides)."""
    return track.sample(np.asarray(track.times)) if len(track) else np.zeros((0, 4))


def component_map(track: RotationTrack, k: int, normalize: bool) -> DisplayMap:
    """Components are unitless (shown as they are); with "Normalize" the component's range between
    the first and last key goes to -1...1 (a flat one to 0), as a curve's does."""
    if not normalize or len(track) == 0:
        return DisplayMap(1.0, 0.0)
    t0, t1 = float(track.times[0]), float(track.times[-1])
    values = track.sample(np.linspace(t0, t1, 257))[:, k] if t1 > t0 else key_values(track)[:, k]
    lo, hi = float(np.min(values)), float(np.max(values))
    if not hi - lo > 1e-12 * max(1.0, abs(hi)):
        return DisplayMap(1.0, -lo)
    return DisplayMap(2.0 / (hi - lo), -(hi + lo) / (hi - lo))


def component_marks(track: RotationTrack, k: int, mapping: DisplayMap, fps: float, selected=()) -> KeyMarks:
    """The keys of one component in plot coordinates, no handles; ``selected``: the ids of the
    track's keys selected (in the dope sheet: shown selected here too); greyed when the track is
    locked."""
    x = np.asarray(track.times) * fps
    y = mapping.to_display(key_values(track)[:, k])
    mask = np.isin(np.asarray(track.key_ids, dtype=object), list(selected)) if selected else np.zeros(x.size, bool)
    return KeyMarks(x, y, mask, _NO_HANDLES, _NO_HANDLES, locked=bool(track.lock))


def frame_points(track: RotationTrack, k: int, mapping: DisplayMap, fps: float) -> tuple[np.ndarray, np.ndarray]:
    """(frames, display values) that framing (Home, a selection change) fits for one component:
    its keys and the component between the first and last key."""
    if len(track) == 0:
        return _EMPTY, _EMPTY
    t = np.asarray(track.times)
    if len(track) > 1:
        t = np.concatenate([t, np.linspace(t[0], t[-1], 200)])
    return t * fps, mapping.to_display(track.sample(t)[:, k])


class TrackSampleCache:
    """Each track's samples over the current view, shared by its four components; re-sampled only
    when the track object or the view (range, resolution, fps) changed."""

    def __init__(self) -> None:
        self._entries: dict[str, tuple[RotationTrack, tuple, TrackSamples]] = {}

    def get(self, track_id: str, track: RotationTrack, fps: float, first_frame: float, last_frame: float,
            count: int) -> TrackSamples:
        token = (fps, first_frame, last_frame, count)
        hit = self._entries.get(track_id)
        if hit is not None and hit[0] is track and hit[1] == token:
            return hit[2]
        samples = sample_track(track, fps, first_frame, last_frame, count)
        self._entries[track_id] = (track, token, samples)
        return samples

    def forget(self, keep) -> None:
        keep = set(keep)
        for tid in [t for t in self._entries if t not in keep]:
            del self._entries[tid]


__all__ = ["COMPONENTS", "READ_ONLY_MESSAGE", "TrackComponent", "TrackSampleCache", "TrackSamples",
           "component_color", "component_label", "component_map", "component_marks", "component_samples",
           "frame_points", "key_values", "sample_track"]
