"""GPU buffers with dirty tracking: a vertex array per mesh and per overlay slot.

A buffer is re-uploaded only when the numpy array feeding it is a different object from the one
last uploaded. Arrays in meshes and draw lists are read-only, so "same object" means "same data";
holding a reference to the last source keeps its id from being recycled. A new array of at most
``COMPARE_MAX_BYTES`` (an overlay's colours, a rebuilt small mesh's faces) is first compared with what
the buffer holds, and not uploaded when equal: comparing a few kilobytes costs less than an upload,
while a big array that is new is nearly always new data (a morph, skinned positions).
"""

from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import GL
# The raw entry point: PyOpenGL's wrapper of glVertexAttribPointer records the pointer per context,
# and finding "the current context" through the platform it was built for (EGL) fails inside Qt's
# GLX QOpenGLWidget context. Our pointers are buffer offsets, so there is nothing to keep alive.
from OpenGL.raw.GL.VERSION.GL_2_0 import glVertexAttribPointer as _raw_vertex_attrib_pointer

from animeditor.core.mesh.mesh import Mesh

COMPARE_MAX_BYTES = 64 * 1024


class UploadStats:
    """Counts buffer uploads: ``total`` since creation and ``frame`` since the last ``new_frame()``."""

    __slots__ = ("total", "frame", "bytes_frame")

    def __init__(self) -> None:
        self.total = self.frame = self.bytes_frame = 0

    def new_frame(self) -> None:
        self.frame = self.bytes_frame = 0

    def count(self, nbytes: int) -> None:
        self.total += 1
        self.frame += 1
        self.bytes_frame += nbytes


class _Slot:
    """One GL buffer object and the array it last received."""

    __slots__ = ("handle", "source", "capacity", "held")

    def __init__(self) -> None:
        self.handle = int(GL.glGenBuffers(1))
        self.source: np.ndarray | None = None
        self.capacity = 0
        self.held: np.ndarray | None = None   # a copy of the small data last uploaded, to compare with

    def unchanged(self, source: np.ndarray, data: np.ndarray) -> bool:
        """Whether ``data`` (from a new ``source`` array) equals what the buffer holds; if so, adopts it."""
        held = self.held
        if held is None or held.shape != data.shape or held.dtype != data.dtype or not np.array_equal(held, data):
            return False
        self.source = source
        return True

    def upload(self, target: int, source: np.ndarray, data: np.ndarray, stats: UploadStats) -> None:
        GL.glBindBuffer(target, self.handle)
        if data.nbytes <= self.capacity and data.nbytes:
            GL.glBufferSubData(target, 0, data.nbytes, data)
        else:
            # A second upload means this data changes (a morph, a moving path): hint dynamic use.
            usage = GL.GL_DYNAMIC_DRAW if self.source is not None else GL.GL_STATIC_DRAW
            GL.glBufferData(target, data.nbytes, data if data.nbytes else None, usage)
            self.capacity = data.nbytes
        self.source = source
        self.held = data.copy() if data.nbytes <= COMPARE_MAX_BYTES else None
        stats.count(data.nbytes)

    def release(self) -> None:
        GL.glDeleteBuffers(1, [self.handle])
        self.source = self.held = None


def _attribute(location: int, components: int) -> None:
    GL.glEnableVertexAttribArray(location)
    _raw_vertex_attrib_pointer(location, components, GL.GL_FLOAT, GL.GL_FALSE, 0, ctypes.c_void_p(0))


class MeshBuffers:
    """A VAO over separate VBOs, so a morph can re-upload positions and normals but keep uvs and faces.

        VBO 0: [pos xyz] float32    -> attribute 0
        VBO 1: [normal xyz] float32 -> attribute 1
        VBO 2: [uv st] float32      -> attribute 2 (disabled when the mesh has no uvs: reads (0, 0))
        EBO:   [i j k] uint32 per triangle
    """

    def __init__(self) -> None:
        self.vao = int(GL.glGenVertexArrays(1))
        self._slots = [_Slot() for _ in range(4)]
        self.index_count = 0
        self.unused_frames = 0

    def update(self, mesh: Mesh, stats: UploadStats) -> None:
        """Upload whatever changed since the last call; binds (and leaves bound) this VAO."""
        GL.glBindVertexArray(self.vao)
        sources = (mesh.positions, mesh.normals, mesh.uvs, mesh.faces)
        for location, (slot, source) in enumerate(zip(self._slots[:3], sources[:3])):
            if source is slot.source:
                continue
            if source is None:
                GL.glDisableVertexAttribArray(location)
                slot.source = None
                continue
            data = np.ascontiguousarray(source, dtype=np.float32)
            if slot.source is not None and slot.unchanged(source, data):
                continue
            slot.upload(GL.GL_ARRAY_BUFFER, source, data, stats)
            _attribute(location, source.shape[1])
        faces = self._slots[3]
        if mesh.faces is not faces.source:
            data = np.ascontiguousarray(mesh.faces, dtype=np.uint32)
            if not faces.unchanged(mesh.faces, data):
                # The element buffer binding is VAO state: bind it while this VAO is bound.
                faces.upload(GL.GL_ELEMENT_ARRAY_BUFFER, mesh.faces, data, stats)
            self.index_count = mesh.faces.size

    def draw(self) -> None:
        if self.index_count:
            GL.glDrawElements(GL.GL_TRIANGLES, self.index_count, GL.GL_UNSIGNED_INT, ctypes.c_void_p(0))

    def release(self) -> None:
        GL.glDeleteVertexArrays(1, [self.vao])
        for slot in self._slots:
            slot.release()


class PointBuffers:
    """A VAO for lines or points: [pos xyz] float32 -> attribute 0, [rgba] float32 -> attribute 1."""

    def __init__(self) -> None:
        self.vao = int(GL.glGenVertexArrays(1))
        self._slots = [_Slot(), _Slot()]
        self.count = 0

    def update(self, positions: np.ndarray, colors: np.ndarray, stats: UploadStats) -> None:
        GL.glBindVertexArray(self.vao)
        for location, (slot, source) in enumerate(zip(self._slots, (positions, colors))):
            if source is not slot.source:
                data = np.ascontiguousarray(source, dtype=np.float32)
                if slot.unchanged(source, data):
                    continue
                slot.upload(GL.GL_ARRAY_BUFFER, source, data, stats)
                _attribute(location, source.shape[1])
        self.count = len(positions)

    def draw(self, mode: int) -> None:
        if self.count:
            GL.glDrawArrays(mode, 0, self.count)

    def release(self) -> None:
        GL.glDeleteVertexArrays(1, [self.vao])
        for slot in self._slots:
            slot.release()
