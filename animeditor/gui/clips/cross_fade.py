"""Cross-fade to…: pick an action and a duration; the object fades from what it plays to it.

``core.actions.edits.cross_fade`` builds the two overlapping strips at the playhead (the active
action is pushed down first; the strip below lasts until the fade ends and blends out while the new
one blends in), one undo step. The dialog: the object, the action to fade to, the start frame
(the playhead) and the duration (0.5 s by default).
"""

from __future__ import annotations

from PySide6.QtWidgets import QComboBox, QDialog, QDialogButtonBox, QDoubleSpinBox, QFormLayout, QLabel, QWidget

from animeditor.core.actions.action import active_action_of
from animeditor.core.actions.strips import strips_of
from animeditor.gui.clips import commands
from animeditor.gui.context import EditorContext

DEFAULT_DURATION_S = 0.5


class CrossFadeDialog(QDialog):
    """The choices of a cross-fade for one object."""

    def __init__(self, ctx: EditorContext, object_id: str, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("cross_fade_dialog")
        doc = ctx.document
        obj = doc.objects[object_id]
        self.setWindowTitle(f"Cross-fade {obj.name} to…")
        strips = strips_of(obj)
        current = active_action_of(obj) or (strips[-1].action if strips else None)
        self.action = QComboBox()
        self.action.setObjectName("cross_fade_action")
        for aid, action in doc.actions.items():
            if aid != current:
                self.action.addItem(action.name, aid)
        for aid, action in doc.actions.items():
            if aid == current:   # fading to what already plays is allowed, last
                self.action.addItem(f"{action.name} (playing now)", aid)
        self.at = QDoubleSpinBox()
        self.at.setObjectName("cross_fade_at")
        self.at.setRange(-1e6, 1e6)
        self.at.setDecimals(2)
        self.at.setSuffix(" fr")
        self.at.setValue(doc.frame)
        self.duration = QDoubleSpinBox()
        self.duration.setObjectName("cross_fade_duration")
        self.duration.setRange(0.0, 1e4)
        self.duration.setDecimals(3)
        self.duration.setSingleStep(0.1)
        self.duration.setSuffix(" s")
        self.duration.setValue(DEFAULT_DURATION_S)
        frm = QLabel(f"from {doc.actions[current].name}" if current in doc.actions else "from its rest pose")
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        self.buttons = buttons
        form = QFormLayout(self)
        form.addRow("Object", QLabel(obj.name))
        form.addRow("Fade", frm)
        form.addRow("To action", self.action)
        form.addRow("Start (playhead)", self.at)
        form.addRow("Duration", self.duration)
        form.addRow(buttons)
        self.fps = doc.fps


def ask_cross_fade(ctx: EditorContext, object_id: str, parent: QWidget | None = None) -> str | None:
    """Ask, then cross-fade (one undo step); the new strip's name, or None when cancelled."""
    if not ctx.document.actions:
        return None
    dialog = CrossFadeDialog(ctx, object_id, parent)
    if not dialog.exec() or dialog.action.currentData() is None:
        return None
    return commands.cross_fade(ctx, object_id, dialog.action.currentData(), dialog.duration.value(),
                               at_s=dialog.at.value() / dialog.fps)


__all__ = ["CrossFadeDialog", "DEFAULT_DURATION_S", "ask_cross_fade"]
