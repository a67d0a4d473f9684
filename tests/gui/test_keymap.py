"""gui.keymap: a table maps real key events to its commands and refuses ambiguous or malformed keys."""

import pytest
from PySide6.QtCore import QEvent, Qt
from PySide6.QtGui import QKeyEvent

from animeditor.gui.keymap import Binding, KeyTable


def _press(key, mods=Qt.KeyboardModifier.NoModifier):
    return QKeyEvent(QEvent.Type.KeyPress, key, mods)


def test_table_finds_commands_by_key_event(qapp):
    t = KeyTable("demo", "Demo", [Binding("grab", ("G",), "Grab"), Binding("add_bone", ("Shift+E",), "Add Bone"),
                                  Binding("delete", ("X", "Delete"), "Delete")])
    assert t.command_for(_press(Qt.Key.Key_G)) == "grab"
    assert t.command_for(_press(Qt.Key.Key_E, Qt.KeyboardModifier.ShiftModifier)) == "add_bone"
    assert t.command_for(_press(Qt.Key.Key_E)) is None
    assert t.command_for(_press(Qt.Key.Key_Delete)) == "delete"
    assert t.command_for(_press(Qt.Key.Key_X)) == "delete"
    assert t.command_for(_press(Qt.Key.Key_Shift, Qt.KeyboardModifier.ShiftModifier)) is None
    assert t.shortcut_text("delete") == "X, Del"
    assert [b.command for b in t] == ["grab", "add_bone", "delete"]


def test_table_refuses_a_key_bound_twice_and_bad_keys(qapp):
    with pytest.raises(ValueError, match="bound to both"):
        KeyTable("demo", "Demo", [Binding("a", ("G",), "A"), Binding("b", ("G",), "B")])
    with pytest.raises(ValueError, match="not a key sequence"):
        Binding("a", ("",), "A")
