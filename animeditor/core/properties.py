"""The animatable properties an object has, their sizes and component names.

Every object has ``location``, ``rotation_euler``, ``rotation_quaternion``, ``scale`` (Blender's
names) and ``color``; object kinds add their own (later issues register ``path_progress``,
``morph_weight``, ``flipbook_frame``, ``uv_offset`` ...). A property's components are addressed by
index, or by name where the object names them (``morph_weight[smile]``).
"""

from __future__ import annotations

from dataclasses import dataclass

EULER_ORDERS: tuple[str, ...] = (
    "xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",
    "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ",
)
ROTATION_MODES: tuple[str, ...] = EULER_ORDERS + ("quaternion",)


@dataclass(frozen=True, slots=True)
class PropertySpec:
    """An animatable property: ``size`` components (0 = sized per object, e.g. morph weights)."""

    name: str
    size: int
    default: tuple[float, ...]
    component_labels: tuple[str, ...] = ()
    kinds: tuple[str, ...] = ()  # object kinds that have it; () = every kind
    description: str = ""


_REGISTRY: dict[str, PropertySpec] = {}


def register_property(spec: PropertySpec) -> PropertySpec:
    """Add a property to the registry (idempotent for an identical spec)."""
    old = _REGISTRY.get(spec.name)
    if old is not None and old != spec:
        raise ValueError(f"property {spec.name!r} is already registered differently")
    _REGISTRY[spec.name] = spec
    return spec


def property_spec(name: str) -> PropertySpec:
    """The spec of a property (KeyError listing the known names)."""
    try:
        return _REGISTRY[name]
    except KeyError:
        raise KeyError(f"unknown property {name!r}; known: {', '.join(sorted(_REGISTRY))}") from None


def all_properties() -> tuple[PropertySpec, ...]:
    """Every registered property, in registration order."""
    return tuple(_REGISTRY.values())


register_property(PropertySpec("location", 3, (0.0, 0.0, 0.0), ("X", "Y", "Z"),
                               description="position in the parent's space"))
register_property(PropertySpec("rotation_euler", 3, (0.0, 0.0, 0.0), ("X", "Y", "Z"),
                               description="Euler angles in radians, in the object's rotation_mode"))
register_property(PropertySpec("rotation_quaternion", 4, (1.0, 0.0, 0.0, 0.0), ("W", "X", "Y", "Z"),
                               description="unit quaternion (w, x, y, z), used when rotation_mode is 'quaternion'"))
register_property(PropertySpec("scale", 3, (1.0, 1.0, 1.0), ("X", "Y", "Z")))
register_property(PropertySpec("color", 4, (0.8, 0.8, 0.8, 1.0), ("R", "G", "B", "A"),
                               description="base colour and opacity, linear RGBA"))
register_property(PropertySpec("path_progress", 1, (0.0,), ("Progress",),
                               description="position along the followed path, 0 at its start to 1 at its end "
                                           "(see data['follow_path'] and core.paths.follow_path)"))
register_property(PropertySpec("morph_weight", 0, (), kinds=("morph_mesh",),
                               description="blend-shape weights, one per morph target named by "
                                           "component_names['morph_weight'] (see core.mesh.morph)"))
register_property(PropertySpec("morph_state", 1, (0.0,), ("State",), kinds=("morph_sequence",),
                               description="fractional index into a morph sequence's states: 1.25 is a quarter "
                                           "of the way from state 1 to state 2 (see core.mesh.morph_sequence)"))
register_property(PropertySpec("flipbook_frame", 1, (0.0,), ("Frame",), kinds=("mesh", "billboard"),
                               description="flipbook position in frames, used when data['flipbook'] has timing "
                                           "'flipbook_frame' (key it with constant interpolation; see core.texture.flipbook)"))
register_property(PropertySpec("uv_offset", 2, (0.0, 0.0), ("U", "V"), kinds=("mesh", "billboard"),
                               description="texture-coordinate offset, in image widths/heights (see core.texture.uv_transform)"))
register_property(PropertySpec("uv_scale", 2, (1.0, 1.0), ("U", "V"), kinds=("mesh", "billboard"),
                               description="texture-coordinate scale about the image centre (2 = the image twice)"))
register_property(PropertySpec("uv_rotation", 1, (0.0,), ("Angle",), kinds=("mesh", "billboard"),
                               description="texture-coordinate rotation about the image centre, radians"))
register_property(PropertySpec("strip_influence", 0, (),
                               description="the influence (0..1) of each clip-layer strip of the object, one per strip "
                                           "named by component_names['strip_influence'] (see core.actions.strips)"))
