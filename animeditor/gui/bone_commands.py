"""Undoable armature edits: add an armature or a bone, rename, reparent, delete, pose, bind a mesh.

Each function takes the :class:`gui.context.EditorContext` it edits, builds one patch with the pure
functions of ``core.skeleton.edits`` and pushes it as one undo step (as ``gui.object_commands`` does
for objects). Bones are named, not numbered: a rename makes every curve, rotation track and skin
follow, and the selection follows the renamed bone.
"""

from __future__ import annotations

from typing import Iterable, Mapping

from animeditor.core.curves.edits import TIME_EPSILON_S, insert_value, set_values
from animeditor.core.document import Document, Patch
from animeditor.core.skeleton import edits
from animeditor.core.skeleton.armature import armature_of
from animeditor.core.target import format_target
from animeditor.gui.commands import push_patch
from animeditor.gui.context import EditorContext


def armature_of_selection(ctx: EditorContext) -> str | None:
    """The armature the user means: the active bone's, else the active object if it is an armature."""
    sel, doc = ctx.selection, ctx.document
    if sel.active_bone is not None and sel.active_bone[0] in doc.objects:
        return sel.active_bone[0]
    oid = sel.active_object
    if oid in doc.objects and doc.objects[oid].kind == "armature":
        return oid
    return None


def add_armature(ctx: EditorContext) -> str:
    """Add an armature object with one bone at the origin; selects the bone; returns the object id."""
    patch, object_id = edits.add_armature(ctx.document)
    push_patch(ctx.undo_stack, ctx.document, patch, f"Add {patch[('objects', object_id)].name}")
    ctx.selection.select_bones([(object_id, armature_of(ctx.document.objects[object_id]).names[0])])
    return object_id


def add_bone(ctx: EditorContext, armature_id: str | None = None, parent: str | None = None,
             name: str = "Bone") -> str | None:
    """Add a bone to ``armature_id`` (default: the selection's armature), parented to ``parent``
    (default: the active bone, starting at its tail); selects it and returns its name."""
    armature_id = armature_id or armature_of_selection(ctx)
    if armature_id is None:
        return None
    active = ctx.selection.active_bone
    if parent is None and active is not None and active[0] == armature_id:
        parent = active[1]
    patch, bone = edits.add_bone(ctx.document, armature_id, name, parent)
    push_patch(ctx.undo_stack, ctx.document, patch, f"Add bone {bone}")
    ctx.selection.select_bones([(armature_id, bone)])
    return bone


def _scratch(document: Document) -> Document:
    return Document.from_parts(fps=document.fps, frame_range=(document.frame_start, document.frame_end),
                               objects=document.objects, curves=document.curves,
                               rotation_tracks=document.rotation_tracks, assets=document.assets,
                               time_s=document.time_s)


def delete_bones(ctx: EditorContext, pairs: Iterable[tuple[str, str]] | None = None) -> int:
    """Delete bones (default: the selected ones) with their curves and tracks, in one undo step."""
    document = ctx.document
    pairs = list(ctx.selection.bones if pairs is None else pairs)
    if not pairs:
        return 0
    scratch = _scratch(document)  # each deletion sees the ones before it
    combined: Patch = {}
    for armature_id, bone in pairs:
        if armature_id not in scratch.objects or bone not in armature_of(scratch.objects[armature_id]).index:
            continue
        patch = edits.delete_bone(scratch, armature_id, bone)
        scratch.apply_patch(patch)
        combined.update(patch)
    names = ", ".join(b for _, b in pairs)
    push_patch(ctx.undo_stack, document, combined, f"Delete bone{'s' * (len(pairs) != 1)} {names}")
    ctx.selection.prune(document)
    return len(pairs)


def rename_bone(ctx: EditorContext, armature_id: str, old: str, new: str) -> str | None:
    """Rename a bone (tracks, skins, children and the selection follow); the name it got, or None
    when nothing changed."""
    patch, name = edits.rename_bone(ctx.document, armature_id, old, new)
    if not patch:
        return None
    was_selected = (armature_id, old) in ctx.selection.bones
    push_patch(ctx.undo_stack, ctx.document, patch, f"Rename bone {old} to {name}")
    if was_selected:
        ctx.selection.select_bones([(a, name if (a, b) == (armature_id, old) else b) for a, b in ctx.selection.bones
                                    if (a, b) != (armature_id, old)] + [(armature_id, name)])
    return name


def set_bone_parent(ctx: EditorContext, armature_id: str, bone: str, parent: str | None) -> bool:
    """Reparent a bone keeping it where it is; False (nothing pushed) for a cycle or no change."""
    try:
        patch = edits.set_bone_parent(ctx.document, armature_id, bone, parent)
    except ValueError:
        return False
    push_patch(ctx.undo_stack, ctx.document, patch, f"Parent bone {bone} to {parent or 'nothing'}")
    return bool(patch)


def set_bone_fields(ctx: EditorContext, armature_id: str, bone: str, text: str, merge_id: int = -1,
                    **changes) -> None:
    """Change settings of a bone (``rotation_mode``, ``length``, ``ik``...) in one undo step."""
    push_patch(ctx.undo_stack, ctx.document, edits.set_bone(ctx.document, armature_id, bone, **changes), text,
               merge_id)


