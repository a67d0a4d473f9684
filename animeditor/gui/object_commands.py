"""Undoable object edits: add, delete, rename, duplicate, import, and property changes.

Each function takes the :class:`gui.context.EditorContext` it edits, builds one patch (the after
values, from the pure model) and pushes it as one undo step with
:func:`animeditor.gui.commands.push_patch`. Object ids are stable keys chosen once
(``cube``, ``cube.001``...); renaming changes only the display name, so curves, rotation tracks and
selections keep pointing at the same object.
"""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path
from typing import Iterable, Mapping, Sequence


from animeditor.core.document import Asset, Document, Patch, unique_name
import numpy as np

from animeditor.core.curves.edits import TIME_EPSILON_S, delete_keys, empty_curve, insert_value, set_values
from animeditor.core.scene_object import SceneObject, with_property
from animeditor.core.skeleton.edits import owner_value, split_owner
from animeditor.core.target import format_target, parse_target
from animeditor.gui.commands import push_patch
from animeditor.gui.context import EditorContext

# (menu label, primitive name in the project file); "empty" has no mesh.
ADDABLE: tuple[tuple[str, str], ...] = (
    ("Cube", "cube"), ("UV Sphere", "uv_sphere"), ("Icosphere", "icosphere"), ("Plane", "plane"),
    ("Arrow", "arrow"), ("Airplane", "airplane"), ("Empty", "empty"),
)


def _id_stem(name: str) -> str:
    stem = "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in name.strip().lower())
    return stem.strip("_") or "object"


def _unique_name(document: Document, name: str) -> str:
    return unique_name(name, {o.name for o in document.objects.values()})


def add_object(ctx: EditorContext, kind: str, *, name: str | None = None,
               location: Sequence[float] = (0.0, 0.0, 0.0)) -> str:
    """Add a primitive (``cube``, ``uv_sphere``... of ADDABLE) or an ``empty``; returns its id."""
    document, stack = ctx.document, ctx.undo_stack
    labels = dict((p, label) for label, p in ADDABLE)
    if kind not in labels:
        raise ValueError(f"cannot add {kind!r}; expected one of {', '.join(labels)}")
    display = _unique_name(document, name or labels[kind])
    object_id = document.new_id("objects", _id_stem(display))
    props = {"location": tuple(location)}
    if kind == "empty":
        obj = SceneObject(name=display, kind="empty", properties=props)
    else:
        obj = SceneObject(name=display, kind="mesh", properties=props, data={"mesh": {"primitive": kind}})
    push_patch(stack, document, {("objects", object_id): obj}, f"Add {display}")
    return object_id


def _asset_path_for(document: Document, path: Path) -> str:
    return document.asset_path_for(path)


def add_mesh_object(ctx: EditorContext, path: str | os.PathLike) -> str:
    """Register a mesh file as an asset and add an object showing it (one undo step); returns the id.

    The caller has checked that the file loads (``io.media.meshes.load_mesh``).
    """
    document, stack = ctx.document, ctx.undo_stack
    path = Path(path)
    asset_id = document.new_id("assets", _id_stem(path.stem))
    display = _unique_name(document, path.stem)
    object_id = document.new_id("objects", _id_stem(display))
    obj = SceneObject(name=display, kind="mesh", data={"mesh": {"asset": asset_id}})
    push_patch(stack, document, {("assets", asset_id): Asset("mesh", _asset_path_for(document, path)),
                                 ("objects", object_id): obj}, f"Import {path.name}")
    return object_id


def add_image_asset(ctx: EditorContext, path: str | os.PathLike) -> str:
    """Register an image file as an asset (for textures and flipbooks); returns the asset id."""
    document, stack = ctx.document, ctx.undo_stack
    path = Path(path)
    asset_id = document.new_id("assets", _id_stem(path.stem))
    push_patch(stack, document, {("assets", asset_id): Asset("image", _asset_path_for(document, path))},
               f"Import {path.name}")
    return asset_id


def _owned(document: Document, object_ids: set[str]) -> Patch:
    """Removal of the curves and rotation tracks that animate these objects."""
    patch: Patch = {}
    for cid, curve in document.curves.items():
        if parse_target(curve.target).object_id in object_ids:
            patch[("curves", cid)] = None
    for tid, track in document.rotation_tracks.items():
        if parse_target(track.target).object_id in object_ids:
            patch[("rotation_tracks", tid)] = None
    # what names the objects elsewhere: stored action channels, IK targets, skins' armatures
    from animeditor.core.actions.edits import forget_objects as forget_in_actions
    from animeditor.core.skeleton.edits import forget_objects as forget_in_skeletons

    patch.update(forget_in_actions(document, object_ids))
    patch.update(forget_in_skeletons(document, object_ids))
    return patch


