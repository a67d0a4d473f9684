"""glTF meshes as core ``Mesh`` values, and single-mesh ``.glb`` files for mesh assets.

An imported glTF mesh (all its triangle primitives merged) is written beside the project as a
small ``.glb`` of one node and one mesh, which :func:`animeditor.io.media.meshes.load_mesh` reads back
like any other mesh file: positions, normals and texture coordinates survive as float32.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from animeditor.core.mesh.mesh import Mesh, concatenate
from animeditor.io.atomic_write import write_atomic
from animeditor.io.gltf.buffer import (ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, FLOAT, UNSIGNED_INT, UNSIGNED_SHORT,
                                       BufferBuilder, glb_bytes)
from animeditor.io.gltf.read import GltfFormatError, read_attribute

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


def primitive_mesh(gltf: dict, buffers: list[bytes], primitive: dict, name: str, where: str = "") -> Mesh | None:
    """One glTF primitive as a Mesh (v of the texture coordinates flipped back to OpenGL's bottom-left
    origin), or None when it has no triangles. ``where``: the primitive's JSON pointer, for messages."""
    where = where or f"mesh {name!r}"
    attributes = primitive.get("attributes", {})
    if "POSITION" not in attributes:
        return None
    positions = read_attribute(gltf, buffers, attributes["POSITION"], 3, None, f"{where}/attributes/POSITION")
    count = positions.shape[0]
    indices = (read_attribute(gltf, buffers, primitive["indices"], 1, None, f"{where}/indices")[:, 0].astype(np.int64)
               if "indices" in primitive else np.arange(count, dtype=np.int64))
    faces = _triangles(int(primitive.get("mode", TRIANGLES)), indices)
    if faces is None or faces.shape[0] == 0:
        return None
    if faces.max() >= count:
        raise GltfFormatError(f"{where}/indices: an index reaches vertex {int(faces.max())} of {count}")
    uvs = None
    if "TEXCOORD_0" in attributes:
        uvs = read_attribute(gltf, buffers, attributes["TEXCOORD_0"], 2, count, f"{where}/attributes/TEXCOORD_0").copy()
        uvs[:, 1] = 1.0 - uvs[:, 1]
    if "NORMAL" in attributes:
        normals = read_attribute(gltf, buffers, attributes["NORMAL"], 3, count, f"{where}/attributes/NORMAL")
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        normals = np.divide(normals, length, out=np.tile([0.0, 1.0, 0.0], (count, 1)), where=length > 0)
        return Mesh(positions, normals, uvs, faces, name)
    return Mesh.from_triangles(positions, faces, uvs=uvs, name=name)


def _primitive_targets(gltf: dict, buffers: list[bytes], primitive: dict, base: Mesh, where: str) -> list[Mesh]:
    """A primitive's morph targets as full meshes (base + displacement; normals renormalised)."""
    out = []
    n = base.vertex_count
    for t, target in enumerate(primitive.get("targets", [])):
        tw = f"{where}/targets/{t}"
        positions = base.positions + (read_attribute(gltf, buffers, target["POSITION"], 3, n, f"{tw}/POSITION")
                                      if "POSITION" in target else 0.0)
        normals = base.normals + (read_attribute(gltf, buffers, target["NORMAL"], 3, n, f"{tw}/NORMAL")
                                  if "NORMAL" in target else 0.0)
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        normals = np.divide(normals, length, out=np.tile([0.0, 1.0, 0.0], (base.vertex_count, 1)), where=length > 0)
        out.append(Mesh(positions, normals, base.uvs, base.faces, base.name))
    return out


def target_names(spec: dict, count: int) -> tuple[str, ...]:
    """A mesh's morph target names (``extras.targetNames``, as Blender and three.js write them), made
    valid and unique (no '/', '[' or ']'); ``target0``, ``target1``... where there are none."""
    given = spec.get("extras", {}).get("targetNames", []) if isinstance(spec.get("extras"), dict) else []
    given = given if isinstance(given, list) else []
    names: list[str] = []
    for i in range(count):
        name = given[i] if i < len(given) and isinstance(given[i], str) and given[i] else f"target{i}"
        name = "".join("_" if c in "/[]" else c for c in name)
        stem, k = name, 1
        while name in names:
            name = f"{stem}.{k:03d}"
            k += 1
        names.append(name)
    return tuple(names)


