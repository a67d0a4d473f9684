"""Follow-path binding: orientation against closed forms (helix tangents, the helix's rotation-minimising
frame from its torsion, Gram–Schmidt of world up), and placement through evaluate() against a circle."""

import subprocess
import sys

import numpy as np
import pytest

from animeditor.core.rotation import quaternion as quat
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.paths.follow_path import (AXES, FollowPath, follow_path_problems, minimum_twist_normals,
                                         path_frames, place_on_path)
from animeditor.core.rotation.matrix import compose_trs
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.core.paths.spline_path import SplinePath

RNG = np.random.default_rng(11)


def hermite_bezier(c, dc, ts):
    """Bezier points (3k + 1, 3) of the cubic Hermite interpolant of the curve c with derivative dc at ts."""
    out = [c(ts[0])]
    for a, b in zip(ts[:-1], ts[1:]):
        h = (b - a) / 3.0
        out += [c(a) + h * dc(a), c(b) - h * dc(b), c(b)]
    return np.array(out)


RADIUS, RISE = 2.0, 0.5  # helix (R cos t, RISE t, R sin t) about +Y


def helix(t):
    return np.stack([RADIUS * np.cos(t), RISE * t, RADIUS * np.sin(t)], axis=-1)


def helix_d(t):
    return np.stack([-RADIUS * np.sin(t), RISE + 0 * t, RADIUS * np.cos(t)], axis=-1)


def helix_path(turns=3, per_turn=32):
    return SplinePath(hermite_bezier(helix, helix_d, np.linspace(0, 2 * np.pi * turns, turns * per_turn + 1)), "bezier")


def path_world():
    q = quat.from_axis_angle([0.3, 1.0, -0.2], 0.7)
    return compose_trs([1.0, -2.0, 0.5], q, [1.5, 0.8, 1.2])  # rotated, translated, non-uniformly scaled


AXIS_PAIRS = [("-z", "y"), ("x", "z"), ("y", "-x"), ("-y", "z"), ("z", "x")]


@pytest.mark.parametrize("forward,up", AXIS_PAIRS)
@pytest.mark.parametrize("up_mode", ["world", "minimum_twist"])
def test_forward_axis_follows_the_tangent(forward, up, up_mode):
    path = helix_path()
    m = path_world()
    binding = FollowPath("p", forward_axis=forward, up_axis=up, up_mode=up_mode, bank=0.2, bank_per_curvature=0.3)
    progress = np.linspace(0.0, 1.0, 57)
    position, q = place_on_path(path, m, progress, binding)
    u = path.u_at_progress(progress)
    expected_tangent = path.derivative(u) @ m[:3, :3].T
    expected_tangent /= np.linalg.norm(expected_tangent, axis=1, keepdims=True)
    np.testing.assert_allclose(quat.rotate_vectors(q, AXES[forward]), expected_tangent, atol=1e-9)
    np.testing.assert_allclose(position, path.point(u) @ m[:3, :3].T + m[:3, 3], atol=1e-12)
    object_up = quat.rotate_vectors(q, AXES[up])
    np.testing.assert_allclose(np.sum(object_up * expected_tangent, axis=1), 0.0, atol=1e-9)


def test_world_up_is_world_y_made_perpendicular_and_stable_along_a_helix():
    path = helix_path()
    binding = FollowPath("p")  # forward -z, up y, world up
    _, q = place_on_path(path, np.eye(4), np.linspace(0.0, 1.0, 3 * 24 + 1), binding)
    forward = quat.rotate_vectors(q, [0.0, 0.0, -1.0])
    up = quat.rotate_vectors(q, [0.0, 1.0, 0.0])
    gram_schmidt = np.array([0.0, 1.0, 0.0]) - forward[:, 1:2] * forward
    gram_schmidt /= np.linalg.norm(gram_schmidt, axis=1, keepdims=True)
    np.testing.assert_allclose(up, gram_schmidt, atol=1e-9)
    step_deg = np.degrees(np.arccos(np.clip(np.sum(up[1:] * up[:-1], axis=1), -1, 1)))
    assert step_deg.max() < 20.0  # 15° of heading per frame; a flip would be 180°
    # the whole orientation changes smoothly: consecutive frames differ by about 15°, never by a flip
    assert np.degrees(quat.angle_between(q[1:], q[:-1])).max() < 20.0


