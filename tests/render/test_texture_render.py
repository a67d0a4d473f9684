"""Textures on the GPU (headless GL): billboards show the atlas frame the flipbook math says, blend
and add as the formulas say, turn as spherical/cylindrical billboards must, sort back to front; UV
animation and wrap modes on a textured plane; filtering; one instanced draw for many billboards.

The camera of most tests sits at (0, 0, 5) looking down −Z with a 90° field of view (160 × 120), so
a quad of half-size s at z = 0 covers |x| < s / 5 / (4/3) · 80 px round the centre column.
"""

import math

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.mesh.primitives import cube, plane
from animeditor.core.scene_object import SceneObject
from animeditor.core.texture.texture import AtlasGrid, TextureImage
from animeditor.core.texture.uv_transform import uv_matrices
from animeditor.render.build import build_frame
from animeditor.render.camera import Camera
from animeditor.render.frame import MeshDraw, RenderFrame
from animeditor.render.texture_draw import BillboardBatch, TextureBinding

from tests.render.texture_fixtures import FRAME_COLORS, atlas_document, billboard, solid_atlas

pytestmark = pytest.mark.gl

BACKGROUND = (0.2, 0.4, 0.6, 1.0)
BACKGROUND_U8 = np.array([51, 102, 153])
CAMERA = Camera.from_look_at((0, 0, 5), (0, 0, 0), math.radians(90))
# Rx(+90°): the XZ plane primitive stands up facing +Z, its v running up.
UPRIGHT = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])


def draw(renderer, ctx, frame):
    renderer.draw(frame, ctx.width, ctx.height, ctx.framebuffer)
    return ctx.read_rgba()


def scene(renderer, ctx, doc, t, camera=CAMERA):
    frame = build_frame(doc, t, camera, show_grid=False, show_axes=False)
    return draw(renderer, ctx, RenderFrame(camera, frame.meshes, billboards=frame.billboards, background=BACKGROUND,
                                           show_grid=False, show_axes=False))


def batch(image, centers, frames=((0, 0, 0.0),), colors=((1, 1, 1, 1),), size=(2.0, 2.0), **settings):
    centers = np.asarray(centers, float).reshape(-1, 3)
    n = len(centers)
    frames = np.broadcast_to(np.asarray(frames, float), (n, 3))
    return BillboardBatch.from_arrays(image, centers, np.tile(size, (n, 1)), frames[:, 0], frames[:, 1], frames[:, 2],
                                      np.broadcast_to(colors, (n, 4)), **settings)


def frame_of(*batches, meshes=(), camera=CAMERA):
    return RenderFrame(camera, meshes, billboards=batches, background=BACKGROUND, show_grid=False, show_axes=False)


ATLAS = TextureImage(solid_atlas(), AtlasGrid(2, 2))


@pytest.mark.parametrize("t, k", [(0.0, 0), (0.5, 1), (1.0, 2), (1.75, 3), (2.0, 0), (2.6, 1)])
def test_at_time_t_the_billboard_shows_the_colours_of_atlas_frame_k(renderer, gl_context, tmp_path, t, k):
    doc = atlas_document(tmp_path)
    doc.apply_patch({("objects", "s"): billboard(flipbook={"fps": 2.0, "loop": "loop", "blend_frames": False})})
    image = scene(renderer, gl_context, doc, t)
    assert image[60, 80, :3].tolist() == list(FRAME_COLORS[k])      # k = floor(2 t) mod 4
    assert image[52, 70, :3].tolist() == list(FRAME_COLORS[k])      # the whole quad (±12 px), not one texel
    assert image[5, 5, :3].tolist() == BACKGROUND_U8.tolist()


def test_blending_half_way_shows_the_mix_of_two_frames(renderer, gl_context, tmp_path):
    doc = atlas_document(tmp_path)
    doc.apply_patch({("objects", "s"): billboard(flipbook={"fps": 2.0, "loop": "loop"})})
    image = scene(renderer, gl_context, doc, 0.25)                   # 0.5 frames: half frame 0, half frame 1
    mix = 0.5 * np.array(FRAME_COLORS[0]) + 0.5 * np.array(FRAME_COLORS[1])
    assert image[60, 80, :3] == pytest.approx(mix, abs=1.0)
    image = scene(renderer, gl_context, doc, 1.125)                  # 2.25 frames: 3/4 frame 2, 1/4 frame 3
    mix = 0.75 * np.array(FRAME_COLORS[2]) + 0.25 * np.array(FRAME_COLORS[3])
    assert image[60, 80, :3] == pytest.approx(mix, abs=1.0)


