"""Blender 3.4's BVH importer puts every joint where the editor puts its bone.

For BVH files no one here wrote (CMU clips) and a generated one covering every rotation channel
order and position channels on non-root joints: ``animeditor import`` (Euler and quaternion
rotations) and ``sample --objects`` give bone world matrices equal, at every frame, to Blender's
``bpy.ops.import_anim.bvh`` (evaluated pose bones, its axis conversion and rest rotations undone:
see bvh_blender.py) to 1e-4 of the skeleton's size. The editor's BVH export of each import, read by
Blender again, gives the same poses too.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.interop.bvh_compare import GENERATED, PUBLIC, assert_same_joints, editor_bones, import_project

pytestmark = pytest.mark.blender
HERE = Path(__file__).resolve().parent


def _blender(files: list[Path], out: Path) -> dict:
    blender = shutil.which("blender")
    if blender is None:
        pytest.skip("blender is not installed (scripts/install-test-deps.sh installs Debian's Blender 3.4)")
    # Blender's embedded Python takes its prefix from the first python3 on PATH (see test_blender.py).
    env = {**os.environ, "PATH": str(Path(blender).resolve().parent) + os.pathsep + os.environ.get("PATH", "")}
    result = subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                             str(HERE / "bvh_blender.py"), "--", str(out), *map(str, files)],
                            capture_output=True, text=True, timeout=900, env=env)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return json.loads(out.read_text())


@pytest.fixture(scope="module")
def roundtrip(tmp_path_factory):
    """{file stem: (imported project, exported .bvh)} and Blender's reading of the sources and exports."""
    where = tmp_path_factory.mktemp("bvh_blender")
    made = {}
    for bvh in PUBLIC + GENERATED:
        project = import_project(bvh, where)
        exported = where / f"{bvh.stem}_export.bvh"
        result = subprocess.run([os.sys.executable, "-m", "animeditor", "export", str(project), "-o", str(exported)],
                                capture_output=True, text=True, timeout=300)
        assert result.returncode == 0, result.stderr
        made[bvh.stem] = (project, exported)
    files = PUBLIC + GENERATED + [e for _, e in made.values()]
    return made, _blender(files, where / "blender.json")


@pytest.mark.parametrize("bvh", PUBLIC + GENERATED, ids=lambda p: p.stem)
def test_blender_reads_every_joint_as_the_editor_does(bvh, roundtrip, tmp_path):
    made, blender = roundtrip
    got = blender[str(bvh)]
    ours, size = editor_bones(made[bvh.stem][0], got["frames"])
    assert_same_joints(ours, got["bones"], size, f"Blender reading {bvh.name}")
    quaternion = import_project(bvh, tmp_path, "--rotations", "quaternion")
    ours_q, _ = editor_bones(quaternion, got["frames"])
    assert_same_joints(ours_q, got["bones"], size, f"Blender reading {bvh.name} (quaternion import)")


@pytest.mark.parametrize("bvh", PUBLIC + GENERATED, ids=lambda p: p.stem)
def test_blender_reads_the_export_with_the_same_pose_at_every_frame(bvh, roundtrip):
    made, blender = roundtrip
    project, exported = made[bvh.stem]
    got = blender[str(exported)]
    ours, size = editor_bones(project, got["frames"])
    assert_same_joints(ours, got["bones"], size, f"Blender reading the export of {bvh.name}")
