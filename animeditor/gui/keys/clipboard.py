"""The key clipboard: copied keys, their channels, and pasting them at another time.

Like Blender's keyframe copy buffer, the clipboard is one per process: ``gui.context.EditorContext
.clipboard`` keeps it, and the dope sheet, the curve editor and the Edit menu all copy into and
paste from it (``gui.keys.actions.copy_selected_keys`` / ``paste_keys``). This module holds what
is in it: :func:`copy_selected_keys` makes a :class:`KeyClipboard` of the selected keys. Copied
key times are stored relative to the earliest copied key, so pasting at the playhead puts that key
on the playhead and keeps the spacing.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.curves.edits import TIME_EPSILON_S
from animeditor.core.target import format_target, parse_target


@dataclass(frozen=True, slots=True)
class ClipboardChannel:
    """Keys copied from one curve; key and handle times are relative to the clipboard's first key."""

    source_curve_id: str
    target: str
    keys: tuple[Key, ...]


@dataclass(frozen=True, slots=True)
class KeyClipboard:
    """Copied keys grouped by the channel they came from (empty when nothing was selected)."""

    channels: tuple[ClipboardChannel, ...] = ()

    @property
    def key_count(self) -> int:
        return sum(len(c.keys) for c in self.channels)

    def __bool__(self) -> bool:
        return self.key_count > 0

    def source_objects(self) -> set[str]:
        """Ids of the objects the keys were copied from."""
        return {parse_target(c.target).object_id for c in self.channels}


def shift_key(key: Key, dt_s: float) -> Key:
    """``key`` with its time and handle times moved by ``dt_s``."""
    hl = None if key.handle_left is None else (key.handle_left[0] + dt_s, key.handle_left[1])
    hr = None if key.handle_right is None else (key.handle_right[0] + dt_s, key.handle_right[1])
    return replace(key, time_s=key.time_s + dt_s, handle_left=hl, handle_right=hr)


def copy_selected_keys(document: Document, selection) -> KeyClipboard:
    """Copy the selected keys (``selection.keys`` pairs of existing curves) into a new clipboard."""
    by_curve: dict[str, list[int]] = {}
    for curve_id, key_id in selection.keys:
        curve = document.curves.get(curve_id)
        if curve is not None and key_id in curve.key_ids:
            by_curve.setdefault(curve_id, []).append(curve.index_of(key_id))
    if not by_curve:
        return KeyClipboard()
    t0 = min(float(document.curves[cid].times[i]) for cid, idx in by_curve.items() for i in idx)
    channels = []
    for curve_id in document.curves:  # document order keeps the paste deterministic
        if curve_id not in by_curve:
            continue
        curve = document.curves[curve_id]
        keys = tuple(shift_key(curve.key(i), -t0) for i in sorted(by_curve[curve_id]))
        channels.append(ClipboardChannel(curve_id, curve.target, keys))
    return KeyClipboard(tuple(channels))


def paste_targets(document: Document, clipboard: KeyClipboard, selected_objects) -> list[tuple[str, ClipboardChannel]]:
    """Where each clipboard channel goes: ``(target, channel)`` pairs.

    Onto the channels the keys came from when no object is selected or the selected objects include
    every source object; otherwise onto the same property of each selected object that has it.
    """
    selected = [o for o in selected_objects if o in document.objects]
    if not selected or clipboard.source_objects() <= set(selected):
        return [(c.target, c) for c in clipboard.channels]
    out = []
    for object_id in selected:
        obj = document.objects[object_id]
        for channel in clipboard.channels:
            t = parse_target(channel.target)
            if t.property not in obj.animatable():
                continue
            try:
                obj.component_index(t.property, t.component)
            except ValueError:
                continue
            out.append((format_target(object_id, t.property, t.component), channel))
    return out


def merge_keys(curve: Curve, keys: list[Key]) -> tuple[Curve, list[str]]:
    """Insert many keys with one rebuild: a key at an existing key's time (within TIME_EPSILON_S)
    replaces it and takes its id, as ``edits.insert_key`` does; of two inserted keys on one time the
    later wins. Returns the new curve and the ids the inserted keys ended up with."""
    rows = curve.keys()
    times = np.asarray(curve.times)
    taken = set(curve.key_ids)
    ids: list[str] = []
    previous: int | None = None   # row of the last key added here (keys arrive sorted by time)
    for key in sorted(keys, key=lambda k: k.time_s):
        hit = _index_at(times, key.time_s)
        if hit is None and previous is not None and abs(rows[previous].time_s - key.time_s) <= TIME_EPSILON_S:
            hit = previous
        if hit is not None:
            rows[hit] = replace(key, id=rows[hit].id, time_s=rows[hit].time_s)
            ids.append(rows[hit].id)
            continue
        kid = key.id
        if kid in taken:
            i = len(taken)
            while f"k{i}" in taken:
                i += 1
            kid = f"k{i}"
        taken.add(kid)
        rows.append(replace(key, id=kid))
        previous = len(rows) - 1
        ids.append(kid)
    merged = Curve.from_keys(curve.target, rows, **curve.settings())
    return merged, list(dict.fromkeys(ids))


def _index_at(times: np.ndarray, time_s: float) -> int | None:
    j = int(np.searchsorted(times, time_s))
    for i in (j - 1, j):
        if 0 <= i < len(times) and abs(float(times[i]) - time_s) <= TIME_EPSILON_S:
            return i
    return None


__all__ = ["ClipboardChannel", "KeyClipboard", "copy_selected_keys", "merge_keys", "paste_targets",
           "shift_key"]
