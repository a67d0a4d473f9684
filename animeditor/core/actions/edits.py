"""Pure edits of actions and clip layers: each returns a patch for ``Document.apply_patch`` (one
undo step in the editor).

Switching an object's active action moves channels, never copies them: the object's live curves
and tracks go into the action it leaves (or, when it had none, into a new action named after the
object, so nothing is lost), and the new action's stored channels for the object come out into
the document. Channel ids stay unique across the document and every action.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from animeditor.core.actions.action import Action, action_channels, active_action_of
from animeditor.core.actions.strips import Strip, strip_timing, strips_of
from animeditor.core.document import Document, unique_name
from animeditor.core.scene_object import SceneObject, with_data
from animeditor.core.target import parse_target, target_object_id

Patch = dict


def _taken_channel_ids(document: Document) -> set[str]:
    ids = set(document.curves) | set(document.rotation_tracks)
    for action in document.actions.values():
        ids |= set(action.stored_curves) | set(action.stored_tracks)
    return ids


def _with_animation(obj: SceneObject, *, action: Any = ..., strips: Any = ...) -> SceneObject:
    anim = dict(obj.data.get("animation") or {})
    if action is not ...:
        anim["action"] = action
    if strips is not ...:
        anim["strips"] = [s.to_json() for s in strips]
        names = tuple(s.name for s in strips)
        old_names = obj.component_names.get("strip_influence", ())
        old_values = obj.value("strip_influence") if old_names else ()
        values = [old_values[old_names.index(n)] if n in old_names else 1.0 for n in names]
        comps = dict(obj.component_names)
        props = dict(obj.properties)
        if names:
            comps["strip_influence"] = names
            props["strip_influence"] = tuple(values)
        else:
            comps.pop("strip_influence", None)
            props.pop("strip_influence", None)
        obj = replace(obj, component_names=comps, properties=props)
    if not anim.get("strips"):
        anim.pop("strips", None)
    if anim.get("action") is None:
        anim.pop("action", None)
    return with_data(obj, animation=anim or None)


def _live(document: Document, object_id: str) -> tuple[dict, dict]:
    """The object's live channels that belong to its action (not the keyed strip influences, which
    belong to the object's clip layers and stay when its action changes)."""
    curves = {cid: c for cid, c in document.curves.items()
              if target_object_id(c.target) == object_id and parse_target(c.target).property != "strip_influence"}
    tracks = {tid: t for tid, t in document.rotation_tracks.items() if target_object_id(t.target) == object_id}
    return curves, tracks


def _frame_range_of(document: Document, curves: dict, tracks: dict) -> tuple[int, int]:
    times = [float(c.times[i]) for c in curves.values() if len(c) for i in (0, -1)]
    times += [float(t.times[i]) for t in tracks.values() if len(t) for i in (0, -1)]
    if not times:
        return (document.frame_start, document.frame_end)
    start, end = int(round(min(times) * document.fps)), int(round(max(times) * document.fps))
    return (start, max(end, start + 1))


def new_action(document: Document, name: str, frame_range: tuple[int, int] | None = None) -> tuple[Patch, str]:
    """An empty action; returns (patch, its id)."""
    aid = document.new_id("actions", name.strip().replace("/", "_") or "Action")
    names = {a.name for a in document.actions.values()}
    action = Action(unique_name(name.strip() or "Action", names),
                    frame_range or (document.frame_start, document.frame_end))
    return {("actions", aid): action}, aid


def create_action_from(document: Document, object_id: str, name: str | None = None) -> tuple[Patch, str]:
    """A new action holding the object's current animation, made its active action (the object's
    live channels now belong to it; an action it had stays with its other channels)."""
    obj = document.objects[object_id]
    patch: Patch = {}
    old = active_action_of(obj)
    curves, tracks = _live(document, object_id)
    if old is not None:   # the object's channels are the old action's: copy them, keep the old one whole
        raise ValueError(f"{obj.name!r} already plays action {document.actions[old].name!r}; duplicate it instead")
    p, aid = new_action(document, name or f"{obj.name}Action", _frame_range_of(document, curves, tracks))
    patch.update(p)
    patch[("objects", object_id)] = _with_animation(obj, action=aid)
    return patch, aid


