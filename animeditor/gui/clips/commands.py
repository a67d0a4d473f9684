"""Action and strip edits for the editor, each one undo step (``core.actions.edits`` does the work).

Every function takes the :class:`gui.context.EditorContext` and pushes one command (a macro where an
edit is two patches). :data:`TABLE` is this package's key-binding table (``gui.keymap``, editor
``"clips"``: the action list's and the clip editor's keys, which the window's key router sends to
them while the mouse is over them, and Animation ▸ Cross-fade to…); ``BINDINGS`` and
:func:`binding` are the same keys as command -> first key, for the callers that want text.
"""

from __future__ import annotations

from typing import Any

from animeditor.core.actions import edits
from animeditor.core.actions.action import active_action_of
from animeditor.core.actions.strips import strips_of
from animeditor.core.channel_flags import channel_name
from animeditor.core.curves import edits as curve_edits
from animeditor.core.target import format_target
from animeditor.gui.commands import push_patch
from animeditor.gui.context import EditorContext
from animeditor.gui.keymap import Binding, KeyTable, register

TABLE = register(KeyTable("clips", "Actions and Clip Editor", [
    Binding("rename_action", ("F2",), "Rename the chosen action (action list)"),
    Binding("duplicate_action", ("Shift+D",), "Duplicate the chosen action (action list)"),
    Binding("delete", ("X", "Delete"), "Delete the chosen action (action list) or strip (clip editor)"),
    Binding("frame_all", ("Home",), "Frame all strips (clip editor)"),
    Binding("cross_fade", ("Ctrl+Shift+F",), "Cross-fade the selected object to another action"),
    Binding("key_influence", ("I",), "Key the strip influence (mouse over its field; elsewhere: insert keys)"),
]))

# command -> key sequence (Qt's portable text), read from TABLE
BINDINGS: dict[str, str] = {b.command: b.keys[0] for b in TABLE}


def register_bindings(ctx: EditorContext) -> dict[str, str]:
    """This package's keys in ``ctx.key_bindings`` (kept if already there, so a user's overrides win)."""
    return ctx.key_bindings.setdefault("clips", dict(BINDINGS))


def binding(ctx: EditorContext, command: str) -> str:
    return register_bindings(ctx).get(command, BINDINGS[command])


def _name(ctx: EditorContext, aid: str | None) -> str:
    return "none" if aid is None else ctx.document.actions[aid].name


def make_active(ctx: EditorContext, object_id: str, action_id: str | None) -> bool:
    """Make ``action_id`` (None: none) the object's active action; False when it already is."""
    doc = ctx.document
    patch = edits.set_active_action(doc, object_id, action_id)
    if not patch:
        return False
    push_patch(ctx.undo_stack, doc, patch, f"Action of {doc.objects[object_id].name}: {_name(ctx, action_id)}")
    return True


def new_action(ctx: EditorContext, object_id: str | None, name: str | None = None) -> str:
    """A new action. With an object: made its active action, holding the object's current animation
    when it plays none (Blender's New), else empty (its old action keeps its channels). One step."""
    doc, stack = ctx.document, ctx.undo_stack
    if object_id is None:
        patch, aid = edits.new_action(doc, name or "Action")
        push_patch(stack, doc, patch, f"New action {patch[('actions', aid)].name}")
        return aid
    obj = doc.objects[object_id]
    if active_action_of(obj) is None:
        patch, aid = edits.create_action_from(doc, object_id, name)
        push_patch(stack, doc, patch, f"New action {patch[('actions', aid)].name} from {obj.name}")
        return aid
    stack.beginMacro(f"New action for {obj.name}")
    try:
        patch, aid = edits.new_action(doc, name or f"{obj.name}Action")
        push_patch(stack, doc, patch, "New action")
        push_patch(stack, doc, edits.set_active_action(doc, object_id, aid), "Make it active")
    finally:
        stack.endMacro()
    return aid


def duplicate_action(ctx: EditorContext, action_id: str) -> str:
    patch, aid = edits.duplicate_action(ctx.document, action_id)
    push_patch(ctx.undo_stack, ctx.document, patch, f"Duplicate action {_name(ctx, action_id)}")
    return aid


def rename_action(ctx: EditorContext, action_id: str, name: str) -> bool:
    doc = ctx.document
    if not name.strip() or name.strip() == doc.actions[action_id].name:
        return False
    old = doc.actions[action_id].name
    push_patch(ctx.undo_stack, doc, edits.rename_action(doc, action_id, name), f"Rename action {old}")
    return True


def delete_action(ctx: EditorContext, action_id: str) -> None:
    name = _name(ctx, action_id)
    push_patch(ctx.undo_stack, ctx.document, edits.delete_action(ctx.document, action_id), f"Delete action {name}")


