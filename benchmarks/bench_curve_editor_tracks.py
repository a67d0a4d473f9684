"""The curve editor drawing quaternion rotation tracks (W X Y Z components, ``gui.curve_editor.tracks``)
against drawing as many curves, measured in the same run.

Run: ``python benchmarks/bench_curve_editor_tracks.py`` (starts a virtual X display when DISPLAY is
unset). Two documents with the same number of drawn channels of 1,000 keys each: 100 Bezier/linear
curves (the baseline), and 25 slerp rotation tracks (4 x 25 = 100 component curves). For each,
framed on all keys, over 30 repetitions with ``repaint()`` forcing a synchronous paint of the plot:

* pan: the view shifted by one frame (every channel re-sampled at the plot's resolution), then the repaint;
* scrub: ``document.set_time`` to a new frame (only the playhead moves), then the repaint.

Prints medians and the tracks / curves ratio (target: pan within 2x of the curves', both <= 16 ms).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

REPS = 30
CHANNELS = 100
KEYS = 1000


def build(kind: str):
    import numpy as np

    from animeditor.core import vocabulary as V
    from animeditor.core.curves.curve import Curve
    from animeditor.core.document import Document
    from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
    from animeditor.core.scene_object import SceneObject
    from animeditor.core.target import format_target

    doc = Document(fps=24.0, frame_start=0, frame_end=2 * KEYS)
    rng = np.random.default_rng(7)
    times = np.arange(KEYS) * 2 / doc.fps
    ids = [f"k{j}" for j in range(KEYS)]
    patch = {}
    if kind == "curves":
        objects = [f"obj{i:02d}" for i in range(12)]
        patch.update({("objects", o): SceneObject(name=o.title()) for o in objects})
        targets = [format_target(o, p, c) for o in objects for p in ("location", "rotation_euler", "scale")
                   for c in range(3)]
        for target in targets[:CHANNELS]:
            interp = rng.choice([V.BEZIER, V.LINEAR], KEYS).astype(np.int8)
            patch[("curves", target)] = Curve.from_arrays(target, key_ids=ids, times=times,
                                                          values=np.cumsum(rng.normal(0, 0.2, KEYS)), interp=interp)
    else:
        for i in range(CHANNELS // 4):
            oid = f"obj{i:02d}"
            patch[("objects", oid)] = SceneObject(name=oid.title(), rotation_mode="quaternion")
            q = np.cumsum(rng.normal(0, 0.2, (KEYS, 4)), axis=0) + np.array([4.0, 0, 0, 0])
            patch[("rotation_tracks", f"{oid}_rotation")] = RotationTrack.from_arrays(
                format_target(oid, "rotation_quaternion"), ids, times, q / np.linalg.norm(q, axis=1, keepdims=True),
                np.full(KEYS, ROTATION_INTERP_CODE["slerp"], np.int8))
    doc.apply_patch(patch)
    return doc


def measure(app, kind: str) -> dict[str, float]:
    from PySide6.QtGui import QUndoStack

    from animeditor.gui.curve_editor.curve_editor import CurveEditor
    from animeditor.gui.selection import Selection

    doc = build(kind)
    widget = CurveEditor(doc, QUndoStack(), Selection())
    widget.resize(1400, 600)
    widget.show()
    for _ in range(5):
        app.processEvents()
    widget.frame_all()
    app.processEvents()
    drawn = len(widget.displayed_ids()) + len(widget.displayed_tracks())
    assert drawn == CHANNELS, drawn
    viewport = widget.plot.viewport()
    out = {}
    (x0, x1), (y0, y1) = widget.view_box.viewRange()
    pans = []
    for r in range(REPS):
        start = time.perf_counter()
        widget.view_box.setRange(xRange=(x0 + r + 1, x1 + r + 1), yRange=(y0, y1), padding=0)
        viewport.repaint()
        pans.append(time.perf_counter() - start)
    out["pan"] = statistics.median(pans) * 1e3
    scrubs = []
    for r in range(REPS):
        start = time.perf_counter()
        doc.set_frame(10 + r)
        viewport.repaint()
        scrubs.append(time.perf_counter() - start)
    out["scrub"] = statistics.median(scrubs) * 1e3
    widget.close()
    widget.deleteLater()
    app.processEvents()
    return out


def main() -> int:
    from bench_editors import _ensure_display

    display = _ensure_display()
    try:
        from PySide6.QtWidgets import QApplication

        app = QApplication.instance() or QApplication([])
        curves = measure(app, "curves")
        tracks = measure(app, "tracks")
        print(f"{CHANNELS} channels x {KEYS} keys, median of {REPS}")
        print(f"{'':8s} {'curves ms':>10s} {'tracks ms':>10s} {'ratio':>7s}")
        for name in ("pan", "scrub"):
            print(f"{name:8s} {curves[name]:10.2f} {tracks[name]:10.2f} {tracks[name] / curves[name]:7.2f}")
        ok = tracks["pan"] <= max(2 * curves["pan"], 16.0) and tracks["scrub"] <= 16.0
        print("met" if ok else "NOT met")
        return 0
    finally:
        if display is not None:
            display.stop()


if __name__ == "__main__":
    sys.exit(main())
