"""The rotation inspector and interpolation lab against a frame budget, measured in one run.

Run: ``python benchmarks/bench_rotation_lab.py`` (starts a virtual X display when DISPLAY is unset).

* the lab's comparison of six schemes (121 samples each), against one 60 Hz frame (16.7 ms);
* what the gimbal rig of one object adds to ``build_frame``, against one 60 Hz frame;
* playback with the inspector shown: ``set_frame`` then a synchronous repaint of its gimbal,
  against one frame at 24 fps (41.7 ms); the lab: moving t, then a repaint of its six panels;
* for information: composing 10⁶ rotation pairs in numpy as quaternions (``quaternion.multiply``)
  against 3×3 matrices (``np.matmul``): counted arithmetic (16/12 vs 27/18) is not numpy's speed.

Each line prints the ratio next to its target (medians over the repetitions).
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

FRAME_60HZ_S = 1.0 / 60.0
FRAME_24FPS_S = 1.0 / 24.0


def _median_s(fn, reps: int) -> float:
    times = []
    for _ in range(reps):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def _row(name: str, value_s: float, baseline_s: float, target: float | None, baseline_name: str) -> None:
    ratio = value_s / baseline_s
    verdict = "info" if target is None else ("ok" if ratio <= target else "SLOWER THAN TARGET")
    limit = "" if target is None else f"<= {target:g}"
    print(f"{name:<52} {value_s * 1e3:8.2f} ms / {baseline_name:<22} {baseline_s * 1e3:8.2f} ms  "
          f"ratio {ratio:6.3f} {limit:>7}  {verdict}")


def bench_core() -> None:
    from animeditor.core.rotation import quaternion as quat
    from animeditor.core.rotation.interpolation_compare import PRESETS, compare_interpolations
    from animeditor.core.rotation.matrix import random_quaternions
    from animeditor.io.project.load import load_project
    from animeditor.render.build import build_frame
    from animeditor.render.camera import Camera

    preset = PRESETS[0]
    q0, q1, before, after = preset.quaternions()
    compare_interpolations(q0, q1, preset.order, q_before=before, q_after=after)
    lab_s = _median_s(lambda: compare_interpolations(q0, q1, preset.order, q_before=before, q_after=after), 30)
    # Recomputed when the two orientations change (an edit), not per painted frame: half a frame is plenty.
    _row("lab: six schemes x 121 samples", lab_s, FRAME_60HZ_S, 0.5, "one 60 Hz frame")

    doc = load_project(ROOT / "examples" / "gimbal_lock.animproj")
    camera = Camera(target=(0, 1.3, 0), distance=10.0)
    times = np.arange(97) / doc.fps
    state = {"i": 0}

    def frame(gimbal):
        state["i"] = (state["i"] + 1) % len(times)
        build_frame(doc, float(times[state["i"]]), camera, gimbal_for=gimbal)

    frame(None), frame("euler_plane")
    plain = _median_s(lambda: frame(None), 60)
    with_rig = _median_s(lambda: frame("euler_plane"), 60)
    _row("build_frame: the gimbal rig's extra time", with_rig - plain, FRAME_60HZ_S, 0.1, "one 60 Hz frame")
    print(f"{'':<52} (build_frame {plain * 1e3:.2f} ms without the rig, {with_rig * 1e3:.2f} ms with it)")

    rng = np.random.default_rng(0)
    p, q = random_quaternions(1_000_000, rng), random_quaternions(1_000_000, rng)
    a, b = quat.to_matrix(p), quat.to_matrix(q)
    quat_s = _median_s(lambda: quat.multiply(p, q), 5)
    mat_s = _median_s(lambda: np.matmul(a, b), 5)
    _row("compose 10^6 pairs: quaternion.multiply", quat_s, mat_s, None, "np.matmul 3x3")


def _ensure_display():
    if os.environ.get("DISPLAY") or os.environ.get("QT_QPA_PLATFORM") == "offscreen":
        return None
    from pyvirtualdisplay import Display

    display = Display(visible=False, size=(1600, 1000), color_depth=24)
    display.start()
    return display


def bench_gui() -> None:
    from PySide6.QtGui import QUndoStack
    from PySide6.QtWidgets import QApplication

    from animeditor.gui.context import EditorContext
    from animeditor.gui.inspector.interpolation_lab import InterpolationLab
    from animeditor.gui.inspector.rotation_inspector import RotationInspector
    from animeditor.gui.selection import Selection
    from animeditor.io.project.load import load_project

    app = QApplication.instance() or QApplication([])
    doc = load_project(ROOT / "examples" / "gimbal_lock.animproj")
    selection = Selection()
    selection.select_objects(["euler_plane"])
    inspector = RotationInspector(EditorContext(doc, QUndoStack(), selection))
    inspector.resize(340, 760)
    inspector.show()
    app.processEvents()
    frames = iter(range(10 ** 6))

    def playback_step():
        doc.set_frame(next(frames) % 97)
        inspector.repaint()  # the inspector and every child it shows, the gimbal among them

    playback_step()
    _row("inspector: playback frame (set_frame + repaint)", _median_s(playback_step, 60), FRAME_24FPS_S, 0.5,
         "one 24 fps frame")
    inspector.close()
    lab = InterpolationLab(doc, selection)
    lab.resize(1200, 900)
    lab.show()
    app.processEvents()
    steps = iter(range(10 ** 6))

    def lab_step():
        lab.interpolation.set_t((next(steps) % 100) / 100.0)
        for panel in lab.interpolation.panels.values():
            panel.repaint()

    lab_step()
    _row("lab: move t, repaint six panels", _median_s(lab_step, 30), FRAME_24FPS_S, 1.0, "one 24 fps frame")
    lab.close()


def main() -> int:
    bench_core()
    display = _ensure_display()
    try:
        bench_gui()
    finally:
        if display is not None:
            display.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
