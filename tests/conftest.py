"""Suite-wide settings: headless GL through EGL, Qt on Xvfb (pytest-xvfb), deterministic hypothesis."""

import os

# Before anything imports OpenGL or Qt: PyOpenGL through EGL works both headless (surfaceless EGL) and
# inside Qt's xcb QOpenGLWidget; Qt's offscreen platform cannot create GL contexts, so GUI tests use xcb.
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
os.environ.setdefault("QT_QPA_PLATFORM", "xcb")
# PyOpenGL talks EGL, so Qt's xcb windows must get their GL contexts through EGL too (not GLX).
os.environ.setdefault("QT_XCB_GL_INTEGRATION", "xcb_egl")

from hypothesis import HealthCheck, settings  # noqa: E402

settings.register_profile("ci", deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

# The memory allocator's settings the animeditor command and the editor run with (cli.allocator):
# the suite exercises the code as it runs for users (and numpy-heavy tests run faster so).
from animeditor.cli.allocator import tune_allocator  # noqa: E402

tune_allocator()