def test_additive_blending_adds_to_what_is_behind(renderer, gl_context):
    image = TextureImage(solid_atlas(colors=((100, 50, 25),), cols=1), AtlasGrid())
    out = draw(renderer, gl_context, frame_of(batch(image, [0, 0, 0], blend_mode="additive")))
    assert out[60, 80, :3].tolist() == (BACKGROUND_U8 + [100, 50, 25]).tolist()
    # Two additive sprites on top of each other add twice, in any order, and saturate at white.
    out = draw(renderer, gl_context, frame_of(batch(image, [[0, 0, 0], [0, 0, 1]], blend_mode="additive")))
    assert out[60, 80, :3].tolist() == np.minimum(BACKGROUND_U8 + [200, 100, 50], 255).tolist()


def test_alpha_blending_is_over_and_sorted_back_to_front(renderer, gl_context):
    red, green = (TextureImage(solid_atlas(colors=(c,), cols=1, alpha=128), AtlasGrid()) for c in FRAME_COLORS[:2])
    a = 128 / 255
    behind = (1 - a) * BACKGROUND_U8 + a * np.array(FRAME_COLORS[0])
    expected = (1 - a) * behind + a * np.array(FRAME_COLORS[1])      # green nearer (z = 1), over red
    for order in ([[0, 0, 0], [0, 0, 1]], [[0, 0, 1], [0, 0, 0]]):
        colours = [FRAME_COLORS[0] if z == 0 else FRAME_COLORS[1] for _x, _y, z in order]
        image = TextureImage(solid_atlas(colors=colours, cols=2, alpha=128), AtlasGrid(1, 2))
        out = draw(renderer, gl_context, frame_of(batch(image, order, frames=[[0, 0, 0], [1, 1, 0]])))
        assert out[60, 80, :3] == pytest.approx(expected, abs=1.5)
    assert red.opaque is False and green.opaque is False


def test_a_billboard_behind_an_opaque_mesh_is_hidden(renderer, gl_context):
    box = MeshDraw("box", cube(1.0), np.eye(4), (0.0, 0.0, 1.0, 1.0), lit=False)
    out = draw(renderer, gl_context, frame_of(batch(ATLAS, [0, 0, -1]), meshes=(box,)))
    assert out[60, 80, :3].tolist() == [0, 0, 255]                   # the cube, not the sprite behind it
    # The cube's front face spans ±6.7 px, the sprite (6 away, half-size 1) ±10 px round the centre.
    assert out[60, 72, :3].tolist() == list(FRAME_COLORS[0])         # beside the cube the sprite shows


def _extent_px(mask: np.ndarray) -> tuple[int, int]:
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    return cols[-1] - cols[0] + 1, rows[-1] - rows[0] + 1


@pytest.mark.parametrize("mode", ["spherical", "cylindrical"])
def test_billboards_turn_as_their_mode_says(renderer, gl_context, mode):
    # An orthographic camera 40° above the horizon: a spherical quad keeps its full size on screen; a
    # cylindrical one stays upright, so its height is foreshortened by cos 40°.
    pitch = math.radians(40)
    camera = Camera((0, 0, 0), 10.0, math.radians(30), pitch, ortho=True, ortho_height=6.0)
    out = draw(renderer, gl_context, frame_of(batch(ATLAS, [0, 0, 0], size=(3.0, 2.0), mode=mode), camera=camera))
    red = (out[..., :3] == FRAME_COLORS[0]).all(axis=2)
    px_per_unit = 120 / 6.0
    width, height = _extent_px(red)
    expected_height = 2.0 * (math.cos(pitch) if mode == "cylindrical" else 1.0) * px_per_unit
    assert width == pytest.approx(3.0 * px_per_unit, abs=1.5)
    assert height == pytest.approx(expected_height, abs=1.5)
    # Axis-aligned on screen either way: the quad fills its bounding box.
    rows, cols = np.flatnonzero(red.any(axis=1)), np.flatnonzero(red.any(axis=0))
    assert red[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1].mean() > 0.97


