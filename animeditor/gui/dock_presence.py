"""Whether a widget is really in front of the user, dock tabs included.

A QDockWidget tabbed behind another dock's tab stays ``isVisible()``; only its ``visibilityChanged``
says that its tab went to the back. Panels that skip work while hidden (or tell other views what
they show) ask a :class:`DockPresence` instead of ``isVisible()``.
"""

from __future__ import annotations

from typing import Callable

from PySide6.QtCore import QObject
from PySide6.QtWidgets import QDockWidget, QWidget


class DockPresence(QObject):
    """Tracks ``widget``'s presence; call :meth:`widget_shown` from its showEvent (it finds the dock
    then) and :meth:`widget_hidden` from its hideEvent. ``on_change()`` runs when presence may
    have changed."""

    def __init__(self, widget: QWidget, on_change: Callable[[], None]) -> None:
        super().__init__(widget)
        self._widget = widget
        self._on_change = on_change
        self._dock: QDockWidget | None = None
        self._dock_shown = True

    @property
    def shown(self) -> bool:
        return self._widget.isVisible() and (self._dock is None or self._dock_shown)

    def widget_shown(self) -> None:
        dock = self._widget.parentWidget()
        while dock is not None and not isinstance(dock, QDockWidget):
            dock = dock.parentWidget()
        if dock is not None and dock is not self._dock:
            self._dock = dock
            self._dock_shown = not dock.visibleRegion().isEmpty()
            dock.visibilityChanged.connect(self._on_dock_visibility_changed)
        self._on_change()

    def widget_hidden(self) -> None:
        self._on_change()

    def _on_dock_visibility_changed(self, visible: bool) -> None:
        self._dock_shown = bool(visible)
        self._on_change()


__all__ = ["DockPresence"]
