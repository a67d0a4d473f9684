"""Armatures and bones as immutable values, read from an armature object's ``data["armature"]``.

An armature object (``kind == "armature"``) keeps its bones in ``data["armature"]["bones"]``, a
JSON-like list (what the project file holds, see ``resources/schema/project.schema.json``)::

    {"name": "forearm", "parent": "upper_arm",
     "rest": {"location": [0, 1, 0], "rotation_quaternion": [1, 0, 0, 0], "scale": [1, 1, 1]},
     "length": 1.0, "rotation_mode": "quaternion", "properties": {...}, "ik": {...}}

:func:`armature_of` turns that into an :class:`Armature` of :class:`Bone` values (cached: the same
data mapping gives the same value). A bone is posed like an object: it has the transform properties
``location``, ``rotation_euler``, ``rotation_quaternion``, ``scale`` (the pose, relative to its rest)
and ``ik_influence``, with the same ``animatable`` / ``value`` / ``component_index`` readers as
``SceneObject``, so code that handles an object's channels handles a bone's.

Bones point along their local +Y (Blender's convention): the head is at the bone's origin, the tail
``length`` further along +Y. The rest is relative to the parent bone (or to the armature object).
The bone's local transform, rest ∘ pose, is composed component by component so it is always a
translation/rotation/scale a glTF node can hold (see ``core.skeleton.pose``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Mapping

from animeditor.core.properties import ROTATION_MODES

BONE_PROPERTIES: Mapping[str, tuple[float, ...]] = MappingProxyType({
    "location": (0.0, 0.0, 0.0),
    "rotation_euler": (0.0, 0.0, 0.0),
    "rotation_quaternion": (1.0, 0.0, 0.0, 0.0),
    "scale": (1.0, 1.0, 1.0),
    "ik_influence": (1.0,),
})
BONE_DISPLAYS: tuple[str, ...] = ("octahedral", "stick")
IK_SOLVERS: tuple[str, ...] = ("two_bone", "fabrik")
SKIN_METHODS: tuple[str, ...] = ("linear", "dual_quaternion")
MAX_INFLUENCES = 8
DEFAULT_BONE_LENGTH = 1.0


@dataclass(frozen=True, slots=True)
class IKSettings:
    """An IK modifier on a bone: the bone's tail reaches for ``target`` (an object id), moving the
    bone and its ``chain_length - 1`` ancestors. ``bend_direction`` is in armature space."""

    target: str
    chain_length: int = 2
    solver: str = "two_bone"
    pole_target: str | None = None
    pole_angle: float = 0.0
    bend_direction: tuple[float, float, float] | None = None
    iterations: int = 32
    tolerance: float = 1e-9
    max_angles: Mapping[str, float] = field(default_factory=dict)

    def to_json(self) -> dict:
        out: dict[str, Any] = {"target": self.target, "chain_length": self.chain_length, "solver": self.solver}
        if self.pole_target is not None:
            out["pole_target"] = self.pole_target
        if self.pole_angle:
            out["pole_angle"] = self.pole_angle
        if self.bend_direction is not None:
            out["bend_direction"] = list(self.bend_direction)
        if self.iterations != 32:
            out["iterations"] = self.iterations
        if self.tolerance != 1e-9:
            out["tolerance"] = self.tolerance
        if self.max_angles:
            out["limits"] = {name: {"max_angle": a} for name, a in self.max_angles.items()}
        return out


@dataclass(frozen=True, slots=True)
class Bone:
    """One bone: its rest relative to its parent, its display length and its pose settings."""

    name: str
    parent: str | None = None
    rest_location: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rest_rotation: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    rest_scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    length: float = DEFAULT_BONE_LENGTH
    rotation_mode: str = "quaternion"
    properties: Mapping[str, tuple[float, ...]] = field(default_factory=dict)
    ik: IKSettings | None = None
    # Where the bone is drawn to, in its own rest space (None: ``length`` along +Y). Display only
    # (and automatic weights): a BVH joint has no rest rotation, so its bone is drawn towards its
    # child instead of along +Y; IK still reaches with ``length`` along +Y.
    tail: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name or any(c in self.name for c in "/[]"):
            raise ValueError(f"bone name {self.name!r} must be a non-empty string without '/', '[' or ']'")
        if self.rotation_mode not in ROTATION_MODES:
            raise ValueError(f"bone {self.name!r}: rotation_mode {self.rotation_mode!r} is not one of "
                             f"{', '.join(ROTATION_MODES)}")
        props = {}
        for prop, value in self.properties.items():
            if prop not in BONE_PROPERTIES:
                raise ValueError(f"bone {self.name!r}: unknown property {prop!r}; bones have "
                                 f"{', '.join(BONE_PROPERTIES)}")
            value = tuple(float(v) for v in value)
            if len(value) != len(BONE_PROPERTIES[prop]):
                raise ValueError(f"bone {self.name!r}: property {prop!r} has {len(value)} components; "
                                 f"expected {len(BONE_PROPERTIES[prop])}")
            props[prop] = value
        object.__setattr__(self, "properties", MappingProxyType(props))
        q = tuple(float(v) for v in self.rest_rotation)
        n = math.sqrt(sum(v * v for v in q))
        if not (n > 1e-12 and math.isfinite(n)):
            raise ValueError(f"bone {self.name!r}: rest rotation_quaternion {list(q)} is not a rotation")
        object.__setattr__(self, "rest_rotation", tuple(v / n for v in q))
        object.__setattr__(self, "rest_location", tuple(float(v) for v in self.rest_location))
        object.__setattr__(self, "rest_scale", tuple(float(v) for v in self.rest_scale))
        if not (math.isfinite(self.length) and self.length >= 0.0):
            raise ValueError(f"bone {self.name!r}: length {self.length!r} must be a finite number ≥ 0")
        if self.tail is not None:
            tail = tuple(float(v) for v in self.tail)
            if len(tail) != 3 or not all(math.isfinite(v) for v in tail):
                raise ValueError(f"bone {self.name!r}: tail {list(self.tail)} must be three finite numbers")
            object.__setattr__(self, "tail", tail)

    def tail_offset(self) -> tuple[float, float, float]:
        """The tail in the bone's own space: ``tail``, or ``length`` along +Y."""
        return self.tail if self.tail is not None else (0.0, self.length, 0.0)

    # the SceneObject-like readers the channel code uses
    def value(self, prop: str) -> tuple[float, ...]:
        got = self.properties.get(prop)
        return got if got is not None else BONE_PROPERTIES[prop]

    def animatable(self) -> tuple[str, ...]:
        return tuple(BONE_PROPERTIES)

    def component_index(self, prop: str, component: int | str | None) -> int:
        if prop not in BONE_PROPERTIES:
            raise ValueError(f"bones have no property {prop!r}; they have {', '.join(BONE_PROPERTIES)}")
        size = len(BONE_PROPERTIES[prop])
        if component is None:
            if size != 1:
                raise ValueError(f"property {prop!r} of bone {self.name!r} has {size} components; "
                                 f"name one with [index]")
            return 0
        if isinstance(component, int) and 0 <= component < size:
            return component
        raise ValueError(f"property {prop!r} of bone {self.name!r} has components 0..{size - 1}; "
                         f"got [{component}]")

    def to_json(self) -> dict:
        out: dict[str, Any] = {"name": self.name, "parent": self.parent,
                               "rest": {"location": list(self.rest_location),
                                        "rotation_quaternion": list(self.rest_rotation),
                                        "scale": list(self.rest_scale)},
                               "length": self.length, "rotation_mode": self.rotation_mode}
        if self.properties:
            out["properties"] = {k: list(v) for k, v in self.properties.items()}
        if self.ik is not None:
            out["ik"] = self.ik.to_json()
        if self.tail is not None:
            out["tail"] = list(self.tail)
        return out


