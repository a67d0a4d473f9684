"""A headless OpenGL 3.3+ core context (EGL, no display, no window) with an offscreen framebuffer.

Used by the CLI, exports, tests and benchmarks. On Mesa this gives llvmpipe (software) GL 4.5 core
without X11 or Xvfb.

Two environment variables must be set before EGL is first used (``setdefault``, so an explicit
choice wins):

- ``PYOPENGL_PLATFORM=egl`` (set by ``animeditor.render.gl``, before OpenGL is imported): otherwise
  PyOpenGL binds to GLX whenever ``DISPLAY`` is set and the EGL entry points are missing.
- ``EGL_PLATFORM=surfaceless``: Mesa's ``eglGetDisplay(EGL_DEFAULT_DISPLAY)`` otherwise guesses a
  platform from the environment (X11 when ``DISPLAY`` is set, e.g. under pytest-xvfb) and ties the
  context to that display server; surfaceless needs none. If the default display still fails, we ask
  for the surfaceless platform explicitly through ``EGL_MESA_platform_surfaceless``.

The context is current on the thread that opened it; use it from that thread only. libglvnd lets
only one window-system API (GLX or EGL) have a current context per thread: before Qt paints a
``QOpenGLWidget`` (GLX under xcb), release this context with ``done_current()`` (``close()`` does
too); ``make_current()`` in turn releases a GLX context left current by Qt.
"""

from __future__ import annotations

import ctypes
import os

import animeditor.render.gl  # noqa: F401  (sets PYOPENGL_PLATFORM before the OpenGL imports below)

os.environ.setdefault("EGL_PLATFORM", "surfaceless")

import numpy as np  # noqa: E402

try:
    from OpenGL import EGL, GL  # noqa: E402
except Exception as _import_error:  # pragma: no cover - depends on the host's libraries
    EGL = None
    GL = None
    _IMPORT_ERROR: Exception | None = _import_error
else:
    _IMPORT_ERROR = None

_EGL_PLATFORM_SURFACELESS_MESA = 0x31DD
_display = None  # one initialised display per process; never terminated, since contexts share it


class GLUnavailableError(RuntimeError):
    """No OpenGL 3.3 core context could be created; the message says which step failed and why."""


def _initialise(display: object) -> bool:
    major, minor = EGL.EGLint(), EGL.EGLint()
    try:
        return bool(EGL.eglInitialize(display, ctypes.pointer(major), ctypes.pointer(minor)))
    except Exception:
        return False


def _get_display() -> object:
    global _display
    if _display is not None:
        return _display
    if os.environ.get("PYOPENGL_PLATFORM") != "egl":
        raise GLUnavailableError(
            f"headless GL needs PYOPENGL_PLATFORM=egl before OpenGL is first imported; "
            f"got {os.environ.get('PYOPENGL_PLATFORM')!r}"
        )
    if EGL is None:
        raise GLUnavailableError(f"PyOpenGL's EGL bindings could not be imported: {_IMPORT_ERROR}")
    failures = []
    try:
        display = EGL.eglGetDisplay(EGL.EGL_DEFAULT_DISPLAY)
    except Exception as error:
        display, failures = None, [f"eglGetDisplay: {error}"]
    if display and _initialise(display):
        _display = display
        return display
    failures.append("eglGetDisplay(EGL_DEFAULT_DISPLAY) gave no usable display")
    try:
        from OpenGL.EGL.EXT.platform_base import eglGetPlatformDisplayEXT

        display = eglGetPlatformDisplayEXT(_EGL_PLATFORM_SURFACELESS_MESA, None, None)
    except Exception as error:
        display = None
        failures.append(f"eglGetPlatformDisplayEXT(surfaceless): {error}")
    if display and _initialise(display):
        _display = display
        return display
    failures.append("EGL_MESA_platform_surfaceless gave no usable display")
    raise GLUnavailableError("no EGL display: " + "; ".join(failures))


