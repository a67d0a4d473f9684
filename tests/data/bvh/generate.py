"""Writes the generated BVH files of this folder (run from anywhere: ``python3 tests/data/bvh/generate.py``).

``all_orders.bvh``: a branching skeleton whose joints use each of the six rotation channel orders,
large angles (past ±90° on every axis), position channels on the root (non-zero OFFSET) and on two
non-root joints (one of them under a moving parent), CRLF line ends and tabs.
``partial_channels.bvh``: joints with one or two rotation channels, a joint with no channels, a
root with only Yposition, an End Site with a name and extra spaces (readers other than ours,
Blender's among them, refuse some of these).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

# name, parent, offset, channels
ALL_ORDERS = [
    ("Hips", None, (1.0, 2.0, -0.5), "Xposition Yposition Zposition Zrotation Xrotation Yrotation"),
    ("Spine", "Hips", (0.0, 3.0, 0.2), "Xrotation Yrotation Zrotation"),
    ("Neck", "Spine", (0.1, 4.0, 0.0), "Xrotation Zrotation Yrotation"),
    ("Head", "Neck", (0.0, 1.5, 0.3), "Yrotation Xrotation Zrotation"),
    ("LeftArm", "Spine", (2.0, 3.5, 0.0), "Yrotation Zrotation Xrotation"),
    ("LeftHand", "LeftArm", (3.0, 0.0, 0.4), "Xposition Yposition Zposition Zrotation Yrotation Xrotation"),
    ("RightLeg", "Hips", (-1.0, -0.5, 0.0), "Zrotation Yrotation Xrotation Xposition Yposition Zposition"),
    ("RightFoot", "RightLeg", (0.0, -4.0, 0.5), "Zrotation Xrotation Yrotation"),
]
END_SITES = {"Head": (0.0, 1.0, 0.0), "LeftHand": (1.0, 0.0, 0.0), "RightFoot": (0.0, -0.3, 1.2)}


def _hierarchy(joints, end_sites, named_end=False) -> list[str]:
    lines = ["HIERARCHY"]
    kids: dict = {}
    for name, parent, _, _ in joints:
        kids.setdefault(parent, []).append(name)
    info = {j[0]: j for j in joints}

    def write(name, depth):
        _, parent, offset, channels = info[name]
        pad = "\t" * depth
        lines.append(f"{pad}{'ROOT' if parent is None else 'JOINT'} {name}")
        lines.append(f"{pad}{{")
        lines.append(f"{pad}\tOFFSET {offset[0]:.5f} {offset[1]:.5f} {offset[2]:.5f}")
        count = len(channels.split())
        lines.append(f"{pad}\tCHANNELS {count} {channels}".rstrip())
        for k in kids.get(name, []):
            write(k, depth + 1)
        if name in end_sites:
            e = end_sites[name]
            lines.append(f"{pad}\tEnd Site{'  tip_' + name if named_end else ''}")
            lines.append(f"{pad}\t{{")
            lines.append(f"{pad}\t\tOFFSET  {e[0]:.5f}   {e[1]:.5f} {e[2]:.5f}")
            lines.append(f"{pad}\t}}")
        lines.append(f"{pad}}}")

    for root in kids[None]:
        write(root, 0)
    return lines


def _motion(joints, frames: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(frames) / 30.0
    cols = []
    for name, _, offset, channels in joints:
        for c in channels.split():
            if c.endswith("position"):
                axis = "XYZ".index(c[0])
                cols.append(offset[axis] + rng.uniform(0.3, 2.0) * np.sin(rng.uniform(0.5, 3.0) * t + rng.uniform(0, 6)))
            else:
                amp = rng.uniform(20.0, 170.0)
                cols.append(amp * np.sin(rng.uniform(0.5, 2.5) * t + rng.uniform(0, 6)) + rng.uniform(-10, 10))
    return np.stack(cols, axis=1)


def write(path: Path, joints, end_sites, frames: int, frame_time: str, seed: int, newline: str = "\n",
          named_end: bool = False) -> None:
    lines = _hierarchy(joints, end_sites, named_end)
    motion = _motion(joints, frames, seed)
    lines += ["MOTION", f"Frames: {frames}", f"Frame Time: {frame_time}"]
    lines += [" ".join(f"{v:.6f}" for v in row) for row in motion]
    path.write_bytes((newline.join(lines) + newline).encode("ascii"))


PARTIAL = [
    ("Root", None, (0.0, 0.0, 0.0), "Yposition Yrotation"),
    ("Bend", "Root", (0.0, 2.0, 0.0), "Zrotation"),
    ("Fixed", "Bend", (0.0, 2.0, 0.0), ""),
    ("Twist", "Fixed", (0.5, 1.0, 0.0), "Xrotation Zrotation"),
]


def main() -> None:
    write(HERE / "all_orders.bvh", ALL_ORDERS, END_SITES, 90, "0.0333333", seed=7, newline="\r\n")
    write(HERE / "partial_channels.bvh", PARTIAL, {"Twist": (0.0, 1.0, 0.0)}, 12, "0.04", seed=3, named_end=True)


if __name__ == "__main__":
    main()
