"""The static side of a glTF export: nodes, meshes, materials, textures and cameras.

- every object is a node (its id in ``extras.animeditor.id``, so an import gives the same ids),
  children listed under their parent; TRS is the object's local transform at the first frame;
- a ``"mesh"`` object's mesh (a primitive or a mesh asset) is one triangle primitive with POSITION,
  NORMAL, TEXCOORD_0 (v flipped: glTF puts (0, 0) at the image's top-left, our meshes at the
  bottom-left) and indices; objects sharing a mesh share its accessors;
- its material is its own (the object's ``color`` is the base colour; alpha < 1 blends), double
  sided because the editor draws both sides; an image asset in ``data["material"]["base_color_texture"]``
  becomes an embedded base-colour texture;
- a ``"camera"`` object's ``data["camera"]`` (``fov_y_rad``, ``near``, ``far``) a perspective camera,
  looking down its −Z axis like ours.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from animeditor.core.document import Document
from animeditor.core.mesh import Mesh
from animeditor.core.primitives import make_primitive
from animeditor.io.gltf_buffer import ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, FLOAT, UNSIGNED_INT, UNSIGNED_SHORT, BufferBuilder
from animeditor.io.meshes import AssetError, load_mesh

CAMERA_DEFAULTS = {"fov_y_rad": math.radians(45.0), "near": 0.1, "far": 1000.0}
_MIME = {".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}


@dataclass(slots=True)
class SceneParts:
    """The glTF arrays being built (plain JSON-ready lists) and what was said about them."""

    builder: BufferBuilder
    nodes: list[dict[str, Any]] = field(default_factory=list)
    meshes: list[dict[str, Any]] = field(default_factory=list)
    materials: list[dict[str, Any]] = field(default_factory=list)
    textures: list[dict[str, Any]] = field(default_factory=list)
    images: list[dict[str, Any]] = field(default_factory=list)
    samplers: list[dict[str, Any]] = field(default_factory=list)
    cameras: list[dict[str, Any]] = field(default_factory=list)
    node_of: dict[str, int] = field(default_factory=dict)
    material_of: dict[str, int] = field(default_factory=dict)
    mesh_of: dict[str, int] = field(default_factory=dict)
    geometry: dict[Any, dict[str, int]] = field(default_factory=dict)
    image_of: dict[str, int] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)


def object_mesh(document: Document, object_id: str) -> tuple[Any, Mesh] | None:
    """(cache key, Mesh) of a mesh object, or None when it has none (AssetError/ValueError if unusable)."""
    ref = document.objects[object_id].data.get("mesh")
    if not ref:
        return None
    if "primitive" in ref:
        params = {k: v for k, v in ref.items() if k != "primitive"}
        return ("primitive", ref["primitive"], tuple(sorted(params.items()))), make_primitive(ref["primitive"], **params)
    asset_id = ref.get("asset")
    if asset_id not in document.assets:
        raise AssetError(f"object {object_id!r} uses mesh asset {asset_id!r}, which the project does not have")
    return ("asset", asset_id), load_mesh(document.resolve_asset(asset_id))


def geometry_accessors(parts: SceneParts, key: Any, mesh: Mesh) -> dict[str, int]:
    """POSITION / NORMAL / TEXCOORD_0 / indices accessors of a mesh (made once per mesh)."""
    got = parts.geometry.get(key)
    if got is not None:
        return got
    b = parts.builder
    normals = mesh.normals.astype(np.float32)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    out = {"POSITION": b.add_accessor(mesh.positions, FLOAT, target=ARRAY_BUFFER, bounds=True),
           "NORMAL": b.add_accessor(normals, FLOAT, target=ARRAY_BUFFER)}
    if mesh.uvs is not None:
        uv = np.array(mesh.uvs, dtype=np.float64)
        uv[:, 1] = 1.0 - uv[:, 1]
        out["TEXCOORD_0"] = b.add_accessor(uv, FLOAT, target=ARRAY_BUFFER)
    index_type = UNSIGNED_SHORT if mesh.vertex_count <= 65535 else UNSIGNED_INT
    out["indices"] = b.add_accessor(mesh.faces.reshape(-1), index_type, target=ELEMENT_ARRAY_BUFFER)
    parts.geometry[key] = out
    return out


def _image_index(parts: SceneParts, document: Document, asset_id: str) -> int | None:
    if asset_id in parts.image_of:
        return parts.image_of[asset_id]
    path = document.resolve_asset(asset_id)
    mime = _MIME.get(Path(path).suffix.lower())
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        parts.warnings.append(f"texture {asset_id!r} ({path}) cannot be read ({exc.strerror or exc}); left out")
        return None
    if mime is None:
        data, mime = _as_png(data, path, parts)
        if data is None:
            return None
    view = parts.builder.add_view(data)
    parts.images.append({"name": asset_id, "bufferView": view, "mimeType": mime})
    parts.image_of[asset_id] = len(parts.images) - 1
    return parts.image_of[asset_id]


def _as_png(data: bytes, path: Path, parts: SceneParts) -> tuple[bytes | None, str]:
    """glTF images are PNG or JPEG; other formats are converted to PNG."""
    import io

    from PIL import Image

    try:
        with Image.open(io.BytesIO(data)) as image:
            out = io.BytesIO()
            image.convert("RGBA").save(out, format="PNG")
    except Exception as exc:  # Pillow raises many kinds of errors on unreadable images
        parts.warnings.append(f"texture {path} is not a readable image ({exc}); left out")
        return None, ""
    return out.getvalue(), "image/png"


def texture_index(parts: SceneParts, document: Document, asset_id: str) -> int | None:
    """A texture (linear filtering, repeat wrapping) showing image asset ``asset_id``."""
    image = _image_index(parts, document, asset_id)
    if image is None:
        return None
    if not parts.samplers:
        parts.samplers.append({"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497})
    for i, tex in enumerate(parts.textures):
        if tex["source"] == image:
            return i
    parts.textures.append({"sampler": 0, "source": image})
    return len(parts.textures) - 1


def material_for(parts: SceneParts, document: Document, object_id: str, color: np.ndarray) -> int:
    """The object's own material: base colour (clamped to [0, 1]), optional base-colour texture."""
    obj = document.objects[object_id]
    rgba = [float(min(max(c, 0.0), 1.0)) for c in color]
    pbr: dict[str, Any] = {"baseColorFactor": rgba, "metallicFactor": 0.0, "roughnessFactor": 0.5}
    material_data = obj.data.get("material")
    texture_asset = material_data.get("base_color_texture") if isinstance(material_data, Mapping) else None
    if texture_asset is not None:
        if texture_asset in document.assets:
            tex = texture_index(parts, document, texture_asset)
            if tex is not None:
                pbr["baseColorTexture"] = {"index": tex}
        else:
            parts.warnings.append(f"object {object_id!r}: base_color_texture {texture_asset!r} is not an asset; "
                                  f"exported without it")
    material: dict[str, Any] = {"name": obj.name, "pbrMetallicRoughness": pbr, "doubleSided": True}
    if rgba[3] < 1.0:
        material["alphaMode"] = "BLEND"
    parts.materials.append(material)
    parts.material_of[object_id] = len(parts.materials) - 1
    return parts.material_of[object_id]


