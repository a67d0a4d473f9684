"""Camera against independent constructions: scipy rotations for the view, glFrustum/glOrtho closed forms."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from animeditor.render.camera import PITCH_LIMIT_RAD, Camera

angles = st.floats(-3.0, 3.0)
pitches = st.floats(-1.5, 1.5)
distances = st.floats(0.1, 100.0)
fovs = st.floats(0.2, 2.5)
targets = st.tuples(*[st.floats(-50, 50)] * 3)


def project(camera: Camera, point, aspect: float) -> np.ndarray:
    clip = camera.projection_matrix(aspect) @ camera.view_matrix() @ np.r_[point, 1.0]
    return clip[:3] / clip[3]


@given(targets, distances, angles, pitches, fovs, st.floats(0.3, 3.0))
def test_target_projects_to_the_viewport_centre(target, distance, yaw, pitch, fov, aspect):
    camera = Camera(target, distance, yaw, pitch, fov)
    ndc = project(camera, target, aspect)
    np.testing.assert_allclose(ndc[:2], 0.0, atol=1e-6)
    assert -1 < ndc[2] < 1


@given(targets, distances, angles, st.floats(-1.5, 1.5))
def test_view_matrix_is_the_inverse_of_the_scipy_camera_pose(target, distance, yaw, pitch):
    camera = Camera(target, distance, yaw, pitch)
    # Independent construction: turn by yaw about +Y, then tilt down by pitch about the camera's X.
    rotation = Rotation.from_euler("YX", [yaw, -pitch]).as_matrix()
    eye = np.array(target) + rotation @ [0.0, 0.0, distance]
    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = rotation, eye
    np.testing.assert_allclose(camera.view_matrix(), np.linalg.inv(pose), atol=1e-8 * max(1.0, distance + 50))
    np.testing.assert_allclose(camera.eye(), eye, atol=1e-9 * (distance + 50))


def test_yaw_zero_pitch_zero_looks_down_minus_z_from_plus_z():
    camera = Camera((0, 0, 0), 5.0, 0.0, 0.0)
    np.testing.assert_allclose(camera.eye(), [0, 0, 5], atol=1e-12)
    np.testing.assert_allclose(camera.view_matrix()[:3, :3], np.eye(3), atol=1e-12)
    assert Camera((0, 0, 0), 5.0, 0.0, 0.5).eye()[1] > 0, "positive pitch looks down from above"


def test_perspective_matches_glfrustum_closed_form():
    fov, aspect = math.radians(60), 1.6
    camera = Camera((0, 0, 0), 4.0, 0.0, 0.0, fov)
    n, f = camera.near, camera.far
    point_view = np.array([0.7, -0.3, -2.0])     # in front of the eye
    clip = camera.projection_matrix(aspect) @ np.r_[point_view, 1.0]
    ndc = clip[:3] / clip[3]
    t = math.tan(fov / 2)
    assert ndc[0] == pytest.approx(0.7 / (2.0 * t * aspect))
    assert ndc[1] == pytest.approx(-0.3 / (2.0 * t))
    # Depth: the near plane maps to -1, the far plane to +1 (OpenGL).
    for depth, expected in ((n, -1.0), (f, 1.0)):
        clip = camera.projection_matrix(aspect) @ np.array([0.0, 0.0, -depth, 1.0])
        assert clip[2] / clip[3] == pytest.approx(expected)
    assert 0 < n < camera.distance < f


def test_orthographic_matches_glortho_closed_form():
    camera = Camera((0, 0, 0), 4.0, ortho=True, ortho_height=6.0)
    aspect = 2.0
    projection = camera.projection_matrix(aspect)
    assert (projection @ [6.0, 3.0, -1.0, 1.0])[:2] == pytest.approx([1.0, 1.0])
    assert projection[3].tolist() == [0, 0, 0, 1]
    clip = projection @ np.array([0.0, 0.0, -camera.near, 1.0])
    assert clip[2] == pytest.approx(-1.0)


@given(targets, distances, angles, pitches, fovs, st.booleans())
def test_ray_from_centre_pixel_passes_through_target(target, distance, yaw, pitch, fov, ortho):
    camera = Camera(target, distance, yaw, pitch, fov, ortho=ortho, ortho_height=distance)
    origin, direction = camera.ray_from_pixel(320, 180, 640, 360)
    assert np.linalg.norm(direction) == pytest.approx(1.0)
    to_target = np.array(target) - origin
    miss = np.linalg.norm(to_target - direction * (to_target @ direction))
    assert miss < 1e-6 * max(1.0, distance)
    assert to_target @ direction > 0, "the target is in front of the ray's origin"


@pytest.mark.parametrize("ortho", [False, True])
@pytest.mark.parametrize(("x", "y", "ndc"), [(0, 0, (-1, 1)), (640, 360, (1, -1)), (160, 270, (-0.5, -0.5))])
def test_ray_from_pixel_projects_back_onto_that_pixel(ortho, x, y, ndc):
    camera = Camera((1, 2, 3), 7.0, 0.4, 0.3, ortho=ortho)
    origin, direction = camera.ray_from_pixel(x, y, 640, 360)
    point = origin + direction * camera.distance
    np.testing.assert_allclose(project(camera, point, 640 / 360)[:2], ndc, atol=1e-9)


@given(st.tuples(*[st.floats(-20, 20)] * 3), st.tuples(*[st.floats(0.0, 30)] * 3), angles, pitches, fovs,
       st.floats(0.25, 4.0), st.booleans())
def test_frame_bounds_puts_every_corner_inside_ndc(corner, size, yaw, pitch, fov, aspect, ortho):
    bmin = np.array(corner)
    bmax = bmin + size
    camera = Camera((100, -40, 7), 3.0, yaw, pitch, fov, ortho=ortho).frame_bounds(bmin, bmax, aspect)
    ndc = np.array([project(camera, c, aspect) for c in itertools.product(*zip(bmin, bmax))])
    assert np.all(np.abs(ndc) <= 1.0), ndc


@given(angles, pitches, fovs, st.floats(0.25, 4.0), st.floats(0.01, 50.0), st.booleans())
def test_frame_bounds_fills_the_view_with_a_cube(yaw, pitch, fov, aspect, size, ortho):
    # Framed, not lost in the distance: a cube seen from any side fills a good part of the narrower axis.
    camera = Camera((0, 0, 0), 1.0, yaw, pitch, fov, ortho=ortho).frame_bounds((0, 0, 0), (size,) * 3, aspect)
    ndc = np.array([project(camera, c, aspect) for c in itertools.product((0, size), repeat=3)])
    assert np.abs(ndc[:, :2]).max() > 0.3


def test_orbit_clamps_pitch_short_of_the_poles():
    camera = Camera((0, 0, 0), 5.0).orbit(0.2, 10.0)
    assert camera.pitch_rad == pytest.approx(PITCH_LIMIT_RAD) and PITCH_LIMIT_RAD < math.pi / 2
    assert camera.yaw_rad == pytest.approx(0.2)
    assert np.all(np.isfinite(camera.view_matrix()))
    assert camera.orbit(0.0, -20.0).pitch_rad == pytest.approx(-PITCH_LIMIT_RAD)


@pytest.mark.parametrize("ortho", [False, True])
def test_pan_keeps_the_grabbed_point_under_the_cursor(ortho):
    w, h = 800, 600
    camera = Camera((1, 0, -2), 6.0, 0.7, 0.4, ortho=ortho)
    moved = camera.pan(40, -25, h)   # drag right and up (screen y grows downward)
    ndc = project(moved, camera.target, w / h)
    pixel = ((ndc[0] + 1) / 2 * w, (1 - ndc[1]) / 2 * h)
    assert pixel == pytest.approx((w / 2 + 40, h / 2 - 25))
    assert moved.distance == camera.distance and moved.yaw_rad == camera.yaw_rad


def test_dolly_scales_distance_and_ortho_height():
    camera = Camera((0, 0, 0), 8.0, ortho_height=4.0).dolly(0.5)
    assert camera.distance == 4.0 and camera.ortho_height == 2.0
    with pytest.raises(ValueError, match="dolly factor must be > 0; got 0"):
        camera.dolly(0)


def test_from_look_at_reproduces_the_eye():
    eye, target = np.array([3.0, 4.0, -2.0]), np.array([1.0, 0.5, 0.0])
    camera = Camera.from_look_at(eye, target, math.radians(50))
    np.testing.assert_allclose(camera.eye(), eye, atol=1e-12)
    np.testing.assert_allclose(camera.target, target)
    np.testing.assert_allclose(project(camera, target, 1.0)[:2], 0, atol=1e-12)
    assert camera.fov_y_rad == pytest.approx(math.radians(50))


def test_from_look_at_straight_down_clamps_pitch():
    camera = Camera.from_look_at((0, 10, 0), (0, 0, 0))
    assert camera.pitch_rad == pytest.approx(PITCH_LIMIT_RAD)
    assert np.all(np.isfinite(camera.view_matrix()))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(distance=0.0), "camera distance must be > 0"),
        (dict(fov_y_rad=math.pi), r"camera fov_y_rad must be in \(0, pi\)"),
        (dict(target=(0, 0)), "camera target must be 3 finite numbers"),
        (dict(ortho_height=-1.0), "camera ortho_height must be > 0"),
    ],
)
def test_invalid_cameras_are_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Camera(**kwargs)


def test_cameras_compare_by_value_and_are_immutable():
    assert Camera((1, 2, 3), 4.0) == Camera(np.array([1.0, 2.0, 3.0]), 4.0)
    assert Camera((1, 2, 3), 4.0) != Camera((1, 2, 3), 5.0)
    camera = Camera()
    with pytest.raises(ValueError):
        camera.target[0] = 1.0
