"""The headless EGL context: framebuffers, readback orientation, several contexts, clear failures."""

import os
import subprocess
import sys

import numpy as np
import pytest
from OpenGL import GL

pytestmark = pytest.mark.gl


def _clear(ctx, rgba, scissor_bottom_rows=0, bottom_rgba=None):
    GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, ctx.framebuffer)
    GL.glViewport(0, 0, ctx.width, ctx.height)
    GL.glClearColor(*rgba)
    GL.glClear(GL.GL_COLOR_BUFFER_BIT)
    if scissor_bottom_rows:
        GL.glEnable(GL.GL_SCISSOR_TEST)
        GL.glScissor(0, 0, ctx.width, scissor_bottom_rows)   # GL rows count from the bottom
        GL.glClearColor(*bottom_rgba)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT)
        GL.glDisable(GL.GL_SCISSOR_TEST)


@pytest.mark.parametrize("samples", [0, 4])
def test_read_rgba_is_top_row_first_with_and_without_msaa(gl_context, samples):
    from animeditor.render.gl.context import HeadlessContext

    with HeadlessContext(33, 17, samples=samples) as ctx:
        _clear(ctx, (1, 0, 0, 1), 5, (0, 0, 1, 1))
        image = ctx.read_rgba()
    assert image.shape == (17, 33, 4) and image.dtype == np.uint8 and image.flags.c_contiguous
    assert (image[:12] == [255, 0, 0, 255]).all()
    assert (image[12:] == [0, 0, 255, 255]).all()


def test_two_contexts_take_turns(gl_context):
    from animeditor.render.gl.context import HeadlessContext

    with HeadlessContext(8, 8) as other:
        _clear(other, (0, 1, 0, 1))
        gl_context.make_current()
        _clear(gl_context, (1, 1, 0, 1))
        other.make_current()
        assert (other.read_rgba() == [0, 255, 0, 255]).all()
        gl_context.make_current()
        assert (gl_context.read_rgba() == [255, 255, 0, 255]).all()
    gl_context.done_current()


def test_resize_rebuilds_the_framebuffers(gl_context):
    from animeditor.render.gl.context import HeadlessContext

    with HeadlessContext(10, 10) as ctx:
        ctx.resize(20, 6)
        _clear(ctx, (0, 0, 1, 1))
        assert ctx.read_rgba().shape == (6, 20, 4)
        with pytest.raises(ValueError, match="at least 1 x 1; got 0 x 6"):
            ctx.resize(0, 6)
    gl_context.done_current()


def test_closed_context_refuses_work():
    from animeditor.render.gl.context import HeadlessContext

    ctx = HeadlessContext(4, 4)
    with pytest.raises(RuntimeError, match="closed; call open"):
        ctx.read_rgba()


def test_wrong_pyopengl_platform_gives_a_clear_error():
    code = (
        "from animeditor.render.gl.context import HeadlessContext, GLUnavailableError\n"
        "try:\n    HeadlessContext(4, 4).open()\n"
        "except GLUnavailableError as e:\n    print('ERR', e)\n"
    )
    env = {**os.environ, "PYOPENGL_PLATFORM": "osmesa"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         cwd=os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
    assert "ERR" in out.stdout, out.stderr
    assert "PYOPENGL_PLATFORM=egl" in out.stdout and "'osmesa'" in out.stdout