def set_active_action(document: Document, object_id: str, action_id: str | None) -> Patch:
    """Make ``action_id`` (None: none) the object's active action, moving channels (see module)."""
    obj = document.objects[object_id]
    old = active_action_of(obj)
    if old == action_id:
        return {}
    if action_id is not None and action_id not in document.actions:
        raise ValueError(f"no action {action_id!r}")
    patch: Patch = {}
    actions = dict(document.actions)
    live_c, live_t = _live(document, object_id)
    if old is None and (live_c or live_t):
        p, stash = new_action(document, f"{obj.name}Action", _frame_range_of(document, live_c, live_t))
        patch.update(p)
        actions[stash] = p[("actions", stash)]
        old = stash
    if old is not None and old in actions:
        a = actions[old]
        actions[old] = a.with_stored({**a.stored_curves, **live_c}, {**a.stored_tracks, **live_t})
        patch[("actions", old)] = actions[old]
    for cid in live_c:
        patch[("curves", cid)] = None
    for tid in live_t:
        patch[("rotation_tracks", tid)] = None
    if action_id is not None:
        a = actions[action_id]
        out_c = {cid: c for cid, c in a.stored_curves.items() if target_object_id(c.target) == object_id}
        out_t = {tid: t for tid, t in a.stored_tracks.items() if target_object_id(t.target) == object_id}
        for cid, c in out_c.items():
            patch[("curves", cid)] = c
        for tid, t in out_t.items():
            patch[("rotation_tracks", tid)] = t
        patch[("actions", action_id)] = a.with_stored(
            {k: v for k, v in a.stored_curves.items() if k not in out_c},
            {k: v for k, v in a.stored_tracks.items() if k not in out_t})
    patch[("objects", object_id)] = _with_animation(obj, action=action_id)
    return patch


def rename_action(document: Document, action_id: str, name: str) -> Patch:
    names = {a.name for aid, a in document.actions.items() if aid != action_id}
    new = unique_name(name.strip() or "Action", names)
    return {("actions", action_id): replace(document.actions[action_id], name=new)}


def duplicate_action(document: Document, action_id: str) -> tuple[Patch, str]:
    """A copy of the action (all its channels, under new ids), assigned to nothing."""
    curves, tracks = action_channels(document, action_id)
    source = document.actions[action_id]
    p, aid = new_action(document, source.name, source.frame_range)
    taken = _taken_channel_ids(document)
    new_c, new_t = {}, {}
    for cid, c in curves.items():
        nid = unique_name(cid, taken)
        taken.add(nid)
        new_c[nid] = c
    for tid, t in tracks.items():
        nid = unique_name(tid, taken)
        taken.add(nid)
        new_t[nid] = t
    p[("actions", aid)] = p[("actions", aid)].with_stored(new_c, new_t)
    return p, aid


def delete_action(document: Document, action_id: str) -> Patch:
    """Remove an action with all its channels; objects playing it play nothing, strips of it go."""
    patch: Patch = {("actions", action_id): None}
    for oid, obj in document.objects.items():
        changed = obj
        if active_action_of(obj) == action_id:
            live_c, live_t = _live(document, oid)
            patch.update({("curves", cid): None for cid in live_c})
            patch.update({("rotation_tracks", tid): None for tid in live_t})
            changed = _with_animation(changed, action=None)
        strips = strips_of(obj)
        if any(s.action == action_id for s in strips):
            changed = _with_animation(changed, strips=[s for s in strips if s.action != action_id])
        if changed is not obj:
            patch[("objects", oid)] = changed
    return patch


def set_strips(document: Document, object_id: str, strips) -> Patch:
    """Replace an object's strips (bottom first); influences of kept strips are kept, new ones 1."""
    return {("objects", object_id): _with_animation(document.objects[object_id], strips=list(strips))}


