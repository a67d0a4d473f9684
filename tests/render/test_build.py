"""build_frame without GL: evaluated transforms, cached meshes, assets, empties, paths, motion paths."""

import math
import os

import numpy as np
import pytest
import trimesh

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Asset, Document
from animeditor.core.scene_object import SceneObject
from animeditor.render import build as build_module
from animeditor.render.build import build_frame
from animeditor.render import mesh_cache
from animeditor.render.camera import Camera

CAMERA = Camera((0, 0, 0), 8.0)


def linear(target, *points):
    return Curve.from_keys(target, [Key(f"k{i}", t, v, interp="linear") for i, (t, v) in enumerate(points)])


def mesh_object(name, primitive="cube", **kw):
    return SceneObject(name, kind="mesh", data={"mesh": {"primitive": primitive}}, **kw)


@pytest.fixture
def doc():
    d = Document(fps=24, frame_start=0, frame_end=24)
    d.apply_patch({
        ("objects", "ball"): mesh_object("Ball", "uv_sphere", properties={"color": (0.2, 0.4, 0.6, 1.0)}),
        ("curves", "x"): linear("ball/location[0]", (0.0, 0.0), (1.0, 2.0)),
        ("curves", "y"): linear("ball/location[1]", (0.0, 1.0), (1.0, -1.0)),
    })
    return d


def test_an_object_keyed_to_move_is_drawn_at_its_evaluated_position(doc):
    for t in (0.0, 0.25, 0.5, 1.0):
        frame = build_frame(doc, t, CAMERA)
        (draw,) = frame.meshes
        assert draw.object_id == "ball"
        # Linear keys (0, 0) -> (1, 2) and (0, 1) -> (1, -1): closed form.
        np.testing.assert_allclose(draw.world_matrix[:3, 3], [2 * t, 1 - 2 * t, 0], atol=1e-12)
        np.testing.assert_allclose(draw.world_matrix[:3, :3], np.eye(3), atol=1e-12)
        assert draw.color == (0.2, 0.4, 0.6, 1.0)
        assert draw.mesh.vertex_count == 33 * 17   # uv_sphere defaults: 32 segments, 16 rings
    assert frame.camera == CAMERA and frame.show_grid and frame.show_axes


def test_rotation_and_parenting_come_from_evaluation(doc):
    doc.apply_patch({
        ("objects", "arm"): mesh_object("Arm", parent="root", properties={"location": (1.0, 0.0, 0.0)}),
        ("objects", "root"): SceneObject("Root", rotation_mode="XYZ"),
        ("curves", "spin"): linear("root/rotation_euler[1]", (0.0, 0.0), (1.0, math.pi)),
    })
    frame = build_frame(doc, 0.5, CAMERA)
    arm = next(d for d in frame.meshes if d.object_id == "arm")
    # Root turned 90° about +Y: the child at local +X ends up at world -Z.
    np.testing.assert_allclose(arm.world_matrix[:3, 3], [0, 0, -1], atol=1e-12)
    assert not any(d.object_id == "root" for d in frame.meshes), "an empty has no mesh"
    assert len(frame.lines) == 1, "the empty draws small axes"


def test_consecutive_frames_reuse_the_same_mesh_objects(doc):
    a = build_frame(doc, 0.1, CAMERA).meshes[0].mesh
    b = build_frame(doc, 0.9, CAMERA).meshes[0].mesh
    assert a is b


def test_selection_invisibility_and_display_flags(doc):
    doc.apply_patch({("objects", "hidden"): mesh_object("Hidden", visible=False)})
    frame = build_frame(doc, 0.0, CAMERA, selection=("ball",), show_grid=False, show_axes=False)
    assert [d.object_id for d in frame.meshes] == ["ball"]
    assert frame.meshes[0].selected
    assert not frame.show_grid and not frame.show_axes
    assert not build_frame(doc, 0.0, CAMERA).meshes[0].selected


