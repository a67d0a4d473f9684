"""Migrations of project files from older format versions to the current one.

Each entry of ``MIGRATIONS`` turns version ``v`` (its key) into ``v + 1``; loading applies them in
order before validation. Version 1 is the first released format, so the table is empty until the
format changes; the mechanism is exercised by the tests with a registered example migration.
"""

from __future__ import annotations

from typing import Any, Callable

FORMAT = "animeditor-project"
FORMAT_VERSION = 1

MIGRATIONS: dict[int, Callable[[dict[str, Any]], dict[str, Any]]] = {}


def migrate(raw: dict[str, Any]) -> dict[str, Any]:
    """Apply the migrations from ``raw["format_version"]`` up to FORMAT_VERSION (returns a new dict)."""
    version = raw["format_version"]
    while version < FORMAT_VERSION:
        step = MIGRATIONS.get(version)
        if step is None:
            break  # no migration known: validation then names whatever does not fit
        raw = step(dict(raw))
        version += 1
        raw["format_version"] = version
    return raw
