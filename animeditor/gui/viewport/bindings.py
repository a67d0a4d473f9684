"""The viewport's key-binding table (``gui.keymap``) and what its commands do.

The window's key router (``gui.app.key_router``) sends a key pressed over the viewport to
:func:`run_command` with the command bound here (the main window attaches it to the viewport); the
View menu and Help ▸ Keyboard Shortcuts read the same table. Keys it does not bind (Space, I,
Ctrl+Z...) are the window's.
Imports ``gui.keymap`` and ``gui``'s top level (object edits).
"""

from __future__ import annotations

from animeditor.gui.keymap import Binding, KeyTable, register
from animeditor.gui.bone_commands import delete_bones
from animeditor.gui.object_commands import delete_objects

TABLE = register(KeyTable("viewport", "3D Viewport", [
    Binding("frame_all", ("Home",), "Frame all objects"),
    Binding("frame_selected", ("F",), "Frame the selected objects"),
    Binding("select_all", ("A",), "Select all objects"),
    Binding("select_none", ("Alt+A",), "Deselect all objects"),
    Binding("delete", ("X", "Delete"), "Delete the selected objects with their animation"),
]))


def run_command(viewport, command: str) -> bool:
    """Run a command of :data:`TABLE` on ``viewport`` (a ``gui.viewport.viewport.Viewport``)."""
    sel = viewport.selection
    if command == "frame_all":
        viewport.frame_all()
    elif command == "frame_selected":
        viewport.frame_selected()
    elif command == "select_all":
        sel.select_objects(list(viewport.document.objects))
    elif command == "select_none":
        sel.select_objects([])
    elif command == "delete":
        if sel.bones:  # the selected bones with their channels, as the outliner's Delete
            delete_bones(viewport.editor_context)
        else:
            delete_objects(viewport.editor_context, sel.objects)
    else:
        return False
    return True
