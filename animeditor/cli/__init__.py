"""The ``animeditor`` command: the editor by default, subcommands for headless work.

Modules, one per command group: ``main`` (the entry point, the parser and the GUI launch), ``common``
(the two error kinds, the parser class, loading a project), ``sample`` (``check`` and ``sample``),
``export`` (``export``, ``import``, ``render``), ``reduce`` (``reduce``: keyframe reduction). The top layer: it may import every other package of
animeditor (the GUI only lazily, to open the editor); nothing imports it.
"""

from animeditor.cli.main import main

__all__ = ["main"]
