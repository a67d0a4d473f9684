"""Sampling a dense clip over its whole range: ``python benchmarks/bench_sampling.py [--quick]``.

The scene: 60 objects and a 60-bone armature (a chain), every one with a quaternion rotation track
and three location curves keyed on every frame at 30 fps for 60 s (1,801 keys each: 216k quaternion
keys, 648k curve keys). Printed, all from the same run:

* whole-range ``sample --objects`` evaluation (``cli.sample.sample_report(..., as_arrays=True)`` over
  frames 0:1800: every channel, object and bone transform of the report, in arrays) against a numpy floor: one vectorised slerp of every track at
  every time (one ``searchsorted`` per track, the slerp arithmetic on all samples) plus one linear
  interpolation of every location curve; target <= 2x (best of 5 runs, as the floor, with the
  memory allocator's settings the ``animeditor`` command runs with: ``cli.allocator``; the first
  run and glibc's defaults are printed too);
* the CLI end to end (``animeditor sample PROJECT --frames 0:1800 --objects`` in a subprocess: load,
  evaluate, JSON out) against loading the same file with ``json.load`` and writing the report with
  ``json.dumps`` (what the issue measured);
* one frame (``core.evaluate.evaluate`` at a new time) with 100 and with 10,000 keys per track:
  target <= 1 ms and independent of the number of keys.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from animeditor.cli.allocator import allocator_tuned, tune_allocator  # noqa: E402
from animeditor.core.curves.curve import Curve  # noqa: E402
from animeditor.core import vocabulary as V  # noqa: E402
from animeditor.core.document import Document  # noqa: E402
from animeditor.core.evaluate import evaluate  # noqa: E402
from animeditor.core.rotation.track import RotationTrack  # noqa: E402
from animeditor.core.scene_object import SceneObject  # noqa: E402

OBJECTS = 60
BONES = 60
FPS = 30.0
SECONDS = 60
FLOOR_TARGET = 2.0
FRAME_TARGET_S = 1e-3


def _random_quats(rng, n: int) -> np.ndarray:
    """A smooth random walk of unit quaternions (small steps, so the keys look like a real clip)."""
    steps = rng.normal(0.0, 0.04, (n, 3))
    q = np.empty((n, 4))
    q[:, 0] = 1.0
    q[:, 1:] = np.cumsum(steps, axis=0)
    return q / np.linalg.norm(q, axis=1)[:, None]


def dense_scene(keys: int = int(FPS * SECONDS) + 1, objects: int = OBJECTS, bones: int = BONES,
                seed: int = 3) -> Document:
    """Objects and an armature with a quaternion track and three location curves keyed on every frame."""
    rng = np.random.default_rng(seed)
    doc = Document(fps=FPS, frame_start=0, frame_end=keys - 1)
    times = np.arange(keys) / FPS
    ids = [f"k{i}" for i in range(keys)]
    slerp = np.full(keys, 1, dtype=np.int8)
    linear = np.full(keys, V.LINEAR, dtype=np.int8)
    patch = {}
    owners = []
    for i in range(objects):
        oid = f"obj{i:02d}"
        patch[("objects", oid)] = SceneObject(oid, kind="empty", rotation_mode="quaternion")
        owners.append(oid)
    specs = [{"name": f"b{j}", "parent": f"b{j - 1}" if j else None, "rest": {"location": [0, 0.4, 0]},
              "length": 0.4, "rotation_mode": "quaternion"} for j in range(bones)]
    if bones:
        patch[("objects", "rig")] = SceneObject("rig", kind="armature", data={"armature": {"bones": specs}})
        owners += [f"rig/bones[b{j}]" for j in range(bones)]
    for n, owner in enumerate(owners):
        patch[("rotation_tracks", f"r{n}")] = RotationTrack.from_arrays(
            f"{owner}/rotation_quaternion", ids, times, _random_quats(rng, keys), slerp)
        for axis in range(3):
            values = np.cumsum(rng.normal(0.0, 0.02, keys))
            patch[("curves", f"c{n}.{axis}")] = Curve.from_arrays(f"{owner}/location[{axis}]", key_ids=ids,
                                                                   times=times, values=values, interp=linear)
    doc.apply_patch(patch)
    return doc


def numpy_floor(doc: Document, times_s: np.ndarray) -> float:
    """Seconds for one vectorised slerp of every track at every time and one linear interpolation of
    every curve: the least any evaluator of these channels has to do."""
    tracks = list(doc.rotation_tracks.values())
    curves = list(doc.curves.values())
    start = time.perf_counter()
    for track in tracks:
        q = track.values
        seg = np.clip(np.searchsorted(track.times, times_s, side="right") - 1, 0, len(track) - 2)
        u = np.clip((times_s - track.times[seg]) / (track.times[seg + 1] - track.times[seg]), 0.0, 1.0)
        a, b = q[seg], q[seg + 1]
        dot = np.einsum("ij,ij->i", a, b)
        omega = np.arccos(np.clip(np.abs(dot), -1.0, 1.0))
        sin_o = np.sin(omega)
        safe = np.where(sin_o > 1e-9, sin_o, 1.0)
        wa = np.sin((1 - u) * omega) / safe
        wb = np.sin(u * omega) / safe * np.sign(dot)
        _ = a * wa[:, None] + b * wb[:, None]
    for curve in curves:
        _ = np.interp(times_s, curve.times, curve.values)
    return time.perf_counter() - start


def whole_range(doc: Document, times_s: np.ndarray) -> float:
    from animeditor.cli.sample import sample_report

    start = time.perf_counter()
    sample_report(doc, times_s, objects=True, as_arrays=True)   # every number of the report, in arrays
    return time.perf_counter() - start


def per_frame(doc: Document, frames: int = 200) -> float:
    """Best time of ``evaluate`` at a new time (after the caches are built)."""
    evaluate(doc, 0.0)
    span = doc.frame_end / doc.fps
    best = float("inf")
    for i in range(frames):
        t = (i * 0.6180339887 % 1.0) * span
        start = time.perf_counter()
        evaluate(doc, t)
        best = min(best, time.perf_counter() - start)
    return best


def end_to_end(doc: Document, frames: str) -> tuple[float, float]:
    """(CLI seconds, json.load + json.dumps seconds of the same file and output)."""
    from animeditor.io.project.save import save_project

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "dense.animproj"
        save_project(doc, path)
        env = dict(os.environ)
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "animeditor", "sample", str(path), "--frames", frames,
                               "--objects"], capture_output=True, text=True, env=env, cwd=ROOT)
        cli_s = time.perf_counter() - start
        if done.returncode:
            raise RuntimeError(f"animeditor sample failed: {done.stderr.strip()}")
        start = time.perf_counter()
        with open(path, encoding="utf-8") as f:
            json.load(f)
        report = json.loads(done.stdout)
        plain_s = time.perf_counter() - start
        start = time.perf_counter()
        json.dumps(report, indent=1)
        plain_s += time.perf_counter() - start
    return cli_s, plain_s


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    seconds = 10 if quick else SECONDS
    keys = int(FPS * seconds) + 1
    doc = dense_scene(keys)
    times = np.arange(keys) / FPS
    evaluate(doc, 0.0)
    # glibc malloc's default thresholds first (they cannot be restored once raised), then the
    # settings the animeditor command and the editor run with (cli.allocator.tune_allocator).
    cold = whole_range(doc, times)    # the first sampling also builds the per-edit groups
    default = None if allocator_tuned() else min(whole_range(doc, times) for _ in range(3))
    tuned = tune_allocator()
    floor = min(numpy_floor(doc, times) for _ in range(5))
    whole = min(whole_range(doc, times) for _ in range(5))
    n_tracks, n_curves = len(doc.rotation_tracks), len(doc.curves)
    print(f"{OBJECTS} objects + a {BONES}-bone armature: {n_tracks} quaternion tracks, {n_curves} location "
          f"curves, {keys} keys each ({n_tracks * keys:,} quaternion keys, {n_curves * keys:,} curve keys)")
    ok = True
    ratio = whole / floor
    ok &= ratio <= FLOOR_TARGET
    print(f"  whole-range sample --objects evaluation, {keys} frames: {whole:.3f} s; numpy floor {floor:.3f} s; "
          f"ratio {ratio:.2f}x (target <= {FLOOR_TARGET}x): {'ok' if ratio <= FLOOR_TARGET else 'MISSED'}")
    print(f"    (best of 5, with the allocator settings animeditor runs with{'' if tuned else ': NOT applied here'}; "
          f"the first sampling, which also builds the per-edit groups: {cold:.3f} s; best of 3 with glibc's "
          f"default malloc thresholds: "
          + ("not measured, this process's allocator was already tuned)" if default is None
             else f"{default:.3f} s, {default / floor:.2f}x)"))
    cli_s, plain_s = end_to_end(doc, f"0:{keys - 1}")
    print(f"  CLI end to end (load, evaluate, JSON out): {cli_s:.2f} s; json.load + json.dumps of the same "
          f"file and output {plain_s:.2f} s; ratio {cli_s / plain_s:.2f}x")
    for n in (100, 10_000):
        small = dense_scene(n)
        best = per_frame(small, 60 if quick else 200)
        ok &= best <= FRAME_TARGET_S
        print(f"  one frame, {n:>6,} keys per track: {best * 1e3:.3f} ms "
              f"(target <= {FRAME_TARGET_S * 1e3:.0f} ms): {'ok' if best <= FRAME_TARGET_S else 'MISSED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
