"""Golden images: small scenes compared with approved PNGs by mean absolute difference.

Run with ``ANIMEDITOR_APPROVE_GOLDEN=1`` to (re)write the PNGs after checking the new images by eye.
"""

import math
import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from animeditor.core.mesh.primitives import airplane, cube, icosphere, plane, uv_sphere
from animeditor.render.camera import Camera
from animeditor.render.frame import LineDraw, MeshDraw, PointDraw, RenderFrame

pytestmark = pytest.mark.gl

GOLDEN = Path(__file__).parent / "golden"
# Mean |difference| per channel in 0..255: room for another Mesa's rasteriser, not for a wrong image.
TOLERANCE = 2.0


def translate(x=0.0, y=0.0, z=0.0, scale=1.0) -> np.ndarray:
    m = np.diag([scale, scale, scale, 1.0])
    m[:3, 3] = (x, y, z)
    return m


def scene_cube_grid_axes() -> RenderFrame:
    camera = Camera((0, 0.5, 0), 6.0, math.radians(35), math.radians(25))
    return RenderFrame(camera, (MeshDraw("cube", cube(1.0), translate(0, 0.5, 0), (0.85, 0.45, 0.2, 1.0)),))


def scene_shading() -> RenderFrame:
    camera = Camera((0, 0.8, 0), 5.5, math.radians(10), math.radians(15))
    return RenderFrame(camera, (
        MeshDraw("faceted", icosphere(0.8, 1), translate(-1.0, 0.8, 0), (0.35, 0.75, 0.35, 1.0), flat_shading=True),
        MeshDraw("smooth", uv_sphere(0.8, 32, 16), translate(1.0, 0.8, 0), (0.3, 0.55, 0.9, 1.0)),
    ), show_axes=False)


def scene_overlays() -> RenderFrame:
    camera = Camera((0, 0.6, 0), 7.0, math.radians(-30), math.radians(30))
    t = np.linspace(0.0, 2.0 * math.pi, 40)
    path = np.column_stack([2.5 * np.cos(t), 0.6 + 0.4 * np.sin(2 * t), 2.5 * np.sin(t)])
    keys = path[::8]
    return RenderFrame(
        camera,
        (MeshDraw("plane", airplane(2.2), translate(*path[4]), (0.9, 0.9, 0.92, 1.0), selected=True),
         MeshDraw("glass", plane(2.0), translate(0, 0.01, 0), (0.9, 0.9, 1.0, 0.4), lit=False)),
        (LineDraw(path, np.tile([1.0, 0.85, 0.2, 1.0], (len(path), 1)), "line_strip", 2.0),),
        (PointDraw(keys, np.tile([1.0, 0.3, 0.3, 1.0], (len(keys), 1)), 7.0, on_top=True),),
    )


SCENES = {"cube_grid_axes": scene_cube_grid_axes, "shading": scene_shading, "overlays": scene_overlays}


@pytest.mark.parametrize("name", sorted(SCENES))
def test_golden_image(renderer, gl_context, name, tmp_path):
    renderer.draw(SCENES[name](), gl_context.width, gl_context.height, gl_context.framebuffer)
    image = gl_context.read_rgba()
    path = GOLDEN / f"{name}.png"
    if os.environ.get("ANIMEDITOR_APPROVE_GOLDEN") == "1":
        GOLDEN.mkdir(exist_ok=True)
        Image.fromarray(image).save(path)
        return
    if not path.exists():
        pytest.fail(f"no golden image {path}; run with ANIMEDITOR_APPROVE_GOLDEN=1 after checking the render")
    with Image.open(path) as golden_file:
        golden = np.asarray(golden_file.convert("RGBA"))
    assert golden.shape == image.shape, f"golden is {golden.shape}, render is {image.shape}"
    difference = np.abs(golden.astype(np.int16) - image.astype(np.int16)).mean()
    if difference > TOLERANCE:
        actual = tmp_path / f"{name}_actual.png"
        Image.fromarray(image).save(actual)
        pytest.fail(f"{name}: mean abs difference {difference:.2f} > {TOLERANCE}; the render is at {actual}")


def test_golden_comparison_notices_a_changed_scene(renderer, gl_context):
    """The tolerance is tight enough to catch a visibly different image (the cube moved by its own size)."""
    frame = scene_cube_grid_axes()
    moved = RenderFrame(frame.camera, (MeshDraw("cube", cube(1.0), translate(1.0, 0.5, 0), (0.85, 0.45, 0.2, 1.0)),))
    images = []
    for f in (frame, moved):
        renderer.draw(f, gl_context.width, gl_context.height, gl_context.framebuffer)
        images.append(gl_context.read_rgba().astype(np.int16))
    difference = np.abs(images[0] - images[1]).mean()
    assert difference > TOLERANCE, difference
