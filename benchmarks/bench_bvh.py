"""BVH import: ``python benchmarks/bench_bvh.py [--quick]``.

A generated 10-minute 120 fps clip on the CMU skeleton of ``tests/data/bvh/cmu_01_01.bvh`` (31 joints,
96 channels: 72,000 frames × 96 values, smooth mocap-like curves written with 6 decimals) is imported
with ``animeditor.io.bvh.importer.import_bvh`` (the whole file checked and parsed, the armature and one
linear curve per channel built: 6.9 million keys); the baseline, measured in the same run, is
``numpy.loadtxt`` of its MOTION block alone. Target: import ≤ 3× loadtxt. Also printed: the reader
alone (``read_bvh``) and the quaternion import.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from animeditor.io.bvh.importer import import_bvh  # noqa: E402
from animeditor.io.bvh.reader import read_bvh  # noqa: E402

SOURCE = ROOT / "tests" / "data" / "bvh" / "cmu_01_01.bvh"
TARGET = 3.0


def best_of(repeats: int, fn) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def write_clip(path: Path, frames: int) -> int:
    """The CMU hierarchy with ``frames`` generated frames; returns the line count before the motion."""
    text = SOURCE.read_text()
    head = text[:text.index("MOTION")]
    width = read_bvh(SOURCE).channel_count
    rng = np.random.default_rng(1)
    t = np.arange(frames)[:, None] / 120.0
    motion = (rng.uniform(5, 60, width) * np.sin(rng.uniform(0.2, 3.0, width) * t + rng.uniform(0, 6, width))
              + rng.normal(0, 0.05, (frames, width)))
    with path.open("w") as f:
        f.write(head + f"MOTION\nFrames: {frames}\nFrame Time: 0.0083333\n")
        np.savetxt(f, motion, fmt="%.6f")
    return head.count("\n") + 3


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    frames = 7_200 if quick else 72_000
    repeats = 1 if not quick else 2
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "ten_minutes.bvh"
        skip = write_clip(path, frames)
        size_mb = path.stat().st_size / 1e6
        loadtxt = best_of(repeats, lambda: np.loadtxt(path, skiprows=skip))
        reader = best_of(repeats, lambda: read_bvh(path))
        euler = best_of(repeats, lambda: import_bvh(path))
        quaternion = best_of(1, lambda: import_bvh(path, rotations="quaternion"))
    ratio = euler / loadtxt
    print(f"BVH import: {frames:,} frames × 96 channels ({size_mb:.0f} MB), best of {repeats}")
    print(f"  numpy.loadtxt of the MOTION block (baseline) {loadtxt:8.3f} s   1.00×")
    print(f"  read_bvh (checked, parsed)                   {reader:8.3f} s   {reader / loadtxt:.2f}×")
    print(f"  import_bvh, Euler curves                     {euler:8.3f} s   {ratio:.2f}×   (target ≤ {TARGET:g}×)")
    print(f"  import_bvh, quaternion tracks                {quaternion:8.3f} s   {quaternion / loadtxt:.2f}×")
    ok = ratio <= TARGET
    print("  target met" if ok else "  TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
