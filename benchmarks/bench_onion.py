"""Onion skinning and rotation-mode conversion, measured in one run: ``python benchmarks/bench_onion.py``.

Onion skins: one playback loop of the showcase with the ball, the blob (morph) and a skinned arm
selected and 3 + 3 ghosts every 2 frames, the frame alone (``build_frame``) against the frame with its
ghosts (``render.onion.with_ghosts``), on the first loop (every ghost time evaluated) and the second
(every ghost time cached). Conversion: the showcase's Euler airplane to quaternions keeping keys
(adaptive, 0.1°) against baking every frame; both checked within their promises first.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from animeditor.core.rotation import quaternion as quat  # noqa: E402
from animeditor.core.rotation.conversion import convert_rotation_mode, orientations  # noqa: E402
from animeditor.io.project.load import load_project  # noqa: E402
from animeditor.render import onion  # noqa: E402
from animeditor.render.build import build_frame  # noqa: E402
from animeditor.render.camera import Camera  # noqa: E402
from animeditor.render.onion import OnionSettings, with_ghosts  # noqa: E402

CAMERA = Camera(target=(0.0, 0.5, 0.0), distance=9.0, yaw_rad=0.6, pitch_rad=0.4)
SELECTED = ["ball", "blob", "skin_arm_linear"]


def _loop(doc, settings):
    start = time.perf_counter()
    for frame in range(doc.frame_start, doc.frame_end + 1):
        t = frame / doc.fps
        f = build_frame(doc, t, CAMERA, selection=SELECTED)
        if settings is not None:
            f = with_ghosts(f, doc, SELECTED, t, settings)
    return (time.perf_counter() - start) / (doc.frame_end - doc.frame_start + 1)


def main() -> int:
    doc = load_project(ROOT / "examples" / "showcase.animproj")
    settings = OnionSettings(enabled=True, before=3, after=3, step=2)
    _loop(doc, None)   # warm the mesh caches
    plain = min(_loop(doc, None) for _ in range(3))
    onion.stats.update(built=0, reused=0)
    first = _loop(doc, settings)
    built_first = onion.stats["built"]
    second = _loop(doc, settings)
    print(f"{'playback frame (showcase, 3 objects, 3+3 ghosts)':<56} {'ms':>8} {'x frame':>8}")
    print(f"{'  frame alone':<56} {plain * 1e3:8.2f} {1.0:8.2f}")
    print(f"{'  with ghosts, first loop (' + str(built_first) + ' object-times built)':<56} {first * 1e3:8.2f} "
          f"{first / plain:8.2f}")
    print(f"{'  with ghosts, second loop (' + str(onion.stats['built'] - built_first) + ' built: cached)':<56} "
          f"{second * 1e3:8.2f} {second / plain:8.2f}")

    half = np.arange(doc.frame_start * 2, doc.frame_end * 2 + 1) / (2 * doc.fps)
    truth = orientations(doc, "gimbal_euler", half)
    rows = []
    for bake in (False, True):
        start = time.perf_counter()
        patch, report = convert_rotation_mode(doc, "gimbal_euler", "quaternion", bake=bake)
        elapsed = time.perf_counter() - start
        probe = load_project(ROOT / "examples" / "showcase.animproj")
        probe.apply_patch(patch)
        error = float(np.max(quat.angle_between(orientations(probe, "gimbal_euler", half), truth)))
        if not bake and error > math.radians(0.1) + 1e-12:
            print(f"adaptive conversion drifts {math.degrees(error):.3f}° > 0.1°; not timing it")
            return 1
        rows.append((bake, report.keys, report.added, error, elapsed))
    print(f"\n{'Euler airplane -> quaternion':<34} {'keys':>5} {'added':>6} {'max err° (½ frames)':>20} {'ms':>8}")
    for bake, keys, added, error, elapsed in rows:
        label = "bake every frame" if bake else "keep keys (0.1°)"
        print(f"{'  ' + label:<34} {keys:5d} {added:6d} {math.degrees(error):20.4f} {elapsed * 1e3:8.1f}")
    print(f"  keys kept/baked: {rows[0][1] / rows[1][1]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
