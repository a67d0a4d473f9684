"""The dope sheet's key-binding table (``gui.keymap``): the keys it takes while the mouse is over it.

The window's key router sends a key pressed over the dope sheet to ``DopeSheet.run_command`` with
the command bound here (with the focus in it, its canvas looks keys up here too); the menus and
Help ▸ Keyboard Shortcuts read the same table. A running G/S takes Enter and Esc itself.
Imports only ``gui.keymap``.
"""

from __future__ import annotations

from animeditor.gui.keymap import Binding, KeyTable, register

TABLE = register(KeyTable("dope_sheet", "Dope Sheet", [
    Binding("grab", ("G",), "Grab (move) the selected keys in time", "Click or Enter confirms, Esc cancels"),
    Binding("scale", ("S",), "Scale the selected keys about the playhead", "Click or Enter confirms, Esc cancels"),
    Binding("delete", ("X", "Delete", "Backspace"), "Delete the selected keys"),
    Binding("insert_key", ("I",), "Insert keys on the selected objects at the playhead"),
    Binding("select_all", ("A",), "Select all keys of the shown rows"),
    Binding("select_none", ("Alt+A",), "Deselect all keys"),
    Binding("frame_all", ("Home",), "Frame all keys"),
    Binding("frame_selected", (".",), "Frame the selected keys", "Numpad . too, as Blender's View Selected"),
    Binding("copy", ("Ctrl+C",), "Copy the selected keys"),
    Binding("paste", ("Ctrl+V",), "Paste keys at the playhead"),
]))
