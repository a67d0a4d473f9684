"""Texture files: still images and sprite sheets, animated GIF/APNG and image sequences packed into
atlases, shrinking over the size limit, and clear errors for what cannot be used."""

import json

import numpy as np
import pytest
from PIL import Image

from animeditor.core.texture import billboard

from animeditor.core.texture import flipbook

from animeditor.core.texture import texture
from animeditor.io.project.json_schema import project_schema
from animeditor.io.media.textures import (
    TextureError, import_flipbook, load_texture_image, pack_atlas, png_bytes, read_image_frames, read_image_sequence)

COLORS = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 0), (255, 0, 255)]


def solid(color, size=(6, 4), alpha=255):
    return Image.new("RGBA", size, (*color, alpha))


def test_a_sprite_sheet_is_cut_by_its_settings(tmp_path):
    sheet = Image.new("RGBA", (8, 6))
    for k, color in enumerate(COLORS):
        r, c = divmod(k, 4)
        sheet.paste(solid(color, (2, 3)), (2 * c, 3 * r))
    sheet.save(tmp_path / "sheet.png")
    image = load_texture_image(tmp_path / "sheet.png", {"rows": 2, "cols": 4, "frame_count": 5, "filter": "nearest"})
    assert image.grid == texture.AtlasGrid(2, 4, 5) and image.filter == "nearest" and image.frame_size_px == (2, 3)
    for k, color in enumerate(COLORS):
        assert (image.frame_pixels(k)[..., :3] == color).all()


@pytest.mark.parametrize("fmt", ["GIF", "PNG"])
def test_animated_gif_and_apng_frames_are_read_with_their_durations(tmp_path, fmt):
    frames = [solid(c).convert("RGB") if fmt == "GIF" else solid(c) for c in COLORS[:4]]
    path = tmp_path / f"anim.{fmt.lower()}"
    frames[0].save(path, format=fmt, save_all=True, append_images=frames[1:], duration=[100, 100, 50, 150], loop=0)
    decoded = read_image_frames(path)
    assert len(decoded.frames) == 4
    for frame, color in zip(decoded.frames, COLORS):
        assert frame.shape == (4, 6, 4) and (frame[..., :3] == color).all()
    assert decoded.durations_s == pytest.approx((0.1, 0.1, 0.05, 0.15))
    assert decoded.fps_hint == pytest.approx(4 / 0.4)
    # Named directly as an asset, the file is packed on load: 4 frames of 6 x 4 in a 2 x 2 grid.
    image = load_texture_image(path)
    assert image.grid == texture.AtlasGrid(2, 2, 4) and image.size_px == (12, 8)
    assert (image.frame_pixels(3)[..., :3] == COLORS[3]).all()


def test_an_apng_default_image_is_not_a_frame(tmp_path):
    path = tmp_path / "default.png"
    solid((9, 9, 9)).save(path, save_all=True, default_image=True, append_images=[solid(COLORS[0]), solid(COLORS[1])])
    decoded = read_image_frames(path)
    assert [tuple(f[0, 0, :3]) for f in decoded.frames] == [COLORS[0], COLORS[1]]


def test_an_image_sequence_is_packed_in_order_into_a_near_square_atlas(tmp_path):
    paths = []
    for k, color in enumerate(COLORS):
        paths.append(tmp_path / f"f{k:02d}.png")
        solid(color, (4, 4)).save(paths[-1])
    atlas = tmp_path / "atlas.png"
    result = import_flipbook(paths, atlas)
    assert result.settings == {"rows": 2, "cols": 3, "frame_count": 5, "filter": "linear", "premultiplied": False}
    image = load_texture_image(atlas, result.settings)
    for k, color in enumerate(COLORS):
        assert (image.frame_pixels(k)[..., :3] == color).all()
    assert (image.pixels[4:, 8:] == 0).all()                    # the unused cell stays transparent
    first = atlas.read_bytes()
    import_flipbook(paths, atlas)
    assert atlas.read_bytes() == first == png_bytes(image.pixels)   # deterministic


def test_frames_of_different_sizes_are_refused(tmp_path):
    solid(COLORS[0], (4, 4)).save(tmp_path / "a.png")
    solid(COLORS[1], (5, 4)).save(tmp_path / "b.png")
    with pytest.raises(TextureError, match=r"frame 1 \('.*b.png'\) is 5 × 4 px but frame 0 .* is 4 × 4 px"):
        read_image_sequence([tmp_path / "a.png", tmp_path / "b.png"])


def test_unreadable_files_give_clear_errors(tmp_path):
    (tmp_path / "notes.png").write_text("not an image")
    with pytest.raises(TextureError, match="is not an image Pillow can read; expected PNG"):
        read_image_frames(tmp_path / "notes.png")
    with pytest.raises(TextureError, match="does not exist"):
        read_image_frames(tmp_path / "missing.png")
    solid(COLORS[0], (64, 64)).save(tmp_path / "whole.png")
    (tmp_path / "cut.png").write_bytes((tmp_path / "whole.png").read_bytes()[:60])
    with pytest.raises(TextureError, match="cut.png"):
        load_texture_image(tmp_path / "cut.png")
    with pytest.raises(TextureError, match="expected at least one image file"):
        read_image_sequence([])


