"""Which morph path a renderer takes: blend on the GPU, or blend on the CPU and upload."""

from __future__ import annotations

from OpenGL import GL

MORPH_PATHS: tuple[str, ...] = ("gpu", "cpu")
SOFTWARE_RENDERERS: tuple[str, ...] = ("llvmpipe", "softpipe", "swiftshader", "swrast", "microsoft basic render")


def choose_morph_path() -> str:
    """``"cpu"`` on software rasterisers, ``"gpu"`` elsewhere (the current context is asked)."""
    renderer = GL.glGetString(GL.GL_RENDERER)
    name = (renderer.decode() if isinstance(renderer, bytes) else str(renderer)).lower()
    return "cpu" if any(s in name for s in SOFTWARE_RENDERERS) else "gpu"
