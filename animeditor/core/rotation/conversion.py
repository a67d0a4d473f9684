"""Converting an object's rotation animation between rotation modes.

Euler order ↔ another order ↔ quaternion: the object's orientation at its existing key times is
re-expressed in the new mode (Euler angles made continuous by the Euler filter, quaternions
hemisphere-aligned so consecutive keys are on the shorter arc) and keyed there; keys are added only
where the converted animation would otherwise deviate from the original orientation by more than a
tolerance (0.1° by default), found by adaptive refinement over every half frame and the key gaps
(:func:`adaptive_key_times`, a reusable refinement). The report says how many keys it made, how many
it added and the largest error. ``bake=True`` keys every frame instead (the old behaviour: exact at
frames, linear Euler keys / slerp between them).

``object_id`` may also name a bone, ``"<armature>/bones[<bone>]"`` (an owner, see ``core.skeleton.edits``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document, Patch, unique_name
from animeditor.core.rotation.euler import quat_from_euler, quat_to_euler
from animeditor.core.rotation.euler_filter import filter_euler
from animeditor.core.properties import ROTATION_MODES
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
from animeditor.core.skeleton.edits import owner_curves, owner_tracks, owner_value, with_owner_value
from animeditor.core.target import parse_target
from animeditor.core import vocabulary as V

_ROTATION_PROPERTIES = ("rotation_euler", "rotation_quaternion")


DEFAULT_TOLERANCE_RAD = math.radians(0.1)


@dataclass(frozen=True, slots=True)
class ConversionReport:
    """What a conversion did: modes, the keys it made (``frames``: how many times are keyed; ``added``:
    how many of them are not key times of the original), the largest orientation error (radians) measured
    at every half frame and around every key, and whether it baked every frame."""

    object_id: str
    from_mode: str
    to_mode: str
    frames: int
    max_error_rad: float
    added: int = 0
    baked: bool = False

    @property
    def keys(self) -> int:
        """How many times the converted rotation is keyed at (per channel)."""
        return self.frames

    def __str__(self) -> str:
        how = "every frame baked" if self.baked else f"{self.added} added"
        return (f"{self.object_id}: rotation {self.from_mode} → {self.to_mode}, {self.frames} keys ({how}), "
                f"largest orientation error {self.max_error_rad:.2e} rad ({math.degrees(self.max_error_rad):.2e}°)")


def adaptive_key_times(key_times, sample_times, error_at, tolerance: float, max_rounds: int = 64) -> np.ndarray:
    """Key times making ``error_at(keys, sample_times)`` at most ``tolerance`` everywhere, adding as few as it can.

    ``key_times`` (k,) sorted: the times kept; ``sample_times`` (m,) sorted: where the error is measured
    (candidates for new keys); ``error_at(keys, samples) -> (m,)``: the error of the animation keyed at
    ``keys``. Each round adds, in every stretch between consecutive keys (and before the first / after
    the last) whose worst sample is over ``tolerance``, a key at that worst sample: the adaptive
    refinement a sampled export does, vectorised over stretches. Returns the sorted key times.
    """
    keys = np.unique(np.asarray(key_times, dtype=np.float64))
    samples = np.asarray(sample_times, dtype=np.float64)
    for _ in range(max_rounds):
        error = np.asarray(error_at(keys, samples), dtype=np.float64)
        bad = error > tolerance
        if not bad.any():
            break
        stretch = np.searchsorted(keys, samples)  # which stretch each sample lies in
        order = np.lexsort((-error, stretch))      # worst sample first within each stretch
        first = np.ones(len(order), dtype=bool)
        first[1:] = stretch[order][1:] != stretch[order][:-1]
        worst = order[first]
        new = samples[worst[bad[worst]]]
        new = new[np.min(np.abs(new[:, None] - keys[None, :]), axis=1, initial=np.inf) > 1e-9] if len(keys) else new
        if not len(new):
            break
        keys = np.unique(np.concatenate([keys, new]))
    return keys


def rotation_curves(document: Document, object_id: str) -> dict[str, object]:
    """The curves and tracks animating ``object_id``'s rotation, by id."""
    out: dict[str, object] = {}
    for cid, c in owner_curves(document, object_id).items():
        if parse_target(c.target).property in _ROTATION_PROPERTIES:
            out[cid] = c
    out.update(owner_tracks(document, object_id))
    return out


