"""glTF meshes as core ``Mesh`` values, and single-mesh ``.glb`` files for mesh assets.

An imported glTF mesh (all its triangle primitives merged) is written beside the project as a
small ``.glb`` of one node and one mesh, which :func:`animeditor.io.meshes.load_mesh` reads back
like any other mesh file: positions, normals and texture coordinates survive as float32.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from animeditor.core.mesh import Mesh, concatenate
from animeditor.io.atomic_write import write_atomic
from animeditor.io.gltf_buffer import (
    ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, FLOAT, UNSIGNED_INT, UNSIGNED_SHORT, BufferBuilder, GltfFormatError, glb_bytes,
    read_accessor,
)

TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = 4, 5, 6


def _triangles(mode: int, indices: np.ndarray) -> np.ndarray | None:
    """(m, 3) triangles of a primitive's index list in ``mode`` (None for points and lines)."""
    if mode == TRIANGLES:
        return indices[: indices.shape[0] // 3 * 3].reshape(-1, 3)
    if mode == TRIANGLE_STRIP and indices.shape[0] >= 3:
        i = np.arange(indices.shape[0] - 2)
        tri = np.stack([indices[i], indices[i + 1], indices[i + 2]], axis=1)
        tri[1::2] = tri[1::2][:, [1, 0, 2]]   # every other triangle of a strip is wound the other way
        return tri
    if mode == TRIANGLE_FAN and indices.shape[0] >= 3:
        i = np.arange(1, indices.shape[0] - 1)
        return np.stack([np.full(i.shape[0], indices[0]), indices[i], indices[i + 1]], axis=1)
    return None


def primitive_mesh(gltf: dict, buffers: list[bytes], primitive: dict, name: str) -> Mesh | None:
    """One glTF primitive as a Mesh (v of the texture coordinates flipped back to OpenGL's bottom-left
    origin), or None when it has no triangles."""
    attributes = primitive.get("attributes", {})
    if "POSITION" not in attributes:
        return None
    positions = read_accessor(gltf, buffers, attributes["POSITION"])
    count = positions.shape[0]
    indices = (read_accessor(gltf, buffers, primitive["indices"])[:, 0].astype(np.int64) if "indices" in primitive
               else np.arange(count, dtype=np.int64))
    faces = _triangles(int(primitive.get("mode", TRIANGLES)), indices)
    if faces is None or faces.shape[0] == 0:
        return None
    if faces.max() >= count:
        raise GltfFormatError(f"mesh {name!r}: an index reaches vertex {int(faces.max())} of {count}")
    uvs = None
    if "TEXCOORD_0" in attributes:
        uvs = read_accessor(gltf, buffers, attributes["TEXCOORD_0"])[:, :2].copy()
        uvs[:, 1] = 1.0 - uvs[:, 1]
    if "NORMAL" in attributes:
        normals = read_accessor(gltf, buffers, attributes["NORMAL"])
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        normals = np.divide(normals, length, out=np.tile([0.0, 1.0, 0.0], (count, 1)), where=length > 0)
        return Mesh(positions, normals, uvs, faces, name)
    return Mesh.from_triangles(positions, faces, uvs=uvs, name=name)


def gltf_mesh(gltf: dict, buffers: list[bytes], mesh_index: int) -> tuple[Mesh | None, list[int], list[str]]:
    """Mesh ``mesh_index`` with its triangle primitives merged; the material of each primitive kept;
    and warnings about what was left out."""
    spec = gltf["meshes"][mesh_index]
    name = spec.get("name") or f"mesh{mesh_index}"
    parts, materials, warnings = [], [], []
    for p, primitive in enumerate(spec.get("primitives", [])):
        mesh = primitive_mesh(gltf, buffers, primitive, name)
        if mesh is None:
            warnings.append(f"mesh {name!r} primitive {p}: no triangles (mode {primitive.get('mode', 4)}); left out")
            continue
        parts.append(mesh)
        materials.append(primitive.get("material", -1))
    if not parts:
        return None, materials, warnings
    if len(parts) > 1 and len({m.uvs is None for m in parts}) > 1:
        warnings.append(f"mesh {name!r}: some primitives have texture coordinates and some do not; dropped them")
    merged = parts[0] if len(parts) == 1 else concatenate(parts, name)
    return merged, materials, warnings


def mesh_glb_bytes(mesh: Mesh) -> bytes:
    """A minimal GLB holding ``mesh`` alone (one scene, one node, one mesh, a plain material)."""
    b = BufferBuilder()
    normals = mesh.normals.astype(np.float32)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    attributes = {"POSITION": b.add_accessor(mesh.positions, FLOAT, target=ARRAY_BUFFER, bounds=True),
                  "NORMAL": b.add_accessor(normals, FLOAT, target=ARRAY_BUFFER)}
    if mesh.uvs is not None:
        uv = np.array(mesh.uvs)
        uv[:, 1] = 1.0 - uv[:, 1]
        attributes["TEXCOORD_0"] = b.add_accessor(uv, FLOAT, target=ARRAY_BUFFER)
    index_type = UNSIGNED_SHORT if mesh.vertex_count <= 65535 else UNSIGNED_INT
    indices = b.add_accessor(mesh.faces.reshape(-1), index_type, target=ELEMENT_ARRAY_BUFFER)
    gltf: dict[str, Any] = {
        "asset": {"version": "2.0", "generator": "animeditor"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"name": mesh.name or "mesh", "mesh": 0}],
        # A plain material: trimesh only keeps texture coordinates of primitives that have one.
        "materials": [{"name": "default", "pbrMetallicRoughness": {"metallicFactor": 0.0}}],
        "meshes": [{"name": mesh.name or "mesh", "primitives": [{"attributes": attributes, "indices": indices,
                                                                 "material": 0}]}],
        "accessors": b.accessors, "bufferViews": b.buffer_views, "buffers": [{"byteLength": b.byte_length}],
    }
    return glb_bytes(gltf, b.data())


def write_mesh_glb(mesh: Mesh, path: str | Path) -> None:
    """Write ``mesh`` as a single-mesh ``.glb`` (atomically)."""
    write_atomic(Path(path), mesh_glb_bytes(mesh))


__all__ = ["gltf_mesh", "mesh_glb_bytes", "primitive_mesh", "write_mesh_glb"]
