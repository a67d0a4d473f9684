"""The GL renderer on a headless context: pixels where closed-form projection says they must be.

The camera sits at (0, 0, 5) looking down -Z with a 90° vertical field of view, so a world point
(x, y, 0) lands at NDC (x / 5 / aspect, y / 5) and pixel column (ndc_x + 1) / 2 * W, row (1 - ndc_y) / 2 * H
(rows counted from the top).
"""

import math

import numpy as np
import pytest

from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.primitives import cube, icosphere, plane, uv_sphere
from animeditor.render.camera import Camera
from animeditor.render.frame import LineDraw, MeshDraw, PointDraw, RenderFrame

pytestmark = pytest.mark.gl

BACKGROUND = (0.2, 0.4, 0.6, 1.0)
BACKGROUND_U8 = [51, 102, 153, 255]
RED, GREEN = (1.0, 0.0, 0.0, 1.0), (0.0, 1.0, 0.0, 1.0)
CAMERA = Camera.from_look_at((0, 0, 5), (0, 0, 0), math.radians(90))


def translate(x=0.0, y=0.0, z=0.0) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def pixel_of(point, w=160, h=120, distance=5.0):
    """(row, column) of a world point on the z = 0 plane for CAMERA."""
    ndc_x = point[0] / distance / (w / h)
    ndc_y = point[1] / distance
    return int((1 - ndc_y) / 2 * h), int((ndc_x + 1) / 2 * w)


def render(renderer, ctx, *meshes, camera=CAMERA, lines=(), points=(), grid=False, axes=False, background=BACKGROUND):
    frame = RenderFrame(camera, tuple(meshes), tuple(lines), tuple(points), background, grid, axes)
    renderer.draw(frame, ctx.width, ctx.height, ctx.framebuffer)
    return ctx.read_rgba()


def unlit(object_id, mesh, matrix=None, color=RED, **kw):
    return MeshDraw(object_id, mesh, translate() if matrix is None else matrix, color, lit=False, **kw)


def test_unlit_red_cube_fills_its_centre_and_leaves_the_background(renderer, gl_context):
    image = render(renderer, gl_context, unlit("box", cube(1.0)))
    assert image.shape == (120, 160, 4) and image.dtype == np.uint8
    assert image[60, 80].tolist() == [255, 0, 0, 255]
    assert image[2, 2].tolist() == BACKGROUND_U8
    assert image[-3, -3].tolist() == BACKGROUND_U8
    # The front face spans x, y in [-0.5, 0.5] at z = 0.5 (distance 4.5): 0.5 / 4.5 / (4/3) of half the width.
    half_width_px = 0.5 / 4.5 / (4 / 3) * 80
    red_columns = np.flatnonzero((image[60, :, :3] == [255, 0, 0]).all(axis=1))
    assert red_columns.size == pytest.approx(2 * half_width_px, abs=2)


@pytest.mark.parametrize("near_first", [True, False])
def test_nearer_object_hides_farther_one_whatever_the_draw_order(renderer, gl_context, near_first):
    near = unlit("near", cube(1.0), translate(0.3, 0, 1.5), GREEN)
    far = unlit("far", cube(2.0), translate(0, 0, 0), RED)
    image = render(renderer, gl_context, *((near, far) if near_first else (far, near)))
    assert image[60, 80].tolist() == [0, 255, 0, 255]
    # Outside the near cube's footprint the far cube shows.
    row, col = pixel_of((-0.8, 0.0))
    assert image[row, col].tolist() == [255, 0, 0, 255]


def test_a_moved_object_is_drawn_where_it_was_moved(renderer, gl_context):
    small = cube(0.5)
    for x in (-1.0, 1.0):
        image = render(renderer, gl_context, unlit("box", small, translate(x, 0, 0)))
        here, there = pixel_of((x, 0)), pixel_of((-x, 0))
        assert image[here].tolist() == [255, 0, 0, 255]
        assert image[there].tolist() == BACKGROUND_U8


def test_images_come_back_top_row_first(renderer, gl_context):
    image = render(renderer, gl_context, unlit("box", cube(0.5), translate(0, 1.0, 0)))
    row, col = pixel_of((0, 1.0))
    assert row < 60
    assert image[row, col].tolist() == [255, 0, 0, 255]
    assert image[120 - 1 - row, col].tolist() == BACKGROUND_U8


def test_orthographic_camera(renderer, gl_context):
    camera = Camera((0, 0, 0), 5.0, ortho=True, ortho_height=4.0)
    image = render(renderer, gl_context, unlit("box", cube(1.0), translate(1.0, 0, 0)), camera=camera)
    # 4 world units tall -> 30 px per unit; x = 1 lands 30 px right of centre whatever the depth.
    assert image[60, 80 + 30].tolist() == [255, 0, 0, 255]
    assert image[60, 80 + 30 + 18].tolist() == BACKGROUND_U8


def _brightness(image, rows, cols):
    return image[rows, cols, :3].astype(float).mean()


