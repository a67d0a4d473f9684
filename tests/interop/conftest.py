"""Fixtures of the interoperability tests: every example exported once per session (as .glb and
.gltf from one build: the showcase takes a minute to export), and the outside tools (node with the
npm packages of ``package.json``, Blender 3.4) they are checked with."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from animeditor.io.atomic_write import write_atomic
from animeditor.io.gltf.buffer import glb_bytes, gltf_text
from animeditor.io.gltf.export import build_gltf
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
def exported_both(tmp_path_factory) -> dict[str, tuple[Path, Path, Path]]:
    """``{example name: (project path, exported .glb, exported .gltf)}``: both files written from one
    build of each bundled example, exactly as ``export_gltf`` writes them."""
    out_dir = tmp_path_factory.mktemp("gltf_examples")
    out = {}
    for project in PROJECTS:
        gltf, binary, _ = build_gltf(load_project(project))
        glb, text = out_dir / (project.stem + ".glb"), out_dir / (project.stem + ".gltf")
        write_atomic(glb, glb_bytes(gltf, binary))
        write_atomic(text, gltf_text(gltf, binary))
        out[project.stem] = (project, glb, text)
    return out


@pytest.fixture(scope="session")
def exported(exported_both) -> dict[str, tuple[Path, Path]]:
    """``{example name: (project path, exported .glb path)}`` for every bundled example."""
    return {name: (project, glb) for name, (project, glb, _) in exported_both.items()}
