"""Redraw times of the dope sheet and the curve editor with 100 channels x 1,000 keys.

Run: ``python benchmarks/bench_editors.py`` (starts a virtual X display when DISPLAY is unset).
For each editor, framed on all keys (the worst case: every key in view), it measures over 30
repetitions, with ``widget.repaint()`` forcing a synchronous paint:

* scrub: ``document.set_time`` to a new frame, then the repaint;

(the repainted widget is the one that draws: the dope sheet's canvas and the curve editor's plot
viewport; a QGraphicsView's viewport is not repainted by its parents' ``repaint()``, which the
benchmark checks by counting paint events);
* drag step: one mouse move of a running key drag (real QMouseEvents through the widget's own
  handlers: the preview of the moved keys is recomputed), then the repaint.

Target: <= 16 ms each (one frame at 60 Hz). Prints the median and the 90th percentile.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

TARGET_MS = 16.0
REPS = 30
CHANNELS = 100
KEYS = 1000


def _ensure_display():
    if os.environ.get("DISPLAY") or os.environ.get("QT_QPA_PLATFORM") == "offscreen":
        return None
    from pyvirtualdisplay import Display

    display = Display(visible=False, size=(1600, 1000), color_depth=24)
    display.start()
    return display


def build_document():
    """100 curves of 1,000 keys (mixed interpolation), every other frame, on 12 objects."""
    import numpy as np

    from animeditor.core import vocabulary as V
    from animeditor.core.curves.curve import Curve
    from animeditor.core.document import Document
    from animeditor.core.scene_object import SceneObject
    from animeditor.core.target import format_target

    doc = Document(fps=24.0, frame_start=0, frame_end=2000)
    objects = [f"obj{i:02d}" for i in range(12)]
    doc.apply_patch({("objects", o): SceneObject(name=o.title()) for o in objects})
    rng = np.random.default_rng(7)
    patch = {}
    targets = [format_target(o, p, c) for o in objects for p in ("location", "rotation_euler", "scale") for c in range(3)]
    for i, target in enumerate(targets[:CHANNELS]):
        times = (np.arange(KEYS) * 2 + i % 2) / doc.fps
        values = np.cumsum(rng.normal(0, 0.2, KEYS))
        interp = rng.choice([V.BEZIER, V.BEZIER, V.LINEAR, V.CONSTANT, V.SINE], KEYS).astype(np.int8)
        patch[("curves", target)] = Curve.from_arrays(target, key_ids=[f"k{j}" for j in range(KEYS)], times=times,
                                                      values=values, interp=interp)
    doc.apply_patch(patch)
    return doc


class _PaintCounter:
    """Counts paint events of a widget, so the benchmark knows every repaint really painted."""

    def __init__(self, widget) -> None:
        from PySide6.QtCore import QEvent, QObject

        outer = self

        class Filter(QObject):
            def eventFilter(self, obj, event):  # noqa: N802 - Qt override
                if event.type() == QEvent.Type.Paint:
                    outer.count += 1
                return False

        self.count = 0
        self._filter = Filter()
        widget.installEventFilter(self._filter)


def _show(app, widget) -> None:
    from PySide6.QtTest import QTest

    widget.resize(1400, 800)
    widget.show()
    if not QTest.qWaitForWindowExposed(widget, 5000):
        raise RuntimeError("the benchmark window was never exposed; is the X display working?")
    app.processEvents()


_cpu: list[float] = []


def _timed(fn) -> float:
    """Wall-clock ms of ``fn()``; its CPU time (this process only: what the editor itself spent,
    not the time other processes took the cores) goes to ``_cpu``."""
    c0 = time.process_time()
    t0 = time.perf_counter()
    fn()
    wall = (time.perf_counter() - t0) * 1000.0
    _cpu.append((time.process_time() - c0) * 1000.0)
    return wall


def _report(name: str, samples: list[float], cpu: list[float]) -> bool:
    samples = sorted(samples)
    median = statistics.median(samples)
    p90 = samples[int(0.9 * (len(samples) - 1))]
    ok = median <= TARGET_MS
    print(f"  {name:<30} median {median:6.2f} ms  p90 {p90:6.2f} ms  min {samples[0]:6.2f} ms  "
          f"(cpu median {statistics.median(cpu):5.2f} ms)  target <= {TARGET_MS:.0f} ms  "
          f"ratio {median / TARGET_MS:.2f}  {'ok' if ok else 'SLOW'}")
    return ok


def _move(widget, pos, buttons):
    from PySide6.QtCore import QEvent, QPointF, Qt
    from PySide6.QtGui import QMouseEvent
    from PySide6.QtWidgets import QApplication

    point = QPointF(pos)
    event = QMouseEvent(QEvent.Type.MouseMove, point, QPointF(widget.mapToGlobal(point.toPoint())),
                        Qt.MouseButton.NoButton, buttons, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(widget, event)


def _button(widget, kind, pos):
    from PySide6.QtCore import QEvent, QPointF, Qt
    from PySide6.QtGui import QMouseEvent
    from PySide6.QtWidgets import QApplication

    point = QPointF(pos)
    etype = QEvent.Type.MouseButtonPress if kind == "press" else QEvent.Type.MouseButtonRelease
    buttons = Qt.MouseButton.LeftButton if kind == "press" else Qt.MouseButton.NoButton
    event = QMouseEvent(etype, point, QPointF(widget.mapToGlobal(point.toPoint())), Qt.MouseButton.LeftButton,
                        buttons, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(widget, event)


def bench_dope_sheet(app, doc) -> bool:
    from PySide6.QtCore import QPoint, Qt
    from PySide6.QtGui import QUndoStack

    from animeditor.gui.dope_sheet.dope_sheet import DopeSheet
    from animeditor.gui.selection import Selection

    stack, sel = QUndoStack(), Selection()
    widget = DopeSheet(doc, stack, sel)
    _show(app, widget)
    widget.canvas.frame_all()
    app.processEvents()
    canvas = widget.canvas
    painted = _PaintCounter(canvas)
    rows = sum(1 for i in widget.view.index.visible(0, canvas.height()))
    print(f"dope sheet {canvas.width()}x{canvas.height()} px, {rows} rows in view, all 2,000 frames in view")
    scrub = []
    _cpu.clear()
    for i in range(REPS):
        scrub.append(_timed(lambda: (doc.set_frame(100 + 37 * i), canvas.repaint())))
    scrub_cpu = list(_cpu)
    # select the keys of frames 400..800 in every channel (~20,000 keys), grab one and drag it
    sel.select_keys((cid, c.key_ids[j]) for cid, c in doc.curves.items() for j in range(200, 400))
    app.processEvents()
    first = next(iter(doc.curves))
    start = canvas.key_pos(first, doc.curves[first].key_ids[300])
    _button(canvas, "press", start)
    drag = []
    _cpu.clear()
    for i in range(REPS + 1):
        pos = start + QPoint(3 + 2 * i, 0)
        t = _timed(lambda: (_move(canvas, pos, Qt.MouseButton.LeftButton), canvas.repaint()))
        if i:
            drag.append(t)
    drag_cpu = _cpu[1:]
    _button(canvas, "release", start + QPoint(3 + 2 * REPS, 0))
    assert stack.count() == 1, "the drag should have pushed one undo command"
    assert painted.count >= 2 * REPS, f"only {painted.count} paints for {2 * REPS + 1} repaints"
    ok = _report("scrub (set_time + repaint)", scrub, scrub_cpu)
    ok &= _report("key drag step (move + repaint)", drag, drag_cpu)
    widget.close()
    return ok


def bench_curve_editor(app, doc) -> bool:
    import pyqtgraph as pg
    from PySide6.QtCore import QPoint, Qt
    from PySide6.QtGui import QUndoStack

    from animeditor.gui.curve_editor.curve_editor import CurveEditor
    from animeditor.gui.selection import Selection

    pg.setConfigOption("mouseRateLimit", -1)  # let every synthetic move through, as a real fast mouse would
    stack, sel = QUndoStack(), Selection()
    widget = CurveEditor(doc, stack, sel)
    _show(app, widget)
    widget.frame_all()
    app.processEvents()
    vp = widget.plot.viewport()
    painted = _PaintCounter(vp)
    print(f"curve editor {vp.width()}x{vp.height()} px, {len(widget.displayed_ids())} curves shown, "
          f"all keys in view")
    scrub = []
    _cpu.clear()
    for i in range(REPS):
        scrub.append(_timed(lambda: (doc.set_frame(100 + 37 * i), vp.repaint())))
    scrub_cpu = list(_cpu)
    drags = {}
    # drag keys up in value (a drag in time across the neighbours, at 1.6 px per frame, would
    # overwrite them): 10 keys of one curve, then 50 keys spread over 5 curves
    for label, ids in (("1 curve, 10 keys", list(doc.curves)[10:11]), ("5 curves, 50 keys", list(doc.curves)[:5])):
        sel.select_keys((cid, doc.curves[cid].key_ids[j]) for cid in ids for j in range(480, 490))
        app.processEvents()
        start = widget.key_pos(ids[0], doc.curves[ids[0]].key_ids[485])
        before = stack.count()
        _button(vp, "press", start)
        times = []
        _cpu.clear()
        for i in range(REPS + 2):
            pos = start + QPoint(0, -8 - 2 * i)
            t = _timed(lambda: (_move(vp, pos, Qt.MouseButton.LeftButton), vp.repaint()))
            if i > 1:  # the first steps start the drag (pyqtgraph's threshold) and split the layers
                times.append(t)
        _button(vp, "release", start + QPoint(0, -8 - 2 * (REPS + 1)))
        assert stack.count() == before + 1, "the drag should have pushed one undo command"
        drags[label] = (times, _cpu[2:])
    assert painted.count >= 3 * REPS, f"only {painted.count} paints for {3 * REPS + 4} repaints"
    ok = _report("scrub (set_time + repaint)", scrub, scrub_cpu)
    for label, (times, cpu) in drags.items():
        ok &= _report(f"drag step, {label}", times, cpu)
    widget.close()
    return ok


def main() -> int:
    display = _ensure_display()
    os.environ.setdefault("QT_QPA_PLATFORM", "xcb")
    try:
        from PySide6.QtWidgets import QApplication

        app = QApplication.instance() or QApplication([])
        t0 = time.perf_counter()
        doc = build_document()
        print(f"document: {len(doc.curves)} curves x {KEYS} keys (built in {time.perf_counter() - t0:.2f} s); "
              f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores (other work inflates the times)")
        ok = bench_dope_sheet(app, doc)
        ok &= bench_curve_editor(app, build_document())
        print("all targets met" if ok else "some targets missed")
        return 0 if ok else 1
    finally:
        if display is not None:
            display.stop()


if __name__ == "__main__":
    raise SystemExit(main())
