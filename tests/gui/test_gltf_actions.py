"""File ▸ Export… to glTF (with its cancellable progress and its report) and File ▸ Import glTF…,
driven in the real window."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import QMessageBox, QProgressDialog, QPushButton

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.io.gltf.read import read_gltf
from animeditor.io.project.load import load_project

from .editor_fixtures import editor_env, make_window, scene_document  # noqa: F401

pytestmark = pytest.mark.gui
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_the_file_menu_offers_gltf_import_and_export(make_window):
    from animeditor.gui.app.export_dialog import ExportDialog

    window = make_window(scene_document())
    file_menu = window.menuBar().actions()[0].menu()
    assert window.actions_.import_gltf in file_menu.actions()
    dialog = ExportDialog(window)
    labels = [dialog.kind.itemText(i) for i in range(dialog.kind.count())]
    assert "glTF 2.0 binary (.glb)" in labels
    dialog.kind.setCurrentIndex(labels.index("glTF 2.0 binary (.glb)"))
    assert dialog.settings().out_path.endswith(".glb")
    dialog.deleteLater()


def test_export_writes_the_document_as_glb_and_shows_the_report(make_window, qtbot, tmp_path):
    from animeditor.gui.app.export_dialog import ExportSettings, run_export

    window = make_window(load_project(EXAMPLES / "gltf_demo.animproj"))
    out = tmp_path / "demo.glb"
    channels = run_export(window, ExportSettings(str(out), 64, 48, 0, 96))
    gltf, _ = read_gltf(out)
    assert channels == len(gltf["animations"][0]["channels"]) > 0
    assert len(gltf["nodes"]) == len(window.document.objects)
    box = window.findChild(QMessageBox, "gltf_export_report")
    assert box is not None and "approximation" in box.detailedText()
    qtbot.mouseClick(box.button(QMessageBox.StandardButton.Ok), Qt.MouseButton.LeftButton)


def _busy_document() -> Document:
    """Enough sampled channels that an export takes a while."""
    doc = Document(fps=24.0, frame_start=0, frame_end=480)
    patch = {}
    for i in range(60):
        oid = f"o{i}"
        patch[("objects", oid)] = SceneObject(oid, kind="empty")
        patch[("curves", f"c{i}")] = Curve.from_keys(f"{oid}/rotation_euler[{i % 3}]", [
            Key("a", 0.0, 0.0, interp="elastic"), Key("b", 10.0, 3.0 + i)])
    doc.apply_patch(patch)
    return doc


def test_cancelling_the_export_writes_nothing(make_window, qtbot, tmp_path):
    from animeditor.gui.app.gltf_actions import export_gltf_with_progress

    window = make_window(_busy_document())
    out = tmp_path / "busy.glb"

    def press_cancel():
        dialog = window.findChild(QProgressDialog)
        if dialog is None or not dialog.isVisible():
            QTimer.singleShot(50, press_cancel)
            return
        qtbot.mouseClick(dialog.findChild(QPushButton), Qt.MouseButton.LeftButton)

    QTimer.singleShot(50, press_cancel)
    assert export_gltf_with_progress(window, str(out)) is None
    assert not out.exists()
    assert "cancelled" in window.statusBar().currentMessage()


def test_import_makes_a_project_beside_its_meshes_and_opens_it(make_window, tmp_path):
    from animeditor.gui.app.gltf_actions import import_gltf_dialog
    from animeditor.io.gltf.export import export_gltf

    source = tmp_path / "in.glb"
    export_gltf(load_project(EXAMPLES / "actions_demo.animproj"), source)
    window = make_window(scene_document())
    window.file_actions.ask_unsaved = lambda: "discard"
    project = tmp_path / "made" / "actions_demo.animproj"
    project.parent.mkdir()
    assert import_gltf_dialog(window, str(source), str(project))
    doc = window.document
    assert doc.path == project.resolve()
    assert set(doc.objects) == set(load_project(EXAMPLES / "actions_demo.animproj").objects)
    assert (project.parent / "actions_demo_meshes").is_dir()
    assert doc.rotation_tracks and doc.curves


def test_a_broken_file_is_reported_and_nothing_changes(make_window, tmp_path):
    from animeditor.gui.app.gltf_actions import import_gltf_dialog

    bad = tmp_path / "bad.glb"
    bad.write_bytes(b"glTF\x01\x00\x00\x00")
    window = make_window(scene_document())
    shown = []
    window.file_actions.show_error = lambda title, text: shown.append((title, text))
    before = window.document
    assert not import_gltf_dialog(window, str(bad), str(tmp_path / "x.animproj"))
    assert window.document is before and shown and "GLB" in shown[0][1]
