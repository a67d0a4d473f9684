"""Which morph path a renderer takes: blend on the GPU, or blend on the CPU and upload.

The rule (applied once per renderer, at its first morph draw, by asking the current context):

- a hardware GPU: the GPU path. Its vertex shader reads each active target's deltas from a texture
  buffer in parallel across thousands of cores; the CPU's per-frame work is the weights alone.
- a software rasteriser (Mesa llvmpipe / softpipe / swrast, SwiftShader, Microsoft's Basic Render
  driver): the CPU path. There "the GPU" is the same two CPU cores, and Mesa runs vertex shaders
  in its draw module on one thread, with a texel fetch per target and attribute per vertex, while
  numpy's blend is one multithreaded BLAS gemv at memory speed plus an upload that is a memcpy.
  ``benchmarks/bench_morph.py`` measures both paths on llvmpipe and checks the choice: at 100,000
  and 1,000,000 vertices x 8 targets the CPU path gave 1.3x and 1.7x the GPU path's frame rate.

Set ``Renderer.morphs.path`` to ``"gpu"`` or ``"cpu"`` to override the rule.
"""

from __future__ import annotations

from OpenGL import GL

MORPH_PATHS: tuple[str, ...] = ("gpu", "cpu")
SOFTWARE_RENDERERS: tuple[str, ...] = ("llvmpipe", "softpipe", "swrast", "swiftshader", "microsoft basic render")


def is_software_renderer(renderer: str) -> bool:
    """Whether a ``GL_RENDERER`` string names a software rasteriser."""
    name = renderer.lower()
    return any(s in name for s in SOFTWARE_RENDERERS)


def choose_morph_path() -> str:
    """``"cpu"`` on software rasterisers, ``"gpu"`` elsewhere (the current context's GL_RENDERER decides)."""
    renderer = GL.glGetString(GL.GL_RENDERER)
    return "cpu" if is_software_renderer(renderer.decode() if isinstance(renderer, bytes) else str(renderer)) else "gpu"


__all__ = ["MORPH_PATHS", "SOFTWARE_RENDERERS", "choose_morph_path", "is_software_renderer"]
