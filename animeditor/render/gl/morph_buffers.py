"""GPU buffers of one morph object: a VAO, vertex buffers, and texture-buffer views of the deltas.

Blend shapes, GPU path::

    VBO position    [base xyz] float32          -> attribute 0
    VBO normal      [base normal xyz] float32   -> attribute 1
    VBO uv          [st] float32                -> attribute 2 (disabled without uvs)
    EBO             [i j k] uint32
    TBO position_deltas  RGB32F texel t·n + v   (the (k, n*3) delta rows, uploaded as they are)
    TBO normal_deltas    RGB32F
    recomputed normals only:
    TBO/TF blended  RGB32F texel v: pass 1's blended positions (transform feedback writes them)
    TBO faces       RGB32I texel f: face f's vertex indices
    TBO ring        R32I   the faces around each group of coincident vertices, group after group
    TBO ring_range  RG32I  texel v: [start, stop) of vertex v's group in ring

Keyed states, GPU path: VBOs state_positions / state_normals hold all N states back to back
((N, n, 3) float32); attributes 0/1 (previous) and 3/4 (next) point into them at offsets, so
changing states is four pointer calls. CPU path (either kind): position and normal VBOs are
re-uploaded with the CPU's blend every frame; everything else as above minus the TBOs.
"""

from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import GL
from OpenGL.raw.GL.VERSION.GL_2_0 import glVertexAttribPointer as _raw_vertex_attrib_pointer

from animeditor.core.mesh.morph import MorphTargets
from animeditor.render.gl.buffers import UploadStats


class GLBuffer:
    """One buffer object, optionally seen as a buffer texture."""

    __slots__ = ("handle", "texture", "nbytes", "_format")

    def __init__(self) -> None:
        self.handle = int(GL.glGenBuffers(1))
        self.texture = 0
        self.nbytes = 0
        self._format = 0

    def upload(self, data: np.ndarray, stats: UploadStats, *, dynamic: bool = False,
               target: int = GL.GL_ARRAY_BUFFER) -> None:
        data = np.ascontiguousarray(data)
        GL.glBindBuffer(target, self.handle)
        if 0 < data.nbytes <= self.nbytes:
            GL.glBufferSubData(target, 0, data.nbytes, data)
        else:
            GL.glBufferData(target, data.nbytes, data if data.nbytes else None,
                            GL.GL_DYNAMIC_DRAW if dynamic else GL.GL_STATIC_DRAW)
            self.nbytes = data.nbytes
            self._format = 0   # new storage: a texture view must be re-attached
        stats.count(data.nbytes)

    def allocate(self, nbytes: int) -> None:
        """Storage for ``nbytes`` the GPU will write (transform feedback); contents undefined."""
        if nbytes != self.nbytes:
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.handle)
            GL.glBufferData(GL.GL_ARRAY_BUFFER, nbytes, None, GL.GL_DYNAMIC_COPY)
            self.nbytes = nbytes
            self._format = 0

    def as_texture(self, internal_format: int) -> int:
        """The buffer texture over this buffer's whole storage (made once per storage)."""
        if not self.texture:
            self.texture = int(GL.glGenTextures(1))
        if self._format != internal_format:
            GL.glBindTexture(GL.GL_TEXTURE_BUFFER, self.texture)
            GL.glTexBuffer(GL.GL_TEXTURE_BUFFER, internal_format, self.handle)
            GL.glBindTexture(GL.GL_TEXTURE_BUFFER, 0)
            self._format = internal_format
        return self.texture

    def read(self, dtype: type, count: int) -> np.ndarray:
        """Returns the first ``count`` items of the buffer as a numpy array."""
        out = np.empty(count, dtype=dtype)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self.handle)
        GL.glGetBufferSubData(GL.GL_ARRAY_BUFFER, 0, out.nbytes, out.ctypes.data_as(ctypes.c_void_p))
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, 0)
        return out

    def release(self) -> None:
        if self.texture:
            GL.glDeleteTextures(1, [self.texture])
        GL.glDeleteBuffers(1, [self.handle])
        self.handle = self.texture = self.nbytes = 0


def attribute(location: int, buffer: GLBuffer, components: int, offset_bytes: int = 0) -> None:
    """Point ``location`` at float32 vectors of ``buffer`` from ``offset_bytes`` (the VAO must be bound)."""
    GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buffer.handle)
    GL.glEnableVertexAttribArray(location)
    _raw_vertex_attrib_pointer(location, components, GL.GL_FLOAT, GL.GL_FALSE, 0, ctypes.c_void_p(offset_bytes))


def ring_arrays(targets: MorphTargets) -> tuple[np.ndarray, np.ndarray]:
    """Returns ring (c,) int32 and ring_range (n, 2) int32 for recomputed normals (see the layout).

    Each face appears once per corner that lies in a group, so a vertex's sum over its group's ring
    is exactly what ``welded_normals`` adds up on the CPU.
    """
    faces = targets.base.faces
    groups = targets.groups
    corner_group = groups[faces.reshape(-1)]
    order = np.argsort(corner_group, kind="stable")
    ring = (order // 3).astype(np.int32)
    start = np.concatenate([[0], np.cumsum(np.bincount(corner_group, minlength=int(groups.max(initial=-1)) + 1))])
    ring_range = np.stack([start[groups], start[groups + 1]], axis=1).astype(np.int32)
    return ring, ring_range


class MorphBuffers:
    """The GL objects of one morph object on one path (``"gpu"`` or ``"cpu"``)."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.vao = int(GL.glGenVertexArrays(1))
        self.buffers: dict[str, GLBuffer] = {}
        self.source: object = None     # the MorphTargets / MorphStates uploaded
        self.index_count = 0
        self.vertex_count = 0
        self.unused_frames = 0
        self.has_ring = False
        self.state_pair: tuple[int, int] | None = None

    def buffer(self, name: str) -> GLBuffer:
        got = self.buffers.get(name)
        if got is None:
            got = self.buffers[name] = GLBuffer()
        return got

    def upload_common(self, mesh, stats: UploadStats) -> None:
        """uvs and faces of the morph's first shape (bind the VAO first)."""
        if mesh.uvs is not None:
            self.buffer("uv").upload(mesh.uvs.astype(np.float32), stats)
            attribute(2, self.buffers["uv"], 2)
        else:
            GL.glDisableVertexAttribArray(2)
        self.buffer("faces").upload(mesh.faces.astype(np.uint32), stats, target=GL.GL_ELEMENT_ARRAY_BUFFER)
        self.index_count = mesh.faces.size
        self.vertex_count = mesh.vertex_count

    def release(self) -> None:
        GL.glDeleteVertexArrays(1, [self.vao])
        for buffer in self.buffers.values():
            buffer.release()
        self.buffers = {}


__all__ = ["GLBuffer", "MorphBuffers", "attribute", "ring_arrays"]
