"""Keyboard of the curve editor (Blender Graph Editor keys): its commands and the keys of a running tool.

The keys are :mod:`bindings`' table; :func:`run_command` runs a command of it (the window's key
router calls ``CurveEditor.run_command`` for a key pressed over the editor, and :func:`handle_key`
looks a key up in the same table when the plot has focus). G grabs, S scales and R rotates the
handles of the selected keys (the mouse moves them; a click or Enter confirms); while one runs
every key is the tool's (X / Y constraints, typed amounts, Enter, Esc: ``gui.keys.transform``);
Esc cancels a drag too. Home frames all, F the selection; Delete/X deletes keys; Ctrl+C/Ctrl+V copy
and paste at the playhead; A/Alt+A select all/none of the shown curves; I inserts keys for the
selected objects; T, V, Shift+E and Ctrl+E open the interpolation, handle type, extrapolation and
easing menus at the mouse; H / Shift+H / Alt+H hide the selected / the other curves / reveal all.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QCursor, QKeySequence

from animeditor.gui.context import EditorContext
from animeditor.gui.curve_editor.bindings import TABLE
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.keys import menus as key_menus
from animeditor.gui.keys.transform import MOVE, ROTATE, SCALE

_MENUS = {"interpolation_menu": key_menus.interpolation_menu, "handle_type_menu": key_menus.handle_type_menu,
          "extrapolation_menu": key_menus.extrapolation_menu, "easing_menu": key_menus.easing_menu}
_TRANSFORMS = {"grab": MOVE, "scale": SCALE, "rotate": ROTATE}
_ENDS = (Qt.Key.Key_Escape, Qt.Key.Key_Return, Qt.Key.Key_Enter)


def claims_key(event, editor=None) -> bool:
    """Whether the editor handles this key itself (so window shortcuts must not take it): its
    table's keys, Esc and Enter, and every key while a G, S or R runs."""
    if editor is not None and editor.tool.modal():
        return True
    mods = event.modifiers() & ~Qt.KeyboardModifier.KeypadModifier
    if event.key() in _ENDS and mods == Qt.KeyboardModifier.NoModifier:
        return True
    return TABLE.command_for(event) is not None


def handle_key(editor, event) -> bool:
    """Act on a key press while the plot has focus; True if it was ours."""
    key = event.key()
    if editor.tool.modal():  # a G, S or R runs: its modal keys, and nothing else
        editor.tool.modal_key(key)
        return True
    if key == Qt.Key.Key_Escape:
        editor.tool.cancel()
        return True
    if key in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
        return editor.tool.confirm()
    command = TABLE.command_for(event)
    if command is None:
        return False
    return run_command(editor, command)


def _key_of(command: str):
    """The Qt key of a command's first binding (what the key router's command stands for)."""
    seq = QKeySequence(TABLE.keys(command)[0])
    return seq[0].key() if not seq.isEmpty() else None


def run_command(editor, command: str) -> bool:
    """Run a command of the curve editor's table; True if it was one.

    While a G, S or R runs, the command's key is given to the tool instead (a router that turned X
    into ``delete`` still constrains the grab to X)."""
    if command not in TABLE:
        return False
    if editor.tool.modal():
        key = _key_of(command)
        if key is not None:
            editor.tool.modal_key(key)
        return True
    if editor.tool.active():
        return True  # no other action while a drag runs
    ctx = EditorContext(editor.document, editor.undo_stack, editor.selection)
    doc, sel = ctx.document, ctx.selection
    if command in _TRANSFORMS:
        editor.start_modal_transform(_TRANSFORMS[command])
    elif command in _MENUS:
        editor._menu = _MENUS[command](editor, ctx)
        editor._menu.popup(QCursor.pos())
    elif command == "copy":
        key_actions.copy_selected_keys(ctx)
    elif command == "paste":
        key_actions.paste_keys(ctx)
    elif command == "frame_all":
        editor.frame_all()
    elif command == "frame_selected":
        editor.frame_selected()
    elif command == "delete":
        key_actions.delete_selected_keys(ctx)
    elif command == "select_all":
        sel.select_keys((cid, kid) for cid in editor.displayed_ids() if editor.editable(cid)
                        for kid in doc.curves[cid].key_ids)
    elif command == "select_none":
        sel.select_keys([])
    elif command == "insert_key":
        key_actions.insert_keys(ctx)
    elif command == "hide_selected":
        editor.hide_curves(selected=True)
    elif command == "hide_unselected":
        editor.hide_curves(selected=False)
    elif command == "reveal":
        editor.reveal_curves()
    else:
        return False
    return True
