"""Clean: remove keys that change nothing, and channels that are constant.

A key *changes nothing* when its curve without it stays within the tolerance of the curve with it
at every frame and half-frame: candidates are the keys inside flat runs (value and handles within
the tolerance of both neighbours', as Blender's Clean Keys finds them), removed together and
checked by sampling (a curve whose check fails keeps its keys). A curve is *constant* when every
value and handle height is within the tolerance of its first key's value: it is removed and its
property's rest value set to that value, so nothing moves (Blender's Clean Channels). A rotation
track whose every key is within the tolerance (as an angle in degrees) of its first is removed the
same way, the owner's rest ``rotation_quaternion`` set to the first key.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Iterable

import numpy as np

from animeditor.core.channel_flags import skip_locked
from animeditor.core.curves.curve import Curve
from animeditor.core.curves.reduce import is_angle_channel, sample_grid
from animeditor.core.document import Document, Patch
from animeditor.core.mocap.tracks import rotation_angle
from animeditor.core.target import parse_target


@dataclass(frozen=True)
class CleanReport:
    keys_removed: int
    channels_removed: int
    locked: int = 0

    def describe(self) -> str:
        text = (f"removed {self.keys_removed} key{'s' if self.keys_removed != 1 else ''} and "
                f"{self.channels_removed} constant channel{'s' if self.channels_removed != 1 else ''}")
        if self.locked:
            text += f"; {self.locked} locked channel{'s' if self.locked != 1 else ''} left alone"
        return text


def clean_curve(curve: Curve, tolerance: float, fps: float) -> Curve:
    """The curve without the keys inside flat runs, when that changes it by at most ``tolerance``."""
    n = len(curve)
    if n < 3:
        return curve
    v = curve.values
    flat_key = (np.abs(curve.handle_left[:, 1] - v) <= tolerance) & (np.abs(curve.handle_right[:, 1] - v) <= tolerance)
    same_prev = np.zeros(n, dtype=bool)
    same_next = np.zeros(n, dtype=bool)
    same_prev[1:] = np.abs(np.diff(v)) <= tolerance
    same_next[:-1] = same_prev[1:]
    candidate = flat_key & same_prev & same_next
    candidate[0] = candidate[-1] = False
    for _ in range(2):
        if not candidate.any():
            return curve
        keep = np.flatnonzero(~candidate)
        cols = {name: np.asarray(getattr(curve, name))[keep] for name in
                ("times", "values", "handle_left", "handle_right", "handle_left_type", "handle_right_type",
                 "interp", "easing", "back", "amplitude", "period_s")}
        new = curve.replace(key_ids=[curve.key_ids[i] for i in keep], **cols)
        grid, _ = sample_grid(float(curve.times[0]), float(curve.times[-1]), fps)
        if np.abs(new.sample(grid, fps) - curve.sample(grid, fps)).max() <= tolerance:
            return new
        # Only keys deep inside runs (both neighbours removable too) on the second try.
        deep = candidate.copy()
        deep[1:-1] &= candidate[:-2] & candidate[2:]
        candidate = deep
    return curve


def is_constant(curve: Curve, tolerance: float) -> bool:
    if len(curve) == 0:
        return False
    v0 = curve.values[0]
    return bool(np.all(np.abs(curve.values - v0) <= tolerance)
                and np.all(np.abs(curve.handle_left[:, 1] - v0) <= tolerance)
                and np.all(np.abs(curve.handle_right[:, 1] - v0) <= tolerance))


def clean_patch(document: Document, tolerance: float, *, curve_ids: Iterable[str] | None = None,
                track_ids: Iterable[str] | None = None, keys: bool = True,
                channels: bool = True) -> tuple[Patch, CleanReport]:
    """The patch cleaning the chosen channels (all when not given): with ``keys`` the keys that
    change nothing, with ``channels`` the constant channels. ``tolerance`` is in value units,
    degrees for Euler curves and rotation tracks."""
    from animeditor.core.skeleton.edits import owner_exists, owner_patch_value, with_owner_value

    if not (math.isfinite(tolerance) and tolerance >= 0):
        raise ValueError(f"the tolerance must be a finite number >= 0; got {tolerance!r}")
    curve_ids = list(document.curves) if curve_ids is None else list(curve_ids)
    track_ids = list(document.rotation_tracks) if track_ids is None else list(track_ids)
    patch: Patch = {}
    removed_keys = removed_channels = 0
    owners_changed: dict[str, object] = {}
    for cid in curve_ids:
        curve = document.curves[cid]
        tol = math.radians(tolerance) if is_angle_channel(curve.target) else tolerance
        if curve.lock:
            continue
        if channels and is_constant(curve, tol):
            try:
                t = parse_target(curve.target)
            except ValueError:
                continue
            if not owner_exists(document, t.owner):
                continue
            owner = owners_changed.get(t.owner) or owner_patch_value(document, t.owner, patch)
            try:
                index = owner.component_index(t.property, t.component)
                rest = list(owner.value(t.property))
            except (KeyError, ValueError, IndexError):
                continue
            rest[index] = float(curve.values[0])
            props = dict(owner.properties)
            props[t.property] = tuple(rest)
            owners_changed[t.owner] = replace(owner, properties=props)
            patch[("curves", cid)] = None
            removed_channels += 1
            continue
        if keys:
            new = clean_curve(curve, tol, document.fps)
            if len(new) != len(curve):
                patch[("curves", cid)] = new
                removed_keys += len(curve) - len(new)
    for tid in track_ids:
        track = document.rotation_tracks[tid]
        if track.lock or not channels or len(track) == 0:
            continue
        if np.degrees(rotation_angle(track.values, np.broadcast_to(track.values[0], track.values.shape))).max() <= tolerance:
            owner_path = parse_target(track.target).owner
            if not owner_exists(document, owner_path):
                continue
            owner = owners_changed.get(owner_path) or owner_patch_value(document, owner_path, patch)
            props = dict(owner.properties)
            props["rotation_quaternion"] = tuple(float(x) for x in track.values[0])
            owners_changed[owner_path] = replace(owner, properties=props)
            patch[("rotation_tracks", tid)] = None
            removed_channels += 1
    for owner_path, value in owners_changed.items():
        with_owner_value(document, owner_path, value, patch)
    kept, skipped = skip_locked(document, patch)
    return kept, CleanReport(removed_keys, removed_channels, len(skipped))


__all__ = ["CleanReport", "clean_curve", "clean_patch", "is_constant"]
