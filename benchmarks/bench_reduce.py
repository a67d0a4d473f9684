"""Keyframe reduction: ``python benchmarks/bench_reduce.py [--quick] [--no-blender]``.

100 channels x 10,000 keys of mocap-like data (60 fps: a few slow oscillations per channel, a
fast move now and then, sensor jitter), each keyed on every frame with auto-clamped Bezier
handles, reduced at an error of 0.1 % of each channel's range by ``core.curves.reduce.reduce_curves``
(all channels in one vectorised call). Measured in the same run: the same algorithm run channel by
channel (one call per channel: the per-channel Python loop). Target: the batched reduction <= 2 s
(wall; the CPU time of the process is printed too, as a loaded machine stretches the wall time),
with the memory allocator's settings the ``animeditor`` command and the editor run with
(``cli.allocator``); the times with glibc's defaults are printed too.

With Blender 3.4 on PATH, the key counts against its Decimate (``graph.decimate(mode='ERROR',
remove_error_margin=E)``, tests/interop/blender_decimate.py) on a subset of the channels: Blender's
keys at E; ours at E; ours at the largest error Blender's result actually has (measured at every
frame and half-frame, as ours is): the fair comparison, as Blender's margin is a distance in
(frame, value) space and its result strays further than E vertically.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from animeditor.core.curves.curve import Curve  # noqa: E402
from animeditor.cli.allocator import allocator_tuned, tune_allocator  # noqa: E402
from animeditor.core.curves.reduce import reduce_curves  # noqa: E402

CHANNELS = 100
KEYS = 10_000
FPS = 60.0
RELATIVE = 0.001
TARGET_S = 2.0
BLENDER_CHANNELS = 10


def mocap_values(keys: int, seed: int) -> np.ndarray:
    """One channel of mocap-like motion sampled per frame."""
    rng = np.random.default_rng(seed)
    t = np.arange(keys) / FPS
    v = np.zeros(keys)
    for _ in range(4):
        v += rng.normal() * np.sin(2 * np.pi * rng.uniform(0.05, 1.2) * t + rng.uniform(0, 2 * np.pi))
    # Occasional fast moves (a step smoothed over a quarter of a second).
    for start in rng.uniform(0, t[-1], size=max(1, keys // 2000)):
        v += rng.normal() * 0.5 * (1 + np.tanh((t - start) / 0.08))
    v += 0.0005 * np.ptp(v) * rng.normal(size=keys)  # sensor jitter, 0.05 % of the range
    return v


def build(channels: int, keys: int) -> dict[str, Curve]:
    t = np.arange(keys) / FPS
    ids = [f"k{i}" for i in range(keys)]
    return {f"c{c}": Curve.from_arrays(f"rig/bones[b{c // 3}]/location[{c % 3}]", key_ids=ids, times=t,
                                       values=mocap_values(keys, c)) for c in range(channels)}


def blender_decimate(curves: dict[str, Curve], errors: dict[str, float]) -> list[dict] | None:
    blender = shutil.which("blender")
    if blender is None:
        return None
    env = {**os.environ, "PATH": str(Path(blender).resolve().parent) + os.pathsep + os.environ.get("PATH", "")}
    with tempfile.TemporaryDirectory() as tmp:
        source, destination = Path(tmp) / "in.json", Path(tmp) / "out.json"
        jobs = [{"frame0": 0, "values": c.values.tolist(), "error": errors[cid]} for cid, c in curves.items()]
        source.write_text(json.dumps({"jobs": jobs}))
        result = subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                                 str(ROOT / "tests" / "interop" / "blender_decimate.py"), "--", str(source),
                                 str(destination)], capture_output=True, text=True, timeout=1800, env=env)
        if result.returncode != 0:
            print("Blender failed:", result.stdout[-1000:], result.stderr[-1000:])
            return None
        return json.loads(destination.read_text())


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    channels = 20 if quick else CHANNELS
    keys = 2000 if quick else KEYS
    curves = build(channels, keys)
    errors = {cid: RELATIVE * float(np.ptp(c.values)) for cid, c in curves.items()}
    reduce_curves(dict(list(curves.items())[:2]), errors, fps=FPS)  # warm up

    def measure(repeats: int):
        best = loop = best_cpu = loop_cpu = float("inf")
        for _ in range(repeats):  # interleaved repeats, best of each (wall and this process's CPU time)
            start, cpu = time.perf_counter(), time.process_time()
            reduced, stats = reduce_curves(curves, errors, fps=FPS)
            best = min(best, time.perf_counter() - start)
            best_cpu = min(best_cpu, time.process_time() - cpu)
            start, cpu = time.perf_counter(), time.process_time()
            loop_keys = 0
            for cid, curve in curves.items():
                loop_keys += reduce_curves({cid: curve}, errors[cid], fps=FPS)[1].keys_after
            loop = min(loop, time.perf_counter() - start)
            loop_cpu = min(loop_cpu, time.process_time() - cpu)
        return reduced, stats, loop_keys, best, loop, best_cpu, loop_cpu

    # glibc malloc's default thresholds first (they cannot be restored once raised), then the
    # settings the animeditor command and the editor run with (cli.allocator.tune_allocator).
    repeats = 1 if quick else 2
    default_best = default_loop = None
    if not allocator_tuned():   # (run_all: an earlier benchmark of this process may have tuned it)
        _, _, _, default_best, default_loop, _, _ = measure(repeats)
    tuned = tune_allocator()
    reduced, stats, loop_keys, best, loop, best_cpu, loop_cpu = measure(repeats)
    assert loop_keys == stats.keys_after
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{channels} channels x {keys:,} keys at {FPS:g} fps, error {RELATIVE:.1%} of each channel's range "
          f"(load average {load:.1f} on {os.cpu_count()} CPUs):")
    print(f"  batched reduce_curves        {best:8.2f} s   {stats.keys_before:,} keys -> {stats.keys_after:,} "
          f"({stats.keys_after / stats.keys_before:.1%}), largest error / allowed "
          f"{max(float(np.abs(reduced[c].sample(np.arange(2 * keys - 1) / (2 * FPS), FPS) - curves[c].sample(np.arange(2 * keys - 1) / (2 * FPS), FPS)).max() / errors[c]) for c in list(curves)[:5]):.3f}")
    print(f"  per-channel loop (same algorithm) {loop:8.2f} s   loop / batched {loop / best:.2f}")
    print(f"  CPU time (this process; less disturbed by other load): batched {best_cpu:.2f} s, "
          f"loop {loop_cpu:.2f} s, loop / batched {loop_cpu / best_cpu:.2f}")
    defaults = ("not measured: this process's allocator was already tuned" if default_best is None
                else f"batched {default_best:.2f} s, loop {default_loop:.2f} s")
    print(f"  (the times above with the allocator settings animeditor runs with{'' if tuned else ': NOT applied here'}; "
          f"with glibc's defaults: {defaults})")
    code = 0 if best <= TARGET_S or quick else 1
    if quick:
        print(f"batched: {best:.2f} s (quick run; the target, <= {TARGET_S:g} s, is for {CHANNELS} x {KEYS:,})")
    else:
        print(f"batched: {best:.2f} s (target <= {TARGET_S:g} s): {'ok' if best <= TARGET_S else 'MISSED'}")
    if "--no-blender" not in argv:
        subset = dict(list(curves.items())[:3 if quick else BLENDER_CHANNELS])
        results = blender_decimate(subset, errors)
        if results is None:
            print("Blender 3.4 not found (or failed): no Decimate comparison")
        else:
            grid = np.arange(2 * keys - 1) / (2 * FPS)
            b_keys = ours_e = ours_b = 0
            b_seconds = sum(r["seconds"] for r in results)
            for (cid, curve), r in zip(subset.items(), results):
                b_err = float(np.abs(np.array(r["samples"]) - curve.sample(grid, FPS)).max())
                b_keys += len(r["keys"])
                ours_e += reduce_curves({cid: curve}, errors[cid], fps=FPS)[1].keys_after
                ours_b += reduce_curves({cid: curve}, b_err, fps=FPS)[1].keys_after
            print(f"Blender 3.4 Decimate on {len(subset)} of the channels ({b_seconds:.1f} s in the operator):")
            print(f"  Blender at E                 {b_keys:8,} keys")
            print(f"  ours at E                    {ours_e:8,} keys   ours / Blender {ours_e / b_keys:.2f}")
            print(f"  ours at Blender's own error  {ours_b:8,} keys   ours / Blender {ours_b / b_keys:.2f}")
            if ours_b > b_keys:
                code = 1
    return code


if __name__ == "__main__":
    sys.exit(main())