def test_a_passed_pose_is_used_instead_of_evaluating(doc, monkeypatch):
    from animeditor.core.evaluate import evaluate

    pose = evaluate(doc, 0.5)
    monkeypatch.setattr(build_module, "evaluate", lambda *a: pytest.fail("evaluated again"))
    frame = build_frame(doc, 0.5, CAMERA, pose=pose)
    np.testing.assert_allclose(frame.meshes[0].world_matrix[:3, 3], [1, 0, 0], atol=1e-12)


def _project_with_obj(tmp_path):
    trimesh.creation.box(extents=(1.0, 2.0, 3.0)).export(tmp_path / "box.obj")
    d = Document()
    d.path = tmp_path / "scene.animproj"
    d.apply_patch({
        ("assets", "box"): Asset("mesh", "box.obj"),
        ("objects", "crate"): SceneObject("Crate", kind="mesh", data={"mesh": {"asset": "box"}}),
    })
    return d


def test_mesh_assets_load_once_and_reload_when_the_file_changes(tmp_path, monkeypatch):
    d = _project_with_obj(tmp_path)
    loads = []
    real = mesh_cache.load_mesh
    monkeypatch.setattr(mesh_cache, "load_mesh", lambda p: loads.append(p) or real(p))
    first = build_frame(d, 0.0, CAMERA).meshes[0].mesh
    second = build_frame(d, 0.5, CAMERA).meshes[0].mesh
    assert first is second and len(loads) == 1
    np.testing.assert_allclose(first.bounds()[1] - first.bounds()[0], [1, 2, 3])

    trimesh.creation.box(extents=(4.0, 4.0, 4.0)).export(tmp_path / "box.obj")
    stat = os.stat(tmp_path / "box.obj")
    os.utime(tmp_path / "box.obj", ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))
    third = build_frame(d, 0.0, CAMERA).meshes[0].mesh
    assert len(loads) == 2 and third is not first
    np.testing.assert_allclose(third.bounds()[1] - third.bounds()[0], [4, 4, 4])


def test_a_missing_mesh_file_draws_a_placeholder_and_reports_it(tmp_path):
    d = _project_with_obj(tmp_path)
    (tmp_path / "box.obj").unlink()
    frame = build_frame(d, 0.0, CAMERA)
    (draw,) = frame.meshes
    assert draw.object_id == "crate" and draw.color == (1.0, 0.0, 1.0, 1.0) and not draw.lit
    assert len(frame.problems) == 1 and "box.obj" in frame.problems[0] and "does not exist" in frame.problems[0]


def test_path_objects_draw_their_spline_in_world_space():
    d = Document()
    d.apply_patch({("objects", "track"): SceneObject(
        "Track", kind="path", properties={"location": (0.0, 1.0, 0.0)},
        data={"path": {"points": [[0, 0, 0], [2, 0, 0], [2, 0, 2]], "kind": "polyline"}})})
    (line,) = build_frame(d, 0.0, CAMERA).lines
    assert line.mode == "line_strip"
    np.testing.assert_allclose(line.positions[0], [0, 1, 0], atol=1e-6)
    np.testing.assert_allclose(line.positions[-1], [2, 1, 2], atol=1e-6)
    assert np.all(np.abs(line.positions[:, 1] - 1.0) < 1e-6)


def test_motion_paths_follow_the_evaluated_trajectory_and_are_cached(doc, monkeypatch):
    frame = build_frame(doc, 0.0, CAMERA, motion_paths=("ball",))
    (line,) = frame.lines
    ticks, keys = frame.points
    frames = np.arange(0, 25)
    t = frames / 24.0
    expected = np.column_stack([2 * t, 1 - 2 * t, np.zeros_like(t)])
    np.testing.assert_allclose(line.positions, expected, atol=1e-5)
    np.testing.assert_allclose(keys.positions, [[0, 1, 0], [2, -1, 0]], atol=1e-5)
    assert keys.size_px > ticks.size_px

    from animeditor.core.paths import motion_path
    monkeypatch.setattr(motion_path, "motion_path", lambda *a: pytest.fail("recomputed without an edit"))
    again = build_frame(doc, 0.7, CAMERA, motion_paths=("ball",))
    assert again.lines[0] is line
