"""Key editing actions shared by the dope sheet, the curve editor and the Key/Edit menus.

Each action takes the :class:`gui.context.EditorContext` it edits (document, undo stack, selection,
key clipboard), computes the new curves with the pure functions of ``core.curves.edits`` (moves and
scales of keys: ``core.curves.retime``, shared with the editors' drags) and pushes ONE undo
command through ``gui.commands.push_patch`` (nothing when there is nothing to do). Keys of locked
channels (``core.channel_flags``) are left alone: ``push_patch`` drops those changes and says which. The ``*_patch``
functions compute the same patches without pushing them, so a drag can preview exactly what its
release will commit.

Undo entries and status messages name channels as a person reads them (:func:`channels_phrase`:
"Ball · Location X", "Ball (3 channels)"; ``core.channel_flags.channel_name``), never target paths;
copy, paste and delete say what they did through ``gui.commands.tell`` (the window's status bar),
and undoing a delete selects the deleted keys again.
"""

from __future__ import annotations

from typing import Iterable, Mapping

import numpy as np

from animeditor.core.channel_flags import channel_name, owner_name
from animeditor.core.curves import edits, retime
from animeditor.core import vocabulary as V
from animeditor.core.document import Document
from animeditor.core.curves.edits import TIME_EPSILON_S
from animeditor.core.curves.retime import land_on_frames, snap_time
from animeditor.core.target import format_target, parse_target, target_object_id
from animeditor.gui.commands import push_patch, tell
from animeditor.gui.context import EditorContext
from animeditor.gui.keys import clipboard as key_clipboard
from animeditor.gui.keys.clipboard import KeyClipboard, merge_keys, paste_targets, shift_key

# What pressing I keys on an object (Blender's "Location, Rotation & Scale" keying set).
KEYED_PROPERTIES: tuple[str, ...] = ("location", "rotation_euler", "scale")

KeysByCurve = Mapping[str, Iterable[str]]


# ----------------------------------------------------------------------------- helpers
def _keys(n: int) -> str:
    return f"{n} key{'s' * (n != 1)}"


def channels_phrase(document: Document, targets: Iterable[str]) -> str:
    """The channels ``targets`` (target paths) name, as a person reads them: "Ball · Location X" (one),
    "Ball (3 channels)" (several of one owner), "Ball · Location X and 4 other channels" (several
    owners)."""
    targets = list(dict.fromkeys(targets))
    if not targets:
        return "no channel"
    if len(targets) == 1:
        return channel_name(document, targets[0])
    owners = []
    for target in targets:
        try:
            owners.append(parse_target(target).owner)
        except ValueError:
            owners.append(target)
    if len(set(owners)) == 1:
        return f"{owner_name(document, owners[0])} ({len(targets)} channels)"
    return f"{channel_name(document, targets[0])} and {len(targets) - 1} other channels"


def _curve_targets(document: Document, curve_ids: Iterable[str], curves=None) -> list[str]:
    curves = document.curves if curves is None else curves
    return [curves[cid].target for cid in curve_ids if cid in curves]


def selected_keys_by_curve(document: Document, selection) -> dict[str, list[str]]:
    """The selected keys that exist, as ``{curve_id: [key_id, ...]}`` (key ids in time order)."""
    out: dict[str, set[str]] = {}
    for curve_id, key_id in selection.keys:
        curve = document.curves.get(curve_id)
        if curve is not None and key_id in curve.key_ids:
            out.setdefault(curve_id, set()).add(key_id)
    return {cid: sorted(ids, key=document.curves[cid].index_of) for cid, ids in out.items()}


def curves_of_objects(document: Document, object_ids: Iterable[str]) -> list[str]:
    """Ids of the curves animating these objects, in document order."""
    wanted = set(object_ids)
    return [cid for cid, c in document.curves.items() if target_object_id(c.target) in wanted]


