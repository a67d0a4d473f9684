"""Skinned meshes and bones in the draw list: build_frame's skin bindings (identity world, the pose's
or the rest pose's joint matrices), the weight view, bones (octahedral and stick, highlighted when
selected, hidden in offline renders), the skin/mesh vertex-count mismatch (build_frame and
check_assets), and skinned pictures: the GPU's equals the CPU-skinned mesh's."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest

from animeditor.core.evaluate import evaluate
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.primitives import make_primitive
from animeditor.core.skeleton.skin import joint_matrices, skin_of
from animeditor.io.project.load import loads_project
from animeditor.render.bone_draw import BONE_SELECTED_COLOR, bone_segments
from animeditor.render.build import build_frame, check_assets
from animeditor.render.camera import Camera
from animeditor.render.frame import MeshDraw, RenderFrame
from animeditor.render.skin_build import evaluated_vertices
from animeditor.render.skin_draw import weight_ramp

CYLINDER = {"primitive": "cylinder", "radius": 0.25, "depth": 2.0, "sides": 12, "rings": 8}


def _key(key_id: str, t: float, value: float) -> dict:
    return {"id": key_id, "t": t, "value": value, "interp": "linear", "handle_left": [t, value],
            "handle_right": [t, value], "handle_left_type": "vector", "handle_right_type": "vector"}


def rig_project(*, method: str = "linear", display: str = "octahedral", show_rest: bool = False,
                drop_vertices: int = 0, arm_location=(0.0, 0.0, 0.0), arm_visible: bool = True) -> dict:
    """A 2-bone armature (upper: y -1..0, lower: y 0..1, bending about Z) skinning a cylinder (y -1..1);
    inverse bind matrices are the inverses of the bones' rest world matrices."""
    mesh = make_primitive("cylinder", **{k: v for k, v in CYLINDER.items() if k != "primitive"})
    n = len(mesh.positions) - drop_vertices
    w1 = np.clip((mesh.positions[:n, 1] + 1.0) / 2.0, 0.0, 1.0)
    ibm0, ibm1 = np.eye(4), np.eye(4)
    ibm0[1, 3] = 1.0
    return {"format": "animeditor-project", "format_version": 1, "fps": 24, "frame_range": [0, 24], "objects": {
        "rig": {"name": "Rig", "kind": "armature", "data": {"armature": {
            "display": display, "show_rest": show_rest, "bones": [
                {"name": "upper", "parent": None, "rest": {"location": [0, -1, 0]}, "length": 1.0},
                {"name": "lower", "parent": "upper", "rest": {"location": [0, 1, 0]}, "length": 1.0,
                 "rotation_mode": "xyz"}]}}},
        "arm": {"name": "Arm", "kind": "mesh", "visible": arm_visible,
                "properties": {"location": list(arm_location)},
                "data": {"mesh": dict(CYLINDER), "skin": {
                    "armature": "rig", "joints": ["upper", "lower"],
                    "inverse_bind_matrices": [ibm0.ravel().tolist(), ibm1.ravel().tolist()], "influences": 2,
                    "vertex_joints": np.stack([np.zeros(n, int), np.ones(n, int)], 1).ravel().tolist(),
                    "vertex_weights": np.stack([1 - w1, w1], 1).ravel().tolist(), "method": method}}}},
        "curves": {"bend": {"target": "rig/bones[lower]/rotation_euler[2]",
                            "keys": [_key("a", 0.0, 0.0), _key("b", 1.0, 1.5)]}}}


def _doc(**kw):
    return loads_project(json.dumps(rig_project(**kw)))


CAMERA = Camera(target=(0.0, 0.0, 0.0), distance=5.0)


def _by_id(frame: RenderFrame, object_id: str) -> list[MeshDraw]:
    return [m for m in frame.meshes if m.object_id == object_id]


@pytest.mark.parametrize("method", ["linear", "dual_quaternion"])
def test_a_skinned_mesh_draws_in_scene_space_with_its_skin_binding(method):
    doc = _doc(method=method, arm_location=(3.0, 0.0, 0.0))   # the object's own transform does not move it
    frame = build_frame(doc, 0.5, CAMERA)
    (arm,) = _by_id(frame, "arm")
    assert arm.skin is not None and arm.skin.method == method
    np.testing.assert_array_equal(arm.world_matrix, np.eye(4))
    pose = evaluate(doc, 0.5)
    skin = skin_of(doc.objects["arm"])
    np.testing.assert_allclose(arm.skin.joint_matrices, joint_matrices(skin, pose.armatures["rig"]))
    assert arm.skin.vertex_joints is skin.vertex_joints          # the same arrays every frame: uploaded once
    assert arm.skin.influences == 2 and not frame.problems
    positions, _ = arm.skin.cpu_skin(arm.mesh.positions, arm.mesh.normals)
    np.testing.assert_allclose(positions, evaluated_vertices(doc, pose, "arm"), atol=1e-12)


