"""The window's key-binding table (``gui.keymap``): the keys that work over every editor.

A key an editor's own table does not bind falls back to this table (``gui.app.key_router``), and
the menus take these keys for their actions (``gui.app.menus``), so Space, Ctrl+Z or Ctrl+S work
wherever the mouse is. Keys the editors bind themselves (Home, F, G, X, A over the viewport, the
dope sheet, the curve editor...) are in their tables; an editor binding a key this table binds
too (I, Delete, Ctrl+C) means that editor's version of it while the mouse is over it.
Imports only ``gui.keymap``.
"""

from __future__ import annotations

from animeditor.gui.keymap import Binding, KeyTable, register

TABLE = register(KeyTable("window", "Window (everywhere)", [
    # File
    Binding("new", ("Ctrl+N",), "New project"),
    Binding("open", ("Ctrl+O",), "Open a project"),
    Binding("save", ("Ctrl+S",), "Save"),
    Binding("save_as", ("Ctrl+Shift+S",), "Save as"),
    Binding("export", ("Ctrl+E",), "Export: render frames, a GIF or an MP4, or write glTF"),
    Binding("quit", ("Ctrl+Q",), "Quit"),
    # Edit
    Binding("undo", ("Ctrl+Z",), "Undo"),
    Binding("redo", ("Ctrl+Shift+Z", "Ctrl+Y"), "Redo"),
    Binding("cut", ("Ctrl+X",), "Cut the selected keys"),
    Binding("copy", ("Ctrl+C",), "Copy the selected keys"),
    Binding("paste", ("Ctrl+V",), "Paste keys at the playhead"),
    Binding("delete", ("Delete",), "Delete the selected keys (objects, over the outliner or the viewport)"),
    Binding("select_all", ("Ctrl+A",), "Select all"),
    # Key
    Binding("insert_key", ("I",), "Insert keys on the selected objects at the playhead"),
    Binding("delete_key", ("Alt+I",), "Delete the selected keys"),
    # Armature
    Binding("add_bone", ("Shift+E",), "Add a bone to the selected armature"),
    Binding("bind_mesh", ("Ctrl+P",), "Bind the selected meshes to the armature (automatic weights)"),
    Binding("weight_view", ("Alt+W",), "Weight view: colour skinned meshes by the active bone's weights"),
    # Playback
    Binding("play", ("Space",), "Play / pause"),
    Binding("play_reverse", ("Ctrl+Shift+Space",), "Play backwards / pause"),
    Binding("prev_frame", ("Left",), "Previous frame"),
    Binding("next_frame", ("Right",), "Next frame"),
    Binding("prev_key", ("Down",), "Jump to the previous key"),
    Binding("next_key", ("Up",), "Jump to the next key"),
    Binding("jump_start", ("Shift+Left",), "Jump to the start of the frame range"),
    Binding("jump_end", ("Shift+Right",), "Jump to the end of the frame range"),
    # Help
    Binding("shortcuts", ("Ctrl+F1",), "Keyboard shortcuts (this list)"),
]))
