"""The skinning demo shows what it says: linear blend skinning collapses the twisted elbow, dual
quaternions keep it round, and the IK foot follows its target."""

from pathlib import Path

import numpy as np
import pytest

from animeditor.core.evaluate import evaluate
from animeditor.io.project.load import load_project
from animeditor.render.skin_build import evaluated_vertices

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
RADIUS = 0.22


def _elbow_radius(doc, pose, mesh_id: str, rig_id: str) -> float:
    vertices = evaluated_vertices(doc, pose, mesh_id)
    rig = pose.armatures[rig_id]
    elbow = rig.heads()[rig.index["forearm"]]
    ring = np.abs(vertices[:, 1] - elbow[1]) < 0.04   # the rings about the elbow's height
    return float(np.linalg.norm((vertices[ring] - elbow)[:, [0, 2]], axis=1).mean())


@pytest.mark.parametrize("project, prefix", [("skinning_demo.animproj", ""), ("showcase.animproj", "skin_")])
def test_the_twisted_forearm_collapses_with_linear_blending_and_keeps_its_radius_with_dual_quaternions(project, prefix):
    doc = load_project(EXAMPLES / project)
    rest = evaluate(doc, 0.0)
    twisted = evaluate(doc, 36 / doc.fps)    # forearm twisted 180°, bent 45°
    for mesh in ("arm_linear", "arm_dq"):
        assert _elbow_radius(doc, rest, prefix + mesh, prefix + mesh + "_rig") == pytest.approx(RADIUS, rel=0.02)
    assert _elbow_radius(doc, twisted, prefix + "arm_linear", prefix + "arm_linear_rig") < 0.2 * RADIUS
    assert _elbow_radius(doc, twisted, prefix + "arm_dq", prefix + "arm_dq_rig") > 0.9 * RADIUS


def test_the_ik_foot_follows_its_target():
    doc = load_project(EXAMPLES / "skinning_demo.animproj")
    for frame in range(0, 97, 8):
        pose = evaluate(doc, frame / doc.fps)
        leg = pose.armatures["leg_rig"]
        foot = leg.tails()[leg.index["shin"]]
        target = pose.objects["leg_target"].location
        hip = leg.heads()[leg.index["thigh"]]
        reach = float(leg.lengths.sum())
        if np.linalg.norm(target - hip) < reach - 1e-3:
            assert np.linalg.norm(foot - target) < 1e-6 * reach, frame
        else:   # out of reach: the straight leg points at it
            direction = (target - hip) / np.linalg.norm(target - hip)
            np.testing.assert_allclose(foot, hip + direction * reach, atol=1e-6)