def test_minimum_twist_frame_of_a_helix_turns_against_its_torsion():
    # Rotation-minimising normal r = N cos θ + B sin θ in the Frenet frame, with dθ/ds = −τ.
    path = helix_path(turns=2, per_turn=64)
    t = np.linspace(0.0, 4 * np.pi, 97)
    u = t / (4 * np.pi)  # Hermite segments are uniform in t, so u is proportional to t
    np.testing.assert_allclose(path.point(u), helix(t), atol=1e-6)
    d1 = helix_d(t)
    d2 = np.stack([-RADIUS * np.cos(t), 0 * t, -RADIUS * np.sin(t)], axis=-1)
    d3 = np.stack([RADIUS * np.sin(t), 0 * t, -RADIUS * np.cos(t)], axis=-1)
    tangent = d1 / np.linalg.norm(d1, axis=1, keepdims=True)
    b = np.cross(d1, d2)
    torsion = np.sum(b * d3, axis=1) / np.sum(b * b, axis=1)
    binormal = b / np.linalg.norm(b, axis=1, keepdims=True)
    normal = np.cross(binormal, tangent)
    s = t * np.hypot(RADIUS, RISE)
    r = minimum_twist_normals(path, u)
    theta0 = np.arctan2(r[0] @ binormal[0], r[0] @ normal[0])
    theta = theta0 - torsion * s
    expected = normal * np.cos(theta)[:, None] + binormal * np.sin(theta)[:, None]
    np.testing.assert_allclose(r, expected, atol=1e-4)
    np.testing.assert_allclose(np.sum(r * path.tangent(u), axis=1), 0.0, atol=1e-12)


def test_minimum_twist_joins_up_on_a_closed_loop():
    a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    loop = SplinePath(np.stack([3 * np.cos(a), 1.5 * np.sin(2 * a), 2 * np.sin(a)], axis=1), "centripetal", True)
    r = minimum_twist_normals(loop, np.array([0.0, 1.0 - 1e-12, 0.5, 0.5 + 1e-12]))
    np.testing.assert_allclose(r[1], r[0], atol=1e-8)
    np.testing.assert_allclose(r[3], r[2], atol=1e-8)
    dense = minimum_twist_normals(loop, np.linspace(0.0, 1.0, 2001))
    assert np.min(np.sum(dense[1:] * dense[:-1], axis=1)) > np.cos(np.radians(3.0))


def test_through_the_vertical_world_up_half_rolls_and_minimum_twist_loops():
    # half a loop in the XY plane: from the bottom heading +x, up through the vertical, over the top heading −x
    r = 5.0
    a = np.linspace(-np.pi / 2, np.pi / 2, 9)
    arc = hermite_bezier(lambda x: r * np.stack([np.cos(x), 1 + np.sin(x), 0 * x], -1),
                         lambda x: r * np.stack([-np.sin(x), np.cos(x), 0 * x], -1), a)
    path = SplinePath(arc, "bezier")
    u = np.linspace(0.0, 1.0, 2001)
    tangent, up = path_frames(path, np.eye(4), u, "minimum_twist")
    np.testing.assert_allclose(np.sum(tangent * up, axis=1), 0.0, atol=1e-12)
    np.testing.assert_allclose(up[[0, -1]], [[0, 1, 0], [0, -1, 0]], atol=1e-9)  # upside down at the top
    assert np.min(np.sum(up[1:] * up[:-1], axis=1)) > np.cos(np.radians(0.5))
    tangent, up = path_frames(path, np.eye(4), u, "world")
    np.testing.assert_allclose(np.sum(tangent * up, axis=1), 0.0, atol=1e-12)
    np.testing.assert_allclose(up[[0, -1]], [[0, 1, 0], [0, 1, 0]], atol=1e-9)   # upright at the top
    steps = np.degrees(np.arccos(np.clip(np.sum(up[1:] * up[:-1], axis=1), -1.0, 1.0)))
    assert np.sum(steps) > 300.0   # it turned over (and back, 2 × 90°, plus the half roll) ...
    assert steps.max() < 10.0      # ... as a roll over the 10° about the vertical, not a flip


