"""A small legend of the key colours (interpolation classes and selection) for the editors' headers."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QRectF, QSize, Qt
from PySide6.QtGui import QPainter, QPen
from PySide6.QtWidgets import QWidget

from animeditor.gui.keys import theme
from animeditor.gui.keys.diamonds import draw_diamonds

_ENTRIES = tuple(zip(theme.INTERP_CLASSES, theme.KEY_FILL)) + (("Selected", theme.SELECTED),)


class KeyLegend(QWidget):
    """Diamonds in each key colour with its name."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setToolTip("Key colours: the interpolation of the segment a key starts; selected keys are orange")

    def sizeHint(self) -> QSize:  # noqa: N802 - Qt override
        m = self.fontMetrics()
        return QSize(sum(m.horizontalAdvance(name) + 26 for name, _ in _ENTRIES), 22)

    def paintEvent(self, event) -> None:  # noqa: N802 - Qt override
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        m = p.fontMetrics()
        x = 4.0
        cy = self.height() / 2.0
        for name, color in _ENTRIES:
            draw_diamonds(p, [(np.array([x + 5.0]), np.array([cy]))], 4.5, color, theme.KEY_OUTLINE)
            p.setPen(QPen(theme.TEXT_DIM, 1))
            w = m.horizontalAdvance(name)
            p.drawText(QRectF(x + 13, 0, w + 4, self.height()), Qt.AlignmentFlag.AlignVCenter, name)
            x += w + 26
        p.end()
