"""Moving and scaling keys of the document's curves: the one implementation behind every editor.

A key drag, a G (grab) or S (scale) in the dope sheet or the curve editor, and the Key menu's
move/scale actions all describe their edit as a :class:`Move` or a :class:`Scale` and apply it
with :func:`retime`, which returns the new curves (pure: nothing is installed; the caller pushes
them as one undo command). On top of ``edits.move_keys`` / ``edits.scale_keys`` (which re-sort
keys and merge collisions, the moved keys winning) this module owns the frame rules:

* a move by whole frames lands keys that were on frames exactly on frames (``t + dt`` alone can
  miss ``(f + d) / fps`` by an ulp, and such drift would pile up over many drags): :func:`land_on_frames`;
* a scale with ``snap_fps`` moves each scaled key to its nearest whole frame (two keys landing on
  one frame merge, the later one wins): :func:`snap_keys_to_frames`.

Each edit also maps key times without building curves (:meth:`Move.map_times`,
:meth:`Scale.map_times`), so a preview that draws only where keys go agrees with the commit.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Mapping, Union

import numpy as np

from animeditor.core.curves import edits
from animeditor.core.curves.curve import Curve
from animeditor.core.curves.edits import TIME_EPSILON_S

# Per-curve amounts (a value offset or pivot in each curve's own units), or one for all curves.
PerCurve = Union[float, Mapping[str, float]]


def per_curve(amount: PerCurve, curve_id: str) -> float:
    """The amount for ``curve_id`` (0 for a curve a mapping leaves out)."""
    return float(amount.get(curve_id, 0.0)) if isinstance(amount, Mapping) else float(amount)


def snap_time(time_s: float, fps: float) -> float:
    """``time_s`` rounded to the nearest whole frame."""
    return round(time_s * fps) / fps


def is_whole_frames(dt_s: float, fps: float) -> bool:
    """Whether ``dt_s`` is a whole number of frames (to 1e-9 frame)."""
    return abs(dt_s * fps - round(dt_s * fps)) < 1e-9


def land_on_frames(curve: Curve, key_ids: Iterable[str], fps: float, tolerance_frames: float = 1e-6) -> Curve:
    """``curve`` with those keys that lie within ``tolerance_frames`` of a whole frame put exactly on it."""
    idx = np.array([curve.index_of(k) for k in key_ids if k in curve.key_ids], dtype=np.intp)
    if not idx.size:
        return curve
    frames = np.asarray(curve.times)[idx] * fps
    whole = np.round(frames)
    near = np.abs(frames - whole) < tolerance_frames
    times = np.array(curve.times)
    times[idx[near]] = whole[near] / fps
    if np.array_equal(times, curve.times):
        return curve
    return curve.replace(times=times)


def snap_keys_to_frames(curve: Curve, key_ids: Iterable[str], fps: float) -> Curve:
    """``curve`` with each of these keys moved (with its handles) to its nearest whole frame; a key
    landing on another key's time overwrites it (``edits.move_keys``' collision rule)."""
    # Keys sharing a rounding offset move together, so a regular spacing costs one edit, not one per key.
    # The offset is exact (t and its frame are within a factor 2, so frame - t is exact and t + offset
    # lands on the frame's time exactly).
    by_offset: dict[float, list[str]] = {}
    for kid in key_ids:
        if kid not in curve.key_ids:
            continue  # overwritten by another scaled key
        t = float(curve.times[curve.index_of(kid)])
        dt = snap_time(t, fps) - t
        if abs(dt) > TIME_EPSILON_S:
            by_offset.setdefault(dt, []).append(kid)
    for dt, ids in by_offset.items():
        alive = [k for k in ids if k in curve.key_ids]
        if alive:
            curve = edits.move_keys(curve, alive, dt)
    return curve


def scale_values(curve: Curve, key_ids: Iterable[str], pivot: float, factor: float) -> Curve:
    """Scale these keys' values (and their handles' values) about ``pivot`` by ``factor``."""
    if factor == 1.0:
        return curve
    idx = np.array([curve.index_of(k) for k in key_ids], dtype=np.intp)
    if not idx.size:
        return curve
    values = np.array(curve.values)
    left, right = np.array(curve.handle_left), np.array(curve.handle_right)
    for column in (values, left[:, 1], right[:, 1]):
        column[idx] = pivot + (column[idx] - pivot) * factor
    return curve.replace(values=values, handle_left=left, handle_right=right)


@dataclass(frozen=True)
class Move:
    """Keys move by ``dt_s`` seconds and ``dvalue`` (each curve's own units; a mapping gives one
    per curve id). With ``fps``, a whole-frame move lands keys on frames (:func:`land_on_frames`)."""

    dt_s: float = 0.0
    dvalue: PerCurve = 0.0
    fps: float | None = None

    @property
    def is_identity(self) -> bool:
        values = self.dvalue.values() if isinstance(self.dvalue, Mapping) else (self.dvalue,)
        return self.dt_s == 0.0 and all(v == 0.0 for v in values)

    def map_times(self, times_s: np.ndarray) -> np.ndarray:
        """Where keys at ``times_s`` go (before collisions are resolved)."""
        return np.asarray(times_s) + self.dt_s

    def apply(self, curve: Curve, key_ids: list[str], curve_id: str = "") -> Curve:
        moved = edits.move_keys(curve, key_ids, self.dt_s, per_curve(self.dvalue, curve_id))
        if self.fps is not None and self.dt_s != 0.0 and is_whole_frames(self.dt_s, self.fps):
            moved = land_on_frames(moved, key_ids, self.fps)
        return moved


@dataclass(frozen=True)
class Scale:
    """Keys' times scale about ``pivot_s`` by ``factor`` (> 0), then with ``snap_fps`` each goes to
    its nearest whole frame; their values scale about ``value_pivot`` (per curve, own units) by
    ``value_factor``."""

    pivot_s: float
    factor: float = 1.0
    snap_fps: float | None = None
    value_factor: float = 1.0
    value_pivot: PerCurve = field(default=0.0)

    def __post_init__(self) -> None:
        if not self.factor > 0:
            raise ValueError(f"time scale factor must be > 0; got {self.factor!r}")

    @property
    def is_identity(self) -> bool:
        return self.factor == 1.0 and self.value_factor == 1.0

    def map_times(self, times_s: np.ndarray) -> np.ndarray:
        """Where keys at ``times_s`` go (before collisions are resolved)."""
        t = self.pivot_s + (np.asarray(times_s) - self.pivot_s) * self.factor
        return t if self.snap_fps is None else np.round(t * self.snap_fps) / self.snap_fps

    def apply(self, curve: Curve, key_ids: list[str], curve_id: str = "") -> Curve:
        out = curve
        if self.value_factor != 1.0:
            out = scale_values(out, key_ids, per_curve(self.value_pivot, curve_id), self.value_factor)
        if self.factor != 1.0:
            out = edits.scale_keys(out, key_ids, self.pivot_s, self.factor)
            if self.snap_fps is not None:
                out = snap_keys_to_frames(out, key_ids, self.snap_fps)
        return out


Retime = Union[Move, Scale]


def retime(curves: Mapping[str, Curve], keys: Mapping[str, Iterable[str]], edit: Retime) -> dict[str, Curve]:
    """``{curve_id: new curve}`` for the curves in ``keys`` (``{curve_id: key ids}``) with ``edit``
    applied to those keys; empty when the edit changes nothing (an identity, or no keys)."""
    if edit.is_identity:
        return {}
    out = {}
    for cid, ids in keys.items():
        ids = list(ids)
        if ids:
            out[cid] = edit.apply(curves[cid], ids, cid)
    return out


__all__ = ["Move", "PerCurve", "Retime", "Scale", "is_whole_frames", "land_on_frames", "per_curve", "retime",
           "scale_values", "snap_keys_to_frames", "snap_time"]