def test_world_up_through_a_near_vertical_climb_turns_without_flipping():
    # a climb that steepens to within 0.1° of vertical, wobbles and levels off
    t = np.linspace(0.0, 1.0, 9)
    steep = np.stack([0.01 * t, 10 * t, 0.005 * np.sin(np.pi * t)], axis=1)
    path = SplinePath(np.concatenate([[[-3.0, 0.0, 0.0]], steep, [[4.0, 10.0, 0.0]]]), "centripetal")
    for mode in ("world", "minimum_twist"):
        tangent, up = path_frames(path, np.eye(4), np.linspace(0.0, 1.0, 4001), mode)
        assert np.degrees(np.arccos(tangent[:, 1].max())) < 0.1
        np.testing.assert_allclose(np.sum(tangent * up, axis=1), 0.0, atol=1e-12)
        assert np.min(np.sum(up[1:] * up[:-1], axis=1)) > np.cos(np.radians(10.0))
        assert up[0, 1] > 0.5 and up[-1, 1] > 0.99  # upright before the climb and after it


def test_constant_bank_rolls_the_up_axis_towards_the_right():
    path = helix_path()
    progress = np.linspace(0.0, 1.0, 13)
    _, level = place_on_path(path, np.eye(4), progress, FollowPath("p"))
    _, banked = place_on_path(path, np.eye(4), progress, FollowPath("p", bank=0.4))
    up0 = quat.rotate_vectors(level, [0, 1, 0])
    right0 = quat.rotate_vectors(level, [1, 0, 0])  # forward (−z) × up (y) = +x
    np.testing.assert_allclose(quat.rotate_vectors(banked, [0, 1, 0]), np.cos(0.4) * up0 + np.sin(0.4) * right0,
                               atol=1e-12)


@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_curvature_bank_leans_into_the_turn(direction):
    radius = 4.0
    t = np.linspace(0, 2 * np.pi, 33) * direction
    circle = hermite_bezier(lambda a: radius * np.stack([np.cos(a), 0 * a, np.sin(a)], -1),
                            lambda a: radius * np.stack([-np.sin(a), 0 * a, np.cos(a)], -1), t)
    path = SplinePath(circle, "bezier")
    progress = np.linspace(0.0, 1.0, 9)
    position, level = place_on_path(path, np.eye(4), progress, FollowPath("p"))
    k = 0.8
    _, banked = place_on_path(path, np.eye(4), progress, FollowPath("p", bank_per_curvature=k))
    right = quat.rotate_vectors(level, [1, 0, 0])
    towards_centre = -position / np.linalg.norm(position, axis=1, keepdims=True)
    lateral = np.sum(right * towards_centre, axis=1) / radius  # signed curvature to the right
    np.testing.assert_allclose(np.abs(lateral), 1 / radius, rtol=1e-9)
    assert np.all(np.sign(lateral) == direction)  # +t turns right for an object heading −z with up +y
    roll = np.arctan2(np.sum(quat.rotate_vectors(banked, [0, 1, 0]) * right, axis=1),
                      np.sum(quat.rotate_vectors(banked, [0, 1, 0]) * quat.rotate_vectors(level, [0, 1, 0]), axis=1))
    # the path's curvature is 1/R to 0.3 % (a Hermite circle); SplinePath.curvature is checked on a parabola
    curvature = path.curvature(path.u_at_progress(progress))
    np.testing.assert_allclose(curvature, 1 / radius, rtol=5e-3)
    np.testing.assert_allclose(roll, k * direction * curvature, atol=1e-12)


