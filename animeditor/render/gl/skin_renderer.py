"""Drawing skinned meshes (and meshes with per-vertex colours): skinning in a vertex shader pass.

A skinned draw is two GPU passes every frame: the skinning pass (``skinned_mesh.vert`` with the
method's defines) runs once per vertex, as points with rasterisation discarded, and writes the
skinned scene-space positions and normals into two buffers by transform feedback; the draw then
shades the mesh's triangles from those buffers with the plain (unskinned) variant of the same shader.
Skinning inside the indexed draw instead would skin each vertex as often as the rasteriser shades it:
llvmpipe's vertex cache is small, and it shades the benchmark sphere's 99,904 vertices 396,182 times
(``benchmarks/bench_skinning_gpu.py``: that made the skinned draw 1.5-1.6x the unskinned one).

Per object (by the draw's ``cache_key``), on top of the mesh's own buffers (``MeshBuffers``:
positions, normals, uvs, faces, each re-uploaded only when its array changes; its VAO feeds the
skinning pass)::

    VBO joints   int32   (n, 4) or (n, 8)  -> attributes 3 (ivec4) and 5 (ivec4, 8 influences only)
    VBO weights  float32 (n, 4) or (n, 8)  -> attributes 4 (vec4) and 6
    VBO colors   float32 (n, 4)            -> attribute 7 (disabled without vertex colours)
    UBO or TBO joint data  vec4 rows / RGBA32F texels, 3 per joint (linear) or 5 (dual quaternion),
                           ``SkinBinding.joint_texels``
    TF skinned_positions, skinned_normals  float32 (n, 3): the skinning pass's output; with the
                           mesh's uvs, faces and the colours, the draw VAO's attributes 0, 1, 2, 7

Joints, weights and colours are uploaded when their arrays change (the skin's arrays are the same
objects every frame, so once per mesh); the joint data every frame (j x 48 or 80 bytes). The joint
data goes into a uniform block when it fits (``GL_MAX_UNIFORM_BLOCK_SIZE``: at least 16 KiB, 341
linear joints; llvmpipe's 64 KiB holds 1,365), since llvmpipe reads uniforms far faster than it
fetches buffer texels (``benchmarks/bench_skinning_gpu.py``), and otherwise into a texture buffer,
which holds any number of joints (GL 3.3 guarantees 65,536 texels, 13,107 joints of 5 texels).

A MeshDraw with a morph and a skin has its morph blended on the CPU first, then skinned on the GPU.

:meth:`SkinRenderer.feedback` runs the skinning pass a draw runs and reads its output buffers back,
so tests compare them with the numpy reference (``core.skeleton.skinning.skin_vertices``).
"""

from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import GL
from OpenGL.raw.GL.VERSION.GL_2_0 import glVertexAttribPointer as _raw_vertex_attrib_pointer
from OpenGL.raw.GL.VERSION.GL_3_0 import glVertexAttribIPointer as _raw_vertex_attrib_i_pointer

from animeditor.core.mesh.mesh import Mesh
from animeditor.render.frame import MeshDraw
from animeditor.render.gl.buffers import MeshBuffers, UploadStats
from animeditor.render.gl.morph_buffers import GLBuffer, attribute
from animeditor.render.gl.morph_programs import FEEDBACK_VARYINGS, MorphProgram, _compile
from animeditor.render.gl.programs import Program

EVICT_AFTER_FRAMES = 120   # as the renderer's own meshes
UNIT = 12                  # the joint texture buffer's unit: above the morph path's (8..11)
BLOCK_BINDING = 1          # the joint uniform block's binding point
METHOD_DEFINES = {"linear": "LINEAR", "dual_quaternion": "DUAL_QUATERNION"}


MIN_BLOCK_ROWS = 64


def block_rows(rows: int, capacity: int) -> int | None:
    """The uniform block size (vec4 rows, a power of two >= 64, so few program variants) holding
    ``rows``, or None when more than ``capacity`` rows would be needed (then a texture buffer)."""
    size = MIN_BLOCK_ROWS
    while size < rows:
        size *= 2
    return size if size <= capacity else None


