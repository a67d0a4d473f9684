"""File ▸ Export…: fields per format, the button named for what it does, names from the project,
choices remembered, the file complete before the completion message (with Open Folder)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import Qt, QUrl
from PySide6.QtGui import QDesktopServices
from PySide6.QtWidgets import QMessageBox, QPushButton

from animeditor.gui.app.export_dialog import ExportDialog, ExportSettings, output_frames, run_export
from animeditor.io.project.load import load_project

from .editor_fixtures import editor_env, make_window  # noqa: F401

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture
def showcase(make_window, tmp_path):
    folder = tmp_path / "project"
    folder.mkdir()
    for item in EXAMPLES.iterdir():   # the showcase with its assets, in a folder of its own
        if item.is_file():
            shutil.copy(item, folder / item.name)
        elif item.is_dir():
            shutil.copytree(item, folder / item.name)
    return make_window(load_project(folder / "showcase.animproj"))


def _open(qtbot, dialog) -> None:
    dialog.show()
    dialog.activateWindow()
    qtbot.waitUntil(dialog.isActiveWindow)   # as exec() makes it: the keys go to the dialog


def _choose(qtbot, combo, label: str) -> None:
    """Pick an entry of a combo box with the keyboard (Up/Down), as a person would."""
    wanted = combo.findText(label)
    assert wanted >= 0, label
    for _ in range(combo.count()):
        if combo.currentIndex() == wanted:
            return
        qtbot.keyClick(combo, Qt.Key.Key_Down if combo.currentIndex() < wanted else Qt.Key.Key_Up)
    assert combo.currentIndex() == wanted, f"{label!r} not reached with the keyboard"


def test_fields_button_and_default_name_follow_the_format(showcase, qtbot):
    dialog = ExportDialog(showcase)
    qtbot.addWidget(dialog)
    _open(qtbot, dialog)
    folder = showcase.document.path.parent
    assert Path(dialog.path.text()) == folder / "showcase_frames"
    assert dialog.ok_button.text() == "Render"
    assert all(f.isVisible() for f in dialog.render_fields())
    _choose(qtbot, dialog.kind, "glTF 2.0 binary (.glb)")
    assert Path(dialog.path.text()) == folder / "showcase.glb"
    assert dialog.ok_button.text() == "Export"
    assert not any(f.isVisible() for f in dialog.render_fields())   # no size, rate or range for glTF
    assert not dialog.form.labelForField(dialog.width_px).isVisible()
    _choose(qtbot, dialog.kind, "GIF animation")
    assert Path(dialog.path.text()) == folder / "showcase.gif"
    assert dialog.ok_button.text() == "Render" and dialog.width_px.isVisible() and dialog.fps.isVisible()
    _choose(qtbot, dialog.kind, "PNG frames (a folder)")
    assert Path(dialog.path.text()) == folder / "showcase_frames"
    # neither the title nor the output path is cut
    assert dialog.path.width() >= dialog.path.fontMetrics().horizontalAdvance(dialog.path.text())
    assert dialog.windowTitle() == "Export Animation"
    assert dialog.width() >= dialog.fontMetrics().horizontalAdvance(dialog.windowTitle()) + 80


def test_choices_are_remembered_for_the_next_export(showcase, qtbot, tmp_path):
    dialog = ExportDialog(showcase)
    qtbot.addWidget(dialog)
    _open(qtbot, dialog)
    _choose(qtbot, dialog.kind, "GIF animation")
    dialog.width_px.selectAll()
    qtbot.keyClicks(dialog.width_px, "320")
    dialog.fps.selectAll()
    qtbot.keyClicks(dialog.fps, "12")
    out = tmp_path / "renders" / "showcase.gif"
    dialog.path.setText(str(out))
    qtbot.mouseClick(dialog.ok_button, Qt.MouseButton.LeftButton)
    assert dialog.result() == ExportDialog.DialogCode.Accepted
    settings = dialog.settings()
    assert (settings.width_px, settings.fps) == (320, 12.0)
    again = ExportDialog(showcase)
    qtbot.addWidget(again)
    assert again.kind.currentText() == "GIF animation"
    assert again.width_px.value() == 320 and again.fps.value() == 12.0
    assert Path(again.path.text()) == tmp_path / "renders" / "showcase.gif"   # the folder used last


def test_the_gif_is_complete_when_the_completion_message_shows_and_open_folder_opens_it(showcase, qtbot,
                                                                                        tmp_path, monkeypatch):
    opened = []
    monkeypatch.setattr(QDesktopServices, "openUrl", lambda url: opened.append(url) or True)
    out = tmp_path / "out" / "showcase.gif"
    sizes = []

    def on_done(*args, **kwargs):   # the moment the message is shown: the file must be whole
        sizes.append(out.stat().st_size if out.exists() else 0)
        return real(*args, **kwargs)

    import animeditor.gui.app.export_dialog as module

    real = module.show_done
    monkeypatch.setattr(module, "show_done", on_done)
    assert run_export(showcase, ExportSettings(str(out), 64, 48, 0, 11)) == 12
    assert sizes and sizes[0] == out.stat().st_size > 0
    from PIL import Image

    with Image.open(out) as gif:
        assert gif.n_frames == 12 and gif.size == (64, 48)
    box = showcase.findChild(QMessageBox, "export_done")
    assert box is not None and box.isVisible()
    assert "showcase.gif" in box.text() and "12 frames" in box.text()
    button = box.findChild(QPushButton, "open_folder")
    assert button.text() == "Open Folder"
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert opened == [QUrl.fromLocalFile(str(out.parent))]


def test_another_frame_rate_samples_the_same_time_span(showcase, tmp_path):
    assert output_frames(0, 24, 24.0, 12.0) == [float(f) for f in range(0, 25, 2)]
    assert output_frames(0, 10, 24.0, None) == [float(f) for f in range(11)]
    out = tmp_path / "half"
    assert run_export(showcase, ExportSettings(str(out), 32, 24, 0, 8, fps=12.0)) == 5
    assert len(list(out.glob("frame_*.png"))) == 5


def test_gltf_export_from_the_dialog_says_it_is_done_with_open_folder(make_window, qtbot, tmp_path):
    window = make_window(load_project(EXAMPLES / "gltf_demo.animproj"))   # small: the showcase's skins take long
    out = tmp_path / "gltf_demo.glb"
    assert run_export(window, ExportSettings(str(out), 0, 0, 0, 0)) > 0
    assert out.stat().st_size > 0
    box = window.findChild(QMessageBox, "gltf_export_report")
    assert box is not None and str(out) in box.text()
    assert box.findChild(QPushButton, "open_folder") is not None
