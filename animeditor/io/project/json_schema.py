"""A small JSON Schema validator for the subset our project schema uses.

The loader validates project files against ``resources/schema/project.schema.json`` itself, so the
schema is the one description of the format; this interpreter keeps start-up light (no jsonschema
import) and reports every problem with a dotted JSON path (``curves.c3.keys[5].t``). The tests
cross-check it against the ``jsonschema`` package. Supported keywords: type, enum, const,
required, properties, additionalProperties, propertyNames, items, minItems, maxItems, minimum,
maximum, exclusiveMinimum, minLength, pattern, oneOf, $ref (local ``#/$defs/...``).
"""

from __future__ import annotations

import json
import math
import re
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable

from animeditor.io.project.errors import Problem, describe
from animeditor.resource_files import ResourceMissingError, resource_path

SCHEMA_PARTS = ("schema", "project.schema.json")  # under the resource root (animeditor.resource_files)

# Every number of a project, wherever the schema has no tighter bound: beyond it animation math loses
# all precision (and squares overflow), so such a value is a problem at its path, not a crash later.
NUMBER_BOUND = 1e12
# Every string (names, ids, paths), wherever the schema has no tighter bound: nothing a project names needs more.
STRING_BOUND = 4096

_TYPE_NAMES = {"object": "an object", "array": "an array", "string": "a string", "number": "a finite number",
               "integer": "an integer", "boolean": "a boolean", "null": "null"}


@lru_cache(maxsize=1)
def project_schema() -> dict:
    """The project file's JSON Schema (read once)."""
    path = resource_path(*SCHEMA_PARTS)
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ResourceMissingError(f"the project schema cannot be read from the installation: {path}") from exc


def join_path(base: str, key: str | int) -> str:
    """``join_path("curves", "c3") == "curves.c3"``; ints become ``[i]``."""
    if isinstance(key, int):
        return f"{base}[{key}]"
    return f"{base}.{key}" if base else key


def _is_type(value: Any, name: str) -> bool:
    if name == "object":
        return isinstance(value, dict)
    if name == "array":
        return isinstance(value, list)
    if name == "string":
        return isinstance(value, str)
    if name == "boolean":
        return isinstance(value, bool)
    if name == "null":
        return value is None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    if isinstance(value, float) and not math.isfinite(value):
        return False
    if name == "integer":
        return isinstance(value, int) or float(value).is_integer()
    return True


