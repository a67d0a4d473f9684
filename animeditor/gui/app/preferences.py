"""Edit ▸ Preferences: settings of the editor (not of a project), kept in QSettings."""

from __future__ import annotations

from dataclasses import dataclass

from PySide6.QtCore import QSettings
from PySide6.QtWidgets import (QCheckBox, QComboBox, QDialog, QDialogButtonBox, QFormLayout, QSpinBox,
                               QVBoxLayout, QWidget)

from animeditor.gui.app.autosave import DEFAULT_INTERVAL_S


# The "While playing" choice: value (gui.viewport's FAST_PLAYBACK_MODES) -> label.
FAST_PLAYBACK_CHOICES = {"auto": "MSAA off, half resolution on software GL",
                         "on": "MSAA off, half resolution",
                         "off": "Full quality"}


@dataclass(frozen=True, slots=True)
class Preferences:
    """``autosave_interval_s`` 0 means autosave is off; ``auto_key_only_animated``: auto-key inserts
    keys only on properties that already have keys (Blender's "Only Insert Available");
    ``fast_playback``: while playing, the viewport draws without MSAA at half resolution (full quality
    again when playback stops): ``"auto"`` on software GL (llvmpipe), ``"on"``, ``"off"``."""

    autosave_interval_s: float = DEFAULT_INTERVAL_S
    loop_playback: bool = True
    auto_key_only_animated: bool = False
    fast_playback: str = "auto"

    def apply_to(self, context) -> None:
        """Put the settings an editing action reads into the editor context (``EditorContext``)."""
        context.auto_key_only_animated = bool(self.auto_key_only_animated)
        context.fast_playback = self.fast_playback

    @staticmethod
    def load(settings: QSettings) -> "Preferences":
        def number(key: str, default: float) -> float:
            try:
                value = float(settings.value(key, default))
            except (TypeError, ValueError):
                return default  # a hand-edited settings file should not stop the editor
            return value if value >= 0 else default

        def flag(key: str, default: bool) -> bool:
            value = settings.value(key, default)
            return value not in (False, "false", "0", 0, None)

        def choice(key: str, default: str) -> str:
            value = settings.value(key, default)
            return value if value in FAST_PLAYBACK_CHOICES else default

        return Preferences(autosave_interval_s=number("autosave/interval_s", DEFAULT_INTERVAL_S),
                           loop_playback=flag("playback/loop", True),
                           auto_key_only_animated=flag("keying/auto_key_only_animated", False),
                           fast_playback=choice("playback/fast_playback", "auto"))

    def store(self, settings: QSettings) -> None:
        settings.setValue("autosave/interval_s", float(self.autosave_interval_s))
        settings.setValue("playback/loop", bool(self.loop_playback))
        settings.setValue("keying/auto_key_only_animated", bool(self.auto_key_only_animated))
        settings.setValue("playback/fast_playback", self.fast_playback)


class PreferencesDialog(QDialog):
    """Autosave on/off and its interval in minutes; loop playback by default; auto-key only on
    animated channels; the viewport's quality while playing."""

    def __init__(self, prefs: Preferences, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Preferences")
        self.autosave_enabled = QCheckBox("Autosave to a recovery file")
        self.autosave_enabled.setChecked(prefs.autosave_interval_s > 0)
        self.autosave_minutes = QSpinBox()
        self.autosave_minutes.setRange(1, 120)
        self.autosave_minutes.setSuffix(" min")
        minutes = prefs.autosave_interval_s / 60.0 if prefs.autosave_interval_s > 0 else DEFAULT_INTERVAL_S / 60.0
        self.autosave_minutes.setValue(max(1, round(minutes)))
        self.autosave_minutes.setEnabled(self.autosave_enabled.isChecked())
        self.autosave_enabled.toggled.connect(self.autosave_minutes.setEnabled)
        self.loop_playback = QCheckBox("Loop playback")
        self.loop_playback.setChecked(prefs.loop_playback)
        form = QFormLayout()
        form.addRow(self.autosave_enabled)
        form.addRow("Autosave every", self.autosave_minutes)
        form.addRow(self.loop_playback)
        self.auto_key_only_animated = QCheckBox("Auto-key only on animated channels")
        self.auto_key_only_animated.setObjectName("auto_key_only_animated")
        self.auto_key_only_animated.setToolTip("With auto-key on, an edit keys a property only if it already has "
                                               "keys (Blender's 'Only Insert Available'); others just change")
        self.auto_key_only_animated.setChecked(prefs.auto_key_only_animated)
        form.addRow(self.auto_key_only_animated)
        self.fast_playback = QComboBox()
        self.fast_playback.setObjectName("fast_playback")
        for value, label in FAST_PLAYBACK_CHOICES.items():
            self.fast_playback.addItem(label, value)
        self.fast_playback.setCurrentIndex(max(0, self.fast_playback.findData(prefs.fast_playback)))
        self.fast_playback.setToolTip("While playing, the viewport can draw without multisampling at half "
                                      "resolution to hold the frame rate; when playback stops it draws at full "
                                      "quality again. Software OpenGL (llvmpipe) needs it most")
        form.addRow("While playing", self.fast_playback)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addLayout(form)
        layout.addWidget(buttons)

    def preferences(self) -> Preferences:
        interval = self.autosave_minutes.value() * 60.0 if self.autosave_enabled.isChecked() else 0.0
        return Preferences(autosave_interval_s=interval, loop_playback=self.loop_playback.isChecked(),
                           auto_key_only_animated=self.auto_key_only_animated.isChecked(),
                           fast_playback=self.fast_playback.currentData())
