"""Skinning: ``python benchmarks/bench_skinning.py [--quick]``.

100,000 vertices x 4 influences x 64 rigid bones, float64, positions only:

1. ``skin_vertices(method="linear")`` against the straightforward numpy reference measured in the same
   run (gather ``M[vertex_joints]`` (n, k, 4, 4) and one ``np.einsum`` over weights, matrices and
   homogeneous positions). Target: ratio <= 1.0.
2. ``method="dual_quaternion"`` against linear. Target: ratio <= 2.0.

Also shown, not judged: both with normals, and dual quaternions with scaled joints (the Preserve
Volume split). Times are the best of interleaved repeats (the machine is shared).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from animeditor.core.rotation.matrix import random_rotation_matrices  # noqa: E402
from animeditor.core.skeleton.skinning import skin_vertices  # noqa: E402

LINEAR_TARGET = 1.0
DQ_TARGET = 2.0


def setup(vertices: int, influences: int = 4, bones: int = 64, seed: int = 0):
    """Random rest positions, unit normals, rigid joint matrices and normalised weights."""
    rng = np.random.default_rng(seed)
    positions = rng.normal(size=(vertices, 3))
    normals = rng.normal(size=(vertices, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    matrices = np.tile(np.eye(4), (bones, 1, 1))
    matrices[:, :3, :3] = random_rotation_matrices(bones, rng)
    matrices[:, :3, 3] = rng.normal(size=(bones, 3))
    joints = rng.integers(0, bones, size=(vertices, influences))
    weights = rng.random((vertices, influences))
    weights /= weights.sum(axis=1, keepdims=True)
    return positions, normals, matrices, joints, weights


def reference_linear(positions, matrices, joints, weights) -> np.ndarray:
    """The straightforward numpy linear blend: one einsum over the gathered (n, k, 4, 4) matrices."""
    homogeneous = np.concatenate([positions, np.ones((len(positions), 1))], axis=1)
    return np.einsum("nk,nkij,nj->ni", weights, matrices[joints], homogeneous)[:, :3]


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def run(vertices: int = 100_000, repeats: int = 15) -> dict[str, float]:
    """Print and return the two judged ratios (and the best times in ms)."""
    p, nor, m, j, w = setup(vertices)
    scaled = m.copy()
    scaled[::4, :3, :3] *= np.array([1.5, 0.8, 1.2])               # every fourth joint non-uniformly scaled
    error = np.abs(skin_vertices(p, m, j, w)[0] - reference_linear(p, m, j, w)).max()
    cases = {
        "einsum reference": lambda: reference_linear(p, m, j, w),
        "linear": lambda: skin_vertices(p, m, j, w),
        "dual quaternion": lambda: skin_vertices(p, m, j, w, method="dual_quaternion"),
        "linear + normals": lambda: skin_vertices(p, m, j, w, normals=nor),
        "dual quaternion + normals": lambda: skin_vertices(p, m, j, w, method="dual_quaternion", normals=nor),
        "dual quaternion, scaled joints": lambda: skin_vertices(p, scaled, j, w, method="dual_quaternion"),
    }
    best = {name: math.inf for name in cases}
    for _ in range(repeats):                     # interleaved: a burst of load hits every case alike
        for name, fn in cases.items():
            best[name] = min(best[name], timed(fn))
    print(f"Skinning {vertices:,} vertices x 4 influences x 64 bones (float64), best of {repeats} interleaved:")
    for name, seconds in best.items():
        print(f"  {name:<32} {seconds * 1e3:8.2f} ms")
    print(f"  (linear vs reference max |difference| {error:.1e})")
    linear_ratio = best["linear"] / best["einsum reference"]
    dq_ratio = best["dual quaternion"] / best["linear"]
    print(f"linear / einsum reference: {linear_ratio:.2f} (target <= {LINEAR_TARGET}): "
          f"{'OK' if linear_ratio <= LINEAR_TARGET else 'MISSED'}")
    print(f"dual quaternion / linear:  {dq_ratio:.2f} (target <= {DQ_TARGET}): "
          f"{'OK' if dq_ratio <= DQ_TARGET else 'MISSED'}")
    print(f"(with normals: linear {best['linear + normals'] / best['linear']:.2f}x linear, dual quaternion "
          f"{best['dual quaternion + normals'] / best['linear']:.2f}x linear; scaled-joint dual quaternion "
          f"{best['dual quaternion, scaled joints'] / best['linear']:.2f}x linear)")
    return {"linear_vs_reference": linear_ratio, "dual_quaternion_vs_linear": dq_ratio,
            **{f"{name} ms": seconds * 1e3 for name, seconds in best.items()}}


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    ratios = run(vertices=100_000, repeats=4 if quick else 15)
    ok = ratios["linear_vs_reference"] <= LINEAR_TARGET and ratios["dual_quaternion_vs_linear"] <= DQ_TARGET
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
