"""The main window driven with real key and mouse events: keys, outliner, properties, layout, menus."""

import math

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QKeySequence
from PySide6.QtWidgets import QApplication, QMenu

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.render.camera import Camera

from .editor_fixtures import editor_env, make_window, scene_document  # noqa: F401

pytestmark = pytest.mark.gui


def _click_outliner(qtbot, window, object_id, modifier=Qt.KeyboardModifier.NoModifier):
    tree = window.outliner.tree
    rect = tree.visualItemRect(window.outliner.item_for(object_id))
    qtbot.mouseClick(tree.viewport(), Qt.MouseButton.LeftButton, modifier, rect.center())


def _type_into(qtbot, spin, text):
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, text)
    qtbot.keyClick(spin, Qt.Key.Key_Return)


def test_pressing_I_keys_the_selected_object(make_window, qtbot):
    window = make_window(scene_document())
    _click_outliner(qtbot, window, "ball")
    assert window.selection.objects == ("ball",)
    qtbot.keyClick(window, Qt.Key.Key_I)
    doc = window.document
    ball = {c.target: c for c in doc.curves_of("ball").values()}
    expected = {f"ball/{p}[{i}]" for p in ("location", "rotation_euler", "scale") for i in range(3)}
    assert set(ball) == expected and not doc.curves_of("box")
    assert [len(c) for c in ball.values()] == [1] * 9
    assert ball["ball/location[0]"].times[0] == 0.0 and ball["ball/location[0]"].values[0] == -2.0
    assert ball["ball/scale[1]"].values[0] == 1.0
    assert window.undo_stack.count() == 1 and window.is_dirty()


def test_typing_into_an_animated_field_keys_nothing_until_I_with_auto_key_off(make_window, qtbot):
    window = make_window(scene_document())
    _click_outliner(qtbot, window, "ball")
    qtbot.keyClick(window, Qt.Key.Key_I)
    for _ in range(12):
        qtbot.keyClick(window, Qt.Key.Key_Right)
    assert window.document.frame == 12
    assert "Frame 12" in window.time_label.text()
    steps = window.undo_stack.count()
    spin = window.properties.location_spins[0]
    _type_into(qtbot, spin, "1.5")
    # auto-key off (the default): no key is made, the value shows (orange) until the frame changes
    assert window.undo_stack.count() == steps
    assert len(window.document.curve_for("ball/location[0]")[1]) == 1
    assert math.isclose(spin.value(), 1.5) and spin.property("anim") == "changed"
    # I over the field keys it with the value shown: one undo step
    qtbot.keyClick(spin, Qt.Key.Key_I)
    assert window.undo_stack.count() == steps + 1
    curve = window.document.curve_for("ball/location[0]")[1]
    assert len(curve) == 2 and math.isclose(curve.times[1], 0.5)
    assert math.isclose(curve.sample([0.5])[0], 1.5)
    assert spin.property("anim") == "keyed"
    assert window.undo_stack.undoText() == "Insert Keyframe · Ball · Location X"
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert len(window.document.curve_for("ball/location[0]")[1]) == 1
    assert math.isclose(spin.value(), -2.0)


def test_rest_values_show_in_degrees_and_edit_in_radians(make_window, qtbot):
    doc = scene_document()
    from dataclasses import replace

    doc.set_object("box", replace(doc.objects["box"], properties={"rotation_euler": (0.0, math.pi / 2, 0.0)}))
    window = make_window(doc)
    _click_outliner(qtbot, window, "box")
    spins = window.properties.euler_spins
    assert math.isclose(spins[1].value(), 90.0)
    _type_into(qtbot, spins[2], "-45")
    assert np.allclose(window.document.objects["box"].rotation_euler, (0.0, math.pi / 2, -math.pi / 4))
    combo = window.properties.rotation_mode
    combo.setCurrentIndex(combo.findData("quaternion"))
    assert window.document.objects["box"].rotation_mode == "quaternion"
    assert window.properties.quat_spins[0].isVisibleTo(window.properties)
    assert not window.properties.euler_spins[0].isVisibleTo(window.properties)