def orientations(document: Document, object_id: str, times_s: np.ndarray) -> np.ndarray:
    """The object's local rotation at ``times_s`` ((m,) seconds). Returns (m, 4) unit quaternions."""
    obj = owner_value(document, object_id)
    if obj.rotation_mode == "quaternion":
        tracks = list(owner_tracks(document, object_id).values())
        if tracks:
            return tracks[0].sample(times_s)
        q = np.tile(np.array(obj.value("rotation_quaternion"), dtype=np.float64), (len(times_s), 1))
        for c in owner_curves(document, object_id).values():
            t = parse_target(c.target)
            if t.property == "rotation_quaternion":
                q[:, obj.component_index(t.property, t.component)] = c.sample(times_s, fps=document.fps)
        return quat.normalize(q)
    angles = np.tile(np.array(obj.value("rotation_euler"), dtype=np.float64), (len(times_s), 1))
    for c in owner_curves(document, object_id).values():
        t = parse_target(c.target)
        if t.property == "rotation_euler":
            angles[:, obj.component_index(t.property, t.component)] = c.sample(times_s, fps=document.fps)
    return quat_from_euler(angles, obj.rotation_mode)


def _frames(document: Document, animation: dict) -> np.ndarray:
    first, last = document.frame_start, document.frame_end
    for item in animation.values():
        if len(item.times):
            first = min(first, math.floor(item.times[0] * document.fps + 1e-9))
            last = max(last, math.ceil(item.times[-1] * document.fps - 1e-9))
    return np.arange(first, last + 1, dtype=np.float64)


def _sample_times(document: Document, animation: dict, key_times: np.ndarray) -> np.ndarray:
    """Every half frame of the range ``_frames`` covers, and a quarter of the way into each key gap."""
    frames = _frames(document, animation)
    half = np.arange(frames[0] * 2, frames[-1] * 2 + 1) / (2.0 * document.fps)
    quarters = [key_times[:-1] + f * np.diff(key_times) for f in (0.25, 0.75)] if len(key_times) > 1 else []
    return np.unique(np.concatenate([half, key_times] + quarters))


def _build(document: Document, object_id: str, to_mode: str, times: np.ndarray, q: np.ndarray, ids, flags: dict,
           taken: set, bake: bool):
    """The converted channels keyed at ``times`` with orientations ``q``: [(collection, id, value)], and
    the orientation they give at ``sample`` times (a function)."""
    if to_mode == "quaternion":
        track = RotationTrack.from_arrays(f"{object_id}/rotation_quaternion", ids, times, q,
                                          np.full(len(times), ROTATION_INTERP_CODE["slerp"], dtype=np.int8), **flags)
        return [("rotation_tracks", document.new_id("rotation_tracks", f"{object_id}_rotation"), track)], track.sample
    angles = filter_euler(quat_to_euler(q, to_mode), to_mode).angles
    interp = np.full(len(times), V.LINEAR if bake else V.BEZIER, dtype=np.int8)
    out, names = [], set(taken)
    for axis in range(3):
        cid = unique_name(f"{object_id}_rot{'xyz'[axis]}", names)
        names.add(cid)
        out.append(("curves", cid, Curve.from_arrays(f"{object_id}/rotation_euler[{axis}]", key_ids=ids, times=times,
                                                     values=angles[:, axis], interp=interp, **flags)))
    curves = [c for _, _, c in out]

    def sample(t):
        return quat_from_euler(np.stack([c.sample(t, fps=document.fps) for c in curves], axis=1), to_mode)

    return out, sample


