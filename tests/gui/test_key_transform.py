"""The dope sheet and the curve editor move and scale keys through ONE engine, gui.keys.transform.KeyTransform.

Driven with real mouse and key events: a drag, G and S in each editor run KeyTransform instances
(each editor only converting pixels to the edit), and the same edit made in either editor gives
the same document and one undo step.
"""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QUndoStack

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui.curve_editor.curve_editor import CurveEditor
from animeditor.gui.curve_editor.tool import CurveConversion
from animeditor.gui.dope_sheet.canvas import DopeSheetConversion
from animeditor.gui.dope_sheet.dope_sheet import DopeSheet
from animeditor.gui.keys.transform import KeyTransform
from animeditor.gui.selection import Selection
from animeditor.io.project.save import dumps_project

pytestmark = pytest.mark.gui

FPS = 24.0
Left = Qt.MouseButton.LeftButton
NoMod = Qt.KeyboardModifier.NoModifier


def make_document() -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=60)
    doc.apply_patch({("objects", "ball"): SceneObject(name="Ball")})
    doc.apply_patch({
        ("curves", "bx"): Curve.from_keys("ball/location[0]", [Key(f"k{i}", f / FPS, v) for i, (f, v) in
                                                                enumerate(zip((10, 20, 30), (0.0, 1.0, 0.5)))]),
        ("curves", "by"): Curve.from_keys("ball/location[1]", [Key("k0", 10 / FPS, 2.0), Key("k1", 25 / FPS, 0.0)]),
    })
    return doc


@pytest.fixture
def editors(qtbot):
    """A dope sheet and a curve editor, each on its own copy of the same document (not shown yet:
    see :func:`bring`)."""
    out = {}
    for name, cls in (("dope", DopeSheet), ("curve", CurveEditor)):
        doc, stack, sel = make_document(), QUndoStack(), Selection()
        widget = cls(doc, stack, sel)
        qtbot.addWidget(widget)
        widget.resize(900, 420)
        out[name] = (widget, doc, stack, sel)
    return out


def bring(qtbot, editors, name):
    """Show editor ``name`` alone (the windows would overlap, and the mouse goes to the top one)."""
    for other, (widget, *_) in editors.items():
        if other != name:
            widget.hide()
    widget = editors[name][0]
    widget.show()
    widget.raise_()
    widget.activateWindow()
    qtbot.waitExposed(widget)
    if name == "dope":
        widget.view.axis.left_frame, widget.view.axis.px_per_frame = -2.0, 10.0
        widget.canvas.update()
        widget.canvas.setFocus()
    else:
        widget.view_box.setRange(xRange=(-4, 52), yRange=(-1.0, 3.0), padding=0)
        widget.plot.setFocus()
    return editors[name]


@pytest.fixture
def transforms(monkeypatch):
    """Every KeyTransform that commits or cancels, in order."""
    seen = []
    commit, cancel = KeyTransform.commit, KeyTransform.cancel

    def spy_commit(self):
        seen.append(("commit", self))
        return commit(self)

    def spy_cancel(self):
        seen.append(("cancel", self))
        return cancel(self)

    monkeypatch.setattr(KeyTransform, "commit", spy_commit)
    monkeypatch.setattr(KeyTransform, "cancel", spy_cancel)
    return seen


def frames_of(doc, cid):
    return list(np.round(doc.curves[cid].times * FPS, 9))


def drag(qtbot, widget, start: QPoint, end: QPoint, steps=4):
    qtbot.mousePress(widget, Left, NoMod, start)
    for i in range(1, steps + 1):
        qtbot.mouseMove(widget, start + (end - start) * (i / steps))
    qtbot.mouseRelease(widget, Left, NoMod, end)


def curve_editor_x_for_frames(widget, frames: float) -> int:
    """Pixels along x in the curve editor's viewport for ``frames`` frames."""
    return round(widget.plot_pos(frames, 0.0).x() - widget.plot_pos(0.0, 0.0).x())


def test_a_drag_in_either_editor_runs_one_key_transform_and_gives_the_same_document(editors, qtbot, transforms):
    dope, dope_doc, dope_stack, dope_sel = editors["dope"]
    curve, curve_doc, curve_stack, curve_sel = editors["curve"]
    before = dumps_project(dope_doc)
    assert dumps_project(curve_doc) == before
    for sel in (dope_sel, curve_sel):
        sel.select_keys([("bx", "k1"), ("by", "k1")])

    bring(qtbot, editors, "dope")
    canvas = dope.canvas
    start = canvas.key_pos("bx", "k1")
    drag(qtbot, canvas, start, start + QPoint(31, 2))                 # 3.1 frames: 3
    bring(qtbot, editors, "curve")
    vp = curve.plot.viewport()
    start = curve.key_pos("bx", "k1")
    drag(qtbot, vp, start, start + QPoint(curve_editor_x_for_frames(curve, 3.2), 0))

    assert [kind for kind, _ in transforms] == ["commit", "commit"]
    (_, t_dope), (_, t_curve) = transforms
    assert type(t_dope) is KeyTransform and type(t_curve) is KeyTransform
    assert isinstance(t_dope.conversion, DopeSheetConversion) and isinstance(t_curve.conversion, CurveConversion)
    assert not t_dope.modal and not t_curve.modal
    assert frames_of(dope_doc, "bx") == [10, 23, 30] and frames_of(dope_doc, "by") == [10, 28]
    assert dope_doc.curves["bx"].times[1] == 23 / FPS                  # landed exactly on the frame
    assert dumps_project(curve_doc) == dumps_project(dope_doc)
    for stack in (dope_stack, curve_stack):
        assert stack.count() == 1
        stack.undo()
    assert dumps_project(dope_doc) == before and dumps_project(curve_doc) == before


