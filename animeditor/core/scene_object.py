"""Scene objects: immutable values holding an object's rest (un-animated) properties and settings,
and :func:`local_transform`, which assembles an object's local transform from evaluated values."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any, Mapping

from animeditor.core.properties import ROTATION_MODES, all_properties, property_spec

OBJECT_KINDS: tuple[str, ...] = ("empty", "mesh", "camera", "path", "morph_mesh", "morph_sequence", "billboard",
                                 "armature")


def _freeze(mapping: Mapping) -> Mapping:
    return MappingProxyType(dict(mapping))


@dataclass(frozen=True, slots=True)
class SceneObject:
    """An object of the scene.

    ``properties`` maps each animatable property to its rest value (a tuple of floats); properties the
    object does not list take the registry default. ``component_names`` names the components of
    per-object-sized properties (``{"morph_weight": ("smile", "blink")}``). ``data`` holds the
    kind-specific settings as JSON-like values (``{"mesh": {"primitive": "cube", "size": 1.0}}``);
    treat it as immutable and change it with :func:`with_data`.
    ``rotation_mode`` is one of scipy's 24 Euler order strings or ``"quaternion"``; the default
    ``"xyz"`` (extrinsic x, then y, then z: R = Rz·Ry·Rx) is Blender's Euler mode ``XYZ``.
    """

    name: str
    kind: str = "empty"
    parent: str | None = None
    rotation_mode: str = "xyz"
    properties: Mapping[str, tuple[float, ...]] = field(default_factory=dict)
    component_names: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    data: Mapping[str, Any] = field(default_factory=dict)
    visible: bool = True

    def __post_init__(self) -> None:
        if self.rotation_mode not in ROTATION_MODES:
            raise ValueError(f"object {self.name!r}: rotation_mode {self.rotation_mode!r} is not one of "
                             f"{', '.join(ROTATION_MODES)}")
        props = {}
        for name, value in self.properties.items():
            spec = property_spec(name)
            value = tuple(float(v) for v in value)
            expected = spec.size or len(self.component_names.get(name, ()))
            if len(value) != expected:
                raise ValueError(f"object {self.name!r}: property {name!r} has {len(value)} components; "
                                 f"expected {expected}")
            props[name] = value
        object.__setattr__(self, "properties", _freeze(props))
        object.__setattr__(self, "component_names", _freeze({k: tuple(v) for k, v in self.component_names.items()}))
        object.__setattr__(self, "data", _freeze(self.data))

    def value(self, prop: str) -> tuple[float, ...]:
        """Rest value of ``prop`` (the registry default when the object does not set it)."""
        got = self.properties.get(prop)
        if got is not None:
            return got
        spec = property_spec(prop)
        if spec.size == 0:
            return (0.0,) * len(self.component_names.get(prop, ()))
        return spec.default

    def animatable(self) -> tuple[str, ...]:
        """Names of the properties this object can animate."""
        out = []
        for spec in all_properties():
            if spec.kinds and self.kind not in spec.kinds:
                continue
            if spec.size == 0 and not self.component_names.get(spec.name):
                continue
            out.append(spec.name)
        return tuple(out)

    def component_index(self, prop: str, component: int | str | None) -> int:
        """Index of a component given as an int or a name; raise ValueError saying what exists."""
        size = len(self.value(prop))
        if component is None:
            if size != 1:
                raise ValueError(f"property {prop!r} of {self.name!r} has {size} components; "
                                 f"name one with [index]")
            return 0
        if isinstance(component, int):
            if not 0 <= component < size:
                raise ValueError(f"property {prop!r} of {self.name!r} has components 0..{size - 1}; "
                                 f"got [{component}]")
            return component
        names = self.component_names.get(prop, ())
        if component not in names:
            raise ValueError(f"property {prop!r} of {self.name!r} has no component {component!r}; "
                             f"it has {', '.join(names) or 'no named components'}")
        return names.index(component)

    # convenience readers of the transform's rest values
    @property
    def location(self) -> tuple[float, ...]:
        return self.value("location")

    @property
    def rotation_euler(self) -> tuple[float, ...]:
        return self.value("rotation_euler")

    @property
    def rotation_quaternion(self) -> tuple[float, ...]:
        return self.value("rotation_quaternion")

    @property
    def scale(self) -> tuple[float, ...]:
        return self.value("scale")


def with_property(obj: SceneObject, prop: str, value) -> SceneObject:
    """A copy with one property's rest value replaced."""
    props = dict(obj.properties)
    props[prop] = tuple(float(v) for v in value)
    return replace(obj, properties=props)


def with_data(obj: SceneObject, **changes: Any) -> SceneObject:
    """A copy with some ``data`` entries replaced (a value of None removes the entry)."""
    data = dict(obj.data)
    for k, v in changes.items():
        if v is None:
            data.pop(k, None)
        else:
            data[k] = v
    return replace(obj, data=data)


def local_transform(obj: SceneObject, values: Mapping[str, Any]) -> tuple[Any, Any]:
    """An object's local rotation (4,) (w, x, y, z) and local matrix (4, 4) from its evaluated
    values (numpy arrays by property, e.g. ``core.evaluate``'s).

    The rotation is ``rotation_quaternion`` (normalised) in quaternion mode, else ``rotation_euler``
    in the object's rotation mode.
    """
    import numpy as np

    from animeditor.core.rotation.euler import quat_from_euler
    from animeditor.core.rotation.matrix import compose_trs
    from animeditor.core.rotation.quaternion import normalize_or_identity

    if obj.rotation_mode == "quaternion":
        q = normalize_or_identity(values["rotation_quaternion"])
    else:
        q = quat_from_euler(values["rotation_euler"], obj.rotation_mode)
    q = np.asarray(q, dtype=np.float64)
    return q, compose_trs(values["location"], q, values["scale"])
