"""Converting an object's rotation animation between rotation modes.

Euler order ↔ another order ↔ quaternion: the object's orientation is evaluated at every frame over
the animation's key range and the document's frame range, re-expressed in the new mode (Euler
angles made continuous by the Euler filter, quaternions hemisphere-aligned so consecutive keys are
on the shorter arc), and keyed at every frame (linear Euler keys / slerp quaternion keys), so the
orientation at each frame is kept (to ~1e-15 rad; the report gives the largest error measured).
Between frames the new mode interpolates in its own way: that is the point of converting.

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


@dataclass(frozen=True, slots=True)
class ConversionReport:
    """What a conversion did: modes, the frames it keyed, the largest orientation error (radians)."""

    object_id: str
    from_mode: str
    to_mode: str
    frames: int
    max_error_rad: float

    def __str__(self) -> str:
        return (f"{self.object_id}: rotation {self.from_mode} → {self.to_mode}, {self.frames} frames keyed, "
                f"largest orientation error {self.max_error_rad:.2e} rad ({math.degrees(self.max_error_rad):.2e}°)")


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


def convert_rotation_mode(document: Document, object_id: str, to_mode: str) -> tuple[Patch, ConversionReport]:
    """The patch that switches ``object_id`` to ``to_mode`` keeping its orientation at every frame.

    Apply it with ``document.apply_patch`` (the editor pushes it as one undo command). Objects without
    rotation animation just get their rest rotation converted.
    """
    if to_mode not in ROTATION_MODES:
        raise ValueError(f"rotation mode must be one of {', '.join(ROTATION_MODES)}; got {to_mode!r}")
    obj = owner_value(document, object_id)
    from_mode = obj.rotation_mode
    animation = rotation_curves(document, object_id)
    rest_q = orientations(document, object_id, np.array([document.time_s]))[0] if not animation else None
    patch: Patch = {("curves" if isinstance(v, Curve) else "rotation_tracks", k): None for k, v in animation.items()}
    if not animation:
        new_obj = _with_rest_rotation(replace(obj, rotation_mode=to_mode), to_mode, rest_q)
        with_owner_value(document, object_id, new_obj, patch)
        return patch, ConversionReport(object_id, from_mode, to_mode, 0, _rest_error(obj, new_obj))
    frames = _frames(document, animation)
    times = frames / document.fps
    q = quat.align_hemisphere(orientations(document, object_id, times))
    new_obj = _with_rest_rotation(replace(obj, rotation_mode=to_mode), to_mode, q[0])
    ids = [f"f{int(f)}" for f in frames]
    if to_mode == "quaternion":
        track = RotationTrack.from_arrays(f"{object_id}/rotation_quaternion", ids, times, q,
                                          np.full(len(times), ROTATION_INTERP_CODE["slerp"], dtype=np.int8))
        patch[("rotation_tracks", document.new_id("rotation_tracks", f"{object_id}_rotation"))] = track
        back = track.values
    else:
        angles = filter_euler(quat_to_euler(q, to_mode), to_mode).angles
        taken = set(document.curves) - {k for (c, k) in patch if c == "curves"}
        for axis in range(3):
            cid = unique_name(f"{object_id}_rot{'xyz'[axis]}", taken)
            taken.add(cid)
            patch[("curves", cid)] = Curve.from_arrays(
                f"{object_id}/rotation_euler[{axis}]", key_ids=ids, times=times, values=angles[:, axis],
                interp=np.full(len(times), V.LINEAR, dtype=np.int8))
        back = quat_from_euler(angles, to_mode)
    with_owner_value(document, object_id, new_obj, patch)
    error = float(np.max(quat.angle_between(back, q))) if len(q) else 0.0
    return patch, ConversionReport(object_id, from_mode, to_mode, len(frames), error)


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
