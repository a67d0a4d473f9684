"""Rotation math against scipy, measured in one run: ``python benchmarks/bench_rotation.py``.

Each row times our function and scipy's on the same data (best of several repeats) and prints the
ratio ours / scipy next to its target. Correctness is checked on the same outputs before timing.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from animeditor.core.rotation import quaternion as quat  # noqa: E402
from animeditor.core.rotation.euler import quat_from_euler  # noqa: E402
from animeditor.core.rotation.quaternion_keys import QUAT_SLERP, sample_quaternion_keys  # noqa: E402


def best_time_s(fn, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def _check(name: str, ok: bool) -> None:
    if not ok:
        raise SystemExit(f"{name}: our result disagrees with scipy's; not timing it")


def bench_euler_to_quat(n: int, repeats: int) -> tuple[str, float, float, float]:
    order = "XYZ"
    angles = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(n, 3))
    ours = quat_from_euler(angles, order)
    theirs = Rotation.from_euler(order, angles).as_quat(scalar_first=True)
    _check("euler->quat", np.max(quat.angle_between(ours, theirs)) < 1e-12)
    return (f"Euler -> quaternion, {n:,} ({order})",
            best_time_s(lambda: quat_from_euler(angles, order), repeats),
            best_time_s(lambda: Rotation.from_euler(order, angles), repeats), 0.2)


def bench_slerp_track(n_keys: int, n_samples: int, repeats: int) -> tuple[str, float, float, float]:
    rng = np.random.default_rng(1)
    times = np.cumsum(rng.uniform(0.5, 1.5, n_keys))
    rotations = Rotation.random(n_keys, random_state=2)
    keys = rotations.as_quat(scalar_first=True)
    codes = np.full(n_keys, QUAT_SLERP, dtype=np.int8)
    t = np.sort(rng.uniform(times[0], times[-1], n_samples))
    slerp = Slerp(times, rotations)
    ours = sample_quaternion_keys(times, keys, codes, t)
    _check("slerp track", np.max(quat.angle_between(ours, slerp(t).as_quat(scalar_first=True))) < 1e-11)
    return (f"slerp track, {n_keys:,} keys at {n_samples:,} sorted times",
            best_time_s(lambda: sample_quaternion_keys(times, keys, codes, t), repeats),
            best_time_s(lambda: slerp(t), repeats), 0.33)


def bench_quat_to_matrix(n: int, repeats: int) -> tuple[str, float, float, float]:
    rotations = Rotation.random(n, random_state=3)
    q = rotations.as_quat(scalar_first=True)
    _check("quat->matrix", np.max(np.abs(quat.to_matrix(q) - rotations.as_matrix())) < 1e-12)
    return (f"quaternion -> matrix, {n:,}",
            best_time_s(lambda: quat.to_matrix(q), repeats),
            best_time_s(rotations.as_matrix, repeats), 1.5)


def main() -> None:
    rows = [
        bench_euler_to_quat(1_000_000, 5),
        bench_slerp_track(1_000, 1_000_000, 5),
        bench_quat_to_matrix(1_000_000, 9),
    ]
    header = f"{'benchmark':<48} {'ours ms':>9} {'scipy ms':>9} {'ratio':>7} {'target':>8}  result"
    print(header)
    print("-" * len(header))
    for name, ours_s, theirs_s, target in rows:
        ratio = ours_s / theirs_s
        verdict = "ok" if ratio <= target else "SLOWER THAN TARGET"
        print(f"{name:<48} {ours_s * 1e3:9.1f} {theirs_s * 1e3:9.1f} {ratio:7.3f} {'<= ' + str(target):>8}  {verdict}")


if __name__ == "__main__":
    main()