def test_g_in_either_editor_runs_a_modal_key_transform_and_gives_the_same_document(editors, qtbot, transforms):
    dope, dope_doc, dope_stack, dope_sel = editors["dope"]
    curve, curve_doc, curve_stack, curve_sel = editors["curve"]
    for sel in (dope_sel, curve_sel):
        sel.select_keys([("bx", "k0"), ("by", "k0")])

    bring(qtbot, editors, "dope")
    canvas = dope.canvas
    start = QPoint(300, 150)
    qtbot.mouseMove(canvas, start)
    qtbot.keyClick(canvas, Qt.Key.Key_G)
    qtbot.mouseMove(canvas, start + QPoint(20, 0))
    qtbot.mouseMove(canvas, start + QPoint(52, 0))                    # 5.2 frames: 5
    assert dope_stack.count() == 0
    qtbot.mouseClick(canvas, Left, NoMod, start + QPoint(52, 0))

    bring(qtbot, editors, "curve")
    vp = curve.plot.viewport()
    start = QPoint(300, 200)
    qtbot.mouseMove(vp, start)
    qtbot.keyClick(curve.plot, Qt.Key.Key_G)
    qtbot.mouseMove(vp, start + QPoint(20, 0))
    end = start + QPoint(curve_editor_x_for_frames(curve, 4.8), 0)  # 4.8 frames: 5
    qtbot.mouseMove(vp, end)
    assert curve_stack.count() == 0 and curve.curve("bx") is not curve_doc.curves["bx"]  # a preview, not an edit
    qtbot.keyClick(curve.plot, Qt.Key.Key_Return)

    assert [kind for kind, _ in transforms] == ["commit", "commit"]
    assert all(type(t) is KeyTransform and t.modal for _, t in transforms)
    assert frames_of(dope_doc, "bx") == [15, 20, 30] and frames_of(dope_doc, "by") == [15, 25]
    assert dumps_project(curve_doc) == dumps_project(dope_doc)
    assert dope_stack.count() == 1 and curve_stack.count() == 1
    assert curve.curve("bx") is curve_doc.curves["bx"]                # the preview ended


def test_curve_editor_g_cancels_with_esc_the_right_button_and_an_undo(editors, qtbot, transforms):
    curve, doc, stack, sel = bring(qtbot, editors, "curve")
    vp = curve.plot.viewport()
    sel.select_keys([("bx", "k2")])
    qtbot.keyClick(curve.plot, Qt.Key.Key_Delete)                     # an undo step to undo during G
    sel.select_keys([("bx", "k0")])
    original = doc.curves["bx"]
    start = QPoint(300, 200)
    for cancel in (lambda: qtbot.keyClick(curve.plot, Qt.Key.Key_Escape),
                   lambda: qtbot.mouseClick(vp, Qt.MouseButton.RightButton, NoMod, start + QPoint(40, 0)),
                   stack.undo):
        sel.select_keys([("bx", "k0")])
        qtbot.mouseMove(vp, start)
        qtbot.keyClick(curve.plot, Qt.Key.Key_G)
        qtbot.mouseMove(vp, start + QPoint(40, 0))
        assert curve.tool.transform is not None and curve.tool.transform.running
        cancel()
        assert curve.tool.transform is None and curve.curve("bx") is doc.curves["bx"]
        qtbot.mouseClick(vp, Left, NoMod, start + QPoint(40, 0))        # after a cancel, a click is just a click
        assert not sel.keys                                             # (on empty space: it deselects)
    assert [kind for kind, _ in transforms] == ["cancel", "cancel", "cancel"]
    assert stack.count() == 1 and stack.index() == 0                  # the undo brought k2 back; nothing moved
    assert doc.curves["bx"] is not original and frames_of(doc, "bx") == [10, 20, 30]


def test_curve_editor_s_scales_time_about_the_playhead(editors, qtbot, transforms):
    curve, doc, stack, sel = bring(qtbot, editors, "curve")
    vp = curve.plot.viewport()
    doc.set_time(10 / FPS)
    sel.select_keys([("bx", "k1")])                                   # frame 20, value 1: the value pivot
    before = doc.curves["bx"]
    qtbot.mouseMove(vp, curve.plot_pos(20.0, 1.0))
    qtbot.keyClick(curve.plot, Qt.Key.Key_S)
    qtbot.mouseMove(vp, curve.plot_pos(25.0, 1.0))                    # (25 - 10) / (20 - 10) = 1.5
    qtbot.mouseClick(vp, Left, NoMod, curve.plot_pos(25.0, 1.0))
    assert [kind for kind, _ in transforms] == ["commit"]
    assert transforms[0][1].kind == "scale"
    c = doc.curves["bx"]
    assert frames_of(doc, "bx") == [10, 25, 30]                       # snapped to the frame
    assert c.values[1] == pytest.approx(1.0, abs=0.02) and c.values[0] == before.values[0]
    assert stack.count() == 1
    stack.undo()
    assert doc.curves["bx"] == before
