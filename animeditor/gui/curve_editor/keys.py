"""Keyboard of the curve editor (Blender Graph Editor keys) while its plot has focus.

G grabs and S scales the selected keys (the mouse moves them; a click or Enter confirms); Esc
cancels a drag, G or S; Home frames all, F frames the selection; Delete/X deletes keys; Ctrl+C/Ctrl+V
copy and paste at the playhead; A/Alt+A select all/none of the shown curves; I inserts keys for the
selected objects; T, V, Shift+E and Ctrl+E open the interpolation, handle type, extrapolation and
easing menus at the mouse.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QCursor, QKeySequence

from animeditor.gui.keys import actions as key_actions

from animeditor.gui.keys import menus as key_menus
from animeditor.gui.keys.transform import MOVE, SCALE
from animeditor.gui.context import EditorContext

_PLAIN = {Qt.Key.Key_Escape, Qt.Key.Key_Home, Qt.Key.Key_F, Qt.Key.Key_Delete, Qt.Key.Key_X, Qt.Key.Key_Backspace,
          Qt.Key.Key_A, Qt.Key.Key_I, Qt.Key.Key_T, Qt.Key.Key_V, Qt.Key.Key_G, Qt.Key.Key_S, Qt.Key.Key_Return,
          Qt.Key.Key_Enter}
_MENUS = {(Qt.Key.Key_T, Qt.KeyboardModifier.NoModifier): key_menus.interpolation_menu,
          (Qt.Key.Key_V, Qt.KeyboardModifier.NoModifier): key_menus.handle_type_menu,
          (Qt.Key.Key_E, Qt.KeyboardModifier.ShiftModifier): key_menus.extrapolation_menu,
          (Qt.Key.Key_E, Qt.KeyboardModifier.ControlModifier): key_menus.easing_menu}


def _mods(event):
    return event.modifiers() & ~Qt.KeyboardModifier.KeypadModifier


def claims_key(event) -> bool:
    """Whether the editor handles this key itself (so window shortcuts must not take it)."""
    if event.matches(QKeySequence.StandardKey.Copy) or event.matches(QKeySequence.StandardKey.Paste):
        return True
    mods = _mods(event)
    if (event.key(), mods) in _MENUS:
        return True
    return event.key() in _PLAIN and mods in (Qt.KeyboardModifier.NoModifier, Qt.KeyboardModifier.AltModifier)


def handle_key(editor, event) -> bool:
    """Act on a key press; True if it was ours."""
    ctx = EditorContext(editor.document, editor.undo_stack, editor.selection)
    doc, sel = ctx.document, ctx.selection
    key, mods = event.key(), _mods(event)
    if key == Qt.Key.Key_Escape:
        editor.tool.cancel()
        return True
    if key in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
        return editor.tool.confirm()
    if editor.tool.active():
        return True  # no other action while a drag runs
    if event.matches(QKeySequence.StandardKey.Copy):
        key_actions.copy_selected_keys(ctx)
    elif event.matches(QKeySequence.StandardKey.Paste):
        key_actions.paste_keys(ctx)
    elif (key, mods) in _MENUS:
        editor._menu = _MENUS[(key, mods)](editor, ctx)
        editor._menu.popup(QCursor.pos())
    elif mods not in (Qt.KeyboardModifier.NoModifier, Qt.KeyboardModifier.AltModifier):
        return False
    elif key in (Qt.Key.Key_G, Qt.Key.Key_S) and mods == Qt.KeyboardModifier.NoModifier:
        editor.start_modal_transform(MOVE if key == Qt.Key.Key_G else SCALE)
    elif key == Qt.Key.Key_Home:
        editor.frame_all()
    elif key == Qt.Key.Key_F:
        editor.frame_selected()
    elif key in (Qt.Key.Key_Delete, Qt.Key.Key_X, Qt.Key.Key_Backspace):
        key_actions.delete_selected_keys(ctx)
    elif key == Qt.Key.Key_A:
        if mods & Qt.KeyboardModifier.AltModifier:
            sel.select_keys([])
        else:
            sel.select_keys((cid, kid) for cid in editor.displayed_ids() for kid in doc.curves[cid].key_ids)
    elif key == Qt.Key.Key_I:
        key_actions.insert_keys(ctx)
    else:
        return False
    return True
