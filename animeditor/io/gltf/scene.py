"""The static side of a glTF export: nodes, meshes, materials, textures and cameras.

- every object is a node (its id in ``extras.animeditor.id``, so an import gives the same ids),
  children listed under their parent; TRS is the object's local transform at the first frame;
- a ``"mesh"`` object's mesh (a primitive or a mesh asset) is one triangle primitive with POSITION,
  NORMAL, TEXCOORD_0 (v flipped: glTF puts (0, 0) at the image's top-left, our meshes at the
  bottom-left) and indices; objects sharing a mesh share its accessors. Morph objects add morph
  targets (:mod:`animeditor.io.gltf.morph_export`); a ``"billboard"`` becomes a quad in its
  object's XY plane (glTF has no camera-facing quads), which the report says;
- with ``data["materials"]`` (several primitives) one primitive per entry's face range, sharing the
  vertex accessors: the object's own material, or the entry's colour and texture;
- its material is its own: the object's ``color`` is the base colour (alpha < 1 or a texture with
  transparency blends), double sided because the editor draws both sides; ``data["texture"]``'s
  image becomes an embedded PNG base-colour texture (its wrap and filter in the sampler; unlit
  objects use KHR_materials_unlit), a flipbook's first frame or the UV transform of the first frame
  in KHR_texture_transform;
- an ``"armature"`` object is a node whose children are its bones' joint nodes, and a skinned mesh
  has JOINTS/WEIGHTS and a skin (:mod:`animeditor.io.gltf.skins`);
- a ``"camera"`` object's ``data["camera"]`` a perspective camera (``fov_y_rad``, ``near``, ``far``) or,
  with ``projection: "orthographic"``, an orthographic one (``xmag``, ``ymag``, ``near``, ``far``),
  looking down its −Z axis like ours.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Mapping

import numpy as np

from animeditor.core.document import Document
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.primitives import make_primitive
from animeditor.core.texture.texture import AtlasGrid, TextureSettings
from animeditor.io.gltf.buffer import (ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, FLOAT, UNSIGNED_INT, UNSIGNED_SHORT,
                                       BufferBuilder)
from animeditor.io.gltf.morph_export import MORPH_KINDS, morph_geometry, morph_target_accessors
from animeditor.io.media.meshes import AssetError, load_mesh

# A camera object's data["camera"]: projection "perspective" (fov_y_rad) or "orthographic" (xmag, ymag:
# half the view's width and height in world units, as glTF's), near and far clip distances.
CAMERA_DEFAULTS = {"projection": "perspective", "fov_y_rad": math.radians(45.0), "near": 0.1, "far": 1000.0,
                   "xmag": 1.0, "ymag": 1.0}
UNLIT = "KHR_materials_unlit"
_WRAP = {"repeat": 10497, "clamp": 33071, "mirror": 33648}
_FILTERS = {"linear": (9729, 9987), "nearest": (9728, 9984)}   # (mag, min) filters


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
    grid_of: dict[str, AtlasGrid] = field(default_factory=dict)     # textured objects: their atlas grid
    geometry: dict[Any, dict[str, int]] = field(default_factory=dict)
    image_of: dict[str, tuple[int, AtlasGrid, bool]] = field(default_factory=dict)
    extensions: set[str] = field(default_factory=set)
    skins: list[dict[str, Any]] = field(default_factory=list)
    skinned: set[str] = field(default_factory=set)                  # objects exported with a skin
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def object_mesh(document: Document, object_id: str) -> tuple[Any, Mesh] | None:
    """(cache key, Mesh) of a mesh object, or None when it has none (AssetError/ValueError if unusable)."""
    ref = document.objects[object_id].data.get("mesh")
    if not ref:
        return None
    if "primitive" in ref:
        params = {k: v for k, v in ref.items() if k != "primitive"}
        key = ("primitive", ref["primitive"], tuple(sorted(params.items())))
        return key, make_primitive(ref["primitive"], **params)
    asset_id = ref.get("asset")
    if asset_id not in document.assets:
        raise AssetError(f"object {object_id!r} uses mesh asset {asset_id!r}, which the project does not have")
    return ("asset", asset_id), load_mesh(document.resolve_asset(asset_id))


def billboard_mesh(document: Document, object_id: str) -> Mesh:
    """The quad a billboard shows, in its object's XY plane (facing +Z), ``size`` wide and high."""
    from animeditor.core.texture.billboard import BillboardSettings

    w, h = BillboardSettings.from_mapping(document.objects[object_id].data.get("billboard")).size
    positions = np.array([[-w / 2, -h / 2, 0.0], [w / 2, -h / 2, 0.0], [w / 2, h / 2, 0.0], [-w / 2, h / 2, 0.0]])
    uvs = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    return Mesh(positions, np.tile([0.0, 0.0, 1.0], (4, 1)), uvs, np.array([[0, 1, 2], [0, 2, 3]]), "billboard")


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