def variant_of(skin, width: int, block: int | None = None) -> tuple[str, ...]:
    """The skinning defines of a SkinBinding (or None) with joints/weights ``width`` (4 or 8) wide,
    its joint data in a uniform block of ``block`` rows (None: a texture buffer)."""
    if skin is None:
        return ()
    out = [METHOD_DEFINES[skin.method]]
    if block is not None:
        out.append(f"JOINT_BLOCK {block}")
    if skin.method == "dual_quaternion" and skin.scale_matrices is not None:
        out.append("SCALED")
    if width > 4:
        out.append("INFLUENCES_8")
    return tuple(out)


class SkinProgram(MorphProgram):
    """``skinned_mesh.vert`` of one variant: ``variant`` the skinning defines (``LINEAR`` or
    ``DUAL_QUATERNION``, ``SCALED``, ``INFLUENCES_8``): the skinning pass, a vertex shader alone whose
    transform feedback is the skinned scene-space position and normal; none: the draw, with
    ``mesh.frag``, per-vertex colours when ``vertex_color``. Variants, not uniforms, because llvmpipe
    runs both sides of a branch."""

    def __init__(self, variant: tuple[str, ...] = (), vertex_color: bool = False) -> None:
        # replaces MorphProgram's: the stages have defines
        color = ("VERTEX_COLOR",) if vertex_color and not variant else ()
        shaders = [_compile(GL.GL_VERTEX_SHADER, "skinned_mesh.vert", tuple(variant) + color)]
        if not variant:
            shaders.append(_compile(GL.GL_FRAGMENT_SHADER, "mesh.frag", color))
        varyings = FEEDBACK_VARYINGS if variant else ()
        self.varyings = varyings
        self.vertex_color = bool(color)

        def feedback_varyings(handle: int) -> None:
            names = (ctypes.c_char_p * len(varyings))(*(v.encode() for v in varyings))
            pointers = ctypes.cast(names, ctypes.POINTER(ctypes.POINTER(GL.GLchar)))
            GL.glTransformFeedbackVaryings(handle, len(varyings), pointers, GL.GL_INTERLEAVED_ATTRIBS)

        Program._linked(self, "skinned_mesh", shaders, feedback_varyings if varyings else None)


def _int_attribute(location: int, buffer: GLBuffer, stride_bytes: int, offset_bytes: int) -> None:
    GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buffer.handle)
    GL.glEnableVertexAttribArray(location)
    _raw_vertex_attrib_i_pointer(location, 4, GL.GL_INT, stride_bytes, ctypes.c_void_p(offset_bytes))


def _float_attribute(location: int, buffer: GLBuffer, stride_bytes: int, offset_bytes: int) -> None:
    GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buffer.handle)
    GL.glEnableVertexAttribArray(location)
    _raw_vertex_attrib_pointer(location, 4, GL.GL_FLOAT, GL.GL_FALSE, stride_bytes, ctypes.c_void_p(offset_bytes))


