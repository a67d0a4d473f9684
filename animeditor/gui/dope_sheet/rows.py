"""Rows of the dope sheet: their layout (:func:`build_sheet_rows`), the row index (rows by y) and
the per-channel key caches.

The rows are ``gui.keys.channel_rows``' (one group row per object and per animated bone, then one
row per curve, in the same order and with the same labels as the curve editor's channel list) plus
one row per **rotation track** (a quaternion-mode object's or bone's rotation, "Rotation
(Quaternion)"), in its owner's group where a rotation channel sorts: :class:`SheetRow` is a
``ChannelRow`` with ``track_ids``; a track's row has kind ``"track"``, and a group row's summary
covers its curves and its tracks. An owner animated only by a track (the showcase's Airplane) gets
a group of its own.

The layout is rebuilt only when the set of curves, tracks or objects changes (or a group is
collapsed); per-row key positions are cached on the channel *object* (curves and tracks are
immutable, so one that is the same object has the same keys), which makes a repaint after a time
change cost nothing here. A track key's colour class follows its interpolation: constant as a
constant key, slerp and nlerp as linear ones, squad (a smooth spline) as Bezier.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np

from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document
from animeditor.core.properties import all_properties
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
from animeditor.core.skeleton.armature import armature_of
from animeditor.core.target import bone_owner, parse_target
from animeditor.gui.keys.channel_rows import CHANNEL_ROW_PX, GROUP_ROW_PX, ChannelRow, channel_label
from animeditor.gui.keys.theme import INTERP_CLASSES, interp_classes

TRACK_LABEL = "Rotation (Quaternion)"
TRACKS = "rotation_tracks"

# rotation interpolation code -> the key colour class (INTERP_CLASSES: Bezier, Linear, Constant, Easing)
_TRACK_CLASS = np.zeros(len(ROTATION_INTERP_CODE), dtype=np.int8)
for _name, _class in (("constant", "Constant"), ("slerp", "Linear"), ("nlerp", "Linear"), ("squad", "Bezier")):
    _TRACK_CLASS[ROTATION_INTERP_CODE[_name]] = INTERP_CLASSES.index(_class)


@dataclass(frozen=True, slots=True)
class SheetRow(ChannelRow):
    """A dope sheet row: a ``ChannelRow`` (kind ``"object"`` or ``"channel"``) or a rotation track's
    row (kind ``"track"``, ``curve_ids`` empty); ``track_ids`` are the row's tracks (a group row's:
    all its owner's)."""

    track_ids: tuple[str, ...] = ()

    @property
    def channel_ids(self) -> tuple[str, ...]:
        """The row's curves, then its tracks."""
        return self.curve_ids + self.track_ids

    @property
    def channel_id(self) -> str:
        """The one channel of a channel or track row."""
        return (self.curve_ids + self.track_ids)[0]

    def channels(self) -> list[tuple[str, str]]:
        """The row's channels as document keys: ``("curves", id)`` and ``("rotation_tracks", id)``."""
        return [("curves", c) for c in self.curve_ids] + [(TRACKS, t) for t in self.track_ids]


def track_classes(interp: np.ndarray) -> np.ndarray:
    """(n,) int8 colour class of each rotation key's interpolation code."""
    return _TRACK_CLASS[np.asarray(interp, dtype=np.intp)]


def _owner_of(target: str) -> tuple[str, str | None] | None:
    try:
        t = parse_target(target)
    except ValueError:
        return None
    return t.object_id, t.bone


def _sort_key(target: str, order: dict[str, int]) -> tuple:
    # the property order of ``gui.keys.channel_rows`` (location, rotation, scale, ...)
    try:
        t = parse_target(target)
    except ValueError:
        return (len(order) + 1, target, 0, "")
    comp = t.component if isinstance(t.component, int) else 0
    return (order.get(t.property, len(order)), t.property, comp, str(t.component))


def _bone_rank(document: Document, object_id: str) -> dict[str, int]:
    obj = document.objects.get(object_id)
    if obj is None or obj.kind != "armature":
        return {}
    try:
        return dict(armature_of(obj).index)
    except (ValueError, KeyError, TypeError):
        return {}


