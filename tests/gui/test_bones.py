"""Bones in the editor, driven with real mouse and key events: selecting a bone in the outliner and
in the viewport, posing it in the properties panel, keying it with I, its channels in the dope sheet
and the curve editor, undo; adding, renaming and deleting bones; binding a mesh with automatic
weights and the weight view; the rotation inspector, the Euler filter and the interpolation lab on a
bone."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.scene_object import SceneObject
from animeditor.core.skeleton.armature import armature_of
from animeditor.core.skeleton.skin import skin_of

from .editor_fixtures import editor_env, make_window  # noqa: F401

pytestmark = pytest.mark.gui

LEFT = Qt.MouseButton.LeftButton
NO_MOD = Qt.KeyboardModifier.NoModifier
CTRL = Qt.KeyboardModifier.ControlModifier


def rig_document(*, skinned: bool = False) -> Document:
    """An armature 'rig' with two bones along +Y (upper: quaternion mode, lower: xyz) whose lower bone
    turns about Z over the first second, and a cylinder 'arm' around them (skinned if asked)."""
    bones = [{"name": "upper", "parent": None, "rest": {"location": [0, -1, 0]}, "length": 1.0},
             {"name": "lower", "parent": "upper", "rest": {"location": [0, 1, 0]}, "length": 1.0,
              "rotation_mode": "xyz"}]
    objects = {
        "rig": SceneObject(name="Rig", kind="armature", data={"armature": {"bones": bones}}),
        "arm": SceneObject(name="Arm", kind="mesh", data={"mesh": {"primitive": "cylinder", "radius": 0.25,
                                                                    "depth": 2.0, "sides": 12, "rings": 8}}),
    }
    curves = {"c1": Curve.from_keys("rig/bones[lower]/rotation_euler[2]",
                                    [Key("a", 0.0, 0.0, interp="linear"), Key("b", 1.0, 1.5, interp="linear")])}
    doc = Document.from_parts(fps=24.0, frame_range=(0, 24), objects=objects, curves=curves)
    if skinned:
        from animeditor.core.skeleton.edits import bind_with_automatic_weights
        from animeditor.render.mesh_cache import object_mesh

        doc = Document.from_parts(fps=24.0, frame_range=(0, 24), curves=curves, objects={
            **objects, "arm": bind_with_automatic_weights(doc, "arm", "rig", object_mesh(doc, "arm"))[("objects", "arm")]})
    return doc


@pytest.fixture
def window(make_window, qtbot):
    win = make_window(rig_document())
    qtbot.waitUntil(lambda: win.viewport.paint_count > 0, timeout=5000)
    return win


def _click_item(qtbot, tree, item, modifier=NO_MOD):
    rect = tree.visualItemRect(item)
    qtbot.mouseClick(tree.viewport(), LEFT, modifier, rect.center())


def _type_into(qtbot, spin, text):
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, text)
    qtbot.keyClick(spin, Qt.Key.Key_Return)


def _projected(viewport, point) -> QPoint:
    cam = viewport.camera
    w, h = viewport.width(), viewport.height()
    clip = cam.projection_matrix(w / h) @ cam.view_matrix() @ np.append(point, 1.0)
    ndc = clip[:3] / clip[3]
    return QPoint(round((ndc[0] + 1) / 2 * w), round((1 - ndc[1]) / 2 * h))


def _bone_midpoint(window, bone):
    (seg,) = [s for s in window.viewport.bone_segments() if s[1] == bone]
    return 0.5 * (np.asarray(seg[2]) + np.asarray(seg[3]))


def test_outliner_shows_bones_under_the_armature_and_a_click_selects_one(window, qtbot):
    outliner = window.outliner
    rig = outliner.item_for("rig")
    upper = outliner.bone_item("rig", "upper")
    lower = outliner.bone_item("rig", "lower")
    assert upper.parent() is rig and lower.parent() is upper  # the bone tree under the armature
    _click_item(qtbot, outliner.tree, lower)
    assert window.selection.active_bone == ("rig", "lower")
    assert window.selection.active_object == "rig"
    assert "lower" in window.selection_label.text()
    assert window.properties.bone_panel.isVisible() and window.properties.bone_panel.name_edit.text() == "lower"
    assert not window.properties.object_box.isVisible()
    # clicking an object clears the bones
    _click_item(qtbot, outliner.tree, outliner.item_for("arm"))
    assert window.selection.bones == () and window.selection.objects == ("arm",)


def test_clicking_a_bone_in_the_viewport_selects_it(window, qtbot):
    vp = window.viewport
    vp.frame_all()
    qtbot.waitUntil(lambda: vp.paint_count > 1, timeout=5000)
    qtbot.mouseClick(vp, LEFT, NO_MOD, _projected(vp, _bone_midpoint(window, "upper")))
    assert window.selection.active_bone == ("rig", "upper")
    assert window.outliner.bone_item("rig", "upper").isSelected()
    qtbot.mouseClick(vp, LEFT, CTRL, _projected(vp, _bone_midpoint(window, "lower")))
    assert window.selection.bones == (("rig", "upper"), ("rig", "lower"))
    qtbot.mouseClick(vp, LEFT, NO_MOD, QPoint(5, 5))  # empty space
    assert window.selection.bones == () and window.selection.objects == ()


def test_pose_a_bone_in_the_properties_key_it_with_I_see_it_in_the_dope_sheet_and_undo(window, qtbot):
    doc = window.document
    _click_item(qtbot, window.outliner.tree, window.outliner.bone_item("rig", "lower"))
    panel = window.properties.bone_panel
    steps = window.undo_stack.count()
    _type_into(qtbot, panel.location_spins[0], "0.5")
    assert window.undo_stack.count() == steps + 1  # one step for the typing
    assert armature_of(doc.objects["rig"]).bone("lower").value("location") == (0.5, 0.0, 0.0)
    pose = evaluate(doc, doc.time_s).armatures["rig"]
    assert np.allclose(pose.local_location[pose.index["lower"]], [0.5, 1.0, 0.0])
    # typing into the animated rotation Z with auto-key on keys the current frame
    window.editor_context.auto_key = True
    for _ in range(6):
        qtbot.keyClick(window, Qt.Key.Key_Right)
    _type_into(qtbot, panel.euler_spins[2], "90")
    window.editor_context.auto_key = False
    curve = doc.curves["c1"]
    assert len(curve) == 3 and math.isclose(curve.sample([0.25])[0], math.pi / 2)
    assert panel.euler_spins[2].property("anim") == "keyed"
    # I with the viewport focused keys the bone's location, rotation (Euler: its mode) and scale
    window.viewport.setFocus()
    before = window.undo_stack.count()
    qtbot.keyClick(window, Qt.Key.Key_I)
    assert window.undo_stack.count() == before + 1
    targets = {c.target for c in doc.curves.values()}
    expected = {f"rig/bones[lower]/{p}[{i}]" for p in ("location", "rotation_euler", "scale") for i in range(3)}
    assert expected <= targets
    assert not any(t.startswith("rig/location") for t in targets)  # the armature object itself is not keyed
    assert math.isclose(doc.curve_for("rig/bones[lower]/location[0]")[1].values[0], 0.5)
    # the dope sheet shows them under "Rig ▸ lower"
    rows = window.dope_sheet.view.rows
    groups = [r.label for r in rows if r.kind == "object"]
    assert groups == ["Rig ▸ lower"]
    labels = [r.label for r in rows if r.kind == "channel"]
    assert labels[:3] == ["Location X", "Location Y", "Location Z"] and "Rotation Z" in labels
    # undo, step by step
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_Z, CTRL)
    assert doc.curve_for("rig/bones[lower]/location[0]") is None
    qtbot.keyClick(window, Qt.Key.Key_Z, CTRL)
    assert len(doc.curves["c1"]) == 2
    qtbot.keyClick(window, Qt.Key.Key_Z, CTRL)
    assert armature_of(doc.objects["rig"]).bone("lower").value("location") == (0.0, 0.0, 0.0)
    assert [r.label for r in window.dope_sheet.view.rows if r.kind == "object"] == ["Rig ▸ lower"]


def test_a_quaternion_bone_keys_a_rotation_track(window, qtbot):
    doc = window.document
    _click_item(qtbot, window.outliner.tree, window.outliner.bone_item("rig", "upper"))
    panel = window.properties.bone_panel
    assert panel.quat_row.isVisibleTo(panel) and not panel.euler_row.isVisibleTo(panel)
    _type_into(qtbot, panel.quat_spins[3], "0.5")
    q = armature_of(doc.objects["rig"]).bone("upper").value("rotation_quaternion")
    assert q == (1.0, 0.0, 0.0, 0.5)
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_I)
    (track,) = [t for t in doc.rotation_tracks.values() if t.target == "rig/bones[upper]/rotation_quaternion"]
    assert len(track) == 1 and np.allclose(track.values[0], np.array(q) / np.linalg.norm(q))


def test_add_rename_and_delete_bones_with_keys_and_menus(window, qtbot):
    doc = window.document
    outliner = window.outliner
    _click_item(qtbot, outliner.tree, outliner.bone_item("rig", "lower"))
    qtbot.keyClick(window, Qt.Key.Key_E, Qt.KeyboardModifier.ShiftModifier)   # Armature ▸ Add Bone
    arm = armature_of(doc.objects["rig"])
    assert arm.names == ("upper", "lower", "Bone") and arm.bone("Bone").parent == "lower"
    assert window.selection.active_bone == ("rig", "Bone")
    assert outliner.bone_item("rig", "Bone").parent() is outliner.bone_item("rig", "lower")
    # rename 'lower' in place (F2): its curve follows
    _click_item(qtbot, outliner.tree, outliner.bone_item("rig", "lower"))
    outliner.tree.setFocus()
    qtbot.keyClick(outliner.tree, Qt.Key.Key_F2)
    editor = outliner.tree.focusWidget()
    editor.selectAll()
    qtbot.keyClicks(editor, "forearm")
    qtbot.keyClick(editor, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: "forearm" in armature_of(doc.objects["rig"]).index)
    assert doc.curves["c1"].target == "rig/bones[forearm]/rotation_euler[2]"
    assert armature_of(doc.objects["rig"]).bone("Bone").parent == "forearm"
    assert window.selection.active_bone == ("rig", "forearm")
    # rename in the properties panel
    name = window.properties.bone_panel.name_edit
    name.setFocus()
    name.selectAll()
    qtbot.keyClicks(name, "upper")  # taken: gets Blender's suffix
    qtbot.keyClick(name, Qt.Key.Key_Return)
    assert doc.curves["c1"].target == "rig/bones[upper.001]/rotation_euler[2]"
    # delete it (Delete in the outliner): its curve goes, its child keeps its place
    rest_before = evaluate(doc, 0.0).armatures["rig"]
    _click_item(qtbot, outliner.tree, outliner.bone_item("rig", "upper.001"))
    outliner.tree.setFocus()
    qtbot.keyClick(outliner.tree, Qt.Key.Key_Delete)
    arm = armature_of(doc.objects["rig"])
    assert arm.names == ("upper", "Bone") and arm.bone("Bone").parent == "upper"
    assert "c1" not in doc.curves and window.selection.bones == ()
    rest_after = evaluate(doc, 0.0).armatures["rig"]
    assert np.allclose(rest_after.rest_world_matrix[rest_after.index["Bone"]],
                       rest_before.rest_world_matrix[rest_before.index["Bone"]])
    # one undo step brings the bone and its curve back
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_Z, CTRL)
    assert armature_of(doc.objects["rig"]).names == ("upper", "upper.001", "Bone")
    assert doc.curves["c1"].target == "rig/bones[upper.001]/rotation_euler[2]"


def test_add_armature_from_the_menu_then_bind_a_mesh_and_show_weights(make_window, qtbot):
    doc = Document.from_parts(objects={"arm": SceneObject(name="Arm", kind="mesh", properties={"location": (0, 0.5, 0)},
                                                          data={"mesh": {"primitive": "cylinder", "radius": 0.25,
                                                                         "depth": 2.0, "sides": 12, "rings": 8}})})
    window = make_window(doc)
    qtbot.waitUntil(lambda: window.viewport.paint_count > 0, timeout=5000)
    window.actions_.add_armature.trigger()
    (rig,) = [o for o, obj in window.document.objects.items() if obj.kind == "armature"]
    assert window.selection.active_bone == (rig, "Bone")
    qtbot.keyClick(window, Qt.Key.Key_E, Qt.KeyboardModifier.ShiftModifier)  # a second bone on top
    assert armature_of(window.document.objects[rig]).names == ("Bone", "Bone.001")
    # select the mesh, then the armature (Ctrl+click), bind with Ctrl+P
    outliner = window.outliner
    _click_item(qtbot, outliner.tree, outliner.item_for("arm"))
    _click_item(qtbot, outliner.tree, outliner.item_for(rig), CTRL)
    assert window.selection.objects == ("arm", rig)
    steps = window.undo_stack.count()
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_P, CTRL)
    assert window.undo_stack.count() == steps + 1
    skin = skin_of(window.document.objects["arm"])
    assert skin is not None and skin.joints == ("Bone", "Bone.001") and skin.influences == 4
    assert np.allclose(skin.vertex_weights.sum(axis=1), 1.0)
    # weight view of the top bone: the frame colours the skinned mesh
    _click_item(qtbot, outliner.tree, outliner.bone_item(rig, "Bone.001"))
    qtbot.keyClick(window, Qt.Key.Key_W, Qt.KeyboardModifier.AltModifier)
    assert window.viewport.weight_view and window.actions_.weight_view.isChecked()
    frame = window.viewport.build()
    (draw,) = [d for d in frame.meshes if d.object_id == "arm"]
    assert draw.vertex_colors is not None
    qtbot.keyClick(window, Qt.Key.Key_W, Qt.KeyboardModifier.AltModifier)
    assert not window.viewport.weight_view
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_Z, CTRL)
    assert "skin" not in window.document.objects["arm"].data


def test_rotation_inspector_converts_and_measures_the_active_bone(window, qtbot):
    doc = window.document
    _click_item(qtbot, window.outliner.tree, window.outliner.bone_item("rig", "lower"))
    window.rotation_dock.raise_()
    inspector = window.rotation_inspector
    qtbot.waitUntil(lambda: inspector.isVisible(), timeout=3000)
    inspector.refresh()
    assert "Rig ▸ lower" in inspector.object_label.text()
    doc.set_frame(12)
    angles = inspector.shown_angles()
    assert np.allclose(angles, [0.0, 0.0, 0.75])
    # converting to quaternion keys a rotation track for the bone and keeps the orientation
    before = evaluate(doc, 0.5).armatures["rig"].world_matrix.copy()
    box = inspector.mode
    box.setCurrentIndex(box.findData("quaternion"))
    assert armature_of(doc.objects["rig"]).bone("lower").rotation_mode == "quaternion"
    assert any(t.target == "rig/bones[lower]/rotation_quaternion" for t in doc.rotation_tracks.values())
    assert "c1" not in doc.curves
    assert np.allclose(evaluate(doc, 0.5).armatures["rig"].world_matrix, before, atol=1e-9)
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_Z, CTRL)
    assert armature_of(doc.objects["rig"]).bone("lower").rotation_mode == "xyz" and "c1" in doc.curves


def test_euler_filter_and_the_lab_work_on_a_bone(make_window, qtbot):
    doc = rig_document()
    jump = Curve.from_keys("rig/bones[lower]/rotation_euler[2]",
                           [Key("a", 0.0, 3.0, interp="linear"), Key("b", 0.5, 3.0 + 0.2 - 2 * math.pi, interp="linear")])
    doc.apply_patch({("curves", "c1"): jump})
    window = make_window(doc)
    _click_item(qtbot, window.outliner.tree, window.outliner.bone_item("rig", "lower"))
    assert window.actions_.run_euler_filter() == 1
    values = window.document.curves["c1"].values
    assert math.isclose(values[1] - values[0], 0.2, abs_tol=1e-9)
    tab = window.actions_.show_interpolation_lab().lab.interpolation
    window.document.set_frame(6)
    tab.source.setCurrentIndex(tab.source.findData("keys"))
    assert "lower: keys at frames 0 and 12" in tab.info.text()
    assert np.isclose(float(tab.comparison.q0[0]), math.cos(values[0] / 2))


def test_the_curve_editor_lists_a_bones_channels_under_its_armature(window, qtbot):
    _click_item(qtbot, window.outliner.tree, window.outliner.bone_item("rig", "lower"))
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_I)
    window.curve_editor_dock.raise_()
    editor = window.curve_editor
    qtbot.waitUntil(lambda: editor.channel_list.count() > 0, timeout=3000)
    texts = [editor.channel_list.item(i).text() for i in range(editor.channel_list.count())]
    assert "Rig ▸ lower · Location X" in texts and "Rig ▸ lower · Rotation Z (°)" in texts
    assert "c1" in editor.channel_list.shown_ids()


def test_clicking_a_bone_group_in_the_dope_sheet_selects_the_bone_and_the_panel_toggles_rest(window, qtbot):
    from animeditor.gui.keys.time_ruler import RULER_HEIGHT_PX

    window.dope_sheet_dock.raise_()
    sheet = window.dope_sheet
    (group,) = [r for r in sheet.view.rows if r.kind == "object"]
    assert group.label == "Rig ▸ lower" and group.owner == "rig/bones[lower]"
    y = RULER_HEIGHT_PX + group.top_px - sheet.view.scroll_px + group.height_px // 2
    qtbot.mouseClick(sheet.channels, LEFT, NO_MOD, QPoint(sheet.channels.width() // 2, int(y)))
    assert window.selection.active_bone == ("rig", "lower")
    box = window.properties.bone_panel.show_rest
    qtbot.mouseClick(box, LEFT, NO_MOD, QPoint(8, box.height() // 2))
    assert armature_of(window.document.objects["rig"]).show_rest
    pose = evaluate(window.document, 0.5).armatures["rig"]
    segment = [s for s in window.viewport.bone_segments() if s[1] == "lower"][0]
    assert np.allclose(segment[3], pose.tails(rest=True)[pose.index["lower"]])  # the viewport shows the rest pose
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_Z, CTRL)
    assert not armature_of(window.document.objects["rig"]).show_rest


def test_bake_ik_from_the_armature_menu_keys_the_leg_and_undoes_in_one_step(make_window, qtbot):
    from pathlib import Path

    from animeditor.io.project.load import load_project

    doc = load_project(Path(__file__).resolve().parents[2] / "examples" / "skinning_demo.animproj")
    window = make_window(doc)
    qtbot.waitUntil(lambda: window.viewport.paint_count > 0, timeout=5000)
    before = {f: evaluate(window.document, f / doc.fps).armatures["leg_rig"].heads() for f in (0, 30, 60)}
    outliner = window.outliner
    _click_item(qtbot, outliner.tree, outliner.bone_item("leg_rig", "shin"))
    assert window.selection.active_bone == ("leg_rig", "shin")
    bar = window.menuBar()
    (menu_action,) = [a for a in bar.actions() if a.text().replace("&", "") == "Armature"]
    qtbot.mouseClick(bar, LEFT, NO_MOD, bar.actionGeometry(menu_action).center())
    menu = menu_action.menu()
    qtbot.waitUntil(menu.isVisible, timeout=3000)
    steps = window.undo_stack.count()
    qtbot.mouseClick(menu, LEFT, NO_MOD, menu.actionGeometry(window.actions_.bake_ik).center())
    qtbot.waitUntil(lambda: window.undo_stack.count() == steps + 1, timeout=3000)
    shin = [c for c in window.document.curves.values() if c.target.startswith("leg_rig/bones[shin]/rotation_euler")]
    assert len(shin) == 3 and all(len(c) == doc.frame_end - doc.frame_start + 1 for c in shin)
    assert armature_of(window.document.objects["leg_rig"]).bone("shin").value("ik_influence") == (0.0,)
    for f, heads in before.items():   # the baked FK pose is the IK pose
        np.testing.assert_allclose(evaluate(window.document, f / doc.fps).armatures["leg_rig"].heads(), heads,
                                   atol=1e-9)
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_Z, CTRL)
    assert not any(c.target.startswith("leg_rig/bones[") for c in window.document.curves.values())
