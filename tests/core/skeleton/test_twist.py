"""The twisted arm: linear blending collapses the joint (candy wrapper), dual quaternions do not; the cylinder."""

import math

import numpy as np
import pytest

from animeditor.core.mesh.primitives import cylinder, make_primitive, primitive_parameters
from animeditor.core.skeleton.auto_weights import automatic_weights
from animeditor.core.skeleton.twist import (
    arm_bones, arm_rest, cross_section_radius, twist_comparison, twisted_arm, twisted_arm_mesh,
)
from tests.core.test_primitives import assert_closed_and_consistently_wound, signed_volume


def test_half_turn_collapses_linear_and_keeps_dual_quaternion():
    r = 0.25
    radii = twist_comparison(math.pi)
    assert radii["rest"] == pytest.approx(r, abs=1e-12)
    assert radii["linear"] < 0.2 * r
    assert radii["dual_quaternion"] > 0.9 * r


@pytest.mark.parametrize("angle", [0.3, math.pi / 2, 2.0, math.pi])
def test_joint_ring_radius_follows_the_closed_forms(angle):
    # The joint ring is shared 50/50: LBS averages v and R v (radius r |cos(θ/2)|), DQS turns it by θ/2.
    radii = twist_comparison(angle, radius=0.4, length=3.0)
    assert radii["linear"] == pytest.approx(0.4 * abs(math.cos(angle / 2)), abs=1e-12)
    assert radii["dual_quaternion"] == pytest.approx(0.4, abs=1e-12)


def test_joint_ring_weights_are_half_and_half():
    rest = arm_rest()
    heads, tails = arm_bones()
    j, w = automatic_weights(rest.positions, heads, tails)
    ring = np.isclose(rest.positions[:, 1], 1.0)
    np.testing.assert_allclose(w[ring, :2], 0.5, atol=1e-12)


def test_no_twist_is_the_rest_pose_and_the_twist_keeps_heights():
    rest = arm_rest().positions
    for method in ("linear", "dual_quaternion"):
        np.testing.assert_allclose(twisted_arm(method, 0.0), rest, atol=1e-12)
        twisted = twisted_arm_mesh(method, 1.0)
        np.testing.assert_allclose(twisted.positions[:, 1], rest[:, 1], atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(twisted.normals, axis=1), 1.0, atol=1e-12)
    # Near the tip the lower bone dominates: the tip ring turns most of the way with it.
    tip = twisted_arm("dual_quaternion", 1.0)
    ring = np.flatnonzero(np.isclose(rest[:, 1], 2.0) & (np.hypot(rest[:, 0], rest[:, 2]) > 0))[0]
    turned = math.atan2(-tip[ring, 2], tip[ring, 0]) - math.atan2(-rest[ring, 2], rest[ring, 0])
    assert 0.8 < turned < 1.0


def test_cross_section_radius_picks_the_nearest_ring():
    rest = arm_rest(radius=0.3, length=2.0, rings=4).positions      # rings at y = 0, 0.5, 1, 1.5, 2
    assert cross_section_radius(rest, 0.9) == pytest.approx(0.3)
    squeezed = rest * [0.5, 1.0, 0.5]
    assert cross_section_radius(squeezed, 1.2) == pytest.approx(0.15)
    with pytest.raises(ValueError):
        twisted_arm("spline", 1.0)


def test_cylinder_has_its_rings_caps_and_volume():
    r, depth, sides, rings = 0.7, 3.0, 24, 6
    mesh = cylinder(r, depth, sides, rings)
    assert mesh.vertex_count == (rings + 1) * (sides + 1) + 2 * (sides + 1)
    assert mesh.face_count == 2 * rings * sides + 2 * sides
    side = np.hypot(mesh.positions[:, 0], mesh.positions[:, 2]) > r - 1e-9
    heights = np.unique(np.round(mesh.positions[side, 1], 12))
    np.testing.assert_allclose(heights, np.linspace(-depth / 2, depth / 2, rings + 1), atol=1e-12)
    assert_closed_and_consistently_wound(mesh)
    polygon_area = 0.5 * sides * r * r * math.sin(2 * math.pi / sides)
    assert signed_volume(mesh) == pytest.approx(polygon_area * depth, rel=1e-12)
    bmin, bmax = mesh.bounds()
    np.testing.assert_allclose([bmin[1], bmax[1]], [-depth / 2, depth / 2])


def test_cylinder_is_a_registered_primitive():
    assert primitive_parameters("cylinder") == ("radius", "depth", "sides", "rings")
    assert make_primitive("cylinder", rings=3).vertex_count == 4 * 33 + 2 * 33
    with pytest.raises(ValueError, match="cylinder rings"):
        cylinder(rings=0)
