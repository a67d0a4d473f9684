"""Evaluation: the document's animated values at a time.

``evaluate(document, time_s) -> Pose``: every curve sampled, its value written into the property
it targets, and each object's transform assembled from its evaluated properties (location,
rotation in the object's rotation mode, scale) and its parent's world matrix. Curves are sampled
through a packed, vectorised evaluator cached on the document's revision, so a frame with a
thousand curves costs a handful of numpy calls, not a thousand.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from animeditor.core import follow_path as _follow_path  # noqa: F401  (registers path_progress and its pose modifier)
from animeditor.core.document import Document, objects_in_parent_order
from animeditor.core.scene_object import SceneObject
from animeditor.core.target import parse_target


@dataclass(frozen=True, slots=True)
class ObjectPose:
    """One object's evaluated state.

    ``values`` maps each animatable property to its evaluated value ((k,) float64);
    ``rotation_quaternion`` (4,) is the local rotation (w, x, y, z) whatever the rotation mode;
    ``local_matrix`` and ``world_matrix`` are (4, 4), column-vector convention.
    """

    object_id: str
    values: Mapping[str, np.ndarray]
    rotation_quaternion: np.ndarray
    local_matrix: np.ndarray
    world_matrix: np.ndarray

    @property
    def location(self) -> np.ndarray:
        return self.values["location"]

    @property
    def scale(self) -> np.ndarray:
        return self.values["scale"]


@dataclass(frozen=True, slots=True)
class Pose:
    """Everything evaluated at ``time_s``: channel values by target path and object poses by id."""

    time_s: float
    channels: Mapping[str, float]
    objects: Mapping[str, ObjectPose]


def sample_channels(document: Document, times_s, targets=None) -> dict[str, np.ndarray]:
    """Each curve's values at ``times_s`` ((m,) seconds), by target path. Returns (m,) arrays."""
    t = np.asarray(times_s, dtype=np.float64).reshape(-1)
    out = {}
    for curve in document.curves.values():
        if targets is None or curve.target in targets:
            out[curve.target] = curve.sample(t)
    return out


def _channel_values(document: Document, time_s: float) -> dict[str, float]:
    from animeditor.core.packed_curves import packed_curves_for

    packed = packed_curves_for(document)
    values = packed.sample_at(time_s)
    return dict(zip(packed.targets, values.tolist()))


def local_transform(obj: SceneObject, values: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """An object's local rotation (4,) (w, x, y, z) and local matrix (4, 4) from its evaluated values.

    The rotation is ``rotation_quaternion`` (normalised) in quaternion mode, else ``rotation_euler``
    in the object's rotation mode.
    """
    from animeditor.core.euler import quat_from_euler
    from animeditor.core.quaternion import normalize
    from animeditor.core.rotation_matrix import compose_trs

    if obj.rotation_mode == "quaternion":
        q = normalize(values["rotation_quaternion"])
    else:
        q = quat_from_euler(values["rotation_euler"], obj.rotation_mode)
    q = np.asarray(q, dtype=np.float64)
    return q, compose_trs(values["location"], q, values["scale"])


def evaluate(document: Document, time_s: float) -> Pose:
    """The document's state at ``time_s`` seconds."""
    channels = _channel_values(document, time_s)
    values: dict[str, dict[str, np.ndarray]] = {
        oid: {p: np.array(obj.value(p), dtype=np.float64) for p in obj.animatable()}
        for oid, obj in document.objects.items()
    }
    for target, value in channels.items():
        t = parse_target(target)
        obj = document.objects.get(t.object_id)
        if obj is None or t.property not in values[t.object_id]:
            continue  # a dangling target is reported by Document.problems(), never fatal here
        values[t.object_id][t.property][obj.component_index(t.property, t.component)] = value
    # Rotation tracks are written into the values before the modifiers run, so a modifier sees
    # (and may replace) the orientation they give.
    for track in document.rotation_tracks.values():
        t = parse_target(track.target)
        if t.object_id in values and t.property == "rotation_quaternion" and t.component is None:
            values[t.object_id]["rotation_quaternion"][:] = track.sample(np.array([time_s]))[0]

    from animeditor.core.pose_modifiers import apply_pose_modifiers

    apply_pose_modifiers(document, time_s, values)

    objects: dict[str, ObjectPose] = {}
    for oid in objects_in_parent_order(document.objects):
        obj = document.objects[oid]
        v = values[oid]
        q, local = local_transform(obj, v)
        v["rotation_quaternion"] = q
        parent = objects.get(obj.parent) if obj.parent else None
        world = local if parent is None else parent.world_matrix @ local
        for a in v.values():
            a.setflags(write=False)
        local.setflags(write=False)
        world.setflags(write=False)
        objects[oid] = ObjectPose(oid, v, q, local, world)
    return Pose(float(time_s), channels, objects)
