"""Quaternion-mode owners edited in the rotation inspector follow auto-key as a field edit does (issue
#17): with auto-key off an animated rotation track is not keyed, the new orientation is pending
(shown by the inspector and the viewport until the frame changes) and ``I`` keys it; with auto-key on
one key goes on the track; an unanimated owner's rest rotation changes. Real key and mouse events."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QUndoStack
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.rotation import quaternion as Q
from animeditor.core.rotation.edits import orientation_at
from animeditor.core.rotation.euler import quat_from_euler
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.gui.context import EditorContext
from animeditor.gui.fields.pending import displayed, pending_of
from animeditor.gui.inspector.rotation_inspector import RotationInspector
from animeditor.gui.selection import Selection

from .editor_fixtures import editor_env, make_window, scene_document  # noqa: F401 - fixtures

pytestmark = pytest.mark.gui

Left = Qt.MouseButton.LeftButton
FPS = 24.0
Q0 = quat_from_euler(np.radians([0.0, 0.0, 0.0]), "XYZ")
Q1 = quat_from_euler(np.radians([0.0, 90.0, 0.0]), "XYZ")


def _track(target: str) -> RotationTrack:
    return RotationTrack.from_keys(target, [("k0", 0.0, tuple(Q0), "slerp"), ("k1", 1.0, tuple(Q1), "slerp")])


def _doc(animated: bool = True) -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=48)
    doc.set_object("plane", SceneObject("Airplane", kind="mesh", rotation_mode="quaternion",
                                        data={"mesh": {"primitive": "airplane"}}))
    if animated:
        doc.set_rotation_track("plane_rot", _track("plane/rotation_quaternion"))
    return doc


@pytest.fixture
def make(qtbot, qapp):
    made = []

    def make(doc, owner="plane"):
        ctx = EditorContext(doc, QUndoStack(), Selection())
        if "/bones[" in owner:
            armature, bone = owner.split("/bones[")
            ctx.selection.select_bones([(armature, bone[:-1])])
        else:
            ctx.selection.select_objects([owner])
        inspector = RotationInspector(ctx)
        inspector.resize(360, 760)
        qtbot.addWidget(inspector)
        inspector.show()
        qtbot.waitExposed(inspector)
        inspector.activateWindow()
        qtbot.waitUntil(inspector.isActiveWindow)
        made.append(inspector)
        return inspector, ctx

    yield make
    for inspector in made:
        inspector.close()
        inspector.deleteLater()
    qapp.processEvents()


def type_into(qtbot, field, text):
    """Click the number field (the value all selected), type, Enter."""
    qtbot.mouseClick(field, Left)
    assert field.is_editing()
    qtbot.keyClicks(field, text)
    qtbot.keyClick(field, Qt.Key.Key_Return)


def shown_q(inspector):
    return np.array([f.value() for f in inspector.quat_page.fields])


def same_rotation(a, b, tol=1e-5) -> bool:
    return float(Q.angle_between(np.asarray(a, float), np.asarray(b, float))) < tol


def _set_x_angle(qtbot, inspector, degrees: str):
    """Type the X angle of the Euler page (XYZ display order: the rotation as a whole)."""
    assert inspector.display_order == "XYZ"
    type_into(qtbot, inspector.euler_page.angle_fields[0], degrees)


def test_auto_key_off_keeps_the_track_shows_the_edit_until_the_frame_changes_and_I_keys_it(qtbot, make):
    doc = _doc()
    inspector, ctx = make(doc)
    doc.set_frame(12)
    keyed_then = orientation_at(doc, "plane", 0.5)
    angles = inspector.shown_angles()
    angles[0] = np.radians(30.0)
    wanted = quat_from_euler(angles, "XYZ")
    _set_x_angle(qtbot, inspector, "30")
    track = doc.rotation_tracks["plane_rot"]
    assert len(track) == 2 and ctx.undo_stack.count() == 0                     # no key made silently
    assert same_rotation(inspector.shown_quaternion(), wanted)                 # the inspector shows the edit
    assert same_rotation(Q.normalize(shown_q(inspector)), wanted)
    assert [f.anim for f in inspector.quat_page.fields] == ["changed"] * 4
    values = pending_of(ctx).values(doc)
    assert sorted(values) == [f"plane/rotation_quaternion[{k}]" for k in range(4)]
    with displayed(ctx, doc):                                                  # what the viewport evaluates
        assert same_rotation(evaluate(doc, doc.time_s).objects["plane"].rotation_quaternion, wanted, 1e-9)
    assert same_rotation(evaluate(doc, doc.time_s).objects["plane"].rotation_quaternion, keyed_then, 1e-9)
    doc.set_frame(13)                                                          # the frame changes: dropped
    assert not pending_of(ctx).values(doc)
    assert same_rotation(inspector.shown_quaternion(), orientation_at(doc, "plane", 13 / FPS))
    assert [f.anim for f in inspector.quat_page.fields] == ["animated"] * 4
    doc.set_frame(12)
    _set_x_angle(qtbot, inspector, "30")
    assert ctx.undo_stack.count() == 0
    qtbot.keyClick(inspector.gimbal, Qt.Key.Key_I)                             # I keys what is shown
    track = doc.rotation_tracks["plane_rot"]
    assert len(track) == 3 and ctx.undo_stack.count() == 1
    assert same_rotation(track.sample(np.array([0.5]))[0], wanted, 1e-9)
    assert not pending_of(ctx).values(doc)
    assert [f.anim for f in inspector.quat_page.fields] == ["keyed"] * 4
    ctx.undo_stack.undo()
    assert len(doc.rotation_tracks["plane_rot"]) == 2


def test_auto_key_on_puts_exactly_one_key_on_the_track_in_one_undo_step(qtbot, make):
    doc = _doc()
    inspector, ctx = make(doc)
    ctx.auto_key = True
    doc.set_frame(6)
    _set_x_angle(qtbot, inspector, "-45")
    track = doc.rotation_tracks["plane_rot"]
    assert len(track) == 3 and ctx.undo_stack.count() == 1 and not pending_of(ctx).values(doc)
    assert same_rotation(track.sample(np.array([0.25]))[0], inspector.shown_quaternion(), 1e-9)
    assert ctx.undo_stack.undoText() == "Set X angle of Airplane"
    ctx.undo_stack.undo()
    assert len(doc.rotation_tracks["plane_rot"]) == 2
    # a locked track takes neither a key nor a pending value, and the window is told why
    from animeditor.gui import commands

    said = []
    commands.locked_channel_listeners.append(said.append)
    try:
        doc.set_rotation_track("plane_rot", replace(doc.rotation_tracks["plane_rot"], lock=True))
        _set_x_angle(qtbot, inspector, "10")
    finally:
        commands.locked_channel_listeners.remove(said.append)
    assert len(doc.rotation_tracks["plane_rot"]) == 2 and not pending_of(ctx).values(doc)
    assert said and "locked" in said[-1]


def test_the_matrix_and_quaternion_pages_write_through_the_same_path(qtbot, make):
    """Orthonormalising an edited matrix and typing a quaternion component are pending too."""
    from .rotation_helpers import click_tab

    doc = _doc()
    inspector, ctx = make(doc)
    doc.set_frame(12)
    click_tab(qtbot, inspector.tabs, "Matrix")
    type_into(qtbot, inspector.matrix_page.cells[0][1], "0.5")               # not a rotation: kept in the page
    assert ctx.undo_stack.count() == 0 and not pending_of(ctx).values(doc)
    qtbot.mouseClick(inspector.matrix_page.orthonormalise, Left)
    assert len(doc.rotation_tracks["plane_rot"]) == 2 and ctx.undo_stack.count() == 0
    assert len(pending_of(ctx).values(doc)) == 4
    assert not same_rotation(inspector.shown_quaternion(), orientation_at(doc, "plane", 0.5))
    click_tab(qtbot, inspector.tabs, "Quaternion")
    type_into(qtbot, inspector.quat_page.fields[3], "0.4")
    q = pending_of(ctx).values(doc)
    assert len(doc.rotation_tracks["plane_rot"]) == 2 and ctx.undo_stack.count() == 0
    assert abs(inspector.quat_page.fields[3].value() - 0.4) < 1e-9              # the typed number stays shown
    shown = np.array([q[f"plane/rotation_quaternion[{k}]"] for k in range(4)])
    assert same_rotation(shown, Q.normalize(shown_q(inspector)), 1e-9)


def test_a_ring_drag_on_the_gimbal_is_pending_too_and_one_key_with_auto_key(qtbot, make):
    from .test_rotation_inspector import _ring_press_points

    doc = _doc()
    inspector, ctx = make(doc)
    doc.set_frame(12)
    gimbal = inspector.gimbal
    span = np.radians(40.0)

    def drag_ring():
        s, start, end = _ring_press_points(inspector, 1, span)
        qtbot.mousePress(gimbal, Left, pos=start.toPoint())
        for f in np.linspace(0.0, 1.0, 6)[1:]:
            qtbot.mouseMove(gimbal, pos=gimbal.ring_point(1, s + f * span).toPoint())
        qtbot.mouseRelease(gimbal, Left, pos=end.toPoint())

    keyed = orientation_at(doc, "plane", 0.5)
    drag_ring()
    assert len(doc.rotation_tracks["plane_rot"]) == 2 and ctx.undo_stack.count() == 0
    turned = inspector.shown_quaternion()
    assert float(Q.angle_between(turned, keyed)) > np.radians(20.0) and len(pending_of(ctx).values(doc)) == 4
    doc.set_frame(13)
    doc.set_frame(12)
    assert same_rotation(inspector.shown_quaternion(), keyed)               # dropped with the frame change
    ctx.auto_key = True
    drag_ring()
    assert len(doc.rotation_tracks["plane_rot"]) == 3 and ctx.undo_stack.count() == 1
    assert same_rotation(doc.rotation_tracks["plane_rot"].sample(np.array([0.5]))[0], inspector.shown_quaternion(),
                         1e-9)


def test_an_unanimated_quaternion_owner_changes_its_rest_rotation(qtbot, make):
    doc = _doc(animated=False)
    inspector, ctx = make(doc)
    _set_x_angle(qtbot, inspector, "20")
    wanted = quat_from_euler(np.radians([20.0, 0.0, 0.0]), "XYZ")
    assert not doc.rotation_tracks and not doc.curves and ctx.undo_stack.count() == 1
    assert same_rotation(doc.objects["plane"].value("rotation_quaternion"), wanted, 1e-9)
    assert not pending_of(ctx).values(doc)
    ctx.auto_key = True                                                       # auto-key on: a track, one key
    _set_x_angle(qtbot, inspector, "40")
    assert ctx.undo_stack.count() == 2 and len(doc.rotation_tracks) == 1
    (track,) = doc.rotation_tracks.values()
    assert track.target == "plane/rotation_quaternion" and len(track) == 1
    assert same_rotation(track.values[0], quat_from_euler(np.radians([40.0, 0.0, 0.0]), "XYZ"), 1e-9)


def test_a_quaternion_bone_is_pending_too(qtbot, make):
    doc = Document(fps=FPS, frame_start=0, frame_end=48)
    doc.set_object("rig", SceneObject("Rig", kind="armature", data={"armature": {"bones": [
        {"name": "arm", "parent": None, "length": 1.0, "rotation_mode": "quaternion"}]}}))
    doc.set_rotation_track("arm_rot", _track("rig/bones[arm]/rotation_quaternion"))
    inspector, ctx = make(doc, "rig/bones[arm]")
    doc.set_frame(12)
    _set_x_angle(qtbot, inspector, "30")
    assert len(doc.rotation_tracks["arm_rot"]) == 2 and ctx.undo_stack.count() == 0
    assert sorted(pending_of(ctx).values(doc)) == [f"rig/bones[arm]/rotation_quaternion[{k}]" for k in range(4)]
    wanted = inspector.shown_quaternion()
    with displayed(ctx, doc):
        shown = evaluate(doc, doc.time_s).armatures["rig"]
    keyed = evaluate(doc, doc.time_s).armatures["rig"]
    i = shown.index["arm"]
    assert same_rotation(shown.local_rotation[i], wanted, 1e-9)
    assert not same_rotation(keyed.local_rotation[i], wanted, 1e-3)
    qtbot.keyClick(inspector.gimbal, Qt.Key.Key_I)
    assert len(doc.rotation_tracks["arm_rot"]) == 3 and ctx.undo_stack.count() == 1
    assert same_rotation(doc.rotation_tracks["arm_rot"].sample(np.array([0.5]))[0], wanted, 1e-9)


def test_in_the_window_the_viewport_shows_the_pending_rotation_and_I_over_it_keys_it(make_window, qtbot):
    from PySide6.QtGui import QGuiApplication

    window = make_window(_doc())
    screen = QGuiApplication.primaryScreen().availableGeometry()
    window.setGeometry(screen.adjusted(0, 0, -10, -10))   # all of it on the test screen, under the pointer
    window.selection.select_objects(["plane"])
    window.document.set_frame(12)
    inspector = window.rotation_inspector
    window.rotation_dock.raise_()   # its tab in front of Properties
    qtbot.waitUntil(inspector.isVisible)
    inspector.ensure_built()
    qtbot.waitUntil(lambda: inspector.euler_page.angle_fields[0].isVisible())
    type_into(qtbot, inspector.euler_page.angle_fields[0], "30")
    doc = window.document
    assert len(doc.rotation_tracks["plane_rot"]) == 2 and window.undo_stack.count() == 0
    wanted = inspector.shown_quaternion()
    window.viewport.build()
    assert same_rotation(window.viewport._last_pose.objects["plane"].rotation_quaternion, wanted, 1e-9)
    window.properties.refresh()   # the Properties panel shows the pending orientation too, as changed
    spins = window.properties.quat_spins
    assert [s.anim for s in spins] == ["changed"] * 4
    assert same_rotation(np.array([s.value() for s in spins]), wanted, 1e-9)
    QTest.mouseMove(window.viewport, window.viewport.rect().center())
    qtbot.wait(20)
    qtbot.keyClick(QApplication.focusWidget() or window, Qt.Key.Key_I)
    assert window.key_router.last_route == ("window", "insert_key")
    track = doc.rotation_tracks["plane_rot"]
    assert len(track) == 3 and window.undo_stack.count() == 1
    assert same_rotation(track.sample(np.array([0.5]))[0], wanted, 1e-9)
    assert not pending_of(window.editor_context).values(doc)


def test_the_onion_skin_settings_survive_a_new_window(make_window, qtbot, editor_env):
    from animeditor.gui.viewport.onion_header import load_onion_settings

    first = make_window(scene_document())
    header = first.viewport.header
    assert not header.toggle.isChecked()
    qtbot.mouseClick(header.toggle, Left)
    header.before.setValue(5)
    header.step.setValue(3)
    header.keys_mode.trigger()
    assert first.viewport.onion.enabled and first.viewport.onion.mode == "keys"
    first.settings.sync()
    stored = load_onion_settings(editor_env.settings())
    assert (stored.enabled, stored.before, stored.after, stored.step, stored.mode) == (True, 5, 2, 3, "keys")
    second = make_window(scene_document())
    assert second.viewport.onion == first.viewport.onion                     # restored on the next launch
    header2 = second.viewport.header
    assert header2.toggle.isChecked() and header2.before.value() == 5 and header2.step.value() == 3
    assert header2.keys_mode.isChecked()
    qtbot.mouseClick(header2.toggle, Left)                                   # and changes are kept again
    second.settings.sync()
    assert load_onion_settings(editor_env.settings()).enabled is False


def test_unreadable_stored_onion_settings_fall_back_to_the_defaults(editor_env):
    from animeditor.gui.viewport.onion_header import load_onion_settings
    from animeditor.render.onion import OnionSettings

    stored = editor_env.settings()
    for key, value in (("enabled", "maybe"), ("before", "99"), ("after", "1"), ("step", "x"), ("mode", "sideways"),
                       ("opacity", "0.5")):
        stored.setValue("onion/" + key, value)
    assert load_onion_settings(stored) == OnionSettings(after=1, opacity=0.5)
