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
from animeditor.core.curves.edits import TIME_EPSILON_S, insert_value, set_values
from animeditor.core.scene_object import SceneObject, with_property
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


def set_property(ctx: EditorContext, object_id: str, prop: str,
                 components: Mapping[int, float], *, time_s: float | None = None, merge_id: int = -1) -> None:
    """Set components of a property (``{0: 1.5}``) in one undo step, as typing into its fields does.

    An animated component (a curve drives it) gets a key at ``time_s`` (default: the current
    time) — its value is changed if a key is already there, so the key keeps its settings —
    otherwise the object's rest value changes.
    """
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
        near = [i for i in range(len(curve)) if abs(float(curve.times[i]) - t) <= TIME_EPSILON_S]
        if near:
            patch[("curves", curve_id)] = set_values(curve, [curve.key_ids[near[0]]], [float(value)])
        else:
            patch[("curves", curve_id)] = insert_value(curve, t, float(value))
    if tuple(rest) != obj.value(prop):
        patch[("objects", object_id)] = with_property(obj, prop, rest)
    which = ", ".join(str(c) for c in components)
    push_patch(stack, document, patch, f"Set {obj.name} {prop}[{which}]", merge_id)