class Validator:
    """Validate JSON values against a schema, collecting :class:`Problem` s.

    ``array_hooks`` maps a ``$ref`` used as ``items`` (e.g. ``#/$defs/key``) to a function
    ``hook(values, path) -> bool`` that may validate a whole array quickly; when it returns True the
    items are taken as valid, else they are validated one by one.
    """

    def __init__(self, schema: dict, array_hooks: dict[str, Callable[[list, str], bool]] | None = None) -> None:
        self.schema = schema
        self.array_hooks = array_hooks or {}

    def validate(self, value: Any, path: str = "") -> list[Problem]:
        problems: list[Problem] = []
        self._check(value, self.schema, path, problems)
        return problems

    def _resolve(self, ref: str) -> dict:
        node: Any = self.schema
        for part in ref.lstrip("#/").split("/"):
            node = node[part]
        return node

    def _check(self, value: Any, schema: dict, path: str, out: list[Problem]) -> None:
        if "$ref" in schema:
            self._check(value, self._resolve(schema["$ref"]), path, out)
            return
        if "oneOf" in schema:
            matches = [s for s in schema["oneOf"] if not self.validate_sub(value, s, path)]
            if len(matches) != 1:
                out.append(Problem(path, " or ".join(_expect(s) for s in schema["oneOf"]), describe(value)))
                return
        if "const" in schema and value != schema["const"]:
            out.append(Problem(path, repr(schema["const"]), describe(value)))
            return
        if "enum" in schema and not (isinstance(value, str) and value in schema["enum"]):
            out.append(Problem(path, "one of " + ", ".join(map(str, schema["enum"])), describe(value)))
            return
        kind = schema.get("type")
        if kind is not None and not _is_type(value, kind):
            out.append(Problem(path, _TYPE_NAMES[kind], _describe_bad(value)))
            return
        if isinstance(value, dict):
            self._check_object(value, schema, path, out)
        elif isinstance(value, list):
            self._check_array(value, schema, path, out)
        elif isinstance(value, str):
            if len(value) > schema.get("maxLength", STRING_BOUND):
                limit = schema.get("maxLength", STRING_BOUND)
                out.append(Problem(path, f"a string of at most {limit} characters", f"a string of {len(value)}"))
            elif len(value) < schema.get("minLength", 0):
                out.append(Problem(path, f"a string of at least {schema['minLength']} characters", describe(value)))
            elif "pattern" in schema and not _pattern(schema["pattern"]).search(value):
                out.append(Problem(path, schema.get("description") or f"a string matching {schema['pattern']}",
                                   describe(value)))
        elif kind in ("number", "integer"):
            if abs(value) > NUMBER_BOUND:
                out.append(Problem(path, f"a number of magnitude at most {NUMBER_BOUND:g}", describe(value)))
                return
            if "minimum" in schema and value < schema["minimum"]:
                out.append(Problem(path, f"a number ≥ {schema['minimum']}", describe(value)))
            if "maximum" in schema and value > schema["maximum"]:
                out.append(Problem(path, f"a number ≤ {schema['maximum']}", describe(value)))
            if "exclusiveMinimum" in schema and value <= schema["exclusiveMinimum"]:
                out.append(Problem(path, f"a number > {schema['exclusiveMinimum']}", describe(value)))

    def validate_sub(self, value: Any, schema: dict, path: str) -> list[Problem]:
        out: list[Problem] = []
        self._check(value, schema, path, out)
        return out

    def _check_object(self, value: dict, schema: dict, path: str, out: list[Problem]) -> None:
        for name in schema.get("required", ()):
            if name not in value:
                out.append(Problem(join_path(path, name), "a value (required)", "nothing"))
        props = schema.get("properties", {})
        extra = schema.get("additionalProperties", True)
        names = schema.get("propertyNames")
        for key, item in value.items():
            sub = join_path(path, key)
            if names is not None:
                self._check(key, names, sub, out)
            if key in props:
                self._check(item, props[key], sub, out)
            elif extra is False:
                allowed = ", ".join(props) or "no fields"
                out.append(Problem(sub, f"only the fields {allowed}", f"an unknown field {key!r}"))
            elif isinstance(extra, dict):
                self._check(item, extra, sub, out)

    def _check_array(self, value: list, schema: dict, path: str, out: list[Problem]) -> None:
        if len(value) < schema.get("minItems", 0):
            out.append(Problem(path, f"at least {schema['minItems']} items", f"{len(value)}"))
        if "maxItems" in schema and len(value) > schema["maxItems"]:
            out.append(Problem(path, f"at most {schema['maxItems']} items", f"{len(value)}"))
        items = schema.get("items")
        if items is None:
            return
        hook = self.array_hooks.get(items.get("$ref", ""))
        if hook is not None and hook(value, path):
            return
        for i, item in enumerate(value):
            self._check(item, items, f"{path}[{i}]", out)


def _describe_bad(value: Any) -> str:
    if isinstance(value, float) and type(value) is not float:  # an oversized integer literal (load.OversizedNumber)
        return repr(value)
    if isinstance(value, float) and not math.isfinite(value):
        return f"{value!r} (NaN and infinities are not allowed)"
    return describe(value)


def _expect(schema: dict) -> str:
    if "type" in schema:
        return _TYPE_NAMES[schema["type"]]
    return "a valid value"


@lru_cache(maxsize=64)
def _pattern(pattern: str) -> re.Pattern:
    return re.compile(pattern)
