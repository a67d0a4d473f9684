"""Billboard axes: spherical ones face the view, cylindrical ones stay upright; settings and corners."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from animeditor.core.texture.billboard import BillboardSettings, billboard_axes, billboard_corners


def camera_frame(yaw, pitch):
    """(forward, up) of a camera orbiting the origin (yaw about +Y, pitch up from the horizon)."""
    forward = -np.array([math.cos(pitch) * math.sin(yaw), math.sin(pitch), math.cos(pitch) * math.cos(yaw)])
    right = np.cross(forward, [0.0, 1.0, 0.0])
    right /= np.linalg.norm(right)
    return forward, np.cross(right, forward)


angles = st.tuples(st.floats(-math.pi, math.pi), st.floats(-1.5, 1.5))


@given(angles)
def test_a_spherical_billboard_faces_the_view_direction(yaw_pitch):
    forward, up = camera_frame(*yaw_pitch)
    right, b_up, normal = billboard_axes(forward, up, "spherical")
    assert np.cross(normal, forward) == pytest.approx(np.zeros(3), abs=1e-12)   # parallel ...
    assert np.dot(normal, forward) == pytest.approx(-1.0)                       # ... and towards the viewer
    assert b_up == pytest.approx(up, abs=1e-12)
    assert np.cross(right, b_up) == pytest.approx(normal, abs=1e-12)


@given(angles)
def test_a_cylindrical_billboard_stays_vertical_and_turns_towards_the_viewer(yaw_pitch):
    forward, up = camera_frame(*yaw_pitch)
    right, b_up, normal = billboard_axes(forward, up, "cylindrical")
    assert b_up == pytest.approx([0.0, 1.0, 0.0])
    assert normal[1] == pytest.approx(0.0, abs=1e-12) and np.linalg.norm(normal) == pytest.approx(1.0)
    horizontal_view = -forward * [1, 0, 1]
    assert np.dot(normal, horizontal_view) == pytest.approx(np.linalg.norm(horizontal_view), rel=1e-9)
    assert np.cross(right, b_up) == pytest.approx(normal, abs=1e-12)


def test_a_cylindrical_billboard_seen_from_straight_above_still_faces_the_camera_side():
    # Looking down, tipped slightly towards -Z: the camera is on the +Z side.
    for tilt in (1e-3, 0.0):
        forward = np.array([0.0, -1.0, -tilt])
        up = np.array([0.0, tilt, -1.0])
        _right, _up, normal = billboard_axes(forward, up, "cylindrical")
        assert normal == pytest.approx([0.0, 0.0, 1.0])


def test_corners_span_the_size_along_the_axes():
    corners = billboard_corners([[1.0, 2.0, 3.0]], [[4.0, 2.0]], [1.0, 0, 0], [0, 1.0, 0])
    assert corners[0] == pytest.approx(np.array([[-1, 1, 3], [3, 1, 3], [-1, 3, 3], [3, 3, 3]]))


def test_settings_are_checked():
    assert BillboardSettings.from_mapping({"mode": "cylindrical", "size": [2, 3]}).size == (2.0, 3.0)
    with pytest.raises(ValueError, match="'mode' must be one of spherical, cylindrical; got 'flat'"):
        BillboardSettings.from_mapping({"mode": "flat"})
    with pytest.raises(ValueError, match=r"'size' must be \[width, height\]"):
        BillboardSettings.from_mapping({"size": [1, -1]})
    with pytest.raises(ValueError, match="spherical, cylindrical; got 'axial'"):
        billboard_axes([0, 0, -1], [0, 1, 0], "axial")
