"""Channel toggles: ``mute``, ``lock`` and ``hide`` of curves and rotation tracks.

Each curve and rotation track carries three flags (``Curve.mute``... and ``RotationTrack.mute``...,
saved as ``"mute": true`` on the channel's object in the project file, absent when off):

- **mute**: not evaluated; the property keeps its rest value (``core.evaluate`` skips the channel,
  ``sample`` prints the rest value, the glTF export leaves the channel out: :func:`without_muted`);
- **lock**: its keys are not editable; an edit that would change the keys of a locked channel
  leaves that channel alone (:func:`skip_locked` drops such entries from a patch and says which,
  :func:`locked_message` words it: "Ball · Location Z is locked");
- **hide**: not drawn in the curve editor (the GUI reads the flag; the channel is evaluated).

A channel is named by its key in the document, ``("curves", id)`` or ``("rotation_tracks", id)``;
:func:`resolve_channels` also takes a channel's target path (``"ball/location[2]"``) or an owner
(``"ball"``: the object's channels and its bones'; ``"rig/bones[arm]"``: that bone's; the group
rows of the channel lists).
:func:`set_channel_flags` is the one pure edit of the flags (one patch: one undo step).

May import: ``core.document``, ``core.target``, ``core.properties``, ``core.curves``, ``core.rotation``,
``core.actions``, ``core.skeleton``. Imported by ``core.rotation.edits``/``conversion``, ``io.gltf``,
``gui``.
"""

from __future__ import annotations

import dataclasses
from typing import Iterable

import numpy as np

from animeditor.core.curves.curve import KEY_COLUMNS, Curve
from animeditor.core.document import Document, Patch
from animeditor.core.properties import property_spec
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.target import parse_target

FLAGS: tuple[str, ...] = ("mute", "lock", "hide")
FLAG_LABELS = {"mute": "Mute", "lock": "Lock", "hide": "Hide"}
_COLLECTIONS = ("curves", "rotation_tracks")
_PROPERTY_TITLES = {"rotation_euler": "Rotation", "rotation_quaternion": "Quaternion Rotation"}

ChannelKey = tuple[str, str]


def channel_value(document: Document, key: ChannelKey) -> Curve | RotationTrack | None:
    """The curve or rotation track ``key`` names, or None."""
    collection, cid = key
    if collection not in _COLLECTIONS:
        raise ValueError(f"a channel is a curve or a rotation track; got collection {collection!r}")
    return getattr(document, collection).get(cid)


def _owner(target: str) -> str | None:
    try:
        return parse_target(target).owner
    except ValueError:
        return None


def _object(target: str) -> str | None:
    try:
        return parse_target(target).object_id
    except ValueError:
        return None


def resolve_channels(document: Document, targets: Iterable) -> list[ChannelKey]:
    """The channel keys ``targets`` name, each once, in the order given.

    An item is a channel key (``("curves", id)``), a channel's target path (``"ball/location[2]"``,
    ``"ball/rotation_quaternion"``) or an owner (``"ball"``: all its channels, its bones' too;
    ``"rig/bones[arm]"``: the bone's).
    ValueError names an item that names nothing.
    """
    out: dict[ChannelKey, None] = {}
    for item in targets:
        if isinstance(item, tuple):
            if len(item) != 2 or channel_value(document, item) is None:
                raise ValueError(f"no channel {item!r} in the document")
            out[(item[0], item[1])] = None
            continue
        if not isinstance(item, str):
            raise ValueError(f"a channel is a (collection, id) pair, a target path or an owner; got {item!r}")
        found = [(c, cid) for c in _COLLECTIONS for cid, v in getattr(document, c).items() if v.target == item]
        if not found:
            found = [(c, cid) for c in _COLLECTIONS for cid, v in getattr(document, c).items()
                     if _owner(v.target) == item or (item in document.objects and _object(v.target) == item)]
        if not found:
            raise ValueError(f"{item!r} names no curve, rotation track or animated object of the document")
        out.update(dict.fromkeys(found))
    return list(out)


def _with_flags(channel, flags: dict):
    """The channel with these flags: the same key arrays (nothing is recomputed, so the keys and
    handles stay bit for bit what they were)."""
    return dataclasses.replace(channel, **flags)


def set_channel_flags(document: Document, targets: Iterable, mute: bool | None = None, lock: bool | None = None,
                      hide: bool | None = None) -> Patch:
    """The patch setting the given flags (None: leave alone) of the channels ``targets`` name
    (see :func:`resolve_channels`); channels already so are left out (an empty patch changes nothing)."""
    wanted = {name: bool(v) for name, v in (("mute", mute), ("lock", lock), ("hide", hide)) if v is not None}
    patch: Patch = {}
    for key in resolve_channels(document, targets):
        channel = channel_value(document, key)
        if any(getattr(channel, name) != v for name, v in wanted.items()):
            patch[key] = _with_flags(channel, wanted)
    return patch


