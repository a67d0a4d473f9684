"""glTF meshes as core ``Mesh`` values, and single-mesh ``.glb`` files for mesh assets.

An imported glTF mesh (all its triangle primitives merged, their face ranges kept for the
object's per-primitive ``data["materials"]``) is written beside the project as a
small ``.glb`` of one node and one mesh, which :func:`animeditor.io.media.meshes.load_mesh` reads back
like any other mesh file: positions, normals and texture coordinates survive as float32. A skinned
primitive's ``JOINTS_n``/``WEIGHTS_n`` are read in the same vertex order (:func:`gltf_mesh_skin`).

Materials (:func:`import_material`): the base colour factor becomes the object's ``color``; a
base-colour texture an ``image`` asset (decoded and encoded again by :func:`image_file`, then written
beside the project) shown through ``data["texture"]`` (the sampler's wrap mode; NEAREST filtering as
the asset's ``"nearest"`` filter; KHR_materials_unlit as ``lit: false``), and KHR_texture_transform
the object's ``uv_offset`` / ``uv_scale`` / ``uv_rotation`` (the inverse of the export's mapping, see
:mod:`animeditor.io.gltf.texture_export`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from animeditor.core.mesh.mesh import Mesh, concatenate
from animeditor.io.atomic_write import write_atomic
from animeditor.io.gltf.buffer import (ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, FLOAT, UNSIGNED_INT, UNSIGNED_SHORT,
                                       BufferBuilder, glb_bytes)
from animeditor.io.gltf.read import GltfFormatError, GltfMissingFileError, read_attribute, read_image_bytes
from animeditor.io.media.textures import TextureError, reencode_image

TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = 4, 5, 6
_WRAP = {10497: "repeat", 33071: "clamp", 33648: "mirror"}
PIVOT = np.array([0.5, 0.5])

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


def gltf_mesh(gltf: dict, buffers: list[bytes], mesh_index: int, face_counts: list[int] | None = None
              ) -> tuple[Mesh | None, list[int], list[str], list[tuple[str, Mesh]]]:
    """Mesh ``mesh_index`` with its triangle primitives merged, the material of each primitive, warnings
    about what was left out, and its morph targets as (name, full mesh) (merged like the base).
    ``face_counts``: a list to which each kept primitive's triangle count is appended (its faces are
    consecutive in the merged mesh, in that order)."""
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
        if face_counts is not None:
            face_counts.append(mesh.face_count)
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


def gltf_mesh_skin(gltf: dict, buffers: list[bytes], mesh_index: int) -> tuple[np.ndarray, np.ndarray] | None:
    """(n, k) joint indices and weights (as stored, not normalised) of mesh ``mesh_index``, in the vertex
    order of :func:`gltf_mesh` (the same primitives, merged in the same order; k = 4 per ``JOINTS_n``
    set used by any primitive, missing sets padded with weight 0); None when no primitive has any."""
    spec = gltf["meshes"][mesh_index]
    name = spec.get("name") or f"mesh{mesh_index}"
    parts = []
    for p, primitive in enumerate(spec.get("primitives", [])):
        where = f"/meshes/{mesh_index}/primitives/{p}"
        mesh = primitive_mesh(gltf, buffers, primitive, name, where)
        if mesh is None:
            continue
        attributes = primitive.get("attributes", {})
        sets = []
        for i in range(2):
            if f"JOINTS_{i}" not in attributes or f"WEIGHTS_{i}" not in attributes:
                break
            joints = read_attribute(gltf, buffers, attributes[f"JOINTS_{i}"], 4, mesh.vertex_count,
                                    f"{where}/attributes/JOINTS_{i}")
            weights = read_attribute(gltf, buffers, attributes[f"WEIGHTS_{i}"], 4, mesh.vertex_count,
                                     f"{where}/attributes/WEIGHTS_{i}")
            sets.append((joints.astype(np.int64), weights))
        parts.append((mesh.vertex_count, sets))
    k = 4 * max((len(sets) for _, sets in parts), default=0)
    if k == 0:
        return None
    out_j, out_w = [], []
    for n, sets in parts:
        j, w = np.zeros((n, k), np.int64), np.zeros((n, k))
        for i, (joints, weights) in enumerate(sets):
            j[:, 4 * i:4 * i + 4], w[:, 4 * i:4 * i + 4] = joints, weights
        out_j.append(j)
        out_w.append(w)
    return np.concatenate(out_j), np.concatenate(out_w)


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

# ---------------------------------------------------------------------------- materials

@dataclass(slots=True)
class MaterialImport:
    """What an object takes from its material."""

    color: tuple[float, ...]
    texture: dict[str, Any] | None = None        # data["texture"]
    image: tuple[str, bytes, dict] | None = None  # (name, encoded bytes as in the file, asset settings) to write
    image_key: str | None = None
    image_index: int | None = None
    uv: dict[str, tuple[float, ...]] = field(default_factory=dict)  # uv_offset / uv_scale / uv_rotation


def rotation_matrix_gltf(rotation: float) -> np.ndarray:
    """glTF's texture rotation R(r) = [[cos r, sin r], [−sin r, cos r]] (in its v-down uv space)."""
    c, s = np.cos(rotation), np.sin(rotation)
    return np.array([[c, s], [-s, c]])