def test_lit_sphere_is_brighter_toward_the_key_light(renderer, gl_context):
    gray = (0.6, 0.6, 0.6, 1.0)
    image = render(renderer, gl_context, MeshDraw("ball", uv_sphere(1.5, 48, 24), translate(), gray))
    # The sphere covers a disc of radius ~19 px around (60, 80).
    upper_right = _brightness(image, slice(45, 52), slice(83, 92))
    lower_left = _brightness(image, slice(68, 75), slice(68, 77))
    assert upper_right > lower_left + 30
    disc = image[50:70, 72:88, :3].astype(int)
    assert np.ptp(disc[..., 0]) > 20, "shading varies across the sphere"
    assert np.all(disc[..., 0] == disc[..., 1]) and np.all(disc[..., 1] == disc[..., 2]), "white lights keep gray gray"


def test_flat_shading_gives_one_colour_per_face_and_smooth_shading_a_gradient(renderer, gl_context):
    mesh = icosphere(1.5, 0)
    # The face turned most toward the camera, and a 5 x 5 pixel patch around its centroid.
    centroids = mesh.positions[mesh.faces].mean(axis=1)
    centroid = centroids[np.argmax(mesh.face_normals()[:, 2])]
    scale = 5.0 / (5.0 - centroid[2])   # perspective: points nearer the eye spread out
    row, col = pixel_of(centroid[:2] * scale)
    patch = (slice(row - 2, row + 3), slice(col - 2, col + 3))
    gray = (0.7, 0.7, 0.7, 1.0)
    flat = render(renderer, gl_context, MeshDraw("ico", mesh, translate(), gray, flat_shading=True))[patch]
    smooth = render(renderer, gl_context, MeshDraw("ico", mesh, translate(), gray, flat_shading=False))[patch]
    assert np.ptp(flat[..., 0]) <= 1, "one face, one colour"
    assert np.ptp(smooth[..., 0]) >= 3, "interpolated vertex normals vary across the face"


def test_transparent_mesh_blends_over_what_is_behind(renderer, gl_context):
    behind = unlit("behind", cube(1.0), translate(0, 0, -1), GREEN)
    veil = MeshDraw("veil", plane(3.0), np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1.0]]),
                    (1.0, 0.0, 0.0, 0.5), lit=False)
    image = render(renderer, gl_context, veil, behind)
    np.testing.assert_allclose(image[60, 80, :3], [128, 127, 0], atol=2)
    np.testing.assert_allclose(image[45, 80, :3], 0.5 * np.array([255, 0, 0]) + 0.5 * np.array(BACKGROUND_U8[:3]),
                               atol=2)


def test_selected_object_is_tinted_toward_the_selection_colour(renderer, gl_context):
    plain = render(renderer, gl_context, unlit("box", cube(1.0)))[60, 80]
    chosen = render(renderer, gl_context, unlit("box", cube(1.0), selected=True))[60, 80]
    assert plain.tolist() == [255, 0, 0, 255]
    # Mixed toward orange (1, 0.55, 0.1): green rises more than blue, red stays high.
    assert chosen[1] > 20 and chosen[1] > chosen[2] and chosen[0] > 200


def test_lines_are_as_wide_as_asked(renderer, gl_context):
    white = np.ones((2, 4), np.float32)
    line = LineDraw(np.array([(-10, 0, 0), (10, 0, 0)]), white, "lines", width_px=6.0, on_top=True)
    image = render(renderer, gl_context, lines=[line])
    lit_rows = np.flatnonzero(image[:, 40, 0] > 200)
    assert lit_rows.tolist() == [57, 58, 59, 60, 61, 62]
    assert image[50, 40].tolist() == BACKGROUND_U8


def test_lines_crossing_the_near_plane_are_clipped_not_flipped(renderer, gl_context):
    # From behind the eye (z = 10) to far in front: on screen it must stay below the horizon.
    line = LineDraw(np.array([(0, -1, 10), (0, -1, -50)]), np.ones((2, 4), np.float32), "line_strip", 3.0)
    image = render(renderer, gl_context, lines=[line])
    lit = np.argwhere(image[..., 0] > 200)
    assert len(lit) > 50
    assert lit[:, 0].min() >= 60, "no part of the line may appear above the horizon"
    assert lit[:, 0].max() == 119, "the near part runs off the bottom of the screen"


def test_points_are_round_and_sized_in_pixels(renderer, gl_context):
    point = PointDraw(np.zeros((1, 3)), np.array([(1.0, 1.0, 0.0, 1.0)]), size_px=12.0)
    image = render(renderer, gl_context, points=[point])
    yellow = [255, 255, 0, 255]
    centre = (60, 80)
    assert image[centre].tolist() == yellow
    assert image[60, 80 + 4].tolist() == yellow
    assert image[60 + 5, 80 + 5].tolist() == BACKGROUND_U8, "the square's corner is cut away"
    assert image[60, 80 + 8].tolist() == BACKGROUND_U8


