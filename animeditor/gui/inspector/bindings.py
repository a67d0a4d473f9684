"""The rotation inspector's key-binding table (``gui.keymap``).

The window's key router sends a key pressed over the inspector to the command bound here (the main
window attaches ``run_command`` to the inspector); keys it does not bind are the window's.
Imports only ``gui.keymap``.
"""

from __future__ import annotations

from animeditor.gui.keymap import Binding, KeyTable, register

TABLE = register(KeyTable("inspector", "Rotation Inspector", [
    Binding("insert_rotation_keys", ("I",), "Key the shown rotation (only the rotation) at the playhead"),
]))


def run_command(inspector, command: str) -> bool:
    """Run a command of :data:`TABLE` on a ``gui.inspector.rotation_inspector.RotationInspector``."""
    if command == "insert_rotation_keys":
        inspector.insert_rotation_keys()
        return True
    return False
