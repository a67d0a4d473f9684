"""GL textures for TextureImages, and programs assembled from shader files with ``#include``.

A TextureImage is uploaded once (keyed by its uid) and kept while frames use it. Uploads are
premultiplied by alpha first (unless the image already is), so linear filtering between a
transparent and an opaque texel does not drag the transparent texel's colour in, and one blend
function serves both alpha and additive blending. Rows go up bottom first, so v = 1 is the image's
top row, as core.texture.texture.AtlasGrid assumes. No mipmaps: a flipbook cell's edges would blur into its
neighbours at small mip levels.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
from OpenGL import GL

from animeditor.core.texture.texture import TextureImage
from animeditor.render.gl.buffers import UploadStats
from animeditor.render.gl.programs import Program, ShaderError, shader_dir

# A texture not used for this many frames is deleted (as the renderer evicts mesh buffers).
EVICT_AFTER_FRAMES = 120
_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.MULTILINE)
_STAGES = {"vert": GL.GL_VERTEX_SHADER, "frag": GL.GL_FRAGMENT_SHADER}


def premultiplied_rgba(image: TextureImage) -> np.ndarray:
    """Returns the image's (h, w, 4) uint8 texels premultiplied by alpha (rounded), top row first."""
    if image.premultiplied or image.opaque:
        return image.pixels
    rgba = image.pixels.astype(np.uint16)
    out = np.empty_like(image.pixels)
    # (c · a + 127) // 255: c · a / 255 rounded to nearest, exactly, in integers.
    out[..., :3] = (rgba[..., :3] * rgba[..., 3:4] + 127) // 255
    out[..., 3] = image.pixels[..., 3]
    return out


def _fit(pixels: np.ndarray, max_size_px: int) -> np.ndarray:
    # io shrinks atlases to the default limit; a smaller GPU limit is met by dropping texels.
    step = 1
    while max(pixels.shape[0], pixels.shape[1]) > max_size_px * step:
        step *= 2
    return np.ascontiguousarray(pixels[::step, ::step]) if step > 1 else pixels


class _Texture:
    __slots__ = ("handle", "image", "unused_frames")

    def __init__(self, image: TextureImage, stats: UploadStats, max_size_px: int) -> None:
        self.handle = int(GL.glGenTextures(1))
        self.image = image  # held so its uid (and memory) stays this texture's
        self.unused_frames = 0
        pixels = np.ascontiguousarray(_fit(premultiplied_rgba(image), max_size_px)[::-1])  # bottom row first
        GL.glBindTexture(GL.GL_TEXTURE_2D, self.handle)
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
        h, w = pixels.shape[:2]
        GL.glTexImage2D(GL.GL_TEXTURE_2D, 0, GL.GL_RGBA8, w, h, 0, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, pixels)
        gl_filter = GL.GL_NEAREST if image.filter == "nearest" else GL.GL_LINEAR
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MIN_FILTER, gl_filter)
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAG_FILTER, gl_filter)
        # Wrapping happens per frame cell in the shader; the atlas itself never wraps.
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_S, GL.GL_CLAMP_TO_EDGE)
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_T, GL.GL_CLAMP_TO_EDGE)
        stats.count(pixels.nbytes)

    def release(self) -> None:
        GL.glDeleteTextures(1, [self.handle])


class TextureCache:
    """GL textures by TextureImage uid; ``bind(image, unit)`` uploads on first use."""

    def __init__(self, stats: UploadStats) -> None:
        self.stats = stats
        self._textures: dict[int, _Texture] = {}
        self._max_size_px = 0

    def __len__(self) -> int:
        return len(self._textures)

    def bind(self, image: TextureImage, unit: int = 0) -> None:
        GL.glActiveTexture(GL.GL_TEXTURE0 + unit)
        texture = self._textures.get(image.uid)
        if texture is None:
            if not self._max_size_px:
                self._max_size_px = int(GL.glGetIntegerv(GL.GL_MAX_TEXTURE_SIZE))
            texture = self._textures[image.uid] = _Texture(image, self.stats, self._max_size_px)
        else:
            GL.glBindTexture(GL.GL_TEXTURE_2D, texture.handle)
        texture.unused_frames = -1

    def end_frame(self) -> None:
        """Age every texture by a frame and delete those unused for EVICT_AFTER_FRAMES."""
        stale = []
        for uid, texture in self._textures.items():
            texture.unused_frames += 1
            if texture.unused_frames > EVICT_AFTER_FRAMES:
                stale.append(uid)
        for uid in stale:
            self._textures.pop(uid).release()

    def release(self) -> None:
        for texture in self._textures.values():
            texture.release()
        self._textures = {}


def shader_source(path: Path, seen: tuple[Path, ...] = ()) -> str:
    """The text of a shader file with every ``#include "file"`` line replaced by that file's text."""
    if path in seen:
        raise ShaderError(f"{path.name} includes itself (through {' -> '.join(p.name for p in seen)})")
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ShaderError(f"shader file {path} cannot be read: {exc.strerror or exc}") from None
    return _INCLUDE.sub(lambda m: shader_source(path.parent / m.group(1), seen + (path,)), text)


class IncludingProgram(Program):
    """A program from named vertex and fragment files that may ``#include`` shared GLSL files."""

    def __init__(self, name: str, vertex: str, fragment: str, folder: Path | None = None) -> None:
        folder = folder or shader_dir()
        shaders = []
        try:
            for stage, file_name in (("vert", vertex), ("frag", fragment)):
                shaders.append(_compile_source(_STAGES[stage], shader_source(folder / file_name), file_name))
        except ShaderError:
            for shader in shaders:
                GL.glDeleteShader(shader)
            raise
        self._linked(name, shaders)

    def set_int(self, uniform: str, value: int) -> None:
        GL.glUniform1i(self.location(uniform), int(value))

    def set_vec3(self, uniform: str, value) -> None:
        GL.glUniform3f(self.location(uniform), *(float(v) for v in value))


def _text(log: object) -> str:
    return log.decode(errors="replace") if isinstance(log, bytes) else str(log)


def _compile_source(stage: int, source: str, label: str) -> int:
    shader = GL.glCreateShader(stage)
    GL.glShaderSource(shader, source)
    GL.glCompileShader(shader)
    if not GL.glGetShaderiv(shader, GL.GL_COMPILE_STATUS):
        log = GL.glGetShaderInfoLog(shader)
        GL.glDeleteShader(shader)
        raise ShaderError(f"{label} failed to compile:\n{_text(log)}")
    return shader


__all__ = ["IncludingProgram", "TextureCache", "premultiplied_rgba", "shader_source"]