def build_sheet_rows(document: Document, collapsed: set[str], only_objects: set[str] | None = None) -> list[SheetRow]:
    """Rows in display order (``gui.keys.channel_rows.build_rows``' order and labels) with the rotation
    tracks: objects in document order (then channels of missing objects), each followed by its
    channels in property order unless collapsed (a track where ``rotation_quaternion`` sorts); an
    armature's bones follow it, one group per animated bone in bone order ("Rig ▸ forearm")."""
    order = {spec.name: i for i, spec in enumerate(all_properties())}
    by_object: dict[str, dict[str | None, list[tuple[str, str]]]] = {}
    for collection, items in (("curves", document.curves), (TRACKS, document.rotation_tracks)):
        for cid, channel in items.items():
            owner = _owner_of(channel.target)
            oid, bone = owner if owner is not None else (channel.target.split("/", 1)[0], None)
            by_object.setdefault(oid, {}).setdefault(bone, []).append((collection, cid))
    object_ids = [o for o in document.objects if o in by_object] + [o for o in by_object if o not in document.objects]

    def target_of(key: tuple[str, str]) -> str:
        return getattr(document, key[0])[key[1]].target

    rows: list[SheetRow] = []
    top = 0
    for oid in object_ids:
        if only_objects is not None and oid not in only_objects:
            continue
        obj = document.objects.get(oid)
        name = obj.name if obj is not None and obj.name else oid
        if obj is None:
            name += " (missing)"
        rank = _bone_rank(document, oid)
        groups = sorted(by_object[oid], key=lambda b: (-1, "") if b is None else (rank.get(b, len(rank)), b))
        for bone in groups:
            owner = oid if bone is None else bone_owner(oid, bone)
            keys = sorted(by_object[oid][bone], key=lambda k: _sort_key(target_of(k), order))
            cids = tuple(c for coll, c in keys if coll == "curves")
            tids = tuple(c for coll, c in keys if coll == TRACKS)
            label = name if bone is None else f"{name} ▸ {bone}"
            rows.append(SheetRow("object", oid, cids, label, top, GROUP_ROW_PX, owner, bone, tids))
            top += GROUP_ROW_PX
            if owner in collapsed:
                continue
            for collection, cid in keys:
                if collection == "curves":
                    row = SheetRow("channel", oid, (cid,), channel_label(document, document.curves[cid].target),
                                   top, CHANNEL_ROW_PX, owner, bone)
                else:
                    row = SheetRow("track", oid, (), TRACK_LABEL, top, CHANNEL_ROW_PX, owner, bone, (cid,))
                rows.append(row)
                top += CHANNEL_ROW_PX
    return rows


class RowIndex:
    """Finds rows by y (content coordinates, 0 = top of the first row) with a bisection."""

    def __init__(self, rows: list[SheetRow]) -> None:
        self.rows = rows
        self._tops = [r.top_px for r in rows]
        self.height_px = rows[-1].top_px + rows[-1].height_px if rows else 0

    def row_at(self, y: float) -> int | None:
        i = bisect.bisect_right(self._tops, y) - 1
        if 0 <= i < len(self.rows) and y < self.rows[i].top_px + self.rows[i].height_px:
            return i
        return None

    def visible(self, y0: float, y1: float) -> range:
        """Indices of the rows overlapping content ``[y0, y1)``."""
        first = max(bisect.bisect_right(self._tops, y0) - 1, 0)
        last = bisect.bisect_left(self._tops, y1)
        return range(first, min(last, len(self.rows)))

    def find(self, channel_id: str, kind: str = "channel") -> SheetRow | None:
        """The row of ``kind`` showing the curve or track ``channel_id`` ("track": a track's own row;
        "object": the group row holding it), or None."""
        return next((r for r in self.rows if r.kind == kind and channel_id in r.channel_ids), None)


@dataclass(frozen=True, slots=True)
class CurveKeys:
    """A channel's keys in display form: ``frames`` (n,) float64 sorted, ``classes`` (n,) int8;
    ``curve`` is the curve or rotation track they were made from."""

    curve: Curve | RotationTrack
    fps: float
    frames: np.ndarray
    classes: np.ndarray


class KeyCache:
    """Per-channel frames and colour classes, recomputed only when the channel object or fps changes;
    per-group summary frames likewise. Curves and tracks are cached apart (their ids may coincide)."""

    def __init__(self) -> None:
        self._curves: dict[tuple[str, str], CurveKeys] = {}
        self._summaries: dict[str, tuple[tuple, np.ndarray]] = {}

    def keys(self, curve_id: str, curve: Curve | RotationTrack, fps: float) -> CurveKeys:
        """The keys of a curve or (given a ``RotationTrack``) a track."""
        track = isinstance(curve, RotationTrack)
        slot = (TRACKS if track else "curves", curve_id)
        entry = self._curves.get(slot)
        if entry is None or entry.curve is not curve or entry.fps != fps:
            frames = np.asarray(curve.times) * fps
            entry = CurveKeys(curve, fps, frames, track_classes(curve.interp) if track else interp_classes(curve.interp))
            self._curves[slot] = entry
        return entry

    def summary(self, object_id: str, document: Document, curve_ids: tuple[str, ...],
                track_ids: tuple[str, ...] = ()) -> np.ndarray:
        """(m,) sorted unique frames of the keys of ``curve_ids`` and ``track_ids``."""
        channels = tuple(document.curves.get(c) for c in curve_ids) + \
            tuple(document.rotation_tracks.get(t) for t in track_ids)
        token = (document.fps,) + channels
        hit = self._summaries.get(object_id)
        if hit is not None and len(hit[0]) == len(token) and all(a is b for a, b in zip(hit[0], token)):
            return hit[1]
        ids = curve_ids + track_ids
        parts = [self.keys(c, cv, document.fps).frames for c, cv in zip(ids, channels) if cv is not None]
        frames = np.unique(np.concatenate(parts)) if parts else np.empty(0)
        self._summaries[object_id] = (token, frames)
        return frames

    def forget(self, keep_curve_ids, keep_track_ids=()) -> None:
        """Drop entries of channels that no longer exist."""
        keep = {("curves", c) for c in keep_curve_ids} | {(TRACKS, t) for t in keep_track_ids}
        for slot in [s for s in self._curves if s not in keep]:
            del self._curves[slot]
