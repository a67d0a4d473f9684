"""The viewport's header: a compact strip over its top-left corner with the onion-skin toggle.

``OnionHeader`` holds a checkable "Onion" button (ghosts of the selected object at other times,
``render.onion``) and a "▾" settings menu: ghosts before and after, the step in frames, and "At
neighbouring keys" (ghosts at the object's keys instead of every ``step`` frames). It emits
``settings_changed(OnionSettings)``; the viewport draws accordingly (view state: neither saved in
the document nor undoable).
"""

from __future__ import annotations

from dataclasses import replace

from PySide6.QtCore import Signal
from PySide6.QtWidgets import (QFormLayout, QHBoxLayout, QMenu, QSpinBox, QToolButton, QWidget, QWidgetAction)

from animeditor.render.onion import OnionSettings


class OnionHeader(QWidget):
    """The onion-skin toggle and its settings; ``settings`` is the current OnionSettings."""

    settings_changed = Signal(object)

    def __init__(self, parent: QWidget | None = None, settings: OnionSettings | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("viewport_header")
        self.settings = settings or OnionSettings()
        row = QHBoxLayout(self)
        row.setContentsMargins(4, 4, 4, 4)
        row.setSpacing(2)
        self.toggle = QToolButton(self)
        self.toggle.setObjectName("onion_toggle")
        self.toggle.setText("Onion")
        self.toggle.setCheckable(True)
        self.toggle.setChecked(self.settings.enabled)
        self.toggle.setToolTip("Onion skinning: ghosts of the selected object at earlier (red) and later "
                               "(green) times, fading with distance")
        self.toggle.toggled.connect(lambda on: self._change(enabled=bool(on)))
        row.addWidget(self.toggle)
        self.more = QToolButton(self)
        self.more.setObjectName("onion_settings")
        self.more.setText("▾")
        self.more.setToolTip("Onion-skin settings: ghosts before and after, step, at neighbouring keys")
        self.more.setPopupMode(QToolButton.ToolButtonPopupMode.InstantPopup)
        self.menu = QMenu(self.more)
        form_widget = QWidget(self.menu)
        form = QFormLayout(form_widget)
        form.setContentsMargins(8, 6, 8, 6)
        self.before = self._spin("onion_before", 0, 32, self.settings.before, "before")
        self.after = self._spin("onion_after", 0, 32, self.settings.after, "after")
        self.step = self._spin("onion_step", 1, 100, self.settings.step, "step")
        form.addRow("Before", self.before)
        form.addRow("After", self.after)
        form.addRow("Step (frames)", self.step)
        action = QWidgetAction(self.menu)
        action.setDefaultWidget(form_widget)
        self.menu.addAction(action)
        self.keys_mode = self.menu.addAction("At neighbouring keys")
        self.keys_mode.setObjectName("onion_keys_mode")
        self.keys_mode.setCheckable(True)
        self.keys_mode.setChecked(self.settings.mode == "keys")
        self.keys_mode.toggled.connect(lambda on: self._change(mode="keys" if on else "frames"))
        self.more.setMenu(self.menu)
        row.addWidget(self.more)
        self.setAutoFillBackground(False)
        self.setStyleSheet("QToolButton#onion_toggle:checked { background: #3d6fb0; color: white; "
                           "border: 1px solid #6f9ad6; border-radius: 3px; padding: 1px 6px; }")
        self.adjustSize()

    def _spin(self, name: str, low: int, high: int, value: int, field: str) -> QSpinBox:
        spin = QSpinBox()
        spin.setObjectName(name)
        spin.setRange(low, high)
        spin.setValue(value)
        spin.valueChanged.connect(lambda v: self._change(**{field: int(v)}))
        return spin

    def _change(self, **changes) -> None:
        settings = replace(self.settings, **changes)
        if settings != self.settings:
            self.settings = settings
            self.settings_changed.emit(settings)

    def set_settings(self, settings: OnionSettings) -> None:
        """Show ``settings`` (and emit ``settings_changed`` if they differ)."""
        self.toggle.setChecked(settings.enabled)
        self.before.setValue(settings.before)
        self.after.setValue(settings.after)
        self.step.setValue(settings.step)
        self.keys_mode.setChecked(settings.mode == "keys")
        self._change(opacity=settings.opacity)


__all__ = ["OnionHeader"]
