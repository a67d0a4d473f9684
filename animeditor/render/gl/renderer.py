"""Renderer: draws a RenderFrame into whatever OpenGL 3.3 core context is current.

The same object serves a Qt ``QOpenGLWidget`` (pass its ``defaultFramebufferObject()``, which is not
0) and the headless EGL context. It never creates or makes a context current itself.

Draw order: opaque meshes, ground grid and axes, depth-tested overlay lines, transparent meshes and
onion-skin ghosts (back to front, no depth writes), billboards (render.gl.texture_pass), depth-tested points, then
``on_top`` lines and points.
"""

from __future__ import annotations

import numpy as np
from OpenGL import GL

from animeditor.render.frame import LineDraw, MeshDraw, PointDraw, RenderFrame, axes_lines, grid_lines
from animeditor.render.gl.buffers import MeshBuffers, PointBuffers, UploadStats
from animeditor.render.gl.morph_renderer import MorphRenderer
from animeditor.render.gl.programs import Program
from animeditor.render.gl.skin_renderer import SkinRenderer
from animeditor.render.gl.texture_pass import TexturePass

# A mesh not drawn for this many frames loses its GPU buffers; long enough that hiding and showing
# an object does not re-upload it, short enough that deleted objects do not pile up.
EVICT_AFTER_FRAMES = 120


def gl_info() -> dict[str, str]:
    """The current context's version, GLSL version and renderer strings."""
    def text(name: int) -> str:
        value = GL.glGetString(name)
        return value.decode() if isinstance(value, bytes) else str(value)

    return {"version": text(GL.GL_VERSION), "glsl": text(GL.GL_SHADING_LANGUAGE_VERSION),
            "renderer": text(GL.GL_RENDERER)}


