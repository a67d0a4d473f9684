"""Undo and redo after Save As into another folder: the assets an undo step holds name the same files."""

from PySide6.QtGui import QUndoStack

from animeditor.core.document import Asset, Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui.commands import push_patch
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project


def test_redo_and_undo_of_asset_edits_survive_a_save_as_elsewhere(qtbot, tmp_path):
    first, second = tmp_path / "a", tmp_path / "b" / "deeper"
    first.mkdir()
    second.mkdir(parents=True)
    for name in ("one.png", "two.png"):
        (first / name).write_bytes(b"not read here")
    doc = Document(fps=24)
    doc.apply_patch({("objects", "o"): SceneObject("O"), ("assets", "img"): Asset("image", "one.png")})
    save_project(doc, first / "p.animproj")
    stack = QUndoStack()
    push_patch(stack, doc, {("assets", "img"): Asset("image", "two.png"),
                            ("assets", "extra"): Asset("image", "one.png")}, "Change images")
    save_project(doc, second / "p.animproj")
    assert doc.assets["img"].path == "../../a/two.png"
    stack.undo()
    assert doc.assets["img"].path == "../../a/one.png" and "extra" not in doc.assets
    assert doc.resolve_asset("img").resolve() == (first / "one.png").resolve()
    stack.redo()
    assert doc.resolve_asset("img").resolve() == (first / "two.png").resolve()
    assert doc.resolve_asset("extra").resolve() == (first / "one.png").resolve()
    save_project(doc, second / "p.animproj")
    reopened = load_project(second / "p.animproj")  # the saved paths are the files, from the new folder
    assert reopened.resolve_asset("img").resolve() == (first / "two.png").resolve()
