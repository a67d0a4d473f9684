"""The curve editor's key-binding table (``gui.keymap``): the keys it takes while the mouse is over it.

The window's key router sends a key pressed over the curve editor to ``CurveEditor.run_command``
with the command bound here (and the plot, when it has focus, looks its keys up here too); the
menus and Help ▸ Keyboard Shortcuts read the same table. The modal keys of a running G / S / R
(X / Y constraints, digits, Enter, Esc) are the tool's, not bindings: :data:`MODAL_HELP` words
them for Help. Imports only ``gui.keymap``.
"""

from __future__ import annotations

from animeditor.gui.keymap import Binding, KeyTable, register

TABLE = register(KeyTable("curve_editor", "Curve Editor", [
    Binding("grab", ("G",), "Grab (move) the selected keys",
            "X / Y constrain, type an amount (G Y 0.5), Ctrl snaps; click or Enter confirms, Esc cancels"),
    Binding("scale", ("S",), "Scale the selected keys (time about the playhead, value about their middle)",
            "X / Y constrain, type a factor (S 2), Ctrl snaps; click or Enter confirms, Esc cancels"),
    Binding("rotate", ("R",), "Rotate the handles of the selected keys",
            "Type degrees (R 45), Ctrl snaps to 5°; click or Enter confirms, Esc cancels"),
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
    Binding("hide_selected", ("H",), "Hide the selected curves (with selected keys, or picked in the list)"),
    Binding("hide_unselected", ("Shift+H",), "Hide the curves not selected"),
    Binding("reveal", ("Alt+H",), "Show all hidden curves"),
]))

MODAL_HELP = ("While G, S or R runs: X / Y constrain to time / value (again: free) · digits, '.', '-' type an "
              "exact amount (frames along X, values along Y, a factor for S, degrees for R; free, Tab goes from the time "
              "amount to the value amount: G 10 Tab 0.5) · Backspace edits it · "
              "Ctrl snaps · Enter or left click confirms · Esc or right click cancels")
