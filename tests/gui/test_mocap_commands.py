"""Key ▸ Reduce…, Smooth… (with its curve-editor preview), Bake…, Clean Keys/Channels…: dialogs driven
with real key and mouse events, one undo step each, the report in the status bar."""

import numpy as np
import pytest
from PySide6.QtCore import Qt

from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.load import load_project

from .editor_fixtures import editor_env, make_window  # noqa: F401

FPS = 24.0
N = 240


def dense_document() -> Document:
    rng = np.random.default_rng(2)
    t = np.arange(N) / FPS
    doc = Document(fps=FPS, frame_start=0, frame_end=N - 1)
    doc.apply_patch({("objects", "ball"): SceneObject("Ball"), ("objects", "cube"): SceneObject("Cube")})
    ids = [f"k{i}" for i in range(N)]
    patch = {}
    for axis in range(2):
        patch[("curves", f"b{axis}")] = Curve.from_arrays(
            f"ball/location[{axis}]", key_ids=ids, times=t, values=np.sin(t * (1 + axis)) + 0.02 * rng.normal(size=N))
    patch[("curves", "c0")] = Curve.from_arrays("cube/location[0]", key_ids=ids, times=t, values=np.cos(t))
    patch[("curves", "flat")] = Curve.from_arrays("cube/location[2]", key_ids=ids, times=t, values=np.full(N, 0.5))
    doc.apply_patch(patch)
    return doc


def _type_into(qtbot, spin, text):
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, text)


def _ok(qtbot, dialog):
    qtbot.mouseClick(dialog.ok_button, Qt.MouseButton.LeftButton)


def test_reduce_dialog_reduces_the_selected_objects_channels_in_one_undo_step(make_window, qtbot):
    window = make_window(dense_document())
    window.selection.select_objects(["ball"])
    window.actions_.mocap.actions["reduce"].trigger()
    dialog = window.actions_.mocap.dialog
    qtbot.waitUntil(dialog.isVisible)
    assert "2 selected" not in dialog.scope_label.text() and "1 selected object" in dialog.scope_label.text()
    _type_into(qtbot, dialog.error, "0.05")
    _ok(qtbot, dialog)
    doc = window.document
    assert len(doc.curves["b0"]) < N / 3 and len(doc.curves["b1"]) < N / 3
    assert len(doc.curves["c0"]) == N  # not selected
    grid = np.arange(2 * N - 1) / (2 * FPS)
    before = dense_document()
    assert np.abs(doc.curves["b0"].sample(grid, FPS) - before.curves["b0"].sample(grid, FPS)).max() <= 0.05 * (1 + 1e-9)
    assert window.undo_stack.count() == 1 and window.undo_stack.undoText() == "Reduce Keys"
    message = window.statusBar().currentMessage()
    assert "2 curves: 480 keys ->" in message and "largest error" in message
    window.undo_stack.undo()
    assert len(window.document.curves["b0"]) == N


def test_reduce_acts_on_selected_keys_only_between_them(make_window, qtbot):
    window = make_window(dense_document())
    window.selection.select_keys([("c0", "k40"), ("c0", "k120")])
    window.actions_.mocap.actions["reduce"].trigger()
    dialog = window.actions_.mocap.dialog
    assert "2 selected keys" in dialog.scope_label.text()
    qtbot.mouseClick(dialog.relative, Qt.MouseButton.LeftButton)  # % of the curve's range
    _type_into(qtbot, dialog.error, "1")
    _ok(qtbot, dialog)
    new = window.document.curves["c0"]
    assert new.key_ids[:41] == tuple(f"k{i}" for i in range(41))
    assert new.key_ids[-120:] == tuple(f"k{i}" for i in range(120, N))
    assert len(new) < N - 40
    assert len(window.document.curves["b0"]) == N


def test_smooth_previews_in_the_curve_editor_and_applies_on_ok(make_window, qtbot):
    window = make_window(dense_document())
    window.selection.select_objects(["ball"])
    editor = window.curve_editor
    window.actions_.mocap.actions["smooth"].trigger()
    dialog = window.actions_.mocap.dialog
    qtbot.waitUntil(lambda: bool(editor._preview))
    assert set(editor._preview) == {"b0", "b1"}
    first = editor._preview["b0"]
    assert editor.curve("b0") is first  # drawn instead of the document's curve
    _type_into(qtbot, dialog.cutoff, "1")
    qtbot.waitUntil(lambda: editor._preview.get("b0") is not first)
    previewed = editor._preview["b0"]
    assert window.document.curves["b0"] is not previewed and window.undo_stack.count() == 0
    _ok(qtbot, dialog)
    assert editor._preview == {}
    doc = window.document
    np.testing.assert_allclose(doc.curves["b0"].values, previewed.values)
    noisy = dense_document().curves["b0"]
    assert np.abs(np.diff(doc.curves["b0"].values, 2)).mean() < 0.3 * np.abs(np.diff(noisy.values, 2)).mean()
    assert window.undo_stack.count() == 1 and window.undo_stack.undoText() == "Smooth Keys"
    assert "2 channels smoothed" in window.statusBar().currentMessage()


def test_cancelling_smooth_clears_the_preview_and_changes_nothing(make_window, qtbot):
    window = make_window(dense_document())
    editor = window.curve_editor
    window.selection.select_objects(["ball"])
    window.actions_.mocap.actions["smooth"].trigger()
    dialog = window.actions_.mocap.dialog
    method = dialog.method
    method.setFocus()
    qtbot.keyClick(method, Qt.Key.Key_Down)  # Gaussian
    assert dialog.settings()["method"] == "gaussian" and dialog.sigma.isVisible() and not dialog.cutoff.isVisible()
    qtbot.waitUntil(lambda: bool(editor._preview))
    qtbot.keyClick(dialog, Qt.Key.Key_Escape)
    assert editor._preview == {} and window.undo_stack.count() == 0


def test_clean_channels_removes_the_constant_channel_keeping_the_pose(make_window, qtbot):
    window = make_window(dense_document())
    window.actions_.mocap.actions["clean_channels"].trigger()
    dialog = window.actions_.mocap.dialog
    assert dialog.channels.isChecked() and "every channel" in dialog.scope_label.text()
    _ok(qtbot, dialog)
    doc = window.document
    assert "flat" not in doc.curves and doc.objects["cube"].value("location")[2] == 0.5
    assert window.undo_stack.undoText() == "Clean Channels"
    assert "1 constant channel" in window.statusBar().currentMessage()


def test_bake_dialog_bakes_the_follow_path_glider(make_window, qtbot):
    from pathlib import Path

    doc = load_project(Path(__file__).resolve().parents[2] / "examples" / "showcase.animproj")
    window = make_window(doc)
    window.selection.select_objects(["glider"])
    from animeditor.core.evaluate import evaluate

    before = evaluate(window.document, 1.0).objects["glider"].world_matrix.copy()
    window.actions_.mocap.actions["bake"].trigger()
    dialog = window.actions_.mocap.dialog
    _type_into(qtbot, dialog.step, "2")
    qtbot.mouseClick(dialog.reduce, Qt.MouseButton.LeftButton)
    _ok(qtbot, dialog)
    doc = window.document
    assert "follow_path" not in doc.objects["glider"].data
    after = evaluate(doc, 1.0).objects["glider"].world_matrix
    np.testing.assert_allclose(after, before, atol=0.05)
    assert window.undo_stack.undoText() == "Bake"
    assert "Bake: 1 object" in window.statusBar().currentMessage()
    window.undo_stack.undo()
    assert "follow_path" in window.document.objects["glider"].data
