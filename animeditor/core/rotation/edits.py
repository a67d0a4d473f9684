"""Reading and setting an object's orientation at a time, in whatever rotation mode it has.

The rotation inspector edits one orientation through three views (Euler angles, matrix, quaternion);
these pure functions turn "the orientation at time t should be q" into the patch that says so in the
object's own rotation mode, as typing into a property field would:

- Euler modes: the three ``rotation_euler`` components; an animated component (a curve drives it)
  gets a key at t (an existing key there just changes value), the others change their rest value.
  Angles converted from a quaternion are chosen, among the equivalent triples (±2π, the flipped
  triple), nearest the current ones, so an edit never makes the curves jump by a turn.
- ``"quaternion"``: the rotation track's key at t (inserted if none is there), else the
  ``rotation_quaternion`` rest value (or its component curves); the sign is chosen on the current
  orientation's hemisphere (q and −q are the same rotation).

``object_id`` may also name a bone, ``"<armature>/bones[<bone>]"`` (an *owner*, see
``core.skeleton.edits``): a bone's rotation is read and keyed the same way.

Locked channels (``core.channel_flags``) are never changed: each patch function leaves them out and,
given a ``skipped`` list, appends their channel keys to it, so the editor can say which were locked.

Key edits of one rotation track, as the dope sheet makes them on curve keys (pure: each returns a new
track, the track itself when nothing changes): :func:`delete_track_keys`, :func:`retime_track_keys`
(a ``core.curves.retime`` ``Move`` or ``Scale`` in time, with the curves' frame rules and collision
rule: the moved key wins, of two moved keys the later), :func:`retime_tracks` (many tracks, as
``retime.retime``) and :func:`merge_track_keys` (paste: a key on an existing key's time replaces it
and takes its id). Keys stay sorted with unique times; a key's quaternion and interpolation move
with it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.channel_flags import skip_locked
from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document, Patch
from animeditor.core.curves import retime as curve_retime
from animeditor.core.curves.edits import TIME_EPSILON_S, empty_curve, insert_value, set_values
from animeditor.core.rotation.euler import quat_from_euler, quat_to_euler
from animeditor.core.rotation.euler_filter import filter_euler
from animeditor.core.rotation.conversion import orientations
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
from animeditor.core.scene_object import with_property
from animeditor.core.skeleton.edits import owner_curves, owner_patch_value, owner_tracks, owner_value, with_owner_value
from animeditor.core.target import format_target, parse_target


def _component_value(document: Document, object_id: str, prop: str, component: int, time_s: float) -> float:
    found = document.curve_for(format_target(object_id, prop, component))
    if found is not None and len(found[1]):
        return float(found[1].sample(np.array([time_s]), fps=document.fps)[0])
    return float(owner_value(document, object_id).value(prop)[component])


def euler_angles_at(document: Document, object_id: str, time_s: float) -> np.ndarray:
    """The object's ``rotation_euler`` (3,) radians at ``time_s`` (curves where animated, else rest)."""
    return np.array([_component_value(document, object_id, "rotation_euler", c, time_s) for c in range(3)])


def orientation_at(document: Document, object_id: str, time_s: float) -> np.ndarray:
    """The object's keyed local rotation at ``time_s``: (4,) unit quaternion (w, x, y, z).

    Pose modifiers (follow path) are not applied: this is the rotation the object's own properties give.
    """
    return orientations(document, object_id, np.array([float(time_s)]))[0]


def rotation_track_of(document: Document, object_id: str) -> tuple[str, RotationTrack] | None:
    """(id, track) of the rotation track driving the object's quaternion, or None."""
    target = format_target(object_id, "rotation_quaternion")
    for tid, track in owner_tracks(document, object_id).items():
        if track.target == target:
            return tid, track
    return None


def quaternion_at(document: Document, object_id: str, time_s: float) -> np.ndarray:
    """The quaternion as stored (4,): the track's unit value, else the rest/curve components (any norm)."""
    found = rotation_track_of(document, object_id)
    if found is not None and len(found[1]):
        return found[1].sample(np.array([float(time_s)]))[0]
    return np.array([_component_value(document, object_id, "rotation_quaternion", c, time_s) for c in range(4)])