def padded_influences(joints: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(n, 4) or (n, 8) int32 joints and float32 weights: k columns padded with joint 0 at weight 0."""
    n, k = joints.shape
    width = 4 if k <= 4 else 8
    j = np.zeros((n, width), np.int32)
    w = np.zeros((n, width), np.float32)
    j[:, :k], w[:, :k] = joints, weights
    return j, w


class SkinBuffers:
    """The GL objects of one skinned (or vertex-coloured) mesh."""

    def __init__(self) -> None:
        self.mesh = MeshBuffers()
        self.joints, self.weights, self.colors, self.joint_data = GLBuffer(), GLBuffer(), GLBuffer(), GLBuffer()
        self.skinned: GLBuffer | None = None   # the skinning pass's output, [p xyz, n xyz] (made at need)
        self.draw_vao = 0                                        # draws from ``skinned`` (made with it)
        self._draw_state: tuple | None = None                    # (uvs?, colours?) the draw VAO was set up for
        self.vertex_count = 0
        self.has_uvs = False
        self.joints_source: object = None
        self.weights_source: object = None
        self.colors_source: object = None
        self.width = 4
        self.unused_frames = 0

    def update(self, draw: MeshDraw, mesh: Mesh, stats: UploadStats) -> None:
        """Upload what changed; binds (and leaves bound) the VAO."""
        self.mesh.update(mesh, stats)
        skin = draw.skin
        if skin is not None and (skin.vertex_joints is not self.joints_source
                                 or skin.vertex_weights is not self.weights_source):
            j, w = padded_influences(skin.vertex_joints, skin.vertex_weights)
            self.width = j.shape[1]
            stride = 4 * self.width
            self.joints.upload(j, stats)
            self.weights.upload(w, stats)
            _int_attribute(3, self.joints, stride, 0)
            _float_attribute(4, self.weights, stride, 0)
            if self.width == 8:
                _int_attribute(5, self.joints, stride, 16)
                _float_attribute(6, self.weights, stride, 16)
            else:
                GL.glDisableVertexAttribArray(5)
                GL.glDisableVertexAttribArray(6)
            self.joints_source, self.weights_source = skin.vertex_joints, skin.vertex_weights
        colors = draw.vertex_colors
        if colors is not self.colors_source:
            if colors is None:
                GL.glDisableVertexAttribArray(7)
            else:
                self.colors.upload(colors, stats)
                attribute(7, self.colors, 4)
            self.colors_source = colors
        self.vertex_count = int(mesh.positions.shape[0])
        self.has_uvs = mesh.uvs is not None

    def skinned_output(self) -> GLBuffer:
        """The skinning pass's output buffer ([p xyz, n xyz] float32 per vertex), sized for this mesh."""
        if self.skinned is None:
            self.skinned = GLBuffer()
        self.skinned.allocate(self.vertex_count * 24)
        return self.skinned

    def bind_draw_vao(self) -> None:
        """Bind the VAO drawing the skinned buffers: attributes 0 and 1 from ``skinned``, the mesh's
        uvs (2) and faces, the colours (7). Set up again only when uvs or colours come or go."""
        state = (self.has_uvs, self.colors_source is not None)
        if not self.draw_vao:
            self.draw_vao = int(GL.glGenVertexArrays(1))
        GL.glBindVertexArray(self.draw_vao)
        if state == self._draw_state:
            return
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.skinned.handle)
        for location, offset in ((0, 0), (1, 12)):
            GL.glEnableVertexAttribArray(location)
            _raw_vertex_attrib_pointer(location, 3, GL.GL_FLOAT, GL.GL_FALSE, 24, ctypes.c_void_p(offset))
        slots = self.mesh._slots   # MeshBuffers' VBOs keep their handles for their lifetime
        if state[0]:
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, slots[2].handle)
            GL.glEnableVertexAttribArray(2)
            _raw_vertex_attrib_pointer(2, 2, GL.GL_FLOAT, GL.GL_FALSE, 0, ctypes.c_void_p(0))
        else:
            GL.glDisableVertexAttribArray(2)
        if state[1]:
            attribute(7, self.colors, 4)
        else:
            GL.glDisableVertexAttribArray(7)
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, slots[3].handle)   # VAO state
        self._draw_state = state

    def release(self) -> None:
        self.mesh.release()
        for buffer in (self.joints, self.weights, self.colors, self.joint_data) + ((self.skinned,) if self.skinned else ()):
            buffer.release()
        if self.draw_vao:
            GL.glDeleteVertexArrays(1, [self.draw_vao])
            self.draw_vao = 0


