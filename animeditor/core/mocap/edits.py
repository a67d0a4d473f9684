"""Reduce and smooth on a document: which channels, their errors, one patch each.

A selection is curve ids and rotation-track ids (all of the document's when not given), and
optionally key ids per channel (then each channel's span from its first to its last listed key).
Locked channels are left alone (``core.channel_flags.skip_locked``); the report says how many.
Errors are in each channel's units: value units, degrees for Euler angle curves, degrees for
quaternion tracks; ``relative`` errors are a fraction of each curve's range of values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Mapping

import numpy as np

from animeditor.core.channel_flags import skip_locked
from animeditor.core.curves.reduce import NO_CHANGE, ReduceStats, is_angle_channel, reduce_curves
from animeditor.core.curves.smooth import smooth_curves
from animeditor.core.document import Document, Patch
from animeditor.core.mocap.tracks import reduce_tracks, smooth_tracks
from animeditor.core.rotation.euler_filter import filter_euler
from animeditor.core.target import parse_target


@dataclass(frozen=True)
class ReduceReport:
    """Curves' and tracks' statistics, and how many locked channels were left alone."""

    curves: ReduceStats
    tracks: ReduceStats
    locked: int = 0

    def describe(self) -> str:
        parts = []
        if self.curves.channels:
            parts.append(f"{self.curves.channels} curve{'s' if self.curves.channels != 1 else ''}: "
                         f"{self.curves.keys_before} keys -> {self.curves.keys_after} "
                         f"(largest error {self.curves.max_error:.4g})")
        if self.tracks.channels:
            parts.append(f"{self.tracks.channels} rotation track{'s' if self.tracks.channels != 1 else ''}: "
                         f"{self.tracks.keys_before} keys -> {self.tracks.keys_after} "
                         f"(largest angle {self.tracks.max_error:.4g}°)")
        if self.locked:
            parts.append(f"{self.locked} locked channel{'s' if self.locked != 1 else ''} left alone")
        return "; ".join(parts) if parts else "nothing to reduce (no channel with three keys or more)"


def _chosen(collection: Mapping, ids: Iterable[str] | None) -> dict:
    if ids is None:
        return dict(collection)
    out = {}
    for i in ids:
        if i not in collection:
            raise KeyError(f"no channel {i!r}")
        out[i] = collection[i]
    return out


def _keys_for(ids: Mapping, key_ids: Mapping[str, Iterable[str]] | None):
    if key_ids is None:
        return None
    return {i: list(key_ids[i]) for i in ids if i in key_ids}


def reduce_patch(document: Document, error: float, *, angle_deg: float | None = None, relative: bool = False,
                 curve_ids: Iterable[str] | None = None, track_ids: Iterable[str] | None = None,
                 key_ids: Mapping[str, Iterable[str]] | None = None) -> tuple[Patch, ReduceReport]:
    """The patch reducing the chosen channels (see the module docstring) and its report.

    ``error``: curves' error (value units, degrees for Euler curves), or with ``relative`` the
    fraction of each curve's range; ``angle_deg``: quaternion tracks' angle (default ``error``
    when it is absolute; tracks are left out otherwise)."""
    if not (math.isfinite(error) and error >= 0):
        raise ValueError(f"the error must be a finite number >= 0; got {error!r}")
    curves = _chosen(document.curves, curve_ids)
    tracks = _chosen(document.rotation_tracks, track_ids)
    if relative:
        errors = {}
        for cid, c in curves.items():
            span = float(np.ptp(c.values)) if len(c) else 0.0
            errors[cid] = error * span * (180.0 / math.pi if is_angle_channel(c.target) else 1.0)
    else:
        errors = error
    new_curves, curve_stats = reduce_curves(curves, errors, fps=document.fps, key_ids=_keys_for(curves, key_ids))
    if angle_deg is None and not relative:
        angle_deg = error
    track_stats = NO_CHANGE
    new_tracks: dict = {}
    if angle_deg is not None:
        new_tracks, track_stats = reduce_tracks(tracks, angle_deg, fps=document.fps, key_ids=_keys_for(tracks, key_ids))
    patch: Patch = {("curves", cid): c for cid, c in new_curves.items()}
    patch.update({("rotation_tracks", tid): t for tid, t in new_tracks.items()})
    kept, skipped = skip_locked(document, patch)
    if skipped:
        # Recount without the locked ones.
        curve_stats = _restat(document, kept, "curves", new_curves, curves, errors, key_ids, curve_stats)
        track_stats = _restat(document, kept, "rotation_tracks", new_tracks, tracks, angle_deg, key_ids, track_stats)
    return kept, ReduceReport(curve_stats, track_stats, len(skipped))


def _restat(document, kept, collection, new, old, errors, key_ids, stats):
    ids = [i for i in new if (collection, i) in kept]
    if len(ids) == len(new):
        return stats
    if not ids:
        return NO_CHANGE
    chosen = {i: old[i] for i in ids}
    if collection == "curves":
        return reduce_curves(chosen, errors, fps=document.fps, key_ids=_keys_for(chosen, key_ids))[1]
    return reduce_tracks(chosen, errors, fps=document.fps, key_ids=_keys_for(chosen, key_ids))[1]


def smooth_patch(document: Document, method: str, *, cutoff_hz: float | None = None, order: int = 2,
                 sigma_frames: float | None = None, curve_ids: Iterable[str] | None = None,
                 track_ids: Iterable[str] | None = None, key_ids: Mapping[str, Iterable[str]] | None = None,
                 euler_filter: bool = True) -> tuple[Patch, int]:
    """The patch smoothing the chosen channels (Butterworth at ``cutoff_hz`` or Gaussian of
    ``sigma_frames``) and how many locked channels it left alone. Euler curves are run through the
    Euler filter first (per owner, when all three of its angle curves are chosen and share key
    times), so a wrap by a turn is not smoothed into a spin; quaternion tracks are smoothed on
    the sign-aligned quaternion."""
    args = dict(cutoff_hz=cutoff_hz, order=order, sigma_frames=sigma_frames)
    curves = _chosen(document.curves, curve_ids)
    tracks = _chosen(document.rotation_tracks, track_ids)
    if euler_filter and key_ids is None:  # (a key span would carry the filter's turns outside it)
        curves = _euler_filtered(document, curves)
    new_curves = smooth_curves(curves, method, fps=document.fps, key_ids=_keys_for(curves, key_ids), **args)
    new_tracks = smooth_tracks(tracks, method, fps=document.fps, key_ids=_keys_for(tracks, key_ids), **args)
    patch: Patch = {("curves", cid): c for cid, c in new_curves.items()}
    patch.update({("rotation_tracks", tid): t for tid, t in new_tracks.items()})
    kept, skipped = skip_locked(document, patch)
    return kept, len(skipped)


def _euler_filtered(document: Document, curves: dict) -> dict:
    """Curves with each owner's three Euler curves made continuous where they share key times."""
    from animeditor.core.skeleton.edits import owner_exists, owner_value

    by_owner: dict[str, dict[int, str]] = {}
    for cid, c in curves.items():
        try:
            t = parse_target(c.target)
        except ValueError:
            continue
        if t.property == "rotation_euler" and isinstance(t.component, int):
            by_owner.setdefault(t.owner, {})[t.component] = cid
    out = dict(curves)
    for owner, axes in by_owner.items():
        if len(axes) != 3 or not owner_exists(document, owner):
            continue
        mode = owner_value(document, owner).rotation_mode
        if mode == "quaternion" or len(mode) != 3:
            continue
        trio = [curves[axes[i]] for i in range(3)]
        if not all(len(c) == len(trio[0]) and np.array_equal(c.times, trio[0].times) for c in trio):
            continue
        angles = np.stack([c.values for c in trio], axis=1)
        left = np.stack([c.handle_left for c in trio], axis=1)
        right = np.stack([c.handle_right for c in trio], axis=1)
        result = filter_euler(angles, mode, left, right)
        for i in range(3):
            out[axes[i]] = trio[i].replace(values=result.angles[:, i], handle_left=result.handles_left[:, i],
                                           handle_right=result.handles_right[:, i])
    return out


__all__ = ["ReduceReport", "reduce_patch", "smooth_patch"]
