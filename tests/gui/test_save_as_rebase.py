"""Saving elsewhere rebases the assets through a document patch; that is not an undo step.

What a user expects: after Save As the window is clean, Undo undoes the last edit (not the save),
and the rebased asset paths name the same files from the new folder.
"""

import pytest

from animeditor.core.document import Asset
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project

from .editor_fixtures import editor_env, make_window, scene_document  # noqa: F401

pytestmark = pytest.mark.gui


def test_save_as_rebases_assets_without_an_undo_step(make_window, tmp_path):
    (tmp_path / "a" / "meshes").mkdir(parents=True)
    (tmp_path / "b").mkdir()
    mesh = tmp_path / "a" / "meshes" / "m.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    doc = scene_document()
    doc.set_asset("m", Asset("mesh", "meshes/m.obj"))
    save_project(doc, tmp_path / "a" / "p.animproj")
    window = make_window(load_project(tmp_path / "a" / "p.animproj"))
    document = window.document
    new_id = window.outliner.add("cube")
    count, index = window.undo_stack.count(), window.undo_stack.index()
    heard = []
    document.assets_changed.connect(lambda: heard.append(document.assets["m"].path))
    revision = document.revision

    assert window.file_actions.save_as(str(tmp_path / "b" / "p.animproj"))

    assert heard == ["../a/meshes/m.obj"] and document.revision != revision
    assert document.resolve_asset("m").resolve() == mesh.resolve()
    assert (window.undo_stack.count(), window.undo_stack.index()) == (count, index)
    assert not window.is_dirty()
    window.undo_stack.undo()  # undoes the edit, keeps the save's paths
    assert new_id not in document.objects and document.assets["m"].path == "../a/meshes/m.obj"
