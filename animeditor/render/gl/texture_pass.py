"""Drawing textures: textured meshes one by one, billboards as one instanced draw per batch.

The Renderer calls :meth:`TexturePass.draw_mesh` for each MeshDraw that has a texture (its buffers
already bound) and :meth:`TexturePass.draw_billboards` once per frame after the transparent meshes.
Billboards are translucent (a quad shows texels outside its sprite), so they are depth-tested
against the scene but write no depth, and each batch is drawn back to front: the sort is one
argsort of the batch's depths and the upload one buffer write, whatever the number of billboards.

Colours are premultiplied by alpha (render.gl.textures), so ``"alpha"`` blends with
(1, 1 − αs) and ``"additive"`` with (1, 1) — fire adds its light and never darkens what is behind.
Either leaves the framebuffer's alpha as the renderer's default blending would.
"""

from __future__ import annotations

import ctypes
import time

import numpy as np
from OpenGL import GL
from OpenGL.raw.GL.VERSION.GL_1_5 import glBufferSubData as _raw_buffer_sub_data
from OpenGL.raw.GL.VERSION.GL_2_0 import glVertexAttribPointer as _raw_vertex_attrib_pointer

from animeditor.core.texture.billboard import billboard_axes
from animeditor.core.texture.texture import WRAP_MODES
from animeditor.render.frame import MeshDraw
from animeditor.render.gl.buffers import MeshBuffers, UploadStats
from animeditor.render.gl.textures import IncludingProgram, TextureCache
from animeditor.render.texture_draw import INSTANCE_FLOATS, BillboardBatch

# (location, components, first float) of each instance attribute: see render.texture_draw.INSTANCE_FLOATS.
_INSTANCE_ATTRIBUTES = ((0, 3, 0), (1, 2, 3), (2, 3, 5), (3, 4, 8), (4, 3, 12), (5, 3, 15), (6, 1, 18))
_WRAP_CODE = {name: i for i, name in enumerate(WRAP_MODES)}
_GL_WRAP = {"repeat": GL.GL_REPEAT, "clamp": GL.GL_CLAMP_TO_EDGE, "mirror": GL.GL_MIRRORED_REPEAT}


def _renderer_blending() -> None:
    # What Renderer.draw sets up: straight alpha for colour, accumulated alpha.
    GL.glBlendFuncSeparate(GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)


def _premultiplied_blending(blend_mode: str) -> None:
    if blend_mode == "additive":
        GL.glBlendFuncSeparate(GL.GL_ONE, GL.GL_ONE, GL.GL_ZERO, GL.GL_ONE)
    else:
        GL.glBlendFuncSeparate(GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)


def back_to_front(centers: np.ndarray, forward: np.ndarray) -> np.ndarray:
    """Returns the (n,) order that draws (n, 3) centers farthest first along the view direction."""
    # Depth along the view up to a constant (the eye's), which does not change the order.
    depth = centers @ np.asarray(forward, dtype=centers.dtype)
    return np.argsort(-depth, kind="stable")