def nearest_euler(angles, reference, order: str) -> np.ndarray:
    """The triple equivalent to ``angles`` (3,) (same rotation) nearest ``reference`` (3,), in radians."""
    pair = np.stack([np.asarray(reference, dtype=np.float64), np.asarray(angles, dtype=np.float64)])
    return np.array(filter_euler(pair, order).angles[1])


def _key_component(document: Document, object_id: str, prop: str, values: dict[int, float],
                   time_s: float, patch: Patch) -> None:
    obj = owner_patch_value(document, object_id, patch)
    rest = list(obj.value(prop))
    for component, value in values.items():
        found = document.curve_for(format_target(object_id, prop, component))
        if found is None or not len(found[1]):
            rest[component] = float(value)
            continue
        curve_id, curve = found
        patch[("curves", curve_id)] = _key_curve(curve, time_s, float(value))
    if tuple(rest) != tuple(obj.value(prop)):
        with_owner_value(document, object_id, with_property(obj, prop, rest), patch)


def _key_curve(curve: Curve, time_s: float, value: float) -> Curve:
    near = np.flatnonzero(np.abs(curve.times - time_s) <= TIME_EPSILON_S)
    if near.size:
        return set_values(curve, [curve.key_ids[int(near[0])]], [value])
    return insert_value(curve, time_s, value)


def _unlocked(document: Document, patch: Patch, skipped: list | None) -> Patch:
    """``patch`` without changes to locked channels (``core.channel_flags``); those go to ``skipped``."""
    kept, locked = skip_locked(document, patch)
    if skipped is not None:
        skipped.extend(locked)
    return kept


def set_euler_patch(document: Document, object_id: str, angles, time_s: float, skipped: list | None = None) -> Patch:
    """Patch setting the Euler angles (3,) radians, in the object's (Euler) rotation mode, at ``time_s``.

    Locked channels are left as they are; their keys (``("curves", id)``) are appended to ``skipped``."""
    obj = owner_value(document, object_id)
    if obj.rotation_mode == "quaternion":
        raise ValueError(f"object {object_id!r} is in quaternion mode; expected an Euler rotation mode "
                         "(use set_orientation_patch)")
    a = np.asarray(angles, dtype=np.float64).reshape(3)
    patch: Patch = {}
    _key_component(document, object_id, "rotation_euler", {c: float(a[c]) for c in range(3)}, time_s, patch)
    return _unlocked(document, patch, skipped)


def _track_with_key(track: RotationTrack, time_s: float, q: np.ndarray) -> RotationTrack:
    times, values, interp, ids = list(track.times), [tuple(v) for v in track.values], list(track.interp), \
        list(track.key_ids)
    near = [i for i, t in enumerate(times) if abs(t - time_s) <= TIME_EPSILON_S]
    if near:
        values[near[0]] = tuple(q)
    else:
        i = int(np.searchsorted(track.times, time_s))
        n, taken = len(ids), set(ids)
        while f"k{n}" in taken:
            n += 1
        code = int(interp[i - 1]) if i > 0 else ROTATION_INTERP_CODE["slerp"]
        times.insert(i, float(time_s))
        values.insert(i, tuple(q))
        interp.insert(i, code)
        ids.insert(i, f"k{n}")
    return RotationTrack.from_arrays(track.target, ids, times, values, interp, **track.settings())


def set_quaternion_patch(document: Document, object_id: str, q, time_s: float, skipped: list | None = None) -> Patch:
    """Patch setting the quaternion (4,) of a quaternion-mode object at ``time_s`` (see module docstring).

    With a rotation track the key at ``time_s`` is set (inserted if none is there; the track stores
    it normalised); without one the components are written as given, any norm, as the property
    fields do (evaluation normalises). Locked channels are left alone and listed in ``skipped``.
    """
    obj = owner_value(document, object_id)
    if obj.rotation_mode != "quaternion":
        raise ValueError(f"object {object_id!r} is in rotation mode {obj.rotation_mode!r}; expected 'quaternion' "
                         "(use set_orientation_patch)")
    q = quat.as_quaternions(q).reshape(4)
    current = quaternion_at(document, object_id, time_s)
    if float(quat.dot(q, current)) < 0.0:
        q = -q
    found = rotation_track_of(document, object_id)
    if found is not None and len(found[1]):
        return _unlocked(document, {("rotation_tracks", found[0]): _track_with_key(found[1], float(time_s), q)},
                         skipped)
    patch: Patch = {}
    _key_component(document, object_id, "rotation_quaternion", {c: float(q[c]) for c in range(4)}, time_s, patch)
    return _unlocked(document, patch, skipped)


