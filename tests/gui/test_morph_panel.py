"""The morph panel driven with real mouse and key events; assertions on the model."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QUndoStack
from PySide6.QtWidgets import QApplication, QStyle, QStyleOptionSlider

from animeditor.core.document import Document
from animeditor.core.mesh.morph_objects import TargetSpec, morph_mesh_object, morph_mesh_spec, morph_sequence_object, weight_curve
from animeditor.core.scene_object import SceneObject
from animeditor.gui.context import EditorContext
from animeditor.gui.panels.properties_panel import PropertiesPanel
from animeditor.gui.selection import Selection

from .editor_fixtures import editor_env, make_window  # noqa: F401

pytestmark = pytest.mark.gui

Left = Qt.MouseButton.LeftButton
SHAPE = {"segments": 12, "rings": 6}


def _doc() -> Document:
    doc = Document(fps=24.0, frame_start=0, frame_end=48)
    doc.apply_patch({
        ("objects", "face"): morph_mesh_object("Face", {"shape": "face", **SHAPE}, [
            TargetSpec("smile", {"shape": "face_smile", **SHAPE}),
            TargetSpec("blink", {"shape": "face_blink", **SHAPE}),
            TargetSpec("puff", {"shape": "face_puff", **SHAPE}, -1.0, 1.0)]),
        ("objects", "seq"): morph_sequence_object("Seq", [(n, {"shape": n, **SHAPE}) for n in ("sphere", "cube", "star")]),
        ("objects", "box"): SceneObject("Box", kind="mesh", data={"mesh": {"primitive": "cube"}}),
        ("curves", "puff"): weight_curve("face", "puff", [(0.0, -1.0), (2.0, 1.0)], interp="linear"),
    })
    return doc


@pytest.fixture
def panel(qtbot):
    def make(doc, active="face"):
        stack, selection = QUndoStack(), Selection()
        selection.select_objects([active])
        properties = PropertiesPanel(EditorContext(doc, stack, selection))
        properties.setGeometry(0, 0, 380, 560)   # inside the 800 x 600 test screen
        qtbot.addWidget(properties)
        properties.show()
        qtbot.waitExposed(properties)
        settle()
        return properties.morph_panel, stack, selection
    return make


def settle() -> None:
    """Process the posted layout requests that place newly shown sliders (their geometry is stale until then)."""
    for _ in range(3):
        QApplication.processEvents()


def hover(qtbot, slider) -> None:
    """Move the mouse onto the slider's handle, from beside it: Qt drops a move to where the
    cursor already is, so the last test's cursor position must not swallow this one."""
    centre = _handle_center(slider)
    for button in (Qt.MouseButton.LeftButton, Qt.MouseButton.RightButton, Qt.MouseButton.MiddleButton):
        if QApplication.mouseButtons() & button:   # a failed test elsewhere may have left one down
            qtbot.mouseRelease(slider, button, pos=QPoint(1, 1))
    qtbot.mouseMove(slider, QPoint(1, 1))
    qtbot.mouseMove(slider, centre)


def _handle_center(slider) -> QPoint:
    option = QStyleOptionSlider()
    slider.initStyleOption(option)
    return slider.style().subControlRect(QStyle.ComplexControl.CC_Slider, option,
                                         QStyle.SubControl.SC_SliderHandle, slider).center()


def _groove_x(slider, fraction: float) -> int:
    """The x at which the handle's centre sits for ``fraction`` of the range."""
    option = QStyleOptionSlider()
    slider.initStyleOption(option)
    style = slider.style()
    groove = style.subControlRect(QStyle.ComplexControl.CC_Slider, option, QStyle.SubControl.SC_SliderGroove, slider)
    handle = style.subControlRect(QStyle.ComplexControl.CC_Slider, option, QStyle.SubControl.SC_SliderHandle, slider)
    span = groove.width() - handle.width()
    return groove.x() + handle.width() // 2 + round(fraction * span)