def test_a_billboard_looks_the_same_from_every_side_and_a_cube_does_not(renderer, gl_context):
    def views(*, lit_cube):
        out = []
        for yaw in (0.0, 70.0):
            camera = Camera((0, 0, 0), 6.0, math.radians(yaw), math.radians(15))
            meshes = (MeshDraw("cube", cube(1.0), np.eye(4), (0.8, 0.5, 0.2, 1.0)),) if lit_cube else ()
            sprite = () if lit_cube else (batch(ATLAS, [0, 0, 0]),)
            out.append(draw(renderer, gl_context, frame_of(*sprite, meshes=meshes, camera=camera)))
        return out

    a, b = views(lit_cube=False)
    assert np.array_equal(a, b)                                      # flat: nothing changes as the camera orbits
    a, b = views(lit_cube=True)
    assert np.abs(a.astype(int) - b).max() > 30                      # the cube shows other faces, lit otherwise


def test_lit_billboards_take_the_scene_light_and_unlit_ones_their_texels(renderer, gl_context):
    grey = TextureImage(solid_atlas(colors=((160, 160, 160),), cols=1), AtlasGrid())
    unlit = draw(renderer, gl_context, frame_of(batch(grey, [0, 0, 0])))
    lit = draw(renderer, gl_context, frame_of(batch(grey, [0, 0, 0], lit=True)))
    assert unlit[60, 80, :3].tolist() == [160, 160, 160]
    # Blinn-Phong of lighting.glsl for the view-facing normal n = +Z, seen along +Z at the centre.
    key, fill = np.array([0.35, 0.6, 0.72]), np.array([-1.5, 0.3, 1.0])
    key, fill = key / np.linalg.norm(key), fill / np.linalg.norm(fill)
    half = (key + [0, 0, 1]) / np.linalg.norm(key + [0, 0, 1])
    value = 160 / 255 * (0.25 + 0.75 * key[2] + 0.30 * fill[2]) + 0.25 * half[2] ** 32
    assert lit[60, 80, :3] == pytest.approx([255 * min(value, 1.0)] * 3, abs=1.5)


def _red_green(filter="nearest"):
    pixels = np.zeros((1, 2, 4), np.uint8)
    pixels[0, 0], pixels[0, 1] = (255, 0, 0, 255), (0, 255, 0, 255)
    return TextureImage(pixels, AtlasGrid(), filter)


def _plane(texture, size=4.0):
    return MeshDraw("sea", plane(size), UPRIGHT, (1.0, 1.0, 1.0, 1.0), lit=False, texture=texture)


def _column(u, size=4.0):
    """Pixel column of the point at mesh u (0 left .. 1 right) on the upright plane of ``size``."""
    x = (u - 0.5) * size
    return int(round((x / 5.0 / (4 / 3) + 1) / 2 * 160))


def test_a_uv_offset_slides_the_texture_on_the_plane(renderer, gl_context):
    image = _red_green()
    still = draw(renderer, gl_context, frame_of(meshes=(_plane(TextureBinding(image)),)))
    assert still[60, _column(0.25), :3].tolist() == [255, 0, 0] and still[60, _column(0.75), :3].tolist() == [0, 255, 0]
    moved = TextureBinding(image, uv_matrices((0.5, 0.0), (1, 1), 0.0))
    slid = draw(renderer, gl_context, frame_of(meshes=(_plane(moved),)))
    assert slid[60, _column(0.25), :3].tolist() == [0, 255, 0] and slid[60, _column(0.75), :3].tolist() == [255, 0, 0]


@pytest.mark.parametrize("wrap, left, right", [("repeat", (0, 255, 0), (255, 0, 0)),
                                               ("clamp", (255, 0, 0), (0, 255, 0)),
                                               ("mirror", (255, 0, 0), (0, 255, 0))])
def test_wrap_modes_fold_coordinates_outside_the_image(renderer, gl_context, wrap, left, right):
    # uv_scale 2 about the centre: st = 2u − 0.5, so u = 0.1 looks up −0.3 and u = 0.9 looks up 1.3.
    binding = TextureBinding(_red_green(), uv_matrices((0, 0), (2, 1), 0.0), wrap=wrap)
    out = draw(renderer, gl_context, frame_of(meshes=(_plane(binding),)))
    assert out[60, _column(0.1), :3].tolist() == list(left)
    assert out[60, _column(0.9), :3].tolist() == list(right)


