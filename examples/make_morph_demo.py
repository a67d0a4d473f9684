"""Build ``examples/morph_demo.animproj``: mesh animation by morphing, two ways.

Run ``python examples/make_morph_demo.py [OUT]``.
- ``face``: a face-like blob with three blend shapes (morph targets) — ``smile``, ``blink`` and
  ``puff`` — each a procedural displacement of the same sphere, so the project stores only their
  specs. Each weight is an ordinary curve (``face/morph_weight[smile]`` ...), so the dope sheet and
  curve editor edit them like any channel: a smile that builds and fades, two quick blinks, a puff
  held in the middle, and for a second all three at once (the shapes add up);
- ``shifter``: a keyed-state morph (``morph_sequence``) from a sphere into a cube into a star —
  three shapes with the same vertices by construction. Its ``morph_state`` curve keys state i at
  one time each: ease-in-out (sine) from sphere to cube, a hold, then linear to the star and back;
- ``ground``: a plane to stand on.
Copy this script to make your own morphs: it uses only the public model API.
"""

from __future__ import annotations

import sys
from pathlib import Path

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.mesh.morph_objects import TargetSpec, morph_mesh_object, morph_sequence_object, weight_curve
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.save import save_project

FPS = 24.0
FRAME_END = 144
SHAPE = {"segments": 48, "rings": 24}   # 1,175 vertices per shape: smooth, and small in the file


def _seconds(frame: float) -> float:
    return frame / FPS


def build_morph_demo() -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=FRAME_END)
    face = morph_mesh_object("Face", {"shape": "face", **SHAPE}, [
        TargetSpec("smile", {"shape": "face_smile", **SHAPE}),
        TargetSpec("blink", {"shape": "face_blink", **SHAPE}),
        # puff may go past 1 (a slider range of 0..1.5), as Blender allows up to ±10
        TargetSpec("puff", {"shape": "face_puff", **SHAPE}, 0.0, 1.5),
    ], properties={"location": (-1.6, 1.2, 0.0), "color": (0.95, 0.72, 0.55, 1.0)})
    shifter = morph_sequence_object("Shifter", [
        ("sphere", {"shape": "sphere", **SHAPE}),
        ("cube", {"shape": "cube", "size": 1.7, **SHAPE}),
        ("star", {"shape": "star", "points": 5, **SHAPE}),
    ], properties={"location": (1.6, 1.3, 0.0), "color": (0.35, 0.65, 0.95, 1.0)})
    doc.apply_patch({
        ("objects", "ground"): SceneObject("Ground", kind="mesh", properties={"scale": (8.0, 1.0, 5.0),
                                           "color": (0.35, 0.38, 0.42, 1.0)},
                                           data={"mesh": {"primitive": "plane", "size": 1.0}}),
        ("objects", "face"): face,
        ("objects", "shifter"): shifter,
    })
    f = _seconds
    curves = {
        "face_smile": weight_curve("face", "smile", [(f(0), 0.0), (f(24), 1.0), (f(48), 0.0), (f(108), 0.0),
                                                     (f(120), 1.0), (f(144), 0.0)]),
        # blinks are quick and sharp: linear in, linear out
        "face_blink": weight_curve("face", "blink", [(f(0), 0.0), (f(30), 0.0), (f(33), 1.0), (f(36), 0.0),
                                                     (f(80), 0.0), (f(83), 1.0), (f(86), 0.0), (f(110), 0.0),
                                                     (f(113), 1.0), (f(116), 0.0)], interp="linear"),
        "face_puff": weight_curve("face", "puff", [(f(0), 0.0), (f(54), 0.0), (f(66), 1.0), (f(84), 1.0),
                                                   (f(96), 0.0), (f(108), 0.0), (f(120), 0.8), (f(144), 0.0)]),
        # state i at one key each; the interpolation of the key starting a segment shapes s over it
        "shifter_state": Curve.from_keys("shifter/morph_state", [
            Key("sphere", f(0), 0.0, interp="sine", easing="ease_in_out"),
            Key("cube", f(36), 1.0, interp="constant"),
            Key("cube_hold", f(60), 1.0, interp="linear"),
            Key("star", f(96), 2.0, interp="linear"),
            Key("sphere_again", f(144), 0.0),
        ]),
    }
    doc.apply_patch({("curves", cid): c for cid, c in curves.items()})
    doc.view = {"camera": {"target": [0.0, 1.2, 0.0], "distance": 7.5, "yaw_deg": 0.0, "pitch_deg": 8.0}}
    return doc


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "morph_demo.animproj"
    save_project(build_morph_demo(), out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
