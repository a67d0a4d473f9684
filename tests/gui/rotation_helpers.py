"""Real-event helpers shared by the rotation inspector and interpolation lab tests."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QComboBox

Left = Qt.MouseButton.LeftButton


def type_into(qtbot, field, text: str) -> None:
    """Click a spin box, select its text with Ctrl+A, type ``text`` and press Enter."""
    qtbot.mouseClick(field.lineEdit(), Left)
    qtbot.keyClick(field.lineEdit(), Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
    qtbot.keyClicks(field.lineEdit(), text)
    qtbot.keyClick(field.lineEdit(), Qt.Key.Key_Return)


def choose(qtbot, combo: QComboBox, data, *, stays: bool = True) -> None:
    """Open the combo with a click and click the item holding ``data`` (which ``stays`` chosen)."""
    qtbot.mouseClick(combo, Left)
    view = combo.view()
    qtbot.waitUntil(view.isVisible)
    index = view.model().index(combo.findData(data), 0)
    view.scrollTo(index)
    qtbot.wait(QApplication.doubleClickInterval() + 50)  # the popup ignores a click right after opening
    qtbot.mouseClick(view.viewport(), Left, pos=view.visualRect(index).center())
    qtbot.waitUntil(lambda: not view.isVisible())
    assert not stays or combo.currentData() == data


def click_tab(qtbot, tabs, name: str) -> None:
    bar = tabs.tabBar()
    index = [tabs.tabText(i) for i in range(tabs.count())].index(name)
    qtbot.mouseClick(bar, Left, pos=bar.tabRect(index).center())
    assert tabs.currentIndex() == index


@pytest.fixture
def dark_theme(qapp):
    """The editor's dark theme for screenshots, put back afterwards so other tests see the default."""
    from animeditor.gui.app.launch import apply_dark_theme

    style, palette, sheet = qapp.style().name(), qapp.palette(), qapp.styleSheet()
    apply_dark_theme(qapp)
    yield
    qapp.setStyleSheet(sheet)
    qapp.setPalette(palette)
    qapp.setStyle(style)


@pytest.fixture
def screenshot_dir(tmp_path):
    """docs/screenshots/ when ANIMEDITOR_SCREENSHOTS=1 (as tests/gui/test_screenshots.py), else tmp_path."""
    import os
    from pathlib import Path

    if os.environ.get("ANIMEDITOR_SCREENSHOTS") == "1":
        folder = Path(__file__).resolve().parents[2] / "docs" / "screenshots"
        folder.mkdir(parents=True, exist_ok=True)
        return folder
    return tmp_path


def pixels(widget):
    """The widget as drawn, (h, w, 3) uint8."""
    import numpy as np
    from PySide6.QtGui import QImage

    image = widget.grab().toImage().convertToFormat(QImage.Format.Format_RGB888)
    raw = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), image.bytesPerLine())
    return raw[:, : image.width() * 3].reshape(image.height(), image.width(), 3).copy()