@dataclass(frozen=True, slots=True, eq=False)
class Armature:
    """The bones of an armature object, parents before children in ``order`` (indices into ``bones``)."""

    bones: tuple[Bone, ...]
    display: str = "octahedral"
    show_rest: bool = False
    index: Mapping[str, int] = field(init=False)
    order: tuple[int, ...] = field(init=False)

    def __post_init__(self) -> None:
        index: dict[str, int] = {}
        for i, bone in enumerate(self.bones):
            if bone.name in index:
                raise ValueError(f"two bones are named {bone.name!r}")
            index[bone.name] = i
        for bone in self.bones:
            if bone.parent is not None and bone.parent not in index:
                raise ValueError(f"bone {bone.name!r}: parent {bone.parent!r} is not a bone of the armature")
        if self.display not in BONE_DISPLAYS:
            raise ValueError(f"bone display {self.display!r} is not one of {', '.join(BONE_DISPLAYS)}")
        order: list[int] = []
        state = [0] * len(self.bones)  # 0 new, 1 on the stack, 2 done

        for start in range(len(self.bones)):
            chain = []
            i: int | None = start
            while i is not None and state[i] == 0:
                state[i] = 1
                chain.append(i)
                parent = self.bones[i].parent
                i = index[parent] if parent is not None else None
            if i is not None and state[i] == 1:
                raise ValueError(f"bone {self.bones[i].name!r} is its own ancestor (a parent cycle)")
            for j in reversed(chain):
                state[j] = 2
                order.append(j)
        object.__setattr__(self, "index", MappingProxyType(index))
        object.__setattr__(self, "order", tuple(order))

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(b.name for b in self.bones)

    def bone(self, name: str) -> Bone:
        try:
            return self.bones[self.index[name]]
        except KeyError:
            raise KeyError(f"no bone {name!r}; the armature has {', '.join(self.names) or 'no bones'}") from None

    def children(self, name: str) -> tuple[str, ...]:
        return tuple(b.name for b in self.bones if b.parent == name)

    def chain(self, name: str, length: int) -> tuple[str, ...]:
        """``name`` and up to ``length - 1`` of its ancestors, root first."""
        out = [name]
        while len(out) < length and self.bone(out[-1]).parent is not None:
            out.append(self.bone(out[-1]).parent)
        return tuple(reversed(out))

    def to_json(self) -> dict:
        return {"display": self.display, "show_rest": self.show_rest, "bones": [b.to_json() for b in self.bones]}


