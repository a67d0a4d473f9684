"""Target paths: which property of which object a track drives.

A target path is ``"<object_id>/<property>"`` with an optional component in brackets:
``"ball/location[0]"``, ``"face/morph_weight[smile]"``, ``"fire/flipbook_frame"``. Components are
either an integer index or a name (morph targets are addressed by name). A bone of an armature is
named between the object and the property: ``"rig/bones[forearm]/rotation_euler[2]"``,
``"rig/bones[forearm]/rotation_quaternion"`` (a bone name holds no ``/``, ``[`` or ``]``). Properties, not
transformations: an object assembles its transform from its evaluated properties.

This module is the only one that knows the syntax: code that needs a part of a target path asks
:func:`parse_target` (cached: the same few thousand paths are parsed again and again) or
:func:`target_object_id`, never splits the string itself.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

_TARGET_RE = re.compile(r"^(?P<object>[^/\[\]]+)(?:/bones\[(?P<bone>[^/\[\]]+)\])?/(?P<property>[A-Za-z_][A-Za-z0-9_]*)(?:\[(?P<component>[^\[\]]+)\])?$")


@dataclass(frozen=True, slots=True)
class Target:
    """A parsed target path; ``component`` is an int index, a str name, or None; ``bone`` the bone's
    name when the path names a bone of the armature ``object_id``, else None."""

    object_id: str
    property: str
    component: int | str | None = None
    bone: str | None = None

    @property
    def owner(self) -> str:
        """What owns the property: the object id, or ``"<object>/bones[<bone>]"`` for a bone (the
        path up to the property)."""
        return self.object_id if self.bone is None else f"{self.object_id}/bones[{self.bone}]"

    def __str__(self) -> str:
        if self.component is None:
            return f"{self.owner}/{self.property}"
        return f"{self.owner}/{self.property}[{self.component}]"


def parse_target(path: str) -> Target:
    """Parse ``"obj/prop[i]"``; raise ValueError saying what a target path looks like."""
    if not isinstance(path, str):
        raise ValueError(f"target path {path!r} is not of the form 'object/property' or "
                         f"'object/property[component]'")
    return _parse(path)


@lru_cache(maxsize=65536)
def _parse(path: str) -> Target:
    m = _TARGET_RE.match(path)
    if m is None:
        raise ValueError(f"target path {path!r} is not of the form 'object/property', "
                         f"'object/property[component]' or 'armature/bones[bone]/property[component]'")
    comp = m.group("component")
    component: int | str | None
    if comp is None:
        component = None
    elif comp.isdigit():
        component = int(comp)
    else:
        component = comp
    return Target(m.group("object"), m.group("property"), component, m.group("bone"))


def target_object_id(path: object) -> str | None:
    """The id of the object a target path names, or None when it names none.

    For a well-formed path this is ``parse_target(path).object_id``. For a malformed one (a file
    being checked) it is the text before the first ``/``, what the path meant to name, so a checker
    can report a missing object beside the malformed property; None for a non-string or a path
    without ``/``.
    """
    if not isinstance(path, str):
        return None
    try:
        return parse_target(path).object_id
    except ValueError:
        head, slash, _ = path.partition("/")
        return head if slash else None


def format_target(object_id: str, prop: str, component: int | str | None = None, bone: str | None = None) -> str:
    """The inverse of :func:`parse_target`."""
    return str(Target(object_id, prop, component, bone))


def bone_owner(object_id: str, bone: str) -> str:
    """The owner prefix of a bone's channels, ``"<object>/bones[<bone>]"``."""
    return f"{object_id}/bones[{bone}]"