def push_down(ctx: EditorContext, object_id: str) -> str:
    """The object's active action (or its animation) becomes a strip on top; returns the strip's name."""
    doc = ctx.document
    patch, name = edits.push_down(doc, object_id)
    push_patch(ctx.undo_stack, doc, patch, f"Push down {doc.objects[object_id].name}'s action")
    return name


def cross_fade(ctx: EditorContext, object_id: str, action_id: str, duration_s: float,
               at_s: float | None = None) -> str:
    """Cross-fade from the object's top strip (its active action pushed down first) to ``action_id``
    at ``at_s`` (default: the playhead) over ``duration_s``; returns the new strip's name."""
    doc = ctx.document
    t = doc.time_s if at_s is None else float(at_s)
    patch, name = edits.cross_fade(doc, object_id, action_id, t, float(duration_s))
    push_patch(ctx.undo_stack, doc, patch, f"Cross-fade {doc.objects[object_id].name} to {_name(ctx, action_id)}")
    return name


def add_strip(ctx: EditorContext, object_id: str, action_id: str, start_s: float | None = None) -> str:
    doc = ctx.document
    patch, name = edits.add_strip(doc, object_id, action_id, start_s=start_s)
    push_patch(ctx.undo_stack, doc, patch, f"Add strip {name}")
    return name


def update_strip(ctx: EditorContext, object_id: str, name: str, text: str | None = None, merge_id: int = -1,
                 **changes: Any) -> None:
    doc = ctx.document
    push_patch(ctx.undo_stack, doc, edits.update_strip(doc, object_id, name, **changes),
               text or f"Strip {name}: {', '.join(changes)}", merge_id)


def delete_strip(ctx: EditorContext, object_id: str, name: str) -> None:
    doc = ctx.document
    strips = [s for s in strips_of(doc.objects[object_id]) if s.name != name]
    patch = edits.set_strips(doc, object_id, strips)
    target = format_target(object_id, "strip_influence", name)
    found = doc.curve_for(target)
    if found is not None:   # its influence curve drives nothing any more
        patch[("curves", found[0])] = None
    push_patch(ctx.undo_stack, doc, patch, f"Delete strip {name}")


def strip_influence(ctx: EditorContext, object_id: str, name: str) -> tuple[float, str]:
    """The strip's influence at the playhead and "keyed" / "animated" / "" (as the properties tint)."""
    doc = ctx.document
    obj = doc.objects[object_id]
    names = obj.component_names.get("strip_influence", ())
    rest = float(obj.value("strip_influence")[names.index(name)]) if name in names else 1.0
    found = doc.curve_for(format_target(object_id, "strip_influence", name))
    if found is None or len(found[1]) == 0:
        return rest, ""
    curve = found[1]
    keyed = float(min(abs(curve.times - doc.time_s))) <= curve_edits.TIME_EPSILON_S
    return float(curve.sample([doc.time_s], fps=doc.fps)[0]), "keyed" if keyed else "animated"


def set_strip_influence(ctx: EditorContext, object_id: str, name: str, value: float, merge_id: int = -1) -> None:
    """Set the influence: keys the playhead when a curve drives it, else the rest value (one step)."""
    from dataclasses import replace

    doc = ctx.document
    value = min(max(float(value), 0.0), 1.0)
    found = doc.curve_for(format_target(object_id, "strip_influence", name))
    if found is not None:
        cid, curve = found
        near = [i for i in range(len(curve)) if abs(float(curve.times[i]) - doc.time_s) <= curve_edits.TIME_EPSILON_S]
        new = (curve_edits.set_values(curve, [curve.key_ids[near[0]]], [value]) if near
               else curve_edits.insert_value(curve, doc.time_s, value))
        push_patch(ctx.undo_stack, doc, {("curves", cid): new}, f"Set influence of {name}", merge_id)
        return
    obj = doc.objects[object_id]
    names = obj.component_names.get("strip_influence", ())
    if name not in names:
        return
    values = list(obj.value("strip_influence"))
    values[names.index(name)] = value
    props = dict(obj.properties)
    props["strip_influence"] = tuple(values)
    push_patch(ctx.undo_stack, doc, {("objects", object_id): replace(obj, properties=props)},
               f"Set influence of {name}", merge_id)


def key_strip_influence(ctx: EditorContext, object_id: str, name: str) -> str:
    """Key ``strip_influence[<name>]`` at the playhead with its current value; returns the curve id."""
    doc = ctx.document
    value, _ = strip_influence(ctx, object_id, name)
    target = format_target(object_id, "strip_influence", name)
    found = doc.curve_for(target)
    if found is None:
        taken = set()
        for action in doc.actions.values():
            taken |= set(action.stored_curves) | set(action.stored_tracks)
        cid, curve = doc.new_id("curves", target.replace("/", "_"), taken), curve_edits.empty_curve(target)
    else:
        cid, curve = found
    push_patch(ctx.undo_stack, doc, {("curves", cid): curve_edits.insert_value(curve, doc.time_s, value)},
               f"Insert Key · {channel_name(doc, target)}")
    return cid