def move_patch(document: Document, keys: KeysByCurve, dt_s: float, dvalue: float = 0.0) -> dict:
    """Patch moving ``keys`` by ``dt_s`` seconds and ``dvalue`` (in each curve's own units); a move by
    whole frames leaves keys that were on frames exactly on frames (``core.curves.retime.Move``)."""
    return retime_patch(document, keys, retime.Move(dt_s, dvalue, fps=document.fps))


def scale_patch(document: Document, keys: KeysByCurve, pivot_s: float, factor: float,
                snap_fps: float | None = None) -> dict:
    """Patch scaling ``keys``' times about ``pivot_s``; with ``snap_fps`` each scaled key then moves
    to its nearest whole frame (two keys landing on one frame merge, the later one wins)."""
    if factor == 1.0:
        return {}
    return retime_patch(document, keys, retime.Scale(pivot_s, factor, snap_fps=snap_fps))


def retime_patch(document: Document, keys: KeysByCurve, edit: retime.Retime) -> dict:
    """Patch applying a ``core.curves.retime`` edit (a ``Move`` or a ``Scale``) to ``keys``."""
    return {("curves", cid): c for cid, c in retime.retime(document.curves, keys, edit).items()}


def _new_curve_id(document: Document, patch: Mapping, target: str) -> str:
    # Curves are named after their target (readable in the project file); new_id adds .001 on a clash.
    cid = document.new_id("curves", target)
    i = 1
    while ("curves", cid) in patch:
        cid = document.new_id("curves", f"{target}.{i:03d}")
        i += 1
    return cid


# ----------------------------------------------------------------------------- actions
def insert_keys(ctx: EditorContext, time_s: float | None = None) -> int:
    """Key the selected objects' location, rotation_euler and scale (all components) at ``time_s``
    (default: the playhead) with their values there (the rest value where not animated), and the
    selected bones' location, rotation (in each bone's rotation mode) and scale.

    Objects in quaternion rotation mode key their rotation into their rotation track (made if they
    have none), not into ``rotation_euler``: the orientation there, or a pending one (auto-key off,
    ``gui.fields.pending``). At the playhead a pending value is the value keyed, as ``I`` over its field
    keys it. Returns the number of keys inserted (or replaced)."""
    document, selection = ctx.document, ctx.selection
    t = document.time_s if time_s is None else float(time_s)
    patch = {}
    # (auto-key off edits shown, not keyed: read from the window's PendingValues without importing
    # gui.fields, which sits above this package)
    shown = ctx.pending_values.values(document) if ctx.pending_values is not None and time_s is None else {}
    posed = {armature_id for armature_id, _ in selection.bones}  # pose mode: the bones are keyed, not the armature
    for object_id in selection.objects:
        obj = document.objects.get(object_id)
        if obj is None or object_id in posed:
            continue
        for prop in KEYED_PROPERTIES:
            if prop not in obj.animatable() or (prop == "rotation_euler" and obj.rotation_mode == "quaternion"):
                continue
            for i, rest in enumerate(obj.value(prop)):
                target = format_target(object_id, prop, i)
                found = document.curve_for(target)
                if found is None:
                    cid, curve, value = _new_curve_id(document, patch, target), edits.empty_curve(target), rest
                else:
                    cid, curve = found
                    value = float(curve.sample(np.array([t]), fps=document.fps)[0]) if len(curve) else rest
                patch[("curves", cid)] = edits.insert_value(curve, t, shown.get(target, value))
        if obj.rotation_mode == "quaternion" and not _pending_rotation_key_patch(document, object_id, shown, t, patch):
            from animeditor.core.rotation.edits import insert_rotation_keys_patch

            patch.update(insert_rotation_keys_patch(document, object_id, t))   # its track (made if none)
    for armature_id, bone in selection.bones:
        _bone_key_patch(document, armature_id, bone, t, patch)
        _pending_rotation_key_patch(document, f"{armature_id}/bones[{bone}]", shown, t, patch)
    targets = [value.target for key, value in patch.items() if key[0] == "curves" and value is not None]
    where = channels_phrase(document, targets) if targets else "rotation"
    skipped = push_patch(ctx.undo_stack, document, patch, f"Insert {len(patch)} Key{'s' * (len(patch) != 1)} · {where}")
    return len(patch) - len(skipped)


