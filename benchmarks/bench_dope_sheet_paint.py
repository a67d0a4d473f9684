"""What a time change costs the dope sheet: the playhead over cached key layers vs. painting everything.

Run: ``python benchmarks/bench_dope_sheet_paint.py`` (starts a virtual X display when DISPLAY is unset).
On a time change (playback, scrubbing) the dope sheet's canvas repaints only the ruler and the
playhead over its two cached layers (rows + unselected keys, selected keys: ``dope_sheet.paint``'s
``KeyLayers``, re-rendered only when the view, the document's curves or the selection change). The
baseline, measured in the same run, is the same repaint with the layers dropped first, which is
what a canvas painting everything on each time change costs. Documents: the showcase, and 100
channels x 1,000 keys (``bench_editors.build_document``) framed on all keys. Prints median ms and
the ratio baseline / cached.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

REPS = 40


def _median_ms(fn, reps: int = REPS) -> float:
    samples = []
    for i in range(reps):
        t0 = time.perf_counter()
        fn(i)
        samples.append((time.perf_counter() - t0) * 1000.0)
    return statistics.median(samples)


def _measure(app, name: str, doc, frame_all: bool) -> None:
    from PySide6.QtGui import QUndoStack

    from animeditor.gui.dope_sheet.dope_sheet import DopeSheet
    from animeditor.gui.dope_sheet.paint import KeyLayers
    from animeditor.gui.selection import Selection

    from bench_editors import _show

    widget = DopeSheet(doc, QUndoStack(), Selection())
    _show(app, widget)
    if frame_all:
        widget.canvas.frame_all()
    app.processEvents()
    canvas = widget.canvas
    span = max(doc.frame_end - doc.frame_start, 1)

    def cached(i):
        doc.set_frame(doc.frame_start + (7 * i) % span)
        canvas.repaint()

    def everything(i):
        canvas._layers = KeyLayers()   # what painting every row and key again costs
        doc.set_frame(doc.frame_start + (7 * i) % span)
        canvas.repaint()

    everything(0)
    cached(0)
    full = _median_ms(everything)
    fast = _median_ms(cached)
    rows = len(widget.view.index.visible(0, canvas.height()))
    print(f"  {name:<34} {canvas.width()}x{canvas.height()} px, {rows} rows in view: "
          f"everything {full:6.2f} ms, playhead over the cache {fast:6.2f} ms, ratio {full / max(fast, 1e-6):5.1f}x")
    widget.close()


def main() -> int:
    from PySide6.QtWidgets import QApplication

    from bench_editors import _ensure_display, build_document

    from animeditor.io.project.load import load_project

    display = _ensure_display()
    try:
        app = QApplication.instance() or QApplication([])
        print("dope sheet paint on a time change (median of 40):")
        _measure(app, "showcase", load_project(HERE.parent / "examples" / "showcase.animproj"), frame_all=False)
        _measure(app, "100 channels x 1,000 keys, all in view", build_document(), frame_all=True)
    finally:
        if display is not None:
            display.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
