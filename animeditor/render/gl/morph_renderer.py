"""Drawing morphs: blend shapes and keyed states on the GPU, or blended on the CPU and uploaded.

The GPU path keeps each object's targets (or states) in GPU memory and sends per frame only the
non-zero weights as a uniform array (or the blend factor s and two attribute offsets). The CPU path
blends with numpy (one BLAS gemv per attribute) and re-uploads positions and normals. Which path a
renderer uses is :attr:`MorphRenderer.path`, chosen once per renderer by :func:`choose_morph_path`
unless set; a draw the GPU path cannot take (more than 256 active targets, more deltas than a buffer
texture holds) falls back to the CPU for that object.

:meth:`MorphRenderer.feedback` runs the GPU path with transform feedback and returns the blended
vertices, so the two paths can be compared vertex for vertex.
"""

from __future__ import annotations

import ctypes
import time

import numpy as np
from OpenGL import GL

from animeditor.render.frame import MeshDraw
from animeditor.render.gl.buffers import UploadStats
from animeditor.render.gl.morph_buffers import GLBuffer, MorphBuffers, attribute, ring_arrays
from animeditor.render.gl.morph_choice import MORPH_PATHS, choose_morph_path
from animeditor.render.gl.morph_programs import FEEDBACK_VARYINGS, MorphProgram
from animeditor.render.morph_draw import StateMorph, TargetMorph

MAX_ACTIVE = 256           # the uniform arrays' size in morph_targets.vert
EVICT_AFTER_FRAMES = 120   # as the renderer's own meshes
# Texture units of the delta buffers: above the ones other programs sample from, so no unit ever
# holds a 2-D texture and a buffer texture for the same program.
UNIT = 8


