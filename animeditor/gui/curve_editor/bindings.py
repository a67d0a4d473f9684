"""The curve editor's key-binding table (``gui.keymap``): the keys it takes while the mouse is over it.

The window's key router sends a key pressed over the curve editor to ``CurveEditor.run_command``
with the command bound here; the menus and Help ▸ Keyboard Shortcuts read the same table.
Imports only ``gui.keymap``.
"""

from __future__ import annotations

from animeditor.gui.keymap import Binding, KeyTable, register

TABLE = register(KeyTable("curve_editor", "Curve Editor", [
    Binding("grab", ("G",), "Grab (move) the selected keys", "Click or Enter confirms, Esc cancels"),
    Binding("scale", ("S",), "Scale the selected keys (time about the playhead, value about their middle)",
            "Click or Enter confirms, Esc cancels"),
    Binding("frame_all", ("Home",), "Frame all shown curves"),
    Binding("frame_selected", ("F",), "Frame the selected keys"),
    Binding("delete", ("X", "Delete", "Backspace"), "Delete the selected keys"),
    Binding("select_all", ("A",), "Select all keys of the shown curves"),
    Binding("select_none", ("Alt+A",), "Deselect all keys"),
    Binding("insert_key", ("I",), "Insert keys on the selected objects at the playhead"),
    Binding("copy", ("Ctrl+C",), "Copy the selected keys"),
    Binding("paste", ("Ctrl+V",), "Paste keys at the playhead"),
    Binding("interpolation_menu", ("T",), "Interpolation menu (constant, linear, Bezier...)"),
    Binding("handle_type_menu", ("V",), "Handle type menu (auto, aligned, free, vector...)"),
    Binding("extrapolation_menu", ("Shift+E",), "Extrapolation menu"),
    Binding("easing_menu", ("Ctrl+E",), "Easing menu"),
]))
