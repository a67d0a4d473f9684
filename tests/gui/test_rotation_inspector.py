"""The rotation inspector driven with real key and mouse events; assertions on the model, against scipy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QUndoStack
from scipy.spatial.transform import Rotation

from animeditor.core.rotation import quaternion as Q
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.rotation.edits import orientation_at
from animeditor.core.scene_object import SceneObject
from animeditor.gui.context import EditorContext
from animeditor.gui.inspector.rotation_inspector import RotationInspector
from animeditor.gui.selection import Selection

from .rotation_helpers import choose, dark_theme, pixels, screenshot_dir, type_into  # noqa: F401 - fixtures
from .rotation_helpers import click_tab as _click_tab

pytestmark = pytest.mark.gui

FPS = 24.0
Left = Qt.MouseButton.LeftButton


def _doc(mode="XYZ", degrees=(0.0, 0.0, 0.0)):
    doc = Document(fps=FPS, frame_start=0, frame_end=48)
    doc.apply_patch({("objects", "plane"): SceneObject(
        "Airplane", kind="mesh", rotation_mode=mode, properties={"rotation_euler": tuple(np.radians(degrees))},
        data={"mesh": {"primitive": "airplane"}})})
    return doc


@pytest.fixture
def make(qtbot, qapp):
    made = []

    def make(doc):
        stack, sel = QUndoStack(), Selection()
        sel.select_objects(["plane"])
        inspector = RotationInspector(EditorContext(doc, stack, sel))
        inspector.resize(360, 760)
        qtbot.addWidget(inspector)
        inspector.show()
        qtbot.waitExposed(inspector)
        made.append((inspector, stack, sel))
        return inspector, stack

    # The widgets stay referenced until they are deleted by Qt, outside any paint: a parentless
    # widget whose last Python reference went with the test function could otherwise be collected
    # by the garbage collector in the middle of its own paintEvent ("Cannot destroy paint device
    # that is being painted").
    yield make
    for inspector, _, _ in made:
        inspector.close()
        inspector.deleteLater()
    qapp.processEvents()
    made.clear()


def click_tab(qtbot, inspector, name):
    _click_tab(qtbot, inspector.tabs, name)


def shown_matrix(inspector):
    return np.array([[inspector.matrix_page.cells[i][j].value() for j in range(3)] for i in range(3)])


def shown_quaternion(inspector):
    return np.array([f.value() for f in inspector.quat_page.fields])


def shown_degrees(inspector):
    return np.array([f.value() for f in inspector.euler_page.angle_fields])


def test_typing_euler_angles_updates_the_matrix_and_quaternion_views(qtbot, make):
    doc = _doc("XYZ")
    inspector, stack = make(doc)
    for k, text in enumerate(("30", "-20", "45")):
        type_into(qtbot, inspector.euler_page.angle_fields[k], text)
    assert stack.count() == 3  # one step per field, however many keystrokes
    assert np.allclose(np.degrees(doc.objects["plane"].value("rotation_euler")), [30, -20, 45])
    oracle = Rotation.from_euler("XYZ", [30, -20, 45], degrees=True)
    assert np.allclose(shown_matrix(inspector), oracle.as_matrix(), atol=5e-5)
    q = oracle.as_quat(scalar_first=True)
    assert np.allclose(shown_quaternion(inspector), q * np.sign(q[0]), atol=5e-6)
    assert "axis" in inspector.quat_page.axis_angle.text()
    expected_p = oracle.apply([0.0, 0.0, -1.0])
    assert all(f"{v:.4f}".lstrip("-") in inspector.quat_page.rotated.text() for v in expected_p)
    stack.undo()
    assert np.allclose(np.degrees(doc.objects["plane"].value("rotation_euler")), [30, -20, 0])


def test_editing_the_quaternion_updates_the_euler_view(qtbot, make):
    doc = _doc("XYZ")
    inspector, stack = make(doc)
    click_tab(qtbot, inspector, "Quaternion")
    for name, text in (("x", "0.3"), ("y", "0.2"), ("z", "-0.1")):
        type_into(qtbot, inspector.findChild(type(inspector.quat_page.fields[0]), f"quat_{name}"), text)
    typed = np.array([1.0, 0.3, 0.2, -0.1])
    oracle = Rotation.from_quat(typed, scalar_first=True)
    assert np.allclose(shown_degrees(inspector), oracle.as_euler("XYZ", degrees=True), atol=0.006)
    assert np.allclose(np.degrees(doc.objects["plane"].value("rotation_euler")), oracle.as_euler("XYZ", degrees=True))
    # The typed, non-unit numbers stay on show with their norm; the object holds their rotation.
    assert np.allclose(shown_quaternion(inspector), typed)
    assert f"{np.linalg.norm(typed):.6f}" in inspector.quat_page.norm_label.text()
    qtbot.mouseClick(inspector.quat_page.normalise, Left)
    assert np.allclose(shown_quaternion(inspector), typed / np.linalg.norm(typed), atol=1e-5)
    assert stack.count() == 3


def test_switching_the_display_order_keeps_the_orientation(qtbot, make):
    doc = _doc("XYZ", (30.0, -20.0, 45.0))
    inspector, stack = make(doc)
    before = shown_matrix(inspector)
    choose(qtbot, inspector.euler_page.order, "zyx")
    oracle = Rotation.from_euler("XYZ", [30, -20, 45], degrees=True)
    assert np.allclose(shown_degrees(inspector), oracle.as_euler("zyx", degrees=True), atol=0.006)
    assert np.allclose(shown_matrix(inspector), before)
    assert stack.count() == 0 and doc.objects["plane"].rotation_mode == "XYZ"
    assert inspector.euler_page.axis_labels[0].text().startswith("z  (inner)")  # extrinsic: last angle is outer
    # Typing in the other order rotates the object by what that order means.
    type_into(qtbot, inspector.euler_page.angle_fields[0], "10")
    shown = oracle.as_euler("zyx", degrees=True)
    shown[0] = 10.0
    expected = Rotation.from_euler("zyx", shown, degrees=True).as_quat(scalar_first=True)
    assert Q.angle_between(orientation_at(doc, "plane", 0.0), expected) < 1e-9


def test_switching_the_rotation_mode_converts_the_animation_in_one_step(qtbot, make):
    doc = _doc("XYZ")
    doc.apply_patch({("curves", "ry"): Curve.from_keys("plane/rotation_euler[1]", [
        Key("k0", 0.0, 0.0, interp="linear"), Key("k1", 1.0, math.radians(120.0), interp="linear")])})
    inspector, stack = make(doc)
    times = np.arange(0, 25) / FPS
    before = [orientation_at(doc, "plane", t) for t in times]
    choose(qtbot, inspector.mode, "quaternion")
    assert doc.objects["plane"].rotation_mode == "quaternion" and doc.rotation_tracks and not doc.curves
    assert max(Q.angle_between(orientation_at(doc, "plane", t), q) for t, q in zip(times, before)) < 1e-12
    assert inspector.status.text().startswith("Converted ") and stack.count() == 1
    assert ": 2 keys (0 added), largest error " in inspector.status.text()    # a turn about one axis is a slerp
    assert len(next(iter(doc.rotation_tracks.values()))) == 2
    stack.undo()
    assert doc.objects["plane"].rotation_mode == "XYZ" and "ry" in doc.curves and not doc.rotation_tracks
    # with "Bake every frame" checked, every frame is keyed
    qtbot.mouseClick(inspector.bake, Qt.MouseButton.LeftButton)
    try:
        assert inspector.bake.isChecked()
        choose(qtbot, inspector.mode, "quaternion")
        assert len(next(iter(doc.rotation_tracks.values()))) == doc.frame_end - doc.frame_start + 1
        assert "every frame baked" in inspector.status.text()
    finally:
        inspector.bake.setChecked(False)


def test_pitch_90_in_xyz_shows_the_lock_and_names_the_axes(qtbot, make):
    doc = _doc("XYZ", (30.0, 10.0, 20.0))
    inspector, _ = make(doc)
    assert "Gimbal lock" not in inspector.euler_page.lock_message.text()
    type_into(qtbot, inspector.euler_page.angle_fields[1], "90")
    assert inspector.euler_page.lock_message.text() == \
        "Gimbal lock: X and Z axes coincide — one degree of freedom lost"
    assert inspector.euler_page.closeness_bar.value() == 1000
    assert inspector.gimbal.rig.locked and inspector.gimbal.rig.lost_axis is not None
    type_into(qtbot, inspector.euler_page.angle_fields[1], "60")
    assert "Gimbal lock" not in inspector.euler_page.lock_message.text()
    assert inspector.euler_page.closeness_bar.value() == round(1000 * math.sin(math.radians(60)))


def test_a_matrix_edit_that_breaks_orthonormality_is_shown_not_written(qtbot, make):
    doc = _doc("XYZ", (0.0, 0.0, 30.0))
    inspector, stack = make(doc)
    click_tab(qtbot, inspector, "Matrix")
    rest = doc.objects["plane"]
    type_into(qtbot, inspector.matrix_page.cells[0][0], "2")
    edited = Rotation.from_euler("XYZ", [0, 0, 30], degrees=True).as_matrix()
    edited[0, 0] = 2.0
    assert stack.count() == 0 and doc.objects["plane"] is rest
    assert inspector.matrix_page.cells[0][0].value() == 2.0
    assert f"{np.linalg.det(edited):+.6f}" in inspector.matrix_page.det_label.text()
    error = np.linalg.norm(edited.T @ edited - np.eye(3))
    assert f"{error:.3e}" in inspector.matrix_page.error_label.text()
    assert "Not a rotation" in inspector.matrix_page.status.text()
    qtbot.mouseClick(inspector.matrix_page.orthonormalise, Left)
    from scipy.linalg import polar

    nearest = polar(edited)[0]
    assert stack.count() == 1
    expected = Rotation.from_matrix(nearest).as_quat(scalar_first=True)
    assert Q.angle_between(orientation_at(doc, "plane", 0.0), expected) < 1e-9
    assert np.allclose(shown_matrix(inspector), nearest, atol=5e-5)


def _ring_press_points(inspector, angle_index, span_rad):
    """Two points on a ring ``span_rad`` apart where that ring, and no other, is under the cursor."""
    from animeditor.render.gimbal_rig import pick_ring

    view = inspector.gimbal.view()
    for s in np.linspace(0.0, 2.0 * np.pi, 48, endpoint=False):
        a, b = inspector.gimbal.ring_point(angle_index, s), inspector.gimbal.ring_point(angle_index, s + span_rad)
        if all(pick_ring(inspector.gimbal.rig, view, p.x(), p.y(), 14.0) == angle_index for p in (a, b)):
            return s, a, b
    raise AssertionError("no clear stretch of the ring to drag")


def test_dragging_a_ring_turns_its_angle_and_undoes_in_one_step(qtbot, make):
    doc = _doc("XYZ", (20.0, 30.0, 40.0))
    inspector, stack = make(doc)
    gimbal = inspector.gimbal
    span = math.radians(50.0)
    s, start, end = _ring_press_points(inspector, 1, span)
    # Points along the ring as it is before the drag (its spoke turns during it; the circle stays).
    path = [gimbal.ring_point(1, s + f * span) for f in np.linspace(0.0, 1.0, 6)[1:]]
    qtbot.mousePress(gimbal, Left, pos=start.toPoint())
    for p in path:
        qtbot.mouseMove(gimbal, pos=p.toPoint())
    assert stack.count() == 0  # previewing: the model is untouched during the drag
    assert doc.objects["plane"].value("rotation_euler") == tuple(np.radians([20.0, 30.0, 40.0]))
    assert abs(shown_degrees(inspector)[1] - 80.0) < 3.0
    qtbot.mouseRelease(gimbal, Left, pos=end.toPoint())
    got = np.degrees(doc.objects["plane"].value("rotation_euler"))
    assert stack.count() == 1
    assert np.allclose(got[[0, 2]], [20.0, 40.0]) and abs(got[1] - 80.0) < 3.0  # only the Y (middle) angle
    stack.undo()
    assert np.allclose(np.degrees(doc.objects["plane"].value("rotation_euler")), [20.0, 30.0, 40.0])
    # Escape cancels a drag: nothing pushed, the view back where it was.
    qtbot.mousePress(gimbal, Left, pos=start.toPoint())
    qtbot.mouseMove(gimbal, pos=end.toPoint())
    qtbot.keyClick(gimbal, Qt.Key.Key_Escape)
    qtbot.mouseRelease(gimbal, Left, pos=end.toPoint())
    assert stack.count() == 1 and stack.index() == 0
    assert np.allclose(shown_degrees(inspector), [20.0, 30.0, 40.0])


def test_I_keys_the_rotation_in_the_objects_mode(qtbot, make):
    doc = _doc("ZXZ", (10.0, 20.0, 30.0))
    inspector, stack = make(doc)
    doc.set_frame(12)
    qtbot.mouseClick(inspector.gimbal, Qt.MouseButton.RightButton)
    qtbot.keyClick(inspector.gimbal, Qt.Key.Key_I)
    assert sorted(c.target for c in doc.curves.values()) == [f"plane/rotation_euler[{k}]" for k in range(3)]
    assert all(np.isclose(c.times[0], 0.5) for c in doc.curves.values()) and stack.count() == 1
    doc2 = _doc("quaternion")
    inspector2, stack2 = make(doc2)
    qtbot.keyClick(inspector2.euler_page.dials[0], Qt.Key.Key_I)
    assert len(doc2.rotation_tracks) == 1 and stack2.count() == 1


def test_screenshot_of_the_inspector(qtbot, make, dark_theme, screenshot_dir):
    doc = _doc("XYZ", (30.0, 90.0, 20.0))
    inspector, _ = make(doc)
    qtbot.wait(10)
    image = pixels(inspector.gimbal)
    # The locked rings are drawn in the lock colour (yellow), and the lost axis in magenta.
    yellow = (image[..., 0] > 200) & (image[..., 1] > 150) & (image[..., 2] < 90)
    magenta = (image[..., 0] > 200) & (image[..., 1] < 140) & (image[..., 2] > 170)
    assert yellow.sum() > 300 and magenta.sum() > 40
    assert inspector.grab().save(str(screenshot_dir / "rotation_inspector.png"))