def _choose_config(display: object) -> object:
    # Surfaceless rendering needs no surface type, but some drivers only list configs that have one.
    for surface_bits in (EGL.EGL_PBUFFER_BIT, 0):
        attributes = [EGL.EGL_RENDERABLE_TYPE, EGL.EGL_OPENGL_BIT]
        if surface_bits:
            attributes += [EGL.EGL_SURFACE_TYPE, surface_bits]
        attributes.append(EGL.EGL_NONE)
        config, count = EGL.EGLConfig(), EGL.EGLint()
        ok = EGL.eglChooseConfig(
            display, (EGL.EGLint * len(attributes))(*attributes), ctypes.pointer(config), 1, ctypes.pointer(count)
        )
        if ok and count.value > 0:
            return config
    raise GLUnavailableError("EGL offers no config with desktop OpenGL (EGL_OPENGL_BIT)")


def _release_current_glx_context() -> bool:
    """Release a GLX context current on this thread (Qt's, under xcb); True if there was one.

    Through ctypes rather than PyOpenGL, whose GLX module is not loaded on the EGL platform.
    """
    for name in ("libGLX.so.0", "libGL.so.1"):
        try:
            glx = ctypes.CDLL(name)
            break
        except OSError:
            continue
    else:
        return False
    glx.glXGetCurrentContext.restype = ctypes.c_void_p
    if not glx.glXGetCurrentContext():
        return False
    glx.glXGetCurrentDisplay.restype = ctypes.c_void_p
    glx.glXMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_void_p]
    return bool(glx.glXMakeCurrent(glx.glXGetCurrentDisplay(), 0, None))


