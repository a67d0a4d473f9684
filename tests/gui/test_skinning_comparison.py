"""The lab's skinning tab: dragging the twist to 180° collapses the linear-blend joint and leaves the
dual-quaternion one round, and the labels say so."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt

from animeditor.gui.inspector.skinning_comparison import RADIUS, SkinningComparison


@pytest.fixture
def tab(qtbot):
    widget = SkinningComparison()
    qtbot.addWidget(widget)
    widget.resize(700, 600)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


def test_at_180_degrees_linear_collapses_and_dual_quaternion_keeps_the_radius(qtbot, tab):
    tab.slider.setFocus()
    qtbot.keyClick(tab.slider, Qt.Key_Home)          # untwisted: both at the rest radius
    assert tab.radii()["linear"] == pytest.approx(RADIUS, rel=1e-9)
    assert tab.radii()["dual_quaternion"] == pytest.approx(RADIUS, rel=1e-9)
    for _ in range(18):
        qtbot.keyClick(tab.slider, Qt.Key_PageUp)    # 10° a page
    assert tab.slider.value() == 180
    radii = tab.radii()
    assert radii["linear"] < 0.2 * RADIUS
    assert radii["dual_quaternion"] > 0.9 * RADIUS
    assert "0.000" in tab.radius_labels["linear"].text() and "0 %" in tab.radius_labels["linear"].text()
    assert "100 %" in tab.radius_labels["dual_quaternion"].text()
    assert tab.angle_label.text() == "180°"


def test_the_linear_radius_falls_as_the_twist_grows(qtbot, tab):
    values = []
    for degrees in (0, 60, 120, 180):
        tab.slider.setValue(degrees)
        values.append(tab.radii()["linear"])
    assert values == sorted(values, reverse=True) and values[0] > values[-1] + 0.2
