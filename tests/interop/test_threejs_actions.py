"""three.js plays exported actions as the editor does.

(a) Every animation of an exported multi-action file (a small project made here, and the Khronos
Fox through import → export), played alone by three.js's AnimationMixer, equals ``animeditor
sample --action NAME`` to 1e-4 at 64 times over the action (local TRS and world matrices of every
node and joint). (b) Two clips at weights w and 1 − w (normal blending) and one additive clip
(``AnimationUtils.makeClipAdditive``, ``AdditiveAnimationBlendMode``) in one mixer equal the
editor's strip stack (strips "replace", "replace", "add", all from 0, ``strip_influence`` w, 1 − w,
1) to 1e-4 at 64 times: the editor's blending is three.js's PropertyMixer.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from animeditor.core.actions import edits
from animeditor.core.actions.action import Action
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject, with_property
from animeditor.io.gltf.export import export_gltf
from animeditor.io.gltf.importer import import_gltf
from animeditor.io.project.save import save_project
from tests.interop.conftest import HERE, node_or_skip
from tests.io.test_gltf_actions import FOX, FPS, _line, _turn, multi_action_project

TOL = 1e-4
SAMPLES = 64


def _sample(project, times, action: str | None) -> dict:
    text = ",".join(repr(float(t)) for t in times)
    args = [sys.executable, "-m", "animeditor", "sample", str(project), "--times", text, "--objects"]
    if action is not None:
        args += ["--action", action]
    result = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)["objects"]


def _three(node: str, glb, times, plan: list[dict]) -> dict:
    text = ",".join(repr(float(t)) for t in times)
    result = subprocess.run([node, str(HERE / "three_actions.mjs"), str(glb), text, json.dumps(plan)],
                            capture_output=True, text=True, timeout=300, cwd=HERE)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)["objects"]


def _compare(editor: dict, three: dict, what: str) -> int:
    """Every node three.js reports against the editor's object or bone; returns how many."""
    count = 0
    for key, got in three.items():
        if "/" in key:
            arm, bone = key.split("/", 1)
            want = editor[arm]["bones"][bone]
        else:
            want = editor[key]
        np.testing.assert_allclose(got["position"], want["location"], atol=TOL, err_msg=f"{what} {key} position")
        np.testing.assert_allclose(got["scale"], want["scale"], atol=TOL, err_msg=f"{what} {key} scale")
        q_three = np.asarray(got["quaternion"])[:, [3, 0, 1, 2]]
        q_ed = np.asarray(want["rotation_quaternion"])
        sign = np.where(np.sum(q_three * q_ed, axis=1) < 0, -1.0, 1.0)[:, None]
        np.testing.assert_allclose(q_three * sign, q_ed, atol=TOL, err_msg=f"{what} {key} quaternion")
        world = np.asarray(got["matrixWorld"]).reshape(-1, 4, 4).transpose(0, 2, 1)   # column-major
        np.testing.assert_allclose(world, np.asarray(want["world_matrix"]), atol=TOL, err_msg=f"{what} {key} world")
        count += 1
    return count


def _times(f0: int, f1: int, fps: float) -> np.ndarray:
    t0, t1 = f0 / fps, f1 / fps
    return t0 + (t1 - t0) * (np.arange(SAMPLES) + 0.4321) / SAMPLES


@pytest.mark.parametrize("which", ["project", "fox"])
def test_threejs_plays_each_action_alone_like_sample_action(which, tmp_path):
    node = node_or_skip()
    if which == "fox":
        doc, _ = import_gltf(FOX, tmp_path / "fox.animproj")
    else:
        doc = multi_action_project()
    project = tmp_path / "fox.animproj"
    save_project(doc, project)
    glb = tmp_path / "out.glb"
    export_gltf(doc, glb)
    for action in doc.actions.values():
        times = _times(*action.frame_range, doc.fps)
        three = _three(node, glb, times, [{"clip": action.name, "weight": 1.0, "additive": False}])
        compared = _compare(_sample(project, times, action.name), three, action.name)
        assert compared >= (20 if which == "fox" else 3)