def test_key_properties_edit_every_selected_key(make_window, qtbot):
    doc = scene_document()
    keys = [Key("a", 0.0, 0.0), Key("b", 0.5, 2.0), Key("c", 1.0, 1.0)]
    doc.set_curve("x", Curve.from_keys("ball/location[0]", keys))
    doc.set_curve("y", Curve.from_keys("ball/location[1]", keys))
    window = make_window(doc)
    window.selection.select_keys([("x", "b"), ("y", "a")])
    panel = window.properties
    assert panel.key_box.isVisible()
    assert "ball/location[0]" in panel.key_label.text() and math.isclose(panel.key_time.value(), 12.0)
    panel.interp.setCurrentIndex(panel.interp.findData("linear"))
    assert window.document.curves["x"].key(1).interp == "linear"
    assert window.document.curves["y"].key(0).interp == "linear"
    assert window.document.curves["x"].key(0).interp == "bezier"
    assert window.undo_stack.count() == 1
    _type_into(qtbot, panel.key_time, "18")
    assert math.isclose(window.document.curves["x"].key(1).time_s, 0.75)
    _type_into(qtbot, panel.key_value, "3.25")
    assert window.document.curves["x"].key(1).value == 3.25


def test_outliner_add_rename_duplicate_delete(make_window, qtbot):
    window = make_window(Document())
    outliner = window.outliner
    sphere = [a for a in outliner.add_menu.actions() if a.text() == "UV Sphere"][0]
    sphere.trigger()
    (oid,) = window.document.objects
    assert window.document.objects[oid].data["mesh"]["primitive"] == "uv_sphere"
    assert window.selection.active_object == oid
    outliner.tree.setFocus()
    qtbot.keyClick(outliner.tree, Qt.Key.Key_F2)
    editor = outliner.tree.focusWidget()
    editor.selectAll()
    qtbot.keyClicks(editor, "Moon")
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: window.document.objects[oid].name == "Moon")
    window.document.set_curve("c", Curve.from_keys(f"{oid}/location[1]", [Key("k", 0.0, 1.0)]))
    outliner.tree.setFocus()
    qtbot.keyClick(outliner.tree, Qt.Key.Key_D, Qt.KeyboardModifier.ShiftModifier)
    assert len(window.document.objects) == 2
    copy = window.selection.active_object
    assert copy != oid and window.document.objects[copy].name.startswith("Moon.")
    assert window.document.curve_for(f"{copy}/location[1]") is not None  # animation came along
    outliner.tree.setFocus()
    qtbot.keyClick(outliner.tree, Qt.Key.Key_Delete)
    assert copy not in window.document.objects and window.document.curve_for(f"{copy}/location[1]") is None
    assert [outliner.tree.topLevelItem(i).text(0) for i in range(outliner.tree.topLevelItemCount())] == ["Moon"]


def test_layout_is_saved_restored_and_reset(make_window, editor_env, qtbot):
    window = make_window(scene_document())
    qtbot.waitUntil(lambda: not window.dope_sheet_dock.visibleRegion().isEmpty())
    assert window.curve_editor_dock.visibleRegion().isEmpty()  # the other tab of the bottom dock
    assert window.tabifiedDockWidgets(window.dope_sheet_dock) == [window.curve_editor_dock, window.clip_dock]
    assert window.clip_dock.visibleRegion().isEmpty()          # the clip editor: the third tab
    qtbot.waitUntil(lambda: window.dope_sheet_dock.height() > 150)
    viewport = window.viewport
    assert viewport.width() > window.width() / 2 and viewport.height() > window.height() / 2
    assert 0.22 < window.dope_sheet_dock.height() / window.height() < 0.42
    window.properties_dock.close()
    window.close()
    again = make_window(scene_document())
    assert not again.properties_dock.isVisible()
    again.actions_.reset_layout.trigger()
    assert again.properties_dock.isVisible() and again.outliner_dock.isVisible()