def test_nearest_filtering_keeps_texels_sharp_and_linear_blends_them(renderer, gl_context):
    column = _column(0.4)            # 0.4 of the way across a 2-texel image: between the texel centres
    sharp = draw(renderer, gl_context, frame_of(meshes=(_plane(TextureBinding(_red_green("nearest"))),)))
    smooth = draw(renderer, gl_context, frame_of(meshes=(_plane(TextureBinding(_red_green("linear"))),)))
    assert sharp[60, column, :3].tolist() == [255, 0, 0]
    r, g, _b = smooth[60, column, :3].tolist()
    assert 0 < g < r < 255                                           # (0.4 − 0.25) / 0.5 = 30 % of the way to green


def test_a_textured_mesh_plays_its_flipbook(renderer, gl_context, tmp_path):
    doc = atlas_document(tmp_path)
    doc.apply_patch({
        ("objects", "face"): SceneObject("Face", kind="mesh", properties={"rotation_euler": (math.pi / 2, 0, 0),
                                                                       "color": (1.0, 1.0, 1.0, 1.0)},
                                         data={"mesh": {"primitive": "plane", "size": 4.0},
                                               "texture": {"asset": "atlas", "lit": False},
                                               "flipbook": {"timing": "flipbook_frame", "loop": "once"}}),
        ("curves", "blink"): Curve.from_keys("face/flipbook_frame", [Key("a", 0.0, 0.0, "constant"),
                                                                     Key("b", 1.0, 3.0, "constant")]),
    })
    assert scene(renderer, gl_context, doc, 0.5)[60, 80, :3].tolist() == list(FRAME_COLORS[0])
    assert scene(renderer, gl_context, doc, 1.5)[60, 80, :3].tolist() == list(FRAME_COLORS[3])


def test_many_billboards_are_one_instanced_draw_and_the_atlas_uploads_once(renderer, gl_context):
    rng = np.random.default_rng(0)
    centers = rng.uniform(-2, 2, (500, 3))
    frames = np.stack([rng.integers(0, 4, 500), rng.integers(0, 4, 500), rng.random(500)], axis=1)
    sprites = batch(ATLAS, centers, frames=frames, size=(0.3, 0.3))
    draw(renderer, gl_context, frame_of(sprites))
    assert renderer.texture_pass.draw_calls == 1
    textures_after_first = len(renderer.texture_pass.textures)
    uploads = renderer.stats.total
    draw(renderer, gl_context, frame_of(sprites))
    assert len(renderer.texture_pass.textures) == textures_after_first == 1
    assert renderer.stats.total - uploads == 1                       # only the instance buffer


def test_premultiplied_and_straight_alpha_images_composite_alike(renderer, gl_context):
    # Half-covered red: straight (255, 0, 0, 128) is premultiplied (128, 0, 0, 128).
    straight = TextureImage(solid_atlas(colors=((255, 0, 0),), cols=1, alpha=128), AtlasGrid())
    pre_pixels = solid_atlas(colors=((128, 0, 0),), cols=1, alpha=128)
    premultiplied = TextureImage(pre_pixels, AtlasGrid(), premultiplied=True)
    a = draw(renderer, gl_context, frame_of(batch(straight, [0, 0, 0])))[60, 80, :3].astype(int)
    b = draw(renderer, gl_context, frame_of(batch(premultiplied, [0, 0, 0])))[60, 80, :3].astype(int)
    over = (1 - 128 / 255) * BACKGROUND_U8 + 128 / 255 * np.array([255, 0, 0])
    assert a == pytest.approx(over, abs=1.5) and b == pytest.approx(over, abs=1.5)
    # A semi-transparent tint fades the sprite the same way.
    faded = draw(renderer, gl_context, frame_of(batch(ATLAS, [0, 0, 0], colors=((1, 1, 1, 0.25),))))[60, 80, :3]
    assert faded == pytest.approx(0.75 * BACKGROUND_U8 + 0.25 * np.array(FRAME_COLORS[0]), abs=1.5)