def _image(parts: SceneParts, document: Document, asset_id: str) -> tuple[int, AtlasGrid, bool] | None:
    """(image index, atlas grid, opaque) of an image asset, embedded as PNG once."""
    if asset_id in parts.image_of:
        return parts.image_of[asset_id]
    from animeditor.io.media.textures import load_texture_image, png_bytes

    asset = document.assets.get(asset_id)
    if asset is None or asset.kind != "image":
        parts.warnings.append(f"texture {asset_id!r} is not an image asset of the project; left out")
        return None
    try:
        image = load_texture_image(document.resolve_asset(asset_id), asset.settings)
    except (AssetError, OSError, ValueError) as exc:
        parts.warnings.append(f"texture {asset_id!r} cannot be read ({exc}); left out")
        return None
    parts.warnings += [f"texture {asset_id!r}: {w}" for w in image.warnings]
    view = parts.builder.add_view(png_bytes(image.pixels))
    parts.images.append({"name": asset_id, "bufferView": view, "mimeType": "image/png"})
    parts.image_of[asset_id] = (len(parts.images) - 1, image.grid, image.opaque)
    return parts.image_of[asset_id]


def _texture(parts: SceneParts, image: int, wrap: str, filter_name: str) -> int:
    mag, minify = _FILTERS[filter_name]
    sampler = {"magFilter": mag, "minFilter": minify, "wrapS": _WRAP[wrap], "wrapT": _WRAP[wrap]}
    if sampler not in parts.samplers:
        parts.samplers.append(sampler)
    texture = {"sampler": parts.samplers.index(sampler), "source": image}
    if texture not in parts.textures:
        parts.textures.append(texture)
    return parts.textures.index(texture)


def material_for(parts: SceneParts, document: Document, object_id: str, color: np.ndarray,
                 texture_transform: Any = None, obj: Any = None) -> int:
    """The object's own material: base colour (clamped to [0, 1]) and its texture, if any.

    ``texture_transform(grid) -> dict | None``: the KHR_texture_transform of the first frame;
    ``obj``: the object as it should be read (a primitive's material: its data's texture), else the
    document's.
    """
    obj = obj if obj is not None else document.objects[object_id]
    rgba = [float(min(max(c, 0.0), 1.0)) for c in color]
    pbr: dict[str, Any] = {"baseColorFactor": rgba, "metallicFactor": 0.0, "roughnessFactor": 0.5}
    material: dict[str, Any] = {"name": obj.name, "pbrMetallicRoughness": pbr, "doubleSided": True}
    blend = rgba[3] < 1.0
    lit = obj.kind != "billboard"
    if "texture" in obj.data:
        try:
            settings = TextureSettings.from_mapping(obj.data["texture"], f"object {object_id!r} texture")
        except ValueError as exc:
            parts.warnings.append(f"{exc}; exported without its texture")
            settings = None
        image = _image(parts, document, settings.asset) if settings is not None else None
        if image is not None:
            index, grid, opaque = image
            asset = document.assets[settings.asset]
            filter_name = (asset.settings or {}).get("filter", "linear")
            info: dict[str, Any] = {"index": _texture(parts, index, settings.wrap, filter_name)}
            transform = texture_transform(grid) if texture_transform is not None else None
            if transform is not None:
                info["extensions"] = {"KHR_texture_transform": transform}
                parts.extensions.add("KHR_texture_transform")
            pbr["baseColorTexture"] = info
            parts.grid_of[object_id] = grid
            blend = blend or not opaque
            lit = settings.lit if settings.lit is not None else lit
            if settings.blend_mode == "additive":
                parts.notes.append(f"{object_id}: additive blending has no glTF equivalent; exported as alpha blending")
    if blend:
        material["alphaMode"] = "BLEND"
    if not lit:
        material["extensions"] = {UNLIT: {}}
        parts.extensions.add(UNLIT)
    parts.materials.append(material)
    parts.material_of[object_id] = len(parts.materials) - 1
    return parts.material_of[object_id]


