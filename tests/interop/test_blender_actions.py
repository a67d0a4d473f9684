"""A scene Blender 3.4 exports with its default glTF settings — a parent and a child each with its own
action, a shape-keyed plane with a key action, a quaternion-rotated cube — imports with every object
moving as it did in Blender (Blender writes one glTF animation per action; each becomes an action,
active on the object it animates)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from animeditor.core.actions.action import active_action_of
from animeditor.core.evaluate import evaluate
from animeditor.io.gltf.importer import import_gltf_project
from animeditor.io.project.load import load_project
from tests.interop.conftest import HERE

pytestmark = pytest.mark.blender


def test_blenders_one_animation_per_action_scene_plays_every_object(tmp_path):
    blender = shutil.which("blender")
    if blender is None:
        pytest.skip("Blender is not installed")
    glb, record_path = tmp_path / "scene.glb", tmp_path / "scene.json"
    # Blender's Python takes its prefix from the first python3 on PATH: put Blender's folder first (as
    # test_blender does) so its exporter finds the system numpy, not a pyenv or venv interpreter's
    env = {**os.environ, "PATH": str(Path(blender).resolve().parent) + os.pathsep + os.environ.get("PATH", "")}
    result = subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                             str(HERE / "blender_actions.py"), "--", str(glb), str(record_path)],
                            capture_output=True, text=True, timeout=600, env=env)
    assert result.returncode == 0 and glb.exists(), result.stdout[-2000:] + result.stderr[-2000:]
    record = json.loads(record_path.read_text())
    report = import_gltf_project(glb, tmp_path / "scene.animproj")
    doc = load_project(tmp_path / "scene.animproj")
    names = {obj.name: oid for oid, obj in doc.objects.items()}
    assert len(doc.actions) >= 4, report.lines()
    for name in ("Parent", "Child", "Turner", "Shaped"):
        assert active_action_of(doc.objects[names[name]]) is not None, (name, report.lines())
    for frame, entry in record["frames"].items():
        t = int(frame) / record["fps"]   # Blender writes key times as frame / fps
        pose = evaluate(doc, t)
        for name in ("Parent", "Child", "Turner"):
            world = pose.objects[names[name]].world_matrix
            np.testing.assert_allclose(world[:3, 3], entry[name]["location"], atol=1e-4, err_msg=f"{name} at {frame}")
        q = pose.objects[names["Turner"]].world_matrix
        w, x, y, z = entry["Turner"]["rotation"]           # Blender's Z-up quaternion, about its Z axis
        angle_blender = 2 * np.arctan2(np.sqrt(x * x + y * y + z * z), w)
        angle_ours = np.arccos(np.clip((np.trace(q[:3, :3]) - 1) / 2, -1, 1))
        assert angle_ours == pytest.approx(angle_blender, abs=1e-4), frame
        weights = [v for k, v in pose.channels.items() if k.startswith(f"{names['Shaped']}/morph_weight")]
        assert weights and weights[0] == pytest.approx(entry["Shaped"]["weight"], abs=1e-4), (frame, pose.channels)