def _pending_rotation_key_patch(document: Document, owner: str, shown: Mapping, t: float, patch: dict) -> bool:
    """Key a quaternion-mode owner's pending orientation (``<owner>/rotation_quaternion[k]`` in
    ``shown``, the rest from its track) at ``t`` into ``patch``; nothing when none is pending.
    Returns whether it keyed one."""
    from animeditor.core.rotation.edits import quaternion_at, set_quaternion_patch
    from animeditor.core.skeleton.edits import owner_value

    prefix = f"{owner}/rotation_quaternion["
    if not any(k.startswith(prefix) for k in shown) or owner_value(document, owner).rotation_mode != "quaternion":
        return False
    q = np.array(quaternion_at(document, owner, t), dtype=np.float64)
    for k in range(4):
        q[k] = shown.get(f"{prefix}{k}]", q[k])
    if float(np.linalg.norm(q)) > 1e-12:
        patch.update(set_quaternion_patch(document, owner, q / np.linalg.norm(q), t))
        return True
    return False


def _bone_key_patch(document: Document, armature_id: str, bone_name: str, t: float, patch: dict) -> None:
    """Key a bone's location, rotation (in its rotation mode: three ``rotation_euler`` curves, or its
    rotation track in quaternion mode) and scale at ``t`` with their values there."""
    from animeditor.core.rotation.edits import insert_rotation_keys_patch
    from animeditor.core.skeleton.armature import armature_of

    obj = document.objects.get(armature_id)
    try:
        bone = armature_of(obj).bone(bone_name) if obj is not None else None
    except KeyError:
        bone = None
    if bone is None:
        return
    for prop in ("location", "scale"):
        for i, rest in enumerate(bone.value(prop)):
            target = format_target(armature_id, prop, i, bone_name)
            found = document.curve_for(target)
            if found is None:
                cid, curve, value = _new_curve_id(document, patch, target), edits.empty_curve(target), rest
            else:
                cid, curve = found
                value = float(curve.sample(np.array([t]), fps=document.fps)[0]) if len(curve) else rest
            patch[("curves", cid)] = edits.insert_value(curve, t, value)
    owner = f"{armature_id}/bones[{bone_name}]"
    for key, value in insert_rotation_keys_patch(document, owner, t).items():
        if key[0] == "curves" and key in patch:  # a clash of new ids: take the next free one
            key = ("curves", _new_curve_id(document, patch, value.target))
        patch[key] = value


def delete_selected_keys(ctx: EditorContext) -> int:
    """Delete the selected keys; a curve left without keys is removed, as Blender removes empty
    F-curves. Returns the number of keys deleted."""
    document, selection = ctx.document, ctx.selection
    keys = selected_keys_by_curve(document, selection)
    patch = {}
    count = 0
    deleted: list[str] = []
    for cid, ids in keys.items():
        curve = document.curves[cid]
        if curve.lock:  # push_patch says which channels were locked
            patch[("curves", cid)] = None
            continue
        count += len(ids)
        deleted.append(curve.target)
        patch[("curves", cid)] = None if len(ids) == len(curve) else edits.delete_keys(curve, ids)
    if not count and not patch:
        tell(ctx.undo_stack, "Nothing deleted: select keys")
        return 0
    where = channels_phrase(document, deleted)
    if patch:
        before = [(cid, kid) for cid, ids in keys.items() for kid in ids]
        push_patch(ctx.undo_stack, document, patch, f"Delete {count} Key{'s' * (count != 1)} · {where}",
                   reselect=(selection, before, ()))
    if count:
        selection.select_keys([])
        tell(ctx.undo_stack, f"Deleted {_keys(count)} on {where}")
    return count


