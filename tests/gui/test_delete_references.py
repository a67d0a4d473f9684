"""Deleting an object that other things name (an IK target, an armature with skinned meshes, an
object with channels stored in actions) keeps the project loadable, and undo brings it all back."""

from __future__ import annotations

from pathlib import Path

import pytest

from animeditor.core.actions.action import action_channels
from animeditor.core.skeleton.armature import armature_of
from animeditor.gui.object_commands import delete_objects
from animeditor.io.project.load import load_project, loads_project
from animeditor.io.project.save import dumps_project

from .editor_fixtures import editor_env, make_window  # noqa: F401

pytestmark = pytest.mark.gui
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_deleting_an_ik_target_and_an_armature_keeps_the_file_loadable_and_undo_restores(make_window):
    window = make_window(load_project(EXAMPLES / "skinning_demo.animproj"))
    ctx = window.editor_context
    before = dumps_project(window.document)
    assert delete_objects(ctx, ["leg_target", "arm_dq_rig"]) == 2
    doc = window.document
    assert armature_of(doc.objects["leg_rig"]).bone("shin").ik is None     # its target is gone
    assert "skin" not in doc.objects["arm_dq"].data                       # its armature is gone
    loads_project(dumps_project(doc))                                     # still a valid project
    window.undo_stack.undo()
    assert dumps_project(window.document) == before


def test_deleting_an_object_drops_its_channels_from_the_actions(make_window):
    window = make_window(load_project(EXAMPLES / "actions_demo.animproj"))
    doc = window.document
    walk = next(a for a, act in doc.actions.items() if act.name == "walk")
    assert action_channels(doc, walk)[0]
    before = dumps_project(doc)
    delete_objects(window.editor_context, ["character"])
    assert not action_channels(window.document, walk)[0]
    loads_project(dumps_project(window.document))
    window.undo_stack.undo()
    assert dumps_project(window.document) == before
