"""Number fields as Blender's (gui.fields) in the properties panel and the rotation inspector, driven
with real mouse, key and wheel events; auto-key off and on."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QContextMenuEvent, QGuiApplication, QMouseEvent, QUndoStack, QWheelEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QMenu

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.evaluate import evaluate
from animeditor.gui.context import EditorContext
from animeditor.gui.fields.pending import displayed, pending_of
from animeditor.gui.panels.properties_panel import PropertiesPanel
from animeditor.gui.selection import Selection

from .editor_fixtures import editor_env, make_window, scene_document  # noqa: F401 - fixtures

pytestmark = pytest.mark.gui

Left = Qt.MouseButton.LeftButton
NoMod = Qt.KeyboardModifier.NoModifier


def _animated_document():
    """The scene with Ball's location X keyed at frames 0 and 24 (-2 → 2)."""
    doc = scene_document()
    doc.set_curve("ball_x", Curve.from_keys("ball/location[0]", [Key("a", 0.0, -2.0), Key("b", 1.0, 2.0)]))
    return doc


@pytest.fixture
def make_panel(qtbot, qapp):
    made = []

    def make(doc=None):
        doc = doc if doc is not None else scene_document()
        ctx = EditorContext(doc, QUndoStack(), Selection())
        ctx.selection.select_objects(["ball"])
        panel = PropertiesPanel(ctx)
        panel.resize(420, 700)
        qtbot.addWidget(panel)
        panel.show()
        qtbot.waitExposed(panel)
        panel.activateWindow()   # focus moves between its fields (a click elsewhere ends an edit)
        qtbot.waitUntil(panel.isActiveWindow)
        made.append(panel)
        return panel, ctx

    yield make
    for panel in made:
        panel.close()
        panel.deleteLater()
    qapp.processEvents()


def type_into(qtbot, field, text):
    """Click the field (a click without a drag starts typing, the value all selected), type, Enter."""
    qtbot.mouseClick(field, Left)
    assert field.is_editing()
    qtbot.keyClicks(field, text)
    qtbot.keyClick(field, Qt.Key.Key_Return)


