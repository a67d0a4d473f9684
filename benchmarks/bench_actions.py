"""Clip layers: ``python benchmarks/bench_actions.py [--quick]``.

A 50-bone armature with 10 actions, each keying every bone's location and Euler rotation (300
curves an action), stacked as 10 overlapping strips (replace and additive, blend ramps, repeats,
speeds). Measures sampling the stack over 1,000 frames (``evaluate`` per frame: every strip
sampled at its own action time and blended, as the editor plays it) against sampling each strip's
action alone over the same 1,000 frames (``evaluate`` of its solo document; summed over the 10
actions), measured in the same run. Target: stack / separately ≤ 2.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from animeditor.core import vocabulary as V  # noqa: E402
from animeditor.core.actions import edits  # noqa: E402
from animeditor.core.actions.action import Action  # noqa: E402
from animeditor.core.actions.solo import solo_document  # noqa: E402
from animeditor.core.curves.curve import Curve  # noqa: E402
from animeditor.core.document import Document  # noqa: E402
from animeditor.core.evaluate import evaluate  # noqa: E402
from animeditor.core.scene_object import SceneObject  # noqa: E402
from animeditor.core.skeleton.armature import Armature, Bone, with_armature  # noqa: E402

BONES = 50
ACTIONS = 10
FRAMES = 1000
FPS = 30.0
TARGET = 2.0


def build() -> Document:
    rng = np.random.default_rng(4)
    doc = Document(fps=FPS, frame_start=0, frame_end=FRAMES - 1)
    bones = [Bone("b00", length=0.1, rotation_mode="xyz")]
    bones += [Bone(f"b{i:02d}", parent=f"b{i - 1:02d}", rest_location=(0.0, 0.1, 0.0), length=0.1, rotation_mode="xyz")
              for i in range(1, BONES)]
    doc.apply_patch({("objects", "rig"): with_armature(SceneObject("Rig", kind="armature"), Armature(tuple(bones)))})
    for a in range(ACTIONS):
        frames = int(rng.integers(24, 90))
        times = np.arange(0, frames + 1, 6) / FPS
        curves = {}
        for i in range(BONES):
            for prop, scale in (("location", 0.02), ("rotation_euler", 0.3)):
                for axis in range(3):
                    values = scale * np.sin(rng.uniform(0, 6.3) + times * rng.uniform(1, 6))
                    curves[f"a{a}_b{i}_{prop}{axis}"] = Curve.from_arrays(
                        f"rig/bones[b{i:02d}]/{prop}[{axis}]", key_ids=[f"k{j}" for j in range(times.size)],
                        times=times, values=values, interp=np.full(times.size, V.BEZIER, dtype=np.int8))
        doc.apply_patch({("actions", f"act{a}"): Action(f"act{a}", (0, frames), curves)})
    for a in range(ACTIONS):
        start = a * FRAMES / FPS / (ACTIONS + 2)
        patch, _ = edits.add_strip(doc, "rig", f"act{a}", start_s=start, repeat=float(rng.uniform(3, 8)),
                                   scale=float(rng.uniform(0.7, 1.5)), blend_in_s=0.5, blend_out_s=0.5,
                                   mode="add" if a % 4 == 3 else "replace")
        doc.apply_patch(patch)
    return doc


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    frames = 200 if "--quick" in argv else FRAMES
    doc = build()
    times = np.arange(frames) / FPS
    solos = [solo_document(doc, f"act{a}") for a in range(ACTIONS)]
    evaluate(doc, 0.0)
    for solo in solos:
        evaluate(solo, 0.0)
    best_stack, best_apart = float("inf"), float("inf")
    for _ in range(2 if "--quick" in argv else 3):   # interleaved repeats, best of each
        start = time.perf_counter()
        for t in times:
            evaluate(doc, float(t))
        best_stack = min(best_stack, time.perf_counter() - start)
        start = time.perf_counter()
        for solo in solos:
            for t in times:
                evaluate(solo, float(t))
        best_apart = min(best_apart, time.perf_counter() - start)
    ratio = best_stack / best_apart
    print(f"{ACTIONS}-strip stack on a {BONES}-bone armature ({ACTIONS * BONES * 6} curves), {frames} frames:")
    print(f"  strip stack (evaluate per frame)        {best_stack * 1e3:9.1f} ms  ({best_stack / frames * 1e3:.2f} ms a frame)")
    print(f"  each action alone, summed ({ACTIONS} x {frames})  {best_apart * 1e3:9.1f} ms")
    print(f"stack / separately: {ratio:.2f} (target <= {TARGET:g}): {'ok' if ratio <= TARGET else 'MISSED'}")
    return 0 if ratio <= TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