def test_the_rest_pose_toggle_uses_the_rest_joint_matrices_and_rest_bones():
    posed, rest = _doc(), _doc(show_rest=True)
    pose = evaluate(rest, 1.0)
    (arm,) = _by_id(build_frame(rest, 1.0, CAMERA), "arm")
    skin = skin_of(rest.objects["arm"])
    np.testing.assert_allclose(arm.skin.joint_matrices, joint_matrices(skin, pose.armatures["rig"], rest=True))
    np.testing.assert_allclose(arm.skin.joint_matrices, np.eye(4)[None].repeat(2, 0), atol=1e-12)
    (_, _, head, tail), = [s for s in bone_segments(rest, pose) if s[1] == "lower"]
    np.testing.assert_allclose([head, tail], [[0, 0, 0], [0, 1, 0]], atol=1e-12)
    (_, _, head, tail), = [s for s in bone_segments(posed, evaluate(posed, 1.0)) if s[1] == "lower"]
    np.testing.assert_allclose(tail, [-np.sin(1.5), np.cos(1.5), 0.0], atol=1e-12)


def test_octahedral_bones_are_drawn_and_the_selected_one_highlighted():
    doc = _doc()
    frame = build_frame(doc, 1.0, CAMERA, bone_selection=(("rig", "lower"),))
    (bones,) = _by_id(frame, "rig")
    assert bones.vertex_colors is not None and bones.mesh.positions.shape == (12, 3)   # 6 corners per bone
    colors = bones.vertex_colors.reshape(2, 6, 4)
    pose = evaluate(doc, 1.0)
    order = pose.armatures["rig"].names
    lower, upper = order.index("lower"), order.index("upper")
    np.testing.assert_allclose(colors[lower], np.tile(BONE_SELECTED_COLOR, (6, 1)))
    assert not np.allclose(colors[upper], BONE_SELECTED_COLOR)
    corners = bones.mesh.positions.reshape(2, 6, 3)[lower]
    heads, tails = pose.armatures["rig"].heads(), pose.armatures["rig"].tails()
    np.testing.assert_allclose(corners[0], heads[lower], atol=1e-9)
    np.testing.assert_allclose(corners[1], tails[lower], atol=1e-9)
    waist = corners[2:]   # Blender's shape: the waist at 10% of the length, 0.1 of it from the axis
    np.testing.assert_allclose(waist.mean(axis=0), heads[lower] + 0.1 * (tails[lower] - heads[lower]), atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(waist - waist.mean(axis=0), axis=1), 0.1, atol=1e-9)
    assert any(line.on_top and len(line.positions) == 2 * 12 * 2 for line in frame.lines)   # outlines
    assert not _by_id(build_frame(doc, 1.0, CAMERA, show_bones=False), "rig")


def test_stick_bones_are_thick_lines_from_head_to_tail():
    doc = _doc(display="stick")
    frame = build_frame(doc, 1.0, CAMERA, bone_selection=(("rig", "upper"),))
    assert not _by_id(frame, "rig")
    sticks = [line for line in frame.lines if line.on_top and line.width_px >= 4.0]
    assert len(sticks) == 1 and len(sticks[0].positions) == 4
    segs = {name: (h, t) for _, name, h, t in bone_segments(doc, evaluate(doc, 1.0))}
    upper = np.flatnonzero(np.all(np.isclose(sticks[0].colors, BONE_SELECTED_COLOR), axis=1))
    np.testing.assert_allclose(sticks[0].positions[upper], np.array(segs["upper"]), atol=1e-6)


def test_hidden_armatures_draw_no_bones_but_still_skin():
    raw = rig_project()
    raw["objects"]["rig"]["visible"] = False
    doc = loads_project(json.dumps(raw))
    frame = build_frame(doc, 1.0, CAMERA)
    assert not _by_id(frame, "rig") and not bone_segments(doc, evaluate(doc, 1.0))
    assert _by_id(frame, "arm")[0].skin is not None


