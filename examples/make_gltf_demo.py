"""Build ``examples/gltf_demo.animproj``: every kind of animation glTF export has to translate.

Run ``python examples/make_gltf_demo.py [OUT]``, then ``animeditor export examples/gltf_demo.animproj
-o demo.glb`` and open ``demo.glb`` in Blender, three.js or any glTF viewer. What each object shows:
- ``stage``: an empty turning slowly (a quaternion track, slerp: exactly glTF LINEAR rotation); the
  hopper, the blinker and the camera are its children, so they turn with it;
- ``hopper``: a cube hopping: X by Bezier keys whose handles sit at 1/3 and 2/3 of each segment
  (a cubic in time: exactly glTF CUBICSPLINE), Y by ``quad`` in-out easing (two parabolas per hop:
  also exact cubics), its scale squashing on constant keys (exactly glTF STEP);
- ``blinker``: a sphere whose colour is keyed linearly (KHR_animation_pointer on its material);
- ``turner``: an arrow whose quaternion track mixes constant, slerp, squad and nlerp keys (squad
  and nlerp have no glTF equivalent: sampled);
- ``long_way``: an arrow turning 300° the long way round (``shortest_arc=False``: split into three
  short arcs, still exact);
- ``tumbler``: an icosphere with Euler curves in ZXY order (glTF has no Euler: sampled into
  quaternions) and ``ping_pong`` extrapolation of its location (baked over the frame range);
- ``stepper``: a cube turning in 90° steps (Euler, constant keys: STEP quaternions, exact);
- ``swinger``: an airplane whose ``rotation_quaternion`` components are keyed (glTF normalises a
  CUBICSPLINE rotation the way the editor normalises the components: exact);
- ``camera``: a camera (55° vertical field of view) looking at the stage, turning with it;
- ``sign``: a plane showing a 2 × 2 flipbook atlas at 4 frames per second, frames switching crisply
  (exactly STEP keys on KHR_texture_transform's offset, through KHR_animation_pointer);
- ``sea``: a plane whose wave texture scrolls (``uv_offset`` keyed linearly: exactly LINEAR);
- ``flame``: a billboard playing the atlas with frame blending (glTF can neither turn a quad to
  the camera nor cross-fade frames: both are reported). The two PNGs are written beside the project.
Copy this script to make your own projects: it uses only the public model API.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Asset, Document
from animeditor.core.rotation.euler import quat_from_euler
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.save import save_project
from animeditor.io.media.textures import write_png

FPS = 24.0
FRAME_END = 96
ATLAS = "gltf_demo_atlas.png"
WAVES = "gltf_demo_waves.png"


def atlas_pixels() -> np.ndarray:
    """A 64 × 64 RGBA sprite sheet of 2 × 2 frames: a disc that grows from frame to frame."""
    size = 32
    y, x = np.mgrid[0:size, 0:size] + 0.5
    out = np.zeros((2 * size, 2 * size, 4), dtype=np.uint8)
    colours = [(230, 80, 40), (240, 150, 40), (250, 210, 60), (255, 245, 160)]
    for frame in range(4):
        row, col = divmod(frame, 2)
        disc = np.hypot(x - size / 2, y - size / 2) <= 5 + 3 * frame
        cell = out[row * size:(row + 1) * size, col * size:(col + 1) * size]
        cell[disc] = colours[frame] + (255,)
        cell[~disc] = (40, 40, 60, 255)
    return out


def wave_pixels() -> np.ndarray:
    """A 64 × 64 RGBA texture of diagonal blue waves (it tiles seamlessly)."""
    y, x = np.mgrid[0:64, 0:64]
    shade = 0.5 + 0.5 * np.sin(2 * np.pi * (x + y) / 32)
    out = np.empty((64, 64, 4), dtype=np.uint8)
    out[..., 0] = (30 + 40 * shade).astype(np.uint8)
    out[..., 1] = (90 + 60 * shade).astype(np.uint8)
    out[..., 2] = (160 + 80 * shade).astype(np.uint8)
    out[..., 3] = 255
    return out


def _uniform_bezier(target: str, points, **settings) -> Curve:
    """Bezier keys through ``points`` = [(frame, value, slope per second), ...], handles at 1/3 of
    each neighbouring segment in time (free handles, so nothing recomputes them)."""
    keys = []
    times = [frame / FPS for frame, _, _ in points]
    for i, (_, value, slope) in enumerate(points):
        t = times[i]
        left = (t - times[i - 1]) / 3.0 if i > 0 else (times[1] - t) / 3.0
        right = (times[i + 1] - t) / 3.0 if i + 1 < len(points) else left
        keys.append(Key(f"k{i}", t, value, handle_left=(t - left, value - slope * left),
                        handle_right=(t + right, value + slope * right), handle_left_type="free",
                        handle_right_type="free"))
    return Curve.from_keys(target, keys, **settings)


def _keys(target: str, points, interp: str, **settings) -> Curve:
    """Keys ``points`` = [(frame, value), ...] all with interpolation ``interp``."""
    return Curve.from_keys(target, [Key(f"k{i}", f / FPS, v, interp=interp, easing="ease_in_out")
                                    for i, (f, v) in enumerate(points)], **settings)


def _quat(axis, degrees):
    half = math.radians(degrees) / 2.0
    n = math.sqrt(sum(a * a for a in axis))
    return (math.cos(half),) + tuple(math.sin(half) * a / n for a in axis)


def build_gltf_demo() -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=FRAME_END)
    mesh = lambda name, **p: {"mesh": {"primitive": name, **p}}  # noqa: E731
    eye_pitch = quat_from_euler([-math.radians(16.0), 0.0, 0.0], "xyz")
    doc.apply_patch({
        ("objects", "ground"): SceneObject("Ground", kind="mesh", properties={"scale": (12.0, 1.0, 12.0),
                                           "color": (0.3, 0.33, 0.36, 1.0)}, data=mesh("plane", size=1.0)),
        ("objects", "stage"): SceneObject("Stage", kind="empty", rotation_mode="quaternion"),
        ("objects", "hopper"): SceneObject("Hopper", kind="mesh", parent="stage",
                                           properties={"location": (0.0, 0.5, 0.0), "scale": (0.5, 0.5, 0.5),
                                                       "color": (0.95, 0.55, 0.15, 1.0)}, data=mesh("cube", size=1.0)),
        ("objects", "blinker"): SceneObject("Blinker", kind="mesh", parent="stage",
                                            properties={"location": (2.5, 0.6, -1.5), "scale": (0.6, 0.6, 0.6),
                                                        "color": (0.2, 0.5, 0.95, 1.0)},
                                            data=mesh("uv_sphere", radius=1.0)),
        ("objects", "turner"): SceneObject("Turner", kind="mesh", rotation_mode="quaternion",
                                           properties={"location": (-3.0, 1.2, -2.0), "color": (0.85, 0.85, 0.3, 1.0)},
                                           data=mesh("arrow", length=1.5)),
        ("objects", "long_way"): SceneObject("Long way", kind="mesh", rotation_mode="quaternion",
                                             properties={"location": (-3.0, 1.2, 1.5), "color": (0.9, 0.3, 0.3, 1.0)},
                                             data=mesh("arrow", length=1.5)),
        ("objects", "tumbler"): SceneObject("Tumbler", kind="mesh", rotation_mode="ZXY",
                                            properties={"location": (3.0, 1.0, 2.0), "scale": (0.6, 0.6, 0.6),
                                                        "color": (0.5, 0.85, 0.45, 1.0)},
                                            data=mesh("icosphere", radius=1.0)),
        ("objects", "stepper"): SceneObject("Stepper", kind="mesh", rotation_mode="xyz",
                                            properties={"location": (0.0, 0.5, 3.0), "scale": (0.5, 0.5, 0.5),
                                                        "color": (0.7, 0.4, 0.85, 1.0)}, data=mesh("cube", size=1.0)),
        ("objects", "swinger"): SceneObject("Swinger", kind="mesh", rotation_mode="quaternion",
                                            properties={"location": (0.0, 3.0, -3.0), "color": (0.9, 0.9, 0.95, 1.0)},
                                            data=mesh("airplane", span=1.6)),
        ("objects", "camera"): SceneObject("Camera", kind="camera", parent="stage", rotation_mode="quaternion",
                                           properties={"location": (0.0, 3.0, 12.0),
                                                       "rotation_quaternion": tuple(float(x) for x in eye_pitch)},
                                           data={"camera": {"fov_y_rad": math.radians(55.0), "near": 0.1,
                                                            "far": 200.0}}),
    })
    curves = {
        # Handles at 1/3 and 2/3 of every segment: x(s) is linear in s, so y is a cubic in time.
        "hop_x": _uniform_bezier("hopper/location[0]", [(0, -2.0, 0.0), (24, -1.0, 2.0), (48, 0.0, 1.5),
                                                         (72, 1.0, 2.0), (96, 2.0, 0.0)]),
        "hop_y": _keys("hopper/location[1]", [(0, 0.5), (12, 2.0), (24, 0.5), (36, 2.0), (48, 0.5), (60, 2.0),
                                              (72, 0.5), (84, 2.0), (96, 0.5)], "quad"),
        "blink_r": _keys("blinker/color[0]", [(0, 0.2), (48, 0.95), (96, 0.2)], "linear"),
        "blink_g": _keys("blinker/color[1]", [(0, 0.5), (48, 0.2), (96, 0.5)], "linear"),
        "tumble_z": _keys("tumbler/rotation_euler[0]", [(0, 0.0), (96, 2.0 * math.pi)], "linear"),
        "tumble_x": Curve.from_keys("tumbler/rotation_euler[1]", [Key("a", 0.0, 0.0), Key("b", 48 / FPS, 1.2),
                                                                 Key("c", 96 / FPS, 0.0)]),
        "tumble_y": _keys("tumbler/location[1]", [(0, 1.0), (32, 2.2)], "sine",
                          extrapolation_after="ping_pong"),
        "step_y": _keys("stepper/rotation_euler[1]", [(0, 0.0), (24, math.pi / 2), (48, math.pi),
                                                      (72, 3 * math.pi / 2), (96, 2 * math.pi)], "constant"),
    }
    for axis in range(3):
        squash = [(0, 0.5), (20, 0.5 if axis == 1 else 0.5), (24, 0.35 if axis == 1 else 0.62), (30, 0.5)]
        curves[f"squash_{axis}"] = _keys(f"hopper/scale[{axis}]", squash, "constant")
    swing = [_quat((0, 0, 1), 0.0), _quat((0, 0, 1), 40.0), _quat((1, 0, 0), 30.0), _quat((0, 0, 1), -40.0),
             _quat((0, 0, 1), 0.0)]
    for c, name in enumerate("wxyz"):
        curves[f"swing_{name}"] = _uniform_bezier(f"swinger/rotation_quaternion[{c}]",
                                                  [(24 * i, q[c], 0.0) for i, q in enumerate(swing)])
    doc.apply_patch({("curves", cid): c for cid, c in curves.items()})
    tracks = {
        "stage_turn": RotationTrack.from_keys("stage/rotation_quaternion", [
            ("a", 0.0, _quat((0, 1, 0), 0.0), "slerp"), ("b", 48 / FPS, _quat((0, 1, 0), 20.0), "slerp"),
            ("c", 96 / FPS, _quat((0, 1, 0), 0.0), "slerp")]),
        "turner_keys": RotationTrack.from_keys("turner/rotation_quaternion", [
            ("hold", 0.0, _quat((1, 0, 0), 0.0), "constant"),
            ("snap", 12 / FPS, _quat((1, 0, 0), 45.0), "slerp"),
            ("roll", 36 / FPS, _quat((0, 0, 1), 90.0), "squad"),
            ("yaw", 60 / FPS, _quat((0, 1, 0), 120.0), "squad"),
            ("tilt", 72 / FPS, _quat((1, 1, 0), 60.0), "nlerp"),
            ("home", 96 / FPS, _quat((1, 0, 0), 0.0), "slerp")]),
        "long_way_keys": RotationTrack.from_keys("long_way/rotation_quaternion", [
            ("start", 0.0, _quat((0, 1, 0), 0.0), "slerp"),
            ("end", 96 / FPS, _quat((0, 1, 0), 300.0), "slerp")], shortest_arc=False),
    }
    doc.apply_patch({("rotation_tracks", tid): t for tid, t in tracks.items()})
    doc.apply_patch({
        ("assets", "atlas"): Asset("image", ATLAS, {"rows": 2, "cols": 2, "frame_count": 4, "filter": "nearest",
                                                     "premultiplied": False}),
        ("assets", "waves"): Asset("image", WAVES),
        ("objects", "sign"): SceneObject("Sign", kind="mesh", rotation_mode="xyz",
                                         properties={"location": (4.5, 1.5, -3.0), "rotation_euler": (1.5707963267948966,
                                                                                                      0.0, 0.0),
                                                     "scale": (1.5, 1.0, 1.5), "color": (1.0, 1.0, 1.0, 1.0)},
                                         data={**mesh("plane", size=1.0), "texture": {"asset": "atlas"},
                                               "flipbook": {"fps": 4.0, "loop": "loop", "blend_frames": False}}),
        ("objects", "sea"): SceneObject("Sea", kind="mesh", properties={"location": (0.0, 0.01, 7.0),
                                                                         "scale": (12.0, 1.0, 2.0),
                                                                         "color": (1.0, 1.0, 1.0, 1.0)},
                                        data={**mesh("plane", size=1.0), "texture": {"asset": "waves"}}),
        ("objects", "flame"): SceneObject("Flame", kind="billboard", properties={"location": (-4.5, 1.5, -3.0)},
                                          data={"texture": {"asset": "atlas", "blend_mode": "additive"},
                                                "flipbook": {"fps": 6.0, "loop": "ping_pong"},
                                                "billboard": {"mode": "spherical", "size": [1.2, 1.2]}}),
        ("curves", "sea_u"): _keys("sea/uv_offset[0]", [(0, 0.0), (96, 2.0)], "linear"),
    })
    doc.view = {"camera": {"target": [0.0, 1.0, 0.0], "distance": 14.0, "yaw_deg": 20.0, "pitch_deg": 22.0}}
    return doc


def add_gltf_to_showcase(doc: Document, *, camera_id: str = "camera", stepper_id: str = "stepper") -> None:
    """Add what glTF export shows best to a project, in one patch: a camera object (55° vertical
    field of view, 14 m out looking at the origin; ``animeditor render --camera Camera`` and every
    glTF viewer use it) and a cube turning in 90° steps on constant keys (exactly glTF STEP keys)."""
    camera = doc.new_id("objects", camera_id)
    stepper = doc.new_id("objects", stepper_id)
    pitch = quat_from_euler([-math.radians(14.0), 0.0, 0.0], "xyz")
    fps = doc.fps
    steps = [(round(i * fps), i * math.pi / 2) for i in range(5)]
    doc.apply_patch({
        ("objects", camera): SceneObject("Camera", kind="camera", rotation_mode="quaternion",
                                         properties={"location": (0.0, 3.5, 14.0),
                                                     "rotation_quaternion": tuple(float(x) for x in pitch)},
                                         data={"camera": {"fov_y_rad": math.radians(55.0), "near": 0.1,
                                                          "far": 200.0}}),
        ("objects", stepper): SceneObject("Stepper", kind="mesh", properties={
            "location": (-2.5, 0.5, 2.5), "scale": (0.5, 0.5, 0.5), "color": (0.7, 0.4, 0.85, 1.0)},
            data={"mesh": {"primitive": "cube", "size": 1.0}}),
        ("curves", doc.new_id("curves", f"{stepper}_steps")): Curve.from_keys(f"{stepper}/rotation_euler[1]", [
            Key(f"k{i}", frame / fps, value, interp="constant") for i, (frame, value) in enumerate(steps)]),
    })


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "gltf_demo.animproj"
    out.parent.mkdir(parents=True, exist_ok=True)
    write_png(atlas_pixels(), out.parent / ATLAS)
    write_png(wave_pixels(), out.parent / WAVES)
    save_project(build_gltf_demo(), out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