class MorphRenderer:
    """The morph programs and per-object buffers of one GL context (made lazily at the first draw)."""

    def __init__(self, path: str | None = None, stats: UploadStats | None = None) -> None:
        if path is not None and path not in MORPH_PATHS:
            raise ValueError(f"morph path must be one of {', '.join(MORPH_PATHS)}; got {path!r}")
        self.path = path
        self.stats = stats if stats is not None else UploadStats()   # the renderer's, to count with its own
        # CPU path: seconds spent blending and uploading in the last finished frame (end_frame), and so far in this one.
        self.frame_blend_s = self.frame_upload_s = 0.0
        self._blend_s = self._upload_s = 0.0
        self._programs: dict[str, MorphProgram] = {}
        self._objects: dict[object, MorphBuffers] = {}
        self._scratch: list[GLBuffer] = []
        self._scalar_texels: bool | None = None
        self._max_texels = 0
        self._fbo = self._rbo = 0

    # ------------------------------------------------------------------ context capabilities
    def _caps(self) -> None:
        if self._scalar_texels is not None:
            return
        major = int(GL.glGetIntegerv(GL.GL_MAJOR_VERSION))
        minor = int(GL.glGetIntegerv(GL.GL_MINOR_VERSION))
        names = {GL.glGetStringi(GL.GL_EXTENSIONS, i) for i in range(int(GL.glGetIntegerv(GL.GL_NUM_EXTENSIONS)))}
        rgb32 = (major, minor) >= (4, 0) or b"GL_ARB_texture_buffer_object_rgb32" in names
        self._scalar_texels = not rgb32
        self._max_texels = int(GL.glGetIntegerv(GL.GL_MAX_TEXTURE_BUFFER_SIZE))
        if self.path is None:
            self.path = choose_morph_path()

    def _vec3_format(self, integer: bool = False) -> int:
        if self._scalar_texels:
            return GL.GL_R32I if integer else GL.GL_R32F
        return GL.GL_RGB32I if integer else GL.GL_RGB32F

    def program(self, name: str) -> MorphProgram:
        got = self._programs.get(name)
        if got is None:
            defines = ("SCALAR_TEXELS",) if self._scalar_texels else ()
            vertex = "morph_targets" if name == "targets_positions" else f"morph_{name}"
            varyings = ("f_object_position",) if name == "targets_positions" else FEEDBACK_VARYINGS
            got = self._programs[name] = MorphProgram(vertex, varyings=varyings, defines=defines)
            got.use()
            samplers = {"targets": ("u_position_deltas", "u_normal_deltas"),
                        "targets_positions": ("u_position_deltas", "u_normal_deltas"),
                        "normals": ("u_positions", "u_faces", "u_ring", "u_ring_range")}.get(name, ())
            for i, sampler in enumerate(samplers):
                got.set_int(sampler, UNIT + i)
        return got

    # ------------------------------------------------------------------ choosing a path
    def path_for(self, morph: TargetMorph | StateMorph) -> str:
        """The path this draw takes: the renderer's, unless the GPU path cannot take it."""
        self._caps()
        if self.path == "cpu":
            return "cpu"
        if isinstance(morph, TargetMorph):
            texels = morph.targets.deltas.size // (1 if self._scalar_texels else 3)
            if texels > self._max_texels or np.count_nonzero(morph.weights) > MAX_ACTIVE:
                return "cpu"
        return "gpu"

    def _buffers(self, draw: MeshDraw, path: str) -> MorphBuffers:
        key = (draw.cache_key, path)
        buffers = self._objects.get(key)
        if buffers is None:
            buffers = self._objects[key] = MorphBuffers(path)
        buffers.unused_frames = -1
        GL.glBindVertexArray(buffers.vao)
        source = draw.morph.source
        if buffers.source is not source:
            self._upload_source(buffers, draw.morph)
        return buffers

    def _upload_source(self, buffers: MorphBuffers, morph: TargetMorph | StateMorph) -> None:
        stats = self.stats
        if isinstance(morph, TargetMorph):
            first = morph.targets.base
        else:
            first = morph.states.first
        buffers.upload_common(first, stats)
        buffers.has_ring = False
        buffers.state_pair = None
        if buffers.path == "gpu" and isinstance(morph, TargetMorph):
            t = morph.targets
            buffers.buffer("position").upload(t.basis[0], stats)
            attribute(0, buffers.buffers["position"], 3)
            buffers.buffer("normal").upload(t.normal_basis[0], stats)
            attribute(1, buffers.buffers["normal"], 3)
            buffers.buffer("position_deltas").upload(t.deltas, stats)
            buffers.buffer("normal_deltas").upload(t.normal_deltas, stats)
        elif buffers.path == "gpu":
            s = morph.states
            buffers.buffer("state_positions").upload(s.positions, stats)
            buffers.buffer("state_normals").upload(s.normals, stats)
        buffers.source = morph.source

    def _ensure_ring(self, buffers: MorphBuffers, morph: TargetMorph) -> None:
        if buffers.has_ring:
            return
        ring, ring_range = ring_arrays(morph.targets)
        buffers.buffer("faces_tbo").upload(morph.targets.base.faces.astype(np.int32), self.stats)
        buffers.buffer("ring").upload(ring, self.stats)
        buffers.buffer("ring_range").upload(ring_range, self.stats)
        buffers.buffer("blended").allocate(morph.targets.vertex_count * 12)
        buffers.has_ring = True

    # ------------------------------------------------------------------ per-frame state
    def _bind_textures(self, textures: list[int]) -> None:
        for i, texture in enumerate(textures):
            GL.glActiveTexture(GL.GL_TEXTURE0 + UNIT + i)
            GL.glBindTexture(GL.GL_TEXTURE_BUFFER, texture)
        GL.glActiveTexture(GL.GL_TEXTURE0)

    def _targets_program(self, buffers: MorphBuffers, morph: TargetMorph, name: str = "targets") -> MorphProgram:
        program = self.program(name)
        program.use()
        active = np.flatnonzero(morph.weights)
        program.set_int("u_vertex_count", buffers.vertex_count)
        program.set_int("u_active_count", len(active))
        program.set_ints("u_active_target", active)
        program.set_floats("u_active_weight", morph.weights[active])
        fmt = self._vec3_format()
        self._bind_textures([buffers.buffers["position_deltas"].as_texture(fmt),
                             buffers.buffers["normal_deltas"].as_texture(fmt)])
        return program

    def _recompute_pass(self, buffers: MorphBuffers, morph: TargetMorph) -> MorphProgram:
        """Pass 1 (blended positions into ``blended`` by transform feedback); returns pass 2's program."""
        self._ensure_ring(buffers, morph)
        self._targets_program(buffers, morph, "targets_positions")
        self._capture([buffers.buffers["blended"]], buffers.vertex_count)
        program = self.program("normals")
        program.use()
        self._bind_textures([buffers.buffers["blended"].as_texture(self._vec3_format()),
                             buffers.buffers["faces_tbo"].as_texture(self._vec3_format(integer=True)),
                             buffers.buffers["ring"].as_texture(GL.GL_R32I),
                             buffers.buffers["ring_range"].as_texture(GL.GL_RG32I)])
        return program

    def _states_program(self, buffers: MorphBuffers, morph: StateMorph) -> MorphProgram:
        program = self.program("sequence")
        program.use()
        pair = (morph.blend.prev, morph.blend.next)
        if buffers.state_pair != pair:
            stride = buffers.vertex_count * 12
            positions, normals = buffers.buffers["state_positions"], buffers.buffers["state_normals"]
            attribute(0, positions, 3, pair[0] * stride)
            attribute(1, normals, 3, pair[0] * stride)
            attribute(3, positions, 3, pair[1] * stride)
            attribute(4, normals, 3, pair[1] * stride)
            buffers.state_pair = pair
        program.set_float("u_s", morph.blend.s)
        return program

    def _cpu_program(self, buffers: MorphBuffers, morph: TargetMorph | StateMorph) -> MorphProgram:
        start = time.perf_counter()
        positions, normals = morph.cpu_blend()
        middle = time.perf_counter()
        buffers.buffer("position").upload(positions, self.stats, dynamic=True)
        attribute(0, buffers.buffers["position"], 3)
        buffers.buffer("normal").upload(normals, self.stats, dynamic=True)
        attribute(1, buffers.buffers["normal"], 3)
        self._blend_s += middle - start
        self._upload_s += time.perf_counter() - middle
        program = self.program("targets")
        program.use()
        program.set_int("u_active_count", 0)
        return program

    def _program_for(self, buffers: MorphBuffers, morph: TargetMorph | StateMorph) -> MorphProgram:
        if buffers.path == "cpu":
            return self._cpu_program(buffers, morph)
        if isinstance(morph, StateMorph):
            return self._states_program(buffers, morph)
        if morph.normals == "recompute":
            return self._recompute_pass(buffers, morph)
        return self._targets_program(buffers, morph)

    # ------------------------------------------------------------------ drawing
    def draw(self, draw: MeshDraw, model_view: np.ndarray, normal_matrix: np.ndarray,
             projection: np.ndarray, ortho: bool) -> None:
        """Draw one morphing MeshDraw (``draw.morph`` set) with the mesh shader's lighting."""
        if draw.morph is None:
            raise ValueError(f"MeshDraw {draw.object_id!r} has no morph to draw")
        buffers = self._buffers(draw, self.path_for(draw.morph))
        program = self._program_for(buffers, draw.morph)
        GL.glBindVertexArray(buffers.vao)
        program.set_mat4("u_projection", projection)
        program.set_bool("u_ortho", ortho)
        program.set_mesh_draw(draw, model_view, normal_matrix)
        GL.glDrawElements(GL.GL_TRIANGLES, buffers.index_count, GL.GL_UNSIGNED_INT, ctypes.c_void_p(0))

    def _complete_framebuffer(self) -> int | None:
        """Bind a 1 x 1 framebuffer of our own if the bound one is incomplete (a surfaceless context's
        default one is): draws fail on it even with rasterisation discarded. Returns the old binding."""
        if GL.glCheckFramebufferStatus(GL.GL_DRAW_FRAMEBUFFER) == GL.GL_FRAMEBUFFER_COMPLETE:
            return None
        previous = int(GL.glGetIntegerv(GL.GL_DRAW_FRAMEBUFFER_BINDING))
        if not self._fbo:
            self._fbo = int(GL.glGenFramebuffers(1))
            self._rbo = int(GL.glGenRenderbuffers(1))
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, self._rbo)
            GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, GL.GL_RGBA8, 1, 1)
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, 0)
            GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._fbo)
            GL.glFramebufferRenderbuffer(GL.GL_DRAW_FRAMEBUFFER, GL.GL_COLOR_ATTACHMENT0, GL.GL_RENDERBUFFER, self._rbo)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._fbo)
        return previous

    def _capture(self, outputs: list[GLBuffer], count: int) -> None:
        """Run the bound program over ``count`` vertices as points, writing its feedback varyings."""
        previous = self._complete_framebuffer()
        for i, buffer in enumerate(outputs):
            GL.glBindBufferBase(GL.GL_TRANSFORM_FEEDBACK_BUFFER, i, buffer.handle)
        GL.glEnable(GL.GL_RASTERIZER_DISCARD)
        GL.glBeginTransformFeedback(GL.GL_POINTS)
        GL.glDrawArrays(GL.GL_POINTS, 0, count)
        GL.glEndTransformFeedback()
        GL.glDisable(GL.GL_RASTERIZER_DISCARD)
        for i in range(len(outputs)):
            GL.glBindBufferBase(GL.GL_TRANSFORM_FEEDBACK_BUFFER, i, 0)
        if previous is not None:
            GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, previous)

    def feedback(self, draw: MeshDraw) -> tuple[np.ndarray, np.ndarray]:
        """The GPU path's blended vertices, read back with transform feedback.

        Returns ((n, 3), (n, 3)) float32 object-space positions and unit normals of ``draw.morph``.
        """
        self._caps()
        buffers = self._buffers(draw, "gpu")
        program = self._program_for(buffers, draw.morph)
        GL.glBindVertexArray(buffers.vao)
        n = buffers.vertex_count
        while len(self._scratch) < 2:
            self._scratch.append(GLBuffer())
        for buffer in self._scratch:
            buffer.allocate(n * 12)
        program.use()
        self._capture(self._scratch, n)
        GL.glBindVertexArray(0)
        positions, normals = (buffer.read(np.float32, n * 3).reshape(n, 3) for buffer in self._scratch)
        return positions, normals

    def end_frame(self) -> None:
        """Release the buffers of objects not drawn for a while; close the frame's timings."""
        stale = []
        for key, buffers in self._objects.items():
            buffers.unused_frames += 1
            if buffers.unused_frames > EVICT_AFTER_FRAMES:
                stale.append(key)
        for key in stale:
            self._objects.pop(key).release()
        self.frame_blend_s, self.frame_upload_s = self._blend_s, self._upload_s
        self._blend_s = self._upload_s = 0.0

    @property
    def cached_object_count(self) -> int:
        return len(self._objects)

    def release(self) -> None:
        """Delete every GL object made here (the context must be current)."""
        for buffers in self._objects.values():
            buffers.release()
        for buffer in self._scratch:
            buffer.release()
        for program in self._programs.values():
            program.release()
        if self._fbo:
            GL.glDeleteFramebuffers(1, [self._fbo])
            GL.glDeleteRenderbuffers(1, [self._rbo])
        self._objects, self._scratch, self._programs = {}, [], {}
        self._fbo = self._rbo = 0


__all__ = ["MAX_ACTIVE", "MorphRenderer"]
