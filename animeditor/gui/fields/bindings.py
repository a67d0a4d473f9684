"""The ``"properties"`` key-binding table: the keys a number field takes while the mouse is over it
(or it has focus and is not being typed into), as Blender's property buttons do."""

from __future__ import annotations

from animeditor.gui.keymap import Binding, KeyTable, register

PROPERTIES = register(KeyTable("properties", "Properties (over a number field)", [
    Binding("insert_keyframe", ("I",), "Insert Keyframe", "Key this property only, at the playhead, with the value shown"),
    Binding("delete_keyframe", ("Alt+I",), "Delete Keyframe", "Delete this property's key at the playhead"),
    Binding("clear_keyframes", ("Shift+Alt+I",), "Clear Keyframes", "Remove every key of this property; it keeps its value"),
    Binding("copy_value", ("Ctrl+C",), "Copy Value", "Copy the value shown to the clipboard"),
    Binding("paste_value", ("Ctrl+V",), "Paste Value", "Set the value from the clipboard (any expression)"),
    Binding("copy_data_path", ("Ctrl+Shift+C",), "Copy Data Path", "Copy the property's target path (ball/location[2])"),
    Binding("edit_value", ("Return", "Enter"), "Edit Value", "Type a value or an expression (1+1, 2*pi, 90deg); "
            "a click or a double click does too"),
    Binding("reset_value", ("Backspace",), "Reset to Default", "Set the property to its default value"),
]))

__all__ = ["PROPERTIES"]
