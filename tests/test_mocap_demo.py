"""The mocap demo is the CMU clip imported, reduced within its stated errors and played at half speed,
with the key counts its notes (the script's docstring) state; the showcase holds the same clip."""

import re
import sys
from pathlib import Path

import numpy as np
import pytest

from animeditor.io.bvh.importer import import_bvh
from animeditor.io.project.load import load_project

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
CLIP = Path(__file__).resolve().parent / "data" / "bvh" / "cmu_01_01.bvh"


@pytest.mark.parametrize("project, rig", [("mocap_demo.animproj", "cmu_01_01"), ("showcase.animproj", "mocap")])
def test_the_reduced_slowed_clip_stays_within_its_errors_of_the_capture(project, rig):
    sys.path.insert(0, str(EXAMPLES))
    import make_mocap_demo as demo

    doc = load_project(EXAMPLES / project)
    capture, _ = import_bvh(CLIP, scale=demo.SCALE)
    ours = {c.target.split("/", 1)[1]: c for c in doc.curves.values() if c.target.startswith(f"{rig}/")}
    theirs = {c.target.split("/", 1)[1]: c for c in capture.curves.values()}
    assert set(ours) == set(theirs) and len(ours) == 96
    keys = sum(len(c) for c in ours.values())
    found = re.search(r"([\d,]+) keys before, ([\d,]+) after", " ".join(demo.__doc__.split()))
    before, after = (int(n.replace(",", "")) for n in found.groups())
    assert before == sum(len(c) for c in theirs.values()) == 19200
    assert keys == after and after < before / 5
    frames = np.arange(capture.frame_start, capture.frame_end + 1) / capture.fps
    for name, curve in ours.items():
        got = curve.sample(frames * demo.SLOWER, doc.fps)
        want = theirs[name].sample(frames, capture.fps)
        error = np.degrees(np.abs(got - want)) if "rotation_euler" in name else np.abs(got - want)
        limit = demo.ANGLE_ERROR_DEG if "rotation_euler" in name else demo.POSITION_ERROR_M
        assert error.max() <= limit * (1 + 1e-6), (name, error.max())
    assert doc.objects[rig].data["animation"]["action"] in doc.actions