def camera_for(parts: SceneParts, document: Document, object_id: str) -> int:
    obj = document.objects[object_id]
    spec = {**CAMERA_DEFAULTS, **dict(obj.data.get("camera", {}) or {})}
    if spec["projection"] == "orthographic":
        xmag, ymag = float(spec["xmag"]), float(spec["ymag"])
        near, far = float(spec["near"]), float(spec["far"])
        if not (xmag > 0.0 and ymag > 0.0 and 0.0 <= near < far):
            parts.warnings.append(f"camera {object_id!r}: xmag {xmag!r}, ymag {ymag!r}, near {near!r}, far {far!r} "
                                  f"are not xmag, ymag > 0, 0 <= near < far; exported with the defaults")
            xmag, ymag = CAMERA_DEFAULTS["xmag"], CAMERA_DEFAULTS["ymag"]
            near, far = CAMERA_DEFAULTS["near"], CAMERA_DEFAULTS["far"]
        parts.cameras.append({"name": obj.name, "type": "orthographic",
                              "orthographic": {"xmag": xmag, "ymag": ymag, "znear": near, "zfar": far}})
        return len(parts.cameras) - 1
    yfov = float(spec["fov_y_rad"])
    near, far = float(spec["near"]), float(spec["far"])
    if not (0.0 < yfov < math.pi) or not (0.0 < near < far):
        parts.warnings.append(f"camera {object_id!r}: fov_y_rad {yfov!r}, near {near!r}, far {far!r} are not "
                              f"0 < fov < π, 0 < near < far; exported with the defaults")
        yfov, near, far = CAMERA_DEFAULTS["fov_y_rad"], CAMERA_DEFAULTS["near"], CAMERA_DEFAULTS["far"]
    parts.cameras.append({"name": obj.name, "type": "perspective",
                          "perspective": {"yfov": yfov, "znear": near, "zfar": far}})
    return len(parts.cameras) - 1


def _mesh_entry(parts: SceneParts, document: Document, oid: str, color, weights, texture_transform) -> int | None:
    """The glTF mesh of a mesh, morph or billboard object (None when it has no triangles)."""
    obj = document.objects[oid]
    targets, names = None, ()
    if obj.kind == "mesh":
        found = object_mesh(document, oid)
        if found is None:
            return None
        key, mesh = found
    elif obj.kind == "billboard":
        key, mesh = ("billboard", oid), billboard_mesh(document, oid)
        parts.notes.append(f"{oid}: a billboard turns to face the camera in the editor; in glTF it is a quad "
                           f"facing its object's +Z")
    else:
        geometry = morph_geometry(document, oid)
        key, mesh, names = ("morph", oid), geometry.base, geometry.names
        targets = morph_target_accessors(parts.builder, geometry)
        if geometry.recomputed_normals:
            parts.notes.append(f"{oid}: normals recomputed from the blended shape cannot be exported; glTF "
                               f"blends the targets' own normals")
    if mesh.face_count == 0:
        return None
    attributes = dict(geometry_accessors(parts, key, mesh))
    indices = attributes.pop("indices")
    primitive: dict[str, Any] = {"attributes": attributes, "indices": indices,
                                 "material": material_for(parts, document, oid, color, texture_transform), "mode": 4}
    entry: dict[str, Any] = {"name": obj.name, "primitives": [primitive]}
    if obj.kind == "mesh" and obj.data.get("materials"):
        entry["primitives"] = _primitives(parts, document, oid, mesh, primitive, texture_transform)
    if targets:
        primitive["targets"] = targets
        entry["weights"] = [float(w) for w in weights]
        entry["extras"] = {"targetNames": list(names)}
    parts.meshes.append(entry)
    parts.mesh_of[oid] = len(parts.meshes) - 1
    return parts.mesh_of[oid]


