"""The one key-transform engine of the dope sheet and the curve editor: a drag, G (grab) or S (scale).

A :class:`KeyTransform` moves or scales a fixed set of keys from the curves as they were when it
started (so it never accumulates error): each mouse step asks the editor's *conversion* for the
``core.curves.retime`` edit the mouse position means (a ``Move`` by Δtime / Δvalue, or a ``Scale``
by a factor), and asks the editor to *show* the preview; the document is untouched until
:meth:`KeyTransform.commit`, which applies the edit with ``core.curves.retime`` to the original
curves and pushes ONE undo command. :meth:`~KeyTransform.cancel` (Esc, the right button) leaves
the document as it was; :meth:`~KeyTransform.abandon_if_stale` cancels a transform whose curves
changed under it (an undo, a script), since its preview no longer matches the document.

This is the shape of Blender's shared transform system with a per-editor conversion step
(``editors/transform/transform_convert_graph.cc``, ``..._action.cc``): the editors differ only in
their :class:`Conversion`, which maps pixels to edits and draws the preview (the dope sheet draws
key diamonds where :meth:`~KeyTransform.map_frames` puts them; the curve editor draws the patched
curves of :meth:`~KeyTransform.preview`, computed by its fast windowed previewer).
"""

from __future__ import annotations

from typing import Callable, Mapping, Protocol

import numpy as np
from PySide6.QtCore import Qt

from animeditor.core.curves import retime
from animeditor.core.curves.curve import Curve
from animeditor.gui.commands import push_patch

MOVE, SCALE = "move", "scale"
_CONFIRM_KEYS = (Qt.Key.Key_Return, Qt.Key.Key_Enter)

Previewer = Callable[[Mapping[str, Curve], Mapping[str, list[str]], retime.Retime], dict[str, Curve]]


class Conversion(Protocol):
    """What an editor supplies to a :class:`KeyTransform`."""

    def edit_for(self, transform: "KeyTransform", pos, modifiers) -> retime.Retime:
        """The edit the mouse at ``pos`` (editor coordinates; the transform started at
        ``transform.start_pos``) means, with these keyboard modifiers."""

    def show(self, transform: "KeyTransform") -> None:
        """Draw the transform's preview (``transform.running`` is False once it ended: draw none)."""


def curves_changed(document, originals: Mapping[str, Curve]) -> bool:
    """Whether any of these curves is no longer the document's (curves are immutable: identity)."""
    return any(document.curves.get(cid) is not curve for cid, curve in originals.items())


class KeyTransform:
    """One running move (``kind="move"``) or scale (``"scale"``) of ``keys`` (``{curve_id: [key_id]}``).

    ``modal`` transforms (G, S) follow the mouse with no button held and end with a click or Enter;
    the others (a drag) end when the button is released. ``previewer(originals, keys, edit)``
    computes the previewed curves (default ``core.curves.retime.retime``; a faster one only has to
    look the same)."""

    def __init__(self, document, stack, keys: Mapping[str, list[str]], kind: str, conversion: Conversion,
                 start_pos, *, modal: bool = False, previewer: Previewer | None = None) -> None:
        if kind not in (MOVE, SCALE):
            raise ValueError(f"kind must be {MOVE!r} or {SCALE!r}; got {kind!r}")
        self.document = document
        self.stack = stack
        self.keys = {cid: list(ids) for cid, ids in keys.items() if ids}
        self.originals = {cid: document.curves[cid] for cid in self.keys}
        self.kind = kind
        self.modal = modal
        self.conversion = conversion
        self.start_pos = start_pos
        self.edit: retime.Retime = retime.Move() if kind == MOVE else retime.Scale(document.time_s)
        self.running = True
        self._previewer = previewer or retime.retime
        self._preview: dict[str, Curve] | None = None

    # ----------------------------------------------------------------- steps
    def follow(self, pos, modifiers=Qt.KeyboardModifier.NoModifier) -> None:
        """Update to the edit the mouse at ``pos`` means, and show it."""
        if self.running:
            self.update(self.conversion.edit_for(self, pos, modifiers))

    def update(self, edit: retime.Retime) -> None:
        """Preview ``edit`` (a ``retime.Move`` or ``retime.Scale`` of the original keys)."""
        if not self.running:
            return
        self.edit = edit
        self._preview = None
        self.conversion.show(self)

    def preview(self) -> dict[str, Curve]:
        """The transformed curves as the preview draws them (the originals while the edit is none)."""
        if self._preview is None:
            if self.edit.is_identity:
                self._preview = dict(self.originals)
            else:
                self._preview = {**self.originals, **self._previewer(self.originals, self.keys, self.edit)}
        return self._preview

    def map_frames(self, frames: np.ndarray) -> np.ndarray:
        """Where the transformed keys at ``frames`` go (frames; collisions not resolved)."""
        fps = self.document.fps
        return self.edit.map_times(np.asarray(frames) / fps) * fps

    @property
    def shift_frames(self) -> float | None:
        """The time shift in frames when the edit is a plain move, else None."""
        return self.edit.dt_s * self.document.fps if isinstance(self.edit, retime.Move) else None

    def describe(self) -> str:
        """A line for the editor's hint: ``Move: +2 frames``, ``Scale: ×1.500 about frame 10``."""
        if isinstance(self.edit, retime.Move):
            frames = round(self.edit.dt_s * self.document.fps, 6)
            return f"Move: {frames:+.0f} frames" if frames == round(frames) else f"Move: {frames:+.2f} frames"
        return f"Scale: ×{self.edit.factor:.3f} about frame {self.edit.pivot_s * self.document.fps:g}"

    # ----------------------------------------------------------------- ends
    def commit(self) -> bool:
        """End by applying the edit: ONE undo command (none for an edit that changes nothing).
        True if something was pushed."""
        if not self.running:
            return False
        self._end()
        patch = {("curves", cid): c for cid, c in retime.retime(self.originals, self.keys, self.edit).items()}
        before = self.stack.count()
        push_patch(self.stack, self.document, patch, "Move Keys" if self.kind == MOVE else "Scale Keys")
        return self.stack.count() != before

    def cancel(self) -> None:
        """End leaving the document as it was."""
        if self.running:
            self._end()

    def is_stale(self) -> bool:
        """Whether the document's curves changed under the transform."""
        return curves_changed(self.document, self.originals)

    def abandon_if_stale(self) -> bool:
        """Cancel if the document changed under the transform; True if it did."""
        if self.running and self.is_stale():
            self.cancel()
            return True
        return False

    def _end(self) -> None:
        self.running = False
        self._preview = None
        self.conversion.show(self)

    # ----------------------------------------------------------------- the shared modal keys and buttons
    def key_press(self, key) -> bool:
        """Esc cancels; Enter/Return confirms a modal transform. True if the key was used."""
        if key == Qt.Key.Key_Escape:
            self.cancel()
            return True
        if self.modal and key in _CONFIRM_KEYS:
            self.commit()
            return True
        return False

    def button_press(self, button) -> bool:
        """A mouse button pressed while running: a modal transform commits on the left button and
        cancels on any other; a drag cancels on the right button. True if the press was used."""
        if self.modal:
            self.commit() if button == Qt.MouseButton.LeftButton else self.cancel()
            return True
        if button == Qt.MouseButton.RightButton:
            self.cancel()
            return True
        return False


__all__ = ["Conversion", "KeyTransform", "MOVE", "SCALE", "curves_changed"]
