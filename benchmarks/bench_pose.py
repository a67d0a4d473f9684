"""Posing an armature per frame: ``python benchmarks/bench_pose.py [--quick]``.

A 100-bone armature (a root and 10 chains of 9 or 10 bones from it, parents before children), every bone's
location, rotation (Euler XYZ, one curve per component) and scale animated by Bezier curves: 900
curves. One frame is ``core.evaluate.evaluate(document, t)`` at a new time (all curves sampled, all
bone local and world matrices), measured as a fraction of a 60 Hz frame budget (16.7 ms); target
<= 0.05. Beside it, from the same run: the same evaluation of a document with 100 animated objects
instead of bones (the same 900 curves, parented in chains: what bones cost over objects).
All times are the best of several interleaved repeats (the machine is shared).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from animeditor.core.evaluate import evaluate  # noqa: E402
from animeditor.io.project.load import loads_project  # noqa: E402

FRAME_BUDGET_S = 1.0 / 60.0
TARGET = 0.05
BONES = 100
CHAINS = 10


def _keys(prefix: str, rng, base: float, amplitude: float, count: int = 5) -> list[dict]:
    keys = []
    for i in range(count):
        t = i * 0.25
        v = base + amplitude * float(rng.uniform(-1, 1))
        keys.append({"id": f"{prefix}k{i}", "t": t, "value": v, "interp": "bezier",
                     "handle_left": [t - 0.08, v], "handle_right": [t + 0.08, v],
                     "handle_left_type": "auto_clamped", "handle_right_type": "auto_clamped"})
    return keys


def _channels(rng, target: str, prefix: str) -> dict:
    curves = {}
    for prop, base, amp in (("location", 0.0, 0.1), ("rotation_euler", 0.0, 0.8), ("scale", 1.0, 0.1)):
        for c in range(3):
            curves[f"{prefix}_{prop}_{c}"] = {"target": f"{target}/{prop}[{c}]",
                                              "keys": _keys(f"{prefix}{prop[0]}{c}", rng, base, amp)}
    return curves


def armature_project(bones: int = BONES, chains: int = CHAINS, seed: int = 0) -> dict:
    rng = np.random.default_rng(seed)
    sizes = [(bones - 1) // chains + (1 if c < (bones - 1) % chains else 0) for c in range(chains)]
    specs = [{"name": "root", "parent": None, "rest": {"location": [0, 0, 0]}, "length": 0.5, "rotation_mode": "xyz"}]
    for c in range(chains):
        parent = "root"
        for i in range(sizes[c]):
            name = f"c{c}_{i}"
            angle = 2 * np.pi * c / chains
            loc = [0.5 * np.cos(angle), 0.5, 0.5 * np.sin(angle)] if parent == "root" else [0, 0.5, 0]
            specs.append({"name": name, "parent": parent, "rest": {"location": loc}, "length": 0.5,
                          "rotation_mode": "xyz"})
            parent = name
    curves = {}
    for b, spec in enumerate(specs):
        curves.update(_channels(rng, f"rig/bones[{spec['name']}]", f"b{b}"))
    return {"format": "animeditor-project", "format_version": 1, "fps": 24, "frame_range": [0, 24],
            "objects": {"rig": {"name": "Rig", "kind": "armature", "data": {"armature": {"bones": specs}}}},
            "curves": curves}


def objects_project(count: int = BONES, seed: int = 0) -> dict:
    rng = np.random.default_rng(seed)
    objects = {f"o{i}": {"name": f"O{i}", "kind": "empty", "rotation_mode": "xyz"} for i in range(count)}
    for i in range(1, count):
        objects[f"o{i}"]["parent"] = f"o{i - 1}" if i % 10 else "o0"
    curves = {}
    for i in range(count):
        curves.update(_channels(rng, f"o{i}", f"o{i}"))
    return {"format": "animeditor-project", "format_version": 1, "fps": 24, "frame_range": [0, 24],
            "objects": objects, "curves": curves}


def per_frame(document, frames: int) -> float:
    """Best per-frame time of ``evaluate`` over ``frames`` distinct times, seconds."""
    times = []
    for i in range(frames):
        t = (i * 0.37) % 1.0
        start = time.perf_counter()
        evaluate(document, t)
        times.append(time.perf_counter() - start)
    return min(times)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    frames, repeats = (30, 3) if quick else (120, 7)
    armature = loads_project(json.dumps(armature_project()))
    objects = loads_project(json.dumps(objects_project()))
    n_bones = len(evaluate(armature, 0.0).armatures["rig"].names)
    curves = len(armature.curves)
    evaluate(armature, 0.1), evaluate(objects, 0.1)   # packed curves and layouts built (cached on the revision)
    bone_s, object_s = [], []
    for _ in range(repeats):
        bone_s.append(per_frame(armature, frames))
        object_s.append(per_frame(objects, frames))
    bone, obj = min(bone_s), min(object_s)
    fraction = bone / FRAME_BUDGET_S
    print(f"pose of a {n_bones}-bone armature, {curves} curves (location, Euler rotation, scale per bone)")
    print(f"  evaluate per frame:          {bone * 1e3:8.3f} ms = {fraction:.4f} of a 60 Hz frame "
          f"(target <= {TARGET}): {'ok' if fraction <= TARGET else 'MISSED'}")
    print(f"  100 animated objects (same curves): {obj * 1e3:8.3f} ms; bones / objects = {bone / obj:.2f}x")
    return 0 if fraction <= TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
