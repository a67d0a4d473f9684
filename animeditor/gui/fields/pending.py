"""Pending values: edits to animated properties made with auto-key off, shown but not keyed.

As in Blender, changing an animated property without auto-key changes what the editor shows (the
field, in orange, and the viewport) until the frame changes; ``I`` keys the shown value. One
:class:`PendingValues` per window (``EditorContext.pending_values``, made by :func:`pending_of`)
holds ``{target path: value}`` stamped with the document, its revision and the time they were made
at; once any of the three differs the values are stale and dropped (the frame changed, or the
document did: an undo, another edit).

Display only: evaluation sees the values only inside :func:`displayed` (the viewport wraps its
``evaluate`` in it), through a pose modifier registered here, so sampling, exports and renders
never see an unkeyed edit.
"""

from __future__ import annotations

import contextlib
from typing import Iterator

import numpy as np

from animeditor.core.curves.edits import TIME_EPSILON_S
from animeditor.core.document import Document
from animeditor.core.pose_modifiers import register_pose_modifier
from animeditor.core.signals import Signal
from animeditor.core.skeleton.edits import owner_value
from animeditor.core.target import parse_target
from animeditor.gui.context import EditorContext


class PendingValues:
    """``{target: value}`` for one document at one revision and time (see the module docstring)."""

    changed = Signal()   # values were set or dropped by a call (not when they go stale on their own)

    def __init__(self) -> None:
        self._document: Document | None = None
        self._stamp: tuple[int, float] | None = None
        self._values: dict[str, float] = {}
        self.version = 0   # bumped on every change (views key their caches on it)

    def _fresh(self, document: Document) -> bool:
        if self._document is not document or self._stamp is None:
            return False
        revision, time_s = self._stamp
        return document.revision == revision and abs(document.time_s - time_s) <= TIME_EPSILON_S

    def values(self, document: Document) -> dict[str, float]:
        """The pending values of ``document`` now (empty once stale)."""
        if not self._values:
            return {}
        if not self._fresh(document):
            self._values = {}
            self._document = self._stamp = None
            self.version += 1
            return {}
        return dict(self._values)

    def get(self, document: Document, target: str) -> float | None:
        return self.values(document).get(target)

    def set(self, document: Document, target: str, value: float) -> None:
        """Show ``value`` for ``target`` until the frame or the document changes."""
        kept = self.values(document)
        kept[target] = float(value)
        self._values = kept
        self._document, self._stamp = document, (document.revision, document.time_s)
        self.version += 1
        self.changed.emit()

    def discard(self, document: Document, target: str) -> None:
        """Forget ``target``'s value (it was keyed); the others stay, stamped with the document now."""
        kept = self.values(document)
        kept.pop(target, None)
        self.restamp(document, kept)

    def restamp(self, document: Document, values: dict[str, float] | None = None) -> None:
        """Keep ``values`` (default: those pending) across a change the caller made itself."""
        self._values = dict(self._values if values is None else values)
        self._document, self._stamp = document, (document.revision, document.time_s)
        self.version += 1
        self.changed.emit()

    def clear(self) -> None:
        if self._values:
            self._values = {}
            self._document = self._stamp = None
            self.version += 1
            self.changed.emit()


def pending_of(ctx: EditorContext) -> PendingValues:
    """The window's pending values (made on first use)."""
    if ctx.pending_values is None:
        ctx.pending_values = PendingValues()
    return ctx.pending_values


# ----------------------------------------------------------------------------- display
_SHOWN: list[tuple[Document, dict[str, float]]] = []


@contextlib.contextmanager
def displayed(ctx: EditorContext, document: Document) -> Iterator[dict[str, float]]:
    """Inside, ``core.evaluate.evaluate(document, ...)`` at the document's time shows the pending
    values (yields them; empty: evaluation is untouched)."""
    pending = ctx.pending_values
    values = pending.values(document) if pending is not None else {}
    if not values:
        yield values
        return
    _SHOWN.append((document, values))
    try:
        yield values
    finally:
        _SHOWN.remove((document, values))


def _write(document: Document, values, target: str, value: float) -> None:
    try:
        t = parse_target(target)
        owner = values[t.owner]
        index = owner_value(document, t.owner).component_index(t.property, t.component)
        owner[t.property][index] = value
    except (KeyError, ValueError, IndexError):
        pass   # a target that names nothing evaluated (deleted meanwhile): nothing to show


@register_pose_modifier
def apply_pending_values(document, time_s: float, values) -> None:
    """The pose modifier: the pending values of a document being displayed, at its own time."""
    for shown_document, pending in _SHOWN:
        if shown_document is document and abs(time_s - document.time_s) <= TIME_EPSILON_S:
            for target, value in pending.items():
                if np.isfinite(value):
                    _write(document, values, target, value)


apply_pending_values.may_act = lambda document: any(shown is document and pending for shown, pending in _SHOWN)


__all__ = ["PendingValues", "apply_pending_values", "displayed", "pending_of"]