def test_shortcuts_dialog_lists_every_action_shortcut(make_window):
    # Every menu shortcut is a binding of a key table, and Help lists every table's bindings
    # (tests/gui/test_key_routing.py checks the dialog itself).
    window = make_window(Document())
    rows = window.actions_.shortcut_rows()
    listed = {keys for _editor, _label, keys in rows}
    for menu in window.menuBar().findChildren(QMenu):
        for action in menu.actions():
            if action.shortcuts() and action.menu() is None:
                keys = ", ".join(s.toString(QKeySequence.SequenceFormat.NativeText) for s in action.shortcuts())
                assert keys in listed, action.text()
    by_editor = {(editor, label): keys for editor, label, keys in rows}
    assert by_editor[("Window (everywhere)", "Insert keys on the selected objects at the playhead")] == "I"
    assert by_editor[("3D Viewport", "Frame all objects")] == "Home"
    assert by_editor[("Outliner", "Rename the active object or bone")] == "F2"
    assert by_editor[("Outliner", "Duplicate the selected objects with their animation")] == "Shift+D"
    redo = by_editor[("Window (everywhere)", "Redo")]
    assert "Ctrl+Y" in redo and "Ctrl+Shift+Z" in redo


def test_space_plays_and_pauses(make_window, qtbot):
    window = make_window(scene_document())
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_Space)
    assert window.playback.playing
    qtbot.wait(250)
    qtbot.keyClick(window, Qt.Key.Key_Space)
    assert not window.playback.playing and window.document.time_s > 0.1
    assert "fps" in window.fps_label.text() and "–" not in window.fps_label.text()


