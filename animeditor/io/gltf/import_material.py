"""glTF materials as object settings: base colour, base-colour texture, texture transform.

The base colour factor becomes the object's ``color``; a base-colour texture an ``image`` asset
(decoded and encoded again by :func:`image_file`, then written beside the project) shown through ``data["texture"]`` (the sampler's wrap mode;
NEAREST filtering as the asset's ``"nearest"`` filter; KHR_materials_unlit as ``lit: false``), and
KHR_texture_transform the object's ``uv_offset`` / ``uv_scale`` / ``uv_rotation`` (the inverse of
the export's mapping, see :mod:`animeditor.io.gltf.texture_export`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from animeditor.io.gltf.read import GltfFormatError, GltfMissingFileError, read_image_bytes
from animeditor.io.media.textures import TextureError, reencode_image

_WRAP = {10497: "repeat", 33071: "clamp", 33648: "mirror"}
PIVOT = np.array([0.5, 0.5])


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


__all__ = ["MaterialImport", "image_file", "import_material", "offset_shift", "rotation_matrix_gltf", "uv_properties"]
