"""Target paths: which property of which object a track drives.

A target path is ``"<object_id>/<property>"`` with an optional component in brackets:
``"ball/location[0]"``, ``"face/morph_weight[smile]"``, ``"fire/flipbook_frame"``. Components are
either an integer index or a name (morph targets are addressed by name). Properties, not
transformations: an object assembles its transform from its evaluated properties.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

_TARGET_RE = re.compile(r"^(?P<object>[^/\[\]]+)/(?P<property>[A-Za-z_][A-Za-z0-9_]*)(?:\[(?P<component>[^\[\]]+)\])?$")


@dataclass(frozen=True, slots=True)
class Target:
    """A parsed target path; ``component`` is an int index, a str name, or None."""

    object_id: str
    property: str
    component: int | str | None = None

    def __str__(self) -> str:
        if self.component is None:
            return f"{self.object_id}/{self.property}"
        return f"{self.object_id}/{self.property}[{self.component}]"


def parse_target(path: str) -> Target:
    """Parse ``"obj/prop[i]"``; raise ValueError saying what a target path looks like."""
    m = _TARGET_RE.match(path) if isinstance(path, str) else None
    if m is None:
        raise ValueError(f"target path {path!r} is not of the form 'object/property' or "
                         f"'object/property[component]'")
    comp = m.group("component")
    component: int | str | None
    if comp is None:
        component = None
    elif comp.isdigit():
        component = int(comp)
    else:
        component = comp
    return Target(m.group("object"), m.group("property"), component)


def format_target(object_id: str, prop: str, component: int | str | None = None) -> str:
    """The inverse of :func:`parse_target`."""
    return str(Target(object_id, prop, component))