def _primitives(parts: SceneParts, document: Document, oid: str, mesh: Mesh, own: dict[str, Any],
                texture_transform: Any = None) -> list[dict]:
    """One primitive per ``data["materials"]`` entry (its face range, the same vertex accessors): the
    object's own material ``own["material"]``, or the entry's colour and texture."""
    obj = document.objects[oid]
    b = parts.builder
    index_type = UNSIGNED_SHORT if mesh.vertex_count <= 65535 else UNSIGNED_INT
    out, start = [], 0
    entries = [e for e in obj.data["materials"] if isinstance(e, Mapping)]
    ranges = []
    for e in entries:
        count = min(max(int(e.get("faces", 0)), 0), mesh.face_count - start)
        if count > 0:
            ranges.append((e, start, count))
            start += count
    if start < mesh.face_count:
        ranges.append(({}, start, mesh.face_count - start))
    for e, first, count in ranges:
        material = own["material"]
        if "color" in e:
            data = {k: v for k, v in obj.data.items() if k not in ("texture", "flipbook")}
            if "texture" in e:
                data["texture"] = e["texture"]
            mine = (parts.material_of.get(oid), parts.grid_of.get(oid))
            material = material_for(parts, document, oid, np.asarray(e["color"], dtype=np.float64),
                                    texture_transform, obj=replace(obj, data=data))
            parts.material_of[oid] = mine[0]            # the object's own material stays the animated one
            if mine[1] is None:
                parts.grid_of.pop(oid, None)
            else:
                parts.grid_of[oid] = mine[1]
        indices = b.add_accessor(mesh.faces[first:first + count].reshape(-1), index_type, target=ELEMENT_ARRAY_BUFFER)
        out.append({"attributes": own["attributes"], "indices": indices, "material": material, "mode": 4})
    return out


def add_nodes(parts: SceneParts, document: Document, trs: Mapping[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
              colors: Mapping[str, np.ndarray], weights: Mapping[str, np.ndarray] | None = None,
              texture_transform: Any = None) -> list[int]:
    """One node per object (document order), meshes, materials and cameras; returns the root nodes.

    ``trs``: each object's local (location, rotation (w, x, y, z), scale) at the first frame;
    ``weights``: morph objects' weights there; ``texture_transform(object_id, grid)``: the texture
    transform there (or None).
    """
    weights = weights or {}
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
        if obj.kind in ("mesh", "billboard") + MORPH_KINDS:
            tt = (lambda grid, oid=oid: texture_transform(oid, grid)) if texture_transform is not None else None
            try:
                mesh = _mesh_entry(parts, document, oid, colors[oid], weights.get(oid, ()), tt)
            except (AssetError, ValueError, KeyError) as exc:
                parts.warnings.append(f"object {oid!r}: its mesh cannot be exported ({exc}); exported as an empty node")
                mesh = None
            if mesh is not None:
                node["mesh"] = mesh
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


__all__ = ["CAMERA_DEFAULTS", "SceneParts", "add_nodes", "billboard_mesh", "camera_for", "geometry_accessors",
           "material_for", "object_mesh"]
