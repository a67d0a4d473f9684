"""A sample document for the key editors' tests and screenshots: a bouncing ball (Bezier, with
aligned and vector handles), a spinning cube (linear and constant keys, rotation in radians) and a
camera easing in (sine, bounce, back), location/rotation/scale channels on each."""

from __future__ import annotations

import math

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject

FPS = 24.0


def _curve(target, rows):
    keys = []
    for i, row in enumerate(rows):
        frame, value, *rest = row
        options = rest[0] if rest else {}
        keys.append(Key(f"k{i}", frame / FPS, value, **options))
    return Curve.from_keys(target, keys)


def sample_document() -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=96)
    doc.apply_patch({("objects", "ball"): SceneObject(name="Ball"), ("objects", "cube"): SceneObject(name="Cube"),
                     ("objects", "camera"): SceneObject(name="Camera", kind="camera")})
    vector = {"handle_left_type": "vector", "handle_right_type": "vector"}
    curves = {
        "ball/location[0]": [(0, -4.0, {"interp": "linear"}), (96, 4.0)],
        "ball/location[1]": [(0, 3.0), (12, 0.0, vector), (24, 2.0), (36, 0.0, vector), (48, 1.2), (60, 0.0, vector),
                             (72, 0.6), (84, 0.0, vector), (96, 0.0)],
        "ball/rotation_euler[2]": [(0, 0.0), (96, -2 * math.pi)],
        "ball/scale[1]": [(0, 1.0), (12, 0.7, {"interp": "constant"}), (14, 1.1), (24, 1.0, {
            "handle_left": (20 / FPS, 1.1), "handle_right": (28 / FPS, 0.9),
            "handle_left_type": "aligned", "handle_right_type": "aligned"}), (36, 0.7), (48, 1.0)],
        "cube/location[2]": [(0, 0.0, {"interp": "constant"}), (24, 1.0, {"interp": "constant"}), (48, 2.0),
                             (72, 1.0, {"interp": "linear"}), (96, 0.0)],
        "cube/rotation_euler[0]": [(0, 0.0, {"interp": "linear"}), (48, math.pi, {"interp": "linear"}),
                                   (96, 2 * math.pi)],
        "cube/rotation_euler[1]": [(0, 0.0), (30, math.radians(45)), (60, math.radians(-30)), (96, 0.0)],
        "cube/scale[0]": [(0, 1.0), (48, 1.5), (96, 1.0)],
        "camera/location[0]": [(0, 0.0, {"interp": "sine", "easing": "ease_in_out"}), (48, 2.0, {"interp": "back"}),
                               (80, 3.0)],
        "camera/location[2]": [(0, 10.0, {"interp": "bounce", "easing": "ease_out"}), (40, 6.0, {"interp": "expo"}),
                               (90, 5.0)],
        "camera/rotation_euler[1]": [(0, 0.0, {"interp": "quad"}), (60, math.radians(20))],
    }
    doc.apply_patch({("curves", target): _curve(target, rows) for target, rows in curves.items()})
    return doc