def convert_rotation_mode(document: Document, object_id: str, to_mode: str, *, bake: bool = False,
                          tolerance_rad: float = DEFAULT_TOLERANCE_RAD) -> tuple[Patch, ConversionReport]:
    """The patch that switches ``object_id`` to ``to_mode`` keeping its orientation.

    By default the original key times are converted (the orientation there, re-expressed in the new mode)
    and keys are added only where the converted animation would deviate from the original orientation by
    more than ``tolerance_rad`` (0.1° by default) at some half frame or between keys (see
    :func:`adaptive_key_times`); new Euler keys are Bezier (auto-clamped), quaternion keys slerp. With
    ``bake`` every frame of the range is keyed instead (linear Euler keys / slerp). Euler angles are made
    continuous by the Euler filter, quaternions hemisphere-aligned. Locked rotation channels refuse the
    conversion (ValueError naming them); the new channels keep a mute or hide all the old ones had.
    Apply the patch with ``document.apply_patch`` (the editor pushes it as one undo command). Objects
    without rotation animation just get their rest rotation converted.
    """
    if to_mode not in ROTATION_MODES:
        raise ValueError(f"rotation mode must be one of {', '.join(ROTATION_MODES)}; got {to_mode!r}")
    if not tolerance_rad > 0:
        raise ValueError(f"the tolerance must be > 0 radians; got {tolerance_rad!r}")
    obj = owner_value(document, object_id)
    from_mode = obj.rotation_mode
    animation = rotation_curves(document, object_id)
    locked = [k for k, v in animation.items() if v.lock]
    if locked:
        from animeditor.core.channel_flags import channel_name

        names = ", ".join(channel_name(document, ("curves" if isinstance(animation[k], Curve) else "rotation_tracks", k))
                          for k in locked)
        raise ValueError(f"cannot convert the rotation mode: {names} {'is' if len(locked) == 1 else 'are'} locked")
    rest_q = orientations(document, object_id, np.array([document.time_s]))[0] if not animation else None
    patch: Patch = {("curves" if isinstance(v, Curve) else "rotation_tracks", k): None for k, v in animation.items()}
    if not animation:
        new_obj = _with_rest_rotation(replace(obj, rotation_mode=to_mode), to_mode, rest_q)
        with_owner_value(document, object_id, new_obj, patch)
        return patch, ConversionReport(object_id, from_mode, to_mode, 0, _rest_error(obj, new_obj))
    flags = {name: all(getattr(v, name) for v in animation.values()) for name in ("mute", "hide")}
    taken = set(document.curves) - {k for (c, k) in patch if c == "curves"}
    original = np.unique(np.concatenate([v.times for v in animation.values()] + [np.zeros(0)]))
    if bake or not len(original):
        times = _frames(document, animation) / document.fps
    else:
        times = original
    check = _sample_times(document, animation, times)
    truth = quat.align_hemisphere(orientations(document, object_id, check))

    def keyed(key_times):
        q = quat.align_hemisphere(orientations(document, object_id, key_times))
        ids = [f"f{round(t * document.fps, 6):g}".replace(".", "_") for t in key_times]
        if len(set(ids)) != len(ids):
            ids = [f"k{i}" for i in range(len(key_times))]
        return _build(document, object_id, to_mode, key_times, q, ids, flags, taken, bake)

    if not bake:
        def error_at(key_times, samples):
            return quat.angle_between(keyed(key_times)[1](samples), truth)

        times = adaptive_key_times(times, check, error_at, tolerance_rad)
    channels, sample = keyed(times)
    for collection, cid, value in channels:
        patch[(collection, cid)] = value
    q0 = quat.align_hemisphere(orientations(document, object_id, times[:1]))[0]
    new_obj = _with_rest_rotation(replace(obj, rotation_mode=to_mode), to_mode, q0)
    with_owner_value(document, object_id, new_obj, patch)
    if bake:  # what baking promises: the orientation at every frame
        at = _frames(document, animation) / document.fps
        error = float(np.max(quat.angle_between(sample(at), orientations(document, object_id, at))))
    else:
        error = float(np.max(quat.angle_between(sample(check), truth))) if len(check) else 0.0
    added = int(len(times) - np.count_nonzero(np.isin(times, original))) if not bake else int(len(times))
    return patch, ConversionReport(object_id, from_mode, to_mode, len(times), error, added, bake)


def _with_rest_rotation(obj, mode: str, q: np.ndarray):
    props = dict(obj.properties)
    if mode == "quaternion":
        props["rotation_quaternion"] = tuple(float(x) for x in quat.canonical(q))
    else:
        props["rotation_euler"] = tuple(float(x) for x in quat_to_euler(q, mode))
    return replace(obj, properties=props)


def _rest_error(old, new) -> float:
    def rest(o):
        if o.rotation_mode == "quaternion":
            return quat.normalize(np.array(o.value("rotation_quaternion"), dtype=np.float64))
        return quat_from_euler(np.array(o.value("rotation_euler"), dtype=np.float64), o.rotation_mode)

    return float(quat.angle_between(rest(old), rest(new)))
