"""The 3-D viewport: a QOpenGLWidget drawing ``render.build_frame``'s RenderFrame, and picking.

``viewport`` (the widget: camera navigation, drawing through ``render.gl.Renderer``), ``picking``
(which object a click hits), ``bindings`` (the viewport's key-binding table and its commands: Home,
F, A, Alt+A, X), ``onion_header`` (the header strip: the onion-skin toggle and its settings, remembered in the window's QSettings), ``pose_cache`` (the poses drawn,
by revision and time, so a playback loop evaluates each frame once).

May import: ``gui``'s top-level modules, render, render.gl, core. Imported by: ``gui.app``.
"""
