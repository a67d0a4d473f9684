"""The curve editor driven with real mouse and key events through pyqtgraph; assertions on the model."""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QUndoStack

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.gui.curve_editor.curve_editor import CurveEditor
from animeditor.gui.selection import Selection
from animeditor.io.project.save import dumps_project

pytestmark = pytest.mark.gui

FPS = 24.0
Left = Qt.MouseButton.LeftButton
NoMod = Qt.KeyboardModifier.NoModifier


@pytest.fixture(autouse=True)
def every_mouse_move():
    # pyqtgraph drops mouse moves closer than 10 ms apart; synthetic events come faster than that.
    old = pg.getConfigOption("mouseRateLimit")
    pg.setConfigOption("mouseRateLimit", -1)
    yield
    pg.setConfigOption("mouseRateLimit", old)


def bezier(t_frames, value, kid, **kw):
    return Key(kid, t_frames / FPS, value, **kw)


@pytest.fixture
def editor(qtbot):
    doc = Document(fps=FPS, frame_start=0, frame_end=48)
    doc.apply_patch({("objects", "ball"): SceneObject(name="Ball")})
    doc.apply_patch({
        ("curves", "aligned"): Curve.from_keys("ball/location[0]", [
            bezier(0, 0.0, "a"),
            bezier(24, 1.0, "b", handle_left=(18 / FPS, 0.8), handle_right=(30 / FPS, 1.2),
                   handle_left_type="aligned", handle_right_type="aligned"),
            bezier(48, 0.0, "c")]),
        ("curves", "auto"): Curve.from_keys("ball/location[1]", [bezier(0, -0.5, "a"), bezier(24, 0.5, "b"),
                                                                 bezier(48, -0.5, "c")]),
        ("curves", "vector"): Curve.from_keys("ball/location[2]", [
            bezier(0, 1.5, "a"),
            bezier(24, 1.0, "b", handle_left_type="vector", handle_right_type="vector"),
            bezier(48, 1.5, "c")]),
        ("curves", "spin"): Curve.from_keys("ball/rotation_euler[2]", [bezier(0, 0.0, "a", interp="linear"),
                                                                       bezier(48, math.radians(90), "b")]),
    })
    stack, sel = QUndoStack(), Selection()
    widget = CurveEditor(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(900, 520)
    widget.show()
    qtbot.waitExposed(widget)
    return widget, doc, stack, sel


def show_only(widget, curve_id, x_range=(-4, 52), y_range=(-1.0, 2.0)):
    widget.channel_list.pick([curve_id])
    assert widget.displayed_ids() == [curve_id]
    widget.view_box.setRange(xRange=x_range, yRange=y_range, padding=0)


def drag(qtbot, viewport, start: QPoint, end: QPoint, steps=5, modifier=NoMod, before_release=None):
    qtbot.mousePress(viewport, Left, modifier, start)
    for i in range(1, steps + 1):
        qtbot.mouseMove(viewport, start + (end - start) * (i / steps))
    if before_release is not None:
        before_release()
    qtbot.mouseRelease(viewport, Left, modifier, end)


def cubic(p0, p1, p2, p3, s):
    """A point of the cubic Bezier with these control points (the closed form)."""
    return tuple((1 - s) ** 3 * a + 3 * (1 - s) ** 2 * s * b + 3 * (1 - s) * s ** 2 * c + s ** 3 * d
                 for a, b, c, d in zip(p0, p1, p2, p3))


def test_drag_an_aligned_handle_keeps_the_other_collinear(editor, qtbot):
    widget, doc, stack, sel = editor
    show_only(widget, "aligned")
    sel.select_keys([("aligned", "b")])
    vp = widget.plot.viewport()
    start = widget.handle_pos("aligned", "b", "right")
    end = widget.plot_pos(33.0, 1.5)            # (33 frames, 1.5)
    drag(qtbot, vp, start, end)
    assert stack.count() == 1
    c = doc.curves["aligned"]
    i = c.index_of("b")
    key = np.array([c.times[i], c.values[i]])
    right, left = c.handle_right[i] - key, c.handle_left[i] - key
    aimed = np.array([33 / FPS, 1.5]) - key
    # the dragged handle is where the mouse went (to within a pixel)
    px = widget.scene_to_data(QPointF(1, 1)) - widget.scene_to_data(QPointF(0, 0))
    assert abs(right[0] - aimed[0]) * FPS <= abs(px.x()) and abs(right[1] - aimed[1]) <= abs(px.y())
    # the other handle turned to stay collinear (pointing the other way) and kept its length
    assert right[0] * left[1] - right[1] * left[0] == pytest.approx(0.0, abs=1e-12)
    assert np.dot(right, left) < 0
    assert np.hypot(*left) == pytest.approx(np.hypot(6 / FPS, 0.2))
    assert [V.HANDLE_TYPES[c.handle_left_type[i]], V.HANDLE_TYPES[c.handle_right_type[i]]] == ["aligned", "aligned"]
    # the evaluated curve follows the new cubic (key b, its right handle, c's left handle, key c)
    j = c.index_of("c")
    x, y = cubic(key, c.handle_right[i], c.handle_left[j], (c.times[j], c.values[j]), 0.4)
    assert c.sample(np.array([x]))[0] == pytest.approx(y, abs=1e-9)
    stack.undo()
    assert doc.curves["aligned"].handle_right[1].tolist() == [30 / FPS, 1.2]


def test_drag_an_auto_clamped_handle_makes_the_key_aligned(editor, qtbot):
    widget, doc, stack, sel = editor
    show_only(widget, "auto")
    sel.select_keys([("auto", "b")])
    c0 = doc.curves["auto"]
    assert V.HANDLE_TYPES[c0.handle_left_type[1]] == "auto_clamped"
    start = widget.handle_pos("auto", "b", "left")
    drag(qtbot, widget.plot.viewport(), start, widget.plot_pos(16.0, 0.1))
    c = doc.curves["auto"]
    assert [V.HANDLE_TYPES[c.handle_left_type[1]], V.HANDLE_TYPES[c.handle_right_type[1]]] == ["aligned", "aligned"]
    assert c.handle_left[1][1] < 0.5 - 0.2       # really moved down from the flat auto-clamped handle
    assert c.sample(np.array([20 / FPS]))[0] < c0.sample(np.array([20 / FPS]))[0]


def test_drag_a_vector_handle_makes_it_free(editor, qtbot):
    widget, doc, stack, sel = editor
    show_only(widget, "vector")
    sel.select_keys([("vector", "b")])
    start = widget.handle_pos("vector", "b", "right")
    drag(qtbot, widget.plot.viewport(), start, widget.plot_pos(32.0, 0.4))
    c = doc.curves["vector"]
    assert V.HANDLE_TYPES[c.handle_right_type[1]] == "free"
    assert V.HANDLE_TYPES[c.handle_left_type[1]] == "vector"


def test_drag_a_key_in_value_one_undo_step(editor, qtbot):
    widget, doc, stack, sel = editor
    show_only(widget, "aligned")
    before = dumps_project(doc)
    start = widget.key_pos("aligned", "b")
    end = widget.plot_pos(24.0, 1.6)
    drag(qtbot, widget.plot.viewport(), start, end)
    c = doc.curves["aligned"]
    expected = widget.scene_to_data(widget.plot.mapToScene(end)).y() - widget.scene_to_data(widget.plot.mapToScene(start)).y()
    assert c.times[1] == 1.0                              # time unchanged (and snapped)
    assert c.values[1] == pytest.approx(1.0 + expected)
    assert c.values[1] == pytest.approx(1.6, abs=0.02)
    assert sel.keys == {("aligned", "b")}
    assert stack.count() == 1
    stack.undo()
    assert dumps_project(doc) == before


def test_rotation_shown_in_degrees_edited_in_radians(editor, qtbot):
    widget, doc, stack, sel = editor
    show_only(widget, "spin", y_range=(-10, 110))
    assert widget.key_pos("spin", "b") == widget.plot_pos(48.0, 90.0)
    start = widget.key_pos("spin", "b")
    drag(qtbot, widget.plot.viewport(), start, widget.plot_pos(48.0, 60.0), modifier=Qt.KeyboardModifier.ShiftModifier)
    assert math.degrees(doc.curves["spin"].values[1]) == pytest.approx(60.0, abs=0.5)
    assert doc.curves["spin"].times[1] == 2.0   # Shift: locked to the vertical


def test_escape_cancels_a_key_drag(editor, qtbot):
    widget, doc, stack, sel = editor
    show_only(widget, "aligned")
    original = doc.curves["aligned"]
    start = widget.key_pos("aligned", "c")
    drag(qtbot, widget.plot.viewport(), start, widget.plot_pos(40.0, 1.0),
         before_release=lambda: qtbot.keyClick(widget.plot, Qt.Key.Key_Escape))
    assert doc.curves["aligned"] is original and stack.count() == 0
    assert widget.curve("aligned") is original


def test_normalize_changes_the_display_only(editor, qtbot):
    widget, doc, stack, sel = editor
    show_only(widget, "spin", y_range=(-1.5, 1.5))
    before = dumps_project(doc)
    plain = widget.key_pos("spin", "b")
    qtbot.mouseClick(widget.normalize_button, Left)
    assert widget.normalize
    assert dumps_project(doc) == before
    widget.view_box.setRange(xRange=(-4, 52), yRange=(-1.5, 1.5), padding=0)
    # keys 0 and 90 degrees: normalised to -1 and 1
    assert widget.key_pos("spin", "a") == widget.plot_pos(0.0, -1.0)
    assert widget.key_pos("spin", "b") == widget.plot_pos(48.0, 1.0)
    assert widget.key_pos("spin", "b") != plain
    # an edit in the normalised view is in real units: half the display range is 45 degrees
    drag(qtbot, widget.plot.viewport(), widget.key_pos("spin", "b"), widget.plot_pos(48.0, 0.0))
    assert math.degrees(doc.curves["spin"].values[1]) == pytest.approx(45.0, abs=0.6)


def test_click_shift_click_and_box_select(editor, qtbot):
    widget, doc, stack, sel = editor
    show_only(widget, "aligned")
    vp = widget.plot.viewport()
    qtbot.mouseClick(vp, Left, NoMod, widget.key_pos("aligned", "a"))
    assert sel.keys == {("aligned", "a")}
    qtbot.mouseClick(vp, Left, Qt.KeyboardModifier.ShiftModifier, widget.key_pos("aligned", "c"))
    assert sel.keys == {("aligned", "a"), ("aligned", "c")}
    drag(qtbot, vp, widget.plot_pos(20.0, 1.8), widget.plot_pos(50.0, -0.5))
    assert sel.keys == {("aligned", "b"), ("aligned", "c")}
    qtbot.mouseClick(vp, Left, NoMod, widget.plot_pos(10.0, 1.8))
    assert sel.keys == frozenset()


def test_delete_key_and_toolbar_interpolation(editor, qtbot):
    widget, doc, stack, sel = editor
    show_only(widget, "auto")
    qtbot.mouseClick(widget.plot.viewport(), Left, NoMod, widget.key_pos("auto", "b"))
    menu = widget._toolbar_menus[0]
    next(a for a in menu.actions() if a.text() == "Linear").trigger()
    assert V.INTERPOLATIONS[doc.curves["auto"].interp[1]] == "linear"
    widget.plot.setFocus()
    qtbot.keyClick(widget.plot, Qt.Key.Key_X)
    assert doc.curves["auto"].key_ids == ("a", "c")
    assert stack.count() == 2


def test_scrub_with_the_axis_and_the_playhead(editor, qtbot):
    widget, doc, stack, sel = editor
    show_only(widget, "aligned")
    x = widget.plot_pos(12.3, 0.0).x()
    y = widget.plot.mapFromScene(widget.view_box.sceneBoundingRect().bottomLeft()).y() + 8   # on the frame axis
    qtbot.mouseClick(widget.plot.viewport(), Left, NoMod, QPoint(x, y))
    assert doc.time_s == 12 / FPS
    line = widget.plot_pos(12.0, 0.5)
    drag(qtbot, widget.plot.viewport(), line, widget.plot_pos(30.4, 0.5))
    assert doc.time_s == 30 / FPS
    assert widget.playhead.value() == 30.0
    assert stack.count() == 0


def test_home_frames_all_and_f_frames_selected(editor, qtbot):
    widget, doc, stack, sel = editor
    widget.view_box.setRange(xRange=(100, 120), yRange=(5, 6), padding=0)
    widget.plot.setFocus()
    qtbot.keyClick(widget.plot, Qt.Key.Key_Home)
    (x0, x1), (y0, y1) = widget.view_box.viewRange()
    assert x0 < 0 and x1 > 48 and y0 < -0.5 and y1 > 90   # all curves, rotation in degrees
    sel.select_keys([("aligned", "b")])
    qtbot.keyClick(widget.plot, Qt.Key.Key_F)
    (x0, x1), (y0, y1) = widget.view_box.viewRange()
    assert 17 < x0 < 18 and 30 < x1 < 31 and y1 < 2       # key b and its handles at 18 and 30


# ----------------------------------------------------------------------------- drag previews
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from animeditor.core.curves import edits  # noqa: E402
from animeditor.gui.curve_editor.display import SampleCache, DisplayMap, sample_curve  # noqa: E402
from animeditor.gui.curve_editor.preview import preview_move  # noqa: E402

_COLUMNS = ("times", "values", "handle_left", "handle_right", "handle_left_type", "handle_right_type", "interp",
            "easing")


@st.composite
def curves_and_moves(draw):
    n = draw(st.integers(12, 40))
    gaps = draw(st.lists(st.floats(0.05, 1.0), min_size=n, max_size=n))
    times = np.cumsum(gaps)
    values = draw(st.lists(st.floats(-5, 5), min_size=n, max_size=n))
    types = st.sampled_from(["auto_clamped", "auto", "vector", "aligned", "free"])
    keys = []
    for i in range(n):
        lt, rt = draw(types), draw(types)
        gap = float(gaps[i])
        keys.append(Key(f"k{i}", float(times[i]), values[i], interp=draw(st.sampled_from(["bezier", "bezier", "linear", "sine"])),
                        handle_left=(float(times[i]) - gap / 3, values[i] + draw(st.floats(-1, 1))),
                        handle_right=(float(times[i]) + gap / 3, values[i] + draw(st.floats(-1, 1))),
                        handle_left_type=lt, handle_right_type=rt))
    extrapolation = draw(st.sampled_from(["constant", "linear"]))
    curve = Curve.from_keys("o/location[0]", keys, extrapolation_before=extrapolation, extrapolation_after=extrapolation)
    first = draw(st.integers(0, n - 1))
    count = draw(st.integers(1, 4))
    moved = [f"k{i}" for i in range(first, min(first + count, n))]
    dt = draw(st.sampled_from([0.0, 0.0, 0.01, -0.01, 0.5]))
    dv = draw(st.floats(-2, 2))
    return curve, moved, dt, dv


@settings(max_examples=50)
@given(curves_and_moves())
def test_preview_move_matches_edits_move_keys(case):
    curve, moved, dt, dv = case
    expected = edits.move_keys(curve, moved, dt, dv)
    got = preview_move(curve, moved, dt, dv)
    assert got.key_ids == expected.key_ids
    for name in _COLUMNS:
        np.testing.assert_allclose(getattr(got, name), getattr(expected, name), rtol=0, atol=1e-12, err_msg=name)
    t = np.linspace(float(curve.times[0]) - 1, float(curve.times[-1]) + 1, 400)
    np.testing.assert_allclose(got.sample(t), expected.sample(t), rtol=0, atol=1e-9)


@settings(max_examples=25)
@given(curves_and_moves())
def test_spliced_samples_equal_fresh_samples(case):
    # what the curve editor draws after a drag step (re-sampling only the changed span) is what it
    # would draw sampling the new curve from scratch
    curve, moved, dt, dv = case
    fps, first, last, count = 24.0, float(curve.times[0]) * 24 - 5, float(curve.times[-1]) * 24 + 5, 300
    cache = SampleCache()
    cache.get("c", curve, DisplayMap(), fps, first, last, count)
    new = preview_move(curve, moved, dt, dv)
    spliced = cache.get("c", new, DisplayMap(), fps, first, last, count)
    fresh = sample_curve(new, DisplayMap(), fps, first, last, count)
    np.testing.assert_allclose(spliced.solid_x, fresh.solid_x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(spliced.solid_y, fresh.solid_y, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(spliced.dashed_x, fresh.dashed_x)


@settings(max_examples=25)
@given(st.lists(curves_and_moves(), min_size=2, max_size=4), st.floats(-2, 2))
def test_batched_previews_and_samples_match_separate_ones(cases, dv):
    # several curves dragged together: one move_keys and one sample call serve all their windows
    from animeditor.gui.curve_editor.preview import preview_moves

    moves = [(curve, moved, 0.0, dv) for curve, moved, _dt, _dv in cases]
    batched = preview_moves(moves)
    cache = SampleCache()
    fps, first, last, count = 24.0, 0.0, 40 * 24.0, 500
    cache.get_many([(str(i), c, DisplayMap(2.0, 1.0)) for i, (c, *_rest) in enumerate(moves)], fps, first, last, count)
    spliced = cache.get_many([(str(i), c, DisplayMap(2.0, 1.0)) for i, c in enumerate(batched)], fps, first, last, count)
    for (curve, moved, dt, dvalue), got, samples in zip(moves, batched, spliced):
        expected = edits.move_keys(curve, moved, dt, dvalue)
        for name in _COLUMNS:
            np.testing.assert_allclose(getattr(got, name), getattr(expected, name), rtol=0, atol=1e-9, err_msg=name)
        fresh = sample_curve(expected, DisplayMap(2.0, 1.0), fps, first, last, count)
        np.testing.assert_allclose(samples.solid_x, fresh.solid_x, rtol=0, atol=1e-9)
        np.testing.assert_allclose(samples.solid_y, fresh.solid_y, rtol=0, atol=1e-8)


def test_screenshot_of_a_sample_document(qtbot, tmp_path):
    import os

    from animeditor.gui.keys import theme
    from .key_editor_samples import sample_document

    doc = sample_document()
    stack, sel = QUndoStack(), Selection()
    sel.select_objects(["ball"])
    sel.select_keys([("ball/location[1]", "k2"), ("ball/scale[1]", "k3")])
    doc.set_frame(30)
    widget = CurveEditor(doc, stack, sel)
    qtbot.addWidget(widget)
    widget.resize(1100, 420)
    widget.show()
    qtbot.waitExposed(widget)
    qtbot.mouseClick(widget.normalize_button, Left)
    out = os.environ.get("ANIMEDITOR_SCREENSHOTS", str(tmp_path))
    widget.grab().save(os.path.join(out, "curve_editor.png"))
    image = widget.plot.grab().toImage()

    def color_at(point):
        return image.pixelColor(widget.plot.viewport().mapTo(widget.plot, point))

    def close(color, expected, tolerance=40):
        return all(abs(a - b) <= tolerance for a, b in zip(color.getRgb()[:3], expected.getRgb()[:3]))

    assert close(color_at(widget.key_pos("ball/location[1]", "k2")), theme.SELECTED)
    assert close(color_at(widget.key_pos("ball/location[1]", "k4")), theme.CURVE_KEY)
    # the aligned handles of the selected scale key are drawn in Blender's aligned colour
    from animeditor.gui.curve_editor.layers import HANDLE_COLORS

    assert close(color_at(widget.handle_pos("ball/scale[1]", "k3", "right")), HANDLE_COLORS[V.H_ALIGNED])
    assert widget.displayed_ids() == [c for c in doc.curves if c.startswith("ball/")]
