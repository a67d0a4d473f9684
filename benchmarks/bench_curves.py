"""F-curve sampling against numpy and scipy, measured in one run: ``python benchmarks/bench_curves.py``.

Each row times our ``Curve.sample`` and a baseline on the same data (best of several repeats) and
prints the ratio ours / baseline next to its target:

- linear curve, 1,000 keys, 1,000,000 sorted times / ``numpy.interp`` on the same keys — target <= 1.5;
- Bezier curve, 1,000 keys (auto-clamped handles), 1,000,000 sorted times / ``scipy.interpolate.PPoly``
  with 999 cubic pieces evaluated at the same times — target <= 3; "cold" builds the curve's
  evaluation table inside every timed call (a fresh Curve object each time), "warm" reuses the table
  cached for the curve (what repeated sampling of one curve costs);
- continuous-acceleration handles of 10,000 keys (absolute time; target well under a second).

Before timing, results are checked: the linear curve against ``numpy.interp``, the Bezier curve's
table evaluation against the iterative solver on a subset (both references with Blender's 1e-4-frame
key snap applied, as ``Curve.sample`` does).
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy.interpolate import PPoly

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from animeditor.core import vocabulary as V  # noqa: E402
from animeditor.core.curves.curve import Curve  # noqa: E402
from animeditor.core.curves.curve_eval import DEFAULT_FPS, evaluate_segments, snap_seconds, snap_to_keys  # noqa: E402


def best_time_s(fn, repeats: int = 7) -> float:
    """Best wall time of one call over ``repeats`` runs, in seconds."""
    return best_times_s([fn], repeats)[0]


def best_times_s(fns, repeats: int = 9) -> list[float]:
    """Best wall time of each function, timed in turn within every repeat (so that load from other
    processes hits ours and the baseline alike), in seconds."""
    best = [float("inf")] * len(fns)
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            start = time.perf_counter()
            fn()
            best[i] = min(best[i], time.perf_counter() - start)
    return best


def _curve(n_keys: int, interp: int, rng: np.random.Generator, **settings) -> Curve:
    times = np.cumsum(rng.uniform(0.05, 0.15, n_keys))
    return Curve.from_arrays("bench", key_ids=[f"k{i}" for i in range(n_keys)], times=times,
                             values=rng.normal(size=n_keys), interp=np.full(n_keys, interp, np.int8), **settings)


def bench_linear(rng, n_keys=1_000, n_samples=1_000_000) -> dict:
    curve = _curve(n_keys, V.LINEAR, rng)
    t = np.sort(rng.uniform(curve.times[0] - 1, curve.times[-1] + 1, n_samples))
    expect = np.interp(t, curve.times, curve.values)
    snap_to_keys(curve.times, curve.values, t, expect, snap_seconds(DEFAULT_FPS))  # Blender's 1e-4-frame key snap
    assert np.allclose(curve.sample(t), expect, rtol=0, atol=1e-12)
    ours, base = best_times_s([lambda: curve.sample(t), lambda: np.interp(t, curve.times, curve.values)])
    return dict(name=f"linear {n_keys} keys x {n_samples:,} samples", ours_s=ours, base_s=base,
                baseline="numpy.interp", target=1.5)


def bench_bezier(rng, n_keys=1_000, n_samples=1_000_000) -> dict:
    curve = _curve(n_keys, V.BEZIER, rng)
    t = np.sort(rng.uniform(curve.times[0], curve.times[-1], n_samples))
    # Check the fast (table) path against the iterative solver on a subset.
    sub = t[:: n_samples // 20_000]
    seg = np.clip(np.searchsorted(curve.times, sub, side="right") - 1, 0, n_keys - 2)
    expect = evaluate_segments(curve, sub, seg)
    snap_to_keys(curve.times, curve.values, sub, expect, snap_seconds(DEFAULT_FPS))
    error = np.abs(curve.sample(t)[:: n_samples // 20_000] - expect).max()
    assert error < 1e-9, f"table path differs from the iterative solver by {error}"
    coefficients = rng.normal(size=(4, n_keys - 1))
    pieces = PPoly(coefficients, curve.times)
    cold, warm, base = best_times_s([lambda: replace(curve).sample(t), lambda: curve.sample(t), lambda: pieces(t)])
    name = f"bezier {n_keys} keys x {n_samples:,} samples"
    return [dict(name=name + ", cold", ours_s=cold, base_s=base, baseline="scipy PPoly (cubic)", target=3.0),
            dict(name=name + ", warm", ours_s=warm, base_s=base, baseline="scipy PPoly (cubic)", target=3.0)]


def bench_smoothing(rng, n_keys=10_000) -> dict:
    base = _curve(n_keys, V.BEZIER, rng)
    make = lambda: base.replace(auto_smoothing="continuous_acceleration")  # noqa: E731
    ours = best_time_s(make, repeats=3)
    return dict(name=f"cont. accel. handles, {n_keys:,} keys", ours_s=ours, base_s=1.0,
                baseline="1 second", target=0.5)


def main(argv: list[str] | None = None) -> int:
    rng = np.random.default_rng(1)
    rows = [bench_linear(rng), *bench_bezier(rng), bench_smoothing(rng)]
    print(f"{'benchmark':48} {'ours ms':>9} {'baseline ms':>12} {'ratio':>7} {'target':>7}  baseline")
    failed = 0
    for r in rows:
        ratio = r["ours_s"] / r["base_s"]
        ok = ratio <= r["target"]
        failed += not ok
        print(f"{r['name']:48} {r['ours_s'] * 1e3:9.2f} {r['base_s'] * 1e3:12.2f} {ratio:7.2f} "
              f"{'<= ' + str(r['target']):>7}  {r['baseline']}{'' if ok else '   MISSED'}")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
