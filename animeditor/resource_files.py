"""The files the program reads at run time — the project schema and the GLSL shaders — wherever it is installed.

The repository keeps them in its top-level ``resources/`` folder. A wheel ships that folder inside the
package as ``animeditor/resources`` (see ``setup.py``); an editable install and a source checkout
read it from beside the package. :func:`resource_path` looks in the package first, through
``importlib.resources``, then beside it. Imports nothing of animeditor, so every layer may use it.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


class ResourceMissingError(RuntimeError):
    """A file the program needs is not part of this installation."""


def resource_root() -> Path:
    """The folder holding ``schema/`` and ``shaders/``: ``animeditor/resources`` in a wheel, else ``resources/``."""
    packaged = resources.files("animeditor").joinpath("resources")
    if packaged.is_dir():
        return Path(str(packaged))
    beside = Path(__file__).resolve().parent.parent / "resources"
    if beside.is_dir():
        return beside
    raise ResourceMissingError(f"the program's resources are missing from this installation: neither {packaged} "
                               f"nor {beside} exists (reinstall animeditor)")


def resource_path(*parts: str) -> Path:
    """A file or folder under the resource root, e.g. ``resource_path("schema", "project.schema.json")``."""
    path = resource_root().joinpath(*parts)
    if not path.exists():
        raise ResourceMissingError(f"the program's resource {'/'.join(parts)} is missing from this installation "
                                   f"(looked in {path.parent}; reinstall animeditor)")
    return path
