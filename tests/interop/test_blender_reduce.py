"""Keyframe reduction against Blender 3.4's Decimate: at the same maximum error, no more keys.

Channels of the CMU clips in tests/data/bvh (120 fps, the ten with the largest range of each clip)
and synthetic mocap-like channels, keyed on every frame with auto-clamped Bezier handles on both
sides, go through ``bpy.ops.graph.decimate(mode='ERROR', remove_error_margin=E)``
(tests/interop/blender_decimate.py) with E = 0.1 % and 1 % of each channel's range. Blender's margin
is a distance in (frame, value) space, so its result strays from the original by more or less than E
at some frames; the fair comparison reduces ours at the largest error Blender's result actually has
(both measured at every frame and half-frame, on Blender's own evaluation of its curve). Summed over
the channels, ours needs no more keys there; ours at E itself is printed beside it.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve
from animeditor.core.curves.reduce import reduce_curves
from animeditor.io.bvh.importer import import_bvh
from tests.interop.conftest import HERE

pytestmark = pytest.mark.blender

BVH = HERE.parent / "data" / "bvh"


def _channels() -> list[tuple[str, np.ndarray, float]]:
    out = []
    for name in ("cmu_01_01.bvh", "cmu_01_03.bvh"):
        doc, _ = import_bvh(BVH / name)
        ranked = sorted(doc.curves.values(), key=lambda c: -float(np.ptp(c.values)))[:10]
        out += [(f"{name}:{c.target}", np.array(c.values), doc.fps) for c in ranked]
    rng = np.random.default_rng(11)
    for k in range(4):
        t = np.arange(1200) / 60.0
        v = sum(rng.normal() * np.sin(2 * np.pi * rng.uniform(0.05, 1.2) * t + rng.uniform(0, 6)) for _ in range(4))
        out.append((f"synthetic{k}", v + 0.0005 * np.ptp(v) * rng.normal(size=t.size), 60.0))
    return out


@pytest.fixture(scope="module")
def decimated(tmp_path_factory):
    blender = shutil.which("blender")
    if blender is None:
        pytest.skip("blender is not installed (scripts/install-test-deps.sh installs Debian's Blender 3.4)")
    channels = _channels()
    jobs = []
    for relative in (0.001, 0.01):
        for name, values, fps in channels:
            jobs.append({"name": name, "fps": fps, "frame0": 0, "values": values.tolist(),
                         "error": relative * float(np.ptp(values)), "relative": relative})
    where = tmp_path_factory.mktemp("decimate")
    (where / "in.json").write_text(json.dumps({"jobs": jobs}))
    # Blender's embedded Python takes its prefix from the first python3 on PATH (see test_blender.py).
    env = {**os.environ, "PATH": str(Path(blender).resolve().parent) + os.pathsep + os.environ.get("PATH", "")}
    result = subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                             str(HERE / "blender_decimate.py"), "--", str(where / "in.json"), str(where / "out.json")],
                            capture_output=True, text=True, timeout=900, env=env)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return jobs, json.loads((where / "out.json").read_text())


@pytest.mark.parametrize("relative", [0.001, 0.01])
def test_no_more_keys_than_blender_decimate_at_the_same_maximum_error(decimated, relative):
    jobs, results = decimated
    blender_keys = ours_at_e = ours_at_blender_error = 0
    for job, result in zip(jobs, results):
        if job["relative"] != relative:
            continue
        values, fps = np.array(job["values"]), job["fps"]
        n = values.size
        curve = Curve.from_arrays("o/location[0]", key_ids=[f"k{i}" for i in range(n)], times=np.arange(n) / fps,
                                  values=values)
        grid = np.arange(2 * n - 1) / (2 * fps)
        # Blender's decimated curve, as Blender evaluates it, against the original as we evaluate it
        # (the two agree on the original to 1e-6: test_blender_fcurves checks our evaluator against Blender's).
        blender_error = float(np.abs(np.array(result["samples"]) - curve.sample(grid, fps)).max())
        assert len(result["keys"]) < n  # Blender did decimate
        blender_keys += len(result["keys"])
        ours_at_e += reduce_curves({"c": curve}, job["error"], fps=fps)[1].keys_after
        reduced, stats = reduce_curves({"c": curve}, blender_error, fps=fps)
        ours_at_blender_error += stats.keys_after
        assert stats.max_error <= blender_error * (1 + 1e-9)
        assert np.abs(reduced["c"].sample(grid, fps) - curve.sample(grid, fps)).max() <= blender_error * (1 + 1e-9)
    print(f"error {relative:.1%} of range: Blender {blender_keys} keys, ours at E {ours_at_e}, "
          f"ours at Blender's own largest error {ours_at_blender_error}")
    assert ours_at_blender_error <= blender_keys
