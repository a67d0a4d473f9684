"""RenderTarget: an offscreen framebuffer of a chosen scale and sample count, blitted to a destination.

A ``QOpenGLWidget``'s multisampling is fixed when its context is made; drawing into a framebuffer of
our own instead lets the viewport change quality from one frame to the next: 4x MSAA at full size
while the picture stands still, no MSAA at half size while playing on a software rasteriser (each
sample and each pixel costs CPU time there). ``draw`` renders the frame into the offscreen target
and blits it into the destination framebuffer (resolving the samples; scaling with linear filtering
when the size differs: a multisampled source is first resolved at its own size, since GL does not
scale and resolve in one blit). At full size without multisampling it draws straight into the
destination. ``read`` draws the same into a framebuffer of its own and reads it back (the
viewport's ``grabFramebuffer``). The context must be current; ``release`` before it goes away.
"""

from __future__ import annotations

from OpenGL import GL


class RenderTarget:
    """Colour + depth renderbuffers rebuilt only when the size or the sample count changes."""

    def __init__(self) -> None:
        self._key: tuple[int, int, int] | None = None     # (width, height, samples) of what exists
        self._fbos: list[int] = []
        self._renderbuffers: list[int] = []
        self._draw_fbo = self._resolve_fbo = 0
        self.last_size: tuple[int, int] = (0, 0)           # the size the last frame was rendered at
        self.last_samples = 0                              # and its samples (0: none)

    def draw(self, renderer, frame, width_px: int, height_px: int, framebuffer: int, scale: float = 1.0,
             samples: int = 0) -> tuple[int, int]:
        """Draw ``frame`` at ``scale`` x the destination size with ``samples`` (0/1: none) into
        ``framebuffer``'s (width_px x height_px); returns the size rendered at."""
        if not 0.0 < scale <= 1.0:
            raise ValueError(f"render scale must be in (0, 1]; got {scale}")
        w, h = max(1, round(width_px * scale)), max(1, round(height_px * scale))
        samples = int(samples) if samples > 1 else 0
        if samples:
            samples = min(samples, int(GL.glGetIntegerv(GL.GL_MAX_SAMPLES)))
        self.last_size, self.last_samples = (w, h), samples
        if (w, h) == (width_px, height_px) and not samples:
            renderer.draw(frame, width_px, height_px, framebuffer=framebuffer)
            return w, h
        self._ensure(w, h, samples)
        renderer.draw(frame, w, h, framebuffer=self._draw_fbo)
        source = self._draw_fbo
        if samples and (w, h) != (width_px, height_px):
            self._blit(self._draw_fbo, self._resolve_fbo, w, h, w, h, GL.GL_NEAREST)
            source = self._resolve_fbo
        linear = (w, h) != (width_px, height_px)
        self._blit(source, framebuffer, w, h, width_px, height_px, GL.GL_LINEAR if linear else GL.GL_NEAREST)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, framebuffer)
        return w, h

    @staticmethod
    def _blit(source: int, destination: int, w: int, h: int, dw: int, dh: int, filtering: int) -> None:
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, source)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, destination)
        GL.glBlitFramebuffer(0, 0, w, h, 0, 0, dw, dh, GL.GL_COLOR_BUFFER_BIT, filtering)

    def _ensure(self, w: int, h: int, samples: int) -> None:
        if self._key == (w, h, samples):
            return
        self.release()
        self._draw_fbo = self._framebuffer(w, h, samples, with_depth=True)
        self._resolve_fbo = self._framebuffer(w, h, 0, with_depth=False) if samples else 0
        GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, 0)
        self._key = (w, h, samples)

    def _framebuffer(self, w: int, h: int, samples: int, with_depth: bool) -> int:
        fbo = int(GL.glGenFramebuffers(1))
        self._fbos.append(fbo)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, fbo)
        formats = [(GL.GL_RGBA8, GL.GL_COLOR_ATTACHMENT0)]
        if with_depth:
            formats.append((GL.GL_DEPTH24_STENCIL8, GL.GL_DEPTH_STENCIL_ATTACHMENT))
        for internal_format, attachment in formats:
            rbo = int(GL.glGenRenderbuffers(1))
            self._renderbuffers.append(rbo)
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, rbo)
            GL.glRenderbufferStorageMultisample(GL.GL_RENDERBUFFER, samples, internal_format, w, h)
            GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, attachment, GL.GL_RENDERBUFFER, rbo)
        status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
        if status != GL.GL_FRAMEBUFFER_COMPLETE:
            raise RuntimeError(f"viewport render target {w}x{h} ({samples} samples) is incomplete "
                               f"(status 0x{int(status):04x})")
        return fbo

    def read(self, renderer, frame, width_px: int, height_px: int, scale: float = 1.0, samples: int = 0):
        """``draw`` into a framebuffer of its own of (width_px x height_px) and read it back:
        (height, width, 4) uint8 RGBA, top row first (a grab of what ``draw`` puts on the screen)."""
        import numpy as np

        fbo = int(GL.glGenFramebuffers(1))
        rbos = [int(GL.glGenRenderbuffers(1)) for _ in range(2)]
        try:
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, fbo)
            attachments = [(GL.GL_RGBA8, GL.GL_COLOR_ATTACHMENT0),
                           (GL.GL_DEPTH24_STENCIL8, GL.GL_DEPTH_STENCIL_ATTACHMENT)]
            for rbo, (internal_format, attachment) in zip(rbos, attachments):
                GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, rbo)
                GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, internal_format, width_px, height_px)
                GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, attachment, GL.GL_RENDERBUFFER, rbo)
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, 0)
            self.draw(renderer, frame, width_px, height_px, fbo, scale, samples)
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, fbo)
            GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
            raw = GL.glReadPixels(0, 0, width_px, height_px, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE)
            pixels = np.frombuffer(raw, np.uint8).reshape(height_px, width_px, 4)[::-1].copy()
        finally:
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
            GL.glDeleteFramebuffers(1, [fbo])
            GL.glDeleteRenderbuffers(2, rbos)
        return pixels

    def release(self) -> None:
        """Delete the framebuffers (the context must be current); the next ``draw`` makes new ones."""
        if self._fbos:
            GL.glDeleteFramebuffers(len(self._fbos), self._fbos)
        if self._renderbuffers:
            GL.glDeleteRenderbuffers(len(self._renderbuffers), self._renderbuffers)
        self._fbos, self._renderbuffers = [], []
        self._draw_fbo = self._resolve_fbo = 0
        self._key = None
