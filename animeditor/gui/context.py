"""EditorContext: what an editing action works on, as one typed object.

The document being edited, its undo stack, the selection and the key clipboard travel together
through every action (``gui.keys.actions``, ``gui.object_commands``, the Euler filter, the key
menus) and into every view. The main window owns one and swaps its document on New/Open/recovery;
a view built on its own (a test, a benchmark) makes its own. The key clipboard (what
``gui.keys.clipboard.copy_selected_keys`` made) is one per process, like Blender's keyframe copy
buffer: every context reads and replaces the same one.
Key bindings proper are ``gui.keymap`` tables (one per editor). ``key_bindings`` is the older home for per-editor key-binding tables (editor name -> table of command ->
key sequence): ``"clips"`` (``gui.clips.commands.BINDINGS``: the action list's F2 and Shift+D, the
clip editor's I over the influence field, Animation ▸ Cross-fade to…) is registered by its views
and read by them and the menus. Other keys are the shortcuts of the window's menu actions
(``gui.app.menus``: I, Shift+E Add Bone, Ctrl+P Bind, Alt+W Weight View...) and of each panel's own
actions; Help ▸ Keyboard Shortcuts lists them all, read from the actions.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from PySide6.QtGui import QUndoStack

    from animeditor.core.document import Document
    from animeditor.gui.keys.clipboard import KeyClipboard
    from animeditor.gui.selection import Selection


class EditorContext:
    """``EditorContext(document, undo_stack, selection)``; ``set_document`` swaps the document."""

    __slots__ = ("document", "undo_stack", "selection", "key_bindings", "auto_key", "auto_key_only_animated",
                 "pending_values", "fast_playback")
    _clipboard: "KeyClipboard | None" = None  # the process's (see the module docstring)

    def __init__(self, document: "Document", undo_stack: "QUndoStack", selection: "Selection") -> None:
        self.document = document
        self.undo_stack = undo_stack
        self.selection = selection
        self.key_bindings: dict[str, Any] = {}
        # Auto-key (the transport bar's record toggle; off by default, as in Blender): on, an edit to a
        # property keys that property at the playhead; ``auto_key_only_animated`` (a preference) limits
        # that to properties that already have keys.
        self.auto_key = False
        self.auto_key_only_animated = False
        # Edits to animated properties with auto-key off, shown but not keyed until the frame changes
        # (a ``gui.fields.pending.PendingValues``, made by ``gui.fields.pending.pending_of``).
        self.pending_values = None
        # While playing, the viewport draws without MSAA at half size: "auto" (on software GL), "on",
        # "off" (a preference; read by gui.viewport at every paint).
        self.fast_playback = "auto"

    @property
    def clipboard(self) -> "KeyClipboard | None":
        """The keys last copied in this process (None before the first copy)."""
        return EditorContext._clipboard

    @clipboard.setter
    def clipboard(self, contents: "KeyClipboard | None") -> None:
        EditorContext._clipboard = contents

    def set_document(self, document: "Document") -> None:
        """Work on ``document`` from now on (the caller clears the undo stack and the selection)."""
        self.document = document

    def __repr__(self) -> str:
        return f"EditorContext({self.document!r}, {self.undo_stack!r}, {self.selection!r})"


class ContextView:
    """A view that works on an :class:`EditorContext`: ``document``, ``undo_stack`` and ``selection``
    are read through ``editor_context``, so a document swapped on New/Open is the one the view sees.

    Mixed in before the Qt base class (``class Outliner(ContextView, QWidget)``); the view sets
    ``self.editor_context`` first thing in ``__init__``.
    """

    editor_context: EditorContext

    @property
    def document(self) -> "Document":
        """The context's document (the window swaps it on New/Open)."""
        return self.editor_context.document

    @property
    def undo_stack(self) -> "QUndoStack":
        return self.editor_context.undo_stack

    @property
    def selection(self) -> "Selection":
        return self.editor_context.selection


__all__ = ["ContextView", "EditorContext"]
