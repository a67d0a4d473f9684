"""Build ``examples/mocap_demo.animproj``: a motion capture clip imported, reduced and retimed.

Run ``python examples/make_mocap_demo.py [OUT]``. The clip is ``tests/data/bvh/cmu_01_01.bvh``, 200
frames (1.67 s at 120 fps) of subject 1, trial 1 of the CMU Graphics Lab Motion Capture Database
(free for any use; see tests/data/bvh/README.md). The script does what a technical artist does
with it, through the same functions the CLI and the editor call:

1. **import** (``io.bvh.importer``, as ``animeditor import cmu_01_01.bvh --scale 0.07``): a 31-bone
   armature, 96 linear curves with a key on every frame (Euler angles in each joint's own ZYX
   channel order, hip positions), one action named after the file;
2. **reduce** (``core.curves.reduce.reduce_curves``, as ``animeditor reduce``): every curve to the
   fewest Bezier keys within 0.5° (angles) and 2 mm (positions) of the capture at every frame and
   half-frame: 19,200 keys before, 2,622 after (largest error 0.5°);
3. **retime** (``core.curves.retime``, a key scale about 0 s): played at half speed, 3.33 s at the
   editor's 24 fps.

The armature stands on the ground at the origin (its object moved so the hips start above it).
``add_mocap_to_showcase`` puts the same clip at the back right of the showcase's stage.
Copy this script to make your own: it uses only the public API.
"""

from __future__ import annotations

import dataclasses

import math
import sys
from pathlib import Path

import numpy as np

from animeditor.core.actions.action import Action
from animeditor.core.curves.reduce import reduce_curves
from animeditor.core.curves.retime import Scale, retime
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.scene_object import SceneObject, with_property
from animeditor.io.bvh.importer import bvh_document
from animeditor.io.bvh.reader import read_bvh
from animeditor.io.project.save import save_project

CLIP = Path(__file__).resolve().parent.parent / "tests" / "data" / "bvh" / "cmu_01_01.bvh"
SCALE = 0.07                 # the conversion's units to metres: the subject is about 1.7 m tall
ANGLE_ERROR_DEG = 0.5
POSITION_ERROR_M = 0.002
SLOWER = 2.0                 # half speed
FPS = 24.0


def mocap_clip(name: str = "cmu_01_01"):
    """(curves, armature object, action, stats) of the imported, reduced and retimed clip."""
    imported, _ = bvh_document(read_bvh(CLIP), name, scale=SCALE)
    curves = dict(imported.curves)
    errors = {cid: ANGLE_ERROR_DEG if "rotation_euler" in c.target else POSITION_ERROR_M for cid, c in curves.items()}
    reduced, stats = reduce_curves(curves, errors, fps=imported.fps)
    curves.update(reduced)
    slowed = retime(curves, {cid: c.key_ids for cid, c in curves.items()}, Scale(pivot_s=0.0, factor=SLOWER))
    curves.update(slowed)
    arm = imported.objects[name]
    pose = evaluate(imported, 0.0).armatures[name]
    hips = pose.heads()[pose.index["Hips"]]
    feet = pose.heads().min(axis=0)[1]
    arm = with_property(arm, "location", (-float(hips[0]), -float(feet) + 0.02, -float(hips[2])))
    end = math.ceil((imported.frame_end / imported.fps) * SLOWER * FPS)
    action = Action(name, (0, end))
    return curves, arm, action, stats


def build_mocap_demo() -> tuple[Document, object]:
    curves, arm, action, stats = mocap_clip()
    doc = Document(fps=FPS, frame_start=0, frame_end=action.frame_range[1])
    patch = {("objects", "ground"): SceneObject("Ground", kind="mesh", properties={
        "scale": (3.0, 1.0, 3.0), "color": (0.33, 0.36, 0.4, 1.0)}, data={"mesh": {"primitive": "plane", "size": 1.0}}),
        ("objects", arm.name): arm, ("actions", action.name): action}
    patch.update({("curves", cid): c for cid, c in curves.items()})
    doc.apply_patch(patch)
    doc.view = {"camera": {"target": [0.3, 0.9, 0.3], "distance": 4.5, "yaw_deg": 35.0, "pitch_deg": 10.0}}
    return doc, stats


def add_mocap_to_showcase(doc: Document) -> None:
    """The clip at the back right of the showcase's stage, under its own ids (``mocap`` ...)."""
    curves, arm, action, _ = mocap_clip("mocap")
    # The action spans the showcase's range (its last pose held to the end, as the editor plays it),
    # so a viewer playing the exported clip once holds that pose too instead of ending before the scene.
    action = dataclasses.replace(action, frame_range=(doc.frame_start, doc.frame_end))
    x, y, z = arm.value("location")
    arm = with_property(arm, "location", (x + 3.0, y, z - 1.2))
    patch = {("objects", "mocap"): arm, ("actions", "mocap"): action}
    patch.update({("curves", cid): c for cid, c in curves.items()})
    doc.apply_patch(patch)


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "mocap_demo.animproj"
    doc, stats = build_mocap_demo()
    save_project(doc, out)
    print(f"wrote {out}: {stats.keys_before:,} keys reduced to {stats.keys_after:,} "
          f"(largest error {stats.max_error:.3g})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
