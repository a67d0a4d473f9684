"""Build ``examples/actions_demo.animproj``: several actions on one character, layered and cross-faded.

Run ``python examples/make_actions_demo.py [OUT]``. A stick character (an armature of hips, spine,
head and two legs; a skinned body and two skinned legs) has four actions:
- ``idle`` (2 s): the spine sways;
- ``walk`` (1 s cycle): the legs swing ±25°, the hips bob;
- ``run`` (2/3 s cycle): the legs swing ±45°, the spine leans forward;
- ``nod`` (1 s): the head nods once (meant to be added on top).
Its clip layers (bottom first): ``walk`` from 0 s, cross-faded into ``run`` at 1.5 s over 0.5 s
(Animation ▸ Cross-fade to…), and ``nod`` added on top from 1 s: walk → run with a nod. Select the
character and open the clip editor to see the strips; click an action in the action list to edit it.
Copy this script to make your own: it uses only the public model API.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from animeditor.core.actions import edits
from animeditor.core.actions.action import Action
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.mesh.primitives import make_primitive
from animeditor.core.scene_object import SceneObject
from animeditor.core.skeleton.armature import Armature, Bone, with_armature
from animeditor.core.skeleton.edits import bind_with_automatic_weights
from animeditor.io.project.save import save_project

FPS = 24.0
DOWN = (0.0, 0.0, 0.0, 1.0)   # half a turn about Z: a bone pointing along -Y
BODY = {"primitive": "cylinder", "radius": 0.16, "depth": 0.9, "sides": 16, "rings": 12}
LEG = {"primitive": "cylinder", "radius": 0.09, "depth": 0.9, "sides": 12, "rings": 16}


def _mesh(spec: dict):
    return make_primitive(spec["primitive"], **{k: v for k, v in spec.items() if k != "primitive"})


def _rig(name: str, x: float, z: float) -> SceneObject:
    bones = (Bone("hips", rest_location=(0.0, 0.9, 0.0), length=0.1),
             Bone("spine", parent="hips", rest_location=(0.0, 0.1, 0.0), length=0.55, rotation_mode="xyz"),
             Bone("head", parent="spine", rest_location=(0.0, 0.55, 0.0), length=0.25, rotation_mode="xyz"),
             Bone("thigh.L", parent="hips", rest_location=(0.12, 0.0, 0.0), rest_rotation=DOWN, length=0.45,
                  rotation_mode="xyz"),
             Bone("shin.L", parent="thigh.L", rest_location=(0.0, 0.45, 0.0), length=0.45, rotation_mode="xyz"),
             Bone("thigh.R", parent="hips", rest_location=(-0.12, 0.0, 0.0), rest_rotation=DOWN, length=0.45,
                  rotation_mode="xyz"),
             Bone("shin.R", parent="thigh.R", rest_location=(0.0, 0.45, 0.0), length=0.45, rotation_mode="xyz"))
    return with_armature(SceneObject(name, kind="armature", properties={"location": (x, 0.0, z)}),
                         Armature(bones, display="stick"))


def _curve(target: str, points, **settings) -> Curve:
    return Curve.from_keys(target, [Key(f"k{i}", f / FPS, v) for i, (f, v) in enumerate(points)], **settings)


def _swing(target: str, amplitude: float, frames: int, phase: float = 0.0) -> Curve:
    """A smooth swing keyed at the quarter cycles (Bezier keys, auto-clamped handles)."""
    pts = [(round(frames * k / 4), amplitude * math.sin(phase + k * math.pi / 2)) for k in range(5)]
    return _curve(target, pts)


def _actions(rig: str) -> dict[str, Action]:
    b = lambda bone, prop: f"{rig}/bones[{bone}]/{prop}"  # noqa: E731
    idle = {"sway": _curve(b("spine", "rotation_euler[2]"), [(0, 0.0), (24, math.radians(4)), (48, 0.0)])}
    walk = {"walk_thigh_l": _swing(b("thigh.L", "rotation_euler[0]"), math.radians(25), 24),
            "walk_thigh_r": _swing(b("thigh.R", "rotation_euler[0]"), math.radians(25), 24, math.pi),
            "walk_shin_l": _curve(b("shin.L", "rotation_euler[0]"), [(0, 0.0), (6, 0.0), (12, math.radians(-30)), (18, 0.0), (24, 0.0)]),
            "walk_shin_r": _curve(b("shin.R", "rotation_euler[0]"), [(0, math.radians(-30)), (6, 0.0), (12, 0.0), (18, 0.0), (24, math.radians(-30))]),
            "walk_bob": _curve(b("hips", "location[1]"), [(0, 0.0), (6, 0.03), (12, 0.0), (18, 0.03), (24, 0.0)])}
    run = {"run_thigh_l": _swing(b("thigh.L", "rotation_euler[0]"), math.radians(45), 16),
           "run_thigh_r": _swing(b("thigh.R", "rotation_euler[0]"), math.radians(45), 16, math.pi),
           "run_shin_l": _curve(b("shin.L", "rotation_euler[0]"), [(0, math.radians(-20)), (4, 0.0), (8, math.radians(-70)), (12, math.radians(-40)), (16, math.radians(-20))]),
           "run_shin_r": _curve(b("shin.R", "rotation_euler[0]"), [(0, math.radians(-70)), (4, math.radians(-40)), (8, math.radians(-20)), (12, 0.0), (16, math.radians(-70))]),
           "run_lean": _curve(b("spine", "rotation_euler[0]"), [(0, math.radians(15)), (16, math.radians(15))])}
    nod = {"nod_head": _curve(b("head", "rotation_euler[0]"), [(0, 0.0), (8, math.radians(25)), (16, 0.0), (24, 0.0)])}
    out = {}
    for name, curves, frames in (("idle", idle, 48), ("walk", walk, 24), ("run", run, 16), ("nod", nod, 24)):
        out[name] = Action(name, (0, frames), {f"{rig}_{cid}": c for cid, c in curves.items()})
    return out


def actions_patch(doc: Document, origin=(0.0, 0.0, 0.0), prefix: str = "") -> None:
    """Add the character, its actions and its strip stack to ``doc`` (ids prefixed by ``prefix``)."""
    ox, oy, oz = origin
    rig, body, leg_l, leg_r = (f"{prefix}{n}" for n in ("character", "character_body", "character_leg_l", "character_leg_r"))
    doc.apply_patch({
        ("objects", rig): _rig("Character", ox, oz),
        ("objects", body): SceneObject("Character body", kind="mesh", properties={
            "location": (ox, oy + 1.35, oz), "color": (0.85, 0.7, 0.3, 1.0)}, data={"mesh": dict(BODY)}),
        ("objects", leg_l): SceneObject("Character leg L", kind="mesh", properties={
            "location": (ox + 0.12, oy + 0.45, oz), "color": (0.3, 0.45, 0.8, 1.0)}, data={"mesh": dict(LEG)}),
        ("objects", leg_r): SceneObject("Character leg R", kind="mesh", properties={
            "location": (ox - 0.12, oy + 0.45, oz), "color": (0.3, 0.45, 0.8, 1.0)}, data={"mesh": dict(LEG)}),
    })
    for mesh_id, spec in ((body, BODY), (leg_l, LEG), (leg_r, LEG)):
        doc.apply_patch(bind_with_automatic_weights(doc, mesh_id, rig, _mesh(spec)))
    ids = {}
    for name, action in _actions(rig).items():
        ids[name] = f"{prefix}{name}"
        doc.apply_patch({("actions", ids[name]): action})
    patch, walk = edits.add_strip(doc, rig, ids["walk"], start_s=0.0, repeat=2.0)
    doc.apply_patch(patch)
    patch, run = edits.cross_fade(doc, rig, ids["run"], at_s=1.5, duration_s=0.5)
    doc.apply_patch(patch)
    doc.apply_patch(edits.update_strip(doc, rig, run, repeat=(doc.frame_end / FPS - 1.5) / (16 / FPS)))
    patch, _ = edits.add_strip(doc, rig, ids["nod"], start_s=1.0, mode="add")
    doc.apply_patch(patch)


def add_actions_to_showcase(doc: Document) -> None:
    """The character, at the front right of the showcase's stage."""
    actions_patch(doc, origin=(3.0, 0.0, 1.4), prefix="act_")


def build_actions_demo() -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=96)
    doc.apply_patch({("objects", "ground"): SceneObject(
        "Ground", kind="mesh", properties={"scale": (4.0, 1.0, 4.0), "color": (0.33, 0.36, 0.4, 1.0)},
        data={"mesh": {"primitive": "plane", "size": 1.0}})})
    actions_patch(doc)
    doc.view = {"camera": {"target": [0.0, 0.9, 0.0], "distance": 4.5, "yaw_deg": 35.0, "pitch_deg": 10.0}}
    return doc


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "actions_demo.animproj"
    save_project(build_actions_demo(), out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
