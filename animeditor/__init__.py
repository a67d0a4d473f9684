"""animeditor: a desktop keyframe-animation editor.

Layers (one direction only, enforced by import-linter in ``pyproject.toml``)::

    cli  ->  gui  ->  render.gl  ->  render  ->  io  ->  core

``core`` is the model and its math (numpy only); ``io`` reads and writes files; ``render`` builds
draw lists in pure numpy and ``render.gl`` draws them (the only OpenGL); ``gui`` is the Qt editor;
``cli`` the ``animeditor`` command. ``docs/ARCHITECTURE.md`` describes the whole design.
"""

__version__ = "0.1.0"