def test_settings_that_do_not_fit_the_image_are_refused(tmp_path):
    solid(COLORS[0], (10, 6)).save(tmp_path / "odd.png")
    with pytest.raises(TextureError, match=r"is 10 × 6 px, which does not split into 3 cols × 2 rows"):
        load_texture_image(tmp_path / "odd.png", {"rows": 2, "cols": 3})
    with pytest.raises(TextureError, match="frame_count 7 does not fit in 2 rows × 2 cols"):
        load_texture_image(tmp_path / "odd.png", {"rows": 2, "cols": 2, "frame_count": 7})
    frames = [solid(c) for c in COLORS[:2]]
    frames[0].save(tmp_path / "anim.png", save_all=True, append_images=frames[1:])
    with pytest.raises(TextureError, match="packed into a grid on load; expected no 'rows' setting"):
        load_texture_image(tmp_path / "anim.png", {"rows": 2})


def test_an_atlas_over_the_size_limit_is_shrunk_with_a_warning():
    frames = [np.full((64, 64, 4), (*c, 255), np.uint8) for c in COLORS * 4]   # 20 frames: 5 x 4 of 64 px
    pixels, grid, warnings = pack_atlas(frames, name="fire", max_size_px=256)
    assert (grid.rows, grid.cols) == (4, 5)
    assert max(pixels.shape[:2]) <= 256 and pixels.shape[1] % 5 == 0 and pixels.shape[0] % 4 == 0
    assert len(warnings) == 1 and "fire: 20 frames of 64 × 64 px make a 320 × 256 px atlas" in warnings[0]
    assert "shrunk to 51 × 51 px" in warnings[0]
    # Solid frames stay solid when shrunk.
    image = texture.TextureImage(pixels, grid)
    assert (image.frame_pixels(7)[..., :3] == COLORS[2]).all()


def test_a_sheet_over_the_size_limit_keeps_whole_cells(tmp_path):
    solid(COLORS[0], (300, 100)).save(tmp_path / "wide.png")
    image = load_texture_image(tmp_path / "wide.png", {"rows": 1, "cols": 3}, max_size_px=128)
    assert image.size_px == (126, 42) and image.frame_size_px == (42, 42)
    assert "larger than the 128 px texture size limit (set by ANIMEDITOR_MAX_TEXTURE_PX, 8192 px by default); " \
           "shrunk to 126 × 42 px" in image.warnings[0]


def test_the_schema_names_the_same_texture_settings_as_the_core():
    d = project_schema()["$defs"]
    assert tuple(d["texture"]["properties"]["wrap"]["enum"]) == texture.WRAP_MODES
    assert tuple(d["texture"]["properties"]["blend_mode"]["enum"]) == texture.BLEND_MODES
    assert tuple(d["texture"]["properties"]) == texture.TEXTURE_SETTING_NAMES
    assert tuple(d["flipbook"]["properties"]["loop"]["enum"]) == flipbook.LOOP_MODES
    assert tuple(d["flipbook"]["properties"]["timing"]["enum"]) == flipbook.TIMINGS
    assert tuple(d["flipbook"]["properties"]) == flipbook.FLIPBOOK_SETTING_NAMES
    assert tuple(d["billboard"]["properties"]["mode"]["enum"]) == billboard.BILLBOARD_MODES
    settings = d["asset"]["properties"]["settings"]["properties"]
    assert tuple(settings) == texture.IMAGE_SETTING_NAMES
    assert tuple(settings["filter"]["enum"]) == texture.FILTERS
    assert "billboard" in d["object"]["properties"]["kind"]["enum"]
    json.dumps(d)  # still plain JSON


def test_loading_a_project_names_bad_texture_references_and_settings(tmp_path):
    from animeditor.core.document import Asset, Document
    from animeditor.core.scene_object import SceneObject
    from animeditor.io.project.errors import ProjectError
    from animeditor.io.project.load import load_project
    from animeditor.io.project.save import save_project

    solid(COLORS[0], (8, 8)).save(tmp_path / "sheet.png")
    doc = Document()
    doc.apply_patch({
        ("assets", "sheet"): Asset("image", "sheet.png", {"rows": 2, "cols": 2, "frame_count": 9}),
        ("objects", "fire"): SceneObject("Fire", kind="billboard", data={"texture": {"asset": "smoke"}}),
    })
    save_project(doc, tmp_path / "bad.animproj")
    with pytest.raises(ProjectError) as caught:
        load_project(tmp_path / "bad.animproj")
    found = {p.path: p.found for p in caught.value.problems}
    assert found["objects.fire.data.texture.asset"] == "'smoke' (no such asset)"
    assert "frame_count 9 does not fit in 2 rows × 2 cols" in found["assets.sheet.settings"]
