"""The interpolation lab, its quaternion calculator and the quaternions-vs-matrices panel, driven with
real events; the numbers it shows checked against scipy and closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt
from scipy.spatial.transform import Rotation, Slerp

from animeditor.core.rotation import quaternion as Q
from animeditor.core.document import Document
from animeditor.core.rotation.interpolation_compare import PRESETS
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.gui.inspector.interpolation_lab import InterpolationLab, show_interpolation_lab
from animeditor.gui.selection import Selection

from .rotation_helpers import choose, click_tab, dark_theme, pixels, screenshot_dir, type_into  # noqa: F401

pytestmark = pytest.mark.gui

FPS = 24.0
Left = Qt.MouseButton.LeftButton


def _spread(speeds):
    return (np.max(speeds) - np.min(speeds)) / np.mean(speeds)


def _doc():
    doc = Document(fps=FPS, frame_start=0, frame_end=48)
    q = [Rotation.from_euler("xyz", e, degrees=True).as_quat(scalar_first=True)
         for e in ((0, 0, 0), (0, 90, 0), (90, 90, 0), (0, 0, 45))]
    doc.apply_patch({
        ("objects", "plane"): SceneObject("Airplane", kind="mesh", rotation_mode="quaternion",
                                          data={"mesh": {"primitive": "airplane"}}),
        ("objects", "box"): SceneObject("Box", kind="mesh", properties={"rotation_euler": (0.1, 0.2, 0.3)},
                                        data={"mesh": {"primitive": "cube"}}),
        ("rotation_tracks", "plane_rotation"): RotationTrack.from_keys(
            "plane/rotation_quaternion", [(f"k{i}", 12 * i / FPS, q[i], "slerp") for i in range(4)]),
    })
    return doc, q


@pytest.fixture
def lab(qtbot):
    doc, _ = _doc()
    selection = Selection()
    widget = InterpolationLab(doc, selection)
    widget.resize(1200, 900)
    qtbot.addWidget(widget)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


def test_on_the_gimbal_preset_slerp_is_flat_and_euler_lerp_is_not(qtbot, lab):
    tab = lab.interpolation
    choose(qtbot, tab.source, f"preset:{PRESETS[1].name}")
    choose(qtbot, tab.source, f"preset:{PRESETS[0].name}")
    assert tab.order.currentData() == "XYZ"
    slerp, euler = tab.speed_data("slerp"), tab.speed_data("euler_lerp")
    assert _spread(slerp) < 1e-6 and _spread(euler) > 0.5
    # The flat line is the shortest turn per unit t (degrees), from scipy.
    q0, q1, _, _ = PRESETS[0].quaternions()
    turn = (Rotation.from_quat(q0, scalar_first=True).inv() * Rotation.from_quat(q1, scalar_first=True)).magnitude()
    assert np.allclose(slerp, np.degrees(turn), rtol=1e-6)
    assert "speed spread" in tab.info.text()


def test_typed_orientations_switch_the_source_and_match_scipy(qtbot, lab):
    tab = lab.interpolation
    for field, text in zip(tab.start_fields + tab.end_fields, ("10", "20", "30", "100", "-40", "60")):
        type_into(qtbot, field, text)
    assert tab.source.currentData() == "typed"
    r0 = Rotation.from_euler("XYZ", [10, 20, 30], degrees=True)
    r1 = Rotation.from_euler("XYZ", [100, -40, 60], degrees=True)
    path = tab.comparison.path("slerp")
    expected = Slerp([0, 1], Rotation.concatenate([r0, r1]))(path.t).as_quat(scalar_first=True)
    assert np.max(Q.angle_between(path.quaternions, expected)) < 1e-9
    lerped = Rotation.from_euler("XYZ", np.radians([10, 20, 30]) + np.outer(path.t, np.radians([90, -60, 30])))
    assert np.max(Q.angle_between(tab.comparison.path("euler_lerp").quaternions,
                                  lerped.as_quat(scalar_first=True))) < 1e-9
    # Squad without neighbouring keys is slerp, so its plotted speed is flat too.
    assert _spread(tab.speed_data("squad")) < 1e-6


def test_keys_around_the_playhead_of_the_selected_object(qtbot, lab):
    tab = lab.interpolation
    doc, q = tab.document, _doc()[1]
    tab.selection.select_objects(["plane"])
    doc.set_frame(18)
    choose(qtbot, tab.source, "keys")
    assert Q.angle_between(tab.comparison.q0, q[1]) < 1e-12 and Q.angle_between(tab.comparison.q1, q[2]) < 1e-12
    assert "frames 12 and 24" in tab.info.text()
    doc.set_frame(30)  # follows the playhead
    assert Q.angle_between(tab.comparison.q0, q[2]) < 1e-12
    # The neighbours make squad leave slerp's constant speed.
    assert _spread(tab.speed_data("squad")) > 0.01
    tab.selection.select_objects(["box"])
    assert "fewer than two rotation keys" in tab.info.text()


def test_the_t_slider_moves_every_ghost(qtbot, lab):
    tab = lab.interpolation
    slider = tab.slider
    qtbot.mouseClick(slider, Left, pos=slider.rect().center())
    qtbot.keyClick(slider, Qt.Key.Key_Home)
    assert tab.t == 0.0 and all(p.sample_index() == 0 for p in tab.panels.values())
    qtbot.keyClick(slider, Qt.Key.Key_End)
    assert tab.t == 1.0 and all(p.sample_index() == len(p.path.t) - 1 for p in tab.panels.values())
    qtbot.keyClick(slider, Qt.Key.Key_PageDown)
    assert 0.0 < tab.t < 1.0 and f"{tab.t:.3f}" in tab.t_label.text()
    before = pixels(tab.panels["matrix_lerp"])
    qtbot.keyClick(slider, Qt.Key.Key_Home)
    assert np.any(pixels(tab.panels["matrix_lerp"]) != before)


def test_the_quaternion_calculator_shows_both_products(qtbot, lab):
    click_tab(qtbot, lab.tabs, "Quaternion calculator")
    calc = lab.calculator
    q1 = np.array([0.8, 0.2, -0.4, 0.4])
    for field, value in zip(calc.q_fields[0], q1):
        type_into(qtbot, field, f"{value}")
    q2 = np.array(calc.quaternions()[1])
    rows = dict(calc.rows)
    r1, r2 = Rotation.from_quat(q1, scalar_first=True), Rotation.from_quat(q2, scalar_first=True)

    def parse(text):
        return np.array([float(x) for x in text.split(")")[0].strip("( ").split(",")])

    # Both q1 here have norm 1, so the products are the composed rotations (up to sign).
    assert np.isclose(abs(parse(rows["q1 · q2"]) @ (r1 * r2).as_quat(scalar_first=True)), 1.0, atol=1e-4)
    assert np.isclose(abs(parse(rows["q2 · q1"]) @ (r2 * r1).as_quat(scalar_first=True)), 1.0, atol=1e-4)
    assert "does not commute" in rows["q1·q2 − q2·q1"]
    v = np.array([1.0, 0.0, 0.0])
    assert np.allclose(parse(rows["(q1·q2) v (q1·q2)⁻¹"]), (r1 * r2).apply(v), atol=1e-4)
    inverse = r1.inv().as_quat(scalar_first=True) * np.sign(q1[0])
    assert np.allclose(parse(rows["q1⁻¹ = q1*/|q1|²"]), inverse, atol=1e-4)
    choose(qtbot, calc.pickers[1], "box", stays=False)  # the picker goes back to "From object…"
    box = Rotation.from_euler("xyz", [0.1, 0.2, 0.3]).as_quat(scalar_first=True)
    assert np.allclose(calc.quaternions()[1], box, atol=1e-6)


def test_the_comparison_panel_shows_measured_counts_and_drift(qtbot, lab):
    click_tab(qtbot, lab.tabs, "Quaternions vs matrices")
    panel = lab.comparison
    qtbot.waitUntil(lambda: bool(panel.drift))
    rows = {r[0]: r for r in panel.rows()}
    assert rows["Storage"][1] == "4 floats" and rows["Storage"][2].startswith("9 floats")
    assert rows["Compose two rotations"][1] == "16 mul, 12 add"
    assert rows["Compose two rotations"][2].startswith("27 mul, 18 add")
    assert "float32" in "".join(rows) and "16 mul, 12 add" in panel.table.text()
    seed = panel.seed
    qtbot.mouseClick(panel.measure, Left)
    assert panel.seed == seed + 1


def test_the_lab_opens_as_a_window_and_a_screenshot(qtbot, dark_theme, screenshot_dir):
    from PySide6.QtWidgets import QApplication, QWidget

    doc, _ = _doc()
    parent = QWidget()
    qtbot.addWidget(parent)
    dialog = show_interpolation_lab(parent, doc, Selection())
    qtbot.waitExposed(dialog)
    dialog.resize(1200, 900)
    dialog.lab.interpolation.set_t(0.5)
    qtbot.wait(50)
    image = pixels(dialog.lab.interpolation.panels["slerp"])
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 50  # a drawing, not a flat colour
    assert dialog.grab().save(str(screenshot_dir / "interpolation_lab.png"))
    dialog.close()
    parent.deleteLater()  # deleted by Qt now, not by the garbage collector in some later paint
    QApplication.processEvents()
