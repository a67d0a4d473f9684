"""Rotation-track keys in the dope sheet's key operations, alongside curve keys.

A quaternion-mode object's (or bone's) rotation is a rotation track, not curves; its keys are
selected as ``(track_id, key_id)`` pairs (``view``). The dope sheet's commands act on the selected
curve keys and track keys together, each one undo step (``gui.commands.push_patch``, which leaves
locked channels alone and says which):

- :class:`SheetTransform`: the drag, G and S (``gui.keys.transform.KeyTransform`` for the curves)
  also moves the selected track keys, with the same ``core.curves.retime`` edit applied by
  ``core.rotation.edits.retime_tracks`` (same frame snapping, same collision rule);
- :func:`delete_selected`, :func:`select_all`, :func:`copy_selected`, :func:`paste`: the
  ``gui.keys.actions`` commands of the same names, extended to track keys. Without track keys
  they are exactly those commands. A track left without keys is removed, as an emptied curve is.

Copied track keys ride with the process's key clipboard (``EditorContext.clipboard``): they are
kept beside the ``KeyClipboard`` the copy made, and pasted only while that clipboard is still the
current one (a later copy elsewhere replaces both). A paste goes onto the tracks the keys came
from, or, when objects other than the sources are selected, onto the rotation track of each
selected object in quaternion mode (made if it has none).

May import: core, ``gui.commands``, ``gui.context``, ``gui.keys``, ``gui.dope_sheet.rows``.
Imported by ``gui.dope_sheet.canvas`` and ``channels``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from animeditor.core.curves import edits as curve_edits
from animeditor.core.curves import retime
from animeditor.core.document import Document
from animeditor.core.rotation.edits import delete_track_keys, merge_track_keys, retime_tracks
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.skeleton.edits import owner_value
from animeditor.core.target import format_target, parse_target, target_object_id
from animeditor.gui.commands import SelectingCommand, drop_locked, push_patch, tell
from animeditor.gui.context import EditorContext
from animeditor.gui.dope_sheet.rows import TRACKS
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.keys import clipboard as key_clipboard
from animeditor.gui.keys.clipboard import KeyClipboard, merge_keys, paste_targets, shift_key
from animeditor.gui.keys.transform import KeyTransform

_LABELS = {"move": "Move Keys", "scale": "Scale Keys"}


def _keys(n: int) -> str:
    return f"{n} key{'s' * (n != 1)}"


def selected_track_keys(document: Document, selection) -> dict[str, list[str]]:
    """The selected keys of rotation tracks that exist, ``{track_id: [key_id, ...]}`` in time order
    (a pair whose id is a curve's is the curve's, not a track's)."""
    out: dict[str, set[str]] = {}
    for channel_id, key_id in selection.keys:
        track = document.rotation_tracks.get(channel_id)
        if track is not None and channel_id not in document.curves and key_id in track.key_ids:
            out.setdefault(channel_id, set()).add(key_id)
    return {tid: sorted(ids, key=document.rotation_tracks[tid].index_of) for tid, ids in out.items()}


def tracks_of_objects(document: Document, object_ids) -> list[str]:
    """Ids of the rotation tracks animating these objects (their bones' too), in document order."""
    wanted = set(object_ids)
    return [tid for tid, t in document.rotation_tracks.items() if target_object_id(t.target) in wanted]


# ----------------------------------------------------------------------------- transforms
class SheetTransform(KeyTransform):
    """A ``KeyTransform`` of the selected curve keys ``keys`` that also moves or scales the selected
    rotation-track keys ``track_keys`` (``{track_id: [key_id]}``) by the same edit: one undo step."""

    def __init__(self, document, stack, keys, track_keys, kind, conversion, start_pos, *, modal: bool) -> None:
        super().__init__(document, stack, keys, kind, conversion, start_pos, modal=modal)
        self.track_keys = {tid: list(ids) for tid, ids in track_keys.items() if ids}
        self.track_originals = {tid: document.rotation_tracks[tid] for tid in self.track_keys}

    def commit(self) -> bool:
        """End by applying the edit to the curves and the tracks as they were: ONE undo command."""
        if not self.running:
            return False
        self._end()  # ends the preview (the document was never touched), as KeyTransform.commit does
        patch = {("curves", cid): c for cid, c in retime.retime(self.originals, self.keys, self.edit).items()}
        patch.update({(TRACKS, tid): t for tid, t in
                      retime_tracks(self.track_originals, self.track_keys, self.edit).items()})
        before = self.stack.count()
        push_patch(self.stack, self.document, patch, _LABELS.get(self.kind, "Move Keys"))
        return self.stack.count() != before

    def is_stale(self) -> bool:
        """Whether the document's curves or tracks changed under the transform."""
        return super().is_stale() or any(self.document.rotation_tracks.get(tid) is not track
                                         for tid, track in self.track_originals.items())


def start_sheet_transform(document, stack, selection, kind: str, conversion, pos, *, modal: bool,
                          on_locked) -> KeyTransform | None:
    """A transform of the selected keys (curves and tracks) of unlocked channels, or None when no
    such key is selected; ``on_locked(channel keys)`` hears of selected keys of locked channels.
    Curve keys alone run the editors' plain ``KeyTransform``, with track keys a :class:`SheetTransform`."""
    keys = key_actions.selected_keys_by_curve(document, selection)
    tracks = selected_track_keys(document, selection)
    locked = [("curves", cid) for cid in keys if document.curves[cid].lock] + \
             [(TRACKS, tid) for tid in tracks if document.rotation_tracks[tid].lock]
    if locked:  # a locked channel's keys stay where they are (and say so)
        on_locked(locked)
        keys = {cid: ids for cid, ids in keys.items() if not document.curves[cid].lock}
        tracks = {tid: ids for tid, ids in tracks.items() if not document.rotation_tracks[tid].lock}
    if not keys and not tracks:
        return None
    if not tracks:
        return KeyTransform(document, stack, keys, kind, conversion, pos, modal=modal)
    return SheetTransform(document, stack, keys, tracks, kind, conversion, pos, modal=modal)


# ----------------------------------------------------------------------------- delete, select
class _KeysSelectingCommand(SelectingCommand):
    """``gui.commands.SelectingCommand`` whose undo and redo reselect rotation-track keys too."""

    def _select(self, keys) -> None:
        doc = self.document
        alive = [(c, k) for c, k in keys
                 if (c in doc.curves and k in doc.curves[c].key_ids)
                 or (c not in doc.curves and c in doc.rotation_tracks and k in doc.rotation_tracks[c].key_ids)]
        try:
            self.selection.select_keys(alive)
        except RuntimeError:  # the selection's window is gone
            pass


def _push_reselecting(stack, document: Document, patch: dict, text: str, selection, keys_before) -> None:
    """``push_patch(..., reselect=(selection, keys_before, ()))`` with track keys reselected too: locked
    channels left out and said, nothing pushed for a patch that changes nothing."""
    patch, _skipped = drop_locked(document, patch)
    if not patch:
        return
    command = _KeysSelectingCommand(document, patch, text, selection, keys_before, ())
    if all(command.before.get(k) is v for k, v in command.after.items()):
        return
    stack.push(command)


def delete_selected(ctx: EditorContext) -> int:
    """Delete the selected keys, curves' and tracks' (``gui.keys.actions.delete_selected_keys`` when
    no track key is selected); a channel left without keys is removed. Returns the keys deleted."""
    document, selection = ctx.document, ctx.selection
    tracks = selected_track_keys(document, selection)
    if not tracks:
        return key_actions.delete_selected_keys(ctx)
    curves = key_actions.selected_keys_by_curve(document, selection)
    patch: dict = {}
    count = 0
    deleted: list[str] = []
    for collection, chosen in (("curves", curves), (TRACKS, tracks)):
        for cid, ids in chosen.items():
            channel = getattr(document, collection)[cid]
            if channel.lock:  # push_patch says which channels were locked
                patch[(collection, cid)] = None
                continue
            count += len(ids)
            deleted.append(channel.target)
            if len(ids) == len(channel):
                patch[(collection, cid)] = None
            elif collection == "curves":
                patch[(collection, cid)] = curve_edits.delete_keys(channel, ids)
            else:
                patch[(collection, cid)] = delete_track_keys(channel, ids)
    where = key_actions.channels_phrase(document, deleted)
    before = [(cid, kid) for chosen in (curves, tracks) for cid, ids in chosen.items() for kid in ids]
    _push_reselecting(ctx.undo_stack, document, patch, f"Delete {count} Key{'s' * (count != 1)} · {where}",
                      selection, before)
    if count:
        selection.select_keys([])
        tell(ctx.undo_stack, f"Deleted {_keys(count)} on {where}")
    return count


def select_all(ctx: EditorContext, object_ids) -> None:
    """Select every key of the curves and rotation tracks of ``object_ids``."""
    document = ctx.document
    object_ids = list(object_ids)
    pairs = [(cid, kid) for cid in key_actions.curves_of_objects(document, object_ids)
             for kid in document.curves[cid].key_ids]
    pairs += [(tid, kid) for tid in tracks_of_objects(document, object_ids)
              for kid in document.rotation_tracks[tid].key_ids]
    ctx.selection.select_keys(pairs)


# ----------------------------------------------------------------------------- copy and paste
@dataclass(frozen=True, slots=True)
class TrackClip:
    """Copied keys of one rotation track; ``times`` relative to the copy's first key (any channel's)."""

    source_track_id: str
    target: str
    key_ids: tuple[str, ...]
    times: np.ndarray
    values: np.ndarray
    interp: np.ndarray


# The tracks' part of the dope sheet's last copy, with the KeyClipboard that copy made: valid while
# that clipboard is the process's.
_copied: tuple[KeyClipboard, tuple[TrackClip, ...]] | None = None


def any_selected(ctx: EditorContext) -> bool:
    """Whether any key is selected, a curve's or a track's."""
    return bool(key_actions.selected_keys_by_curve(ctx.document, ctx.selection)
                or selected_track_keys(ctx.document, ctx.selection))


def copied_count(ctx: EditorContext) -> int:
    """How many keys the key clipboard holds, curves' and tracks'."""
    clip = ctx.clipboard
    return (clip.key_count if clip is not None else 0) + sum(len(c.key_ids) for c in copied_tracks(ctx))


def copied_tracks(ctx: EditorContext) -> tuple[TrackClip, ...]:
    """The track keys the current key clipboard holds (none when it came from a copy without any)."""
    if _copied is not None and ctx.clipboard is not None and _copied[0] is ctx.clipboard:
        return _copied[1]
    return ()


def copy_selected(ctx: EditorContext) -> KeyClipboard:
    """Copy the selected keys, curves' and tracks' (``gui.keys.actions.copy_selected_keys`` when no
    track key is selected), into the process's key clipboard; says what it copied. Returns it."""
    global _copied
    document, selection = ctx.document, ctx.selection
    tracks = selected_track_keys(document, selection)
    if not tracks:
        _copied = None
        return key_actions.copy_selected_keys(ctx)
    curves = key_actions.selected_keys_by_curve(document, selection)
    track_t0 = min(float(document.rotation_tracks[tid].times[document.rotation_tracks[tid].index_of(ids[0])])
                   for tid, ids in tracks.items())
    curve_clip = key_clipboard.copy_selected_keys(document, selection)
    curve_t0 = min((float(document.curves[cid].times[document.curves[cid].index_of(ids[0])])
                    for cid, ids in curves.items()), default=track_t0)
    t0 = min(track_t0, curve_t0)
    channels = tuple(replace(ch, keys=tuple(shift_key(k, curve_t0 - t0) for k in ch.keys))
                     for ch in curve_clip.channels)
    clips = []
    for tid, track in document.rotation_tracks.items():  # document order keeps the paste deterministic
        if tid not in tracks:
            continue
        idx = np.array([track.index_of(k) for k in tracks[tid]], dtype=np.intp)
        clips.append(TrackClip(tid, track.target, tuple(track.key_ids[i] for i in idx),
                               np.asarray(track.times)[idx] - t0, np.asarray(track.values)[idx],
                               np.asarray(track.interp)[idx]))
    ctx.clipboard = KeyClipboard(channels)
    _copied = (ctx.clipboard, tuple(clips))
    n = sum(len(ids) for ids in curves.values()) + sum(len(ids) for ids in tracks.values())
    targets = [document.curves[cid].target for cid in curves] + [document.rotation_tracks[t].target for t in tracks]
    tell(ctx.undo_stack, f"Copied {_keys(n)} of {key_actions.channels_phrase(document, targets)}")
    return ctx.clipboard


def _track_paste_targets(document: Document, clips, selected_objects) -> list[tuple[str, TrackClip]]:
    """Where each copied track goes: onto its own target when no object is selected or the selected
    ones include every source object; else onto each selected quaternion-mode object's rotation."""
    selected = [o for o in selected_objects if o in document.objects]
    sources = {target_object_id(c.target) for c in clips}
    if not selected or sources <= set(selected):
        return [(c.target, c) for c in clips]
    return [(format_target(oid, "rotation_quaternion"), c) for oid in selected for c in clips
            if document.objects[oid].rotation_mode == "quaternion"]


def _quaternion_owner(document: Document, target: str) -> bool:
    try:
        return owner_value(document, parse_target(target).owner).rotation_mode == "quaternion"
    except (KeyError, ValueError):
        return False


def paste(ctx: EditorContext, time_s: float | None = None) -> int:
    """Paste the key clipboard with its first key at ``time_s`` (default: the playhead), track keys
    too (``gui.keys.actions.paste_keys`` when it holds none); one undo step; the pasted keys become
    the key selection. Returns the number of keys pasted."""
    clips = copied_tracks(ctx)
    if not clips:
        return key_actions.paste_keys(ctx, time_s)
    document, selection = ctx.document, ctx.selection
    time_s = document.time_s if time_s is None else float(time_s)
    patch: dict = {}
    pasted: list[tuple[str, str]] = []
    where: list[str] = []
    incoming: dict[str, list] = {}
    for target, channel in paste_targets(document, ctx.clipboard, selection.objects):
        if target_object_id(target) in document.objects:
            incoming.setdefault(target, []).extend(shift_key(k, time_s) for k in channel.keys)
    for target, keys in incoming.items():
        found = document.curve_for(target)
        if found is None:
            cid = document.new_id("curves", target, also_taken={k[1] for k in patch if k[0] == "curves"})
            found = (cid, curve_edits.empty_curve(target))
        cid, curve = found
        merged, ids = merge_keys(curve, keys)
        patch[("curves", cid)] = merged
        pasted += [(cid, kid) for kid in ids]
        where.append(target)
    by_target: dict[str, list[TrackClip]] = {}
    for target, clip in _track_paste_targets(document, clips, selection.objects):
        if _quaternion_owner(document, target):
            by_target.setdefault(target, []).append(clip)
    for target, group in by_target.items():
        found = next(((tid, t) for tid, t in document.rotation_tracks.items() if t.target == target), None)
        if found is None:
            owner = parse_target(target).owner
            tid = document.new_id(TRACKS, f"{owner.replace('/bones[', '_').rstrip(']')}_rotation",
                                  also_taken={k[1] for k in patch if k[0] == TRACKS})
            found = (tid, None)
        tid, track = found
        times = np.concatenate([c.times for c in group]) + time_s
        values = np.concatenate([c.values for c in group])
        interp = np.concatenate([c.interp for c in group])
        key_ids = [k for c in group for k in c.key_ids]
        if track is None:
            track = RotationTrack.from_arrays(target, [], [], np.zeros((0, 4)), [])
        merged, ids = merge_track_keys(track, times, values, interp, key_ids)
        patch[(TRACKS, tid)] = merged
        pasted += [(tid, kid) for kid in ids]
        where.append(target)
    if not pasted:
        tell(ctx.undo_stack, "Nothing pasted: the copied channels' objects are gone or not in quaternion mode "
                             "(select objects to paste onto)")
        return 0
    phrase = key_actions.channels_phrase(document, where)
    skipped = push_patch(ctx.undo_stack, document, patch, f"Paste {len(pasted)} Key{'s' * (len(pasted) != 1)} · {phrase}")
    if skipped:
        locked = {k[1] for k in skipped}
        pasted = [(c, k) for c, k in pasted if c not in locked]
    selection.select_keys(pasted)
    if pasted:
        tell(ctx.undo_stack, f"Pasted {_keys(len(pasted))} on {phrase} at frame {time_s * document.fps:g}")
    return len(pasted)


__all__ = ["SheetTransform", "TrackClip", "copied_tracks", "copy_selected", "delete_selected", "paste",
           "select_all", "selected_track_keys", "start_sheet_transform", "tracks_of_objects"]
