"""Loading mesh files (OBJ, PLY, STL, OFF, glTF/GLB) into core ``Mesh`` values.

This is the only module that imports trimesh, and it does so inside the functions: trimesh (and the
scipy/networkx it may pull in) costs noticeable start-up time that the editor should only pay when
a project actually uses a mesh file.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from animeditor.core.mesh.mesh import Mesh, concatenate

SUPPORTED_SUFFIXES: tuple[str, ...] = (".obj", ".ply", ".stl", ".off", ".gltf", ".glb")


class AssetError(ValueError):
    """A mesh or image file that cannot be used; the message names the file and the problem."""


def _check_path(path: str | Path) -> Path:
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in SUPPORTED_SUFFIXES:
        raise AssetError(
            f"mesh file {str(path)!r}: unsupported format {suffix or '(no extension)'!r}; "
            f"expected one of {', '.join(SUPPORTED_SUFFIXES)}"
        )
    if not path.exists():
        raise AssetError(f"mesh file {str(path)!r} does not exist")
    if not path.is_file():
        raise AssetError(f"mesh file {str(path)!r} is not a regular file")
    if path.stat().st_size == 0:
        raise AssetError(f"mesh file {str(path)!r} is empty (0 bytes)")
    return path


def _to_mesh(geometry: object, transform: np.ndarray, name: str, path: Path) -> Mesh | None:
    """One trimesh geometry placed by its node's (4, 4) transform; None for geometry without surfaces."""
    import trimesh

    if not isinstance(geometry, trimesh.Trimesh):
        return None
    faces = np.asarray(geometry.faces)
    if faces.size == 0:
        return None
    if faces.ndim != 2 or faces.shape[1] != 3:
        raise AssetError(f"mesh file {str(path)!r}: node {name!r} has faces of shape {faces.shape}; expected triangles")
    positions = np.asarray(geometry.vertices, dtype=np.float64)
    # trimesh returns the file's normals when it has them and area-weighted ones otherwise.
    normals = np.asarray(geometry.vertex_normals, dtype=np.float64)
    uv = getattr(geometry.visual, "uv", None)
    uvs = None if uv is None or len(uv) != len(positions) else np.asarray(uv, dtype=np.float64)
    try:
        mesh = Mesh(positions, normals, uvs, faces, name)
    except ValueError as error:
        raise AssetError(f"mesh file {str(path)!r}: {error}") from None
    if not np.allclose(transform, np.eye(4)):
        mesh = mesh.transformed(transform)
    return mesh


def load_meshes(path: str | Path) -> list[Mesh]:
    """Every triangle mesh in the file, one per scene node, each placed by its node's world transform.

    Polygons are triangulated by the loader; points and lines are skipped. Raises AssetError for a
    missing, empty, unreadable or unsupported file, or one with no triangles at all.
    """
    path = _check_path(path)
    import trimesh

    try:
        scene = trimesh.load_scene(str(path), process=False)
    except Exception as error:  # trimesh raises anything from ValueError to struct.error on bad bytes
        raise AssetError(f"mesh file {str(path)!r} could not be read as {path.suffix.lower()} "
                         f"({type(error).__name__}: {error})") from None
    meshes = []
    kinds = set()
    for node in scene.graph.nodes_geometry:
        transform, geometry_name = scene.graph[node]
        geometry = scene.geometry.get(geometry_name)
        kinds.add(type(geometry).__name__)
        mesh = _to_mesh(geometry, np.asarray(transform, dtype=np.float64), str(node), path)
        if mesh is not None:
            meshes.append(mesh)
    if not meshes:
        if kinds:
            found = f"only {', '.join(sorted(kinds))} geometry"
        else:
            found = f"nothing readable (is it corrupt, or not really {path.suffix.lower()}?)"
        raise AssetError(f"mesh file {str(path)!r} contains no triangles; found {found}")
    return meshes


def load_mesh(path: str | Path) -> Mesh:
    """The whole file as one mesh (all scene nodes merged with their transforms), named after the file."""
    meshes = load_meshes(path)
    name = Path(path).stem
    if len(meshes) == 1:
        only = meshes[0]
        return Mesh(only.positions, only.normals, only.uvs, only.faces, name)
    return concatenate(meshes, name)
