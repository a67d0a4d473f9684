"""The viewport with real mouse and key events: painting, orbit/pan/zoom, picking, framing."""

import math

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
from PySide6.QtWidgets import QApplication

from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.render.camera import Camera

from .editor_fixtures import editor_env, make_window, scene_document  # noqa: F401

pytestmark = pytest.mark.gui

LEFT, MIDDLE = Qt.MouseButton.LeftButton, Qt.MouseButton.MiddleButton
NO_MOD = Qt.KeyboardModifier.NoModifier


def _projected(viewport, point):
    """Widget pixel of a world point, from the camera's own view and projection matrices."""
    cam = viewport.camera
    w, h = viewport.width(), viewport.height()
    clip = cam.projection_matrix(w / h) @ cam.view_matrix() @ np.append(point, 1.0)
    ndc = clip[:3] / clip[3]
    return QPoint(round((ndc[0] + 1) / 2 * w), round((1 - ndc[1]) / 2 * h))


def _drag(qtbot, widget, start, delta, button=LEFT, modifier=NO_MOD, steps=4):
    qtbot.mousePress(widget, button, modifier, start)
    for i in range(1, steps + 1):
        qtbot.mouseMove(widget, start + QPoint(delta.x() * i // steps, delta.y() * i // steps))
    qtbot.mouseRelease(widget, button, modifier, start + delta)


@pytest.fixture
def window(make_window, qtbot):
    win = make_window(scene_document())
    qtbot.waitUntil(lambda: win.viewport.paint_count > 0, timeout=5000)
    return win


def test_first_frame_is_painted_and_shows_the_scene(window):
    image = window.viewport.grabFramebuffer()
    pixels = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), image.bytesPerLine())
    assert window.viewport.renderer is not None and window.viewport.gl_error is None
    assert pixels.std() > 5.0  # not one flat colour: grid, axes and meshes are there


def test_orbit_drag_turns_the_camera_without_selecting(window, qtbot):
    vp = window.viewport
    before = vp.camera
    _drag(qtbot, vp, QPoint(100, 100), QPoint(80, -30))
    after = vp.camera
    assert after.yaw_rad < before.yaw_rad and after.pitch_rad < before.pitch_rad
    assert np.allclose(after.target, before.target) and after.distance == before.distance
    assert window.selection.objects == ()
    _drag(qtbot, vp, QPoint(100, 100), QPoint(-40, 0), modifier=Qt.KeyboardModifier.AltModifier)
    assert vp.camera.yaw_rad > after.yaw_rad  # Alt+left orbits too


def test_pan_with_middle_or_shift_drag_moves_the_target(window, qtbot):
    vp = window.viewport
    before = vp.camera
    _drag(qtbot, vp, QPoint(200, 200), QPoint(50, 0), button=MIDDLE)
    right = before.basis()[0]
    moved = vp.camera.target - before.target
    assert np.dot(moved, right) < 0 and vp.camera.yaw_rad == before.yaw_rad  # the scene follows the cursor
    mid = vp.camera
    _drag(qtbot, vp, QPoint(200, 200), QPoint(0, 40), modifier=Qt.KeyboardModifier.ShiftModifier)
    assert np.dot(vp.camera.target - mid.target, mid.basis()[1]) > 0


def test_escape_cancels_a_drag(window, qtbot):
    vp = window.viewport
    before = vp.camera
    qtbot.mousePress(vp, LEFT, NO_MOD, QPoint(100, 100))
    qtbot.mouseMove(vp, QPoint(180, 140))
    assert vp.camera != before
    qtbot.keyClick(vp, Qt.Key.Key_Escape)
    assert vp.camera == before
    qtbot.mouseRelease(vp, LEFT, NO_MOD, QPoint(180, 140))
    assert vp.camera == before


def test_wheel_zooms(window):
    vp = window.viewport
    before = vp.camera.distance
    pos = QPointF(vp.width() / 2, vp.height() / 2)
    event = QWheelEvent(pos, vp.mapToGlobal(pos), QPoint(), QPoint(0, 120), Qt.MouseButton.NoButton, NO_MOD,
                        Qt.ScrollPhase.NoScrollPhase, False)
    QApplication.sendEvent(vp, event)
    assert vp.camera.distance < before


def test_click_selects_the_object_under_the_cursor(window, qtbot):
    vp = window.viewport
    qtbot.mouseClick(vp, LEFT, NO_MOD, _projected(vp, np.array([2.0, 0.5, 0.0])))
    assert window.selection.objects == ("box",)
    qtbot.mouseClick(vp, LEFT, Qt.KeyboardModifier.ControlModifier, _projected(vp, np.array([-2.0, 0.5, 0.0])))
    assert window.selection.objects == ("box", "ball") and window.selection.active_object == "ball"
    qtbot.mouseClick(vp, LEFT, NO_MOD, _projected(vp, np.array([0.0, 3.0, 0.0])))
    assert window.selection.objects == ("pivot",)  # an empty is picked by a small box round its origin
    qtbot.mouseClick(vp, LEFT, NO_MOD, QPoint(3, 3))  # the sky
    assert window.selection.objects == ()