def _ik(raw: Mapping) -> IKSettings:
    limits = raw.get("limits") or {}
    bend = raw.get("bend_direction")
    return IKSettings(target=raw["target"], chain_length=int(raw.get("chain_length", 2)),
                      solver=raw.get("solver", "two_bone"), pole_target=raw.get("pole_target"),
                      pole_angle=float(raw.get("pole_angle", 0.0)),
                      bend_direction=None if bend is None else tuple(float(v) for v in bend),
                      iterations=int(raw.get("iterations", 32)), tolerance=float(raw.get("tolerance", 1e-9)),
                      max_angles=MappingProxyType({k: float(v["max_angle"]) for k, v in limits.items()}))


def bone_from_json(raw: Mapping) -> Bone:
    """A bone from its project-file form (shape checked by the schema; values checked here)."""
    rest = raw.get("rest") or {}
    ik = raw.get("ik")
    if ik is not None:
        ik = _ik(ik)
        if ik.solver not in IK_SOLVERS:
            raise ValueError(f"bone {raw.get('name')!r}: IK solver {ik.solver!r} is not one of {', '.join(IK_SOLVERS)}")
        if ik.chain_length < 1:
            raise ValueError(f"bone {raw.get('name')!r}: IK chain_length must be ≥ 1")
    return Bone(name=raw["name"], parent=raw.get("parent"),
                rest_location=tuple(rest.get("location", (0.0, 0.0, 0.0))),
                rest_rotation=tuple(rest.get("rotation_quaternion", (1.0, 0.0, 0.0, 0.0))),
                rest_scale=tuple(rest.get("scale", (1.0, 1.0, 1.0))),
                length=float(raw.get("length", DEFAULT_BONE_LENGTH)),
                rotation_mode=raw.get("rotation_mode", "quaternion"),
                properties=raw.get("properties") or {}, ik=ik,
                tail=None if raw.get("tail") is None else tuple(raw["tail"]))


def armature_from_json(raw: Mapping) -> Armature:
    bones = tuple(bone_from_json(b) for b in raw.get("bones", ()))
    return Armature(bones, display=raw.get("display", "octahedral"), show_rest=bool(raw.get("show_rest", False)))


_CACHE: dict[int, tuple[Any, Armature]] = {}
_EMPTY = Armature(())


def armature_of(obj: Any) -> Armature:
    """The armature of an armature object (an empty one for any other object). Cached on the
    identity of the object's data, which is immutable."""
    raw = obj.data.get("armature") if obj.kind == "armature" else None
    if raw is None:
        return _EMPTY
    return cached_on_identity(_CACHE, raw, armature_from_json)


def cached_on_identity(cache: dict, raw: Any, build, limit: int = 512) -> Any:
    """``build(raw)``, remembered in ``cache`` by the identity of ``raw`` (an object's immutable data
    entry: the same mapping gives the same value; the cache is emptied past ``limit`` entries)."""
    got = cache.get(id(raw))
    if got is not None and got[0] is raw:
        return got[1]
    value = build(raw)
    if len(cache) > limit:
        cache.clear()
    cache[id(raw)] = (raw, value)
    return value


def with_armature(obj: Any, armature: Armature) -> Any:
    """A copy of an armature object holding ``armature`` (pure edit)."""
    from animeditor.core.scene_object import with_data

    raw = armature.to_json()
    new = with_data(obj, armature=raw)
    cached_on_identity(_CACHE, new.data["armature"], lambda _: armature)
    return new