def delete_objects(ctx: EditorContext, object_ids: Iterable[str]) -> int:
    """Delete objects with their curves and rotation tracks; children move up to the deleted
    object's parent. Returns how many objects were deleted."""
    document, stack = ctx.document, ctx.undo_stack
    doomed = {oid for oid in object_ids if oid in document.objects}
    if not doomed:
        return 0
    patch: Patch = {("objects", oid): None for oid in doomed}
    patch.update(_owned(document, doomed))
    for oid, obj in document.objects.items():
        if oid in doomed or obj.parent not in doomed:
            continue
        parent = obj.parent
        while parent in doomed:
            parent = document.objects[parent].parent
        patch[("objects", oid)] = replace(patch.get(("objects", oid), obj), parent=parent)
    names = ", ".join(sorted(document.objects[o].name for o in doomed))
    push_patch(stack, document, patch, f"Delete {names}")
    return len(doomed)


def rename_object(ctx: EditorContext, object_id: str, name: str) -> bool:
    """Change an object's display name (its id stays); False for an empty or unchanged name."""
    document, stack = ctx.document, ctx.undo_stack
    name = name.strip()
    obj = document.objects[object_id]
    if not name or name == obj.name:
        return False
    push_patch(stack, document, {("objects", object_id): replace(obj, name=name)}, f"Rename {obj.name} to {name}")
    return True


def duplicate_objects(ctx: EditorContext, object_ids: Iterable[str]) -> list[str]:
    """Copy objects with their animation (curves and rotation tracks retargeted); returns the new ids."""
    document, stack = ctx.document, ctx.undo_stack
    patch: Patch = {}
    new_ids: list[str] = []
    taken_names = {o.name for o in document.objects.values()}
    sources = [oid for oid in object_ids if oid in document.objects]
    mapping: dict[str, str] = {}
    for oid in sources:
        obj = document.objects[oid]
        name, i = obj.name, 1
        while name in taken_names:
            name, i = f"{obj.name}.{i:03d}", i + 1
        taken_names.add(name)
        new_id = _fresh_id(document, patch, "objects", _id_stem(name))
        mapping[oid] = new_id
        patch[("objects", new_id)] = replace(obj, name=name)
        new_ids.append(new_id)
    for oid, new_id in mapping.items():
        obj = patch[("objects", new_id)]
        if obj.parent in mapping:  # duplicated hierarchies stay hierarchies
            patch[("objects", new_id)] = replace(obj, parent=mapping[obj.parent])
        for cid, curve in document.curves_of(oid).items():
            t = parse_target(curve.target)
            target = format_target(new_id, t.property, t.component)
            patch[("curves", _fresh_id(document, patch, "curves", cid.replace(oid, new_id, 1)))] = \
                curve.replace(target=target)
        for tid, track in document.tracks_of(oid).items():
            t = parse_target(track.target)
            patch[("rotation_tracks", _fresh_id(document, patch, "rotation_tracks", tid.replace(oid, new_id, 1)))] = \
                replace(track, target=format_target(new_id, t.property, t.component))
    if new_ids:
        push_patch(stack, document, patch, "Duplicate " + ", ".join(document.objects[o].name for o in sources))
    return new_ids


def _fresh_id(document: Document, patch: Patch, collection: str, stem: str) -> str:
    return document.new_id(collection, stem, {k for c, k in patch if c == collection})


def set_rotation_mode(ctx: EditorContext, object_id: str, mode: str) -> None:
    """Change how an object's rotation is stored (Euler order or quaternion)."""
    document, stack = ctx.document, ctx.undo_stack
    obj = document.objects[object_id]
    if obj.rotation_mode != mode:
        push_patch(stack, document, {("objects", object_id): replace(obj, rotation_mode=mode)},
                   f"Rotation mode of {obj.name}: {mode}")


def property_title(document: Document, target: str) -> str:
    """What a person reads for a target: ``"Ball · Location Z"``, ``"Rig ▸ forearm · Rotation X"``."""
    from animeditor.gui.keys.channel_rows import channel_label

    try:
        t = parse_target(target)
        owner = owner_value(document, t.owner)
    except (KeyError, ValueError):
        return target
    name = owner.name if t.bone is None else f"{document.objects[t.object_id].name} ▸ {owner.name}"
    return f"{name} · {channel_label(document, target)}"


