"""The viewport's header: a compact strip over its top-left corner with the onion-skin toggle.

``OnionHeader`` holds a checkable "Onion" button (ghosts of the selected object at other times,
``render.onion``) and a "▾" settings menu: ghosts before and after, the step in frames, and "At
neighbouring keys" (ghosts at the object's keys instead of every ``step`` frames). It emits
``settings_changed(OnionSettings)``; the viewport draws accordingly (view state: neither saved in
the document nor undoable).

The choices are remembered across launches in the window's QSettings (``onion/...``, as the export
dialog keeps its own under ``export/``): :meth:`OnionHeader.bind_settings` restores them and
stores every change; the header binds to its window's ``settings`` when first shown, unless bound
already. A stored value that is unreadable or out of range is ignored (that setting's default).
"""

from __future__ import annotations

from dataclasses import fields, replace

from PySide6.QtCore import QSettings, Signal
from PySide6.QtWidgets import (QFormLayout, QHBoxLayout, QMenu, QSpinBox, QToolButton, QWidget, QWidgetAction)

from animeditor.render.onion import OnionSettings

SETTINGS_GROUP = "onion/"   # QSettings keys: onion/enabled, onion/before, ... (OnionSettings' fields)


def _as_bool(value) -> bool:
    if isinstance(value, str):   # ini files give strings back
        if value.lower() in ("true", "1"):
            return True
        if value.lower() in ("false", "0"):
            return False
        raise ValueError(value)
    return bool(value)


def _as_int(value) -> int:
    number = float(value)
    if number != int(number):
        raise ValueError(value)
    return int(number)


_READERS = {"enabled": _as_bool, "before": _as_int, "after": _as_int, "step": _as_int, "mode": str,
            "opacity": float}


def load_onion_settings(stored: QSettings) -> OnionSettings:
    """The onion-skin settings kept in ``stored``; each missing, unreadable or out-of-range value
    is that field's default."""
    settings = OnionSettings()
    for field in fields(OnionSettings):
        value = stored.value(SETTINGS_GROUP + field.name)
        if value is None:
            continue
        try:
            settings = replace(settings, **{field.name: _READERS[field.name](value)})
        except (TypeError, ValueError):
            continue   # a hand-edited or older value: keep the default
    return settings


def store_onion_settings(stored: QSettings, settings: OnionSettings) -> None:
    """Keep ``settings`` in ``stored`` for the next launch."""
    for field in fields(OnionSettings):
        stored.setValue(SETTINGS_GROUP + field.name, getattr(settings, field.name))


class OnionHeader(QWidget):
    """The onion-skin toggle and its settings; ``settings`` is the current OnionSettings."""

    settings_changed = Signal(object)

    def __init__(self, parent: QWidget | None = None, settings: OnionSettings | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("viewport_header")
        self.settings = settings or OnionSettings()
        self._stored: QSettings | None = None   # where the choices are remembered (bind_settings)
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
            if self._stored is not None:
                store_onion_settings(self._stored, settings)
            self.settings_changed.emit(settings)

    def bind_settings(self, stored: QSettings) -> None:
        """Show the choices remembered in ``stored`` (emitting ``settings_changed`` if they differ)
        and remember every later change there."""
        self._stored = None   # restoring is not a change to store back
        self.set_settings(load_onion_settings(stored))
        self._stored = stored

    def showEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().showEvent(event)
        if self._stored is None:   # the window's QSettings, as the export dialog finds them
            stored = getattr(self.window(), "settings", None)
            if isinstance(stored, QSettings):
                self.bind_settings(stored)

    def set_settings(self, settings: OnionSettings) -> None:
        """Show ``settings`` (and emit ``settings_changed`` if they differ)."""
        self.toggle.setChecked(settings.enabled)
        self.before.setValue(settings.before)
        self.after.setValue(settings.after)
        self.step.setValue(settings.step)
        self.keys_mode.setChecked(settings.mode == "keys")
        self._change(opacity=settings.opacity)
        self.adjustSize()


__all__ = ["OnionHeader", "SETTINGS_GROUP", "load_onion_settings", "store_onion_settings"]
