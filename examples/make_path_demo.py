"""Build ``examples/path_demo.animproj``: path animation, two ways.

Run ``python examples/make_path_demo.py [OUT]``.
- ``flight_path``: a path object, a smooth closed centripetal Catmull-Rom loop over the ground that
  rises and dips as it goes round;
- ``airplane``: follows the loop (``data["follow_path"]``) at constant speed, nose (−Z) along the
  path, up (+Y) kept towards the sky, banking into the turns in proportion to their curvature. Its
  ``path_progress`` is keyed 0 → 1 over the frame range, linear, with cycle extrapolation, so it
  keeps flying laps;
- ``ball``: the linear path without a path object: its location keyed at four points with linear
  interpolation, so between keys x = x0 + (t − t0)/(t1 − t0)·(x1 − x0) on every axis;
- ``ground``: a plane to fly over.
Copy this script to make your own path animations: it uses only the public model API.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.save import save_project

FPS = 24.0
FRAME_END = 120


def _loop_points(count: int = 10) -> list[list[float]]:
    """Points of an egg-shaped loop, 7 × 5 wide, between 1.6 and 3.4 high (rounded: readable JSON)."""
    points = []
    for i in range(count):
        a = 2.0 * math.pi * i / count
        radius_x = 7.0 + 0.8 * math.cos(a)  # a little wider on the +x side
        x, z = radius_x * math.cos(a), 5.0 * math.sin(a)
        y = 2.5 + 0.9 * math.sin(2.0 * a)
        points.append([round(x, 3), round(y, 3), round(z, 3)])
    return points


def _linear(target: str, points, **curve_settings) -> Curve:
    """A linear curve through ``points`` = [(frame, value), ...]."""
    keys = [Key(id=f"k{i}", time_s=frame / FPS, value=value, interp="linear")
            for i, (frame, value) in enumerate(points)]
    return Curve.from_keys(target, keys, **curve_settings)


def build_path_demo() -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=FRAME_END)
    doc.apply_patch({
        ("objects", "ground"): SceneObject("Ground", kind="mesh", properties={"scale": (20.0, 1.0, 14.0),
                                           "color": (0.33, 0.42, 0.3, 1.0)},
                                           data={"mesh": {"primitive": "plane", "size": 1.0}}),
        ("objects", "flight_path"): SceneObject("Flight path", kind="path", data={"path": {
            "points": _loop_points(), "kind": "centripetal", "closed": True}}),
        ("objects", "airplane"): SceneObject("Airplane", kind="mesh", rotation_mode="quaternion",
                                             properties={"color": (0.9, 0.9, 0.95, 1.0)},
                                             data={"mesh": {"primitive": "airplane", "span": 1.6},
                                                   "follow_path": {"path": "flight_path", "constant_speed": True,
                                                                   "orient_to_path": True, "forward_axis": "-z",
                                                                   "up_axis": "y", "bank": 0.0,
                                                                   "bank_per_curvature": 1.2}}),
        ("objects", "ball"): SceneObject("Ball", kind="mesh", properties={"scale": (0.4, 0.4, 0.4),
                                         "color": (0.9, 0.35, 0.2, 1.0)},
                                         data={"mesh": {"primitive": "uv_sphere", "radius": 1.0}}),
    })
    # One lap per frame range, then again: cycle extrapolation repeats 0 → 1, which wraps on a closed path.
    curves = {"airplane_progress": _linear("airplane/path_progress", [(0, 0.0), (FRAME_END, 1.0)],
                                           extrapolation_before="cycle", extrapolation_after="cycle")}
    # The ball's linear path through four points (a key per point, the same frames on every axis).
    ball_points = [(0, (-4.0, 0.4, 3.0)), (40, (-1.0, 0.4, -2.0)), (80, (3.0, 1.5, -1.0)), (FRAME_END, (4.0, 0.4, 3.0))]
    for axis, name in enumerate("xyz"):
        curves[f"ball_{name}"] = _linear(f"ball/location[{axis}]", [(f, p[axis]) for f, p in ball_points])
    doc.apply_patch({("curves", cid): c for cid, c in curves.items()})
    doc.view = {"camera": {"target": [0.0, 1.5, 0.0], "distance": 22.0, "yaw_deg": 25.0, "pitch_deg": 30.0}}
    return doc


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "path_demo.animproj"
    save_project(build_path_demo(), out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
