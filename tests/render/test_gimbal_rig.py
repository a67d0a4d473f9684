"""The gimbal rig's geometry against core.rotation.gimbal and scipy, its viewport draws, and the small ortho view."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.document import Document
from animeditor.core.rotation.euler import EULER_ORDERS
from animeditor.core.rotation.gimbal import gimbal_nesting, rotation_axes_world
from animeditor.core.mesh.primitives import airplane
from animeditor.core.scene_object import SceneObject
from animeditor.render.build import build_frame
from animeditor.render.camera import Camera
from animeditor.render.frame import AXIS_COLORS
from animeditor.render.gimbal_rig import LOCK_COLOR, RING_RADII, gimbal_rig, object_rig, ring_frames
from animeditor.render.ortho_view import OrthoView, shade_triangles

RNG = np.random.default_rng(12)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_rings_turn_about_the_world_axes_of_their_angles(order):
    for angles in RNG.uniform(-np.pi, np.pi, size=(5, 3)):
        rig = gimbal_rig(angles, order, center=(1.0, 2.0, 3.0), radius=2.0)
        axes = rotation_axes_world(angles, order)
        assert [r.angle_index for r in rig.rings] == list(gimbal_nesting(order))
        for level, ring in enumerate(rig.rings):
            assert np.allclose(ring.axis, axes[ring.angle_index], atol=1e-12)
            offsets = ring.points - rig.center
            assert np.allclose(np.linalg.norm(offsets, axis=1), 2.0 * RING_RADII[level])
            assert np.allclose(offsets @ ring.axis, 0.0, atol=1e-12)  # the ring is perpendicular to its axis
            assert not ring.coplanar
            assert ring.color == AXIS_COLORS["xyz".index(ring.axis_name.lower())]
        # The innermost frame is the whole rotation (scipy's), for intrinsic and extrinsic orders alike.
        inner = gimbal_nesting(order)[2]
        assert np.allclose(ring_frames(angles, order)[inner], Rotation.from_euler(order, angles).as_matrix(),
                           atol=1e-12)


def test_turning_the_middle_ring_carries_the_inner_one_but_not_the_outer():
    order = "XYZ"
    a = np.radians([20.0, 30.0, 40.0])
    b = a + np.radians([0.0, 25.0, 0.0])
    ra, rb = gimbal_rig(a, order), gimbal_rig(b, order)
    outer_a, middle_a, inner_a = ra.rings
    outer_b, middle_b, inner_b = rb.rings
    assert np.allclose(outer_a.points, outer_b.points) and np.allclose(outer_a.spoke, outer_b.spoke)
    assert np.allclose(middle_a.axis, middle_b.axis)  # the middle ring turns about its own axis ...
    spoke_turn = math.acos(np.clip(np.dot(*(s[1] - s[0] for s in (middle_a.spoke, middle_b.spoke))) /
                           (2 * middle_a.radius) ** 2, -1, 1))
    assert math.isclose(spoke_turn, math.radians(25.0), abs_tol=1e-9)  # ... and its spoke shows the angle
    assert math.isclose(math.acos(np.clip(inner_a.axis @ inner_b.axis, -1, 1)), math.radians(25.0), abs_tol=1e-9)


@pytest.mark.parametrize("order, middle, names", [("XYZ", 90.0, ("X", "Z")), ("xyz", -90.0, ("x", "z")),
                                                  ("ZXZ", 0.0, ("Z", "Z")), ("yxy", 180.0, ("y", "y"))])
def test_at_the_lock_two_rings_are_coplanar_and_the_lost_axis_is_out_of_reach(order, middle, names):
    angles = np.radians([35.0, middle, -50.0])
    rig = gimbal_rig(angles, order)
    assert rig.locked and math.isclose(rig.closeness, 1.0, abs_tol=1e-12)
    coplanar = [r for r in rig.rings if r.coplanar]
    assert sorted(r.angle_index for r in coplanar) == [0, 2]
    assert tuple(r.axis_name for r in sorted(coplanar, key=lambda r: r.angle_index)) == names
    assert all(r.color == LOCK_COLOR for r in coplanar)
    assert abs(coplanar[0].axis @ coplanar[1].axis) == pytest.approx(1.0)
    # No angle turns about the lost axis: it is perpendicular to all three world axes.
    assert np.allclose(rotation_axes_world(angles, order) @ rig.lost_axis, 0.0, atol=1e-12)
    near = gimbal_rig(angles + np.radians([0, 3.0, 0]), order)
    assert not near.locked and near.lost_axis is None and 0.99 < near.closeness < 1.0


def _doc(mode):
    doc = Document(fps=24, frame_start=0, frame_end=24)
    doc.apply_patch({
        ("objects", "base"): SceneObject("Base", rotation_mode="xyz", properties={
            "rotation_euler": (0.0, 0.0, math.radians(90.0)), "location": (1.0, 0.0, 0.0)}),
        ("objects", "plane"): SceneObject("Plane", kind="mesh", parent="base", rotation_mode=mode, properties={
            "rotation_euler": tuple(np.radians([10.0, 20.0, 30.0])), "scale": (2.0, 2.0, 2.0)},
            data={"mesh": {"primitive": "airplane"}}),
    })
    return doc


def test_build_frame_draws_the_rig_of_the_object_asked_for():
    doc = _doc("XYZ")
    camera = Camera((0, 0, 0), 8.0)
    plain = build_frame(doc, 0.0, camera)
    framed = build_frame(doc, 0.0, camera, gimbal_for="plane")
    assert len(framed.lines) == len(plain.lines) + 6  # three rings and their spokes
    rings = [line for line in framed.lines if line.mode == "line_strip" and line.on_top]
    assert len(rings) == 3
    # The rig sits on the child's world origin and turns with the parent (90° about z).
    from animeditor.core.evaluate import evaluate

    pose = evaluate(doc, 0.0)
    rig = object_rig(doc, pose, "plane", None, framed.meshes)
    assert np.allclose(rig.center, pose.objects["plane"].world_matrix[:3, 3])
    assert np.allclose(rig.rings[0].axis, [0.0, 1.0, 0.0], atol=1e-12)  # parent turns X onto Y
    span = np.abs(airplane().positions).max() * 2.0
    assert span <= rig.radius <= 2.0 * span
    assert np.allclose(rings[0].positions, rig.rings[0].points, atol=1e-5)
    # A quaternion object needs an order to show; in another order the angles are converted.
    q_doc = _doc("quaternion")
    assert len(build_frame(q_doc, 0.0, camera, gimbal_for="plane").lines) == len(plain.lines)
    shown = object_rig(doc, pose, "plane", "zyx", framed.meshes)
    expected = Rotation.from_euler("XYZ", np.radians([10.0, 20.0, 30.0])).as_euler("zyx")
    assert np.allclose(shown.angles, expected)
    locked = _doc("XYZ")
    locked.apply_patch({("objects", "plane"): SceneObject("Plane", kind="mesh", rotation_mode="XYZ", properties={
        "rotation_euler": (0.3, math.pi / 2, 0.2)}, data={"mesh": {"primitive": "airplane"}})})
    frame = build_frame(locked, 0.0, camera, gimbal_for="plane")
    assert len(frame.lines) == len(plain.lines) + 7 and len(frame.points) == len(plain.points) + 1


def test_ortho_view_projects_like_the_camera_and_reads_drags_as_angles():
    view = OrthoView.looking(0.6, 0.3, 100.0, (200.0, 150.0))
    cam = Camera((0, 0, 0), 10.0, 0.6, 0.3)
    right, up, forward = cam.basis()
    p = RNG.normal(size=(10, 3))
    xy, depth = view.project(p)
    assert np.allclose(xy[:, 0], 200.0 + 100.0 * p @ right) and np.allclose(xy[:, 1], 150.0 - 100.0 * p @ up)
    assert np.allclose(depth, -(p @ forward))
    # Back from the screen onto a plane: the same point.
    normal = np.array([0.2, 1.0, -0.3])
    point = np.array([0.1, 0.2, 0.3])
    on_plane = p - ((p - point) @ normal / (normal @ normal))[:, None] * normal
    xy, _ = view.project(on_plane)
    for (x, y), expected in zip(xy, on_plane):
        assert np.allclose(view.unproject_onto_plane(x, y, point, normal), expected)
    # A quarter turn counter-clockwise on screen about the axis toward the viewer is +90°.
    toward = view.rotation[2]
    assert math.isclose(view.drag_angle(toward, (0, 0, 0), (300.0, 150.0), (200.0, 50.0)), math.pi / 2)
    assert math.isclose(view.drag_angle(-toward, (0, 0, 0), (300.0, 150.0), (200.0, 50.0)), -math.pi / 2)
    # Edge-on (axis in the screen plane): read along the screen, still a turn, and reversible.
    edge = view.rotation[0]
    there = view.drag_angle(edge, (0, 0, 0), (200.0, 150.0), (200.0, 100.0))
    back = view.drag_angle(edge, (0, 0, 0), (200.0, 100.0), (200.0, 150.0))
    assert abs(there) > 0.1 and math.isclose(there, -back)


def test_shaded_triangles_come_back_to_front():
    mesh = airplane()
    view = OrthoView.looking(0.4, 0.2, 50.0, (100.0, 100.0))
    shaded = shade_triangles(mesh.positions, mesh.faces, np.diag([1.0, 0.5, 1.0]), view)
    assert shaded.xy.shape == (len(mesh.faces), 3, 2)
    assert np.all((shaded.shade >= 0.25) & (shaded.shade <= 1.0))
    depth = (mesh.positions * [1.0, 0.5, 1.0]) @ view.rotation[2]
    face_depth = np.sort(depth[mesh.faces].mean(axis=1))
    xy, _ = view.project((mesh.positions * [1.0, 0.5, 1.0])[mesh.faces].mean(axis=1))
    assert np.all(np.diff(face_depth) >= 0)
    assert np.allclose(np.sort(shaded.xy.mean(axis=1), axis=0), np.sort(xy, axis=0))


def test_polylines_split_where_they_cross_the_depth_threshold():
    from animeditor.render.gimbal_rig import rig_screen_runs
    from animeditor.render.ortho_view import split_by_depth

    xy = np.arange(12.0).reshape(6, 2)
    depth = np.array([-1.0, -0.5, 0.5, 1.0, 0.2, -0.4])
    runs = split_by_depth(xy, depth, 0.0)
    # Segment mid-depths: −0.75, 0, 0.75, 0.6, −0.1 → back, front, front, front, back.
    assert [front for front, _ in runs] == [False, True, False]
    assert [len(run) for _, run in runs] == [2, 4, 2]
    assert np.array_equal(np.concatenate([runs[0][1], runs[1][1][1:], runs[2][1][1:]]), xy)  # nothing lost
    view = OrthoView.looking(0.5, 0.3, 80.0, (100.0, 100.0))
    rig = gimbal_rig(np.radians([20.0, 30.0, 40.0]), "XYZ")
    rig_runs = rig_screen_runs(rig, view)
    assert [r.front for r in rig_runs] == sorted(r.front for r in rig_runs)  # every back run first
    center_depth = view.project(rig.center)[1]
    for level in range(3):
        rings = [r for r in rig_runs if r.level == level and not r.spoke]
        assert {r.front for r in rings} == {False, True}  # a tilted ring passes behind and in front
        assert sum(len(r.xy) - 1 for r in rings) == len(rig.rings[level].points) - 1
        for r in rings:
            assert (r.depth >= center_depth) == r.front


def test_back_face_culling_keeps_the_faces_turned_to_the_viewer_even_when_mirrored():
    from animeditor.core.mesh.primitives import cube

    mesh = cube()
    view = OrthoView.looking(0.0, 0.0, 10.0, (0.0, 0.0))  # looking down −Z from +Z
    toward = view.rotation[2]
    for matrix in (np.eye(3), np.diag([-1.0, 1.0, 1.0])):
        kept = shade_triangles(mesh.positions, mesh.faces, matrix, view, cull_back_faces=True)
        everything = shade_triangles(mesh.positions, mesh.faces, matrix, view)
        assert len(everything.xy) == len(mesh.faces)
        # Seen straight on, a cube shows one face: two triangles.
        assert len(kept.xy) == 2
        front = mesh.positions[mesh.faces] @ matrix.T
        facing = front.mean(axis=1) @ toward > 0.4
        assert facing.sum() == 2
