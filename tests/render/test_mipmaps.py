"""Mipmapped textures: the far sea of the texture demo stops shimmering (its high-frequency energy
drops, its mean colour stays), and a flipbook atlas's frames keep their own colours at coarse mip
levels (the per-cell border), so a far-away sprite never shows its neighbour's frame."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from animeditor.core.texture.texture import AtlasGrid, TextureImage
from animeditor.render.camera import Camera
from animeditor.render.frame import RenderFrame
from animeditor.render.gl.textures import padded_atlas

from tests.render.texture_fixtures import FRAME_COLORS, solid_atlas

ROOT = Path(__file__).resolve().parents[2]


def test_padded_atlas_keeps_every_cell_apart_at_every_mip_level():
    rng = np.random.default_rng(3)
    rows, cols, px = 2, 3, 16
    pixels = rng.integers(0, 256, (rows * px, cols * px, 4), dtype=np.uint8)
    out, layout = padded_atlas(pixels, rows, cols, levels=3)
    assert layout.levels == 3
    H, W = out.shape[:2]
    for r in range(rows):
        for c in range(cols):
            x0 = round((c * layout.cell[0] + layout.pad[0]) * W)
            y0 = round(((rows - 1 - r) * layout.cell[1] + layout.pad[1]) * H)   # from the bottom (GL's v)
            y0 = H - y0 - px                                                      # back to rows from the top
            assert np.array_equal(out[y0:y0 + px, x0:x0 + px], pixels[r * px:(r + 1) * px, c * px:(c + 1) * px])
    # A box-filtered level L texel covers 2**L x 2**L texels: none of them may come from another cell.
    cell_h, cell_w = round(layout.cell[1] * H), round(layout.cell[0] * W)
    assert cell_h % 8 == 0 and cell_w % 8 == 0 and cell_w >= px + 16


def test_a_single_image_keeps_its_full_mip_chain():
    out, layout = padded_atlas(np.zeros((64, 32, 4), np.uint8), 1, 1)
    assert out.shape == (64, 32, 4) and layout.levels == 6 and layout.cell == (1.0, 1.0)


def test_cells_too_small_to_pad_fall_back_to_the_plain_layout():
    out, layout = padded_atlas(np.zeros((1, 2, 4), np.uint8), 1, 2)
    assert out.shape == (1, 2, 4) and layout.levels == 0 and layout.cell == (0.5, 1.0)


def _render(renderer, ctx, frame):
    renderer.draw(frame, ctx.width, ctx.height, ctx.framebuffer)
    return ctx.read_rgba()


def _high_frequency_energy(gray: np.ndarray) -> float:
    lap = 4 * gray[1:-1, 1:-1] - gray[:-2, 1:-1] - gray[2:, 1:-1] - gray[1:-1, :-2] - gray[1:-1, 2:]
    return float(np.mean(lap ** 2))


@pytest.mark.gl
def test_the_far_sea_of_the_texture_demo_stops_aliasing():
    from animeditor.io.project.load import load_project
    from animeditor.render.build import build_frame
    from animeditor.render.gl.context import GLUnavailableError, HeadlessContext
    from animeditor.render.gl.renderer import Renderer
    from animeditor.render.offline import view_camera

    doc = load_project(ROOT / "examples" / "texture_demo.animproj")
    width, height = 480, 320
    camera = view_camera(doc, width / height)
    picture = build_frame(doc, 1.0, camera, show_grid=False, show_axes=False, show_bones=False)
    sea = [m for m in picture.meshes if m.object_id == "sea"]
    assert sea, "the texture demo has its sea"
    picture = replace(picture, meshes=tuple(sea), billboards=(), lines=(), points=(), background=(0, 0, 0, 1))
    images = {}
    try:
        context = HeadlessContext(width, height)
        context.open()
    except GLUnavailableError as error:
        pytest.skip(f"no headless OpenGL 3.3 context: {error}")
    with context:
        for mipmaps in (False, True):
            renderer = Renderer()
            renderer.texture_pass.textures.mipmaps = mipmaps
            renderer.initialize()
            try:
                images[mipmaps] = _render(renderer, context, picture)[..., :3].astype(float)
            finally:
                renderer.release()
    covered = np.flatnonzero(images[True].sum(axis=(1, 2)) > 0)
    top = int(covered.min())           # the horizon: the first image row the sea reaches
    band = slice(top + 2, top + 32)    # the far sea, the 30 rows below it
    gray = {m: img[band].mean(axis=2) for m, img in images.items()}
    before, after = _high_frequency_energy(gray[False]), _high_frequency_energy(gray[True])
    assert after < 0.5 * before, (before, after)
    assert abs(gray[True].mean() - gray[False].mean()) < 0.05 * gray[False].mean()


@pytest.mark.gl
def test_a_far_away_sprite_shows_its_own_frame_at_coarse_mip_levels(renderer, gl_context):
    from tests.render.test_texture_render import BACKGROUND, batch

    # 32-texel cells drawn ~3 pixels wide: sampled from the coarsest levels the border allows.
    image = TextureImage(solid_atlas(cell_px=32), AtlasGrid(2, 2))
    camera = Camera.from_look_at((0, 0, 60), (0, 0, 0), math.radians(90))
    for k, color in enumerate(FRAME_COLORS):
        frame = RenderFrame(camera, (), billboards=(batch(image, [(0, 0, 0)], frames=((k, k, 0.0),), size=(3.0, 3.0)),),
                            background=BACKGROUND, show_grid=False, show_axes=False)
        img = _render(renderer, gl_context, frame)
        centre = img[gl_context.height // 2, gl_context.width // 2, :3].astype(int)
        assert np.abs(centre - np.array(color)).max() <= 8, (k, centre, color)
