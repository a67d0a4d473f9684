"""The editor: the only package that imports PySide6 and pyqtgraph.

Top level, shared by every editor: ``context`` (the EditorContext every action and view works on:
document, undo stack, selection, key clipboard), ``commands`` (undo commands holding patches),
``object_commands`` (undoable object edits), ``rotation_mode_command`` (changing a rotation mode converts the animation, keys kept), ``bone_commands`` (undoable armature and bone edits), ``selection`` (ephemeral selection), ``document_links``
(every view's connections to the document's signals), ``local_key`` and
``dock_presence`` (small Qt helpers). Subpackages, one per editor: ``app`` (window, menus, files,
playback), ``viewport``, ``dope_sheet``, ``curve_editor``, ``keys`` (what the two key editors
share), ``panels`` (outliner, properties), ``inspector`` (rotation inspector, interpolation lab).

May import: render, render.gl, io, core, Qt. Imported by: the cli (lazily, to open the editor).
"""
