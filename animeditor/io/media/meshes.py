"""Loading mesh files (OBJ, PLY, STL, OFF, glTF/GLB) into core ``Mesh`` values.

This is the only module that imports trimesh, and it does so inside the functions: trimesh (and the
scipy/networkx it may pull in) costs noticeable start-up time that the editor should only pay when
a project actually uses a mesh file.

Every file is validated as it is read, so a broken file is an :class:`AssetError` naming the file and
what is wrong, never a mesh that is silently fixed: every vertex coordinate finite, every face index
one of the file's vertices, at least one triangle. trimesh renumbers an OBJ's vertices and quietly
drops faces of fewer than three corners or wraps an index 0, so an OBJ's own text is checked first
(in its 1-based numbering: "vertex 3 (line 5) has a NaN coordinate", "face 7 (line 19) refers to
vertex 12; the file has 8 vertices"); every format's result is checked again after trimesh (vertex and
face numbers counted from 0 there). Nothing outside the file is read: OBJ material libraries and PLY
texture files are skipped (only geometry and texture coordinates are used), and a glTF's buffers and
images are checked to lie inside its folder (:mod:`animeditor.io.gltf`'s reader) before trimesh opens it.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from animeditor.core.mesh.mesh import Mesh, concatenate

SUPPORTED_SUFFIXES: tuple[str, ...] = (".obj", ".ply", ".stl", ".off", ".gltf", ".glb")


class AssetError(ValueError):
    """A mesh or image file that cannot be used; the message names the file and the problem.

    ``reason`` is the problem alone ("vertex 3 (line 5) has a NaN coordinate"), when the raiser
    gives it, for messages that name the file their own way; ``None`` otherwise.
    """

    def __init__(self, message: str, *, reason: str | None = None) -> None:
        super().__init__(message)
        self.reason = reason


def _bad_mesh(path: Path, reason: str) -> AssetError:
    return AssetError(f"mesh file {str(path)!r}: {reason}", reason=reason)


def _check_path(path: str | Path) -> Path:
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in SUPPORTED_SUFFIXES:
        reason = (f"unsupported format {suffix or '(no extension)'!r}; "
                  f"expected one of {', '.join(SUPPORTED_SUFFIXES)}")
        raise AssetError(f"mesh file {str(path)!r}: {reason}", reason=reason)
    try:
        path.stat()
    except FileNotFoundError:
        pass
    except (OSError, ValueError) as error:   # no permission to look, a name too long, a NUL byte
        raise _bad_mesh(path, f"cannot be read ({getattr(error, 'strerror', None) or error})") from None
    if not path.exists():
        raise AssetError(f"mesh file {str(path)!r} does not exist", reason="does not exist")
    if not path.is_file():
        raise AssetError(f"mesh file {str(path)!r} is not a regular file", reason="is not a regular file")
    if path.stat().st_size == 0:
        raise AssetError(f"mesh file {str(path)!r} is empty (0 bytes)", reason="is empty (0 bytes)")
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
    _check_arrays(path, name, positions, faces)
    # trimesh returns the file's normals when it has them and area-weighted ones otherwise.
    normals = np.asarray(geometry.vertex_normals, dtype=np.float64)
    uv = getattr(geometry.visual, "uv", None)
    uvs = None if uv is None or len(uv) != len(positions) else np.asarray(uv, dtype=np.float64)
    try:
        mesh = Mesh(positions, normals, uvs, faces, name)
    except ValueError as error:
        raise _bad_mesh(path, str(error)) from None
    if not np.allclose(transform, np.eye(4)):
        mesh = mesh.transformed(transform)
    return mesh


_KIND = {0: "a NaN", 1: "an infinite"}


def _check_arrays(path: Path, node: str, positions: np.ndarray, faces: np.ndarray) -> None:
    """What trimesh read, checked (vertex and face numbers from 0): finite vertices, faces in range."""
    where = f"node {node!r}: " if node and node not in (path.name, path.stem) else ""
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise _bad_mesh(path, f"{where}vertices of shape {positions.shape}; expected (n, 3)")
    finite = np.isfinite(positions).all(axis=1)
    if not finite.all():
        i = int(np.flatnonzero(~finite)[0])
        kind = _KIND[0] if np.isnan(positions[i]).any() else _KIND[1]
        raise _bad_mesh(path, f"{where}vertex {i} (counting from 0) has {kind} coordinate")
    if not np.issubdtype(faces.dtype, np.integer):
        raise _bad_mesh(path, f"{where}faces are not whole vertex numbers (dtype {faces.dtype})")
    n = len(positions)
    bad = (faces < 0) | (faces >= n)
    if bad.any():
        f = int(np.flatnonzero(bad.any(axis=1))[0])
        index = int(faces[f][bad[f]][0])
        raise _bad_mesh(path, f"{where}face {f} (counting from 0) refers to vertex {index}; the file has {n} vertices")


def _number(token: bytes) -> float | None:
    try:
        return float(token)
    except ValueError:
        return None


def _show(token: bytes) -> str:
    text = token.decode("utf-8", "replace")
    return repr(text if len(text) <= 40 else text[:37] + "...")


_CORNER_TAIL = re.compile(rb"/\S*")


def _obj_looks_valid(data: bytes) -> bool:
    """The common case checked in bulk (no Python loop per line): True when every ``v`` line has three
    finite numbers, every ``f`` line three or more corners and every corner a vertex number in 1..n.
    False means "look closer" (negative indices, extra vertex values, anything odd), not "invalid"."""
    lines = data.splitlines()
    if any(line[:1] in (b" ", b"\t") for line in lines):
        return False
    vertex_lines = [line[2:] for line in lines if line[:2] == b"v "]
    face_lines = [line[2:] for line in lines if line[:2] == b"f "]
    if not face_lines or min(map(len, map(bytes.split, face_lines))) < 3:
        return False
    tokens = b" ".join(vertex_lines).split()
    if len(tokens) != 3 * len(vertex_lines):
        return False
    try:
        coords = np.array(tokens, dtype=np.float64)
        corners = np.array(_CORNER_TAIL.sub(b"", b" ".join(face_lines)).split(), dtype=np.int64)
    except (ValueError, OverflowError):
        return False
    return bool(np.isfinite(coords).all()) and bool(corners.size) and 1 <= int(corners.min()) \
        and int(corners.max()) <= len(vertex_lines)


def check_obj_text(path: Path, data: bytes) -> None:
    """An OBJ file's own vertices and faces, checked before trimesh renumbers them (1-based, as
    the file counts): three finite coordinates per ``v``, at least three corners per ``f``, each
    naming a vertex of the file (negative indices count back from the vertices before the face).
    AssetError naming the vertex or face and its line."""
    if _obj_looks_valid(data):
        return
    vertices = faces = 0
    forward: list[tuple[int, int, int]] = []   # (face, line, index) naming vertices not yet read
    for line_no, raw in enumerate(data.splitlines(), 1):
        line = raw.strip()
        tag = line[:2]
        if tag in (b"v ", b"v\t"):
            vertices += 1
            coords = line.split()[1:4]
            if len(coords) < 3:
                raise _bad_mesh(path, f"vertex {vertices} (line {line_no}) has {len(coords)} coordinate"
                                      f"{'' if len(coords) == 1 else 's'}; expected 3")
            for token in coords:
                x = _number(token)
                if x is None:
                    raise _bad_mesh(path, f"vertex {vertices} (line {line_no}): {_show(token)} is not a number")
                if not np.isfinite(x):
                    raise _bad_mesh(path, f"vertex {vertices} (line {line_no}) has "
                                          f"{_KIND[0] if x != x else _KIND[1]} coordinate")
        elif tag in (b"f ", b"f\t"):
            faces += 1
            corners = line.split()[1:]
            if len(corners) < 3:
                raise _bad_mesh(path, f"face {faces} (line {line_no}) has {len(corners)} corner"
                                      f"{'' if len(corners) == 1 else 's'}; expected at least 3")
            for token in corners:
                head = token.split(b"/", 1)[0]
                try:
                    index = int(head)
                except ValueError:
                    raise _bad_mesh(path, f"face {faces} (line {line_no}): {_show(token)} is not a vertex "
                                          f"number") from None
                if index == 0:
                    raise _bad_mesh(path, f"face {faces} (line {line_no}) refers to vertex 0; OBJ vertices "
                                          f"count from 1")
                if index < 0 and vertices + 1 + index < 1:
                    raise _bad_mesh(path, f"face {faces} (line {line_no}) refers to vertex {index}, counting "
                                          f"back past the first of the {vertices} vertices before it")
                if index > vertices:
                    forward.append((faces, line_no, index))
    for face, line_no, index in forward:
        if index > vertices:
            raise _bad_mesh(path, f"face {face} (line {line_no}) refers to vertex {index}; the file has "
                                  f"{vertices} vertices")
    if faces == 0:
        reason = f"contains no triangles; the file has {vertices} vertices and no faces (f lines)"
        raise AssetError(f"mesh file {str(path)!r} {reason}", reason=reason)


def _check_gltf_files(path: Path) -> None:
    """A glTF's JSON, buffers and image uris checked by io.gltf's reader (inside its folder, regular
    files, sizes capped) before trimesh, which would follow any uri, opens it."""
    from animeditor.io.gltf.read import read_gltf

    try:
        read_gltf(path)
    except (ValueError, OSError) as error:   # GltfFormatError is a ValueError
        reason = getattr(error, "strerror", None) or str(error)
        prefix = f"{path}: "
        reason = reason[len(prefix):] if reason.startswith(prefix) else reason
        reason = f"could not be read as {path.suffix.lower()} ({' '.join(reason.split())})"
        raise AssetError(f"mesh file {str(path)!r} {reason}", reason=reason) from None


def load_meshes(path: str | Path) -> list[Mesh]:
    """Every triangle mesh in the file, one per scene node, each placed by its node's world transform.

    Polygons are triangulated by the loader; points and lines are skipped. Raises AssetError for a
    missing, empty, unreadable or unsupported file, or one with no triangles at all.
    """
    path = _check_path(path)
    suffix = path.suffix.lower()
    if suffix == ".obj":
        try:
            check_obj_text(path, path.read_bytes())
        except OSError as error:
            raise _bad_mesh(path, f"cannot be read ({error.strerror or error})") from None
    elif suffix in (".gltf", ".glb"):
        _check_gltf_files(path)
    import trimesh

    # Only geometry and texture coordinates are used: no OBJ material library or PLY texture file
    # (which could name any file on the disk) is opened. glTF keeps its materials: trimesh reads
    # TEXCOORD_0 only with them, and its uris were checked above.
    extra = {} if suffix in (".gltf", ".glb") else {"skip_materials": True}
    try:
        scene = trimesh.load_scene(str(path), process=False, **extra)
    except Exception as error:  # trimesh raises anything from ValueError to struct.error on bad bytes
        detail = " ".join(f"{type(error).__name__}: {error}".split())
        raise AssetError(f"mesh file {str(path)!r} could not be read as {suffix} ({detail})",
                         reason=f"could not be read as {suffix} ({detail})") from None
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
        raise AssetError(f"mesh file {str(path)!r} contains no triangles; found {found}",
                         reason=f"contains no triangles; found {found}")
    return meshes


def load_mesh(path: str | Path) -> Mesh:
    """The whole file as one mesh (all scene nodes merged with their transforms), named after the file."""
    meshes = load_meshes(path)
    name = Path(path).stem
    if len(meshes) == 1:
        only = meshes[0]
        return Mesh(only.positions, only.normals, only.uvs, only.faces, name)
    return concatenate(meshes, name)
