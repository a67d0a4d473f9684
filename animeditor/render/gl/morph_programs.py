"""The morph programs: our vertex shaders with the mesh shader's fragment stage, and the
transform-feedback outputs that let tests (and anything else) read the GPU's blended vertices back.

Each program links ``<name>.vert`` with ``mesh.frag`` (so a morph is lit exactly like any mesh)
and declares ``f_object_position`` and ``f_object_normal`` (object space, normalised) as transform
feedback varyings in separate buffers. Outside a transform feedback pass they cost nothing.
"""

from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import GL

from animeditor.render.gl.programs import Program, ShaderError, shader_dir

FEEDBACK_VARYINGS = ("f_object_position", "f_object_normal")


def _source(name: str, defines: tuple[str, ...]) -> str:
    text = (shader_dir() / name).read_text(encoding="utf-8")
    if not defines:
        return text
    first, _, rest = text.partition("\n")   # the #version line must stay first
    return first + "\n" + "".join(f"#define {d}\n" for d in defines) + rest


def _compile(stage: int, name: str, defines: tuple[str, ...]) -> int:
    shader = GL.glCreateShader(stage)
    GL.glShaderSource(shader, _source(name, defines))
    GL.glCompileShader(shader)
    if not GL.glGetShaderiv(shader, GL.GL_COMPILE_STATUS):
        log = GL.glGetShaderInfoLog(shader)
        GL.glDeleteShader(shader)
        text = log.decode(errors="replace") if isinstance(log, bytes) else log
        raise ShaderError(f"{name} failed to compile:\n{text}")
    return shader


class MorphProgram(Program):
    """``<vertex_name>.vert`` + ``mesh.frag`` with transform feedback of ``varyings`` (separate buffers).

    Uses :class:`Program`'s uniform setters and location cache; only linking differs.
    """

    def __init__(self, vertex_name: str, *, varyings: tuple[str, ...] = FEEDBACK_VARYINGS,
                 defines: tuple[str, ...] = ()) -> None:   # replaces Program.__init__: linking differs
        shaders = [_compile(GL.GL_VERTEX_SHADER, f"{vertex_name}.vert", defines),
                   _compile(GL.GL_FRAGMENT_SHADER, "mesh.frag", ())]
        self.varyings = varyings

        def feedback_varyings(handle: int) -> None:
            names = (ctypes.c_char_p * len(varyings))(*(v.encode() for v in varyings))
            pointers = ctypes.cast(names, ctypes.POINTER(ctypes.POINTER(GL.GLchar)))
            GL.glTransformFeedbackVaryings(handle, len(varyings), pointers, GL.GL_SEPARATE_ATTRIBS)

        self._linked(vertex_name, shaders, feedback_varyings if varyings else None)

    def set_int(self, uniform: str, value: int) -> None:
        GL.glUniform1i(self.location(uniform), int(value))

    def set_ints(self, uniform: str, values: np.ndarray) -> None:
        """Set ``uniform[0..len(values))`` of an int array."""
        if len(values):
            GL.glUniform1iv(self.location(uniform + "[0]"), len(values), np.ascontiguousarray(values, dtype=np.int32))

    def set_floats(self, uniform: str, values: np.ndarray) -> None:
        """Set ``uniform[0..len(values))`` of a float array."""
        if len(values):
            GL.glUniform1fv(self.location(uniform + "[0]"), len(values), np.ascontiguousarray(values, dtype=np.float32))


__all__ = ["FEEDBACK_VARYINGS", "MorphProgram"]