def test_the_nearest_of_overlapping_objects_is_picked(make_window, qtbot):
    doc = Document()
    doc.set_object("far", SceneObject(name="Far", kind="mesh", data={"mesh": {"primitive": "cube"}},
                                      properties={"location": (0.0, 0.0, -3.0), "scale": (3.0, 3.0, 3.0)}))
    doc.set_object("near", SceneObject(name="Near", kind="mesh", data={"mesh": {"primitive": "cube"}},
                                       properties={"location": (0.0, 0.0, 2.0)}))
    win = make_window(doc)
    vp = win.viewport
    vp.set_camera(Camera(target=(0.0, 0.0, 0.0), distance=12.0))  # eye on +Z looking down -Z
    qtbot.mouseClick(vp, LEFT, NO_MOD, QPoint(vp.width() // 2, vp.height() // 2))
    assert win.selection.objects == ("near",)
    qtbot.mouseClick(vp, LEFT, NO_MOD, _projected(vp, np.array([1.3, 1.3, -1.5])))  # only the big one there
    assert win.selection.objects == ("far",)


def test_home_frames_all_and_f_frames_the_selection(window, qtbot):
    vp = window.viewport
    vp.set_camera(vp.camera.orbit(0.7, -0.2).dolly(4.0).pan(300, 100, vp.height()))
    vp.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_Home)
    # Bounds: sphere radius 1 at (-2, .5, 0), unit cube at (2, .5, 0), the empty's ±0.25 box at (0, 3, 0).
    expected_centre = (np.array([-3.0, -0.5, -1.0]) + np.array([2.5, 3.25, 1.0])) / 2
    assert np.allclose(vp.camera.target, expected_centre)
    for centre in ([-2.0, 0.5, 0.0], [2.0, 0.5, 0.0], [0.0, 3.0, 0.0]):
        p = _projected(vp, np.array(centre))
        assert 0 < p.x() < vp.width() and 0 < p.y() < vp.height()
    window.selection.select_objects(["box"])
    qtbot.keyClick(window, Qt.Key.Key_F)
    assert np.allclose(vp.camera.target, [2.0, 0.5, 0.0])
    assert vp.camera.distance < 4.0


def test_motion_path_toggle_and_redraw_on_time_change(window, qtbot):
    from animeditor.core.curves.curve import Curve, Key

    doc = window.document
    doc.apply_patch({("curves", "bx"): Curve.from_keys("ball/location[0]", [Key("a", 0.0, -2.0), Key("b", 2.0, 2.0)])})
    window.selection.select_objects(["ball"])
    plain = window.viewport.build()
    window.actions_.motion_path.trigger()
    assert window.viewport.show_motion_path
    with_path = window.viewport.build()
    assert len(with_path.lines) + len(with_path.points) > len(plain.lines) + len(plain.points)
    count = window.viewport.paint_count
    doc.set_frame(10)
    qtbot.waitUntil(lambda: window.viewport.paint_count > count, timeout=2000)
    ball = [m for m in window.viewport._last_frame.meshes if m.object_id == "ball"][0]
    assert math.isclose(ball.world_matrix[0, 3], float(doc.curves["bx"].sample([10 / 24])[0]))


def test_the_header_toggles_onion_skins_of_the_selected_object(window, qtbot):
    from animeditor.render.onion import ghost_times

    vp = window.viewport
    doc = window.document
    header = vp.header
    assert header.isVisible() and header.toggle.objectName() == "onion_toggle" and not header.toggle.isChecked()
    from animeditor.core.curves.curve import Curve, Key

    animated = "ball"
    doc.apply_patch({("curves", "bx"): Curve.from_keys("ball/location[0]", [Key("a", 0.0, -3.0), Key("b", 1.0, -1.0),
                                                                            Key("c", 2.0, -3.0)])})
    doc.set_time(1.0)
    window.selection.select_objects([animated])
    assert vp.build().ghosts == ()
    qtbot.mouseClick(header.toggle, LEFT)
    assert vp.onion.enabled
    frame = vp.build()
    times = ghost_times(doc, animated, doc.time_s, vp.onion)
    assert times and len(frame.ghosts) == len(times) and {g.object_id for g in frame.ghosts} == {animated}
    header.before.setValue(0)
    header.after.setValue(1)
    assert len(vp.build().ghosts) == len(ghost_times(doc, animated, doc.time_s, vp.onion)) <= 1
    header.keys_mode.trigger()
    assert vp.onion.mode == "keys"
    qtbot.waitUntil(lambda: vp.paint_count > 2, timeout=5000)
    qtbot.mouseClick(header.toggle, LEFT)
    assert not vp.onion.enabled and vp.build().ghosts == ()


def test_the_gl_surface_is_a_window_of_its_own_that_forwards_input_and_grabs(window, qtbot):
    # A QOpenGLWidget would make Qt compose the whole main window through GL on every viewport frame.
    from PySide6.QtGui import QImage, QSurface
    from PySide6.QtTest import QTest

    from animeditor.gui.app.key_router import editor_of

    vp = window.viewport
    assert window.windowHandle().surfaceType() == QSurface.SurfaceType.RasterSurface
    assert vp.gl_window.surfaceType() == QSurface.SurfaceType.OpenGLSurface
    QTest.mouseClick(vp.gl_window, LEFT, NO_MOD, _projected(vp, np.array([2.0, 0.5, 0.0])))  # on the GL window
    assert window.selection.objects == ("box",) and vp.hasFocus()
    QTest.mouseClick(vp.gl_window, LEFT, NO_MOD, QPoint(3, 3))  # the sky
    assert window.selection.objects == ()
    # the key router walks up from the widget under the mouse (the window container) to the viewport
    assert editor_of(QApplication.widgetAt(vp.mapToGlobal(vp.rect().center()))) is vp
    # a widget grab (screenshots) has the picture although the GL window is native
    shot = window.grab().toImage().convertToFormat(QImage.Format.Format_RGB888)
    raw = np.frombuffer(shot.constBits(), np.uint8).reshape(shot.height(), shot.bytesPerLine())
    corner = vp.mapTo(window, QPoint(0, 0))
    area = raw[corner.y() + 40: corner.y() + vp.height(), corner.x() * 3: (corner.x() + vp.width()) * 3]
    assert area.std() > 5.0