def test_copy_paste_keys_with_the_edit_shortcuts(make_window, qtbot):
    doc = scene_document()
    doc.set_curve("x", Curve.from_keys("ball/location[0]", [Key("a", 0.0, 0.0), Key("b", 0.25, 2.0)]))
    window = make_window(doc)
    window.selection.select_keys([("x", "a"), ("x", "b")])
    window.dope_sheet.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_C, Qt.KeyboardModifier.ControlModifier)
    window.document.set_frame(24)
    qtbot.keyClick(window, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    curve = window.document.curves["x"]
    assert np.allclose(curve.times, [0.0, 0.25, 1.0, 1.25]) and np.allclose(curve.values, [0, 2, 0, 2])


def _menu_action(window, menu_title, text):
    """The QAction of the window's menu bar ``menu_title`` ▸ ``text``."""
    for top in window.menuBar().actions():
        if top.text() == menu_title:
            return next(a for a in top.menu().actions() if a.text() == text)
    raise LookupError(menu_title)


def _focus_key_editor(qtbot, window, which):
    editor = window.dope_sheet if which == "dope_sheet" else window.curve_editor
    if which == "curve_editor":
        window.curve_editor_dock.raise_()
    qtbot.waitUntil(editor.isVisible, timeout=2000)
    editor.setFocus()
    qtbot.waitUntil(lambda: editor.focusProxy().hasFocus(), timeout=2000)
    return QApplication.focusWidget()


@pytest.mark.parametrize("which", ["dope_sheet", "curve_editor"])
def test_keys_copied_in_a_key_editor_paste_from_the_edit_menu(make_window, qtbot, which):
    doc = scene_document()
    doc.set_curve("x", Curve.from_keys("ball/location[0]", [Key("a", 0.0, 0.0), Key("b", 0.25, 2.0)]))
    window = make_window(doc)
    window.selection.select_keys([("x", "a"), ("x", "b")])
    focused = _focus_key_editor(qtbot, window, which)
    window.statusBar().clearMessage()
    qtbot.keyClick(focused, Qt.Key.Key_C, Qt.KeyboardModifier.ControlModifier)
    assert window.statusBar().currentMessage() == "Copied 2 keys of Ball · Location X"  # copying says so
    window.document.set_frame(24)
    _menu_action(window, "&Edit", "&Paste").trigger()
    curve = window.document.curves["x"]
    assert np.allclose(curve.times, [0.0, 0.25, 1.0, 1.25]) and np.allclose(curve.values, [0, 2, 0, 2])
    assert window.undo_stack.count() == 1


@pytest.mark.parametrize("which", ["dope_sheet", "curve_editor"])
def test_keys_copied_from_the_edit_menu_paste_in_a_key_editor(make_window, qtbot, which):
    doc = scene_document()
    doc.set_curve("x", Curve.from_keys("ball/location[0]", [Key("a", 0.0, 0.0), Key("b", 0.25, 2.0)]))
    window = make_window(doc)
    window.selection.select_keys([("x", "a"), ("x", "b")])
    _menu_action(window, "&Edit", "&Copy").trigger()
    assert window.statusBar().currentMessage() == "Copied 2 keys of Ball · Location X"
    window.document.set_frame(48)
    focused = _focus_key_editor(qtbot, window, which)
    qtbot.keyClick(focused, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    curve = window.document.curves["x"]
    assert np.allclose(curve.times, [0.0, 0.25, 2.0, 2.25]) and np.allclose(curve.values, [0, 2, 0, 2])
    assert window.undo_stack.count() == 1


def test_euler_filter_removes_a_full_turn_jump(make_window):
    doc = scene_document()
    doc.set_curve("rz", Curve.from_keys("box/rotation_euler[2]", [Key("a", 0.0, math.radians(10.0)),
                                                                   Key("b", 1.0, math.radians(350.0))]))
    window = make_window(doc)
    window.selection.select_objects(["box"])
    action = window.actions_.euler_filter
    assert action.isEnabled()
    action.trigger()
    assert np.allclose(np.degrees(window.document.curves["rz"].values), [10.0, -10.0])
    assert window.undo_stack.count() == 1


def test_export_renders_png_frames_from_the_viewport_camera(make_window, tmp_path):
    from PySide6.QtGui import QImage

    from animeditor.gui.app.export_dialog import ExportSettings, run_export

    window = make_window(scene_document())
    assert window.actions_.export.isEnabled()
    window.viewport.set_camera(Camera(target=(2.0, 0.5, 0.0), distance=3.0))  # the box fills the view
    out = tmp_path / "frames"
    assert run_export(window, ExportSettings(str(out), 64, 48, 0, 2)) == 3
    files = sorted(p.name for p in out.iterdir())
    assert files == ["frame_0000.png", "frame_0001.png", "frame_0002.png"]
    image = QImage(str(out / "frame_0001.png"))
    assert (image.width(), image.height()) == (64, 48)
    centre, corner = image.pixelColor(32, 24), image.pixelColor(1, 1)
    assert centre != corner  # the box in the middle, background at the edge
    assert window.document.view["camera"]["target"] == [2.0, 0.5, 0.0]
    assert window.viewport.paint_count > 0 and window.viewport.gl_error is None


def test_new_document_reaches_every_view(make_window, qtbot):
    window = make_window(scene_document())
    window.selection.select_objects(["ball"])
    fresh = Document()
    window.set_document(fresh)
    assert window.viewport.document is fresh and window.outliner.document is fresh
    assert window.properties.document is fresh and window.playback.document is fresh
    assert window.selection.objects == () and window.undo_stack.count() == 0
    assert window.outliner.tree.topLevelItemCount() == 0


def test_colour_button_sets_linear_rgb_as_one_step(make_window, qtbot):
    from PySide6.QtGui import QColor

    window = make_window(scene_document())
    _click_outliner(qtbot, window, "box")
    window.properties.ask_color = lambda initial: QColor(255, 128, 0)
    qtbot.mouseClick(window.properties.color_button, Qt.MouseButton.LeftButton)
    r, g, b, a = window.document.objects["box"].value("color")
    srgb_to_linear = lambda c: c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4  # noqa: E731
    assert np.allclose((r, g, b), (1.0, srgb_to_linear(128 / 255), 0.0)) and a == 1.0
    assert window.undo_stack.count() == 1


def test_undo_history_shows_the_steps(make_window, qtbot):
    window = make_window(scene_document())
    window.outliner.add("cube")
    window.outliner.add("plane")
    window.actions_.undo_history.trigger()
    assert window.undo_dock.isVisible()
    view = window.undo_history.view
    assert view.model().rowCount() == 3  # <original> + two steps
    view.setCurrentIndex(view.model().index(1, 0))  # click back to after the first step
    assert len(window.document.objects) == 4 and window.undo_stack.index() == 1


def test_curve_editor_is_built_when_its_tab_is_shown(make_window, qtbot):
    window = make_window(scene_document())
    qtbot.wait(50)
    assert window._curve_editor is None  # hidden behind the dope sheet: not built yet
    window.curve_editor_dock.raise_()
    qtbot.waitUntil(lambda: window._curve_editor is not None, timeout=2000)
    assert window.curve_editor_dock.widget() is window._curve_editor
    assert window.curve_editor.document is window.document
    fresh = Document()
    window.set_document(fresh)
    qtbot.waitUntil(lambda: window._curve_editor is not None and window._curve_editor.document is fresh,
                    timeout=2000)


def test_export_to_an_unknown_format_says_so(make_window, tmp_path):
    from animeditor.gui.app.export_dialog import ExportSettings, run_export

    window = make_window(scene_document())
    errors = []
    window.file_actions.show_error = lambda title, text: errors.append(text)
    assert run_export(window, ExportSettings(str(tmp_path / "movie.txt"), 32, 32, 0, 1)) is None
    assert errors and ".txt" in errors[0] and "Nothing was written" in errors[0]


def test_frame_rate_menu_and_loop_toggle(make_window):
    window = make_window(scene_document())
    thirty = [a for a in window.actions_.fps_menu.actions() if a.data() == 30.0][0]
    thirty.trigger()
    assert window.document.fps == 30.0 and window.undo_stack.count() == 1
    assert "@ 30 fps" in window.time_label.text()
    window.undo_stack.undo()
    assert window.document.fps == 24.0
    window.actions_.loop.trigger()
    assert window.playback.loop is False


def _quaternion_ball(doc):
    from animeditor.core.rotation.track import RotationTrack
    from animeditor.core.scene_object import SceneObject

    ball = doc.objects["ball"]
    doc.set_object("ball", SceneObject(name=ball.name, kind=ball.kind, data=ball.data, rotation_mode="quaternion",
                                       properties=dict(ball.properties)))
    half = math.sqrt(0.5)
    doc.set_rotation_track("spin", RotationTrack.from_keys("ball/rotation_quaternion", [
        ("q0", 0.0, (1.0, 0.0, 0.0, 0.0), "slerp"), ("q1", 0.5, (half, 0.0, half, 0.0), "slerp")]))
    doc.set_curve("x", Curve.from_keys("ball/location[0]", [Key("a", 0.0, 0.0), Key("b", 0.25, 2.0)]))
    return doc


def test_the_edit_menu_copies_cuts_and_pastes_rotation_track_keys_too(make_window, qtbot):
    # Ctrl+C over the dope sheet took the track keys; Edit ▸ Copy / Cut / Paste / Delete take them too.
    window = make_window(_quaternion_ball(scene_document()))
    doc = window.document
    window.selection.select_keys([("x", "a"), ("x", "b"), ("spin", "q0"), ("spin", "q1")])
    window.statusBar().clearMessage()
    _menu_action(window, "&Edit", "&Copy").trigger()
    assert window.statusBar().currentMessage() == "Copied 4 keys of Ball (2 channels)"
    doc.set_frame(24)
    _menu_action(window, "&Edit", "&Paste").trigger()
    assert np.allclose(doc.curves["x"].times, [0.0, 0.25, 1.0, 1.25])
    np.testing.assert_allclose(doc.rotation_tracks["spin"].times, [0.0, 0.5, 1.0, 1.5])
    assert window.undo_stack.count() == 1
    window.selection.select_keys([("spin", "q0"), ("spin", "q1")])
    _menu_action(window, "&Edit", "Cu&t").trigger()
    np.testing.assert_allclose(doc.rotation_tracks["spin"].times, [1.0, 1.5])
    assert window.undo_stack.count() == 2
    window.dope_sheet.setFocus()
    _menu_action(window, "&Edit", "Select &All").trigger()
    assert {("spin", k) for k in doc.rotation_tracks["spin"].key_ids} <= window.selection.keys
    _menu_action(window, "&Edit", "&Delete").trigger()
    assert "spin" not in doc.rotation_tracks and "x" not in doc.curves
    window.undo_stack.undo()
    assert len(doc.rotation_tracks["spin"]) == 2
