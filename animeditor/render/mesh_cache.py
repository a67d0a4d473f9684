"""The meshes the draw list names, cached: primitives by their parameters, mesh files by resolved
path + modification time + size.

Consecutive frames so hand the renderer the *same* Mesh objects (the GPU uploads nothing) and never
read a file unless it changed on disk; a file that cannot be used is remembered as its AssetError,
so it is not read again every frame either. Used by ``build`` (mesh objects: :func:`object_mesh`), ``morph_build`` (the
meshes morph references name) and ``skin_build``.
"""

from __future__ import annotations

from collections import OrderedDict
from pathlib import Path
from typing import Any, Mapping

from animeditor.core.document import Document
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


def file_stamp(path: Path, what: str = "mesh file") -> tuple[str, int, int]:
    """(real path, mtime in ns, size) of a file, the key of its cache entries; AssetError if it
    cannot be looked at."""
    try:
        real = Path(path).resolve()
        stat = real.stat()
    except FileNotFoundError:
        raise AssetError(f"{what} {str(path)!r} does not exist", reason="does not exist") from None
    except (OSError, RuntimeError, ValueError) as error:   # a link loop, no permission, a NUL byte
        reason = f"cannot be read ({getattr(error, 'strerror', None) or error})"
        raise AssetError(f"{what} {str(path)!r}: {reason}", reason=reason) from None
    return (str(real), stat.st_mtime_ns, stat.st_size)


def cached_or_raise(cache: OrderedDict, key: Any, load, limit: int = CACHE_LIMIT) -> Any:
    """``cache[key]``, else ``load()`` remembered. An AssetError is remembered too and raised again
    on every later call, so a broken file is read once per version, not once per frame."""
    got = cache.get(key)
    if got is None:
        try:
            got = load()
        except AssetError as error:
            got = error
        remember(cache, key, got, limit)
    else:
        cache.move_to_end(key)
    if isinstance(got, AssetError):
        raise got.with_traceback(None)
    return got


def file_mesh(path: Path) -> Mesh:
    """The Mesh in ``path``, loaded again only when the file's mtime or size changed (AssetError if
    unusable, remembered like a mesh: a broken file is not read again until it changes)."""
    key = file_stamp(path)
    return cached_or_raise(_FILE_CACHE, key, lambda: load_mesh(Path(key[0])))




def object_mesh(document: Document, object_id: str) -> Mesh | None:
    """The mesh a ``"mesh"`` object draws (None when it names none); raises AssetError/ValueError if unusable."""
    ref = document.objects[object_id].data.get("mesh")
    if ref is None:
        return None
    if "primitive" in ref:
        return primitive_mesh(ref)
    asset_id = ref.get("asset")
    if asset_id not in document.assets:
        raise AssetError(f"object {object_id!r} uses mesh asset {asset_id!r}, which the project does not have")
    return file_mesh(document.resolve_asset(asset_id))


__all__ = ["CACHE_LIMIT", "cached_or_raise", "file_mesh", "file_stamp", "object_mesh", "primitive_mesh", "remember"]