def set_armature_settings(ctx: EditorContext, armature_id: str, *, display: str | None = None,
                          show_rest: bool | None = None) -> None:
    patch = edits.set_armature_settings(ctx.document, armature_id, display=display, show_rest=show_rest)
    what = "display" if display is not None else "rest pose"
    push_patch(ctx.undo_stack, ctx.document, patch, f"Armature {what}")


def set_bone_property(ctx: EditorContext, armature_id: str, bone: str, prop: str,
                      components: Mapping[int, float], *, time_s: float | None = None, merge_id: int = -1) -> None:
    """Set pose components of a bone (``{0: 1.5}``) in one undo step, as typing into its fields does:
    an animated component gets a key at ``time_s`` (default: now), the others change the bone's
    un-animated pose value (``gui.object_commands.set_property`` for objects)."""
    document = ctx.document
    b = armature_of(document.objects[armature_id]).bone(bone)
    t = document.time_s if time_s is None else float(time_s)
    rest = list(b.value(prop))
    patch: Patch = {}
    for component, value in components.items():
        found = document.curve_for(format_target(armature_id, prop, component, bone))
        if found is None:
            rest[component] = float(value)
            continue
        curve_id, curve = found
        near = [i for i in range(len(curve)) if abs(float(curve.times[i]) - t) <= TIME_EPSILON_S]
        patch[("curves", curve_id)] = set_values(curve, [curve.key_ids[near[0]]], [float(value)]) if near else \
            insert_value(curve, t, float(value))
    if tuple(rest) != b.value(prop):
        patch.update(edits.set_bone_property(document, armature_id, bone, prop, rest))
    from animeditor.core.channel_flags import channel_name

    names = [channel_name(document, format_target(armature_id, prop, c, bone)) for c in components]
    which = names[0] if len(names) == 1 else f"{names[0]} and {len(names) - 1} more"
    push_patch(ctx.undo_stack, document, patch, f"Set {which}", merge_id)   # "Set Rig ▸ forearm · Location X"


def bind_mesh(ctx: EditorContext, mesh_object_id: str, armature_id: str) -> bool:
    """Skin a mesh object to every bone of an armature with automatic weights (one undo step);
    False when the object has no mesh or the armature no bones."""
    from animeditor.render.mesh_cache import object_mesh

    document = ctx.document
    mesh = object_mesh(document, mesh_object_id)
    if mesh is None or not mesh.vertex_count:
        return False
    try:
        patch = edits.bind_with_automatic_weights(document, mesh_object_id, armature_id, mesh)
    except ValueError:
        return False
    push_patch(ctx.undo_stack, document, patch,
               f"Bind {document.objects[mesh_object_id].name} to {document.objects[armature_id].name}")
    return True


def bind_selected(ctx: EditorContext) -> tuple[int, str | None]:
    """Bind every selected mesh object to the selection's armature (the active armature or bone's,
    else the only armature of the scene). Returns (how many were bound, the armature id)."""
    document, sel = ctx.document, ctx.selection
    armature_id = armature_of_selection(ctx)
    if armature_id is None:
        armatures = [o for o, obj in document.objects.items() if obj.kind == "armature"]
        armature_id = armatures[0] if len(armatures) == 1 else None
    if armature_id is None:
        return 0, None
    meshes = [o for o in sel.objects if o != armature_id and o in document.objects
              and document.objects[o].kind != "armature"]
    scratch_bound = 0
    patch: Patch = {}
    from animeditor.render.mesh_cache import object_mesh

    for oid in meshes:
        mesh = object_mesh(document, oid)
        if mesh is None or not mesh.vertex_count:
            continue
        try:
            patch.update(edits.bind_with_automatic_weights(document, oid, armature_id, mesh))
        except ValueError:
            continue
        scratch_bound += 1
    names = ", ".join(document.objects[o].name for o in meshes)
    push_patch(ctx.undo_stack, document, patch, f"Bind {names} to {document.objects[armature_id].name}")
    return scratch_bound, armature_id


__all__ = ["add_armature", "add_bone", "armature_of_selection", "bind_mesh", "bind_selected", "delete_bones",
           "rename_bone", "set_armature_settings", "set_bone_fields", "set_bone_parent", "set_bone_property"]


def bake_ik(ctx: EditorContext, armature_id: str | None = None) -> bool:
    """Bake the armature's IK into FK rotation keys over the scene's frame range, one undo step
    (``core.skeleton.bake``); False when there is no armature with IK."""
    from animeditor.core.skeleton.bake import bake_ik as bake_patch

    armature_id = armature_id or armature_of_selection(ctx)
    if armature_id is None:
        return False
    doc = ctx.document
    try:
        patch = bake_patch(doc, armature_id, doc.frame_start, doc.frame_end)
    except ValueError:
        return False
    push_patch(ctx.undo_stack, doc, patch, f"Bake IK of {doc.objects[armature_id].name}")
    return True