class TexturePass:
    """The programs, instance buffer and texture cache of textured drawing in one GL context."""

    def __init__(self, stats: UploadStats, mipmaps: bool = True) -> None:
        self.stats = stats
        self.textures = TextureCache(stats, mipmaps)
        self._mesh_program: IncludingProgram | None = None
        self._billboard_program: IncludingProgram | None = None
        self._vao = self._vbo = 0
        self._capacity = 0
        self.draw_calls = 0  # billboard draw calls in the last frame (one per batch)
        # CPU seconds this thread spent inside them: on a GPU, queueing; under llvmpipe, vertex
        # shading and binning done on this thread, which is GPU work however it is paid for.
        self.draw_call_s = 0.0

    def initialize(self) -> None:
        if self._mesh_program is not None:
            return
        self._mesh_program = IncludingProgram("textured_mesh", "mesh.vert", "textured_mesh.frag")
        self._billboard_program = IncludingProgram("billboard", "billboard.vert", "billboard.frag")
        for program in (self._mesh_program, self._billboard_program):
            program.use()
            program.set_int("u_atlas", 0)
        GL.glUseProgram(0)
        self._vao = int(GL.glGenVertexArrays(1))
        self._vbo = int(GL.glGenBuffers(1))
        GL.glBindVertexArray(self._vao)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self._vbo)
        stride = INSTANCE_FLOATS * 4
        for location, components, first in _INSTANCE_ATTRIBUTES:
            GL.glEnableVertexAttribArray(location)
            _raw_vertex_attrib_pointer(location, components, GL.GL_FLOAT, GL.GL_FALSE, stride,
                                       ctypes.c_void_p(first * 4))
            GL.glVertexAttribDivisor(location, 1)
        GL.glBindVertexArray(0)

    def release(self) -> None:
        self.textures.release()
        for program in (self._mesh_program, self._billboard_program):
            if program is not None:
                program.release()
        if self._vao:
            GL.glDeleteVertexArrays(1, [self._vao])
            GL.glDeleteBuffers(1, [self._vbo])
        self._mesh_program = self._billboard_program = None
        self._vao = self._vbo = self._capacity = 0

    def end_frame(self) -> None:
        self.textures.end_frame()

    def _set_atlas(self, program: IncludingProgram, image, wrap: str) -> None:
        layout = self.textures.bind(image, 0)   # u_atlas samples unit 0 (set once, in initialize)
        GL.glUniform2i(program.location("u_grid"), image.grid.cols, image.grid.rows)
        GL.glUniform2f(program.location("u_cell"), *layout.cell)
        GL.glUniform2f(program.location("u_content"), *layout.content)
        GL.glUniform2f(program.location("u_pad"), *layout.pad)
        if image.grid.rows * image.grid.cols == 1:   # one image: the sampler wraps (see flipbook_sample.glsl)
            gl_wrap = _GL_WRAP[wrap]
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_S, gl_wrap)
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_T, gl_wrap)
        program.set_int("u_wrap", _WRAP_CODE[wrap])

    # ------------------------------------------------------------------ meshes
    def draw_mesh(self, draw: MeshDraw, buffers: MeshBuffers, model_view: np.ndarray, normal_matrix: np.ndarray,
                  projection: np.ndarray, ortho: bool) -> None:
        """Draw one textured mesh whose buffers are bound; leaves its own program in use."""
        texture = draw.texture
        program = self._mesh_program
        program.use()
        program.set_mat4("u_projection", projection)
        program.set_bool("u_ortho", ortho)
        program.set_mesh_draw(draw, model_view, normal_matrix)
        program.set_mat3("u_uv_matrix", texture.uv_matrix)
        program.set_vec3("u_frames", (texture.frame_a, texture.frame_b, texture.blend))
        self._set_atlas(program, texture.image, texture.wrap)
        blending = bool(GL.glIsEnabled(GL.GL_BLEND))
        if blending:
            _premultiplied_blending(texture.blend_mode)
        buffers.draw()
        if blending:
            _renderer_blending()

    # ------------------------------------------------------------------ billboards
    def _upload(self, instances: np.ndarray) -> None:
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self._vbo)
        if instances.nbytes > self._capacity:
            # Grow in powers of two, so a slowly growing crowd does not reallocate every frame.
            self._capacity = max(1 << (instances.nbytes - 1).bit_length(), 4096)
            GL.glBufferData(GL.GL_ARRAY_BUFFER, self._capacity, None, GL.GL_STREAM_DRAW)
        # The raw entry point with a plain pointer: PyOpenGL's wrapper costs more than the copy.
        _raw_buffer_sub_data(GL.GL_ARRAY_BUFFER, 0, instances.nbytes, instances.ctypes.data_as(ctypes.c_void_p))
        self.stats.count(instances.nbytes)

    def draw_billboards(self, batches: tuple[BillboardBatch, ...], view: np.ndarray, projection: np.ndarray,
                        ortho: bool) -> None:
        """Draw every batch, back to front within each; alpha batches far to near, then additive ones."""
        self.draw_calls = 0
        self.draw_call_s = 0.0
        batches = [b for b in batches if len(b)]
        if not batches:
            return
        # The view matrix's rows are the camera's right, up and backward directions.
        camera_up, forward = view[1, :3], -view[2, :3]
        order = range(len(batches))
        if len(batches) > 1:
            # Batches as wholes: alpha ones by their farthest quad, additive ones (order-free) last.
            far = [float(np.max(b.centers @ forward.astype(np.float32))) for b in batches]
            order = sorted(order, key=lambda i: (batches[i].blend_mode == "additive", -far[i]))
        program = self._billboard_program
        program.use()
        program.set_mat4("u_view", view)
        program.set_mat4("u_projection", projection)
        program.set_bool("u_ortho", ortho)
        GL.glBindVertexArray(self._vao)
        GL.glEnable(GL.GL_BLEND)
        GL.glDepthMask(GL.GL_FALSE)
        for i in order:
            batch = batches[i]
            right, up, normal = billboard_axes(forward, camera_up, batch.mode)
            # Adding is commutative: additive sprites need no sorting.
            instances = (batch.instances if batch.blend_mode == "additive"
                         else batch.instances[back_to_front(batch.centers, forward)])
            self._upload(instances)
            program.set_vec3("u_right", right)
            program.set_vec3("u_up", up)
            program.set_vec3("u_normal_view", view[:3, :3] @ normal)
            program.set_bool("u_lit", batch.lit)
            self._set_atlas(program, batch.image, batch.wrap)
            _premultiplied_blending(batch.blend_mode)
            start = time.thread_time()
            GL.glDrawArraysInstanced(GL.GL_TRIANGLE_STRIP, 0, 4, len(instances))
            self.draw_call_s += time.thread_time() - start
            self.draw_calls += 1
        GL.glDepthMask(GL.GL_TRUE)
        _renderer_blending()
        GL.glBindVertexArray(0)


__all__ = ["TexturePass", "back_to_front"]