@pytest.mark.parametrize("spec,message", [
    ({"constant_speed": True}, "missing 'path'"),
    ({"path": "p", "speed": 2}, "unknown setting 'speed'"),
    ({"path": "p", "forward_axis": "-w"}, "'forward_axis' must be one of x, y, z, -x, -y, -z; got '-w'"),
    ({"path": "p", "forward_axis": "z", "up_axis": "-z"}, "'up_axis' must be perpendicular"),
    ({"path": "p", "bank": "steep"}, "'bank' must be a finite number"),
    ({"path": "p", "orient_to_path": 1}, "'orient_to_path' must be true or false"),
    ({"path": "p", "up_mode": "frenet"}, "'up_mode' must be one of world, minimum_twist"),
    ("p", "expected a mapping"),
])
def test_follow_path_settings_errors(spec, message):
    with pytest.raises(ValueError, match=message):
        FollowPath.from_data(spec)


# ---------------------------------------------------------------------- through evaluate()
FPS = 24.0
CIRCLE_R = 3.0


def circle_points(n=32):
    """Bezier points of a closed circle of radius CIRCLE_R in the XZ plane (radial error ~1e-9 R)."""
    a = np.linspace(0, 2 * np.pi, n + 1)
    k = 4.0 / 3.0 * np.tan(np.pi / (2 * n))
    p = lambda x: CIRCLE_R * np.stack([np.cos(x), 0 * x, np.sin(x)], -1)  # noqa: E731
    d = lambda x: CIRCLE_R * np.stack([-np.sin(x), 0 * x, np.cos(x)], -1)  # noqa: E731
    out = []
    for i in range(n):  # handles (4/3) tan(θ/4) R long along the tangent, θ = 2π/n
        out += [p(a[i]), p(a[i]) + k * d(a[i]), p(a[i + 1]) - k * d(a[i + 1])]
    return np.array(out).tolist()


def linear(target, *frame_values, **settings):
    keys = [Key(f"k{i}", f / FPS, v, interp="linear") for i, (f, v) in enumerate(frame_values)]
    return Curve.from_keys(target, keys, **settings)


PATH_LOC, PATH_YAW = (1.0, 0.5, -2.0), 0.6


def circle_doc(follower: SceneObject, **binding) -> Document:
    doc = Document(fps=FPS, frame_start=0, frame_end=96)
    data = {"follow_path": {"path": "circle", **binding}}
    doc.apply_patch({
        ("objects", "circle"): SceneObject("Circle", kind="path", properties={"location": PATH_LOC,
                                           "rotation_euler": (0.0, PATH_YAW, 0.0)},
                                           data={"path": {"points": circle_points(), "kind": "bezier",
                                                          "closed": True}}),
        ("objects", "plane"): SceneObject(follower.name, kind=follower.kind, parent=follower.parent,
                                          rotation_mode=follower.rotation_mode, properties=follower.properties,
                                          data={**follower.data, **data}),
        ("curves", "progress"): linear("plane/path_progress", (0, 0.0), (96, 1.0)),
    })
    return doc


def expected_on_circle(time_s):
    """World position and tangent of the circle at angle 2π t / 4 s, through the path object's transform."""
    angle = 2 * np.pi * (time_s * FPS / 96)
    yaw = quat.from_axis_angle([0, 1, 0], PATH_YAW)
    p = quat.rotate_vectors(yaw, CIRCLE_R * np.array([np.cos(angle), 0, np.sin(angle)])) + PATH_LOC
    t = quat.rotate_vectors(yaw, np.array([-np.sin(angle), 0, np.cos(angle)]))
    return p, t


@pytest.mark.parametrize("rotation_mode", ["quaternion", "xyz", "ZXY"])
def test_object_follows_a_circle_through_evaluate(rotation_mode):
    doc = circle_doc(SceneObject("Plane", rotation_mode=rotation_mode, properties={"location": (9.0, 9.0, 9.0)}))
    for time_s in RNG.uniform(0.0, 4.0, 12):
        pose = evaluate(doc, time_s).objects["plane"]
        p, t = expected_on_circle(time_s)
        np.testing.assert_allclose(pose.world_matrix[:3, 3], p, atol=1e-6 * CIRCLE_R)
        np.testing.assert_allclose(pose.world_matrix[:3, :3] @ [0, 0, -1], t, atol=1e-6)
        np.testing.assert_allclose(pose.world_matrix[:3, :3] @ [0, 1, 0], [0, 1, 0], atol=1e-9)


