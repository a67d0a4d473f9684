"""GL textures for TextureImages, and programs assembled from shader files with ``#include``.

A TextureImage is uploaded once (keyed by its uid) and kept while frames use it. Uploads are
premultiplied by alpha first (unless the image already is), so linear filtering between a
transparent and an opaque texel does not drag the transparent texel's colour in, and one blend
function serves both alpha and additive blending. Rows go up bottom first, so v = 1 is the image's
top row, as core.texture.texture.AtlasGrid assumes.

Textures are mipmapped (trilinear, and anisotropic where the driver has
``GL_EXT_texture_filter_anisotropic``), so a texture seen at a grazing angle or far away is filtered
instead of aliasing (the texture demo's sea shimmered toward the horizon without). A flipbook atlas
of several cells is re-laid out on upload (:func:`padded_atlas`): every cell gets a border of its own
edge texels and starts on a multiple of ``2**levels`` texels, and the mip chain stops at ``levels``,
so no mip level mixes one frame's texels into another's. The shader (``flipbook_sample.glsl``) looks
cells up through the layout's uniforms (:attr:`AtlasLayout`) and passes the unwrapped coordinate's
derivatives to ``textureGrad``, so the in-shader wrap seam does not pick the smallest level.
Images whose filter is ``"nearest"`` (pixel art) stay unfiltered, without mipmaps.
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


# Mip levels below the base an atlas of several cells keeps (a cell's border is 2**levels texels).
ATLAS_MIP_LEVELS = 3
_MAX_ANISOTROPY = 0x84FE      # GL_TEXTURE_MAX_ANISOTROPY_EXT
_MAX_ANISOTROPY_MAX = 0x84FF  # GL_MAX_TEXTURE_MAX_ANISOTROPY_EXT
ANISOTROPY = 8.0              # asked for; clipped to what the driver allows


class AtlasLayout:
    """Where the cells of an uploaded atlas are, in texture coordinates: cell ``(col, row)`` (row 0
    at the image's top) holds its frame's texels in ``[origin, origin + content]`` with
    ``origin = (col, rows - 1 - row) · cell + pad``."""

    __slots__ = ("cell", "content", "pad", "levels")

    def __init__(self, cell=(1.0, 1.0), content=(1.0, 1.0), pad=(0.0, 0.0), levels: int = 0) -> None:
        self.cell, self.content, self.pad, self.levels = tuple(cell), tuple(content), tuple(pad), int(levels)

    @staticmethod
    def plain(rows: int, cols: int, levels: int = 0) -> "AtlasLayout":
        """The layout of an atlas uploaded as it is: equal cells edge to edge."""
        cell = (1.0 / cols, 1.0 / rows)
        return AtlasLayout(cell, cell, (0.0, 0.0), levels)


def padded_atlas(pixels: np.ndarray, rows: int, cols: int, levels: int = ATLAS_MIP_LEVELS
                 ) -> tuple[np.ndarray, AtlasLayout]:
    """``pixels`` (h, w, 4), top row first, re-laid out so mip levels up to the returned layout's
    ``levels`` never mix two cells: each cell padded by ``2**levels`` copies of its edge texels and
    placed on a multiple of ``2**levels`` texels. A sheet of one cell comes back unchanged (its mip
    chain is complete); ``levels`` shrinks for cells too small to halve that often."""
    h, w = pixels.shape[:2]
    if rows * cols == 1:
        return pixels, AtlasLayout.plain(1, 1, levels=max(0, int(np.log2(max(h, w, 1)))))
    ch, cw = h // rows, w // cols
    levels = max(0, min(int(levels), int(np.log2(max(1, min(ch, cw))))))
    if levels == 0 or ch * rows != h or cw * cols != w:
        return pixels, AtlasLayout.plain(rows, cols)
    p = 1 << levels
    pch = -(-(ch + 2 * p) // p) * p   # padded cell, rounded up to a multiple of 2**levels
    pcw = -(-(cw + 2 * p) // p) * p
    cells = pixels.reshape(rows, ch, cols, cw, 4).transpose(0, 2, 1, 3, 4)       # (rows, cols, ch, cw, 4)
    padded = np.pad(cells, ((0, 0), (0, 0), (p, pch - ch - p), (p, pcw - cw - p), (0, 0)), mode="edge")
    out = np.ascontiguousarray(padded.transpose(0, 2, 1, 3, 4).reshape(rows * pch, cols * pcw, 4))
    H, W = out.shape[:2]
    return out, AtlasLayout(cell=(pcw / W, pch / H), content=(cw / W, ch / H), pad=(p / W, p / H), levels=levels)


def _max_anisotropy() -> float:
    global _ANISOTROPY_LIMIT
    if _ANISOTROPY_LIMIT is None:
        try:
            count = int(GL.glGetIntegerv(GL.GL_NUM_EXTENSIONS))
            names = {GL.glGetStringi(GL.GL_EXTENSIONS, i) for i in range(count)}
            has = b"GL_EXT_texture_filter_anisotropic" in names or b"GL_ARB_texture_filter_anisotropic" in names
            _ANISOTROPY_LIMIT = float(GL.glGetFloatv(_MAX_ANISOTROPY_MAX)) if has else 0.0
        except Exception:  # noqa: BLE001 - a driver that cannot say simply gets trilinear filtering
            _ANISOTROPY_LIMIT = 0.0
    return _ANISOTROPY_LIMIT


_ANISOTROPY_LIMIT: float | None = None


class _Texture:
    __slots__ = ("handle", "image", "unused_frames", "layout")

    def __init__(self, image: TextureImage, stats: UploadStats, max_size_px: int, mipmaps: bool = True) -> None:
        self.handle = int(GL.glGenTextures(1))
        self.image = image  # held so its uid (and memory) stays this texture's
        self.unused_frames = 0
        pixels = _fit(premultiplied_rgba(image), max_size_px)
        mipmaps = mipmaps and image.filter != "nearest"
        if mipmaps:
            pixels, self.layout = padded_atlas(pixels, image.grid.rows, image.grid.cols)
        else:
            self.layout = AtlasLayout.plain(image.grid.rows, image.grid.cols)
        pixels = np.ascontiguousarray(pixels[::-1])  # bottom row first
        GL.glBindTexture(GL.GL_TEXTURE_2D, self.handle)
        GL.glPixelStorei(GL.GL_UNPACK_ALIGNMENT, 1)
        h, w = pixels.shape[:2]
        GL.glTexImage2D(GL.GL_TEXTURE_2D, 0, GL.GL_RGBA8, w, h, 0, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, pixels)
        gl_filter = GL.GL_NEAREST if image.filter == "nearest" else GL.GL_LINEAR
        levels = self.layout.levels if mipmaps else 0
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_BASE_LEVEL, 0)
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAX_LEVEL, levels)
        if levels:
            GL.glGenerateMipmap(GL.GL_TEXTURE_2D)
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MIN_FILTER, GL.GL_LINEAR_MIPMAP_LINEAR)
            limit = _max_anisotropy()
            if limit > 1.0:
                GL.glTexParameterf(GL.GL_TEXTURE_2D, _MAX_ANISOTROPY, min(ANISOTROPY, limit))
        else:
            GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MIN_FILTER, gl_filter)
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_MAG_FILTER, gl_filter)
        # Wrapping happens per frame cell in the shader; the atlas itself never wraps.
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_S, GL.GL_CLAMP_TO_EDGE)
        GL.glTexParameteri(GL.GL_TEXTURE_2D, GL.GL_TEXTURE_WRAP_T, GL.GL_CLAMP_TO_EDGE)
        stats.count(pixels.nbytes * (4 / 3 if levels else 1))

    def release(self) -> None:
        GL.glDeleteTextures(1, [self.handle])


class TextureCache:
    """GL textures by TextureImage uid; ``bind(image, unit)`` uploads on first use."""

    def __init__(self, stats: UploadStats, mipmaps: bool = True) -> None:
        self.stats = stats
        self.mipmaps = mipmaps   # False: base level only (what every texture was before mipmaps)
        self._textures: dict[int, _Texture] = {}
        self._max_size_px = 0

    def __len__(self) -> int:
        return len(self._textures)

    def bind(self, image: TextureImage, unit: int = 0) -> AtlasLayout:
        """Bind ``image``'s texture to ``unit`` (uploading it on first use); returns its cell layout."""
        GL.glActiveTexture(GL.GL_TEXTURE0 + unit)
        texture = self._textures.get(image.uid)
        if texture is None:
            if not self._max_size_px:
                self._max_size_px = int(GL.glGetIntegerv(GL.GL_MAX_TEXTURE_SIZE))
            texture = self._textures[image.uid] = _Texture(image, self.stats, self._max_size_px, self.mipmaps)
        else:
            GL.glBindTexture(GL.GL_TEXTURE_2D, texture.handle)
        texture.unused_frames = -1
        return texture.layout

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


__all__ = ["AtlasLayout", "IncludingProgram", "TextureCache", "padded_atlas", "premultiplied_rgba", "shader_source"]
