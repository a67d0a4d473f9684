"""ProjectError: every problem of a project file, each naming its JSON path."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Problem:
    """One problem: ``path`` like ``curves.c3.keys[5].t``, what was expected, what was found."""

    path: str
    expected: str
    found: str

    def __str__(self) -> str:
        where = self.path or "(file)"
        return f"{where}: expected {self.expected}, found {self.found}"


class ProjectError(ValueError):
    """A project file could not be loaded; ``problems`` lists every problem found."""

    def __init__(self, problems: list[Problem], source: str | None = None) -> None:
        self.problems = list(problems)
        self.source = source
        head = f"{source}: " if source else ""
        if len(self.problems) == 1:
            message = head + str(self.problems[0])
        else:
            message = head + f"{len(self.problems)} problems:\n" + "\n".join(f"  {p}" for p in self.problems)
        super().__init__(message)


def describe(value: object) -> str:
    """A short description of a JSON value for 'found ...' (type and, when short, the value)."""
    if isinstance(value, float) and type(value) is not float:  # an oversized integer literal: says so itself
        return repr(value)
    kinds = {dict: "an object", list: "an array", str: "a string", bool: "a boolean",
             int: "a number", float: "a number", type(None): "null"}
    kind = kinds.get(type(value), type(value).__name__)
    text = repr(value)
    if isinstance(value, (dict, list)) or len(text) > 40:
        return kind
    return f"{kind} {text}"
