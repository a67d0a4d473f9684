"""Model-based test of undo: random edit sequences through the editor's commands on a QUndoStack.

After every push the saved JSON (``dumps_project``) is recorded as the state at that stack index;
every undo and redo must reproduce the recorded state, and at the end undoing everything gives the
original document and redoing everything gives the final one.

The saved JSON is compared as text, exactly: undoing a deletion also puts the item back in its
place (``Document.apply_patch`` returns the collection's order in the inverse patch).
"""

import pytest
from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, initialize, invariant, precondition, rule
from PySide6.QtGui import QUndoStack

from animeditor.core import vocabulary as V
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui import object_commands
from animeditor.gui.context import EditorContext
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.selection import Selection
from animeditor.io.project.save import dumps_project

pytestmark = pytest.mark.gui

frames = st.integers(min_value=0, max_value=48)


class UndoMachine(RuleBasedStateMachine):
    @initialize()
    def start(self):
        self.doc = Document(fps=24.0, frame_start=0, frame_end=48)
        self.doc.set_object("ball", SceneObject(name="Ball", kind="mesh", data={"mesh": {"primitive": "uv_sphere"}},
                                                properties={"location": (0.0, 1.0, 0.0)}))
        self.stack = QUndoStack()
        self.selection = Selection()
        self.ctx = EditorContext(self.doc, self.stack, self.selection)
        self.snapshots = [dumps_project(self.doc)]  # snapshots[i]: the document at stack index i

    def _record(self, before_index):
        """After an edit: a push (no merges here) moves the index on by one and drops the redo tail."""
        index = self.stack.index()
        if index != before_index:
            assert index == before_index + 1 == self.stack.count()
            self.snapshots = self.snapshots[:index] + [dumps_project(self.doc)]

    def _edit(self, fn, *args, **kwargs):
        before = self.stack.index()
        fn(*args, **kwargs)
        self._record(before)

    def _pick_object(self, data):
        ids = sorted(self.doc.objects)
        return data.draw(st.sampled_from(ids)) if ids else None

    def _select_some_keys(self, data):
        pairs = sorted((cid, kid) for cid, c in self.doc.curves.items() for kid in c.key_ids)
        chosen = data.draw(st.lists(st.sampled_from(pairs), min_size=1, max_size=4, unique=True)) if pairs else []
        self.selection.select_keys(chosen)
        return chosen

    # ------------------------------------------------------------------ edits
    @rule(kind=st.sampled_from([k for _, k in object_commands.ADDABLE]),
          x=st.floats(-5, 5, allow_nan=False))
    def add_object(self, kind, x):
        self._edit(object_commands.add_object, self.ctx, kind, location=(x, 0.0, 0.0))

    @precondition(lambda self: self.doc.objects)
    @rule(data=st.data())
    def delete_object(self, data):
        self._edit(object_commands.delete_objects, self.ctx, [self._pick_object(data)])

    @precondition(lambda self: self.doc.objects)
    @rule(data=st.data(), name=st.text(alphabet="abcXYZ .", min_size=0, max_size=6))
    def rename_object(self, data, name):
        self._edit(object_commands.rename_object, self.ctx, self._pick_object(data), name)

    @precondition(lambda self: self.doc.objects)
    @rule(data=st.data())
    def duplicate_object(self, data):
        self._edit(object_commands.duplicate_objects, self.ctx, [self._pick_object(data)])

    @precondition(lambda self: self.doc.objects)
    @rule(data=st.data(), frame=frames)
    def insert_key(self, data, frame):
        self.selection.select_objects([self._pick_object(data)])
        self._edit(key_actions.insert_keys, self.ctx, frame / self.doc.fps)

    @precondition(lambda self: self.doc.objects)
    @rule(data=st.data(), prop=st.sampled_from(["location", "scale", "rotation_euler", "color"]),
          component=st.integers(0, 2), value=st.floats(-10, 10, allow_nan=False), frame=frames)
    def edit_property(self, data, prop, component, value, frame):
        oid = self._pick_object(data)
        self._edit(object_commands.set_property, self.ctx, oid, prop, {component: value},
                   time_s=frame / 24.0)

    @precondition(lambda self: self.doc.objects)
    @rule(data=st.data(), mode=st.sampled_from(["xyz", "ZXY", "quaternion"]))
    def rotation_mode(self, data, mode):
        self._edit(object_commands.set_rotation_mode, self.ctx, self._pick_object(data), mode)

    @precondition(lambda self: self.doc.curves)
    @rule(data=st.data(), dt=st.integers(-10, 10), dv=st.floats(-2, 2, allow_nan=False))
    def move_keys(self, data, dt, dv):
        self._select_some_keys(data)
        self._edit(key_actions.move_selected_keys, self.doc, self.stack, self.selection, dt / 24.0, dv)

    @precondition(lambda self: self.doc.curves)
    @rule(data=st.data())
    def delete_keys(self, data):
        self._select_some_keys(data)
        self._edit(key_actions.delete_selected_keys, self.ctx)

    @precondition(lambda self: self.doc.curves)
    @rule(data=st.data(), interp=st.sampled_from(V.INTERPOLATIONS))
    def set_interpolation(self, data, interp):
        self._select_some_keys(data)
        self._edit(key_actions.set_interpolation, self.ctx, interp)

    @precondition(lambda self: self.doc.curves)
    @rule(data=st.data(), handle=st.sampled_from(V.HANDLE_TYPES))
    def set_handle_type(self, data, handle):
        self._select_some_keys(data)
        self._edit(key_actions.set_handle_type, self.ctx, handle)

    @precondition(lambda self: self.doc.curves)
    @rule(data=st.data(), before=st.sampled_from(V.EXTRAPOLATIONS), after=st.sampled_from(V.EXTRAPOLATIONS))
    def set_extrapolation(self, data, before, after):
        self._select_some_keys(data)
        self._edit(key_actions.set_extrapolation, self.ctx, before, after)

    # ------------------------------------------------------------------ undo / redo mid-sequence
    @precondition(lambda self: self.stack.canUndo())
    @rule()
    def undo(self):
        self.stack.undo()

    @precondition(lambda self: self.stack.canRedo())
    @rule()
    def redo(self):
        self.stack.redo()

    @invariant()
    def state_matches_stack_index(self):
        assert dumps_project(self.doc) == self.snapshots[self.stack.index()]

    def teardown(self):
        if not hasattr(self, "stack"):
            return
        self.stack.setIndex(0)
        assert dumps_project(self.doc) == self.snapshots[0]
        self.stack.setIndex(self.stack.count())
        assert dumps_project(self.doc) == self.snapshots[-1]
        assert self.doc.problems() == []


UndoMachine.TestCase.settings = settings(max_examples=30, stateful_step_count=25, deadline=None)


def test_undo_model(qapp):
    UndoMachine.TestCase("runTest").runTest()