def offset_shift(rotation: float, scale) -> np.ndarray:
    """k with uv_offset = (o_u, −o_v) + k for a glTF offset o, given glTF's rotation and scale:
    the export wrote o = c − R(r)·S·c + (u, −v) of our offset, c the image centre."""
    linear = rotation_matrix_gltf(rotation) @ np.diag(np.asarray(scale, dtype=np.float64))
    k = -PIVOT + linear @ PIVOT
    return np.array([k[0], -k[1]])


def uv_properties(transform: dict) -> dict[str, tuple[float, ...]]:
    """``uv_offset`` / ``uv_scale`` / ``uv_rotation`` of a static KHR_texture_transform."""
    offset = np.asarray(transform.get("offset", [0.0, 0.0]), dtype=np.float64)
    rotation = float(transform.get("rotation", 0.0))
    scale = np.asarray(transform.get("scale", [1.0, 1.0]), dtype=np.float64)
    ours = np.array([offset[0], -offset[1]]) + offset_shift(rotation, scale)
    return {"uv_offset": (float(ours[0]), float(ours[1])), "uv_scale": (float(scale[0]), float(scale[1])),
            "uv_rotation": (rotation,)}


def import_material(gltf: dict, buffers: list[bytes], index: int, base_dir, warnings: list[str]) -> MaterialImport:
    """The settings material ``index`` gives an object (its image still to be written)."""
    material = gltf.get("materials", [])[index]
    pbr = material.get("pbrMetallicRoughness", {})
    out = MaterialImport(tuple(float(c) for c in pbr.get("baseColorFactor", [1.0, 1.0, 1.0, 1.0])))
    info = pbr.get("baseColorTexture")
    if info is None:
        return out
    texture = gltf["textures"][info["index"]]
    if "source" not in texture:
        warnings.append(f"material {material.get('name', index)!r}: its texture has no PNG or JPEG source; left out")
        return out
    image_index = texture["source"]
    try:
        data = read_image_bytes(gltf, buffers, image_index, base_dir)
    except GltfMissingFileError as exc:   # any other problem (a uri leading outside the folder...) is an error
        warnings.append(f"material {material.get('name', index)!r}: its texture cannot be read ({exc})")
        return out
    sampler = gltf.get("samplers", [])[texture["sampler"]] if "sampler" in texture else {}
    wrap = _WRAP.get(sampler.get("wrapS", 10497), "repeat")
    if sampler.get("wrapT", 10497) != sampler.get("wrapS", 10497):
        warnings.append(f"material {material.get('name', index)!r}: different wrap modes in u and v; used u's")
    settings = {"filter": "nearest"} if sampler.get("magFilter") == 9728 else {}
    out.image_key, out.image_index = f"image{image_index}", image_index
    out.image = (gltf["images"][image_index].get("name") or out.image_key, data, settings)
    out.texture = {"wrap": wrap}
    if "KHR_materials_unlit" in material.get("extensions", {}):
        out.texture["lit"] = False
    transform = info.get("extensions", {}).get("KHR_texture_transform")
    if transform:
        out.uv = uv_properties(transform)
    return out


def image_file(gltf: dict, image_index: int, data: bytes) -> tuple[bytes, str]:
    """An image's bytes decoded and encoded again as what they are (PNG or JPEG), and the file suffix
    (``.png``/``.jpg``) to write them with; GltfFormatError naming the image for anything else."""
    image = gltf["images"][image_index]
    where = f"/images/{image_index}" + ("/bufferView" if "bufferView" in image else "/uri")
    try:
        return reencode_image(data, str(image.get("name") or f"image{image_index}"))
    except TextureError as exc:
        raise GltfFormatError(f"{where}: {exc}") from None


__all__ = ["MaterialImport", "gltf_mesh", "gltf_mesh_skin", "image_file", "import_material", "mesh_glb_bytes", "offset_shift", "primitive_mesh", "rotation_matrix_gltf", "target_names", "uv_properties", "write_mesh_glb"]
