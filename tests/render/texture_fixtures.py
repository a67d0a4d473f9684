"""Test atlases whose frames are solid, distinct colours, and documents that show them."""

from pathlib import Path

import numpy as np

from animeditor.core.document import Asset, Document
from animeditor.core.scene_object import SceneObject
from animeditor.io.media.textures import write_png

# Frame k of the 2 x 2 test atlas is FRAME_COLORS[k] (opaque).
FRAME_COLORS = ((255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 0))


def solid_atlas(colors=FRAME_COLORS, cols=2, cell_px=4, alpha=255) -> np.ndarray:
    """Returns (rows·cell, cols·cell, 4) uint8 pixels: frame k a solid square of colors[k]."""
    rows = -(-len(colors) // cols)
    pixels = np.zeros((rows * cell_px, cols * cell_px, 4), np.uint8)
    for k, color in enumerate(colors):
        r, c = divmod(k, cols)
        pixels[r * cell_px:(r + 1) * cell_px, c * cell_px:(c + 1) * cell_px] = (*color, alpha)
    return pixels


def atlas_document(folder: Path, pixels=None, *, rows=2, cols=2, frame_count=None, filter="linear",
                   fps=24.0) -> Document:
    """A document saved (in name) at ``folder``/scene.animproj with the image asset ``atlas``."""
    write_png(solid_atlas() if pixels is None else pixels, folder / "atlas.png")
    doc = Document(fps=fps, frame_start=0, frame_end=48)
    doc.path = folder / "scene.animproj"
    settings = {"rows": rows, "cols": cols, "filter": filter}
    if frame_count is not None:
        settings["frame_count"] = frame_count
    doc.apply_patch({("assets", "atlas"): Asset("image", "atlas.png", settings)})
    return doc


def billboard(name="Sprite", location=(0.0, 0.0, 0.0), size=(2.0, 2.0), mode="spherical", blend_mode="alpha",
              flipbook=None, asset="atlas", **kw) -> SceneObject:
    data = {"texture": {"asset": asset, "blend_mode": blend_mode}, "billboard": {"mode": mode, "size": list(size)}}
    if flipbook is not None:
        data["flipbook"] = flipbook
    properties = {"location": location, "color": (1.0, 1.0, 1.0, 1.0), **kw.pop("properties", {})}
    return SceneObject(name, kind="billboard", properties=properties, data=data, **kw)