def blend_project(w: float) -> Document:
    """root and kid, three actions over frames 0-24 assigned to nothing, and on both objects the strips
    walk (replace, influence w), run (replace, 1 − w), nod (add, 1)."""
    objects = {
        "root": SceneObject("Root", kind="empty", rotation_mode="quaternion"),
        "kid": SceneObject("Kid", kind="empty", parent="root", rotation_mode="quaternion",
                           properties={"location": (0.0, 1.0, 0.0), "scale": (1.0, 2.0, 1.0)}),
    }
    actions = {
        "walk": Action("Walk", (0, 24), {"walk_x": _line("root/location[0]", [(0.0, 0.0), (1.0, 2.0)]),
                                         "walk_y": _line("root/location[1]", [(0.0, 0.5), (1.0, -0.5)])},
                       {"walk_kid": _turn("kid/rotation_quaternion", "z", [(0.0, 0.0), (0.5, 60.0), (1.0, 150.0)]),
                        "walk_root": _turn("root/rotation_quaternion", "y", [(0.0, 10.0), (1.0, 40.0)])}),
        "run": Action("Run", (0, 24), {"run_x": _line("root/location[0]", [(0.0, 1.0), (0.5, 4.0), (1.0, 3.0)]),
                                       "run_kid_scale": _line("kid/scale[1]", [(0.0, 1.0), (0.25, 1.5), (1.0, 0.5)])},
                      {"run_kid": _turn("kid/rotation_quaternion", "x", [(0.0, -20.0), (1.0, 45.0)])}),
        "nod": Action("Nod", (0, 24), {"nod_z": _line("root/location[2]", [(0.0, 0.25), (0.5, 1.0), (1.0, 0.0)]),
                                       "nod_kid_x": _line("kid/location[0]", [(0.0, 0.0), (1.0, 0.3)])},
                      {"nod_kid": _turn("kid/rotation_quaternion", "y", [(0.0, 5.0), (0.5, 35.0), (1.0, 0.0)])}),
    }
    doc = Document.from_parts(fps=FPS, frame_range=(0, 24), objects=objects, actions=actions)
    for oid in ("root", "kid"):
        for aid, mode in (("walk", "replace"), ("run", "replace"), ("nod", "add")):
            patch, _ = edits.add_strip(doc, oid, aid, start_s=0.0, mode=mode)
            doc.apply_patch(patch)
        doc.apply_patch({("objects", oid): with_property(doc.objects[oid], "strip_influence", (w, 1.0 - w, 1.0))})
    return doc


@pytest.mark.parametrize("w", [0.3, 0.75])
def test_threejs_mixer_blending_two_clips_and_an_additive_one_equals_the_strip_stack(w, tmp_path):
    node = node_or_skip()
    doc = blend_project(w)
    project = tmp_path / "blend.animproj"
    save_project(doc, project)
    glb = tmp_path / "blend.glb"
    export_gltf(doc, glb)
    times = _times(0, 24, FPS)
    plan = [{"clip": "Walk", "weight": w, "additive": False}, {"clip": "Run", "weight": 1.0 - w, "additive": False},
            {"clip": "Nod", "weight": 1.0, "additive": True}]
    three = _three(node, glb, times, plan)
    assert _compare(_sample(project, times, None), three, f"w={w}") == 2


def test_the_blend_comparison_can_fail(tmp_path):
    node = node_or_skip()
    doc = blend_project(0.3)
    project = tmp_path / "blend.animproj"
    save_project(doc, project)
    glb = tmp_path / "blend.glb"
    export_gltf(doc, glb)
    times = _times(0, 24, FPS)
    editor = _sample(project, times, None)
    for plan in ([{"clip": "Walk", "weight": 0.7, "additive": False}, {"clip": "Run", "weight": 0.3, "additive": False},
                  {"clip": "Nod", "weight": 1.0, "additive": True}],
                 [{"clip": "Walk", "weight": 0.3, "additive": False}, {"clip": "Run", "weight": 0.7, "additive": False}]):
        with pytest.raises(AssertionError):
            _compare(editor, _three(node, glb, times, plan), "wrong plan")