def set_orientation_patch(document: Document, object_id: str, q, time_s: float, skipped: list | None = None) -> Patch:
    """Patch making the object's orientation at ``time_s`` the rotation of q (4,), in its own mode.

    Euler modes get the equivalent triple nearest their current angles; quaternion mode the unit q.
    Locked channels are left alone and listed in ``skipped``.
    """
    obj = owner_value(document, object_id)
    q = quat.normalize(quat.as_quaternions(q).reshape(4))
    if obj.rotation_mode == "quaternion":
        return set_quaternion_patch(document, object_id, q, time_s, skipped)
    current = euler_angles_at(document, object_id, time_s)
    angles = nearest_euler(quat_to_euler(q, obj.rotation_mode), current, obj.rotation_mode)
    # Keep the current triple when it already is this rotation (no churn from rounding).
    if float(quat.angle_between(quat_from_euler(current, obj.rotation_mode), q)) < 1e-12:
        angles = current
    return set_euler_patch(document, object_id, angles, time_s, skipped)


def insert_rotation_keys_patch(document: Document, object_id: str, time_s: float, skipped: list | None = None) -> Patch:
    """Patch keying the object's rotation at ``time_s`` with its value there, in its rotation mode.

    Euler modes key all three ``rotation_euler`` curves (creating missing ones, named after their
    targets as the editor's Insert Key does); quaternion mode keys the rotation track (creating one,
    with slerp keys, if the object has none). Locked channels are left alone and listed in ``skipped``.
    """
    obj = owner_value(document, object_id)
    t = float(time_s)
    patch: Patch = {}
    if obj.rotation_mode == "quaternion":
        q = orientation_at(document, object_id, t)
        found = rotation_track_of(document, object_id)
        if found is not None:
            patch[("rotation_tracks", found[0])] = _track_with_key(found[1], t, q) if len(found[1]) else \
                RotationTrack.from_arrays(found[1].target, ["k0"], [t], [q], [ROTATION_INTERP_CODE["slerp"]])
        else:
            tid = document.new_id("rotation_tracks", f"{object_id}_rotation")
            patch[("rotation_tracks", tid)] = RotationTrack.from_arrays(
                format_target(object_id, "rotation_quaternion"), ["k0"], [t], [q], [ROTATION_INTERP_CODE["slerp"]])
        return _unlocked(document, patch, skipped)
    angles = euler_angles_at(document, object_id, t)
    for c in range(3):
        target = format_target(object_id, "rotation_euler", c)
        found = document.curve_for(target)
        if found is None:
            patch[("curves", document.new_id("curves", target))] = insert_value(empty_curve(target), t, angles[c])
        else:
            patch[("curves", found[0])] = _key_curve(found[1], t, float(angles[c]))
    return _unlocked(document, patch, skipped)


def rotation_key_times(document: Document, object_id: str) -> np.ndarray:
    """Sorted key times (k,) seconds of the object's rotation animation in its current mode.

    Euler modes: the union of the ``rotation_euler`` curves' key times; quaternion mode: the rotation
    track's key times (or the ``rotation_quaternion`` curves').
    """
    obj = owner_value(document, object_id)
    prop = "rotation_quaternion" if obj.rotation_mode == "quaternion" else "rotation_euler"
    times = [c.times for c in owner_curves(document, object_id).values() if parse_target(c.target).property == prop]
    if prop == "rotation_quaternion":
        found = rotation_track_of(document, object_id)
        if found is not None:
            times.append(found[1].times)
    return np.unique(np.concatenate(times)) if times else np.zeros(0)


def keys_around(document: Document, object_id: str, time_s: float):
    """The two rotation keys around ``time_s`` and their neighbours, as orientations, or None.

    Returns (t0, t1, q0, q1, q_before, q_after): the last key at or before ``time_s`` and the next one
    (the last two keys from the end on), their orientations (4,), and the orientations of the keys
    before t0 and after t1 (None where there is none). None when the object has fewer than two keys.
    """
    times = rotation_key_times(document, object_id)
    if len(times) < 2:
        return None
    i = int(np.clip(np.searchsorted(times, float(time_s) + TIME_EPSILON_S, side="right") - 1, 0, len(times) - 2))
    wanted = times[max(i - 1, 0): i + 3]
    q = orientations(document, object_id, wanted)
    first = 1 if i > 0 else 0
    q0, q1 = q[first], q[first + 1]
    before = q[0] if i > 0 else None
    after = q[first + 2] if first + 2 < len(q) else None
    return float(times[i]), float(times[i + 1]), q0, q1, before, after


