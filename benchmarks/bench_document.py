"""Foundation benchmarks: one document frame with 1,000 curves, and loading a big project.

    python benchmarks/bench_document.py

Each figure is a ratio to a baseline measured in the same run:
- evaluate one frame of a document with 1,000 curves (10 keys each, bezier/linear/constant mix, on
  ~111 objects) / a Python loop of ``numpy.interp`` over the same 1,000 curves — target ≤ 0.2;
- project load of 100 curves × 10,000 keys (1M keys) / ``json.load`` of the same file — target ≤ 0.75
  (msgspec decodes keys straight into rows: io/project/fast_load.py); the standard-library path the
  loader falls back to for files the fast path leaves (older formats, problems) is printed too;
- project save of the same document / ``json.dump`` of the same content (``json.load`` of the file)
  — target ≤ 1 (the bytes are the format's: one key a line, fixed field order, shortest floats).
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document
from animeditor.core.curves.packed_curves import packed_curves_for
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project


def best_of(fn, repeat: int = 7, number: int = 1) -> float:
    """Best wall time of ``number`` calls, over ``repeat`` runs, in seconds per call."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - start) / number)
    return best


def _document(n_curves: int, n_keys: int, rng: np.random.Generator) -> Document:
    doc = Document(fps=24, frame_start=0, frame_end=240)
    props = [("location", i) for i in range(3)] + [("rotation_euler", i) for i in range(3)] + \
            [("scale", i) for i in range(3)]
    n_objects = -(-n_curves // len(props))
    patch = {("objects", f"o{j}"): SceneObject(f"O{j}") for j in range(n_objects)}
    for c in range(n_curves):
        obj, (prop, i) = f"o{c // len(props)}", props[c % len(props)]
        times = np.sort(rng.uniform(0, 10, n_keys))
        times += np.arange(n_keys) * 1e-6
        interp = rng.choice([0, 1, 2], n_keys).astype(np.int8)
        patch[("curves", f"c{c}")] = Curve.from_arrays(f"{obj}/{prop}[{i}]", key_ids=[f"k{k}" for k in range(n_keys)],
                                                       times=times, values=rng.normal(size=n_keys), interp=interp)
    doc.apply_patch(patch)
    return doc


def bench_frame(rng) -> dict:
    doc = _document(1000, 10, rng)
    curves = list(doc.curves.values())
    arrays = [(c.times, c.values) for c in curves]
    packed = packed_curves_for(doc)
    t = 4.321

    def ours():
        packed.sample_at(t)

    def baseline():
        for times, values in arrays:
            np.interp(t, times, values)

    ours_s = best_of(ours, number=50)
    base_s = best_of(baseline, number=20)
    # correctness alongside: the packed values equal each curve's own sampling
    expect = np.array([c.sample(np.array([t]))[0] for c in curves])
    assert np.allclose(packed.sample_at(t), expect, rtol=0, atol=1e-12)
    return {"name": "document frame, 1,000 curves / loop of numpy.interp", "ours_ms": ours_s * 1e3,
            "base_ms": base_s * 1e3, "ratio": ours_s / base_s, "target": 0.2}


def bench_load_and_save(rng) -> list[dict]:
    from animeditor.io.project import load as load_module

    doc = _document(100, 10_000, rng)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "big.animproj"
        save_project(doc, path)
        size_mb = path.stat().st_size / 1e6
        with open(path, "rb") as f:
            raw = json.load(f)

        def load_ours():
            load_project(path)

        def load_standard():
            fast = load_module.fast_decode
            load_module.fast_decode = lambda data: None
            try:
                load_project(path)
            finally:
                load_module.fast_decode = fast

        def json_load():
            with open(path, "rb") as f:
                json.load(f)

        def save_ours():
            save_project(doc, path)

        def json_dump():
            with open(Path(tmp) / "plain.json", "w", encoding="utf-8") as f:
                json.dump(raw, f)

        load_s, standard_s, base_s = (best_of(fn, repeat=3) for fn in (load_ours, load_standard, json_load))
        save_s, dump_s = (best_of(fn, repeat=3) for fn in (save_ours, json_dump))
    name = f"100 curves x 10,000 keys ({size_mb:.0f} MB)"
    return [{"name": f"project load {name} / json.load", "ours_ms": load_s * 1e3, "base_ms": base_s * 1e3,
             "ratio": load_s / base_s, "target": 0.75},
            {"name": "  (standard-library fallback path) / json.load", "ours_ms": standard_s * 1e3,
             "base_ms": base_s * 1e3, "ratio": standard_s / base_s, "target": 3.0},
            {"name": f"project save {name} / json.dump", "ours_ms": save_s * 1e3, "base_ms": dump_s * 1e3,
             "ratio": save_s / dump_s, "target": 1.0}]


def report(rows: list[dict]) -> None:
    for r in rows:
        verdict = "ok" if r["ratio"] <= r["target"] else "MISSED"
        print(f"{r['name']:<64} {r['ours_ms']:10.3f} ms  vs {r['base_ms']:10.3f} ms  "
              f"ratio {r['ratio']:6.3f}  (target ≤ {r['target']})  {verdict}")


def main() -> int:
    rng = np.random.default_rng(7)
    rows = [bench_frame(rng), *bench_load_and_save(rng)]
    report(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