def _animated(document: Document, target: str):
    found = document.curve_for(target)
    return found if found is not None and len(found[1]) else None


def _keyed_curve(curve, t: float, value: float):
    """``curve`` with a key at ``t`` of ``value`` (the key there keeps its settings; the same curve
    when it already holds exactly that)."""
    near = np.flatnonzero(np.abs(curve.times - t) <= TIME_EPSILON_S)
    if near.size:
        if float(curve.values[int(near[0])]) == float(value):
            return curve
        return set_values(curve, [curve.key_ids[int(near[0])]], [float(value)])
    return insert_value(curve, t, float(value))


def _new_curve_id(document: Document, patch: Patch, target: str) -> str:
    return _fresh_id(document, patch, "curves", target)


def edit_property(ctx: EditorContext, owner: str, prop: str, components: Mapping[int | str, float], *,
                  merge_id: int = -1, text: str | None = None) -> str:
    """Set components of an object's or a bone's property (``{0: 1.5}``) as a field edit does,
    following auto-key (``ctx.auto_key``, ``ctx.auto_key_only_animated``), in one undo step:

    - an animated component (a curve with keys drives it): auto-key on keys it at the playhead (the
      key there takes the value, keeping its settings); off, the value is pending (shown until the
      frame or the document changes, ``gui.fields.pending``; ``I`` keys it): no key is made silently;
    - a component without keys: auto-key on (and not "only animated") gets a new curve with one key;
      otherwise its rest value changes.

    Returns ``"keyed"``, ``"pending"``, ``"set"`` (rest values) or ``""`` (nothing changed); when
    several components differ, the first of keyed/set/pending in that order.
    """
    from animeditor.gui.fields.pending import pending_of

    document = ctx.document
    t = document.time_s
    obj = owner_value(document, owner)
    object_id, bone = split_owner(owner)
    rest = list(obj.value(prop))
    patch: Patch = {}
    pending_now: dict[str, float] = {}
    written: set[str] = set()   # targets this edit writes into the document
    outcome: list[str] = []
    for component, value in components.items():
        index = obj.component_index(prop, component)
        target = format_target(object_id, prop, component, bone)
        found = _animated(document, target)
        if found is None or ctx.auto_key:
            written.add(target)
        if found is not None:
            if ctx.auto_key:
                patch[("curves", found[0])] = _keyed_curve(found[1], t, value)
                outcome.append("keyed")
            else:
                pending_now[target] = float(value)
                outcome.append("pending")
            continue
        if ctx.auto_key and not ctx.auto_key_only_animated:
            empty = document.curve_for(target)   # a curve without keys is reused
            cid = empty[0] if empty is not None else _new_curve_id(document, patch, target)
            patch[("curves", cid)] = insert_value(empty[1] if empty is not None else empty_curve(target), t, float(value))
            outcome.append("keyed")
        else:
            outcome.append("set")
        rest[index] = float(value)
    if tuple(rest) != tuple(obj.value(prop)):
        _with_rest(document, owner, prop, rest, patch)
    pending = pending_of(ctx)
    before = pending.values(document)
    if text is None:
        targets = [format_target(object_id, prop, c, bone) for c in components]
        text = f"Set {property_title(document, targets[0])}" if len(targets) == 1 else \
            f"Set {property_title(document, targets[0]).rsplit(' ', 1)[0]}"
    pushed_before = document.revision
    push_patch(ctx.undo_stack, document, patch, text, merge_id)
    if pending_now or (before and document.revision != pushed_before):
        kept = {k: v for k, v in before.items() if k not in written}
        kept.update(pending_now)
        pending.restamp(document, kept)
    for kind in ("keyed", "set", "pending"):
        if kind in outcome:
            return kind
    return ""


def _with_rest(document: Document, owner: str, prop: str, rest: list[float], patch: Patch) -> None:
    """Put the owner's new rest (un-animated) value of ``prop`` into ``patch``."""
    from animeditor.core.skeleton import edits as bone_edits

    object_id, bone = split_owner(owner)
    if bone is None:
        obj = patch.get(("objects", object_id)) or document.objects[object_id]
        patch[("objects", object_id)] = with_property(obj, prop, rest)
    else:
        patch.update(bone_edits.set_bone_property(document, object_id, bone, prop, rest))


def _owner_and_index(document: Document, target: str):
    t = parse_target(target)
    obj = owner_value(document, t.owner)
    return t, obj, obj.component_index(t.property, t.component)


