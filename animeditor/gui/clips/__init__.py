"""Actions and clip layers in the editor: the action list and the clip track editor.

Modules: ``commands`` (every action and strip edit as one undo step, on ``core.actions.edits``, and
the package's key-binding table), ``action_list`` (the project's actions: make one active on the
selected object in one click, new, duplicate, rename, delete, unlink, push down), ``strip_canvas``
(strips as bars along time per object, dragged to move, trim, repeat and blend), ``clip_editor``
(the dock: the canvas, its tool bar and the selected strip's fields), ``cross_fade`` (the
"Cross-fade to…" dialog).

May import: ``gui``'s top level, ``gui.keys``, the core. Imported by ``gui.app``. Independent of the
other editors.
"""
