"""Build ``examples/gimbal_lock.animproj``: the same three keys as Euler angles and as quaternions.

Run ``python examples/make_gimbal_lock.py [OUT]``. Two airplanes make a 180° turn about Y in two
90° steps, keyed at the same frames with the same orientations:

- ``euler_plane`` stores them as XYZ Euler angles (intrinsic, R = Rx·Ry·Rz): (0°, 0°, 0°),
  (90°, 90°, −90°), (180°, 0°, −180°). Each triple is exactly its key's orientation, written as a
  reading that keeps the middle angle within ±90° does: the middle key has Y = 90°, XYZ's gimbal
  lock, where the X and Z rings turn about one axis and only X + Z matters, so X and Z can be
  anything summing to 0. The angles are interpolated linearly, each on its own, so between the keys
  the airplane tumbles off the turn (by 34° halfway) and comes back;
- ``quaternion_plane`` stores the same orientations as a quaternion track interpolated by slerp: it
  turns flat, about Y, at constant speed.

Select ``euler_plane`` and open the rotation inspector to see the rig lock at frame 48, or the
interpolation lab (keys around the playhead) to compare the two paths and their angular speeds.
``add_gimbal_to_showcase(doc)`` adds the same pair to another document (the showcase).
Copy this script to make your own: it uses only the public model API.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.rotation.euler import quat_from_euler
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.save import save_project

FPS = 24.0
FRAME_END = 96
ORDER = "XYZ"
# (fraction of the range, XYZ Euler angles in degrees): a 180° turn about Y in two 90° steps.
KEYS_DEG: tuple[tuple[float, tuple[float, float, float]], ...] = (
    (0.0, (0.0, 0.0, 0.0)),
    (0.5, (90.0, 90.0, -90.0)),
    (1.0, (180.0, 0.0, -180.0)),
)
EULER_COLOR = (0.92, 0.42, 0.36, 1.0)
QUATERNION_COLOR = (0.45, 0.8, 0.5, 1.0)


def _key_frames(frame_start: int, frame_end: int) -> list[float]:
    return [frame_start + f * (frame_end - frame_start) for f, _ in KEYS_DEG]


def gimbal_pair_patch(document: Document, origin=(0.0, 1.5, 0.0), spacing: float = 4.4,
                      ids=("euler_plane", "quaternion_plane")) -> dict:
    """The patch adding the two airplanes (and their curves and track) around ``origin``, keyed over
    the document's frame range. Ids taken in the document get ``.001`` suffixes."""
    euler_id = document.new_id("objects", ids[0])
    quat_id = document.new_id("objects", ids[1])
    x, y, z = origin
    frames = _key_frames(document.frame_start, document.frame_end)
    fps = document.fps
    patch: dict = {
        ("objects", euler_id): SceneObject(
            "Airplane (Euler XYZ)", kind="mesh", rotation_mode=ORDER,
            properties={"location": (x - spacing / 2, y, z), "color": EULER_COLOR},
            data={"mesh": {"primitive": "airplane", "span": 1.6}}),
        ("objects", quat_id): SceneObject(
            "Airplane (quaternion)", kind="mesh", rotation_mode="quaternion",
            properties={"location": (x + spacing / 2, y, z), "color": QUATERNION_COLOR},
            data={"mesh": {"primitive": "airplane", "span": 1.6}}),
    }
    for axis in range(3):
        keys = [Key(f"k{i}", frame / fps, math.radians(deg[axis]), interp="linear")
                for i, (frame, (_, deg)) in enumerate(zip(frames, KEYS_DEG))]
        patch[("curves", document.new_id("curves", f"{euler_id}_rot{'xyz'[axis]}"))] = Curve.from_keys(
            f"{euler_id}/rotation_euler[{axis}]", keys)
    quaternions = [tuple(round(float(c), 15) for c in quat_from_euler([math.radians(a) for a in deg], ORDER))
                   for _, deg in KEYS_DEG]
    patch[("rotation_tracks", document.new_id("rotation_tracks", f"{quat_id}_rotation"))] = RotationTrack.from_keys(
        f"{quat_id}/rotation_quaternion",
        [(f"k{i}", frame / fps, q, "slerp") for i, (frame, q) in enumerate(zip(frames, quaternions))])
    return patch


def add_gimbal_to_showcase(doc: Document) -> None:
    """Add the Euler-vs-quaternion airplane pair to ``doc`` (behind the showcase's stage), keyed over its range."""
    doc.apply_patch(gimbal_pair_patch(doc, origin=(0.0, 2.4, -3.6), spacing=4.0,
                                      ids=("gimbal_euler", "gimbal_quaternion")))


def build_gimbal_lock() -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=FRAME_END)
    doc.apply_patch({("objects", "ground"): SceneObject(
        "Ground", kind="mesh", properties={"scale": (10.0, 1.0, 6.0), "color": (0.33, 0.36, 0.4, 1.0)},
        data={"mesh": {"primitive": "plane", "size": 1.0}})})
    doc.apply_patch(gimbal_pair_patch(doc))
    doc.view = {"camera": {"target": [0.0, 1.3, 0.0], "distance": 10.0, "yaw_deg": 20.0, "pitch_deg": 24.0}}
    return doc


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "gimbal_lock.animproj"
    save_project(build_gimbal_lock(), out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
