"""Build ``examples/showcase.animproj``: the project a newcomer opens first.

Run ``python examples/make_showcase.py [OUT]``. Every feature of animeditor adds its part here:
- ``ball``: a keyed path (location X linear across the stage) with a Bezier-eased bounce on Y
  (auto-clamped handles: it peaks exactly at the keyed height and never overshoots), cycling;
- ``spinner``: a cube spinning about Y by Euler curves (0 → 360°, linear, cycle extrapolation);
- ``wobbler``: a cube whose tilt uses easing interpolations (back, elastic, bounce);
- ``plane``: an airplane whose rotation is a quaternion track (slerp, shortest arc);
- ``loop`` and ``glider``: a closed centripetal Catmull-Rom path object and an arrow following it
  at constant speed, nose along the path (``data["follow_path"]``, ``path_progress`` keyed 0 → 1);
- ``blob``: a morph mesh whose smile / blink / puff target weights are ordinary curves
  (``morph_weight[smile]`` ...), blended on the GPU;
- ``texture_fireball``: an explosion flipbook on a camera-facing billboard (additive, frame blending):
  orbit the camera to see that it is flat;
- ``gimbal_euler`` / ``gimbal_quaternion``: the same three orientation keys through a 90° pitch as
  XYZ Euler curves and as a slerp quaternion track: the Euler one makes the gimbal-lock detour;
- ``skin_arm_linear`` / ``skin_arm_dq`` and ``skin_leg`` (left of the stage): a cylinder arm on a
  three-bone armature whose forearm bends and twists 180°, linear-blend skinned (the "candy wrapper"
  collapse at the elbow) beside dual-quaternion skinned (keeps its volume), and a two-bone IK leg
  whose foot follows an animated target (``make_skinning_demo.py``);
- ``act_character`` (front right of the stage): a skinned stick character with four actions (idle, walk,
  run, nod) whose clip layers cross-fade walk into run and add a nod on top (``make_actions_demo.py``);
- ``mocap`` (back right): a CMU motion capture clip imported from BVH, its keys reduced and played at
  half speed (``make_mocap_demo.py``);
- ``ground``: a plane to stand on.
Copy this script to make your own projects: it uses only the public model API.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.core.mesh.morph_objects import add_morph_to_showcase
from animeditor.io.project.save import save_project

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the sibling example scripts
from make_gimbal_lock import add_gimbal_to_showcase  # noqa: E402
from make_actions_demo import add_actions_to_showcase  # noqa: E402
from make_mocap_demo import add_mocap_to_showcase  # noqa: E402
from make_skinning_demo import add_skinning_to_showcase  # noqa: E402
from make_texture_demo import add_texture_to_showcase  # noqa: E402

FPS = 24.0


def _keys(target: str, points, interp: str = "bezier", handle: str = "auto_clamped", **curve_settings) -> Curve:
    """A curve through ``points`` = [(frame, value), ...]."""
    keys = [Key(id=f"k{i}", time_s=frame / FPS, value=value, interp=interp,
                handle_left_type=handle, handle_right_type=handle) for i, (frame, value) in enumerate(points)]
    return Curve.from_keys(target, keys, **curve_settings)


def build_showcase(project_dir: Path) -> Document:
    """The showcase document; its images are written to ``project_dir``/textures."""
    doc = Document(fps=FPS, frame_start=0, frame_end=96)
    doc.apply_patch({
        ("objects", "ground"): SceneObject("Ground", kind="mesh", properties={"scale": (8.0, 1.0, 4.0),
                                           "color": (0.35, 0.38, 0.42, 1.0)},
                                           data={"mesh": {"primitive": "plane", "size": 1.0}}),
        ("objects", "ball"): SceneObject("Ball", kind="mesh", properties={"location": (-3.0, 0.5, 0.0),
                                         "scale": (0.5, 0.5, 0.5), "color": (0.9, 0.35, 0.2, 1.0)},
                                         data={"mesh": {"primitive": "uv_sphere", "radius": 1.0}}),
        ("objects", "spinner"): SceneObject("Spinner", kind="mesh", properties={"location": (0.0, 0.6, -2.0),
                                            "scale": (0.6, 0.6, 0.6), "color": (0.25, 0.6, 0.9, 1.0)},
                                            data={"mesh": {"primitive": "cube", "size": 1.0}}),
        ("objects", "wobbler"): SceneObject("Wobbler", kind="mesh", properties={"location": (2.5, 0.6, -2.0),
                                            "scale": (0.5, 0.5, 0.5), "color": (0.5, 0.85, 0.4, 1.0)},
                                            data={"mesh": {"primitive": "cube", "size": 1.0}}),
        ("objects", "plane"): SceneObject("Airplane", kind="mesh", rotation_mode="quaternion",
                                          properties={"location": (0.0, 2.5, 1.5), "color": (0.85, 0.85, 0.9, 1.0)},
                                          data={"mesh": {"primitive": "airplane", "span": 1.6}}),
        ("objects", "loop"): SceneObject("Loop", kind="path", data={"path": {
            "points": [[round(4.5 * math.cos(a), 3), round(3.2 + 0.6 * math.sin(2 * a), 3), round(3.0 * math.sin(a), 3)]
                       for a in (2 * math.pi * i / 8 for i in range(8))],
            "kind": "centripetal", "closed": True}}),
        ("objects", "glider"): SceneObject("Glider", kind="mesh", rotation_mode="quaternion",
                                           properties={"scale": (1.4, 1.4, 1.4), "color": (0.95, 0.8, 0.25, 1.0)},
                                           data={"mesh": {"primitive": "arrow", "length": 1.0},
                                                 "follow_path": {"path": "loop", "constant_speed": True,
                                                                 "orient_to_path": True, "forward_axis": "-z",
                                                                 "up_axis": "y", "bank": 0.0,
                                                                 "bank_per_curvature": 0.8}}),
    })
    # The ball: a linear path across the stage (x = x0 + (t - t0)/(t1 - t0) * (x1 - x0)) ...
    curves = {
        "ball_x": _keys("ball/location[0]", [(0, -3.0), (96, 3.0)], interp="linear",
                        extrapolation_before="constant", extrapolation_after="constant"),
        # ... and a bounce: floor contacts as vector keys (sharp), apexes auto-clamped (flat, no overshoot).
        "ball_y": Curve.from_keys("ball/location[1]", [
            Key("floor0", 0 / FPS, 0.5, handle_left_type="vector", handle_right_type="vector"),
            Key("apex", 12 / FPS, 2.5),
            Key("floor1", 24 / FPS, 0.5, handle_left_type="vector", handle_right_type="vector"),
        ], extrapolation_before="cycle", extrapolation_after="cycle"),
        "glider_progress": _keys("glider/path_progress", [(0, 0.0), (96, 1.0)], interp="linear",
                                 extrapolation_before="cycle", extrapolation_after="cycle"),
        "spin_y": _keys("spinner/rotation_euler[1]", [(0, 0.0), (48, 2 * math.pi)], interp="linear",
                        extrapolation_before="cycle_offset", extrapolation_after="cycle_offset"),
        "wobble_z": Curve.from_keys("wobbler/rotation_euler[2]", [
            Key("rest", 0 / FPS, 0.0, interp="back", easing="ease_out"),
            Key("tilt", 24 / FPS, math.radians(30), interp="elastic", easing="ease_out",
                period_s=6.0 / FPS),
            Key("back", 60 / FPS, 0.0, interp="bounce", easing="ease_out"),
            Key("end", 96 / FPS, 0.0),
        ]),
    }
    doc.apply_patch({("curves", cid): c for cid, c in curves.items()})
    # The airplane: orientation keys interpolated on the sphere of rotations (slerp, shortest arc).
    half = math.sqrt(0.5)
    track = RotationTrack.from_keys("plane/rotation_quaternion", [
        ("level", 0 / FPS, (1.0, 0.0, 0.0, 0.0), "slerp"),
        ("bank", 24 / FPS, (half, 0.0, 0.0, half), "slerp"),            # 90° roll about Z
        ("turn", 48 / FPS, (0.5, 0.5, 0.5, 0.5), "slerp"),              # 120° about (1,1,1)
        ("pitch", 72 / FPS, (half, half, 0.0, 0.0), "slerp"),           # 90° pitch about X
        ("home", 96 / FPS, (1.0, 0.0, 0.0, 0.0), "slerp"),
    ])
    doc.apply_patch({("rotation_tracks", "plane_rot"): track})
    add_morph_to_showcase(doc)
    add_texture_to_showcase(doc, project_dir / "textures")
    add_gimbal_to_showcase(doc)
    add_skinning_to_showcase(doc)
    add_actions_to_showcase(doc)
    add_mocap_to_showcase(doc)
    doc.view = {"camera": {"target": [0.0, 1.2, -0.5], "distance": 10.0, "yaw_deg": 28.0, "pitch_deg": 20.0}}
    return doc


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "showcase.animproj"
    save_project(build_showcase(out.parent), out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
