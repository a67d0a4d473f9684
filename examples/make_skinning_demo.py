"""Build ``examples/skinning_demo.animproj``: skeletons, skinning and inverse kinematics.

Run ``python examples/make_skinning_demo.py [OUT]``. The project holds:
- ``arm_linear`` and ``arm_dq``: the same cylinder "arm" on the same three-bone armature
  (upper arm, forearm, hand), side by side, skinned with automatic weights; the forearm bends 45°
  and twists 180° about its own axis. The left one uses linear blend skinning (glTF's, three.js's):
  at the elbow its cross-section collapses into the "candy wrapper"; the right one uses
  dual-quaternion skinning (Kavan et al. 2007, Blender's "Preserve Volume"), which keeps it round;
- ``leg``: a two-bone IK leg (thigh, shin; analytic two-bone solver) whose foot follows the animated
  ``leg_target`` empty, the knee turned towards the ``knee_pole`` empty; its cylinder is skinned too.
Copy this script to rig your own meshes: it uses only the public model API.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.mesh.primitives import make_primitive
from animeditor.core.scene_object import SceneObject
from animeditor.core.skeleton.armature import Armature, Bone, IKSettings, with_armature
from animeditor.core.skeleton.edits import bind_with_automatic_weights
from animeditor.io.project.save import save_project

FPS = 24.0
FRAME_END = 96
ARM = {"primitive": "cylinder", "radius": 0.22, "depth": 3.0, "sides": 20, "rings": 32}
LEG = {"primitive": "cylinder", "radius": 0.18, "depth": 1.8, "sides": 16, "rings": 16}


def _keys(target: str, points, interp: str = "bezier", **settings) -> Curve:
    """A curve through ``points`` = [(frame, value), ...] with auto-clamped handles."""
    return Curve.from_keys(target, [Key(f"k{i}", f / FPS, v, interp=interp) for i, (f, v) in enumerate(points)],
                           **settings)


def _arm_rig(name: str, x: float, z: float) -> SceneObject:
    """Upper arm 0 → 1.5, forearm 1.5 → 2.6, hand 2.6 → 3.0, standing along +Y from (x, 0, z)."""
    bones = (Bone("upper_arm", length=1.5),
             Bone("forearm", parent="upper_arm", rest_location=(0.0, 1.5, 0.0), length=1.1, rotation_mode="xyz"),
             Bone("hand", parent="forearm", rest_location=(0.0, 1.1, 0.0), length=0.4, rotation_mode="xyz"))
    rig = SceneObject(name, kind="armature", properties={"location": (x, 0.0, z)})
    return with_armature(rig, Armature(bones, display="stick"))


def _leg_rig(x: float, z: float, target: str, pole: str) -> SceneObject:
    """Thigh and shin hanging down from the hip at (x, 2, z); IK on the shin towards ``target``."""
    down = (0.0, 0.0, 0.0, 1.0)   # a half turn about Z: the bones point along -Y
    ik = IKSettings(target=target, chain_length=2, solver="two_bone", pole_target=pole)
    bones = (Bone("thigh", rest_rotation=down, length=0.9),
             Bone("shin", parent="thigh", rest_location=(0.0, 0.9, 0.0), length=0.9, rotation_mode="xyz", ik=ik))
    rig = SceneObject("Leg rig", kind="armature", properties={"location": (x, 2.0, z)})
    return with_armature(rig, Armature(bones))


def skinning_patch(doc: Document, origin=(0.0, 0.0, 0.0), prefix: str = "") -> None:
    """Add the two arms and the IK leg to ``doc`` around ``origin`` (ids prefixed by ``prefix``)."""
    ox, oy, oz = origin
    p = prefix
    objects = {
        f"{p}arm_linear_rig": _arm_rig("Arm rig (linear)", ox - 1.0, oz),
        f"{p}arm_dq_rig": _arm_rig("Arm rig (dual quaternion)", ox + 1.0, oz),
        f"{p}arm_linear": SceneObject("Arm (linear blend skinning)", kind="mesh",
                                      properties={"location": (ox - 1.0, oy + 1.5, oz), "color": (0.85, 0.55, 0.35, 1.0)},
                                      data={"mesh": dict(ARM)}),
        f"{p}arm_dq": SceneObject("Arm (dual-quaternion skinning)", kind="mesh",
                                  properties={"location": (ox + 1.0, oy + 1.5, oz), "color": (0.4, 0.7, 0.55, 1.0)},
                                  data={"mesh": dict(ARM)}),
        f"{p}leg_rig": _leg_rig(ox + 3.5, oz, f"{p}leg_target", f"{p}knee_pole"),
        f"{p}leg": SceneObject("Leg", kind="mesh", properties={"location": (ox + 3.5, oy + 1.1, oz),
                                                               "color": (0.55, 0.6, 0.85, 1.0)},
                               data={"mesh": dict(LEG)}),
        f"{p}leg_target": SceneObject("Leg target", kind="empty", properties={"location": (ox + 3.5, oy + 0.55, oz)}),
        f"{p}knee_pole": SceneObject("Knee pole", kind="empty", properties={"location": (ox + 3.5, oy + 1.2, oz + 2.0)}),
    }
    doc.apply_patch({("objects", oid): obj for oid, obj in objects.items()})
    for mesh_id, rig_id, spec, method in ((f"{p}arm_linear", f"{p}arm_linear_rig", ARM, "linear"),
                                          (f"{p}arm_dq", f"{p}arm_dq_rig", ARM, "dual_quaternion"),
                                          (f"{p}leg", f"{p}leg_rig", LEG, "dual_quaternion")):
        doc.apply_patch(bind_with_automatic_weights(doc, mesh_id, rig_id, make_primitive(spec['primitive'], **{k: v for k, v in spec.items() if k != 'primitive'}), method=method))
    twist = [(0, 0.0), (36, math.pi), (60, math.pi), (96, 0.0)]
    bend = [(0, 0.0), (36, math.radians(45)), (60, math.radians(45)), (96, 0.0)]
    curves = []
    for rig in (f"{p}arm_linear_rig", f"{p}arm_dq_rig"):
        curves.append(_keys(f"{rig}/bones[forearm]/rotation_euler[1]", twist))
        curves.append(_keys(f"{rig}/bones[forearm]/rotation_euler[0]", bend))
    # the foot target steps forward and back in an arc
    # (kept inside the leg's reach: at full stretch the knee angle changes infinitely fast with the
    # target's distance, which no key spacing can follow)
    curves.append(_keys(f"{p}leg_target/location[2]", [(0, oz - 0.5), (48, oz + 0.6), (96, oz - 0.5)]))
    curves.append(_keys(f"{p}leg_target/location[1]", [(0, oy + 0.55), (24, oy + 1.0), (48, oy + 0.55),
                                                        (72, oy + 0.55), (96, oy + 0.55)]))
    doc.apply_patch({("curves", doc.new_id("curves", c.target.replace("/", "_").replace("[", "_").replace("]", ""))): c
                     for c in curves})


def add_skinning_to_showcase(doc: Document) -> None:
    """The arms and the leg, to the left of the showcase's stage."""
    skinning_patch(doc, origin=(-8.0, 0.0, 0.0), prefix="skin_")


def build_skinning_demo() -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=FRAME_END)
    doc.apply_patch({("objects", "ground"): SceneObject(
        "Ground", kind="mesh", properties={"scale": (8.0, 1.0, 5.0), "location": (1.2, 0.0, 0.0),
                                           "color": (0.33, 0.36, 0.4, 1.0)},
        data={"mesh": {"primitive": "plane", "size": 1.0}})})
    skinning_patch(doc)
    doc.view = {"camera": {"target": [1.2, 1.4, 0.0], "distance": 8.5, "yaw_deg": 15.0, "pitch_deg": 12.0}}
    return doc


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "skinning_demo.animproj"
    save_project(build_skinning_demo(), out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
