"""What the curve editor draws for each curve: its display mapping and its densely sampled path.

The plot's x is frames and y is the *displayed* value ``y = scale * value + offset``: degrees for
``rotation_euler`` channels, and with "Normalize" each curve scaled to -1...1 (display only; edits
map back through :class:`DisplayMap`). Curves are evaluated with ``Curve.sample`` at pixel resolution
of the visible x range, never through a separate approximation; a sample is recomputed only when
the curve object, its mapping, the range or the resolution changed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pyqtgraph.functions import arrayToQPath
from PySide6.QtGui import QPainterPath

from animeditor.core.curve import Curve
from animeditor.core.target import parse_target

DEG_PER_RAD = 180.0 / math.pi


@dataclass(frozen=True, slots=True)
class DisplayMap:
    """``display = scale * value + offset`` (scale > 0)."""

    scale: float = 1.0
    offset: float = 0.0

    def to_display(self, value):
        return value * self.scale + self.offset

    def to_value(self, display):
        return (display - self.offset) / self.scale


def unit_scale(target: str) -> float:
    """Display units per model unit: degrees per radian for Euler rotations, else 1."""
    try:
        return DEG_PER_RAD if parse_target(target).property == "rotation_euler" else 1.0
    except ValueError:
        return 1.0


def display_map(curve: Curve, normalize: bool) -> DisplayMap:
    """The mapping of ``curve`` (normalised: its range over the keys, handles and the curve itself
    between the first and last key goes to -1...1; a flat curve goes to 0)."""
    unit = unit_scale(curve.target)
    if not normalize or len(curve) == 0:
        return DisplayMap(unit, 0.0)
    t0, t1 = curve.time_range()
    inside = curve.sample(np.linspace(t0, t1, 257)) if t1 > t0 else np.asarray(curve.values)
    values = np.concatenate([inside, curve.values, curve.handle_left[:, 1], curve.handle_right[:, 1]])
    lo, hi = float(np.min(values)), float(np.max(values))
    if not hi - lo > 1e-12 * max(1.0, abs(hi)):
        return DisplayMap(1.0, -lo)
    return DisplayMap(2.0 / (hi - lo), -(hi + lo) / (hi - lo))


@dataclass(frozen=True, slots=True)
class CurveSamples:
    """Paths in plot coordinates: ``solid`` between the first and last key, ``dashed`` the
    extrapolation before and after (one path, broken between the two sides)."""

    solid: QPainterPath
    dashed: QPainterPath
    y_range: tuple[float, float]


def sample_curve(curve: Curve, mapping: DisplayMap, fps: float, first_frame: float, last_frame: float,
                 count: int) -> CurveSamples:
    """Sample ``curve`` at ``count`` frames evenly over ``[first_frame, last_frame]`` plus its key times
    in that range (so corners sit exactly on keys)."""
    frames = np.linspace(first_frame, last_frame, max(count, 2))
    if len(curve) == 0:
        empty = QPainterPath()
        return CurveSamples(empty, empty, (0.0, 0.0))
    key_frames = np.asarray(curve.times) * fps
    k0, k1 = float(key_frames[0]), float(key_frames[-1])
    lo, hi = np.searchsorted(key_frames, (first_frame, last_frame))
    inside = frames[(frames > k0) & (frames < k1)]
    solid_frames = np.concatenate([inside, key_frames[lo:hi], [k0, k1]])
    solid_frames = np.unique(solid_frames)  # the end keys sit outside the view at most one segment away
    before = frames[frames < k0]
    after = frames[frames > k1]
    parts = []
    if before.size:
        parts.append(np.concatenate([before, [k0]]))
    if after.size:
        if parts:
            parts.append([np.nan])
        parts.append(np.concatenate([[k1], after]))
    dashed_frames = np.concatenate(parts) if parts else np.empty(0)
    solid_y = mapping.to_display(curve.sample(solid_frames / fps))
    finite = np.isfinite(dashed_frames)
    dashed_y = np.full(dashed_frames.shape, np.nan)
    dashed_y[finite] = mapping.to_display(curve.sample(dashed_frames[finite] / fps))
    solid = arrayToQPath(solid_frames, solid_y, connect="all", finiteCheck=False)
    dashed = arrayToQPath(dashed_frames, dashed_y, connect="finite", finiteCheck=False) if dashed_frames.size else QPainterPath()
    ys = np.concatenate([solid_y, dashed_y[finite]])
    return CurveSamples(solid, dashed, (float(np.min(ys)), float(np.max(ys))) if ys.size else (0.0, 0.0))


class SampleCache:
    """Remembers each curve's samples; reuses them while the curve object and the view are unchanged."""

    def __init__(self) -> None:
        self._entries: dict[str, tuple[tuple, CurveSamples]] = {}

    def get(self, curve_id: str, curve: Curve, mapping: DisplayMap, fps: float, first_frame: float,
            last_frame: float, count: int) -> CurveSamples:
        token = (mapping, fps, first_frame, last_frame, count)
        hit = self._entries.get(curve_id)
        if hit is not None and hit[0][0] is curve and hit[0][1:] == token:
            return hit[1]
        samples = sample_curve(curve, mapping, fps, first_frame, last_frame, count)
        self._entries[curve_id] = ((curve,) + token, samples)
        return samples

    def forget(self, keep) -> None:
        keep = set(keep)
        for cid in [c for c in self._entries if c not in keep]:
            del self._entries[cid]
