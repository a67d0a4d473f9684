"""IK modifiers through evaluate(): the leg reaches its target, keeps its bone lengths, follows its
pole, blends with FK by ik_influence, never flips along a moving target, and bakes into FK keys."""

from __future__ import annotations

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.scene_object import SceneObject
from animeditor.core.skeleton.bake import bake_ik

THIGH, SHIN = 1.0, 0.8


def leg(*, target=(0.3, 0.6, 0.4), pole=None, solver="two_bone", influence=None, curves=(), chain=2,
        bones_extra=(), ik_extra=None) -> Document:
    ik = {"target": "goal", "chain_length": chain, "solver": solver}
    if pole is not None:
        ik["pole_target"] = "pole"
    ik.update(ik_extra or {})
    shin = {"name": "shin", "parent": "thigh", "rest": {"location": [0, THIGH, 0]}, "length": SHIN,
            "rotation_mode": "xyz", "ik": ik}
    if influence is not None:
        shin["properties"] = {"ik_influence": [influence]}
    bones = [{"name": "thigh", "rest": {"location": [0, 0, 0],
                                         "rotation_quaternion": [0.0, 1.0, 0.0, 0.0]},  # pointing down (-Y)
              "length": THIGH}, shin, *bones_extra]
    objects = {"rig": SceneObject("Rig", "armature", properties={"location": (0.0, 2.0, 0.0)},
                                  data={"armature": {"bones": bones}}),
               "goal": SceneObject("Goal", "empty", properties={"location": tuple(target)})}
    if pole is not None:
        objects["pole"] = SceneObject("Pole", "empty", properties={"location": tuple(pole)})
    return Document.from_parts(objects=objects, curves={c.target: c for c in curves})


def chain_points(doc: Document, t: float = 0.0) -> np.ndarray:
    ap = evaluate(doc, t).armatures["rig"]
    heads, tails = ap.heads(), ap.tails()
    return np.vstack([heads[ap.index["thigh"]], heads[ap.index["shin"]], tails[ap.index["shin"]]])


@pytest.mark.parametrize("solver", ["two_bone", "fabrik"])
def test_reachable_target_is_reached_and_lengths_hold(solver):
    goal = np.array([0.5, 0.9, 0.6])
    doc = leg(target=goal, solver=solver, ik_extra={"iterations": 300} if solver == "fabrik" else None)
    p = chain_points(doc)
    assert np.linalg.norm(p[2] - goal) <= 1e-6 * (THIGH + SHIN)
    assert np.linalg.norm(p[1] - p[0]) == pytest.approx(THIGH, abs=1e-9)
    assert np.linalg.norm(p[2] - p[1]) == pytest.approx(SHIN, abs=1e-9)
    np.testing.assert_allclose(p[0], (0.0, 2.0, 0.0), atol=1e-12)  # the root does not move


@pytest.mark.parametrize("solver", ["two_bone", "fabrik"])
def test_unreachable_target_gives_the_straight_chain_pointing_at_it(solver):
    goal = np.array([3.0, 0.0, 1.0])
    p = chain_points(leg(target=goal, solver=solver))
    direction = (goal - p[0]) / np.linalg.norm(goal - p[0])
    np.testing.assert_allclose(p[1], p[0] + direction * THIGH, atol=1e-9)
    np.testing.assert_allclose(p[2], p[0] + direction * (THIGH + SHIN), atol=1e-9)


def test_the_knee_bends_towards_the_pole():
    goal = np.array([0.0, 0.8, 0.0])
    for pole in ([0.0, 1.2, 2.0], [0.0, 1.2, -2.0], [2.0, 1.2, 0.0]):
        p = chain_points(leg(target=goal, pole=pole))
        root = p[0]
        axis = (goal - root) / np.linalg.norm(goal - root)
        knee = p[1] - root
        knee_off = knee - axis * (knee @ axis)
        pole_off = (np.array(pole) - root) - axis * ((np.array(pole) - root) @ axis)
        cos = knee_off @ pole_off / np.linalg.norm(knee_off) / np.linalg.norm(pole_off)
        assert cos == pytest.approx(1.0, abs=1e-9), pole


