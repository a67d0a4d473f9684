"""What the BVH interoperability tests share: the editor's bone world matrices of an imported BVH
file at every frame (through ``animeditor sample --objects``, as a user would get them), the
skeleton's size, and the comparison to 1e-4 of that size."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from animeditor.core.evaluate import evaluate
from animeditor.io.project.load import load_project

DATA = Path(__file__).resolve().parent.parent / "data" / "bvh"
PUBLIC = sorted(DATA.glob("cmu_*.bvh"))          # files no one here wrote
GENERATED = [DATA / "all_orders.bvh"]
TOL = 1e-4


def import_project(bvh: Path, where: Path, *options: str) -> Path:
    project = where / (bvh.stem + ".animproj")
    result = subprocess.run([sys.executable, "-m", "animeditor", "import", str(bvh), "-o", str(project), *options],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    return project


def editor_bones(project: Path, frames: int) -> tuple[dict[str, np.ndarray], float]:
    """{bone: (frames, 4, 4) world matrices} at frames 0..frames-1, and the rest skeleton's size
    (the diagonal of its heads' bounding box)."""
    doc = load_project(project)
    times = np.arange(frames) / doc.fps
    text = ",".join(repr(float(t)) for t in times)
    result = subprocess.run([sys.executable, "-m", "animeditor", "sample", str(project), "--times", text, "--objects"],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    objects = json.loads(result.stdout)["objects"]
    (aid,) = [oid for oid, obj in doc.objects.items() if obj.kind == "armature"]
    bones = {name: np.array(b["world_matrix"]) for name, b in objects[aid]["bones"].items()}
    heads = evaluate(doc, 0.0).armatures[aid].heads(rest=True)
    size = float(np.linalg.norm(heads.max(axis=0) - heads.min(axis=0)))
    return bones, size


def assert_same_joints(ours: dict[str, np.ndarray], theirs: dict[str, np.ndarray], size: float, who: str) -> None:
    """Every bone's world matrix equal at every frame: rotation to TOL, translation to TOL × size."""
    assert set(theirs) == set(ours), (who, sorted(set(theirs) ^ set(ours)))
    worst_r = worst_t = 0.0
    for name, mine in ours.items():
        other = np.asarray(theirs[name], dtype=np.float64).reshape(-1, 4, 4)
        assert other.shape == mine.shape, (who, name, other.shape, mine.shape)
        worst_r = max(worst_r, float(np.max(np.abs(other[:, :3, :3] - mine[:, :3, :3]))))
        worst_t = max(worst_t, float(np.max(np.abs(other[:, :3, 3] - mine[:, :3, 3]))) / size)
    assert worst_r < TOL and worst_t < TOL, f"{who}: largest rotation difference {worst_r:.2e}, " \
                                            f"translation {worst_t:.2e} of the skeleton's size"
