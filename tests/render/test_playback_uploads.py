"""Playback uploads only what changed (render.gl.buffers), and the viewport's render target
(render.gl.render_target) draws at a chosen scale and sample count."""

from __future__ import annotations

import numpy as np
import pytest
from OpenGL import GL

from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document
from animeditor.core.mesh.primitives import cube
from animeditor.core.scene_object import SceneObject
from animeditor.core.target import format_target
from animeditor.render.build import build_frame
from animeditor.render.camera import Camera
from animeditor.render.frame import LineDraw, MeshDraw, PointDraw, RenderFrame
from animeditor.render.gl.render_target import RenderTarget

CAMERA = Camera(target=(0.0, 0.5, 0.0), distance=9.0, yaw_rad=0.6, pitch_rad=0.4)
RED = (1.0, 0.0, 0.0, 1.0)


def transforms_only_document(move_empty: bool = False) -> Document:
    """Two meshes (and an empty) whose location, rotation and scale are keyed; nothing else animates."""
    doc = Document(fps=24.0, frame_start=0, frame_end=24)
    doc.set_object("ball", SceneObject(name="Ball", kind="mesh", data={"mesh": {"primitive": "uv_sphere"}}))
    doc.set_object("box", SceneObject(name="Box", kind="mesh", data={"mesh": {"primitive": "cube"}}))
    doc.set_object("pivot", SceneObject(name="Pivot", kind="empty"))
    channels = [("ball", "location", 0), ("ball", "location", 1), ("box", "rotation_euler", 1), ("box", "scale", 0)]
    patch = {}
    for i, (oid, prop, comp) in enumerate(channels + [("pivot", "location", 2)] * move_empty):
        target = format_target(oid, prop, comp)
        patch[("curves", target)] = Curve.from_arrays(target, key_ids=["a", "b"], times=[0.0, 1.0],
                                                      values=[0.0, 1.0 + i])
    doc.apply_patch(patch)
    return doc


def _play(renderer, ctx, doc, selection) -> list[tuple[int, int]]:
    """(uploads, bytes) of each frame after the first of one second of playback."""
    renderer.draw(build_frame(doc, 0.0, CAMERA, selection=selection), ctx.width, ctx.height, ctx.framebuffer)
    uploads, moved = [], set()
    for frame in range(1, 25):
        f = build_frame(doc, frame / doc.fps, CAMERA, selection=selection)
        moved.add(float(f.meshes[0].world_matrix[0, 3]))
        renderer.draw(f, ctx.width, ctx.height, ctx.framebuffer)
        uploads.append((renderer.stats.frame, renderer.stats.bytes_frame))
    assert len(moved) > 20, "the objects really moved"
    return uploads


@pytest.mark.parametrize("selection", [(), ("ball",), ("ball", "box", "pivot")])
def test_playing_a_scene_where_only_transforms_change_uploads_no_vertex_data(renderer, gl_context, selection):
    assert set(_play(renderer, gl_context, transforms_only_document(), selection)) == {(0, 0)}


def test_a_moving_empty_uploads_only_its_cross(renderer, gl_context):
    # An empty is drawn as lines in world space: its 6 positions (72 bytes) move, its colours do not.
    assert set(_play(renderer, gl_context, transforms_only_document(move_empty=True), ())) == {(1, 6 * 3 * 4)}


def _frame(*meshes, lines=(), points=()):
    return RenderFrame(CAMERA, meshes, lines, points, (0.1, 0.1, 0.1, 1.0), False, False)


def test_a_new_array_with_the_same_small_data_is_not_uploaded_again(renderer, gl_context):
    w, h, fbo = gl_context.width, gl_context.height, gl_context.framebuffer
    positions = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    colors = np.ones((2, 4))
    renderer.draw(_frame(lines=[LineDraw(positions, colors)], points=[PointDraw(positions, colors)]), w, h, fbo)
    # Rebuilt arrays, same values (a draw list made again every frame): nothing uploads.
    renderer.draw(_frame(lines=[LineDraw(positions.copy(), colors.copy())],
                         points=[PointDraw(positions.copy(), colors.copy())]), w, h, fbo)
    assert renderer.stats.frame == 0
    # One point moves: only that buffer uploads; the colours stay.
    renderer.draw(_frame(lines=[LineDraw(positions.copy(), colors.copy())],
                         points=[PointDraw(positions + 0.5, colors.copy())]), w, h, fbo)
    assert renderer.stats.frame == 1
    # A mesh rebuilt with equal arrays (a procedural shape made again) uploads nothing; new positions do.
    box = cube()
    renderer.draw(_frame(MeshDraw("a", box, mesh_key="a")), w, h, fbo)
    again = type(box)(box.positions.copy(), box.normals.copy(), box.uvs.copy(), box.faces.copy(), box.name)
    renderer.draw(_frame(MeshDraw("a", again, mesh_key="a")), w, h, fbo)
    assert renderer.stats.frame == 0
    bigger = type(box)(box.positions * 2.0, box.normals.copy(), box.uvs.copy(), box.faces.copy(), box.name)
    renderer.draw(_frame(MeshDraw("a", bigger, mesh_key="a")), w, h, fbo)
    assert renderer.stats.frame == 1


def _read(fbo: int, w: int, h: int) -> np.ndarray:
    GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, fbo)
    GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
    pixels = np.empty((h, w, 4), dtype=np.uint8)
    GL.glReadPixels(0, 0, w, h, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, pixels)
    GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
    return pixels[::-1]


@pytest.mark.parametrize("scale, samples", [(1.0, 4), (0.5, 0), (0.5, 4), (1.0, 0)])
def test_the_render_target_draws_at_its_scale_and_samples_and_fills_the_destination(renderer, gl_context, scale,
                                                                                    samples):
    w, h = gl_context.width, gl_context.height
    destination = gl_context._resolve_fbo   # the session context's single-sample framebuffer
    frame = _frame(MeshDraw("a", cube(), color=RED, lit=False))
    target = RenderTarget()
    try:
        size = target.draw(renderer, frame, w, h, destination, scale, samples)
        assert size == (round(w * scale), round(h * scale)) == target.last_size
        assert target.last_samples == (samples if samples > 1 else 0)
        image = _read(destination, w, h)
    finally:
        target.release()
    centre = image[h // 2, w // 2]
    assert centre[0] > 200 and centre[1] < 40, "the cube covers the centre, scaled up to the whole destination"
    assert tuple(image[2, 2, :3]) == (26, 26, 26), "the background fills the corners"
    # Multisampling gives the cube's edges intermediate shades; without it there are only two colours.
    reds = np.unique(image[..., 0])
    if samples and scale == 1.0:
        assert len(reds) > 2
    if not samples and scale == 1.0:
        assert len(reds) == 2


def test_the_render_target_refuses_a_scale_outside_0_1(renderer, gl_context):
    with pytest.raises(ValueError, match="render scale"):
        RenderTarget().draw(renderer, _frame(), 10, 10, 0, 1.5)
