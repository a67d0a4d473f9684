"""A docked view that is built anew on a document swap, with the same ``set_document`` as every view.

The dope sheet and the curve editor bind their document into their parts when they are built, so
the window does not switch them: it tells their :class:`RebuiltView` ``set_document`` like every
other view, and that replaces the widget in the dock with one built on the new document. A lazy
one (the curve editor) is built only when its dock tab is really in front: hidden behind another
tab, it would only cost start-up time and redraw work.
"""

from __future__ import annotations

from typing import Callable

from PySide6.QtWidgets import QDockWidget, QWidget


class RebuiltView:
    """``build()`` makes the view on the current document; :attr:`widget` is it (None until built)."""

    def __init__(self, dock: QDockWidget, build: Callable[[], QWidget], *, lazy: bool = False) -> None:
        self.dock = dock
        self._build = build
        self._lazy = lazy
        self.widget: QWidget | None = None
        if lazy:
            dock.setWidget(QWidget())
            dock.visibilityChanged.connect(self._on_visibility_changed)
        else:
            self.get()

    def get(self) -> QWidget:
        """The view, built now if it was not yet."""
        if self.widget is None:
            self.widget = self._build()
            self.dock.setWidget(self.widget)
        return self.widget

    def _in_front(self) -> bool:
        return not self.dock.visibleRegion().isEmpty()

    def _on_visibility_changed(self, visible: bool) -> None:
        if visible and self.widget is None and self._in_front():
            self.get()

    def set_document(self, _document) -> None:
        """Replace the view by one built on the new document (a lazy one: when next in front)."""
        old, self.widget = self.widget, None
        if self._lazy:
            self.dock.setWidget(QWidget())
            if self._in_front():
                self.get()
        else:
            self.get()
        if old is not None:
            old.deleteLater()


__all__ = ["RebuiltView"]