def gltf_mesh(gltf: dict, buffers: list[bytes], mesh_index: int
              ) -> tuple[Mesh | None, list[int], list[str], list[tuple[str, Mesh]]]:
    """Mesh ``mesh_index`` with its triangle primitives merged, the material of each primitive, warnings
    about what was left out, and its morph targets as (name, full mesh) (merged like the base)."""
    spec = gltf["meshes"][mesh_index]
    name = spec.get("name") or f"mesh{mesh_index}"
    parts, targets, materials, warnings = [], [], [], []
    for p, primitive in enumerate(spec.get("primitives", [])):
        where = f"/meshes/{mesh_index}/primitives/{p}"
        mesh = primitive_mesh(gltf, buffers, primitive, name, where)
        if mesh is None:
            warnings.append(f"mesh {name!r} primitive {p}: no triangles (mode {primitive.get('mode', 4)}); left out")
            continue
        parts.append(mesh)
        targets.append(_primitive_targets(gltf, buffers, primitive, mesh, where))
        materials.append(primitive.get("material", -1))
    if not parts:
        return None, materials, warnings, []
    if len(parts) > 1 and len({m.uvs is None for m in parts}) > 1:
        warnings.append(f"mesh {name!r}: some primitives have texture coordinates and some do not; dropped them")
    count = min(len(t) for t in targets)
    if any(len(t) != count for t in targets):
        warnings.append(f"mesh {name!r}: its primitives have different numbers of morph targets; kept {count}")
    merged = parts[0] if len(parts) == 1 else concatenate(parts, name)
    merged_targets = []
    for i, target_name in enumerate(target_names(spec, count)):
        shapes = [t[i] for t in targets]
        merged_targets.append((target_name, shapes[0] if len(shapes) == 1 else concatenate(shapes, name)))
    return merged, materials, warnings, merged_targets


def mesh_glb_bytes(mesh: Mesh, targets: list[tuple[str, Mesh]] | tuple = ()) -> bytes:
    """A minimal GLB holding ``mesh`` alone (one scene, one node, one mesh, a plain material), with
    its morph ``targets`` (name, full mesh) as displacements named in ``extras.targetNames``."""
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
    primitive: dict[str, Any] = {"attributes": attributes, "indices": indices, "material": 0}
    entry: dict[str, Any] = {"name": mesh.name or "mesh", "primitives": [primitive]}
    if targets:
        primitive["targets"] = [
            {"POSITION": b.add_accessor((t.positions - mesh.positions).astype(np.float32), FLOAT,
                                        target=ARRAY_BUFFER, bounds=True),
             "NORMAL": b.add_accessor((t.normals - mesh.normals).astype(np.float32), FLOAT, target=ARRAY_BUFFER)}
            for _, t in targets]
        entry["weights"] = [0.0] * len(targets)
        entry["extras"] = {"targetNames": [name for name, _ in targets]}
    gltf: dict[str, Any] = {
        "asset": {"version": "2.0", "generator": "animeditor"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"name": mesh.name or "mesh", "mesh": 0}],
        # A plain material: trimesh only keeps texture coordinates of primitives that have one.
        "materials": [{"name": "default", "pbrMetallicRoughness": {"metallicFactor": 0.0}}],
        "meshes": [entry],
        "accessors": b.accessors, "bufferViews": b.buffer_views, "buffers": [{"byteLength": b.byte_length}],
    }
    return glb_bytes(gltf, b.data())


def write_mesh_glb(mesh: Mesh, path: str | Path, targets: list[tuple[str, Mesh]] | tuple = ()) -> None:
    """Write ``mesh`` (and its morph ``targets``) as a single-mesh ``.glb`` (atomically)."""
    write_atomic(Path(path), mesh_glb_bytes(mesh, targets))


__all__ = ["gltf_mesh", "mesh_glb_bytes", "primitive_mesh", "target_names", "write_mesh_glb"]
