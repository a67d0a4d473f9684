"""OpenGL drawing of RenderFrames: the only package that imports OpenGL.

``Renderer`` (``render.gl.renderer``) draws into whatever GL 3.3 core context is current — a Qt
``QOpenGLWidget`` or the headless EGL context of ``render.gl.context``. Skinned meshes (and meshes
with per-vertex colours: the weight view, bones) go through ``render.gl.skin_renderer`` (skinning in
the vertex shader, ``skinned_mesh.vert``). ``render.gl.render_target`` is the viewport's offscreen
framebuffer (any scale and sample count, blitted into the widget's): full quality when still, cheaper
while playing.

PyOpenGL picks its platform (GLX, EGL, ...) once, when ``OpenGL`` is first imported, from
``PYOPENGL_PLATFORM``. We default it to EGL here, before any submodule imports OpenGL, because the
headless context (CLI renders, exports, tests) only works with EGL, while GL calls made inside a Qt
xcb/GLX ``QOpenGLWidget`` work with either platform: libglvnd dispatches them to whatever context is
current. ``setdefault`` leaves a user's explicit choice alone.
"""

import os

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