# ----------------------------------------------------------------------------- key edits of one track
def _track_key_indices(track: RotationTrack, key_ids) -> np.ndarray:
    """Row indices of ``key_ids`` (ids not in the track are ignored), sorted, unique."""
    index = {kid: i for i, kid in enumerate(track.key_ids)}
    return np.unique(np.array([index[k] for k in key_ids if k in index], dtype=np.intp))


def _with_rows(track: RotationTrack, key_ids, times, values, interp) -> RotationTrack:
    """``track`` with these key columns, the stored quaternions kept bit for bit (``from_arrays``
    would normalise them again: an ulp of drift per edit); times must increase strictly, ids differ."""
    times = np.array(times, dtype=np.float64).reshape(-1)
    n = times.shape[0]
    values = np.array(values, dtype=np.float64).reshape(n, 4)
    interp = np.array(interp, dtype=np.int8).reshape(n)
    key_ids = tuple(key_ids)
    if len(key_ids) != n or len(set(key_ids)) != n:
        raise ValueError(f"rotation track {track.target!r}: expected {n} unique key ids")
    if n > 1 and not np.all(np.diff(times) > 0):
        raise ValueError(f"rotation track {track.target!r}: key times must be strictly increasing")
    for a in (times, values, interp):
        a.setflags(write=False)
    return dataclasses.replace(track, key_ids=key_ids, times=times, values=values, interp=interp)


def _track_rows(track: RotationTrack, order: np.ndarray, times: np.ndarray | None = None) -> RotationTrack:
    """The track made of rows ``order`` of ``track`` (``times`` replacing its times first)."""
    times = np.asarray(track.times if times is None else times)
    return _with_rows(track, [track.key_ids[i] for i in order], times[order], np.asarray(track.values)[order],
                      np.asarray(track.interp)[order])


def delete_track_keys(track: RotationTrack, key_ids) -> RotationTrack:
    """``track`` without the keys ``key_ids`` (ids it does not have are ignored)."""
    gone = _track_key_indices(track, key_ids)
    if not gone.size:
        return track
    keep = np.ones(len(track), dtype=bool)
    keep[gone] = False
    return _track_rows(track, np.flatnonzero(keep))


def retime_track_keys(track: RotationTrack, key_ids, edit: "curve_retime.Retime") -> RotationTrack:
    """``track`` with the keys ``key_ids`` moved in time by a ``core.curves.retime`` edit, as the curve
    keys of the same edit move: a ``Move`` by whole frames lands keys that were on frames exactly on
    frames, a ``Scale`` with ``snap_fps`` puts each scaled key on its nearest frame (``map_times``).
    Keys re-sort when they pass others; keys meeting on one time (within ``TIME_EPSILON_S``) merge,
    the moved key winning over an unmoved one and the later of two moved ones (``core.curves.edits``'
    rule). A value part of the edit (``dvalue``, ``value_factor``) has nothing to act on here."""
    idx = _track_key_indices(track, key_ids)
    if not idx.size or edit.is_identity:
        return track
    times = np.array(track.times)
    new = np.array(edit.map_times(times[idx]), dtype=np.float64).reshape(idx.shape)
    if isinstance(edit, curve_retime.Move) and edit.fps is not None and edit.dt_s != 0.0 \
            and curve_retime.is_whole_frames(edit.dt_s, edit.fps):
        frames = new * edit.fps
        whole = np.round(frames)
        near = np.abs(frames - whole) < 1e-6
        new[near] = whole[near] / edit.fps
    times[idx] = new
    if not np.all(np.isfinite(times)):
        raise ValueError(f"rotation track {track.target!r}: the edit moves keys to non-finite times")
    if np.array_equal(times, track.times):
        return track
    moved = np.zeros(len(track), dtype=np.int8)
    moved[idx] = 1
    order = np.lexsort((moved, times))  # by time; at one time the unmoved first, the moved last
    if len(order) > 1:
        keep = np.ones(len(order), dtype=bool)
        keep[:-1] = np.abs(np.diff(times[order])) > TIME_EPSILON_S  # the last of each equal-time run
        order = order[keep]
    return _track_rows(track, order, times)


