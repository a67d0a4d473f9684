"""Fixtures of the interoperability tests: every example exported once per session, and the outside
tools (node with the npm packages of ``package.json``, Blender 3.4) they are checked with."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from animeditor.io.gltf.export import export_gltf
from animeditor.io.project.load import load_project

HERE = Path(__file__).resolve().parent
EXAMPLES = HERE.parent.parent / "examples"
PROJECTS = sorted(EXAMPLES.glob("*.animproj"))


def node_or_skip() -> str:
    """The node executable; the npm packages must be installed (scripts/install-test-deps.sh)."""
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed (scripts/install-test-deps.sh installs it)")
    missing = [p for p in ("gltf-validator", "three") if not (HERE / "node_modules" / p).is_dir()]
    if missing:
        pytest.fail(f"tests/interop/node_modules lacks {', '.join(missing)}: run scripts/install-test-deps.sh "
                    f"(npm ci in tests/interop)")
    return node


@pytest.fixture(scope="session")
def exported(tmp_path_factory) -> dict[str, tuple[Path, Path]]:
    """``{example name: (project path, exported .glb path)}`` for every bundled example."""
    out_dir = tmp_path_factory.mktemp("gltf_examples")
    out = {}
    for project in PROJECTS:
        glb = out_dir / (project.stem + ".glb")
        export_gltf(load_project(project), glb)
        out[project.stem] = (project, glb)
    return out