def test_influence_blends_fk_and_ik():
    goal = np.array([0.5, 0.9, 0.6])
    fk = chain_points(leg(target=goal, influence=0.0))
    ik = chain_points(leg(target=goal, influence=1.0))
    half = chain_points(leg(target=goal, influence=0.5))
    np.testing.assert_allclose(fk[2], (0.0, 2.0 - THIGH - SHIN, 0.0), atol=1e-12)   # the rest pose
    assert np.linalg.norm(ik[2] - goal) < 1e-9
    assert 0.1 < np.linalg.norm(half[2] - goal) < np.linalg.norm(fk[2] - goal) - 0.1
    # the influence is keyable
    curve = Curve.from_keys("rig/bones[shin]/ik_influence",
                            [Key("a", 0.0, 0.0, interp="linear"), Key("b", 1.0, 1.0, interp="linear")])
    doc = leg(target=goal, curves=[curve])
    np.testing.assert_allclose(chain_points(doc, 0.0), fk, atol=1e-12)
    np.testing.assert_allclose(chain_points(doc, 1.0), ik, atol=1e-9)


def _moving_goal_doc(solver: str) -> Document:
    # the goal circles in front of the hip; x and z keyed as a cycle
    keys_x = [Key(f"k{i}", i / 8, 0.5 * np.cos(2 * np.pi * i / 8), interp="linear") for i in range(9)]
    keys_z = [Key(f"k{i}", i / 8, 0.5 + 0.3 * np.sin(2 * np.pi * i / 8), interp="linear") for i in range(9)]
    curves = [Curve.from_keys("goal/location[0]", keys_x), Curve.from_keys("goal/location[2]", keys_z)]
    return leg(target=(0.5, 0.9, 0.5), pole=(0.0, 1.0, 3.0), solver=solver, curves=curves)


@pytest.mark.parametrize("solver", ["two_bone", "fabrik"])
def test_a_smoothly_moving_target_never_flips_a_joint(solver):
    doc = _moving_goal_doc(solver)
    times = np.linspace(0.0, 1.0, 241)
    frames = [evaluate(doc, float(t)).armatures["rig"] for t in times]
    worst = 0.0
    for a, b in zip(frames, frames[1:]):
        for i in range(2):
            ya, yb = a.world_matrix[i, :3, 1], b.world_matrix[i, :3, 1]
            worst = max(worst, float(np.arccos(np.clip(ya @ yb, -1, 1))))
    # the goal moves by about 0.05 rad of arc per step around the hip: a flip would turn a joint by ~π
    assert worst < 0.1


def test_bake_turns_ik_into_fk_keys_in_one_patch():
    doc = _moving_goal_doc("two_bone")
    before = {f: chain_points(doc, f / doc.fps) for f in range(0, 25, 3)}
    inverse = doc.apply_patch(bake_ik(doc, "rig", 0, 24))
    shin = [c for c in doc.curves.values() if c.target.startswith("rig/bones[shin]/rotation_euler")]
    assert len(shin) == 3 and all(len(c.times) == 25 for c in shin)
    assert any(t.target == "rig/bones[thigh]/rotation_quaternion" for t in doc.rotation_tracks.values())
    from animeditor.core.skeleton.armature import armature_of

    assert armature_of(doc.objects["rig"]).bone("shin").value("ik_influence") == (0.0,)
    for f, points in before.items():
        np.testing.assert_allclose(chain_points(doc, f / doc.fps), points, atol=1e-9)
    doc.apply_patch(inverse)
    assert not any(c.target.startswith("rig/bones[") for c in doc.curves.values())


def test_bake_refuses_what_it_cannot_bake():
    doc = leg()
    with pytest.raises(ValueError, match="not an armature"):
        bake_ik(doc, "goal", 0, 2)
    with pytest.raises(ValueError, match="end comes before"):
        bake_ik(doc, "rig", 5, 2)
    plain = Document.from_parts(objects={"rig": SceneObject("Rig", "armature", data={"armature": {
        "bones": [{"name": "a"}]}})})
    with pytest.raises(ValueError, match="no IK"):
        bake_ik(plain, "rig", 0, 2)