def _per_selected_curve(ctx: EditorContext, text, edit) -> None:
    document = ctx.document
    keys = selected_keys_by_curve(document, ctx.selection)
    patch = {("curves", cid): edit(document.curves[cid], ids) for cid, ids in keys.items()}
    push_patch(ctx.undo_stack, document, patch, text)


def set_interpolation(ctx: EditorContext, interp: str) -> None:
    """Set the interpolation of the selected keys (``constant``, ``linear``, ``bezier``, an easing)."""
    V.check_name("interpolation", interp, V.INTERPOLATIONS)
    _per_selected_curve(ctx, f"Interpolation: {interp}",
                        lambda c, ids: edits.set_interpolation(c, ids, interp))


def set_easing(ctx: EditorContext, easing: str) -> None:
    """Set the easing (``auto``, ``ease_in``, ``ease_out``, ``ease_in_out``) of the selected keys."""
    V.check_name("easing", easing, V.EASINGS)
    _per_selected_curve(ctx, f"Easing: {easing}",
                        lambda c, ids: edits.set_easing(c, ids, easing))


def set_handle_type(ctx: EditorContext, handle_type: str, side: str = "both") -> None:
    """Set the handle types of the selected keys on ``side`` (``left``, ``right`` or ``both``)."""
    V.check_name("handle type", handle_type, V.HANDLE_TYPES)
    which = "" if side == "both" else f" ({side})"
    _per_selected_curve(ctx, f"Handle Type{which}: {handle_type}",
                        lambda c, ids: edits.set_handle_types(c, ids, handle_type, side))


def set_extrapolation(ctx: EditorContext, before: str | None, after: str | None) -> None:
    """Set the extrapolation of the curves of the selected keys (or of the selected objects' curves
    when no keys are selected); ``None`` leaves that side alone."""
    for side in (before, after):
        if side is not None:
            V.check_name("extrapolation", side, V.EXTRAPOLATIONS)
    document, selection = ctx.document, ctx.selection
    curve_ids = list(selected_keys_by_curve(document, selection)) or curves_of_objects(document, selection.objects)
    patch = {("curves", cid): edits.set_extrapolation(document.curves[cid], before, after) for cid in curve_ids}
    patch = {k: c for k, c in patch.items() if c != document.curves[k[1]]}
    push_patch(ctx.undo_stack, document, patch, "Extrapolation: " + " / ".join(s for s in (before, after) if s))


def select_all_keys(ctx: EditorContext, object_ids: Iterable[str] | None = None) -> None:
    """Select every key (of the curves of ``object_ids`` when given)."""
    document, selection = ctx.document, ctx.selection
    curve_ids = list(document.curves) if object_ids is None else curves_of_objects(document, object_ids)
    selection.select_keys((cid, kid) for cid in curve_ids for kid in document.curves[cid].key_ids)


def move_selected_keys(document: Document, stack, selection, dt_s: float, dvalue: float = 0.0) -> None:
    """Move the selected keys by ``dt_s`` seconds and ``dvalue`` in value."""
    patch = move_patch(document, selected_keys_by_curve(document, selection), dt_s, dvalue)
    push_patch(stack, document, patch, "Move Keys")


def scale_selected_keys(document: Document, stack, selection, pivot_s: float, factor: float) -> None:
    """Scale the selected keys' times about ``pivot_s`` by ``factor`` (> 0)."""
    if not factor > 0:
        raise ValueError(f"time scale factor must be > 0; got {factor!r}")
    patch = scale_patch(document, selected_keys_by_curve(document, selection), pivot_s, factor)
    push_patch(stack, document, patch, "Scale Keys")


