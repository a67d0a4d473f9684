"""glTF export of a large project: ``python benchmarks/bench_gltf.py``.

The project: 200 mesh objects with 300 keys on every channel — location (linear keys: exact LINEAR),
rotation_euler (auto-clamped Bezier keys: sampled into slerp keys, glTF having no Euler angles),
scale (constant keys: exact STEP) — over 300 frames, and a 100k-vertex morph mesh with 8 targets
whose weights have 300 linear keys each. Prints the export time (``export_gltf`` to a .glb, everything
included: channel fitting, sampling, measuring, the check against ``evaluate``, the atomic write)
as a ratio to writing the same bytes with a plain ``open().write()`` of the buffers, measured in the
same run; then the same for the project without its Euler curves, where every channel is exact.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from animeditor.core.curves.curve import Curve  # noqa: E402
from animeditor.core import vocabulary as V  # noqa: E402
from animeditor.core.document import Document  # noqa: E402
from animeditor.core.mesh.morph_objects import TargetSpec, morph_mesh_object  # noqa: E402
from animeditor.core.scene_object import SceneObject  # noqa: E402
from animeditor.io.gltf.export import export_gltf  # noqa: E402

OBJECTS = 200
KEYS = 300
FPS = 30.0
MORPH = {"segments": 400, "rings": 251}   # ~100k vertices
TARGETS = [("smile", "face_smile", 1.0), ("smile_half", "face_smile", 0.5), ("blink", "face_blink", 1.0),
           ("blink_half", "face_blink", 0.5), ("puff", "face_puff", 1.0), ("puff_half", "face_puff", 0.5),
           ("smile_big", "face_smile", 1.5), ("blink_big", "face_blink", 1.5)]


def _curve(target: str, values: np.ndarray, interp: int) -> Curve:
    n = values.shape[0]
    return Curve.from_arrays(target, key_ids=[f"k{i}" for i in range(n)], times=np.arange(n) / FPS, values=values,
                             interp=np.full(n, interp, dtype=np.int8))


def project(euler: bool = True) -> Document:
    """The benchmark project (``euler=False``: without the rotation curves, so every channel is exact)."""
    rng = np.random.default_rng(7)
    doc = Document(fps=FPS, frame_start=0, frame_end=KEYS - 1)
    patch = {}
    for i in range(OBJECTS):
        oid = f"obj{i:03d}"
        patch[("objects", oid)] = SceneObject(oid, kind="mesh", rotation_mode="XYZ",
                                              data={"mesh": {"primitive": "cube", "size": 0.5}})
        for axis in range(3):
            walk = np.cumsum(rng.normal(0.0, 0.05, KEYS))
            patch[("curves", f"{oid}.l{axis}")] = _curve(f"{oid}/location[{axis}]", walk, V.LINEAR)
            turn = np.cumsum(rng.normal(0.0, 0.03, KEYS))
            if euler:
                patch[("curves", f"{oid}.r{axis}")] = _curve(f"{oid}/rotation_euler[{axis}]", turn, V.BEZIER)
            steps = 1.0 + 0.2 * np.floor(rng.uniform(0, 3, KEYS))
            patch[("curves", f"{oid}.s{axis}")] = _curve(f"{oid}/scale[{axis}]", steps, V.CONSTANT)
    face = morph_mesh_object("Face", {"shape": "face", **MORPH},
                             [TargetSpec(name, {"shape": shape, "amount": amount, **MORPH}) for name, shape, amount in TARGETS])
    patch[("objects", "face")] = face
    for name, _, _ in TARGETS:
        patch[("curves", f"face.{name}")] = _curve(f"face/morph_weight[{name}]", rng.uniform(0, 1, KEYS), V.LINEAR)
    doc.apply_patch(patch)
    return doc


def measure(doc: Document) -> tuple[float, float, int, object]:
    """(export seconds, plain-write seconds of the same bytes (best of 5), bytes, report)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "big.glb"
        start = time.perf_counter()
        report = export_gltf(doc, out)
        export_s = time.perf_counter() - start
        data = out.read_bytes()
        plain = Path(tmp) / "plain.glb"
        best = float("inf")
        for _ in range(5):
            start = time.perf_counter()
            with open(plain, "wb") as f:
                f.write(data)
            best = min(best, time.perf_counter() - start)
    return export_s, best, len(data), report


def main() -> int:
    from animeditor.core.mesh.morph_shapes import shape_mesh

    vertices = shape_mesh({"shape": "face", **MORPH}).vertex_count
    print(f"project: {OBJECTS} objects x 9 channels x {KEYS} keys, morph mesh of {vertices} vertices x "
          f"{len(TARGETS)} targets")
    for label, doc in (("as described", project()), ("without the Euler curves (every channel exact)",
                                                       project(euler=False))):
        export_s, plain_s, size, report = measure(doc)
        sampled = sum(1 for a in report.approximations if a.method.startswith("sampled"))
        print(f"\n{label}: glb {size / 1e6:.1f} MB, {report.channel_count} channels "
              f"({report.exact_channel_count} exact, {sampled} sampled), largest approximation error "
              f"{report.max_error:.2g}")
        print(f"  export_gltf {export_s:.2f} s; open().write() of the same bytes {plain_s * 1e3:.1f} ms; "
              f"ratio {export_s / plain_s:.0f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