def camera_for(parts: SceneParts, document: Document, object_id: str) -> int:
    obj = document.objects[object_id]
    spec = {**CAMERA_DEFAULTS, **dict(obj.data.get("camera", {}) or {})}
    yfov = float(spec["fov_y_rad"])
    near, far = float(spec["near"]), float(spec["far"])
    if not (0.0 < yfov < math.pi) or not (0.0 < near < far):
        parts.warnings.append(f"camera {object_id!r}: fov_y_rad {yfov!r}, near {near!r}, far {far!r} are not "
                              f"0 < fov < π, 0 < near < far; exported with the defaults")
        yfov, near, far = CAMERA_DEFAULTS["fov_y_rad"], CAMERA_DEFAULTS["near"], CAMERA_DEFAULTS["far"]
    parts.cameras.append({"name": obj.name, "type": "perspective",
                          "perspective": {"yfov": yfov, "znear": near, "zfar": far}})
    return len(parts.cameras) - 1


def add_nodes(parts: SceneParts, document: Document, trs: Mapping[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
              colors: Mapping[str, np.ndarray]) -> list[int]:
    """One node per object (document order), meshes, materials and cameras; returns the root nodes.

    ``trs``: each object's local (location, rotation (w, x, y, z), scale) at the first frame.
    """
    for oid in document.objects:
        parts.node_of[oid] = len(parts.nodes)
        parts.nodes.append({})
    roots = []
    for oid, obj in document.objects.items():
        loc, q, scale = trs[oid]
        node: dict[str, Any] = {"name": obj.name}
        if np.any(loc != 0.0):
            node["translation"] = [float(x) for x in loc]
        if np.any(q[1:] != 0.0) or q[0] != 1.0:
            node["rotation"] = [float(q[1]), float(q[2]), float(q[3]), float(q[0])]
        if np.any(scale != 1.0):
            node["scale"] = [float(x) for x in scale]
        if obj.kind == "mesh":
            try:
                found = object_mesh(document, oid)
            except (AssetError, ValueError) as exc:
                parts.warnings.append(f"object {oid!r}: its mesh cannot be loaded ({exc}); exported as an empty node")
                found = None
            if found is not None and found[1].face_count:
                attributes = dict(geometry_accessors(parts, found[0], found[1]))
                indices = attributes.pop("indices")
                material = material_for(parts, document, oid, colors[oid])
                parts.meshes.append({"name": obj.name, "primitives": [
                    {"attributes": attributes, "indices": indices, "material": material, "mode": 4}]})
                parts.mesh_of[oid] = len(parts.meshes) - 1
                node["mesh"] = parts.mesh_of[oid]
        elif obj.kind == "camera":
            node["camera"] = camera_for(parts, document, oid)
        node["extras"] = {"animeditor": {"id": oid, "kind": obj.kind, "rotation_mode": obj.rotation_mode}}
        parts.nodes[parts.node_of[oid]] = node
    for oid, obj in document.objects.items():
        parent = _valid_parent(document, oid)
        if parent is None:
            roots.append(parts.node_of[oid])
        else:
            parts.nodes[parts.node_of[parent]].setdefault("children", []).append(parts.node_of[oid])
    return roots


def _valid_parent(document: Document, oid: str) -> str | None:
    """The object's parent, or None when it has none or its parent chain loops (glTF needs a tree)."""
    parent = document.objects[oid].parent
    if parent is None or parent not in document.objects:
        return None
    seen: set[str] = set()
    p: str | None = parent
    while p is not None and p in document.objects and p not in seen:
        if p == oid:
            return None
        seen.add(p)
        p = document.objects[p].parent
    return parent


__all__ = ["CAMERA_DEFAULTS", "SceneParts", "add_nodes", "camera_for", "geometry_accessors", "material_for",
           "object_mesh", "texture_index"]