def drag(qtbot, slider, fraction: float, steps: int = 6) -> None:
    start = _handle_center(slider)
    hover(qtbot, slider)
    qtbot.mousePress(slider, Left, pos=start)
    end_x = _groove_x(slider, fraction)
    for i in range(1, steps + 1):
        qtbot.mouseMove(slider, QPoint(start.x() + (end_x - start.x()) * i // steps, start.y()))
    qtbot.mouseRelease(slider, Left, pos=QPoint(end_x, start.y()))


def test_the_panel_shows_one_slider_per_target_for_morph_objects_only(panel, qtbot):
    doc = _doc()
    morph, _, selection = panel(doc)
    assert morph.isVisible() and [r.name for r in morph.rows] == ["smile", "blink", "puff"]
    assert morph.row("puff").value_label.text() == "-1.000"        # the curve at frame 0
    assert morph.row("puff").slider.value() == 0                   # the bottom of its -1..1 range
    selection.select_objects(["box"])
    assert not morph.isVisible()
    selection.select_objects(["seq"])
    settle()
    assert morph.isVisible() and [r.name for r in morph.rows] == ["state"]
    assert "0 sphere → 1 cube → 2 star" in morph.states_label.text()


def test_dragging_a_slider_is_one_undo_step(panel, qtbot):
    doc = _doc()
    morph, stack, _ = panel(doc)
    slider = morph.row("smile").slider
    drag(qtbot, slider, 0.5)
    weight = doc.objects["face"].value("morph_weight")[0]
    assert weight == pytest.approx(0.5, abs=0.03)
    assert stack.count() == 1
    drag(qtbot, slider, 0.8)
    assert stack.count() == 2 and doc.objects["face"].value("morph_weight")[0] == pytest.approx(0.8, abs=0.03)
    stack.undo()
    assert doc.objects["face"].value("morph_weight")[0] == pytest.approx(weight)
    stack.undo()
    assert doc.objects["face"].value("morph_weight") == (0.0, 0.0, 0.0)


def test_dragging_an_animated_weight_follows_auto_key(panel, qtbot):
    doc = _doc()
    doc.set_frame(24)
    morph, stack, _ = panel(doc)
    assert morph.row("puff").value_label.text() == "0.000"   # halfway along -1 → 1
    # auto-key off: no key, the value shows (orange) until the frame changes
    drag(qtbot, morph.row("puff").slider, 1.0)
    curve = doc.curve_for("face/morph_weight[puff]")[1]
    assert curve.times.tolist() == [0.0, 2.0] and stack.count() == 0
    assert morph.row("puff").value_label.text() == "1.000"
    assert morph.row("puff").value_label.styleSheet().endswith("#8a5216;")
    doc.set_frame(23)
    doc.set_frame(24)
    assert morph.row("puff").value_label.text() == "0.000"
    # auto-key on: the drag keys the playhead (one undo step)
    morph.editor_context.auto_key = True
    drag(qtbot, morph.row("puff").slider, 1.0)
    curve = doc.curve_for("face/morph_weight[puff]")[1]
    assert curve.times.tolist() == [0.0, 1.0, 2.0] and curve.values[1] == pytest.approx(1.0)
    assert stack.count() == 1 and doc.objects["face"].value("morph_weight")[2] == 0.0   # rest value untouched


def test_I_over_a_slider_keys_that_weight_at_the_playhead(panel, qtbot):
    doc = _doc()
    morph, stack, _ = panel(doc)
    drag(qtbot, morph.row("blink").slider, 0.25)
    doc.set_frame(12)
    slider = morph.row("blink").slider
    hover(qtbot, slider)
    qtbot.keyClick(slider, Qt.Key.Key_I)
    curve = doc.curve_for("face/morph_weight[blink]")[1]
    assert curve.times.tolist() == [0.5] and curve.values[0] == pytest.approx(0.25, abs=0.03)
    assert stack.count() == 2 and doc.curve_for("face/morph_weight[smile]") is None
    assert morph.row("blink").value_label.styleSheet().endswith("#7a6a1c;")   # tinted: keyed here


def test_the_state_slider_of_a_sequence_sets_and_keys_morph_state(panel, qtbot):
    doc = _doc()
    morph, stack, _ = panel(doc, active="seq")
    slider = morph.row("state").slider
    drag(qtbot, slider, 0.75)
    assert doc.objects["seq"].value("morph_state")[0] == pytest.approx(1.5, abs=0.05)
    hover(qtbot, slider)
    qtbot.keyClick(slider, Qt.Key.Key_I)
    curve = doc.curve_for("seq/morph_state")[1]
    assert len(curve) == 1 and curve.values[0] == pytest.approx(1.5, abs=0.05)
    assert stack.count() == 2


def test_the_normals_option_is_an_undoable_choice(panel, qtbot):
    doc = _doc()
    morph, stack, _ = panel(doc)
    combo = morph.normals
    qtbot.mouseClick(combo, Left)
    qtbot.keyClick(combo.view(), Qt.Key.Key_Down)
    qtbot.keyClick(combo.view(), Qt.Key.Key_Return)
    assert morph_mesh_spec(doc.objects["face"]).normals == "recompute"
    stack.undo()
    assert morph_mesh_spec(doc.objects["face"]).normals == "blend"


def test_in_the_window_I_over_a_slider_keys_the_weight_not_the_object(make_window, qtbot):
    window = make_window(_doc(), show=False)
    window.setGeometry(window.screen().availableGeometry())   # the docks on screen, where the mouse can be
    window.show()
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow)
    window.selection.select_objects(["face"])
    morph = window.properties.morph_panel
    qtbot.waitUntil(morph.isVisible)
    settle()
    slider = morph.row("smile").slider
    qtbot.waitUntil(lambda: QApplication.widgetAt(slider.mapToGlobal(_handle_center(slider))) is slider)
    hover(qtbot, slider)
    qtbot.keyClick(slider, Qt.Key.Key_I)
    doc = window.document
    assert doc.curve_for("face/morph_weight[smile]") is not None
    assert doc.curve_for("face/location[0]") is None   # the window's Insert Key did not run
    assert window.undo_stack.count() == 1


@pytest.mark.parametrize("path", ["gpu", "cpu"])
def test_the_viewport_draws_the_morph_on_either_path(make_window, qtbot, path):
    from animeditor.render.camera import Camera

    doc = _doc()
    window = make_window(doc)
    viewport = window.viewport
    qtbot.waitUntil(lambda: viewport.paint_count > 0, timeout=5000)
    assert viewport.renderer is not None and viewport.gl_error is None
    viewport.renderer.morphs.path = path
    viewport.set_camera(Camera((0.0, 0.0, 0.0), 4.0, 0.0, 0.0))
    window.selection.select_objects([])

    def grab():
        count = viewport.paint_count
        viewport.update()
        qtbot.waitUntil(lambda: viewport.paint_count > count, timeout=5000)
        image = viewport.grabFramebuffer()
        return np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), image.bytesPerLine()).copy()

    doc.apply_patch({("objects", "box"): None, ("objects", "seq"): None})
    rest = grab()
    face = doc.objects["face"]
    doc.apply_patch({("objects", "face"): replace(face, properties={**face.properties, "morph_weight": (0.0, 0.0, 1.0)}),
                     ("curves", "puff"): None})
    puffed = grab()
    assert viewport._last_frame.problems == ()
    changed = np.any(rest != puffed, axis=1)
    assert changed.sum() > 20   # the cheeks moved pixels, whichever path drew them


