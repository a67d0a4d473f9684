"""Every example is code a user would copy: each script runs, and the projects it makes are the
ones committed in examples/ (so the bundled files never drift from the scripts that make them)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from animeditor.io.project.load import load_project

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SCRIPTS = sorted(p for p in EXAMPLES.glob("make_*.py"))


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_example_script_reproduces_its_committed_project(script, tmp_path):
    name = script.stem.removeprefix("make_") + ".animproj"
    out = tmp_path / name
    env = {**os.environ, "PYTHONPATH": str(EXAMPLES.parent) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    result = subprocess.run([sys.executable, str(script), str(out)], capture_output=True, text=True, timeout=120,
                            env=env)
    assert result.returncode == 0, result.stderr
    committed = EXAMPLES / name
    assert committed.exists(), f"run `python examples/{script.name}` and commit examples/{name}"
    load_project(out)
    assert out.read_bytes() == committed.read_bytes(), f"examples/{name} is stale: rerun examples/{script.name}"


@pytest.mark.parametrize("project", sorted(EXAMPLES.glob("*.animproj")), ids=lambda p: p.name)
def test_bundled_projects_load(project):
    doc = load_project(project)
    assert doc.objects and (doc.curves or doc.rotation_tracks or doc.actions)
