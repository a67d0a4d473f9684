"""Undo commands: every document change is a QUndoCommand holding (patch, inverse patch).

A command is built from the *after* values (computed by the pure functions of ``core.curves.edits``); the
*before* values are read from the document when the command is created, so redo installs after and
undo installs before, exactly. Commands with the same ``merge_id`` pushed in a row (a slider drag,
typing in a spin box) merge into one undo step.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any, Callable, Mapping

from PySide6.QtGui import QUndoCommand, QUndoStack

from animeditor.core.channel_flags import locked_message, skip_locked
from animeditor.core.document import Document, Patch


class PatchCommand(QUndoCommand):
    """Install ``patch`` on redo, the values it replaced on undo."""

    def __init__(self, document: Document, patch: Mapping[tuple[str, str], Any], text: str,
                 merge_id: int = -1) -> None:
        super().__init__(text)
        self.document = document
        self.after: Patch = dict(patch)
        self.before: Patch = {k: _current(document, k) for k in self.after}
        self._merge_id = merge_id
        self._folder = _folder(document)

    def redo(self) -> None:
        # The inverse the document returns also restores the order of added/removed items.
        self.before = self.document.apply_patch(self._rebased(self.after))

    def undo(self) -> None:
        self.document.apply_patch(self._rebased(self.before))

    def _rebased(self, patch: Patch) -> Patch:
        """``patch`` with its relative asset paths made relative to the project's folder of now.

        Save As into another folder rebases the document's asset paths (``io.project.save``); the
        assets this command holds were relative to the folder of when it was made, and must name the
        same files after an undo or redo."""
        folder = _folder(self.document)
        if folder == self._folder or self._folder is None:
            self._folder = folder
            return patch
        old, self._folder = self._folder, folder
        for side in (self.after, self.before):
            for key, value in side.items():
                if key[0] == "assets" and value is not None and not Path(value.path).is_absolute():
                    side[key] = replace(value, path=self.document.asset_path_for(old / value.path))
        return self.after if patch is self.after else self.before

    def id(self) -> int:  # noqa: A003 - Qt override
        return self._merge_id

    def mergeWith(self, other: QUndoCommand) -> bool:  # noqa: N802 - Qt override
        if not isinstance(other, PatchCommand) or other.id() != self.id() or self.id() == -1:
            return False
        if set(other.after) != set(self.after):
            return False
        self.after = dict(other.after)
        return True


def _folder(document: Document) -> Path | None:
    return document.path.parent if document.path is not None else None


def _current(document: Document, key: tuple[str, str]) -> Any:
    collection, name = key
    if collection == "settings":
        return getattr(document, name)
    return getattr(document, collection).get(name)


# Told "Ball · Location Z is locked" when push_patch leaves locked channels out (the main window's status bar).
locked_channel_listeners: list[Callable[[str], None]] = []


# Told what an action did ("Pasted 6 keys on Ball · Location X"): callbacks ``(undo_stack, text)``; the
# main window shows the text in its status bar when the stack is its own.
status_listeners: list[Callable[[QUndoStack, str], None]] = []


def tell(stack: QUndoStack, text: str) -> None:
    """Say ``text`` to the window editing with ``stack`` (its status bar)."""
    for listener in list(status_listeners):
        try:
            listener(stack, text)
        except RuntimeError:  # its window was closed (the Qt object is gone)
            status_listeners.remove(listener)


class SelectingCommand(PatchCommand):
    """A :class:`PatchCommand` that also puts the key selection back: undo selects ``keys_before``
    (those that exist again), redo selects ``keys_after`` (a delete: none)."""

    def __init__(self, document: Document, patch, text: str, selection, keys_before, keys_after=(),
                 merge_id: int = -1) -> None:
        super().__init__(document, patch, text, merge_id)
        self.selection = selection
        self.keys_before = list(keys_before)
        self.keys_after = list(keys_after)

    def _select(self, keys) -> None:
        curves = self.document.curves
        try:
            self.selection.select_keys([(c, k) for c, k in keys if c in curves and k in curves[c].key_ids])
        except RuntimeError:  # the selection's window is gone
            pass

    def redo(self) -> None:
        super().redo()
        self._select(self.keys_after)

    def undo(self) -> None:
        super().undo()
        self._select(self.keys_before)


def drop_locked(document, patch: dict) -> tuple[dict, list]:
    """``patch`` without its changes to locked channels (``core.channel_flags.skip_locked``), and
    their keys; the listeners in :data:`locked_channel_listeners` are told which."""
    patch, skipped = skip_locked(document, patch)
    if skipped:
        message = locked_message(document, skipped)
        for listener in list(locked_channel_listeners):
            try:
                listener(message)
            except RuntimeError:  # its window was closed (the Qt object is gone)
                locked_channel_listeners.remove(listener)
    return patch, skipped


def push_patch(stack: QUndoStack, document: Document, patch: Mapping[tuple[str, str], Any], text: str,
               merge_id: int = -1, *, reselect: tuple | None = None) -> list[tuple[str, str]]:
    """Push one undoable change (nothing is pushed for an empty patch or one that changes nothing).

    Changes to the keys of locked channels (``core.channel_flags.skip_locked``) are left out, the
    listeners in :data:`locked_channel_listeners` are told which, and their keys are returned.
    ``reselect=(selection, keys_before, keys_after)`` makes undo select ``keys_before`` again and
    redo select ``keys_after`` (:class:`SelectingCommand`)."""
    if not patch:
        return []
    patch, skipped = drop_locked(document, patch)
    if not patch:
        return skipped
    if reselect is not None:
        command = SelectingCommand(document, patch, text, *reselect, merge_id=merge_id)
    else:
        command = PatchCommand(document, patch, text, merge_id)
    if all(command.before.get(k) is v for k, v in command.after.items()):
        return skipped
    stack.push(command)
    return skipped


# merge ids for continuous edits (one undo step per gesture or per field)
MERGE_SLIDER = 1001
MERGE_SPINBOX = 1002
