"""Atlas grids, image and texture settings, texture images and the document's texture problems."""

import numpy as np
import pytest

from animeditor.core.document import Asset, Document
from animeditor.core.scene_object import SceneObject
from animeditor.core.texture.texture import AtlasGrid, ImageSettings, TextureImage, TextureSettings, texture_problems


def test_frame_rects_run_left_to_right_then_top_to_bottom_with_v_up():
    grid = AtlasGrid(rows=2, cols=4, frame_count=7)
    rects = grid.frame_rects([0, 3, 4, 6])
    # Frame 0 is the top-left cell: u from 0, v from 0.5 (the top half, v up).
    assert rects.tolist() == [[0.0, 0.5, 0.25, 0.5], [0.75, 0.5, 0.25, 0.5], [0.0, 0.0, 0.25, 0.5],
                              [0.5, 0.0, 0.25, 0.5]]


def test_grid_checks():
    assert AtlasGrid(3, 3).frame_count == 9
    with pytest.raises(ValueError, match="frame_count 10 does not fit in 3 rows × 3 cols"):
        AtlasGrid(3, 3, 10)
    with pytest.raises(ValueError, match="'rows' must be an integer ≥ 1; got 0"):
        AtlasGrid(0, 2)


def test_image_settings_round_trip_and_name_what_is_wrong():
    settings = ImageSettings.from_mapping({"rows": 4, "cols": 4, "frame_count": 14, "filter": "nearest"})
    assert settings.grid == AtlasGrid(4, 4, 14) and settings.filter == "nearest"
    assert ImageSettings.from_mapping(settings.to_mapping()) == settings
    with pytest.raises(ValueError, match="asset 'fire': 'filter' must be one of linear, nearest; got 'cubic'"):
        ImageSettings.from_mapping({"filter": "cubic"}, "asset 'fire'")
    with pytest.raises(ValueError, match="unknown setting 'columns'"):
        ImageSettings.from_mapping({"columns": 2})


def test_texture_image_frames_and_checks():
    pixels = np.zeros((4, 6, 4), np.uint8)
    pixels[:2, 3:, 0] = 200     # frame 1 (top right) is red
    image = TextureImage(pixels, AtlasGrid(2, 2))
    assert image.frame_size_px == (3, 2)
    assert (image.frame_pixels(1)[..., 0] == 200).all() and not image.frame_pixels(0).any()
    assert not image.pixels.flags.writeable and not image.opaque
    with pytest.raises(ValueError, match="6 × 4 px image does not split into 4 cols"):
        TextureImage(pixels, AtlasGrid(1, 4))
    with pytest.raises(ValueError, match=r"\(h, w, 4\) uint8"):
        TextureImage(np.zeros((4, 4, 3), np.uint8))


def test_texture_problems_name_missing_assets_and_bad_settings():
    doc = Document()
    doc.set_asset("mesh", Asset("mesh", "cube.obj"))
    doc.set_asset("sheet", Asset("image", "fire.png", {"rows": 2, "cols": 2, "frame_count": 5}))
    doc.set_object("a", SceneObject("A", kind="billboard", data={"texture": {"asset": "nothing"}}))
    doc.set_object("b", SceneObject("B", kind="mesh", data={"texture": {"asset": "mesh"}, "flipbook": {"fps": -1}}))
    doc.set_object("c", SceneObject("C", kind="billboard"))
    found = {(path, expected): got for path, expected, got in texture_problems(doc)}
    assert found[("objects.a.data.texture.asset", "the id of an image asset")] == "'nothing' (no such asset)"
    assert found[("objects.b.data.texture.asset", "the id of an image asset")] == "'mesh' (a mesh asset)"
    assert "'fps' must be > 0" in found[("objects.b.data.flipbook", "valid flipbook settings")]
    assert "frame_count 5 does not fit" in found[("assets.sheet.settings", "valid image settings")]
    assert ("objects.c.data.texture", "a texture (a billboard shows an image)") in found
    assert TextureSettings.from_mapping({"asset": "x", "blend_mode": "additive"}).blend_mode == "additive"
