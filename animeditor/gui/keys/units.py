"""Display units: which stored values are shown in other units, decided once.

Euler rotations are stored in radians and shown in degrees, as Blender shows them; every other
property is shown as stored. The properties panel (object fields, key values) and the curve editor
(its y axis) both ask :func:`display_scale`: ``shown = stored * scale``, ``stored = shown / scale``.
"""

from __future__ import annotations

import math

from animeditor.core.target import parse_target

DEG_PER_RAD = 180.0 / math.pi


def display_scale(prop: str) -> float:
    """Shown units per stored unit of property ``prop``: degrees per radian for ``rotation_euler``, else 1."""
    return DEG_PER_RAD if prop == "rotation_euler" else 1.0


def target_display_scale(target: str) -> float:
    """:func:`display_scale` of the property a curve's target animates (1 for a target that does not parse)."""
    try:
        return display_scale(parse_target(target).property)
    except ValueError:
        return 1.0


__all__ = ["DEG_PER_RAD", "display_scale", "target_display_scale"]