def shown_value(ctx: EditorContext, target: str) -> float:
    """The value a field of ``target`` shows now: pending, else its curve's at the playhead, else rest."""
    from animeditor.gui.fields.pending import pending_of

    document = ctx.document
    pending = pending_of(ctx).get(document, target)
    if pending is not None:
        return pending
    found = _animated(document, target)
    if found is not None:
        return float(found[1].sample(np.array([document.time_s]), fps=document.fps)[0])
    t, obj, index = _owner_and_index(document, target)
    return float(obj.value(t.property)[index])


def key_property(ctx: EditorContext, target: str, value: float | None = None) -> bool:
    """Key one property component at the playhead (``I`` over its field) with ``value`` (default:
    what its field shows, a pending value included); one undo step. False if nothing was keyed
    (a locked channel: the window is told why)."""
    from animeditor.gui.fields.pending import pending_of

    document = ctx.document
    value = shown_value(ctx, target) if value is None else float(value)
    found = document.curve_for(target)
    patch: Patch = {}
    if found is None:
        patch[("curves", _new_curve_id(document, patch, target))] = insert_value(empty_curve(target), document.time_s,
                                                                                value)
    else:
        patch[("curves", found[0])] = _keyed_curve(found[1], document.time_s, value)
    pending = pending_of(ctx)
    before = pending.values(document)
    revision = document.revision
    push_patch(ctx.undo_stack, document, patch, f"Insert Keyframe · {property_title(document, target)}")
    if document.revision == revision:
        return False
    before.pop(target, None)
    if before:
        pending.restamp(document, before)
    return True


def delete_property_key(ctx: EditorContext, target: str) -> bool:
    """Delete the key of ``target`` at the playhead (one undo step); False if it has none there. The
    last key's value becomes the rest value, so the property stays where it was."""
    document = ctx.document
    found = _animated(document, target)
    if found is None:
        return False
    cid, curve = found
    near = np.flatnonzero(np.abs(curve.times - document.time_s) <= TIME_EPSILON_S)
    if not near.size:
        return False
    patch: Patch = {}
    if len(curve) == 1:
        t, obj, index = _owner_and_index(document, target)
        rest = list(obj.value(t.property))
        rest[index] = float(curve.values[int(near[0])])
        patch[("curves", cid)] = None
        _with_rest(document, t.owner, t.property, rest, patch)
    else:
        patch[("curves", cid)] = delete_keys(curve, [curve.key_ids[int(near[0])]])
    revision = document.revision
    push_patch(ctx.undo_stack, document, patch, f"Delete Keyframe · {property_title(document, target)}")
    return document.revision != revision


def clear_property_keys(ctx: EditorContext, target: str) -> bool:
    """Remove every key of ``target`` (its curve); the value it has now becomes its rest value."""
    document = ctx.document
    found = document.curve_for(target)
    if found is None:
        return False
    t, obj, index = _owner_and_index(document, target)
    rest = list(obj.value(t.property))
    rest[index] = shown_value(ctx, target)
    patch: Patch = {("curves", found[0]): None}
    _with_rest(document, t.owner, t.property, rest, patch)
    revision = document.revision
    push_patch(ctx.undo_stack, document, patch, f"Clear Keyframes · {property_title(document, target)}")
    return document.revision != revision


def set_property(ctx: EditorContext, object_id: str, prop: str,
                 components: Mapping[int, float], *, time_s: float | None = None, merge_id: int = -1) -> None:
    """Set components of a property (``{0: 1.5}``) in one undo step and key them at ``time_s``
    (default: the current time) where a curve drives them — the key there takes the value, keeping
    its settings — otherwise the object's rest value changes. What a script or an importer means;
    the editor's fields use :func:`edit_property`, which follows auto-key."""
    document, stack = ctx.document, ctx.undo_stack
    obj = document.objects[object_id]
    t = document.time_s if time_s is None else float(time_s)
    rest = list(obj.value(prop))
    patch: Patch = {}
    for component, value in components.items():
        found = document.curve_for(format_target(object_id, prop, component))
        if found is None:
            rest[component] = float(value)
            continue
        curve_id, curve = found
        patch[("curves", curve_id)] = _keyed_curve(curve, t, value)
    if tuple(rest) != obj.value(prop):
        patch[("objects", object_id)] = with_property(obj, prop, rest)
    which = [format_target(object_id, prop, c) for c in components]
    text = f"Set {property_title(document, which[0])}" if len(which) == 1 else f"Set {obj.name} · {prop}"
    push_patch(stack, document, patch, text, merge_id)
