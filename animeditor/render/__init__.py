"""Rendering: pure-numpy draw lists (RenderFrame, camera, build_frame); OpenGL lives only in ``render.gl``."""
