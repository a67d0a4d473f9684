"""Key ▸ Euler Filter: make the selected objects' keyed Euler rotations continuous, one undo step.

``core.rotation.euler_filter.filter_euler`` works on key triples (n, 3). The three ``rotation_euler``
curves of an object need not share key times, so the triples are taken at the union of their key
times (a channel without a key there contributes its evaluated value) and each channel's own keys
get the filtered values back; a channel that is not animated contributes its rest value.

A bone is filtered like an object: pass its owner path, ``"<armature>/bones[<bone>]"``
(``selection_owners`` gives the selected bones', else the selected objects').
"""

from __future__ import annotations

from typing import Iterable

import numpy as np

from animeditor.core.rotation.euler_filter import filter_euler
from animeditor.core.skeleton.edits import owner_exists, owner_value
from animeditor.core.target import format_target
from animeditor.gui.commands import push_patch
from animeditor.gui.context import EditorContext


def selection_owners(ctx: EditorContext) -> list[str]:
    """What the Euler filter works on: the selected bones, else the selected objects, else every
    object and every animated bone."""
    sel, document = ctx.selection, ctx.document
    if sel.bones:
        return [f"{a}/bones[{b}]" for a, b in sel.bones]
    if sel.objects:
        return list(sel.objects)
    from animeditor.core.target import parse_target

    bones = dict.fromkeys(parse_target(c.target).owner for c in document.curves.values()
                          if parse_target(c.target).bone is not None)
    return list(document.objects) + list(bones)


def euler_filter_objects(ctx: EditorContext, object_ids: Iterable[str]) -> int:
    """Filter the Euler rotation curves of these objects (or bones, by owner path); returns how many
    curves changed."""
    document, stack = ctx.document, ctx.undo_stack
    patch = {}
    for oid in object_ids:
        obj = owner_value(document, oid) if owner_exists(document, oid) else None
        if obj is None or obj.rotation_mode == "quaternion":
            continue
        channels = {}
        for c in range(3):
            found = document.curve_for(format_target(oid, "rotation_euler", c))
            if found is not None and len(found[1]) > 0:
                channels[c] = found
        if not channels:
            continue
        times = np.unique(np.concatenate([curve.times for _, curve in channels.values()]))
        n = len(times)
        rest = obj.value("rotation_euler")
        angles = np.empty((n, 3))
        left = np.empty((n, 3, 2))
        right = np.empty((n, 3, 2))
        for c in range(3):
            if c in channels:
                curve = channels[c][1]
                angles[:, c] = curve.sample(times, fps=document.fps)
            else:
                angles[:, c] = rest[c]
            # Placeholders where a channel has no key: their results are not written back.
            left[:, c] = np.stack([times, angles[:, c]], axis=1)
            right[:, c] = left[:, c]
            if c in channels:
                idx = np.searchsorted(times, curve.times)
                left[idx, c] = curve.handle_left
                right[idx, c] = curve.handle_right
        result = filter_euler(angles, obj.rotation_mode, left, right)
        for c, (cid, curve) in channels.items():
            idx = np.searchsorted(times, curve.times)
            new = curve.replace(values=result.angles[idx, c], handle_left=result.handles_left[idx, c],
                                handle_right=result.handles_right[idx, c])
            if new != curve:
                patch[("curves", cid)] = new
    push_patch(stack, document, patch, "Euler Filter")
    return len(patch)