class HeadlessContext:
    """An EGL OpenGL 3.3 core context plus an offscreen (width x height) RGBA8 + depth framebuffer.

    With ``samples > 1`` rendering goes into multisampled renderbuffers that ``read_rgba`` resolves
    into a plain framebuffer first. Pass ``framebuffer`` to ``Renderer.draw``.

        with HeadlessContext(640, 360) as ctx:
            renderer = Renderer(); renderer.initialize()
            renderer.draw(frame, ctx.width, ctx.height, ctx.framebuffer)
            image = ctx.read_rgba()
    """

    def __init__(self, width: int, height: int, samples: int = 4) -> None:
        if width < 1 or height < 1:
            raise ValueError(f"framebuffer size must be at least 1 x 1; got {width} x {height}")
        self.width, self.height, self.samples = int(width), int(height), max(0, int(samples))
        self._display: object = None
        self._context: object = None
        self._fbos: list[int] = []
        self._renderbuffers: list[int] = []
        self.framebuffer = 0      # the target to draw into
        self._resolve_fbo = 0     # the single-sample copy read back (== framebuffer without MSAA)

    def __enter__(self) -> HeadlessContext:
        self.open()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def is_open(self) -> bool:
        return self._context is not None

    def open(self) -> None:
        """Create the context, make it current and build the framebuffers."""
        if self.is_open:
            return
        display = _get_display()
        if not EGL.eglBindAPI(EGL.EGL_OPENGL_API):
            raise GLUnavailableError("eglBindAPI(EGL_OPENGL_API) failed: this EGL has no desktop OpenGL")
        config = _choose_config(display)
        attributes = [EGL.EGL_CONTEXT_MAJOR_VERSION, 3, EGL.EGL_CONTEXT_MINOR_VERSION, 3,
                      EGL.EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL.EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL.EGL_NONE]
        try:
            context = EGL.eglCreateContext(
                display, config, EGL.EGL_NO_CONTEXT, (EGL.EGLint * len(attributes))(*attributes))
        except Exception as error:
            raise GLUnavailableError(f"eglCreateContext(OpenGL 3.3 core) failed: {error}") from None
        if not context:
            raise GLUnavailableError("eglCreateContext(OpenGL 3.3 core) returned no context")
        self._display, self._context = display, context
        try:
            self.make_current()
        except GLUnavailableError:
            EGL.eglDestroyContext(display, context)
            self._display = self._context = None
            raise
        self._build_framebuffers()

    def _egl_make_current(self) -> bool:
        try:
            return bool(EGL.eglMakeCurrent(self._display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, self._context))
        except Exception:  # PyOpenGL raises EGLError (EGL_BAD_ACCESS when another API's context is current)
            return False

    def make_current(self) -> None:
        """Make this context current on this thread, first releasing a GLX context (Qt's) if one is."""
        if not self.is_open:
            raise RuntimeError("HeadlessContext is closed; call open() first")
        if self._egl_make_current():
            return
        if _release_current_glx_context() and self._egl_make_current():
            return
        raise GLUnavailableError(
            "cannot make the headless EGL context current without a surface: another OpenGL context is "
            "current on this thread (call its doneCurrent() first), or EGL_KHR_surfaceless_context is missing"
        )

    def done_current(self) -> None:
        """Release this context from the thread, so another API's context (Qt's GLX) can become current."""
        if self.is_open:
            EGL.eglMakeCurrent(self._display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, EGL.EGL_NO_CONTEXT)

    def _build_framebuffers(self) -> None:
        max_samples = int(GL.glGetIntegerv(GL.GL_MAX_SAMPLES))
        samples = min(self.samples, max_samples) if self.samples > 1 else 0

        def target(sample_count: int, with_depth: bool) -> int:
            fbo = int(GL.glGenFramebuffers(1))
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, fbo)
            formats = [(GL.GL_RGBA8, GL.GL_COLOR_ATTACHMENT0)]
            if with_depth:
                formats.append((GL.GL_DEPTH24_STENCIL8, GL.GL_DEPTH_STENCIL_ATTACHMENT))
            for internal_format, attachment in formats:
                rbo = int(GL.glGenRenderbuffers(1))
                GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, rbo)
                GL.glRenderbufferStorageMultisample(GL.GL_RENDERBUFFER, sample_count, internal_format,
                                                    self.width, self.height)
                GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, attachment, GL.GL_RENDERBUFFER, rbo)
                self._renderbuffers.append(rbo)
            status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
            if status != GL.GL_FRAMEBUFFER_COMPLETE:
                raise GLUnavailableError(f"offscreen framebuffer incomplete (status 0x{int(status):04x})")
            self._fbos.append(fbo)
            return fbo

        self.framebuffer = target(samples, with_depth=True)
        self._resolve_fbo = target(0, with_depth=False) if samples else self.framebuffer
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
        GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, 0)

    def _delete_framebuffers(self) -> None:
        if self._fbos:
            GL.glDeleteFramebuffers(len(self._fbos), self._fbos)
        if self._renderbuffers:
            GL.glDeleteRenderbuffers(len(self._renderbuffers), self._renderbuffers)
        self._fbos, self._renderbuffers = [], []
        self.framebuffer = self._resolve_fbo = 0

    def resize(self, width: int, height: int) -> None:
        """Rebuild the framebuffers at a new size (the context and everything uploaded to it stay)."""
        if width < 1 or height < 1:
            raise ValueError(f"framebuffer size must be at least 1 x 1; got {width} x {height}")
        self.make_current()
        self._delete_framebuffers()
        self.width, self.height = int(width), int(height)
        self._build_framebuffers()

    def read_rgba(self) -> np.ndarray:
        """Returns the framebuffer as an (height, width, 4) uint8 RGBA array, top row first."""
        if not self.is_open:
            raise RuntimeError("HeadlessContext is closed; call open() first")
        w, h = self.width, self.height
        if self._resolve_fbo != self.framebuffer:
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self.framebuffer)
            GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._resolve_fbo)
            GL.glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL.GL_COLOR_BUFFER_BIT, GL.GL_NEAREST)
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self._resolve_fbo)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        pixels = np.empty((h, w, 4), dtype=np.uint8)
        GL.glReadPixels(0, 0, w, h, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE, pixels)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
        # GL's rows start at the bottom; images start at the top.
        return np.ascontiguousarray(pixels[::-1])

    def close(self) -> None:
        """Delete the framebuffers and the context (the display stays initialised for the next one)."""
        if not self.is_open:
            return
        self.make_current()
        self._delete_framebuffers()
        EGL.eglMakeCurrent(self._display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, EGL.EGL_NO_CONTEXT)
        EGL.eglDestroyContext(self._display, self._context)
        self._display = self._context = None