def test_follower_with_a_parent_is_placed_in_world_space():
    doc = circle_doc(SceneObject("Plane", parent="rig"))
    doc.set_object("rig", SceneObject("Rig", properties={"location": (-4.0, 1.0, 2.0),
                                                          "rotation_euler": (0.3, -0.8, 0.2),
                                                          "scale": (2.0, 2.0, 2.0)}))
    doc.set_rotation_track("plane_rot", RotationTrack.from_keys("plane/rotation_quaternion",
                                                                [("a", 0.0, (0.0, 1.0, 0.0, 0.0), "slerp")]))
    for time_s in (0.3, 1.7, 3.2):
        pose = evaluate(doc, time_s).objects["plane"]
        p, t = expected_on_circle(time_s)
        np.testing.assert_allclose(pose.world_matrix[:3, 3], p, atol=1e-6 * CIRCLE_R)
        rotation = pose.world_matrix[:3, :3] / 2.0  # the parent's uniform scale
        np.testing.assert_allclose(rotation @ [0, 0, -1], t, atol=1e-6)


def test_quaternion_follower_overrides_its_rotation_track():
    doc = circle_doc(SceneObject("Plane", rotation_mode="quaternion"))
    doc.set_rotation_track("plane_rot", RotationTrack.from_keys("plane/rotation_quaternion",
                                                                [("a", 0.0, (0.0, 1.0, 0.0, 0.0), "slerp")]))
    pose = evaluate(doc, 1.0).objects["plane"]
    np.testing.assert_allclose(pose.world_matrix[:3, :3] @ [0, 0, -1], expected_on_circle(1.0)[1], atol=1e-6)


def test_without_orient_to_path_only_the_location_changes():
    doc = circle_doc(SceneObject("Plane", properties={"rotation_euler": (0.1, 0.2, 0.3)}), orient_to_path=False)
    pose = evaluate(doc, 1.0).objects["plane"]
    np.testing.assert_allclose(pose.values["rotation_euler"], (0.1, 0.2, 0.3))
    np.testing.assert_allclose(pose.world_matrix[:3, 3], expected_on_circle(1.0)[0], atol=1e-6 * CIRCLE_R)


def test_follower_moves_with_an_animated_path_and_paths_chain():
    doc = circle_doc(SceneObject("Plane"))
    doc.set_curve("slide", linear("circle/location[0]", (0, PATH_LOC[0]), (96, PATH_LOC[0] + 10.0)))
    # a second path carried by the plane, and a ball following it
    doc.apply_patch({
        ("objects", "leash"): SceneObject("Leash", kind="path", parent="plane",
                                          data={"path": {"points": [[0, 0, 0], [0, 2, 0]], "kind": "polyline"}}),
        ("objects", "ball"): SceneObject("Ball", data={"follow_path": {"path": "leash", "orient_to_path": False}}),
        ("curves", "ball_progress"): linear("ball/path_progress", (0, 0.25), (96, 0.25)),
    })
    time_s = 2.0
    pose = evaluate(doc, time_s)
    p, _ = expected_on_circle(time_s)
    shift = np.array([10.0 * time_s * FPS / 96, 0.0, 0.0])
    np.testing.assert_allclose(pose.objects["plane"].world_matrix[:3, 3], p + shift, atol=1e-6 * CIRCLE_R)
    plane_up = pose.objects["plane"].world_matrix[:3, 1]
    np.testing.assert_allclose(pose.objects["ball"].world_matrix[:3, 3], p + shift + 0.5 * plane_up, atol=1e-6)


