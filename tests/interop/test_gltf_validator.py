"""Every bundled example, exported as .glb and as .gltf, passes the Khronos glTF validator with no
errors and no warnings (informational messages, such as UVs no texture uses, are allowed)."""

from __future__ import annotations

import json
import subprocess

from animeditor.io.project.load import load_project
from tests.interop.conftest import HERE, node_or_skip


def _validate(node: str, files) -> dict:
    result = subprocess.run([node, str(HERE / "validate.mjs"), *map(str, files)], capture_output=True, text=True,
                            timeout=300, cwd=HERE)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def test_every_exported_example_validates_without_errors_or_warnings(exported_both, tmp_path):
    node = node_or_skip()
    files = []
    for name, (project, glb, gltf) in exported_both.items():
        files += [glb, gltf]
    reports = _validate(node, files)
    assert len(reports) == len(files)
    for path, report in reports.items():
        problems = [m for m in report["messages"] if m["severity"] <= 1]
        assert report["errors"] == 0 and report["warnings"] == 0, (path, problems)


def test_the_validator_is_a_real_oracle(exported, tmp_path):
    """A broken file (a rotation key that is not unit length) must be reported, or the test above proves nothing."""
    node = node_or_skip()
    name, (project, _) = next(iter(exported.items()))
    from animeditor.io.gltf.buffer import glb_bytes
    from animeditor.io.gltf.export import build_gltf

    gltf, binary, _ = build_gltf(load_project(project))
    gltf["nodes"][0]["rotation"] = [0.0, 0.0, 0.5, 0.5]
    broken = tmp_path / "broken.glb"
    broken.write_bytes(glb_bytes(gltf, binary))
    report = _validate(node, [broken])[str(broken)]
    assert report["errors"] >= 1
    assert any(m["code"] == "ROTATION_NON_UNIT" for m in report["messages"])
