"""Skinned characters in and out: ``python benchmarks/bench_skeleton_io.py [--quick]``.

Prints the time to import each skinned glTF sample character found in ``tests/data/gltf_samples``
(Fox, CesiumMan, RiggedFigure, ... whichever are there) and of a synthetic character of Fox/CesiumMan
size (a 3,300-vertex skinned body on 24 bones, a 2 s clip at 30 fps on every bone, exported by
animeditor itself), and the time of a whole-clip ``animeditor sample --objects`` of each (every frame:
all object and bone transforms, as ``cli.sample.sample_report`` builds them), with the same sampling of a
character-less project of as many objects as the character has bones as the baseline in the same run.
There is no target for these: the issue asks for the times.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from animeditor.cli.sample import sample_report  # noqa: E402
from animeditor.core.curves.curve import Curve, Key  # noqa: E402
from animeditor.core.document import Document  # noqa: E402
from animeditor.core.mesh.primitives import make_primitive  # noqa: E402
from animeditor.core.scene_object import SceneObject  # noqa: E402
from animeditor.core.skeleton.armature import Armature, Bone, with_armature  # noqa: E402
from animeditor.core.skeleton.edits import bind_with_automatic_weights  # noqa: E402
from animeditor.io.gltf.export import export_gltf  # noqa: E402
from animeditor.io.gltf.importer import import_gltf  # noqa: E402

SAMPLES = ROOT / "tests" / "data" / "gltf_samples"
BONES = 24
FPS = 30.0
SECONDS = 2.0


def best_of(repeats: int, fn) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def synthetic_character() -> Document:
    """A 24-bone chain standing along +Y, a skinned cylinder body, every bone's rotation keyed."""
    doc = Document(fps=FPS, frame_start=0, frame_end=int(SECONDS * FPS))
    bones = [Bone("b00", length=0.125)]
    for i in range(1, BONES):
        bones.append(Bone(f"b{i:02d}", parent=f"b{i - 1:02d}", rest_location=(0.0, 0.125, 0.0), length=0.125,
                          rotation_mode="xyz"))
    rig = with_armature(SceneObject("Rig", kind="armature"), Armature(tuple(bones)))
    spec = {"primitive": "cylinder", "radius": 0.2, "depth": 3.0, "sides": 32, "rings": 96}
    body = SceneObject("Body", kind="mesh", properties={"location": (0.0, 1.5, 0.0)}, data={"mesh": spec})
    doc.apply_patch({("objects", "rig"): rig, ("objects", "body"): body})
    mesh = make_primitive("cylinder", **{k: v for k, v in spec.items() if k != "primitive"})
    doc.apply_patch(bind_with_automatic_weights(doc, "body", "rig", mesh))
    frames = np.arange(0, int(SECONDS * FPS) + 1, 3)
    curves = {}
    for i in range(1, BONES):
        for axis in (0, 2):
            values = 0.15 * np.sin(2 * np.pi * frames / frames[-1] + i * 0.3 + axis)
            keys = [Key(f"k{j}", f / FPS, float(v)) for j, (f, v) in enumerate(zip(frames, values))]
            curves[f"b{i}_{axis}"] = Curve.from_keys(f"rig/bones[b{i:02d}]/rotation_euler[{axis}]", keys)
    doc.apply_patch({("curves", cid): c for cid, c in curves.items()})
    return doc


def objects_baseline(count: int, frames: int) -> Document:
    """As many animated empties as the character has bones, in a parent chain (the baseline)."""
    doc = Document(fps=FPS, frame_start=0, frame_end=frames)
    objs = {f"e{i:02d}": SceneObject(f"E{i}", parent=f"e{i - 1:02d}" if i else None,
                                     properties={"location": (0.0, 0.125, 0.0)}) for i in range(count)}
    doc.apply_patch({("objects", k): v for k, v in objs.items()})
    keys = [Key(f"k{j}", f / FPS, 0.1 * np.sin(f)) for j, f in enumerate(range(0, frames + 1, 3))]
    doc.apply_patch({("curves", f"c{i}"): Curve.from_keys(f"e{i:02d}/rotation_euler[0]", keys) for i in range(count)})
    return doc


def clip_times(doc: Document) -> np.ndarray:
    return np.arange(doc.frame_start, doc.frame_end + 1) / doc.fps


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    repeats = 2 if "--quick" in argv else 5
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        synthetic = tmp / "synthetic_character.glb"
        export_gltf(synthetic_character(), synthetic)
        files = sorted(SAMPLES.glob("*.gl*")) + [synthetic]
        print(f"{'file':32s} {'size':>9s} {'import':>10s} {'frames':>7s} {'sample --objects':>17s} "
              f"{'baseline':>10s} {'ratio':>6s}")
        for path in files:
            project = tmp / (path.stem + ".animproj")
            import_s = best_of(repeats, lambda: import_gltf(path, project))
            doc, _ = import_gltf(path, project)
            times = clip_times(doc)
            bones = sum(len(doc.objects[o].data["armature"]["bones"]) for o in doc.objects
                        if doc.objects[o].kind == "armature")
            sample_s = best_of(repeats, lambda: sample_report(doc, times, objects=True))
            base = objects_baseline(max(bones, 1) + len(doc.objects), len(times) - 1)
            base_s = best_of(repeats, lambda: sample_report(base, clip_times(base), objects=True))
            print(f"{path.name:32s} {path.stat().st_size / 1e3:7.0f}kB {import_s * 1e3:8.1f}ms {len(times):7d} "
                  f"{sample_s * 1e3:15.1f}ms {base_s * 1e3:8.1f}ms {sample_s / base_s:6.2f}")
    print("(times are best of several; the baseline samples as many animated objects as the file has bones "
          "and objects, without a skeleton)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
