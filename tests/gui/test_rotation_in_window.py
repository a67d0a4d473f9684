"""The rotation inspector and the interpolation lab inside the editor window: the dock, the viewport's
gimbal rig, I in the inspector keying rotation only, and View ▸ Interpolation Lab."""

import math

import numpy as np
import pytest
from PySide6.QtCore import Qt

from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui.inspector.rotation_inspector import RotationInspector
from animeditor.render.gimbal_rig import RING_SAMPLES

from .editor_fixtures import editor_env, make_window  # noqa: F401

pytestmark = pytest.mark.gui


def _doc():
    doc = Document(fps=24.0, frame_start=0, frame_end=48)
    doc.set_object("plane", SceneObject("Airplane", kind="mesh", rotation_mode="XYZ",
                                        data={"mesh": {"primitive": "airplane"}},
                                        properties={"rotation_euler": (0.2, math.pi / 2, -0.3)}))
    return doc


def _click_dock_tab(qtbot, window, title):
    """Click the tab of a tabified dock, as a person switches panels."""
    from PySide6.QtWidgets import QTabBar

    for bar in window.findChildren(QTabBar):
        for i in range(bar.count()):
            if bar.tabText(i) == title and bar.isVisible():
                qtbot.mouseClick(bar, Qt.MouseButton.LeftButton, pos=bar.tabRect(i).center())
                return
    raise AssertionError(f"no dock tab {title!r}")


def _rig_lines(frame):
    return [line for line in frame.lines if line.on_top and len(line.positions) == RING_SAMPLES + 1]


def test_the_dock_holds_the_inspector_and_the_viewport_draws_its_rig(make_window, qtbot):
    window = make_window(_doc())
    inspector = window.rotation_dock.widget()
    assert isinstance(inspector, RotationInspector)
    window.selection.select_objects(["plane"])
    assert window.viewport.gimbal is None  # behind the Properties tab at start
    _click_dock_tab(qtbot, window, "Rotation Inspector")
    qtbot.waitUntil(lambda: window.viewport.gimbal == ("plane", "XYZ"))
    frame = window.viewport.build()
    assert len(_rig_lines(frame)) == 3
    _click_dock_tab(qtbot, window, "Properties")  # the inspector's tab hidden: no rig in the viewport
    qtbot.waitUntil(lambda: window.viewport.gimbal is None)
    assert not _rig_lines(window.viewport.build())


def test_I_in_the_inspector_keys_only_the_rotation(make_window, qtbot):
    window = make_window(_doc())
    window.selection.select_objects(["plane"])
    _click_dock_tab(qtbot, window, "Rotation Inspector")
    inspector = window.rotation_inspector
    qtbot.waitUntil(lambda: window.viewport.gimbal is not None)
    dial = inspector.euler_page.dials[1]
    qtbot.mouseClick(inspector.gimbal, Qt.MouseButton.RightButton)
    qtbot.keyClick(inspector.gimbal, Qt.Key.Key_I)
    assert sorted(c.target for c in window.document.curves.values()) == \
        [f"plane/rotation_euler[{k}]" for k in range(3)]
    assert window.undo_stack.count() == 1
    # Outside the inspector, I is the window's Insert Key (location, rotation and scale).
    window.viewport.setFocus()
    qtbot.keyClick(window.viewport, Qt.Key.Key_I)
    assert any(c.target.startswith("plane/location") for c in window.document.curves.values())
    assert dial.isEnabled()


def test_view_menu_opens_the_interpolation_lab(make_window, qtbot):
    window = make_window(_doc())
    window.actions_.interpolation_lab.trigger()
    dialog = window.actions_.lab_dialog
    qtbot.waitExposed(dialog)
    assert dialog.lab.interpolation.comparison is not None
    assert window.actions_.show_interpolation_lab() is dialog  # a second time: the same window, raised
    dialog.close()
    assert np.isfinite(dialog.lab.interpolation.speed_data("slerp")).all()