def same_keys(before, after) -> bool:
    """True when ``after`` is ``before`` with at most its flags changed (same keys, same settings)."""
    if type(before) is not type(after) or before.target != after.target or before.key_ids != after.key_ids:
        return False
    if isinstance(before, Curve):
        columns = KEY_COLUMNS
        settings = [s for s in before.settings() if s not in FLAGS]
    else:
        columns = ("times", "values", "interp")
        settings = ["shortest_arc"]
    return (all(getattr(before, s) == getattr(after, s) for s in settings)
            and all(np.array_equal(getattr(before, c), getattr(after, c)) for c in columns))


def skip_locked(document: Document, patch: Patch) -> tuple[Patch, list[ChannelKey]]:
    """``patch`` without the entries that would change the keys of a locked channel, and those keys.

    An entry of a locked channel that changes only its flags (unlocking it, muting it) is kept;
    one that removes it, replaces its keys or its settings is dropped. A new channel added where
    the owner already has a locked channel of the same target is dropped too.
    """
    kept: Patch = {}
    skipped: list[ChannelKey] = []
    locked_targets = None
    for key, after in patch.items():
        if key[0] in _COLLECTIONS:
            before = channel_value(document, key)
            if before is not None and before.lock and (after is None or not same_keys(before, after)):
                skipped.append(key)
                continue
            if before is None and after is not None:
                if locked_targets is None:
                    locked_targets = {v.target for c in _COLLECTIONS for v in getattr(document, c).values() if v.lock}
                if after.target in locked_targets:
                    skipped.append(key)
                    continue
        kept[key] = after
    return kept, skipped


def owner_name(document: Document, owner: str) -> str:
    """A readable name of an owner: the object's name, "Rig ▸ forearm" for a bone."""
    try:
        t = parse_target(owner + "/location")
    except ValueError:
        return owner
    obj = document.objects.get(t.object_id)
    name = obj.name if obj is not None else t.object_id
    return name if t.bone is None else f"{name} ▸ {t.bone}"


def channel_name(document: Document, key_or_target) -> str:
    """A readable channel name: "Ball · Location Z", "Rig ▸ forearm · Quaternion Rotation"."""
    target = key_or_target
    if isinstance(key_or_target, tuple):
        channel = channel_value(document, key_or_target)
        target = channel.target if channel is not None else key_or_target[1]
    try:
        t = parse_target(target)
    except ValueError:
        return str(target)
    title = _PROPERTY_TITLES.get(t.property, t.property.replace("_", " ").title())
    if t.component is not None:
        if isinstance(t.component, str):
            title = f"{title} {t.component}"
        else:
            labels: tuple = ()
            try:
                labels = property_spec(t.property).component_labels
            except KeyError:
                pass
            obj = document.objects.get(t.object_id)
            names = obj.component_names.get(t.property, ()) if obj is not None and t.bone is None else ()
            if t.component < len(names):
                title = f"{title} {names[t.component]}"
            elif t.component < len(labels):
                title = f"{title} {labels[t.component]}"
            else:
                title = f"{title} [{t.component}]"
    return f"{owner_name(document, t.owner)} · {title}"


def locked_message(document: Document, skipped: Iterable) -> str:
    """What to tell the user about skipped locked channels: "Ball · Location Z is locked",
    "Ball · Location X and Ball · Location Y are locked", "… and 3 other channels are locked"."""
    names = list(dict.fromkeys(channel_name(document, k) for k in skipped))
    if not names:
        return ""
    if len(names) == 1:
        return f"{names[0]} is locked"
    if len(names) == 2:
        return f"{names[0]} and {names[1]} are locked"
    return f"{names[0]} and {len(names) - 1} other channels are locked"


def has_muted(document: Document) -> bool:
    """Whether any channel of the document (or stored in one of its actions) is muted."""
    if any(c.mute for c in document.curves.values()) or any(t.mute for t in document.rotation_tracks.values()):
        return True
    return any(any(c.mute for c in a.stored_curves.values()) or any(t.mute for t in a.stored_tracks.values())
               for a in document.actions.values())


def without_muted(document: Document) -> Document:
    """The document without its muted channels (the document itself when none is muted): what an
    exporter writes, since a muted channel is one whose property keeps its rest value."""
    if not has_muted(document):
        return document
    actions = {aid: a.with_stored({cid: c for cid, c in a.stored_curves.items() if not c.mute},
                                  {tid: t for tid, t in a.stored_tracks.items() if not t.mute})
               for aid, a in document.actions.items()}
    return Document.from_parts(
        fps=document.fps, frame_range=(document.frame_start, document.frame_end), objects=document.objects,
        curves={cid: c for cid, c in document.curves.items() if not c.mute},
        rotation_tracks={tid: t for tid, t in document.rotation_tracks.items() if not t.mute},
        assets=document.assets, actions=actions, preview_range=document.preview_range, view=document.view,
        time_s=document.time_s, path=document.path)


__all__ = ["FLAGS", "FLAG_LABELS", "channel_name", "channel_value", "has_muted", "locked_message", "owner_name",
           "resolve_channels", "same_keys", "set_channel_flags", "skip_locked", "without_muted"]
