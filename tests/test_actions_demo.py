"""The actions demo does what it says: walk alone, then half walk and half run in the middle of the
cross-fade, then run alone, with the nod added on top of whatever plays."""

from pathlib import Path

import numpy as np
import pytest

from animeditor.core.actions.solo import solo_document
from animeditor.core.evaluate import evaluate
from animeditor.io.project.load import load_project

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _angle(q) -> float:
    """The rotation angle of a unit quaternion."""
    return 2.0 * float(np.arccos(min(1.0, abs(q[0]))))


@pytest.mark.parametrize("project, prefix", [("actions_demo.animproj", ""), ("showcase.animproj", "act_")])
def test_walk_cross_fades_into_run_with_a_nod_on_top(project, prefix):
    doc = load_project(EXAMPLES / project)
    rig = f"{prefix}character"
    walk, run = solo_document(doc, f"{prefix}walk"), solo_document(doc, f"{prefix}run")

    def thigh(d, t):
        ap = evaluate(d, t).armatures[rig]
        return ap.pose_rotation[ap.index["thigh.L"]]

    # before the fade: walk alone (walk's cycle is 1 s, so scene time 0.3 plays walk at 0.3)
    np.testing.assert_allclose(thigh(doc, 0.3), thigh(walk, 0.3), atol=1e-12)
    # halfway through the fade (1.75 s): weights 0.5 and 0.5 — the angle between the two poses halves
    mixed, a, b = thigh(doc, 1.75), thigh(walk, 0.75), thigh(run, (1.75 - 1.5) % (16 / 24))
    to_a, to_b = (2.0 * np.arccos(min(1.0, abs(float(mixed @ q)))) for q in (a, b))
    assert to_a == pytest.approx(to_b, abs=1e-9) and to_a > 0.01   # halfway between two different poses
    # after the fade: run alone
    t = 3.0
    np.testing.assert_allclose(thigh(doc, t), thigh(run, (t - 1.5) % (16 / 24)), atol=1e-9)
    # the nod is added on top from 1 s: the head turns, though neither walk nor run moves it
    ap = evaluate(doc, 1.0 + 8 / 24).armatures[rig]
    assert _angle(ap.pose_rotation[ap.index["head"]]) == pytest.approx(np.radians(25), abs=1e-9)
    ap = evaluate(doc, 0.5).armatures[rig]
    assert _angle(ap.pose_rotation[ap.index["head"]]) == pytest.approx(0.0, abs=1e-12)
