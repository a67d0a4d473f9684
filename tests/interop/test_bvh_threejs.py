"""three.js's BVHLoader + AnimationMixer put every joint where the editor puts its bone.

For the CMU clips (root OFFSET zero, positions only on the root) the bone world matrices equal the
editor's at every frame to 1e-4 of the skeleton's size. Readers differ on position channels: three.js
adds them to the joint's OFFSET, Blender (and the editor) put the joint at the channel values. The
generated file with a non-zero root OFFSET and positions on non-root joints shows exactly that: the
editor's reading of it equals three.js's reading of the same file with each OFFSET taken off its
position channels, and the plain file does not.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from animeditor.io.bvh.reader import read_bvh
from tests.interop.bvh_compare import GENERATED, PUBLIC, assert_same_joints, editor_bones, import_project
from tests.interop.conftest import HERE, node_or_skip


def _three(node: str, bvh: Path) -> dict:
    result = subprocess.run([node, str(HERE / "bvh_three.mjs"), str(bvh)], capture_output=True, text=True,
                            timeout=300, cwd=HERE)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


@pytest.mark.parametrize("bvh", PUBLIC, ids=lambda p: p.stem)
def test_threejs_reads_every_joint_as_the_editor_does(bvh, tmp_path):
    node = node_or_skip()
    got = _three(node, bvh)
    ours, size = editor_bones(import_project(bvh, tmp_path), got["frames"])
    assert_same_joints(ours, got["bones"], size, f"three.js reading {bvh.name}")


def _offsets_taken_off(bvh: Path, out: Path) -> Path:
    """The same file with each joint's OFFSET subtracted from its position channels."""
    read = read_bvh(bvh)
    motion = np.array(read.motion)
    for joint in read.joints:
        for axis in range(3):
            col = joint.column("XYZ"[axis] + "position")
            if col is not None:
                motion[:, col] -= joint.offset[axis]
    text = bvh.read_text().replace("\r\n", "\n")
    head = text[:text.index("MOTION")]
    lines = [head + "MOTION", f"Frames: {read.frame_count}", f"Frame Time: {read.frame_time_s!r}"]
    lines += [" ".join(repr(float(v)) for v in row) for row in motion]
    out.write_text("\n".join(lines) + "\n")
    return out


@pytest.mark.parametrize("bvh", GENERATED, ids=lambda p: p.stem)
def test_threejs_adds_position_channels_to_the_offset(bvh, tmp_path):
    node = node_or_skip()
    ours, size = editor_bones(import_project(bvh, tmp_path), read_bvh(bvh).frame_count)
    shifted = _three(node, _offsets_taken_off(bvh, tmp_path / "shifted.bvh"))
    assert_same_joints(ours, shifted["bones"], size, f"three.js reading {bvh.name} with offsets taken off")
    plain = _three(node, bvh)
    with pytest.raises(AssertionError):
        assert_same_joints(ours, plain["bones"], size, "three.js reading the plain file")
