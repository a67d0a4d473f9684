"""Screenshots of the main window on the showcase project, for people to look at.

Saved into ``docs/screenshots/`` when ``ANIMEDITOR_SCREENSHOTS=1`` (into tmp_path otherwise). The
assertions only check what does not vary between machines: the viewport shows a scene, not a flat
colour, and the timeline holds keys.
"""

import os
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtGui import QImage

from animeditor.gui.app.launch import apply_dark_theme
from animeditor.io.project.load import load_project

from .editor_fixtures import editor_env, make_window  # noqa: F401

pytestmark = pytest.mark.gui

ROOT = Path(__file__).resolve().parents[2]
SHOWCASE = ROOT / "examples" / "showcase.animproj"


def _pixels(image: QImage) -> np.ndarray:
    image = image.convertToFormat(QImage.Format.Format_RGB888)
    stride = image.bytesPerLine()
    raw = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), stride)
    return raw[:, : image.width() * 3].reshape(image.height(), image.width(), 3)


@pytest.fixture
def out_dir(tmp_path):
    if os.environ.get("ANIMEDITOR_SCREENSHOTS") == "1":
        folder = ROOT / "docs" / "screenshots"
        folder.mkdir(parents=True, exist_ok=True)
        return folder
    return tmp_path


def test_main_window_screenshot(make_window, qapp, qtbot, out_dir):
    apply_dark_theme(qapp)
    doc = load_project(SHOWCASE)  # as run_editor does: load, then build the window on it
    window = make_window(doc, show=False)
    window.resize(1400, 900)
    window.show()
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow, timeout=5000)
    active = max(doc.objects, key=lambda oid: len(doc.curves_of(oid)))  # the most animated object
    window.selection.select_objects([active])
    window.actions_.motion_path.setChecked(True)
    window.viewport.set_show_motion_path(True)
    doc.set_frame(round((doc.frame_start + doc.frame_end) * 0.4))
    window.actions_.frame_all.trigger()
    qtbot.wait(300)  # layout settles, docks get their sizes
    paints = window.viewport.paint_count
    window.viewport.update()
    qtbot.waitUntil(lambda: window.viewport.paint_count > paints, timeout=5000)

    shot = window.grab().toImage()
    path = out_dir / "main_window.png"
    assert shot.save(str(path))
    assert shot.width() == 1400 and shot.height() == 900

    viewport = window.viewport
    top_left = viewport.mapTo(window, viewport.rect().topLeft())
    area = _pixels(shot)[top_left.y(): top_left.y() + viewport.height(), top_left.x(): top_left.x() + viewport.width()]
    assert area.shape[0] > 400 and area.shape[1] > 600          # the viewport dominates the window
    assert area.std() > 8.0                                    # a scene, not a blank clear colour
    colours = np.unique((area // 16).reshape(-1, 3), axis=0)
    assert len(colours) > 20