def retime_tracks(tracks, keys, edit: "curve_retime.Retime") -> dict[str, RotationTrack]:
    """``{track_id: new track}`` for the tracks in ``keys`` (``{track_id: key ids}``) with ``edit``
    applied to those keys (:func:`retime_track_keys`); tracks the edit leaves as they were are left out."""
    out = {}
    for tid, ids in keys.items():
        ids = list(ids)
        if ids:
            moved = retime_track_keys(tracks[tid], ids, edit)
            if moved is not tracks[tid]:
                out[tid] = moved
    return out


def merge_track_keys(track: RotationTrack, times, values, interp, key_ids=None) -> tuple[RotationTrack, list[str]]:
    """Insert keys (``times`` (m,) seconds, ``values`` (m, 4) quaternions, ``interp`` (m,) codes,
    ``key_ids`` their wished ids) with one rebuild: a key at an existing key's time (within
    ``TIME_EPSILON_S``) replaces that key's quaternion and interpolation and takes its id, a wished id
    already taken becomes a fresh ``k<n>``; of two inserted keys on one time the later wins. Returns
    the new track and the ids the inserted keys ended up with (in time order, each once)."""
    times = np.asarray(times, dtype=np.float64).reshape(-1)
    m = times.shape[0]
    values = np.asarray(values, dtype=np.float64).reshape(m, 4)
    norms = np.linalg.norm(values, axis=1)
    if np.any(norms < 1e-12) or not np.all(np.isfinite(values)) or not np.all(np.isfinite(times)):
        raise ValueError(f"rotation track {track.target!r}: every key needs a finite time and a finite non-zero "
                         "quaternion")
    values = np.where(np.abs(norms - 1.0)[:, None] > 0.0, values / norms[:, None], values)  # unit ones as they are
    interp = np.asarray(interp, dtype=np.int64).reshape(m)
    if np.any((interp < 0) | (interp >= len(ROTATION_INTERP_CODE))):
        raise ValueError(f"rotation track {track.target!r}: interpolation codes must be 0..{len(ROTATION_INTERP_CODE) - 1}")
    wished = [f"k{i}" for i in range(m)] if key_ids is None else list(key_ids)
    if len(wished) != m:
        raise ValueError(f"rotation track {track.target!r}: {m} keys to insert but {len(wished)} key ids")
    rows_t = list(np.asarray(track.times, dtype=np.float64))
    rows_v = [np.asarray(v) for v in track.values]
    rows_i = [int(c) for c in track.interp]
    rows_id = list(track.key_ids)
    taken = set(rows_id)
    ids: list[str] = []
    previous: int | None = None  # row of the last key added here (keys arrive sorted by time)
    for j in np.argsort(times, kind="stable"):
        t = float(times[j])
        k = int(np.searchsorted(track.times, t))
        hit = next((i for i in (k - 1, k) if 0 <= i < len(track) and abs(float(track.times[i]) - t) <= TIME_EPSILON_S),
                   None)
        if hit is None and previous is not None and abs(rows_t[previous] - t) <= TIME_EPSILON_S:
            hit = previous
        if hit is not None:
            rows_v[hit], rows_i[hit] = values[j], int(interp[j])
            ids.append(rows_id[hit])
            continue
        kid = wished[j]
        if kid in taken:
            n = len(taken)
            while f"k{n}" in taken:
                n += 1
            kid = f"k{n}"
        taken.add(kid)
        rows_t.append(t)
        rows_v.append(values[j])
        rows_i.append(int(interp[j]))
        rows_id.append(kid)
        previous = len(rows_t) - 1
        ids.append(kid)
    order = np.argsort(np.array(rows_t), kind="stable")
    merged = _with_rows(track, [rows_id[i] for i in order], np.array(rows_t)[order],
                        np.array(rows_v).reshape(-1, 4)[order], np.array(rows_i)[order])
    return merged, list(dict.fromkeys(ids))


__all__ = ["delete_track_keys", "euler_angles_at", "merge_track_keys", "retime_track_keys", "retime_tracks", "keys_around", "rotation_key_times", "insert_rotation_keys_patch", "nearest_euler",
           "orientation_at", "quaternion_at",
           "rotation_track_of", "set_euler_patch", "set_orientation_patch", "set_quaternion_patch"]
