"""The Document: the one mutable root of the animation model.

It holds scene objects, curves (scalar F-curves), rotation tracks (quaternion keys), assets, the
frame rate, the frame range and the current time, and announces every change with past-tense
signals. Nothing outside it assigns into it: the collections are read-only mappings, and edits are
*patches*, mappings from ``(collection, id)`` to the new value (``None`` removes the item), applied
with :meth:`Document.apply_patch`, which bumps the revision, emits the signals and returns the
inverse patch, so an undo command is just ``(patch, inverse)``. Loaders build a whole document at
once with :meth:`Document.from_parts` (revision 0, no signals: nobody listens to it yet).

``view`` (the saved camera, the time the file was saved at) is view state, not the model: a plain
dict, written with the project, never an undo step and not part of the revision.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any, Iterable, Mapping

from animeditor.core.curves.curve import Curve
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.core.signals import Signal
from animeditor.core.skeleton.armature import armature_of
from animeditor.core.target import parse_target, target_object_id

COLLECTIONS: tuple[str, ...] = ("objects", "curves", "rotation_tracks", "assets", "actions")
SETTINGS: tuple[str, ...] = ("fps", "frame_start", "frame_end", "preview_range")


@dataclass(frozen=True, slots=True)
class Asset:
    """An external file the project uses, by path relative to the project file (``kind``: mesh | image)."""

    kind: str
    path: str
    settings: Mapping[str, Any] | None = None


PatchKey = tuple[str, str]
Patch = dict[PatchKey, Any]


class Document:
    """Scene objects, curves, rotation tracks, assets, fps, frame range and current time."""

    objects_changed = Signal()             # any object added, removed or changed
    object_changed = Signal(str)           # object id
    curves_changed = Signal()              # a curve added or removed (the set of curves changed)
    curve_changed = Signal(str)            # curve id: its keys or settings changed
    rotation_track_changed = Signal(str)   # rotation track id
    assets_changed = Signal()
    actions_changed = Signal()             # an action added, removed, renamed or its stored channels changed
    settings_changed = Signal()            # fps / frame range / preview range
    time_changed = Signal(float)           # seconds
    changed = Signal()                     # after any patch (edits, and the asset rebase on save)

    def __init__(self, *, fps: float = 24.0, frame_start: int = 0, frame_end: int = 96) -> None:
        self.fps = float(fps)
        self.frame_start = int(frame_start)
        self.frame_end = int(frame_end)
        self.preview_range: tuple[int, int] | None = None
        self.time_s = frame_start / self.fps
        # The collections: only apply_patch (and from_parts) write the dicts; the rest of the
        # program sees them through the read-only views the properties below return.
        self._objects: dict[str, SceneObject] = {}
        self._curves: dict[str, Curve] = {}
        self._rotation_tracks: dict[str, RotationTrack] = {}
        self._assets: dict[str, Asset] = {}
        self._actions: dict[str, Any] = {}   # core.actions.action.Action values by id
        self._views = {name: MappingProxyType(getattr(self, "_" + name)) for name in COLLECTIONS}
        self.view: dict[str, Any] = {}  # view state (see the module docstring)
        self.path: Path | None = None   # where the project was loaded from / saved to
        self._revision = 0              # bumped by every undoable change; caches key on it

    @classmethod
    def from_parts(cls, *, fps: float = 24.0, frame_range: tuple[int, int] = (0, 96),
                   objects: Mapping[str, SceneObject] | None = None,
                   curves: Mapping[str, Curve] | None = None,
                   rotation_tracks: Mapping[str, RotationTrack] | None = None,
                   assets: Mapping[str, Asset] | None = None,
                   actions: Mapping[str, Any] | None = None,
                   preview_range: tuple[int, int] | None = None,
                   view: Mapping[str, Any] | None = None,
                   time_s: float | None = None,
                   path: str | os.PathLike | None = None) -> "Document":
        """A document holding these items (in these orders), for loaders and importers.

        Built in one go: revision 0 and no signals (a new document has no listeners). Nothing is
        validated here beyond what ``Document()`` checks; a loader reports referential problems
        with :meth:`problems`. ``time_s`` defaults to the first frame.
        """
        start, end = frame_range
        doc = cls(fps=fps, frame_start=start, frame_end=end)
        for name, items in (("objects", objects), ("curves", curves),
                            ("rotation_tracks", rotation_tracks), ("assets", assets), ("actions", actions)):
            doc._store(name).update(items or {})
        doc.preview_range = None if preview_range is None else tuple(int(x) for x in preview_range)
        doc.view = dict(view or {})
        if time_s is not None:
            doc.time_s = float(time_s)
        doc.path = None if path is None else Path(path)
        return doc

    # ------------------------------------------------------------------ reading
    @property
    def objects(self) -> Mapping[str, SceneObject]:
        """Scene objects by id, in document order (read-only: change them with a patch)."""
        return self._views["objects"]

    @property
    def curves(self) -> Mapping[str, Curve]:
        """Curves by id, in document order (read-only: change them with a patch)."""
        return self._views["curves"]

    @property
    def rotation_tracks(self) -> Mapping[str, RotationTrack]:
        """Rotation tracks by id, in document order (read-only: change them with a patch)."""
        return self._views["rotation_tracks"]

    @property
    def assets(self) -> Mapping[str, Asset]:
        """Assets by id, in document order (read-only: change them with a patch)."""
        return self._views["assets"]

    @property
    def actions(self) -> Mapping[str, Any]:
        """Actions (named clips, ``core.actions.action.Action``) by id, in document order. An action's
        channels for an object on which it is the active action are the document's own curves and
        tracks (what the editors edit); the action holds the rest (``core.actions``)."""
        return self._views["actions"]

    def _store(self, collection: str) -> dict:
        return getattr(self, "_" + collection)

    @property
    def revision(self) -> int:
        """A number that changes whenever objects, curves, tracks, assets or settings change."""
        return self._revision

    @property
    def frame(self) -> float:
        """The current time in frames (``time_s * fps``)."""
        return self.time_s * self.fps

    def time_range_s(self) -> tuple[float, float]:
        """The frame range in seconds."""
        return (self.frame_start / self.fps, self.frame_end / self.fps)

    def curves_of(self, object_id: str) -> dict[str, Curve]:
        """The curves whose target is a property of ``object_id``, by curve id."""
        return {cid: c for cid, c in self.curves.items() if target_object_id(c.target) == object_id}

    def curve_for(self, target: str) -> tuple[str, Curve] | None:
        """(id, curve) of the curve driving ``target``, or None."""
        for cid, c in self.curves.items():
            if c.target == target:
                return cid, c
        return None

    def tracks_of(self, object_id: str) -> dict[str, RotationTrack]:
        """The rotation tracks of ``object_id``, by track id."""
        return {tid: t for tid, t in self.rotation_tracks.items() if target_object_id(t.target) == object_id}

    def new_id(self, collection: str, stem: str, also_taken=()) -> str:
        """An id not used in ``collection`` (nor in ``also_taken``): ``stem``, else ``stem.001``, ..."""
        taken = getattr(self, collection)
        return unique_name(stem, lambda name: name in taken or name in also_taken)

    def asset_path_for(self, path) -> str:
        """How an asset file is named in this project: relative to the project's folder when the
        project has one (portable), else absolute; POSIX separators."""
        path = Path(path).resolve()
        if self.path is not None:
            try:
                return Path(os.path.relpath(path, self.path.parent)).as_posix()
            except ValueError:  # another drive on Windows
                pass
        return path.as_posix()

    def resolve_asset(self, asset_id: str) -> Path:
        """Absolute path of an asset (relative paths are relative to the project file's folder)."""
        asset = self.assets[asset_id]
        p = Path(asset.path)
        if not p.is_absolute() and self.path is not None:
            p = self.path.parent / p
        return p

    # ------------------------------------------------------------------ changing
    def set_time(self, time_s: float) -> None:
        """Move the playhead (not an undoable change)."""
        time_s = float(time_s)
        if time_s != self.time_s:
            self.time_s = time_s
            self.time_changed.emit(time_s)

    def set_frame(self, frame: float) -> None:
        """Move the playhead to a frame."""
        self.set_time(frame / self.fps)

    def apply_patch(self, patch: Mapping[PatchKey, Any]) -> Patch:
        """Install new values: ``{("curves", id): Curve | None, ("settings", "fps"): 30.0, ...}``.

        Validates the whole patch before changing anything, then applies it, emits the signals
        once per changed item, and returns the inverse patch (applying it restores the document,
        the order of its items included: new items go last, and when items are added or removed the
        inverse carries ``("order", collection): (ids...)`` so undoing a deletion puts the item back
        where it was; such an entry reorders the collection after the other changes).
        """
        inverse: Patch = {}
        orders: dict[str, tuple] = {}
        for (collection, key), value in patch.items():
            if collection == "order":
                if key not in COLLECTIONS:
                    raise KeyError(f"unknown document collection {key!r} to order")
                continue
            if collection in COLLECTIONS and (value is None) != (key not in getattr(self, collection)):
                orders.setdefault(collection, tuple(getattr(self, collection)))
            if collection == "settings":
                if key not in SETTINGS:
                    raise KeyError(f"unknown document setting {key!r}; expected one of {', '.join(SETTINGS)}")
                _check_setting(key, value)
                inverse[(collection, key)] = getattr(self, key)
            elif collection in COLLECTIONS:
                inverse[(collection, key)] = getattr(self, collection).get(key)
            else:
                raise KeyError(f"unknown document collection {collection!r}; expected settings or "
                               f"one of {', '.join(COLLECTIONS)}")
        if not patch:
            return inverse
        for collection, ids in orders.items():
            inverse[("order", collection)] = ids
        emit: list[tuple[Signal, tuple]] = []
        for (collection, key), value in patch.items():
            if collection == "order":
                continue
            if collection == "settings":
                setattr(self, key, float(value) if key == "fps" else
                        (None if value is None else tuple(value)) if key == "preview_range" else int(value))
                emit.append((self.settings_changed, ()))
                continue
            store = self._store(collection)
            existed = key in store
            if value is None:
                store.pop(key, None)
            else:
                store[key] = value
            if collection == "objects":
                emit += [(self.object_changed, (key,)), (self.objects_changed, ())]
            elif collection == "curves":
                emit.append((self.curve_changed, (key,)))
                if existed != (value is not None):
                    emit.append((self.curves_changed, ()))
            elif collection == "rotation_tracks":
                emit.append((self.rotation_track_changed, (key,)))
            elif collection == "actions":
                emit.append((self.actions_changed, ()))
            else:
                emit.append((self.assets_changed, ()))
        for (collection, key), value in patch.items():
            if collection == "order":
                store = self._store(key)
                ranked = {oid: i for i, oid in enumerate(value)}
                items = sorted(store.items(), key=lambda kv: ranked.get(kv[0], len(ranked)))
                store.clear()
                store.update(items)
        self._revision += 1
        seen = set()
        for signal, args in emit:
            token = (id(signal), args)
            if token not in seen:
                seen.add(token)
                signal.emit(*args)
        self.changed.emit()
        return inverse

    # convenience single-item edits (each one patch)
    def set_object(self, object_id: str, obj: SceneObject | None) -> Patch:
        return self.apply_patch({("objects", object_id): obj})

    def set_curve(self, curve_id: str, curve: Curve | None) -> Patch:
        return self.apply_patch({("curves", curve_id): curve})

    def set_rotation_track(self, track_id: str, track: RotationTrack | None) -> Patch:
        return self.apply_patch({("rotation_tracks", track_id): track})

    def set_asset(self, asset_id: str, asset: Asset | None) -> Patch:
        return self.apply_patch({("assets", asset_id): asset})

    def clear(self) -> None:
        """Empty the document (used when loading into an existing one)."""
        patch: Patch = {}
        for collection in COLLECTIONS:
            for key in getattr(self, collection):
                patch[(collection, key)] = None
        if patch:
            self.apply_patch(patch)

    # ------------------------------------------------------------------ checks
    def problems(self) -> list[tuple[str, str, str]]:
        """Referential problems as ``(json_path, expected, found)``: targets naming missing objects,
        properties or components; missing parents; parent cycles; two curves on one target."""
        out = []
        seen_targets: dict[str, str] = {}
        for cid, curve in self.curves.items():
            out.extend((f"curves.{cid}.target",) + p for p in _target_problems(self, curve.target))
            if curve.target in seen_targets:
                out.append((f"curves.{cid}.target", "one curve per target",
                            f"{curve.target!r}, also driven by curve {seen_targets[curve.target]!r}"))
            seen_targets[curve.target] = cid
        seen_tracks: dict[str, str] = {}
        for tid, track in self.rotation_tracks.items():
            t = parse_target(track.target)
            where = f"rotation_tracks.{tid}.target"
            if t.object_id not in self.objects:
                out.append((where, "the id of an object", f"{t.object_id!r} (no such object)"))
            elif t.bone is not None:
                out.extend((where,) + p for p in _bone_problems(self.objects[t.object_id], t.bone))
            if t.property != "rotation_quaternion" or t.component is not None:
                out.append((where, "'<object>/rotation_quaternion' or '<armature>/bones[<bone>]/rotation_quaternion'",
                            repr(track.target)))
            if track.target in seen_tracks:
                out.append((where, "one rotation track per object",
                            f"{track.target!r}, also driven by track {seen_tracks[track.target]!r}"))
            seen_tracks[track.target] = tid
        for oid, obj in self.objects.items():
            if obj.parent is not None and obj.parent not in self.objects:
                out.append((f"objects.{oid}.parent", "the id of an object", f"{obj.parent!r} (no such object)"))
        out.extend(_parent_cycles(self.objects))
        return out


def unique_name(stem: str, is_taken) -> str:
    """``stem`` if ``is_taken(stem)`` is false, else the first free ``stem.001``, ``stem.002``, ...
    (Blender's naming). ``is_taken`` is a predicate or a container."""
    if not callable(is_taken):
        container = is_taken
        is_taken = container.__contains__
    if not is_taken(stem):
        return stem
    i = 1
    while is_taken(f"{stem}.{i:03d}"):
        i += 1
    return f"{stem}.{i:03d}"


def _bone_problems(obj, bone: str) -> list[tuple[str, str]]:
    if obj.kind != "armature":
        article = "an" if obj.kind[:1] in "aeiou" else "a"
        return [("an armature (only armatures have bones)", f"{obj.name!r}, {article} {obj.kind}")]
    try:
        names = armature_of(obj).names
    except (ValueError, KeyError, TypeError):
        return []  # bones that do not parse are reported by core.skeleton.skin.skeleton_problems
    if bone not in names:
        return [(f"one of the bones {', '.join(names) or '(none)'}", f"{bone!r} (no such bone)")]
    return []


def target_problems(doc: Document, path: str) -> list[tuple[str, str]]:
    """What is wrong with a target path in ``doc`` as ``(expected, found)`` pairs (none: it is fine)."""
    return _target_problems(doc, path)


def _target_problems(doc: Document, path: str) -> list[tuple[str, str]]:
    try:
        t = parse_target(path)
    except ValueError as exc:
        return [("a target path 'object/property[component]'", f"{path!r} ({exc})")]
    obj = doc.objects.get(t.object_id)
    if obj is None:
        return [("the id of an object", f"{t.object_id!r} (no such object)")]
    if t.bone is not None:
        problems = _bone_problems(obj, t.bone)
        if problems:
            return problems
        try:
            obj = armature_of(obj).bone(t.bone)
        except (ValueError, KeyError, TypeError):
            return []   # bones that do not parse: core.skeleton.skin.skeleton_problems reports them
    if t.property not in obj.animatable():
        return [(f"one of the properties {', '.join(obj.animatable())}", f"{t.property!r}")]
    try:
        obj.component_index(t.property, t.component)
    except ValueError as exc:
        return [("an existing component", str(exc))]
    return []


def _parent_cycles(objects: Mapping[str, SceneObject]) -> list[tuple[str, str, str]]:
    out = []
    for oid in objects:
        seen = {oid}
        p = objects[oid].parent
        while p is not None and p in objects:
            if p in seen:
                out.append((f"objects.{oid}.parent", "a parent chain without cycles", f"a cycle through {p!r}"))
                break
            seen.add(p)
            p = objects[p].parent
    return out


def _check_setting(key: str, value: Any) -> None:
    if key == "fps" and not (isinstance(value, (int, float)) and 0 < float(value) <= 1000):
        raise ValueError(f"fps must be a number in (0, 1000]; got {value!r}")
    if key in ("frame_start", "frame_end") and not isinstance(value, int):
        raise ValueError(f"{key} must be an integer frame; got {value!r}")
    if key == "preview_range" and value is not None and len(tuple(value)) != 2:
        raise ValueError(f"preview_range must be None or (start, end) frames; got {value!r}")


def objects_in_parent_order(objects: Mapping[str, SceneObject]) -> list[str]:
    """Object ids ordered so that every parent comes before its children (cycles broken arbitrarily)."""
    order: list[str] = []
    state: dict[str, int] = {}

    def visit(oid: str) -> None:
        if state.get(oid) is not None:
            return
        state[oid] = 1
        parent = objects[oid].parent
        if parent is not None and parent in objects and state.get(parent) is None:
            visit(parent)
        state[oid] = 2
        order.append(oid)

    for oid in objects:
        visit(oid)
    return order


__all__ = ["Asset", "Document", "Patch", "objects_in_parent_order", "replace"]