def drag(qtbot, field, dx, modifier=NoMod, steps=8):
    """Press on the field, move right by ``dx`` pixels in ``steps`` moves (with ``modifier`` held, as
    the window system reports it on each move), release."""
    start = QPoint(field.width() // 2, field.height() // 2)
    qtbot.mousePress(field, Left, modifier, start)
    for i in range(1, steps + 1):
        pos = QPointF(start + QPoint(round(dx * i / steps), 0))
        QApplication.sendEvent(field, QMouseEvent(QEvent.Type.MouseMove, pos, QPointF(field.mapToGlobal(pos)),
                                                  Qt.MouseButton.NoButton, Left, modifier))
    qtbot.mouseRelease(field, Left, modifier, start + QPoint(dx, 0))


def ctrl_wheel(field, notches, modifiers=Qt.KeyboardModifier.ControlModifier):
    pos = QPointF(field.width() / 2, field.height() / 2)
    event = QWheelEvent(pos, QPointF(field.mapToGlobal(pos.toPoint())), QPoint(0, 0), QPoint(0, 120 * notches),
                        Qt.MouseButton.NoButton, modifiers, Qt.ScrollPhase.NoScrollPhase, False)
    QApplication.sendEvent(field, event)


# ----------------------------------------------------------------------------- typing
def test_an_expression_typed_and_entered_applies_its_value_as_one_step(qtbot, make_panel):
    panel, ctx = make_panel()
    field = panel.location_spins[2]
    type_into(qtbot, field, "1+1")
    assert ctx.document.objects["ball"].value("location")[2] == 2.0
    assert ctx.undo_stack.count() == 1 and ctx.undo_stack.undoText() == "Set Ball · Location Z"
    assert not field.is_editing() and field.text() == "Z 2.000 m"
    for text, expected in (("2*pi", 2 * math.pi), ("--1", 1.0), ("-(-3)", 3.0), ("sqrt(2)", math.sqrt(2)),
                           ("tau/2", math.pi), ("e", math.e), ("20cm", 0.2), ("1m + 50 cm", 1.5)):
        type_into(qtbot, field, text)
        assert ctx.document.objects["ball"].value("location")[2] == pytest.approx(expected)


def test_invalid_text_changes_nothing_and_says_why_in_red(qtbot, make_panel):
    panel, ctx = make_panel()
    field = panel.location_spins[0]
    before = ctx.document.objects["ball"].value("location")
    type_into(qtbot, field, "abc")
    assert ctx.document.objects["ball"].value("location") == before and ctx.undo_stack.count() == 0
    assert field.invalid_reason() == "unknown name 'abc' (at column 1)"
    assert "unknown name 'abc'" in field.toolTip()
    assert field.palette().base().color().name() == "#8a2525"   # red
    assert not field.is_editing() and field.value() == -2.0 and field.text() == "X -2.000 m"
    type_into(qtbot, field, "90deg")   # degrees are not a length
    assert "unknown unit 'deg'" in field.invalid_reason() and ctx.undo_stack.count() == 0
    type_into(qtbot, field, "-1.5")    # a good value: applied, no longer red
    assert ctx.document.objects["ball"].value("location")[0] == -1.5 and not field.invalid_reason()
    assert field.palette().base().color().name() != "#8a2525"


def test_escape_restores_the_old_value_and_click_away_applies(qtbot, make_panel):
    panel, ctx = make_panel()
    field = panel.location_spins[1]
    qtbot.mouseClick(field, Left)
    qtbot.keyClicks(field, "7")
    qtbot.keyClick(field, Qt.Key.Key_Escape)
    assert field.value() == 0.5 and ctx.undo_stack.count() == 0
    qtbot.mouseDClick(field, Left)
    assert field.is_editing()
    qtbot.keyClick(field, Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
    qtbot.keyClicks(field, "3*2")
    qtbot.mouseClick(panel.location_spins[2], Left)   # click elsewhere: the edit applies
    assert ctx.document.objects["ball"].value("location")[1] == 6.0 and ctx.undo_stack.count() == 1
    assert panel.location_spins[2].is_editing()
    qtbot.keyClick(panel.location_spins[2], Qt.Key.Key_Escape)


def test_angle_fields_read_degrees_and_radians(qtbot, make_panel):
    panel, ctx = make_panel()
    field = panel.euler_spins[0]
    type_into(qtbot, field, "90deg")
    assert ctx.document.objects["ball"].value("rotation_euler")[0] == pytest.approx(math.pi / 2)
    assert field.text() == "X 90.00°"
    type_into(qtbot, field, "45°")
    assert ctx.document.objects["ball"].value("rotation_euler")[0] == pytest.approx(math.pi / 4)
    type_into(qtbot, field, "pi rad")
    assert ctx.document.objects["ball"].value("rotation_euler")[0] == pytest.approx(math.pi)
    type_into(qtbot, field, "-30")
    assert ctx.document.objects["ball"].value("rotation_euler")[0] == pytest.approx(-math.pi / 6)


# ----------------------------------------------------------------------------- mouse and wheel
def test_dragging_scrubs_the_value_in_one_undo_step(qtbot, make_panel):
    panel, ctx = make_panel()
    field = panel.location_spins[0]
    drag(qtbot, field, 50)
    x = ctx.document.objects["ball"].value("location")[0]
    assert x == pytest.approx(-2.0 + 50 * 0.2 * 0.1)   # 0.2 steps per pixel, step 0.1
    assert not field.is_editing()   # a drag is not a click: no typing
    assert ctx.undo_stack.count() == 1
    ctx.undo_stack.undo()
    assert ctx.document.objects["ball"].value("location")[0] == -2.0
    drag(qtbot, field, 50, Qt.KeyboardModifier.ShiftModifier)   # fine
    assert ctx.document.objects["ball"].value("location")[0] == pytest.approx(-2.0 + 0.1)
    drag(qtbot, field, 23, Qt.KeyboardModifier.ControlModifier)   # snapped to the step
    x = ctx.document.objects["ball"].value("location")[0]
    assert x == pytest.approx(round((-1.9 + 23 * 0.02) / 0.1) * 0.1)
    assert ctx.undo_stack.count() == 2


def test_ctrl_wheel_steps_and_the_plain_wheel_does_nothing(qtbot, make_panel):
    panel, ctx = make_panel()
    field = panel.location_spins[0]
    ctrl_wheel(field, 1, Qt.KeyboardModifier.NoModifier)
    assert ctx.document.objects["ball"].value("location")[0] == -2.0 and ctx.undo_stack.count() == 0
    ctrl_wheel(field, 2)
    assert ctx.document.objects["ball"].value("location")[0] == pytest.approx(-1.8)
    ctrl_wheel(field, -1, Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    assert ctx.document.objects["ball"].value("location")[0] == pytest.approx(-1.81)


# ----------------------------------------------------------------------------- menu and tooltip
def _menu_action(qtbot, field, name):
    """Right-click the field and click the menu item ``name``; False (menu closed) if it is disabled."""
    pos = QPoint(field.width() // 2, field.height() // 2)
    qtbot.mouseClick(field, Qt.MouseButton.RightButton, pos=pos)
    # what the window system sends after a right click (QTest's click does not make it)
    QApplication.sendEvent(field, QContextMenuEvent(QContextMenuEvent.Reason.Mouse, pos, field.mapToGlobal(pos)))
    qtbot.waitUntil(lambda: isinstance(QApplication.activePopupWidget(), QMenu))
    menu = QApplication.activePopupWidget()
    action = next(a for a in menu.actions() if a.objectName() == name)
    if not action.isEnabled():
        menu.close()
        return False
    qtbot.mouseClick(menu, Left, pos=menu.actionGeometry(action).center())
    qtbot.waitUntil(lambda: QApplication.activePopupWidget() is None)
    return True


def test_right_click_menu_keys_and_copies(qtbot, make_panel):
    panel, ctx = make_panel()
    doc = ctx.document
    field = panel.location_spins[2]
    assert "Ball · Location Z" in field.toolTip() and "ball/location[2]" in field.toolTip()
    assert "Insert Keyframe: I" in field.toolTip()
    assert not _menu_action(qtbot, field, "delete_keyframe")   # nothing keyed yet
    assert _menu_action(qtbot, field, "insert_keyframe")
    assert [c.target for c in doc.curves.values()] == ["ball/location[2]"]   # only that property
    assert field.anim == "keyed" and field.palette().base().color().name() == "#7a6a1c"
    assert ctx.undo_stack.undoText() == "Insert Keyframe · Ball · Location Z"
    doc.set_frame(12)
    assert field.anim == "animated" and field.palette().base().color().name() == "#2f5a33"
    assert _menu_action(qtbot, field, "insert_keyframe")
    assert len(doc.curve_for("ball/location[2]")[1]) == 2
    assert _menu_action(qtbot, field, "delete_keyframe")
    assert len(doc.curve_for("ball/location[2]")[1]) == 1
    assert _menu_action(qtbot, field, "copy_data_path")
    assert QGuiApplication.clipboard().text() == "ball/location[2]"
    type_into(qtbot, panel.location_spins[1], "1.25")
    assert _menu_action(qtbot, panel.location_spins[1], "copy_value")
    assert QGuiApplication.clipboard().text() == "1.25"
    assert _menu_action(qtbot, panel.location_spins[0], "paste_value")
    assert doc.objects["ball"].value("location")[0] == 1.25
    assert _menu_action(qtbot, field, "clear_keyframes")
    assert doc.curve_for("ball/location[2]") is None and doc.objects["ball"].value("location")[2] == 0.0
    assert ctx.undo_stack.undoText() == "Clear Keyframes · Ball · Location Z"


def test_I_with_the_field_focused_keys_that_property_only(qtbot, make_panel):
    panel, ctx = make_panel()
    field = panel.scale_spins[1]
    qtbot.mouseClick(panel.location_spins[0], Left)
    qtbot.keyClick(panel.location_spins[0], Qt.Key.Key_Escape)
    field.setFocus()
    qtbot.keyClick(field, Qt.Key.Key_I)
    assert [c.target for c in ctx.document.curves.values()] == ["ball/scale[1]"]
    qtbot.keyClick(field, Qt.Key.Key_I, Qt.KeyboardModifier.AltModifier)   # Alt+I deletes it again
    assert ctx.document.curve_for("ball/scale[1]") is None


# ----------------------------------------------------------------------------- auto-key
def test_auto_key_off_edits_show_until_the_frame_changes_and_I_keys_them(qtbot, make_panel):
    panel, ctx = make_panel(_animated_document())
    doc = ctx.document
    doc.set_frame(6)
    field = panel.location_spins[0]
    assert field.anim == "animated" and field.value() == pytest.approx(float(doc.curves["ball_x"].sample([0.25])[0]))
    type_into(qtbot, field, "0")
    assert len(doc.curves["ball_x"]) == 2 and ctx.undo_stack.count() == 0   # no key made silently
    assert field.value() == 0.0 and field.anim == "changed"
    assert field.palette().base().color().name() == "#8a5216"   # orange
    with displayed(ctx, doc):   # what the viewport evaluates
        assert evaluate(doc, doc.time_s).objects["ball"].location[0] == 0.0
    assert evaluate(doc, doc.time_s).objects["ball"].location[0] != 0.0   # sampling/exports never see it
    drag(qtbot, field, 10)   # scrubbing a pending value stays pending
    assert ctx.undo_stack.count() == 0 and field.value() == pytest.approx(0.2)
    doc.set_frame(7)   # the frame changes: the pending value is gone
    assert field.anim == "animated" and field.value() == pytest.approx(float(doc.curves["ball_x"].sample([7 / 24])[0]))
    doc.set_frame(6)
    assert field.anim == "animated"
    type_into(qtbot, field, "0.5")
    field.setFocus()
    qtbot.keyClick(field, Qt.Key.Key_I)
    curve = doc.curves["ball_x"]
    assert len(curve) == 3 and curve.sample([0.25])[0] == pytest.approx(0.5) and ctx.undo_stack.count() == 1
    assert field.anim == "keyed"


def test_auto_key_off_a_property_without_keys_just_changes(qtbot, make_panel):
    panel, ctx = make_panel(_animated_document())
    type_into(qtbot, panel.location_spins[1], "4")
    assert ctx.document.objects["ball"].value("location")[1] == 4.0 and ctx.undo_stack.count() == 1
    assert len(ctx.document.curves) == 1


def test_auto_key_on_keys_only_the_edited_property(qtbot, make_panel):
    panel, ctx = make_panel(_animated_document())
    ctx.auto_key = True
    doc = ctx.document
    doc.set_frame(6)
    type_into(qtbot, panel.location_spins[0], "0")
    assert len(doc.curves["ball_x"]) == 3 and doc.curves["ball_x"].sample([0.25])[0] == 0.0
    type_into(qtbot, panel.scale_spins[2], "2")
    assert sorted(c.target for c in doc.curves.values()) == ["ball/location[0]", "ball/scale[2]"]
    assert ctx.undo_stack.count() == 2 and ctx.undo_stack.undoText() == "Set Ball · Scale Z"
    ctx.auto_key_only_animated = True   # the preference: only properties that have keys get keys
    type_into(qtbot, panel.location_spins[1], "3")
    assert sorted(c.target for c in doc.curves.values()) == ["ball/location[0]", "ball/scale[2]"]
    assert doc.objects["ball"].value("location")[1] == 3.0


def test_pending_values_show_in_the_window_viewport(make_window, qtbot):
    window = make_window(_animated_document())
    window.selection.select_objects(["ball"])
    window.document.set_frame(6)
    field = window.properties.location_spins[0]
    qtbot.waitUntil(field.isVisible)
    type_into(qtbot, field, "1.5")
    assert window.undo_stack.count() == 0
    pose = window.viewport._last_pose if window.viewport.build() is not None else None
    assert pose.objects["ball"].location[0] == pytest.approx(1.5)
    window.document.set_frame(7)
    window.viewport.build()
    assert window.viewport._last_pose.objects["ball"].location[0] == pytest.approx(
        float(window.document.curves["ball_x"].sample([7 / 24])[0]))
    assert not pending_of(window.editor_context).values(window.document)


# ----------------------------------------------------------------------------- the rotation inspector
def test_the_inspector_with_auto_key_keys_only_the_changed_channel(qtbot):
    from animeditor.core.scene_object import SceneObject
    from animeditor.gui.inspector.rotation_inspector import RotationInspector

    doc = scene_document()
    doc.set_object("plane", SceneObject("Airplane", kind="mesh", rotation_mode="xyz",
                                        properties={"rotation_euler": (0.1, 0.2, 0.3)},
                                        data={"mesh": {"primitive": "airplane"}}))
    for k in range(3):
        doc.set_curve(f"r{k}", Curve.from_keys(f"plane/rotation_euler[{k}]",
                                               [Key("a", 0.0, 0.1 * (k + 1)), Key("b", 1.0, 0.5)]))
    ctx = EditorContext(doc, QUndoStack(), Selection())
    ctx.selection.select_objects(["plane"])
    inspector = RotationInspector(ctx)
    inspector.resize(360, 760)
    qtbot.addWidget(inspector)
    inspector.show()
    qtbot.waitExposed(inspector)
    assert inspector.display_order == "xyz"   # the object's own order, not XYZ
    assert inspector.euler_page.order.currentText() == "xyz (extrinsic · Blender XYZ)"
    doc.set_frame(12)
    field = inspector.euler_page.angle_fields[1]
    assert field.target == "plane/rotation_euler[1]" and field.anim == "animated"
    # auto-key off: nothing keyed, the angle pending
    type_into(qtbot, field, "40")
    assert [len(doc.curves[f"r{k}"]) for k in range(3)] == [2, 2, 2] and ctx.undo_stack.count() == 0
    assert field.value() == pytest.approx(40.0) and field.anim == "changed"
    doc.set_frame(13)
    doc.set_frame(12)
    ctx.auto_key = True
    type_into(qtbot, field, "40")
    assert [len(doc.curves[f"r{k}"]) for k in range(3)] == [2, 3, 2]   # only Y keyed
    assert doc.curves["r1"].sample([0.5])[0] == pytest.approx(math.radians(40))
    assert ctx.undo_stack.count() == 1 and ctx.undo_stack.undoText() == "Set Airplane · Rotation Y"
    # a quaternion typed for the Euler object, auto-key off: the animated angles are pending, no key
    ctx.auto_key = False
    doc.set_frame(18)
    inspector.tabs.setCurrentWidget(inspector.quat_page)
    type_into(qtbot, inspector.quat_page.fields[0], "0.5")
    assert [len(doc.curves[f"r{k}"]) for k in range(3)] == [2, 3, 2] and ctx.undo_stack.count() == 1
    assert all(f.anim == "changed" for f in inspector.euler_page.angle_fields)
    inspector.close()


def test_I_over_a_field_keys_that_property_whatever_has_focus(make_window, qtbot):
    """The window's key router sends I to the number field under the mouse (its "properties" table)."""
    window = make_window(scene_document())
    window.selection.select_objects(["ball"])
    field = window.properties.location_spins[2]
    qtbot.waitUntil(field.isVisible)
    screen = QGuiApplication.primaryScreen().availableGeometry()
    window.setGeometry(screen.adjusted(0, 0, -10, -10))   # all of it on the test screen, under the pointer
    qtbot.waitUntil(lambda: screen.contains(field.mapToGlobal(field.rect().center())))
    window.viewport.setFocus()
    QTest.mouseMove(field, field.rect().center())
    qtbot.wait(20)
    assert window.key_router.editor_under_mouse() is field
    qtbot.keyClick(QApplication.focusWidget() or window, Qt.Key.Key_I)
    assert [c.target for c in window.document.curves.values()] == ["ball/location[2]"]
    assert window.undo_stack.undoText() == "Insert Keyframe · Ball · Location Z"


# ----------------------------------------------------------------------------- the preference
def test_the_only_animated_preference_is_stored_and_applied(make_window, qtbot, tmp_path):
    from PySide6.QtCore import QSettings

    from animeditor.gui.app.preferences import Preferences, PreferencesDialog

    settings = QSettings(str(tmp_path / "prefs.ini"), QSettings.Format.IniFormat)
    assert Preferences.load(settings).auto_key_only_animated is False   # Blender's default: key anything
    dialog = PreferencesDialog(Preferences())
    qtbot.addWidget(dialog)
    dialog.show()
    box = dialog.auto_key_only_animated
    assert box.text() == "Auto-key only on animated channels" and not box.isChecked()
    qtbot.mouseClick(box, Left, pos=QPoint(8, box.height() // 2))
    prefs = dialog.preferences()
    assert prefs.auto_key_only_animated is True
    prefs.store(settings)
    settings.sync()
    again = QSettings(str(tmp_path / "prefs.ini"), QSettings.Format.IniFormat)
    assert Preferences.load(again).auto_key_only_animated is True
    window = make_window(scene_document())
    assert window.editor_context.auto_key_only_animated is False
    window.apply_preferences(prefs)
    assert window.editor_context.auto_key_only_animated is True


# ----------------------------------------------------------------------------- edit_property
def test_edit_property_on_a_bone_follows_auto_key(qtbot):
    from animeditor.core.scene_object import SceneObject
    from animeditor.core.skeleton.armature import armature_of
    from animeditor.gui.object_commands import clear_property_keys, delete_property_key, edit_property, key_property

    doc = scene_document()
    doc.set_object("rig", SceneObject("Rig", kind="armature", data={"armature": {"bones": [
        {"name": "arm", "parent": None, "length": 1.0, "rotation_mode": "xyz"}]}}))
    doc.set_curve("rz", Curve.from_keys("rig/bones[arm]/rotation_euler[2]", [Key("a", 0.0, 0.0), Key("b", 1.0, 1.0)]))
    ctx = EditorContext(doc, QUndoStack(), Selection())
    owner = "rig/bones[arm]"
    doc.set_frame(12)
    assert edit_property(ctx, owner, "rotation_euler", {2: 0.25}) == "pending"
    assert len(doc.curves["rz"]) == 2 and ctx.undo_stack.count() == 0
    assert pending_of(ctx).values(doc) == {"rig/bones[arm]/rotation_euler[2]": 0.25}
    from animeditor.core.rotation.euler import quat_from_euler
    from animeditor.core.rotation.quaternion import angle_between

    with displayed(ctx, doc):   # the viewport's evaluation shows the pending angle (rest rotation: identity)
        shown = evaluate(doc, doc.time_s).armatures["rig"]
    keyed = evaluate(doc, doc.time_s).armatures["rig"]
    i = shown.index["arm"]
    assert float(angle_between(shown.local_rotation[i], quat_from_euler(np.array([0, 0, 0.25]), "xyz"))) < 1e-9
    assert float(angle_between(keyed.local_rotation[i], quat_from_euler(np.array([0, 0, 0.5]), "xyz"))) < 1e-6
    assert edit_property(ctx, owner, "location", {0: 0.5}) == "set"   # not animated: the rest value, one step
    assert armature_of(doc.objects["rig"]).bone("arm").value("location")[0] == 0.5 and ctx.undo_stack.count() == 1
    assert pending_of(ctx).values(doc) == {"rig/bones[arm]/rotation_euler[2]": 0.25}   # kept across that edit
    assert key_property(ctx, "rig/bones[arm]/rotation_euler[2]")   # I: the pending value
    assert doc.curves["rz"].sample([0.5])[0] == pytest.approx(0.25) and not pending_of(ctx).values(doc)
    assert ctx.undo_stack.undoText() == "Insert Keyframe · Rig ▸ arm · Rotation Z"
    ctx.auto_key = True
    assert edit_property(ctx, owner, "scale", {1: 2.0}) == "keyed"   # auto-key on: a new curve, one key
    assert doc.curve_for("rig/bones[arm]/scale[1]")[1].values.tolist() == [2.0]
    assert delete_property_key(ctx, "rig/bones[arm]/scale[1]")   # the last key: the curve goes, the value stays
    assert doc.curve_for("rig/bones[arm]/scale[1]") is None
    assert armature_of(doc.objects["rig"]).bone("arm").value("scale")[1] == 2.0
    assert clear_property_keys(ctx, "rig/bones[arm]/rotation_euler[2]")
    assert doc.curve_for("rig/bones[arm]/rotation_euler[2]") is None
    assert armature_of(doc.objects["rig"]).bone("arm").value("rotation_euler")[2] == pytest.approx(0.25)


def test_a_locked_channel_is_grey_and_refuses_edits(qtbot, make_panel):
    doc = _animated_document()
    doc.set_curve("ball_x", doc.curves["ball_x"].replace(lock=True))
    panel, ctx = make_panel(doc)
    field = panel.location_spins[0]
    assert field.anim == "locked" and field.palette().base().color().name() == "#3a3a3a"
    assert "Locked channel" in field.toolTip()
    qtbot.mouseClick(field, Left)
    assert not field.is_editing()          # no typing
    drag(qtbot, field, 40)
    assert field.value() == -2.0 and ctx.undo_stack.count() == 0   # no scrubbing
    field.setFocus()
    qtbot.keyClick(field, Qt.Key.Key_I)   # and no key: the channel's keys are locked
    assert len(doc.curves["ball_x"]) == 2 and ctx.undo_stack.count() == 0
