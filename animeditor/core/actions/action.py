"""Actions: named clips of curves and rotation tracks.

An action is a set of channels (curves and rotation tracks, for objects and bones) with a name and
its own frame range, like a Blender action or a glTF animation. The document keeps them in
``document.actions``. Each object may have an **active action** (``data["animation"]["action"]``):
the action's channels for that object are then the document's own ``curves`` and
``rotation_tracks``, which every editor edits and evaluation plays, and the action value itself
holds only its channels for the objects on which it is *not* active (``stored_curves``,
``stored_tracks``, by channel id). So a channel lives in exactly one place; switching an object's
active action moves the object's channels between the document and the actions in one patch
(``core.actions.edits``). Channels of the document's own that belong to no object's active action
are the scene's own animation (files without actions have only those).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any, Mapping

from animeditor.core.curves.curve import Curve
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.target import parse_target, target_object_id


@dataclass(frozen=True, slots=True, eq=False)
class Action:
    """A named clip: ``frame_range`` (start, end) in whole frames; its stored channels by id."""

    name: str
    frame_range: tuple[int, int]
    stored_curves: Mapping[str, Curve] = field(default_factory=dict)
    stored_tracks: Mapping[str, RotationTrack] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ValueError("an action needs a name")
        start, end = (int(v) for v in self.frame_range)
        if end < start:
            raise ValueError(f"action {self.name!r}: frame range [{start}, {end}] ends before it starts")
        object.__setattr__(self, "frame_range", (start, end))
        object.__setattr__(self, "stored_curves", MappingProxyType(dict(self.stored_curves)))
        object.__setattr__(self, "stored_tracks", MappingProxyType(dict(self.stored_tracks)))

    def stored_objects(self) -> set[str]:
        """The objects the stored channels animate."""
        out = {target_object_id(c.target) for c in self.stored_curves.values()}
        out |= {target_object_id(t.target) for t in self.stored_tracks.values()}
        out.discard(None)
        return out  # type: ignore[return-value]

    def with_stored(self, curves: Mapping[str, Curve] | None = None,
                    tracks: Mapping[str, RotationTrack] | None = None) -> "Action":
        return replace(self, stored_curves=self.stored_curves if curves is None else curves,
                       stored_tracks=self.stored_tracks if tracks is None else tracks)


def active_action_of(obj: Any) -> str | None:
    """The id of an object's active action, or None."""
    anim = obj.data.get("animation")
    return anim.get("action") if anim else None


def action_channels(document, action_id: str) -> tuple[dict[str, Curve], dict[str, RotationTrack]]:
    """All the channels of an action: its stored ones, and the document's own channels of the
    objects on which it is active. Ids are unique across both (edits keep them so)."""
    action = document.actions[action_id]
    curves = dict(action.stored_curves)
    tracks = dict(action.stored_tracks)
    live = {oid for oid, obj in document.objects.items() if active_action_of(obj) == action_id}
    if live:
        curves.update({cid: c for cid, c in document.curves.items() if target_object_id(c.target) in live
                       and parse_target(c.target).property != "strip_influence"})
        tracks.update({tid: t for tid, t in document.rotation_tracks.items() if target_object_id(t.target) in live})
    return curves, tracks


def action_objects(document, action_id: str) -> set[str]:
    """The objects an action animates (stored or live)."""
    curves, tracks = action_channels(document, action_id)
    out = {target_object_id(c.target) for c in curves.values()} | {target_object_id(t.target) for t in tracks.values()}
    out.discard(None)
    return out  # type: ignore[return-value]


def action_by_name(document, name: str) -> str | None:
    """The id of the action called ``name`` (or with that id), or None."""
    if name in document.actions:
        return name
    for aid, action in document.actions.items():
        if action.name == name:
            return aid
    return None


def action_problems(document) -> list[tuple[str, str, str]]:
    """Problems of actions and clip layers as ``(json_path, expected, found)``: stored channels
    whose targets do not exist or are driven twice in one action, channel ids used twice, active
    actions and strips naming missing actions, strips that do not parse or whose influences do
    not match them."""
    from animeditor.core.actions.strips import strips_of
    from animeditor.core.document import target_problems

    out: list[tuple[str, str, str]] = []
    owners: dict[str, str] = {cid: "curves" for cid in document.curves}
    owners.update({tid: "rotation_tracks" for tid in document.rotation_tracks})
    for aid, action in document.actions.items():
        for kind, channels in (("curves", action.stored_curves), ("rotation_tracks", action.stored_tracks)):
            seen: dict[str, str] = {}
            for cid, channel in channels.items():
                where = f"actions.{aid}.{kind}.{cid}"
                if cid in owners:
                    out.append((where, "a channel id used nowhere else", f"{cid!r}, also in {owners[cid]}"))
                owners[cid] = f"actions.{aid}"
                out.extend((f"{where}.target",) + p for p in target_problems(document, channel.target)
                           if kind == "curves")
                if channel.target in seen:
                    out.append((f"{where}.target", "one channel per target in an action",
                                f"{channel.target!r}, also driven by {seen[channel.target]!r}"))
                seen[channel.target] = cid
    for oid, obj in document.objects.items():
        anim = obj.data.get("animation")
        if not anim:
            continue
        where = f"objects.{oid}.data.animation"
        active = anim.get("action")
        if active is not None and active not in document.actions:
            out.append((f"{where}.action", "the id of an action", f"{active!r} (no such action)"))
        elif active is not None and oid in document.actions[active].stored_objects():
            out.append((f"{where}.action", f"an action whose channels for {oid!r} are the document's own "
                        "(an active action's channels live in curves/rotation_tracks)",
                        f"{active!r}, which also stores channels of {oid!r}"))
        try:
            strips = strips_of(obj)
        except (ValueError, KeyError, TypeError) as exc:
            out.append((f"{where}.strips", "valid strips", str(exc)))
            continue
        for i, strip in enumerate(strips):
            if strip.action not in document.actions:
                out.append((f"{where}.strips[{i}].action", "the id of an action", f"{strip.action!r} (no such action)"))
        names = tuple(s.name for s in strips)
        have = tuple(obj.component_names.get("strip_influence", ()))
        if have != names:
            out.append((f"objects.{oid}.component_names.strip_influence", f"the strip names {list(names)}",
                        str(list(have))))
    return out