def test_grid_and_axes_from_above(renderer, gl_context):
    top = Camera((0, 0, 0), 10.0, 0.0, math.radians(89.5), ortho=True, ortho_height=6.0)
    dark = (0.1, 0.1, 0.1, 1.0)
    image = render(renderer, gl_context, camera=top, grid=True, axes=True, background=dark)
    px = 120 / 6.0   # pixels per world unit; screen right = +X, screen up = -Z
    on_line = image[60 + int(1 * px), 80 + int(1.5 * px)]     # the grid line z = +1
    between = image[60 + int(0.5 * px), 80 + int(1.5 * px)]
    assert on_line[0] > 40 and abs(int(on_line[0]) - int(on_line[2])) < 5, "a gray grid line"
    assert between.tolist() == [26, 26, 26, 255]
    x_axis = image[60, 80 + int(0.75 * px)]
    z_axis = image[60 + int(0.75 * px), 80]
    negative_x = image[60, 80 - int(0.75 * px)]
    assert x_axis[0] > x_axis[1] + 60 and x_axis[0] > x_axis[2] + 60, "+X axis is red"
    assert z_axis[2] > z_axis[0] + 60, "+Z axis is blue (toward the bottom of a top view)"
    assert negative_x[0] > 40 and abs(int(negative_x[0]) - int(negative_x[2])) < 5, "-X shows only the gray grid line"


# -- dirty flags ----------------------------------------------------------------------------


def _draw(renderer, ctx, *meshes, lines=(), grid=True, axes=True):
    renderer.draw(RenderFrame(CAMERA, meshes, lines, (), BACKGROUND, grid, axes), ctx.width, ctx.height,
                  ctx.framebuffer)
    return renderer.stats.frame


def test_a_second_frame_with_the_same_meshes_uploads_nothing(renderer, gl_context):
    box = cube()
    path = LineDraw(np.zeros((4, 3)), np.ones((4, 4)), "line_strip")
    first = _draw(renderer, gl_context, MeshDraw("a", box), lines=[path])
    # positions, normals, uvs, faces of the cube; grid and axes positions and colours; the path's two.
    assert first == 4 + 2 + 2 + 2
    assert _draw(renderer, gl_context, MeshDraw("a", box), lines=[path]) == 0
    moved = MeshDraw("a", box, translate(1, 2, 3), (0.1, 0.2, 0.3, 1.0), selected=True, flat_shading=True)
    assert _draw(renderer, gl_context, moved, lines=[path]) == 0, "transforms and materials are uniforms"
    # Two objects sharing one mesh share its buffers.
    assert _draw(renderer, gl_context, MeshDraw("a", box), MeshDraw("b", box, translate(2)), lines=[path]) == 0
    assert renderer.cached_mesh_count == 1


def test_only_the_changed_buffer_is_uploaded_again(renderer, gl_context):
    base = uv_sphere(1.0, 16, 8)
    _draw(renderer, gl_context, MeshDraw("face", base, mesh_key="face"))
    # A morph: new positions, the same normals, uvs and faces arrays.
    morphed = Mesh(base.positions * 1.1, base.normals, base.uvs, base.faces, "face")
    assert _draw(renderer, gl_context, MeshDraw("face", morphed, mesh_key="face")) == 1
    assert _draw(renderer, gl_context, MeshDraw("face", morphed, mesh_key="face")) == 0
    new_mesh = icosphere(1.0, 1)   # no uvs: positions, normals, faces
    assert _draw(renderer, gl_context, MeshDraw("face", morphed, mesh_key="face"), MeshDraw("x", new_mesh)) == 3


def test_new_line_data_uploads_and_the_grid_stays_cached(renderer, gl_context):
    _draw(renderer, gl_context)
    assert _draw(renderer, gl_context) == 0
    path = LineDraw(np.zeros((2, 3)), np.ones((2, 4)))
    assert _draw(renderer, gl_context, lines=[path]) == 2
    assert _draw(renderer, gl_context, lines=[LineDraw(np.ones((2, 3)), path.colors)]) == 1


def test_meshes_unused_for_a_while_are_evicted(renderer, gl_context, monkeypatch):
    from animeditor.render.gl import renderer as renderer_module

    monkeypatch.setattr(renderer_module, "EVICT_AFTER_FRAMES", 2)
    box = cube()
    _draw(renderer, gl_context, MeshDraw("a", box))
    for _ in range(2):
        _draw(renderer, gl_context)
    assert renderer.cached_mesh_count == 1, "kept while recently used"
    _draw(renderer, gl_context)
    assert renderer.cached_mesh_count == 0
    assert _draw(renderer, gl_context, MeshDraw("a", box)) == 4


def test_draw_needs_initialize_and_a_real_viewport(gl_context):
    from animeditor.render.gl.renderer import Renderer

    gl_context.make_current()
    with pytest.raises(RuntimeError, match="before initialize"):
        Renderer().draw(RenderFrame(CAMERA), 10, 10)
    renderer = Renderer()
    renderer.initialize()
    try:
        with pytest.raises(ValueError, match="at least 1 x 1 pixels; got 0 x 10"):
            renderer.draw(RenderFrame(CAMERA), 0, 10)
    finally:
        renderer.release()
        gl_context.done_current()
