"""Channel rows shared by the dope sheet and the curve editor: one group row per object (and one per
animated bone of an armature, "Rig ▸ forearm", after the armature's own), then one row per curve, in
display order, with readable channel names.

:func:`build_rows` lays them out (the dope sheet draws them at ``top_px``; the curve editor's
channel list lists them); :func:`channel_label` names a channel ("Location X", "Rotation Z").
"""

from __future__ import annotations

from dataclasses import dataclass

from animeditor.core.document import Document
from animeditor.core.properties import all_properties, property_spec
from animeditor.core.skeleton.armature import armature_of
from animeditor.core.target import bone_owner, parse_target, target_object_id

CHANNEL_ROW_PX = 20
GROUP_ROW_PX = 24

_PROPERTY_TITLES = {"rotation_euler": "Rotation", "rotation_quaternion": "Quaternion"}


@dataclass(frozen=True, slots=True)
class ChannelRow:
    """A row: ``kind`` is ``"object"`` (group + summary of ``curve_ids``) or ``"channel"`` (one curve).

    ``object_id`` is the object (the armature for a bone's rows); ``owner`` what the channels belong
    to: the object id, or ``"<armature>/bones[<bone>]"`` for a bone's group and channels; ``bone`` the
    bone's name (None for an object's rows). Groups are collapsed by owner."""

    kind: str
    object_id: str
    curve_ids: tuple[str, ...]
    label: str
    top_px: int
    height_px: int
    owner: str = ""
    bone: str | None = None

    @property
    def group(self) -> str:
        """The owner this row's group is (what collapsing and summaries key on)."""
        return self.owner or self.object_id

    @property
    def curve_id(self) -> str:
        return self.curve_ids[0]

    @property
    def center_px(self) -> float:
        return self.top_px + self.height_px / 2.0


def channel_label(document: Document, target: str) -> str:
    """A readable channel name: ``"Location X"``, ``"Rotation Z"``, ``"Morph Weight smile"``."""
    try:
        t = parse_target(target)
    except ValueError:
        return target
    title = _PROPERTY_TITLES.get(t.property, t.property.replace("_", " ").title())
    if t.component is None:
        return title
    if isinstance(t.component, str):
        return f"{title} {t.component}"
    labels: tuple[str, ...] = ()
    try:
        labels = property_spec(t.property).component_labels
    except KeyError:
        pass
    obj = document.objects.get(t.object_id)
    names = obj.component_names.get(t.property, ()) if obj is not None else ()
    if t.component < len(names):
        return f"{title} {names[t.component]}"
    if t.component < len(labels):
        return f"{title} {labels[t.component]}"
    return f"{title} [{t.component}]"


def _channel_sort_key(target: str, order: dict[str, int]) -> tuple:
    try:
        t = parse_target(target)
    except ValueError:
        return (len(order) + 1, target, 0)
    comp = t.component if isinstance(t.component, int) else 0
    return (order.get(t.property, len(order)), t.property, comp, str(t.component))


def _bone_of(target: str) -> str | None:
    try:
        return parse_target(target).bone
    except ValueError:
        return None


def _bone_order(document: Document, object_id: str) -> dict[str, int]:
    obj = document.objects.get(object_id)
    if obj is None or obj.kind != "armature":
        return {}
    try:
        return dict(armature_of(obj).index)
    except (ValueError, KeyError, TypeError):
        return {}


def build_rows(document: Document, collapsed: set[str], only_objects: set[str] | None = None) -> list[ChannelRow]:
    """Rows in display order: objects in document order (then curves of missing objects), each
    followed by its channels in property order (location, rotation, scale, ...) unless collapsed;
    an armature's bones follow it, one group per animated bone in bone order ("Rig ▸ forearm")."""
    order = {spec.name: i for i, spec in enumerate(all_properties())}
    by_object: dict[str, dict[str | None, list[str]]] = {}
    for cid, curve in document.curves.items():
        by_object.setdefault(target_object_id(curve.target), {}).setdefault(_bone_of(curve.target), []).append(cid)
    object_ids = [o for o in document.objects if o in by_object] + [o for o in by_object if o not in document.objects]
    rows: list[ChannelRow] = []
    top = 0
    for oid in object_ids:
        if only_objects is not None and oid not in only_objects:
            continue
        obj = document.objects.get(oid)
        name = obj.name if obj is not None and obj.name else oid
        if obj is None:
            name += " (missing)"
        bone_rank = _bone_order(document, oid)
        groups = sorted(by_object[oid], key=lambda b: (-1, "") if b is None else (bone_rank.get(b, len(bone_rank)), b))
        for bone in groups:
            owner = oid if bone is None else bone_owner(oid, bone)
            cids = sorted(by_object[oid][bone], key=lambda c: _channel_sort_key(document.curves[c].target, order))
            label = name if bone is None else f"{name} ▸ {bone}"
            rows.append(ChannelRow("object", oid, tuple(cids), label, top, GROUP_ROW_PX, owner, bone))
            top += GROUP_ROW_PX
            if owner in collapsed:
                continue
            for cid in cids:
                rows.append(ChannelRow("channel", oid, (cid,), channel_label(document, document.curves[cid].target),
                                       top, CHANNEL_ROW_PX, owner, bone))
                top += CHANNEL_ROW_PX
    return rows