def test_file_import_morph_adds_a_state_sequence_in_one_undo_step(make_window, tmp_path, monkeypatch):
    from PySide6.QtWidgets import QFileDialog, QMessageBox

    from animeditor.core.mesh import morph_shapes
    from tests.io.morph_files import write_obj

    window = make_window(Document(), show=False)
    meshes = [morph_shapes.sphere(), morph_shapes.cube()]  # same vertices by construction
    paths = [str(write_obj(tmp_path / f"{i}_state.obj", m)) for i, m in enumerate(meshes)]
    monkeypatch.setattr(QFileDialog, "getOpenFileNames", lambda *a, **k: (paths, ""))
    window.actions_.import_morph.trigger()
    (oid,) = window.document.objects
    assert window.document.objects[oid].kind == "morph_sequence" and window.undo_stack.count() == 1
    window.undo_stack.undo()
    assert not window.document.objects and not window.document.assets
    # a mismatched sequence is refused with a message, and nothing is added
    errors = []
    monkeypatch.setattr(QMessageBox, "critical", lambda parent, title, text: errors.append(text))
    from animeditor.core.mesh.primitives import cube, uv_sphere

    bad = [str(write_obj(tmp_path / "a.obj", uv_sphere())), str(write_obj(tmp_path / "b.obj", cube()))]
    monkeypatch.setattr(QFileDialog, "getOpenFileNames", lambda *a, **k: (bad, ""))
    window.actions_.import_morph.trigger()
    assert errors and "vertices" in errors[0] and not window.document.objects