class SkinRenderer:
    """The skinning program and per-object buffers of one GL context (made lazily at the first draw).

    ``capture(outputs, count)`` runs the bound program over ``count`` points with transform feedback
    (the morph renderer's, which also binds a complete framebuffer when the current one is not).
    """

    def __init__(self, stats: UploadStats, capture) -> None:
        self.stats = stats
        self._capture = capture
        self._programs: dict[tuple, SkinProgram] = {}
        self._objects: dict[object, SkinBuffers] = {}
        self.draw_calls = 0
        self.block_capacity: int | None = None   # vec4 rows a uniform block may hold (from the context)
        self.use_blocks = True                   # False: always the texture buffer (tests set it)

    def program(self, variant: tuple[str, ...] = (), vertex_color: bool = False) -> SkinProgram:
        key = (variant, vertex_color and not variant)
        got = self._programs.get(key)
        if got is None:
            got = self._programs[key] = SkinProgram(*key)
            got.use()
            got.set_int("u_joints", UNIT)
            index = GL.glGetUniformBlockIndex(got.handle, "JointBlock")
            if index != GL.GL_INVALID_INDEX:
                GL.glUniformBlockBinding(got.handle, index, BLOCK_BINDING)
        return got

    def _block_for(self, skin) -> int | None:
        if self.block_capacity is None:
            self.block_capacity = int(GL.glGetIntegerv(GL.GL_MAX_UNIFORM_BLOCK_SIZE)) // 16
        if not self.use_blocks:
            return None
        return block_rows(skin.joint_count * skin.texels_per_joint, self.block_capacity)

    def _prepare(self, draw: MeshDraw) -> SkinBuffers:
        """Upload what changed; for a skinned draw run the skinning pass (its output in
        ``buffers.skinned``). Leaves the mesh's VAO bound."""
        mesh = draw.mesh
        if draw.morph is not None:   # morph first (on the CPU), then skin
            positions, normals = draw.morph.cpu_blend()
            mesh = Mesh(np.asarray(positions, np.float64), np.asarray(normals, np.float64), mesh.uvs, mesh.faces,
                        mesh.name)
        buffers = self._objects.get(draw.cache_key)
        if buffers is None:
            buffers = self._objects[draw.cache_key] = SkinBuffers()
        buffers.unused_frames = -1
        buffers.update(draw, mesh, self.stats)
        skin = draw.skin
        if skin is None:
            return buffers
        block = self._block_for(skin)
        program = self.program(variant_of(skin, buffers.width, block))
        program.use()
        texels = skin.joint_texels()
        if block is not None:   # the whole declared block must be backed by the buffer
            padded = np.zeros((block, 4), np.float32)
            padded[:len(texels)] = texels
            buffers.joint_data.upload(padded, self.stats, dynamic=True, target=GL.GL_UNIFORM_BUFFER)
            GL.glBindBufferBase(GL.GL_UNIFORM_BUFFER, BLOCK_BINDING, buffers.joint_data.handle)
        else:
            buffers.joint_data.upload(texels, self.stats, dynamic=True)
            GL.glActiveTexture(GL.GL_TEXTURE0 + UNIT)
            GL.glBindTexture(GL.GL_TEXTURE_BUFFER, buffers.joint_data.as_texture(GL.GL_RGBA32F))
            GL.glActiveTexture(GL.GL_TEXTURE0)
        self._capture([buffers.skinned_output()], buffers.vertex_count)
        return buffers

    def draw(self, draw: MeshDraw, model_view: np.ndarray, normal_matrix: np.ndarray,
             projection: np.ndarray, ortho: bool) -> None:
        """Draw one MeshDraw with ``skin`` or ``vertex_colors`` set, lit as any mesh: a skinned one
        skinned by the skinning pass first, then drawn from its output."""
        buffers = self._prepare(draw)
        if draw.skin is not None:
            buffers.bind_draw_vao()
        program = self.program((), draw.vertex_colors is not None)
        program.use()
        program.set_bool("u_vertex_color", draw.vertex_colors is not None)
        program.set_mat4("u_projection", projection)
        program.set_bool("u_ortho", ortho)
        program.set_mesh_draw(draw, model_view, normal_matrix)
        buffers.mesh.draw()
        self.draw_calls += 1

    def feedback(self, draw: MeshDraw) -> tuple[np.ndarray, np.ndarray]:
        """((n, 3), (n, 3)) float32 scene-space skinned positions and unit normals of a skinned draw:
        the skinning pass's output, read back from the GPU."""
        if draw.skin is None:
            raise ValueError(f"MeshDraw {draw.object_id!r} has no skin to read back")
        buffers = self._prepare(draw)
        GL.glBindVertexArray(0)
        n = buffers.vertex_count
        out = buffers.skinned.read(np.float32, n * 6).reshape(n, 6)
        return np.ascontiguousarray(out[:, :3]), np.ascontiguousarray(out[:, 3:])

    def end_frame(self) -> None:
        stale = []
        for key, buffers in self._objects.items():
            buffers.unused_frames += 1
            if buffers.unused_frames > EVICT_AFTER_FRAMES:
                stale.append(key)
        for key in stale:
            self._objects.pop(key).release()

    @property
    def cached_object_count(self) -> int:
        return len(self._objects)

    def release(self) -> None:
        for buffers in self._objects.values():
            buffers.release()
        for program in self._programs.values():
            program.release()
        self._objects, self._programs = {}, {}


__all__ = ["SkinBuffers", "SkinProgram", "SkinRenderer", "padded_influences", "variant_of"]