class Renderer:
    """Owns the programs and buffers of one GL context.

    Call ``initialize()`` once with the context current, ``draw(...)`` per frame and ``release()``
    before the context goes away. ``stats.frame`` counts buffer uploads in the last ``draw``.
    """

    def __init__(self) -> None:
        self.stats = UploadStats()
        self._programs: dict[str, Program] = {}
        self._meshes: dict[object, MeshBuffers] = {}
        self._overlays: list[PointBuffers] = []
        self._grid: tuple[tuple[float, float], LineDraw] | None = None
        self._axes: tuple[float, LineDraw] | None = None
        self.morphs = MorphRenderer(stats=self.stats)  # blend shapes, keyed states; .path: GPU or CPU blend
        self.texture_pass = TexturePass(self.stats)  # textured meshes, billboards; .draw_calls, .textures
        # skinned meshes (GPU skinning) and meshes with per-vertex colours (weight view, bones)
        self.skins = SkinRenderer(self.stats, self.morphs._capture)

    @property
    def is_initialized(self) -> bool:
        return bool(self._programs)

    @property
    def cached_mesh_count(self) -> int:
        return len(self._meshes)

    def initialize(self) -> None:
        """Compile the programs in the current context (which must be OpenGL 3.3 core or newer)."""
        if self.is_initialized:
            return
        major = int(GL.glGetIntegerv(GL.GL_MAJOR_VERSION))
        minor = int(GL.glGetIntegerv(GL.GL_MINOR_VERSION))
        if (major, minor) < (3, 3):
            raise RuntimeError(f"the renderer needs OpenGL 3.3 or newer; the current context is {major}.{minor}")
        self._programs = {name: Program(name) for name in ("mesh", "line", "point")}
        self.texture_pass.initialize()

    def release(self) -> None:
        """Delete every GL object this renderer made (the context must be current)."""
        for buffers in [*self._meshes.values(), *self._overlays]:
            buffers.release()
        self.morphs.release()
        self.skins.release()
        self.texture_pass.release()
        for program in self._programs.values():
            program.release()
        self._meshes, self._overlays, self._programs = {}, [], {}
        self._grid = self._axes = None

    # -- the frame ---------------------------------------------------------------------------

    def draw(self, frame: RenderFrame, width_px: int, height_px: int, framebuffer: int = 0) -> None:
        """Clear ``framebuffer`` to the background and draw ``frame`` into a (width_px x height_px) viewport."""
        if not self.is_initialized:
            raise RuntimeError("Renderer.draw called before initialize()")
        if width_px < 1 or height_px < 1:
            raise ValueError(f"viewport must be at least 1 x 1 pixels; got {width_px} x {height_px}")
        self.stats.new_frame()
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, framebuffer)
        GL.glViewport(0, 0, width_px, height_px)
        GL.glDepthMask(GL.GL_TRUE)
        GL.glClearColor(*frame.background)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDepthFunc(GL.GL_LEQUAL)   # overlays drawn on top of identical geometry (axes on the grid) win
        GL.glDisable(GL.GL_CULL_FACE)  # open surfaces (planes) are visible from both sides
        GL.glEnable(GL.GL_PROGRAM_POINT_SIZE)
        GL.glDisable(GL.GL_BLEND)
        # Straight alpha for colour; alpha accumulates so an opaque background stays opaque.
        GL.glBlendFuncSeparate(GL.GL_SRC_ALPHA, GL.GL_ONE_MINUS_SRC_ALPHA, GL.GL_ONE, GL.GL_ONE_MINUS_SRC_ALPHA)

        camera = frame.camera
        view = camera.view_matrix()
        projection = camera.projection_matrix(width_px / height_px)
        view_projection = projection @ view
        opaque = [d for d in frame.meshes if d.color[3] >= 1.0 and not (d.texture and d.texture.translucent)]
        transparent = [d for d in frame.meshes if d.color[3] < 1.0 or (d.texture and d.texture.translucent)]
        transparent += frame.ghosts   # onion skins (render.onion): translucent, tinted, no depth writes
        self._draw_meshes(opaque, view, projection, camera.ortho)

        GL.glEnable(GL.GL_BLEND)
        lines = list(self._helper_lines(frame)) + [d for d in frame.lines if not d.on_top]
        slot = self._draw_lines(lines, view_projection, width_px, height_px, 0)
        if transparent:
            depth = [(view @ d.world_matrix[:, 3])[2] for d in transparent]   # more negative = farther
            transparent = [transparent[i] for i in np.argsort(depth)]
            GL.glDepthMask(GL.GL_FALSE)
            self._draw_meshes(transparent, view, projection, camera.ortho)
            GL.glDepthMask(GL.GL_TRUE)
        self.texture_pass.draw_billboards(frame.billboards, view, projection, camera.ortho)
        slot = self._draw_points([p for p in frame.points if not p.on_top], view_projection, slot)
        GL.glDisable(GL.GL_DEPTH_TEST)
        slot = self._draw_lines([d for d in frame.lines if d.on_top], view_projection, width_px, height_px, slot)
        self._draw_points([p for p in frame.points if p.on_top], view_projection, slot)

        GL.glBindVertexArray(0)
        GL.glUseProgram(0)
        GL.glDisable(GL.GL_BLEND)
        GL.glEnable(GL.GL_DEPTH_TEST)
        self._evict_unused()
        self.morphs.end_frame()
        self.skins.end_frame()
        self.texture_pass.end_frame()

    def _helper_lines(self, frame: RenderFrame) -> tuple[LineDraw, ...]:
        # Cached LineDraws keep their arrays' identity, so the grid uploads once, not every frame.
        helpers = []
        if frame.show_grid:
            key = (frame.grid_size, frame.grid_step)
            if self._grid is None or self._grid[0] != key:
                self._grid = (key, grid_lines(*key))
            helpers.append(self._grid[1])
        if frame.show_axes:
            if self._axes is None or self._axes[0] != frame.axes_length:
                self._axes = (frame.axes_length, axes_lines(frame.axes_length))
            helpers.append(self._axes[1])
        return tuple(helpers)

    def _draw_meshes(self, draws: list[MeshDraw], view: np.ndarray, projection: np.ndarray, ortho: bool) -> None:
        if not draws:
            return
        program = self._programs["mesh"]
        program.use()
        program.set_mat4("u_projection", projection)
        program.set_bool("u_ortho", ortho)
        model_view = view @ np.stack([d.world_matrix for d in draws])         # (k, 4, 4), in float64
        normal_matrices = _normal_matrices(model_view[:, :3, :3])
        for draw, mv, nm in zip(draws, model_view, normal_matrices):
            if draw.skin is not None and draw.texture is not None:
                draw = _cpu_skinned(draw)   # the texture pass does not skin: skin on the CPU
            if draw.skin is not None or draw.vertex_colors is not None:
                self.skins.draw(draw, mv, nm, projection, ortho)
                program.use()
                continue
            if draw.morph is not None:
                self.morphs.draw(draw, mv, nm, projection, ortho)
                program.use()
                continue
            buffers = self._meshes.get(draw.cache_key)
            if buffers is None:
                buffers = self._meshes[draw.cache_key] = MeshBuffers()
            buffers.update(draw.mesh, self.stats)
            buffers.unused_frames = -1
            if draw.texture is not None:
                self.texture_pass.draw_mesh(draw, buffers, mv, nm, projection, ortho)
                program.use()
                continue
            program.set_mesh_draw(draw, mv, nm)
            buffers.draw()

    def _overlay(self, slot: int) -> PointBuffers:
        while len(self._overlays) <= slot:
            self._overlays.append(PointBuffers())
        return self._overlays[slot]

    def _draw_lines(self, draws: list[LineDraw], view_projection: np.ndarray, w: int, h: int, slot: int) -> int:
        if not draws:
            return slot
        program = self._programs["line"]
        program.use()
        program.set_mat4("u_view_projection", view_projection)
        program.set_vec2("u_viewport_px", float(w), float(h))
        for draw in draws:
            buffers = self._overlay(slot)
            buffers.update(draw.positions, draw.colors, self.stats)
            program.set_float("u_width_px", draw.width_px)
            buffers.draw(GL.GL_LINES if draw.mode == "lines" else GL.GL_LINE_STRIP)
            slot += 1
        return slot

    def _draw_points(self, draws: list[PointDraw], view_projection: np.ndarray, slot: int) -> int:
        if not draws:
            return slot
        program = self._programs["point"]
        program.use()
        program.set_mat4("u_view_projection", view_projection)
        for draw in draws:
            buffers = self._overlay(slot)
            buffers.update(draw.positions, draw.colors, self.stats)
            program.set_float("u_size_px", draw.size_px)
            buffers.draw(GL.GL_POINTS)
            slot += 1
        return slot

    def _evict_unused(self) -> None:
        stale = []
        for key, buffers in self._meshes.items():
            buffers.unused_frames += 1
            if buffers.unused_frames > EVICT_AFTER_FRAMES:
                stale.append(key)
        for key in stale:
            self._meshes.pop(key).release()


def _cpu_skinned(draw: MeshDraw) -> MeshDraw:
    """A skinned, textured draw with its mesh skinned on the CPU (morph first), drawn unskinned."""
    from dataclasses import replace

    from animeditor.core.mesh.mesh import Mesh

    mesh = draw.mesh
    positions, normals = mesh.positions, mesh.normals
    if draw.morph is not None:
        positions, normals = draw.morph.cpu_blend()
    positions, normals = draw.skin.cpu_skin(positions, normals)
    skinned = Mesh(positions, normals, mesh.uvs, mesh.faces, mesh.name)
    return replace(draw, mesh=skinned, skin=None, morph=None, mesh_key=draw.cache_key)


def _normal_matrices(linear: np.ndarray) -> np.ndarray:
    """Returns the (k, 3, 3) inverse transposes of (k, 3, 3) matrices; identity where one is singular."""
    det = np.linalg.det(linear)
    ok = np.abs(det) > 1e-12
    out = np.broadcast_to(np.eye(3), linear.shape).copy()
    if np.any(ok):
        out[ok] = np.linalg.inv(linear[ok]).transpose(0, 2, 1)
    return out
