"""Evaluation: the document's animated values at a time.

``evaluate(document, time_s) -> Pose``: every curve sampled, its value written into the property
it targets, the rotation tracks written, the pose modifiers run (``core.pose_modifiers``: the
built-in follow-path one and any registered), and each object's transform assembled from its
evaluated properties (location, rotation in the object's rotation mode, scale; see
``scene_object.local_transform``) and its parent's world matrix. Curves are sampled
through a packed, vectorised evaluator cached on the document's revision, so a frame with a
thousand curves costs a handful of numpy calls, not a thousand. Muted channels (``core.channel_flags``)
are skipped: their properties keep their rest values.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import weakref
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from animeditor.core.document import Document, objects_in_parent_order
from animeditor.core.pose_modifiers import apply_pose_modifiers
from animeditor.core.rotation.packed_tracks import PackedTracks  # the built-in ones (follow-path) included
from animeditor.core.scene_object import local_transform
from animeditor.core.skeleton.armature import armature_of
from animeditor.core.skeleton.pose import ArmatureLayout, ArmaturePose, pose_armature
from animeditor.core.target import bone_owner, parse_target


@dataclass(frozen=True, slots=True)
class ObjectPose:
    """One object's evaluated state.

    ``values`` maps each animatable property to its evaluated value ((k,) float64, read-only);
    ``rotation_quaternion`` (4,) is the local rotation (w, x, y, z) whatever the rotation mode;
    ``local_matrix`` and ``world_matrix`` are (4, 4), column-vector convention.
    """

    object_id: str
    _flat: np.ndarray
    _slots: Mapping[str, slice]
    rotation_quaternion: np.ndarray
    local_matrix: np.ndarray
    world_matrix: np.ndarray

    @property
    def values(self) -> dict[str, np.ndarray]:
        return {p: self._flat[s] for p, s in self._slots.items()}

    def value(self, prop: str) -> np.ndarray:
        return self._flat[self._slots[prop]]

    @property
    def location(self) -> np.ndarray:
        return self.value("location")

    @property
    def scale(self) -> np.ndarray:
        return self.value("scale")


@dataclass(frozen=True, slots=True)
class Pose:
    """Everything evaluated at ``time_s``: channel values by target path, object poses by id and,
    for each armature object, its bones (``core.skeleton.pose.ArmaturePose``)."""

    time_s: float
    channels: Mapping[str, float]
    objects: Mapping[str, ObjectPose]
    armatures: Mapping[str, ArmaturePose] = field(default_factory=lambda: MappingProxyType({}))


def sample_channels(document: Document, times_s, targets=None, values=None) -> dict[str, np.ndarray]:
    """Each curve's values at ``times_s`` ((m,) seconds), by target path, at the document's fps
    (Blender's 1e-4-frame key snap): the values the evaluator gives (its packed curves sampled at
    all the times at once); a muted curve gives its property's rest value. ``values``: those
    samples if already made ((m, curves) in document order, as ``RangePose.curve_values``).
    Returns (m,) arrays."""
    t = np.asarray(times_s, dtype=np.float64).reshape(-1)
    layout = _layout_for(document)
    if values is None:
        values = layout.packed.sample_many(t)
    out = {}
    for i, curve in enumerate(document.curves.values()):
        if targets is None or curve.target in targets:
            slot = int(layout.curve_slots[i])
            if curve.mute and slot >= 0:  # not evaluated: the property's rest value
                out[curve.target] = np.full(t.shape, layout.rest[slot])
            else:
                out[curve.target] = values[:, i]
    return out


class _Layout:
    """Where each object's properties live in one flat float64 array, and the index arrays that
    let a frame gather rotations, locations and scales of all objects at once. Cached per revision."""

    def __init__(self, document: Document) -> None:
        from animeditor.core.curves.packed_curves import packed_curves_for

        self.packed = packed_curves_for(document)
        self.order = objects_in_parent_order(document.objects)
        self.index = {oid: i for i, oid in enumerate(self.order)}
        self.slots: dict[str, dict[str, slice]] = {}
        rest: list[float] = []
        for oid in self.order:
            obj = document.objects[oid]
            slots = {}
            for prop in obj.animatable():
                value = obj.value(prop)
                slots[prop] = slice(len(rest), len(rest) + len(value))
                rest.extend(value)
            self.slots[oid] = slots
        # Bones: their pose properties live in the same flat array, under "<armature>/bones[<bone>]".
        self.armatures: list[tuple[str, ArmatureLayout]] = []
        for oid in self.order:
            obj = document.objects[oid]
            if obj.kind != "armature":
                continue
            armature = armature_of(obj)
            bone_slots = {}
            for bone in armature.bones:
                slots = {}
                for prop in bone.animatable():
                    value = bone.value(prop)
                    slots[prop] = slice(len(rest), len(rest) + len(value))
                    rest.extend(value)
                self.slots[bone_owner(oid, bone.name)] = slots
                bone_slots[bone.name] = slots
            self.armatures.append((oid, ArmatureLayout(oid, armature, bone_slots)))
        self.rest = np.array(rest, dtype=np.float64)
        curve_slots = []
        for target in self.packed.targets:
            curve_slots.append(self._flat_index(document, target))
        self.curve_slots = np.array(curve_slots, dtype=np.intp)
        # A curve without keys drives nothing, nor does a muted one: the property keeps its rest value.
        self.curve_muted = np.array([c.mute for c in document.curves.values()], dtype=bool).reshape(-1)
        self.curve_valid = (self.curve_slots >= 0) & (self.packed.key_counts > 0) & ~self.curve_muted
        tracks, track_slots = [], []
        for track in document.rotation_tracks.values():
            t = parse_target(track.target)
            slots = self.slots.get(t.owner)
            if slots and t.property == "rotation_quaternion" and t.component is None and not track.mute:
                tracks.append(track)
                track_slots.append(np.arange(slots["rotation_quaternion"].start, slots["rotation_quaternion"].stop))
        self.tracks = PackedTracks(tracks)
        self.track_slots = np.array(track_slots, dtype=np.intp).reshape(len(tracks), 4)
        self.strip_layers = []
        if document.actions and any("animation" in o.data for o in document.objects.values()):
            from animeditor.core.actions.layers import build_strip_layers

            self.strip_layers = build_strip_layers(document, self.slots.get,
                                                   lambda target: self._flat_index(document, target),
                                                   lambda owner: self._rotation_mode(document, owner), self.rest)
        n = len(self.order)

        def gather(prop: str) -> np.ndarray:
            return np.array([np.arange(self.slots[o][prop].start, self.slots[o][prop].stop) for o in self.order],
                            dtype=np.intp).reshape(n, -1)

        self.loc_idx = gather("location") if n else np.zeros((0, 3), np.intp)
        self.scale_idx = gather("scale") if n else np.zeros((0, 3), np.intp)
        self.quat_idx = gather("rotation_quaternion") if n else np.zeros((0, 4), np.intp)
        euler_idx = gather("rotation_euler") if n else np.zeros((0, 3), np.intp)
        modes: dict[str, list[int]] = {}
        for i, oid in enumerate(self.order):
            modes.setdefault(document.objects[oid].rotation_mode, []).append(i)
        self.rotation_groups = [(mode, np.array(rows, dtype=np.intp), euler_idx[rows]) for mode, rows in modes.items()]
        # Parents come first in ``order``; group children by depth so each level is one batched matmul.
        depth = np.zeros(n, dtype=np.intp)
        parent = np.full(n, -1, dtype=np.intp)
        for i, oid in enumerate(self.order):
            p = document.objects[oid].parent
            if p is not None and p in self.index and self.index[p] < i:
                parent[i] = self.index[p]
                depth[i] = depth[parent[i]] + 1
        self.levels = [(np.flatnonzero(depth == d), parent[depth == d]) for d in range(1, int(depth.max(initial=0)) + 1)]

    def _rotation_mode(self, document: Document, owner: str) -> str | None:
        """The rotation mode of an object or bone (``"<armature>/bones[<bone>]"``)."""
        if owner in document.objects:
            return document.objects[owner].rotation_mode
        try:
            t = parse_target(owner + "/location")
            return armature_of(document.objects[t.object_id]).bone(t.bone).rotation_mode
        except (ValueError, KeyError):
            return None

    def _flat_index(self, document: Document, target: str) -> int:
        t = parse_target(target)
        obj = document.objects.get(t.object_id)
        slots = self.slots.get(t.owner)
        if obj is None or slots is None or t.property not in slots:
            return -1  # a dangling target is reported by Document.problems(), never fatal here
        try:
            entity = obj if t.bone is None else armature_of(obj).bone(t.bone)
            return slots[t.property].start + entity.component_index(t.property, t.component)
        except (ValueError, KeyError):
            return -1


class _Values(Mapping):
    """``values[object_id][property]`` -> writable views into the flat array (made on demand)."""

    def __init__(self, layout: _Layout, flat: np.ndarray) -> None:
        self._layout = layout
        self._flat = flat
        self._made: dict[str, dict[str, np.ndarray]] = {}

    def __getitem__(self, oid: str) -> dict[str, np.ndarray]:
        got = self._made.get(oid)
        if got is None:
            got = {p: self._flat[s] for p, s in self._layout.slots[oid].items()}
            self._made[oid] = got
        return got

    def __iter__(self):
        return iter(self._layout.order)

    def __len__(self) -> int:
        return len(self._layout.order)

    def __contains__(self, oid: object) -> bool:
        return oid in self._layout.slots


_LAYOUTS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _layout_for(document: Document) -> _Layout:
    entry = _LAYOUTS.get(document)
    if entry is not None and entry[0] == document.revision:
        return entry[1]
    layout = _Layout(document)
    _LAYOUTS[document] = (document.revision, layout)
    return layout


def evaluate(document: Document, time_s: float, *, armatures: "frozenset[str] | None" = None) -> Pose:
    """The document's state at ``time_s`` seconds. ``armatures``: pose only these armatures' bones
    (the others' ``Pose.armatures`` entries are left out): for callers that sample one armature at
    many times, such as the glTF export baking a clip-layered rig."""
    from animeditor.core.rotation.euler import quat_from_euler
    from animeditor.core.rotation.quaternion import normalize_or_identity
    from animeditor.core.rotation.matrix import compose_trs

    layout = _layout_for(document)
    curve_values = layout.packed.sample_at(time_s)
    flat = layout.rest.copy()
    if layout.strip_layers:   # clip layers blend under the document's own (live) channels
        from animeditor.core.actions.layers import apply_strip_layers

        live = flat.copy()
        live[layout.curve_slots[layout.curve_valid]] = curve_values[layout.curve_valid]
        apply_strip_layers(layout.strip_layers, flat, live, time_s)
    flat[layout.curve_slots[layout.curve_valid]] = curve_values[layout.curve_valid]
    # Rotation tracks are written before the modifiers run, so a modifier sees (and may replace) them.
    if len(layout.tracks):
        flat[layout.track_slots] = layout.tracks.sample_at(time_s)
    apply_pose_modifiers(document, time_s, _Values(layout, flat))
    finite = np.isfinite(flat)  # a curve driven past what float64 holds: the property keeps its rest value
    if not finite.all():
        flat[~finite] = layout.rest[~finite]

    n = len(layout.order)
    q = np.empty((n, 4))
    for mode, rows, euler_idx in layout.rotation_groups:
        if mode == "quaternion":
            q[rows] = normalize_or_identity(flat[layout.quat_idx[rows]])
        else:
            q[rows] = quat_from_euler(flat[euler_idx], mode)
    flat[layout.quat_idx] = q
    local = compose_trs(flat[layout.loc_idx], q, flat[layout.scale_idx]) if n else np.zeros((0, 4, 4))
    world = local.copy()
    for rows, parents in layout.levels:
        world[rows] = world[parents] @ local[rows]
    armatures_out: dict = {}
    if layout.armatures:
        def object_world(oid: str):
            i = layout.index.get(oid)
            return None if i is None else world[i]

        for oid, arm_layout in layout.armatures:
            if armatures is not None and oid not in armatures:
                continue
            armatures_out[oid] = pose_armature(arm_layout, flat, world[layout.index[oid]], object_world)
    for a in (flat, q, local, world):
        a.setflags(write=False)
    objects = {oid: ObjectPose(oid, flat, layout.slots[oid], q[i], local[i], world[i])
               for i, oid in enumerate(layout.order)}
    if layout.curve_muted.any():  # a muted channel's value is its property's rest value
        curve_values = curve_values.copy()
        muted = np.flatnonzero(layout.curve_muted & (layout.curve_slots >= 0))
        curve_values[muted] = layout.rest[layout.curve_slots[muted]]
    channels = dict(zip(layout.packed.targets, curve_values.tolist()))
    return Pose(float(time_s), channels, objects, MappingProxyType(armatures_out))
