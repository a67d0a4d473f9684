"""GLSL programs: finding the shader files, compiling, linking, and setting uniforms."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from OpenGL import GL

from animeditor.resource_files import ResourceMissingError, resource_path

_STAGES = {".vert": GL.GL_VERTEX_SHADER, ".geom": GL.GL_GEOMETRY_SHADER, ".frag": GL.GL_FRAGMENT_SHADER}


class ShaderError(RuntimeError):
    """A shader that failed to compile or link; the message holds the file and the driver's log."""


def shader_dir() -> Path:
    """The shader folder: ``animeditor/resources/shaders`` in a wheel, ``resources/shaders`` in a checkout."""
    try:
        return resource_path("shaders")
    except ResourceMissingError as exc:
        raise ShaderError(str(exc)) from None


def _compile(path: Path) -> int:
    stage = _STAGES[path.suffix]
    shader = GL.glCreateShader(stage)
    GL.glShaderSource(shader, path.read_text(encoding="utf-8"))
    GL.glCompileShader(shader)
    if not GL.glGetShaderiv(shader, GL.GL_COMPILE_STATUS):
        log = GL.glGetShaderInfoLog(shader)
        GL.glDeleteShader(shader)
        raise ShaderError(f"{path.name} failed to compile:\n{log.decode(errors='replace') if isinstance(log, bytes) else log}")
    return shader


class Program:
    """A linked program from ``<name>.vert``, optional ``<name>.geom`` and ``<name>.frag``.

    Uniform locations are looked up once and cached, since PyOpenGL calls cost microseconds each.
    """

    def __init__(self, name: str, folder: Path | None = None) -> None:
        folder = folder or shader_dir()
        paths = [folder / f"{name}{suffix}" for suffix in _STAGES if (folder / f"{name}{suffix}").exists()]
        if not any(p.suffix == ".vert" for p in paths) or not any(p.suffix == ".frag" for p in paths):
            raise ShaderError(f"program {name!r} needs {name}.vert and {name}.frag in {folder}")
        self._linked(name, [_compile(p) for p in paths])

    def _linked(self, name: str, shaders: list[int], before_link=None) -> None:
        """Link compiled ``shaders`` into this program (they are deleted either way); ``before_link``
        (handle) may set what must be set before linking, such as transform-feedback varyings."""
        self.name = name
        self.handle = GL.glCreateProgram()
        for shader in shaders:
            GL.glAttachShader(self.handle, shader)
        if before_link is not None:
            before_link(self.handle)
        GL.glLinkProgram(self.handle)
        for shader in shaders:
            GL.glDetachShader(self.handle, shader)
            GL.glDeleteShader(shader)
        if not GL.glGetProgramiv(self.handle, GL.GL_LINK_STATUS):
            log = GL.glGetProgramInfoLog(self.handle)
            GL.glDeleteProgram(self.handle)
            raise ShaderError(f"program {name!r} failed to link:\n{log.decode(errors='replace') if isinstance(log, bytes) else log}")
        self._locations: dict[str, int] = {}

    def location(self, uniform: str) -> int:
        try:
            return self._locations[uniform]
        except KeyError:
            # -1 (optimised away) is cached too; GL ignores uniform calls at location -1.
            location = self._locations[uniform] = int(GL.glGetUniformLocation(self.handle, uniform))
            return location

    def use(self) -> None:
        GL.glUseProgram(self.handle)

    def set_mat4(self, uniform: str, matrix: np.ndarray) -> None:
        """Set a mat4 from a row-major (4, 4) array (GL transposes it into its column-major layout)."""
        GL.glUniformMatrix4fv(self.location(uniform), 1, GL.GL_TRUE, np.ascontiguousarray(matrix, dtype=np.float32))

    def set_mat3(self, uniform: str, matrix: np.ndarray) -> None:
        GL.glUniformMatrix3fv(self.location(uniform), 1, GL.GL_TRUE, np.ascontiguousarray(matrix, dtype=np.float32))

    def set_vec4(self, uniform: str, value: tuple[float, float, float, float]) -> None:
        GL.glUniform4f(self.location(uniform), *value)

    def set_vec2(self, uniform: str, x: float, y: float) -> None:
        GL.glUniform2f(self.location(uniform), x, y)

    def set_float(self, uniform: str, value: float) -> None:
        GL.glUniform1f(self.location(uniform), value)

    def set_bool(self, uniform: str, value: bool) -> None:
        GL.glUniform1i(self.location(uniform), int(bool(value)))

    def set_mesh_draw(self, draw, model_view: np.ndarray, normal_matrix: np.ndarray) -> None:
        """The per-object uniforms every mesh program (mesh.frag) takes, from a ``MeshDraw``."""
        self.set_mat4("u_model_view", model_view)
        self.set_mat3("u_normal_matrix", normal_matrix)
        self.set_vec4("u_color", draw.color)
        self.set_bool("u_lit", draw.lit)
        self.set_bool("u_flat", draw.flat_shading)
        self.set_bool("u_selected", draw.selected)

    def release(self) -> None:
        if self.handle:
            GL.glDeleteProgram(self.handle)
            self.handle = 0
