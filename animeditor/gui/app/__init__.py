"""The editor's application: main window, menus, file actions, autosave, preferences.

``launch`` (the QApplication, its GL format and theme), ``main_window`` (docks, the editor context:
the one Document, the undo stack, the selection; the undo history dock), ``key_router`` (keys go to
the editor under the mouse, Blender's rule), ``bindings`` (the window's key-binding table: the keys
that work over every editor), ``rebuilt_view`` (a docked view built anew on a
document swap), ``window`` (EditorWindow: what the helpers below use of the main window, so they
need not import it), ``menus`` (File, Edit, View, Key, Playback, Help), ``file_actions`` (New, Open,
Save, Import, the unsaved-changes prompt), ``autosave`` (recovery files), ``crash_guard`` (the
exception hooks the launch installs: an error in a slot writes the recovery file and is shown, the
editor keeps running), ``preferences``, ``export_dialog`` / ``gltf_actions`` / ``background_task``
(exports on a worker thread), ``shortcuts_help`` (Help ▸ Keyboard Shortcuts, generated from every
editor's ``gui.keymap`` table). Playback and the transport bar
are ``gui.transport``'s.

May import: every other gui package, render, io and core. Imported by: the cli (to open the editor).
"""
