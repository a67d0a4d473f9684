"""The one key-transform engine of the dope sheet and the curve editor: a drag, G (grab) or S (scale).

A :class:`KeyTransform` moves or scales a fixed set of keys from the curves as they were when it
started (so it never accumulates error): each mouse step asks the editor's *conversion* for the
``core.curves.retime`` edit the mouse position means (a ``Move`` by Δtime / Δvalue, or a ``Scale``
by a factor), and asks the editor to *show* the preview; the document is untouched until
:meth:`KeyTransform.commit`, which applies the edit with ``core.curves.retime`` to the original
curves and pushes ONE undo command. :meth:`~KeyTransform.cancel` (Esc, the right button) leaves
the document as it was; :meth:`~KeyTransform.abandon_if_stale` cancels a transform whose curves
changed under it (an undo, a script), since its preview no longer matches the document.

Modal transforms of an editor that opts in (``typed_input=True``) also take Blender's modal keys
(:class:`ModalInput`): ``X`` / ``Y`` constrain to the time or the value axis (pressing the same
one again frees it), digits, ``.``, ``-`` and Backspace type an exact amount (``G Y 0.5 Enter``;
free, Tab goes from the time to the value component: ``G 10 Tab 0.5``), and
each key re-asks the conversion for the edit at the last mouse position, so the preview follows.
Besides ``move`` and ``scale`` there is a third kind, ``rotate`` (the curve editor's R), whose edit
is any object with ``is_identity``, ``map_times`` and ``apply(curve, key_ids, curve_id)``.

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

MOVE, SCALE, ROTATE = "move", "scale", "rotate"
KINDS = (MOVE, SCALE, ROTATE)
_CONFIRM_KEYS = (Qt.Key.Key_Return, Qt.Key.Key_Enter)
_LABELS = {MOVE: "Move Keys", SCALE: "Scale Keys", ROTATE: "Rotate Handles"}
_DIGITS = {getattr(Qt.Key, f"Key_{d}"): str(d) for d in range(10)}


class ModalInput:
    """The modal keys of a G / S / R (Blender's numeric input and axis constraints).

    ``axis`` is None (free), ``"x"`` (time only) or ``"y"`` (value only). Typed amounts: while free,
    two components (time, value) with Tab going from one to the other (``G 10 Tab 0.5``); with an
    axis, one. ``text`` is the active component's text; :meth:`value` the first component (what a
    constrained move, a uniform scale or a rotation uses), :meth:`pair` both (None: not typed)."""

    def __init__(self) -> None:
        self.axis: str | None = None
        self._texts = ["", ""]
        self.component = 0

    @property
    def text(self) -> str:
        return self._texts[self.component]

    @text.setter
    def text(self, value: str) -> None:
        self._texts[self.component] = value

    def key(self, key) -> bool:
        """Take a key; True if it was one of the modal keys (and so changed the input)."""
        if key in (Qt.Key.Key_X, Qt.Key.Key_Y):
            axis = "x" if key == Qt.Key.Key_X else "y"
            self.axis = None if self.axis == axis else axis
            self.component = 0   # what was typed applies to the constrained axis
            self._texts[1] = ""
        elif key in (Qt.Key.Key_Tab, Qt.Key.Key_Backtab):
            if self.axis is not None:
                return True      # one component only: nothing to go to
            self.component = 1 - self.component
        elif key in _DIGITS:
            self.text += _DIGITS[key]
        elif key in (Qt.Key.Key_Period, Qt.Key.Key_Comma):
            if "." not in self.text:
                self.text += "."
        elif key == Qt.Key.Key_Minus:  # toggles the sign, wherever it is pressed (as Blender)
            self.text = self.text[1:] if self.text.startswith("-") else "-" + self.text
        elif key == Qt.Key.Key_Backspace:
            self.text = self.text[:-1]
        else:
            return False
        return True

    @staticmethod
    def _number(text: str) -> float | None:
        try:
            return float(text)
        except ValueError:
            return None

    def value(self) -> float | None:
        """The first component's typed amount (None while nothing or only ``-`` / ``.`` is typed)."""
        return self._number(self._texts[0])

    def pair(self) -> tuple[float | None, float | None]:
        """Both components' typed amounts (time, value); None for one not typed."""
        return self._number(self._texts[0]), self._number(self._texts[1])

    @property
    def typed(self) -> bool:
        return any(self._number(t) is not None for t in self._texts)

    def describe(self) -> str:
        """``"along value (Y) · typed 0.5"``: a suffix for a readout (empty when nothing is
        constrained or typed); while free with two components, ``typed 10, 0.5◂`` (◂: the active one)."""
        parts = []
        if self.axis:
            parts.append(f"along {'time' if self.axis == 'x' else 'value'} ({self.axis.upper()})")
            if self._texts[0]:
                parts.append(f"typed {self._texts[0]}")
        elif self.component == 1 or self._texts[1]:
            first, second = (t or "0" for t in self._texts)
            marks = ("◂", "") if self.component == 0 else ("", "◂")
            parts.append(f"typed {first}{marks[0]}, {second}{marks[1]} (Tab: the other)")
        elif self._texts[0]:
            parts.append(f"typed {self._texts[0]} (Tab: the value)")
        return " · ".join(parts)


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
    """One running move (``kind="move"``), scale (``"scale"``) or rotation of handles (``"rotate"``)
    of ``keys`` (``{curve_id: [key_id]}``).

    ``modal`` transforms (G, S, R) follow the mouse with no button held and end with a click or
    Enter; the others (a drag) end when the button is released. With ``typed_input`` a modal
    transform takes :class:`ModalInput`'s keys (``self.input``). ``previewer(originals, keys, edit)``
    computes the previewed curves (default ``core.curves.retime.retime``; a faster one only has to
    look the same)."""

    def __init__(self, document, stack, keys: Mapping[str, list[str]], kind: str, conversion: Conversion,
                 start_pos, *, modal: bool = False, previewer: Previewer | None = None,
                 typed_input: bool = False) -> None:
        if kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}; got {kind!r}")
        self.document = document
        self.stack = stack
        self.keys = {cid: list(ids) for cid, ids in keys.items() if ids}
        self.originals = {cid: document.curves[cid] for cid in self.keys}
        self.kind = kind
        self.modal = modal
        self.conversion = conversion
        self.start_pos = start_pos
        self.edit: retime.Retime = retime.Move() if kind == MOVE else retime.Scale(document.time_s)
        self.input = ModalInput() if typed_input else None
        self.last_pos = start_pos
        self.last_modifiers = Qt.KeyboardModifier.NoModifier
        self.running = True
        self._previewer = previewer or retime.retime
        self._preview: dict[str, Curve] | None = None

    # ----------------------------------------------------------------- steps
    def follow(self, pos, modifiers=Qt.KeyboardModifier.NoModifier) -> None:
        """Update to the edit the mouse at ``pos`` means, and show it."""
        if self.running:
            self.last_pos, self.last_modifiers = pos, modifiers
            self.update(self.conversion.edit_for(self, pos, modifiers))

    def refollow(self) -> None:
        """Re-ask the conversion for the edit at the last mouse position (after a modal key)."""
        self.follow(self.last_pos, self.last_modifiers)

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
        if hasattr(self.edit, "describe"):
            return self.edit.describe()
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
        push_patch(self.stack, self.document, patch, _LABELS[self.kind])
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
        """Esc cancels; Enter/Return confirms a modal transform; with typed input, the modal keys
        (X, Y, Tab, digits, ., -, Backspace) change the input and the preview. True if the key was used."""
        if key == Qt.Key.Key_Escape:
            self.cancel()
            return True
        if self.modal and key in _CONFIRM_KEYS:
            self.commit()
            return True
        if self.modal and self.input is not None and self.running and self.input.key(key):
            self.refollow()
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


__all__ = ["Conversion", "KINDS", "KeyTransform", "MOVE", "ModalInput", "ROTATE", "SCALE", "curves_changed"]
