"""The meshes the draw list names, cached: primitives by their parameters, mesh files by resolved
path + modification time + size.

Consecutive frames so hand the renderer the *same* Mesh objects (the GPU uploads nothing) and never
read a file unless it changed on disk. Used by ``build`` (mesh objects) and ``morph_build`` (the
meshes morph references name).
"""

from __future__ import annotations

from collections import OrderedDict
from pathlib import Path
from typing import Any, Mapping

from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.primitives import make_primitive
from animeditor.io.media.meshes import AssetError, load_mesh

_PRIMITIVE_CACHE: OrderedDict[tuple, Mesh] = OrderedDict()
_FILE_CACHE: OrderedDict[tuple, Mesh] = OrderedDict()
CACHE_LIMIT = 64


def remember(cache: OrderedDict, key: Any, value: Any, limit: int = CACHE_LIMIT) -> Any:
    """Store ``value`` as the most recent entry of the LRU ``cache`` (at most ``limit`` entries)."""
    cache[key] = value
    cache.move_to_end(key)
    while len(cache) > limit:
        cache.popitem(last=False)
    return value


def primitive_mesh(spec: Mapping[str, Any]) -> Mesh:
    """The Mesh of a ``{"primitive": name, **params}`` reference, built once per distinct spec."""
    name = spec["primitive"]
    params = {k: v for k, v in spec.items() if k != "primitive"}
    key = (name, tuple(sorted(params.items())))
    mesh = _PRIMITIVE_CACHE.get(key)
    if mesh is None:
        mesh = remember(_PRIMITIVE_CACHE, key, make_primitive(name, **params))
    return mesh


def file_mesh(path: Path) -> Mesh:
    """The Mesh in ``path``, loaded again only when the file's mtime or size changed (AssetError if unusable)."""
    path = Path(path).resolve()
    try:
        stat = path.stat()
    except OSError:
        raise AssetError(f"mesh file {str(path)!r} does not exist") from None
    key = (str(path), stat.st_mtime_ns, stat.st_size)
    mesh = _FILE_CACHE.get(key)
    if mesh is None:
        mesh = remember(_FILE_CACHE, key, load_mesh(path))
    return mesh


__all__ = ["CACHE_LIMIT", "file_mesh", "primitive_mesh", "remember"]