def add_strip(document: Document, object_id: str, action_id: str, *, start_s: float | None = None,
              **settings: Any) -> tuple[Patch, str]:
    """A strip of ``action_id`` on top of the object's stack (named after the action, unique)."""
    if action_id not in document.actions:
        raise ValueError(f"no action {action_id!r}")
    obj = document.objects[object_id]
    strips = list(strips_of(obj))
    action = document.actions[action_id]
    name = unique_name(settings.pop("name", None) or action.name.replace("/", "_").replace("[", "(").replace("]", ")"),
                       {s.name for s in strips})
    start = action.frame_range[0] / document.fps if start_s is None else float(start_s)
    strips.append(Strip(name, action_id, start, **settings))
    return set_strips(document, object_id, strips), name


def update_strip(document: Document, object_id: str, name: str, **changes: Any) -> Patch:
    strips = [replace(s, **changes) if s.name == name else s for s in strips_of(document.objects[object_id])]
    return set_strips(document, object_id, strips)


def push_down(document: Document, object_id: str) -> tuple[Patch, str]:
    """Turn the object's active action into a strip on top of its stack (Blender's Push Down): the
    action stops being active (its channels are stored) and plays as the strip."""
    obj = document.objects[object_id]
    aid = active_action_of(obj)
    if aid is None:
        live_c, live_t = _live(document, object_id)
        if not (live_c or live_t):
            raise ValueError(f"{obj.name!r} has no animation to push down")
    patch = set_active_action(document, object_id, None)
    # the action the channels went to: the active one, or the stash made for them
    target = aid or next(k for (c, k), v in patch.items() if c == "actions" and k not in document.actions)
    scratch = _apply(document, patch)
    more, name = add_strip(scratch, object_id, target)
    patch.update(more)
    return patch, name


def cross_fade(document: Document, object_id: str, to_action: str, at_s: float, duration_s: float) -> tuple[Patch, str]:
    """Cross-fade from the top strip (the active action is pushed down first) to ``to_action``: the
    new strip starts at ``at_s`` and blends in over ``duration_s`` while the one below blends out,
    lasting (repeated as needed) until the fade ends."""
    if duration_s < 0:
        raise ValueError("a cross-fade lasts ≥ 0 seconds")
    patch: Patch = {}
    doc = document
    if active_action_of(document.objects[object_id]) is not None:
        patch, _ = push_down(document, object_id)
        doc = _apply(document, patch)
    strips = list(strips_of(doc.objects[object_id]))
    if strips:
        below = strips[-1]
        action = doc.actions[below.action]
        timing = strip_timing(below, action.frame_range, doc.fps)
        end = at_s + duration_s
        repeat = max((end - below.start_s) * below.scale / timing.cycle_s, 1e-6) if timing.cycle_s > 0 else below.repeat
        strips[-1] = replace(below, repeat=repeat, blend_out_s=duration_s)
        more = set_strips(doc, object_id, strips)
        patch.update(more)
        doc = _apply(doc, more)
    more, name = add_strip(doc, object_id, to_action, start_s=at_s, blend_in_s=duration_s)
    patch.update(more)
    return patch, name


def _apply(document: Document, patch: Patch) -> Document:
    """A scratch copy of ``document`` with ``patch`` applied (for building multi-step patches)."""
    parts = {name: dict(getattr(document, name)) for name in ("objects", "curves", "rotation_tracks", "assets", "actions")}
    for (collection, key), value in patch.items():
        if value is None:
            parts[collection].pop(key, None)
        else:
            parts[collection][key] = value
    return Document.from_parts(fps=document.fps, frame_range=(document.frame_start, document.frame_end), **parts)


def forget_objects(document: Document, object_ids: set[str]) -> Patch:
    """Remove the stored action channels of objects being deleted (their live channels go with the
    objects), so no action names an object that is gone; actions left empty stay (they may be
    assigned again)."""
    patch: Patch = {}
    for aid, action in document.actions.items():
        curves = {k: c for k, c in action.stored_curves.items() if target_object_id(c.target) not in object_ids}
        tracks = {k: t for k, t in action.stored_tracks.items() if target_object_id(t.target) not in object_ids}
        if len(curves) != len(action.stored_curves) or len(tracks) != len(action.stored_tracks):
            patch[("actions", aid)] = action.with_stored(curves, tracks)
    return patch
