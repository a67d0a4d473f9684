"""GL fixtures: one headless EGL context for the session, a fresh Renderer per test.

Each test makes the context current and releases it afterwards: Qt tests in the same process
(QOpenGLWidget on xcb/GLX) cannot make their context current while an EGL one is (libglvnd).
"""

import pytest

WIDTH, HEIGHT = 160, 120


@pytest.fixture(scope="session")
def gl_context():
    """A current 160 x 120 headless context (4x MSAA); skips only if EGL cannot make one at all."""
    from animeditor.render.gl.context import GLUnavailableError, HeadlessContext

    context = HeadlessContext(WIDTH, HEIGHT, samples=4)
    try:
        context.open()
    except GLUnavailableError as error:
        pytest.skip(f"no headless OpenGL 3.3 context: {error}")
    context.done_current()
    yield context
    context.close()


@pytest.fixture
def renderer(gl_context):
    from animeditor.render.gl.renderer import Renderer

    gl_context.make_current()
    if (gl_context.width, gl_context.height) != (WIDTH, HEIGHT):
        gl_context.resize(WIDTH, HEIGHT)
    renderer = Renderer()
    renderer.initialize()
    yield renderer
    gl_context.make_current()
    renderer.release()
    gl_context.done_current()
