"""UV matrices against products of elementary matrices, points with known images, and wrap modes."""

import math

import numpy as np
import pytest

from animeditor.core.texture.uv_transform import transform_uvs, uv_matrices, wrap_uvs


def translate(u, v):
    return np.array([[1.0, 0, u], [0, 1, v], [0, 0, 1]])


def rotate(a):
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


def scale(su, sv):
    return np.diag([su, sv, 1.0])


def test_the_identity_settings_give_the_identity():
    assert uv_matrices((0, 0), (1, 1), 0.0) == pytest.approx(np.eye(3))


def test_the_matrix_is_offset_after_rotation_and_scale_about_the_centre():
    offset, s, angle = (0.3, -0.2), (2.0, 0.5), 0.7
    expected = translate(0.5 + offset[0], 0.5 + offset[1]) @ rotate(angle) @ scale(*s) @ translate(-0.5, -0.5)
    assert uv_matrices(offset, s, angle) == pytest.approx(expected, abs=1e-14)


def test_points_with_known_images():
    # A quarter turn counter-clockwise about the centre takes the right edge's middle to the top's.
    assert transform_uvs(uv_matrices((0, 0), (1, 1), math.pi / 2), [[1.0, 0.5]]) == pytest.approx(np.array([[0.5, 1.0]]))
    # Scale 2 about the centre: the corners go twice as far from it.
    assert transform_uvs(uv_matrices((0, 0), (2, 2), 0.0), [[0, 0], [1, 1]]) == pytest.approx(np.array([[-0.5, -0.5], [1.5, 1.5]]))
    # The offset just adds, whatever the rest.
    m = uv_matrices((0.25, 0.5), (3, 1), 1.1)
    base = uv_matrices((0, 0), (3, 1), 1.1)
    uv = np.array([[0.1, 0.9], [0.7, 0.2]])
    assert transform_uvs(m, uv) == pytest.approx(transform_uvs(base, uv) + [0.25, 0.5])
    # The centre stays put under rotation and scale.
    assert transform_uvs(base, [[0.5, 0.5]]) == pytest.approx(np.array([[0.5, 0.5]]))


def test_many_objects_at_once_match_one_at_a_time():
    rng = np.random.default_rng(3)
    offset, s, angle = rng.normal(size=(50, 2)), rng.uniform(0.1, 3, (50, 2)), rng.uniform(-4, 4, 50)
    together = uv_matrices(offset, s, angle)
    assert together.shape == (50, 3, 3)
    for i in range(50):
        assert together[i] == pytest.approx(uv_matrices(offset[i], s[i], angle[i]), abs=1e-13)


def test_wrap_modes():
    st = np.array([-1.25, -0.25, 0.0, 0.25, 0.99, 1.25, 1.75, 2.5])
    assert wrap_uvs(st, "repeat") == pytest.approx([0.75, 0.75, 0.0, 0.25, 0.99, 0.25, 0.75, 0.5])
    assert wrap_uvs(st, "clamp") == pytest.approx([0.0, 0.0, 0.0, 0.25, 0.99, 1.0, 1.0, 1.0])
    # Mirror: every other copy runs backwards, so the image meets itself edge to edge.
    assert wrap_uvs(st, "mirror") == pytest.approx([0.75, 0.25, 0.0, 0.25, 0.99, 0.75, 0.25, 0.5])
    with pytest.raises(ValueError, match="repeat, clamp, mirror; got 'tile'"):
        wrap_uvs(st, "tile")


def test_bad_shapes_are_refused():
    with pytest.raises(ValueError, match="last axis of 2"):
        uv_matrices((0, 0, 0), (1, 1), 0.0)