def test_open_paths_clamp_progress_and_invalid_bindings_are_skipped_and_reported():
    doc = Document(fps=FPS)
    doc.apply_patch({
        ("objects", "line"): SceneObject("Line", kind="path", data={"path": {"points": [[0, 0, 0], [4, 0, 0]],
                                                                              "kind": "catmull_rom"}}),
        ("objects", "a"): SceneObject("A", data={"follow_path": {"path": "line"}}),
        ("objects", "lost"): SceneObject("Lost", properties={"location": (1, 2, 3)},
                                         data={"follow_path": {"path": "nowhere"}}),
        ("objects", "typo"): SceneObject("Typo", data={"follow_path": {"path": "line", "bank_angle": 1.0}}),
        ("objects", "self"): SceneObject("Self", kind="path", data={"follow_path": {"path": "self"},
                                                                     "path": {"points": [[0, 0, 0], [1, 0, 0]]}}),
        ("curves", "p"): linear("a/path_progress", (0, -0.5), (24, 1.5), extrapolation_after="linear"),
    })
    np.testing.assert_allclose(evaluate(doc, 0.0).objects["a"].location, [0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(evaluate(doc, 0.5).objects["a"].location, [2, 0, 0], atol=1e-9)
    np.testing.assert_allclose(evaluate(doc, 3.0).objects["a"].location, [4, 0, 0], atol=1e-12)
    np.testing.assert_allclose(evaluate(doc, 0.5).objects["lost"].location, [1, 2, 3])
    problems = {p[0]: p[2] for p in follow_path_problems(doc)}
    assert set(problems) == {"objects.lost.data.follow_path", "objects.typo.data.follow_path",
                             "objects.self.data.follow_path"}
    assert "'nowhere'" in problems["objects.lost.data.follow_path"]
    assert "bank_angle" in problems["objects.typo.data.follow_path"]
    assert "itself" in problems["objects.self.data.follow_path"]


def test_linear_location_keys_give_the_linear_path_formula():
    # Without a path object a linear path is per-axis linear keys: x = x0 + (t − t0)/(t1 − t0)·(x1 − x0).
    doc = Document(fps=FPS)
    doc.set_object("ball", SceneObject("Ball"))
    t0, t1 = 0.5, 3.25
    x0, x1 = np.array([-3.0, 0.5, 2.0]), np.array([4.0, 2.5, -1.0])
    for axis in range(3):
        doc.set_curve(f"c{axis}", Curve.from_keys(f"ball/location[{axis}]", [
            Key("a", t0, x0[axis], interp="linear"), Key("b", t1, x1[axis], interp="linear")]))
    for t in RNG.uniform(t0, t1, 20):
        expected = x0 + (t - t0) / (t1 - t0) * (x1 - x0)
        np.testing.assert_allclose(evaluate(doc, t).objects["ball"].world_matrix[:3, 3], expected, atol=1e-12)


def test_evaluate_alone_gives_path_progress_and_follow_path_evaluation():
    # A fresh interpreter that imports only the evaluator (and the model): the registry the
    # evaluator runs lists the follow-path modifier, and a following object is placed on its path.
    code = ("from animeditor.core.evaluate import evaluate\n"
            "from animeditor.core.document import Document\n"
            "from animeditor.core.scene_object import SceneObject\n"
            "from animeditor.core.properties import property_spec\n"
            "import sys\n"
            "assert 'animeditor.core.paths.follow_path' in sys.modules\n"
            "from animeditor.core.pose_modifiers import BUILTIN_POSE_MODIFIERS, pose_modifiers\n"
            "assert [m.__name__ for m in BUILTIN_POSE_MODIFIERS] == ['apply_follow_paths']\n"
            "assert pose_modifiers()[:1] == BUILTIN_POSE_MODIFIERS\n"
            "assert property_spec('path_progress').default == (0.0,)\n"
            "assert 'path_progress' in SceneObject('x', kind='camera').animatable()\n"
            "doc = Document()\n"
            "doc.set_object('p', SceneObject('P', kind='path', data={'path': {'kind': 'polyline', "
            "'points': [[0, 0, 0], [10, 0, 0]]}}))\n"
            "doc.set_object('o', SceneObject('O', properties={'path_progress': (0.25,)}, "
            "data={'follow_path': {'path': 'p'}}))\n"
            "x = evaluate(doc, 0.0).objects['o'].world_matrix[:3, 3]\n"
            "assert abs(x[0] - 2.5) < 1e-9 and abs(x[1]) < 1e-9 and abs(x[2]) < 1e-9, x\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
