"""The texture (flipbook) panel and flipbook import, driven with real key and mouse events; assertions
on the model (and on the preview's pixels)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from PySide6.QtCore import QMimeData, QPointF, Qt, QUrl
from PySide6.QtGui import QDragEnterEvent, QDropEvent, QUndoStack
from PySide6.QtWidgets import QApplication

from animeditor.core.document import Asset, Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui.context import EditorContext
from animeditor.gui.panels.flipbook_import import sequence_groups
from animeditor.gui.panels.properties_panel import PropertiesPanel
from animeditor.gui.selection import Selection
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project
from animeditor.io.media.textures import write_png

from .editor_fixtures import editor_env, make_window  # noqa: F401

pytestmark = pytest.mark.gui

COLORS = ((255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 0))


def _atlas(path: Path) -> None:
    pixels = np.zeros((8, 8, 4), np.uint8)
    for k, color in enumerate(COLORS):
        r, c = divmod(k, 2)
        pixels[r * 4:(r + 1) * 4, c * 4:(c + 1) * 4] = (*color, 255)
    write_png(pixels, path)


def _doc(tmp_path: Path) -> Document:
    _atlas(tmp_path / "atlas.png")
    doc = Document(fps=24.0, frame_start=0, frame_end=48)
    doc.path = tmp_path / "scene.animproj"
    doc.apply_patch({
        ("assets", "atlas"): Asset("image", "atlas.png", {"rows": 2, "cols": 2}),
        ("objects", "fire"): SceneObject("Fire", kind="billboard", properties={"color": (1.0, 1.0, 1.0, 1.0)},
                                         data={"texture": {"asset": "atlas"},
                                               "flipbook": {"fps": 2.0, "loop": "loop", "blend_frames": True}}),
        ("objects", "box"): SceneObject("Box", kind="mesh", data={"mesh": {"primitive": "cube"}}),
    })
    return doc


@pytest.fixture
def panel(qtbot, tmp_path):
    doc = _doc(tmp_path)
    stack, selection = QUndoStack(), Selection()
    selection.select_objects(["fire"])
    properties = PropertiesPanel(EditorContext(doc, stack, selection))
    properties.resize(380, 900)
    qtbot.addWidget(properties)
    properties.show()
    properties.activateWindow()
    qtbot.waitUntil(properties.isActiveWindow, timeout=5000)   # typing needs keyboard focus
    QApplication.processEvents()
    return properties.flipbook_panel, doc, stack, selection


def _type(qtbot, spin, text: str) -> None:
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, text)
    qtbot.keyClick(spin, Qt.Key.Key_Return)


def _choose(qtbot, combo, data: str) -> None:
    """Pick an item by keyboard, as a user tabbing through the form would."""
    combo.setFocus()
    while combo.currentData() != data:
        before = combo.currentIndex()
        qtbot.keyClick(combo, Qt.Key.Key_Down)
        if combo.currentIndex() == before:   # at the end: wrap to the top
            for _ in range(combo.count()):
                qtbot.keyClick(combo, Qt.Key.Key_Up)


def test_the_panel_shows_for_textured_objects_only(panel):
    flipbook, _doc_, _stack, selection = panel
    assert flipbook.isVisible()
    assert flipbook.fps.value() == 2.0 and flipbook.rows.value() == 2 and flipbook.blend_frames.isChecked()
    selection.select_objects(["box"])
    assert not flipbook.isVisible()


def test_typing_the_fps_is_one_undo_step(panel, qtbot):
    flipbook, doc, stack, _selection = panel
    _type(qtbot, flipbook.fps, "12.5")
    assert doc.objects["fire"].data["flipbook"]["fps"] == 12.5
    assert stack.count() == 1
    stack.undo()
    assert doc.objects["fire"].data["flipbook"]["fps"] == 2.0
    assert flipbook.fps.value() == 2.0


def test_loop_mode_blending_and_blend_mode_from_the_keyboard_and_mouse(panel, qtbot):
    flipbook, doc, _stack, _selection = panel
    _choose(qtbot, flipbook.loop, "ping_pong")
    assert doc.objects["fire"].data["flipbook"]["loop"] == "ping_pong"
    qtbot.mouseClick(flipbook.blend_frames, Qt.MouseButton.LeftButton)
    assert doc.objects["fire"].data["flipbook"]["blend_frames"] is False
    _choose(qtbot, flipbook.blend_mode, "additive")
    assert doc.objects["fire"].data["texture"]["blend_mode"] == "additive"
    _choose(qtbot, flipbook.billboard_mode, "cylindrical")
    assert doc.objects["fire"].data["billboard"]["mode"] == "cylindrical"


def test_the_atlas_grid_edits_the_image_asset(panel, qtbot):
    flipbook, doc, _stack, _selection = panel
    _type(qtbot, flipbook.frame_count, "3")
    assert doc.assets["atlas"].settings["frame_count"] == 3
    _type(qtbot, flipbook.cols, "1")            # 2 x 1 cells: the count shrinks to fit
    settings = doc.assets["atlas"].settings
    assert (settings["rows"], settings["cols"], settings["frame_count"]) == (2, 1, 2)
    _choose(qtbot, flipbook.filter, "nearest")
    assert doc.assets["atlas"].settings["filter"] == "nearest"


def test_the_preview_shows_the_frame_at_the_playhead(panel):
    flipbook, doc, _stack, _selection = panel
    for t, k in ((0.0, 0), (0.5, 1), (1.5, 3), (2.0, 0)):     # 2 fps, looping
        doc.set_time(t)
        assert flipbook.shown_frames[:2] == (k, (k + 1) % 4)
        assert (flipbook.preview_rgba()[..., :3] == COLORS[k]).all()
    doc.set_time(0.25)                                          # half-way from frame 0 to 1
    assert flipbook.preview_rgba()[0, 0, :3].tolist() == pytest.approx([127.5, 127.5, 0], abs=0.6)
    assert flipbook.preview.pixmap() is not None and not flipbook.preview.pixmap().isNull()


def _frames(tmp_path: Path, stem: str, sizes=((6, 4),) * 3) -> list[Path]:
    paths = []
    for i, size in enumerate(sizes):
        paths.append(tmp_path / f"{stem}_{i + 1:03d}.png")
        Image.new("RGBA", size, (*COLORS[i % 4], 255)).save(paths[-1])
    return paths


def test_numbered_files_group_into_sequences(tmp_path):
    a = [tmp_path / f"fire{i}.png" for i in (10, 2, 1)]
    groups = sequence_groups([*a, tmp_path / "sky.png", tmp_path / "smoke_7.png"])
    assert groups == [[a[2], a[1], a[0]], [tmp_path / "sky.png"], [tmp_path / "smoke_7.png"]]


def _drop(window, paths):
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(p)) for p in paths])
    pos = QPointF(window.width() / 2, window.height() / 2)
    QApplication.sendEvent(window, QDragEnterEvent(pos, Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                                                   Qt.KeyboardModifier.NoModifier))
    QApplication.sendEvent(window, QDropEvent(pos, Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                                              Qt.KeyboardModifier.NoModifier))


def test_dropping_an_image_sequence_makes_a_flipbook_billboard(make_window, qtbot, tmp_path):
    project = tmp_path / "scene.animproj"
    save_project(Document(), project)
    window = make_window(load_project(project))
    _drop(window, _frames(tmp_path, "fire"))
    qtbot.waitUntil(lambda: any(o.kind == "billboard" for o in window.document.objects.values()), timeout=5000)
    oid = window.selection.active_object
    obj = window.document.objects[oid]
    asset = window.document.assets[obj.data["texture"]["asset"]]
    assert asset.path == "textures/fire_atlas.png" and asset.settings["frame_count"] == 3
    assert obj.data["billboard"]["size"] == [3.0, 2.0]                 # 6 x 4 px frames
    assert window.properties.flipbook_panel.isVisible()
    window.undo_stack.undo()                                           # one step takes both away
    assert oid not in window.document.objects and obj.data["texture"]["asset"] not in window.document.assets


def test_importing_an_animated_gif_and_bad_sequences(make_window, tmp_path):
    window = make_window()
    errors = []
    window.file_actions.show_error = lambda title, text: errors.append(text)
    gif = tmp_path / "boom.gif"
    frames = [Image.new("RGB", (4, 4), c) for c in COLORS]
    frames[0].save(gif, save_all=True, append_images=frames[1:], duration=100, loop=0)
    asset_id = window.file_actions.import_image(str(gif))
    obj = window.document.objects[window.selection.active_object]
    assert obj.data["texture"]["asset"] == asset_id and obj.data["flipbook"]["fps"] == 10.0   # 100 ms a frame
    assert not errors
    mixed = _frames(tmp_path, "bad", sizes=((4, 4), (5, 4)))
    count = len(window.document.objects)
    assert window.file_actions.import_image_sequence([str(p) for p in mixed]) is None
    assert len(window.document.objects) == count and "5 × 4 px but frame 0" in errors[0]


def test_the_viewport_draws_textures_and_billboards_in_qts_context(make_window, qtbot):
    examples = Path(__file__).resolve().parents[2] / "examples"
    window = make_window(load_project(examples / "texture_demo.animproj"))
    window.document.set_time(0.5)
    qtbot.waitUntil(lambda: window.viewport.paint_count > 0, timeout=5000)
    window.viewport.update()
    qtbot.waitUntil(lambda: window.viewport.paint_count > 1, timeout=5000)
    assert window.viewport.gl_error is None
    renderer = window.viewport.renderer
    assert renderer.texture_pass.draw_calls == 2                      # the two fireball batches
    assert len(renderer.texture_pass.textures) == 5                   # explosion (x2 filters), face, sea, sky
    image = window.viewport.grabFramebuffer()
    pixels = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), image.bytesPerLine())
    assert pixels.std() > 5.0