def test_the_weight_view_colours_skinned_meshes_by_the_bones_weight():
    doc = _doc()
    (arm,) = _by_id(build_frame(doc, 0.0, CAMERA, weight_view=("rig", "lower")), "arm")
    skin = skin_of(doc.objects["arm"])
    np.testing.assert_allclose(arm.vertex_colors, weight_ramp(skin.vertex_weights[:, 1]))
    y = arm.mesh.positions[:, 1]
    np.testing.assert_allclose(arm.vertex_colors[np.argmin(y)], (0, 0, 1, 1))   # weight 0: blue
    np.testing.assert_allclose(arm.vertex_colors[np.argmax(y)], (1, 0, 0, 1))   # weight 1: red
    middle = np.argmin(np.abs(y))
    np.testing.assert_allclose(arm.vertex_colors[middle], (0, 1, 0, 1), atol=1e-6)   # 0.5: green
    np.testing.assert_allclose(weight_ramp(np.array([0.25, 0.75])), [[0, 1, 1, 1], [1, 1, 0, 1]])
    assert _by_id(build_frame(doc, 0.0, CAMERA, weight_view=("rig", "nope")), "arm")[0].vertex_colors is None
    assert _by_id(build_frame(doc, 0.0, CAMERA, weight_view=("other", "lower")), "arm")[0].vertex_colors is None
    assert _by_id(build_frame(doc, 0.0, CAMERA), "arm")[0].vertex_colors is None


def test_a_skin_for_another_vertex_count_is_a_problem_and_the_mesh_drawn_unskinned():
    doc = _doc(drop_vertices=3, arm_location=(2.0, 0.0, 0.0))
    frame = build_frame(doc, 1.0, CAMERA)
    (arm,) = _by_id(frame, "arm")
    n = arm.mesh.positions.shape[0]
    assert arm.skin is None and arm.world_matrix[0, 3] == 2.0
    assert len(frame.problems) == 1 and "'arm'" in frame.problems[0]
    assert str(n - 3) in frame.problems[0] and str(n) in frame.problems[0]
    problems, _ = check_assets(doc)
    assert [p.path for p in problems] == ["objects.arm.data.skin"]
    assert str(n - 3) in problems[0].message and str(n) in problems[0].message
    assert check_assets(_doc()) == ([], [])


def test_morph_then_skin_on_one_draw_equals_the_cpu(renderer):
    from animeditor.core.mesh.morph import build_morph_targets
    from animeditor.core.skeleton.skinning import skin_vertices
    from animeditor.render.morph_draw import TargetMorph

    doc = _doc(method="dual_quaternion")
    (arm,) = _by_id(build_frame(doc, 1.0, CAMERA), "arm")
    base = arm.mesh
    puffed = Mesh(base.positions * (1.3, 1.0, 1.3), base.normals, base.uvs, base.faces, "puffed")
    morph = TargetMorph(build_morph_targets(base, [("puff", puffed)]), [0.5])
    from dataclasses import replace

    gpu_p, gpu_n = renderer.skins.feedback(replace(arm, morph=morph))
    blended_p, blended_n = morph.cpu_blend()
    cpu_p, cpu_n = skin_vertices(blended_p, arm.skin.joint_matrices, arm.skin.vertex_joints, arm.skin.vertex_weights,
                                 method="dual_quaternion", normals=blended_n)
    assert np.abs(gpu_p - cpu_p).max() <= 1e-5 and np.abs(gpu_n - cpu_n).max() <= 1e-5


def _draw(renderer, ctx, frame) -> np.ndarray:
    ctx.make_current()
    renderer.draw(frame, ctx.width, ctx.height, ctx.framebuffer)
    return ctx.read_rgba().astype(int)


@pytest.mark.parametrize("method", ["linear", "dual_quaternion"])
def test_the_gpu_skinned_picture_equals_the_cpu_skinned_mesh_drawn_plainly(renderer, gl_context, method):
    doc = _doc(method=method)
    frame = build_frame(doc, 1.0, CAMERA, show_bones=False, show_grid=False, show_axes=False)
    (arm,) = frame.meshes
    positions, normals = arm.skin.cpu_skin(arm.mesh.positions, arm.mesh.normals)
    plain = MeshDraw("arm", Mesh(positions, normals, arm.mesh.uvs, arm.mesh.faces), np.eye(4), arm.color)
    gpu = _draw(renderer, gl_context, frame)
    cpu = _draw(renderer, gl_context, RenderFrame(CAMERA, (plain,), show_grid=False, show_axes=False))
    lit = np.abs(cpu - cpu[0, 0]).sum(axis=2) > 30
    assert lit.sum() > 300                                   # the bent arm covers pixels
    assert np.mean(np.abs(gpu - cpu).max(axis=2) > 8) < 0.002


def test_bones_show_in_the_viewport_and_never_in_offline_renders(renderer, gl_context):
    from animeditor.render.offline import render_frames, view_camera

    doc = _doc(arm_visible=False)   # nothing but the armature
    gl_context.make_current()
    viewport = _draw(renderer, gl_context, build_frame(doc, 1.0, CAMERA, show_grid=False, show_axes=False))
    assert (np.abs(viewport - viewport[0, 0]).sum(axis=2) > 30).sum() > 50
    gl_context.done_current()
    (image,) = list(render_frames(doc, [12], 80, 60))
    assert (image == image[0, 0]).all()
    gl_context.make_current()
    assert view_camera(doc, 1.0) is not None