def copy_selected_keys(ctx: EditorContext) -> KeyClipboard:
    """Copy the selected keys into the context's (the process's one) key clipboard; returns it.
    Says what it copied ("Copied 6 keys of Ball · Location X"), or that nothing was selected."""
    document = ctx.document
    keys = selected_keys_by_curve(document, ctx.selection)
    ctx.clipboard = key_clipboard.copy_selected_keys(document, ctx.selection)
    n = sum(len(ids) for ids in keys.values())
    if n:
        tell(ctx.undo_stack, f"Copied {_keys(n)} of {channels_phrase(document, _curve_targets(document, keys))}")
    else:
        tell(ctx.undo_stack, "Nothing copied: select keys")
    return ctx.clipboard


def paste_keys(ctx: EditorContext, time_s: float | None = None) -> int:
    """Paste the context's key clipboard (nothing when it is empty) with its first key at ``time_s`` (default: the playhead):
    onto the channels the keys came from, or onto the same properties of the selected objects (see
    ``clipboard.paste_targets``); missing curves are created. The pasted keys become the key
    selection. Returns the number of keys pasted."""
    document, selection = ctx.document, ctx.selection
    time_s = document.time_s if time_s is None else float(time_s)
    clipboard = ctx.clipboard
    if not clipboard:
        tell(ctx.undo_stack, "Nothing to paste: copy keys first")
        return 0
    placements = paste_targets(document, clipboard, selection.objects)
    incoming: dict[str, list] = {}
    for target, channel in placements:
        if target_object_id(target) not in document.objects:
            continue
        incoming.setdefault(target, []).extend(shift_key(k, time_s) for k in channel.keys)
    patch = {}
    pasted: list[tuple[str, str]] = []
    for target, keys in incoming.items():
        found = document.curve_for(target)
        if found is None:
            found = (_new_curve_id(document, patch, target), edits.empty_curve(target))
        cid, curve = found
        merged, ids = merge_keys(curve, keys)
        patch[("curves", cid)] = merged
        pasted += [(cid, kid) for kid in ids]
    if not pasted:
        tell(ctx.undo_stack, "Nothing pasted: the copied channels' objects are gone (select objects to paste onto)")
        return 0
    where = channels_phrase(document, list(incoming))
    frame = time_s * document.fps
    skipped = push_patch(ctx.undo_stack, document, patch,
                         f"Paste {len(pasted)} Key{'s' * (len(pasted) != 1)} · {where}")
    if skipped:
        locked = {k[1] for k in skipped}
        pasted = [(c, k) for c, k in pasted if c not in locked]
    selection.select_keys(pasted)
    if pasted:
        tell(ctx.undo_stack, f"Pasted {_keys(len(pasted))} on {where} at frame {frame:g}")
    return len(pasted)


def jump_to_key(document: Document, direction: int, *, selection=None) -> None:
    """Move the playhead to the previous (``direction < 0``) or next key time of any curve; with a
    ``selection`` that has selected objects, of those objects' curves only. No key there: no move."""
    curve_ids = list(document.curves)
    if selection is not None and selection.objects:
        curve_ids = curves_of_objects(document, selection.objects)
    times = [document.curves[cid].times for cid in curve_ids if len(document.curves[cid])]
    if not times:
        return
    all_times = np.unique(np.concatenate(times))
    now = document.time_s
    if direction < 0:
        earlier = all_times[all_times < now - TIME_EPSILON_S]
        if earlier.size:
            document.set_time(float(earlier[-1]))
    else:
        later = all_times[all_times > now + TIME_EPSILON_S]
        if later.size:
            document.set_time(float(later[0]))


__all__ = ["KEYED_PROPERTIES", "copy_selected_keys", "curves_of_objects", "delete_selected_keys",
           "insert_keys", "jump_to_key", "land_on_frames", "move_patch", "move_selected_keys", "paste_keys",
           "retime_patch", "scale_patch",
           "scale_selected_keys", "select_all_keys", "selected_keys_by_curve", "set_easing",
           "set_extrapolation", "set_handle_type", "set_interpolation", "snap_time"]
