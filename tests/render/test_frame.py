"""RenderFrame values: validation, read-only arrays, cache keys, grid and axes geometry."""

import numpy as np
import pytest

from animeditor.core.mesh.primitives import cube
from animeditor.render.camera import Camera
from animeditor.render.frame import LineDraw, MeshDraw, PointDraw, RenderFrame, axes_lines, grid_lines


def test_mesh_draw_cache_key_is_the_mesh_uid_unless_a_key_is_given():
    mesh = cube()
    assert MeshDraw("a", mesh).cache_key == mesh.uid
    assert MeshDraw("a", mesh, mesh_key="face").cache_key == "face"
    assert MeshDraw("a", mesh).cache_key != MeshDraw("b", cube()).cache_key


def test_mesh_draw_copies_and_freezes_the_world_matrix():
    matrix = np.eye(4)
    draw = MeshDraw("a", cube(), matrix)
    matrix[0, 3] = 5
    assert draw.world_matrix[0, 3] == 0 and not draw.world_matrix.flags.writeable


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: MeshDraw("a", cube(), np.eye(3)), r"MeshDraw 'a' world_matrix must have shape \(4, 4\)"),
        (lambda: MeshDraw("a", cube(), color=(1, 0, 0)), r"MeshDraw 'a' color must be 4 numbers in \[0, 1\]"),
        (lambda: MeshDraw("a", "cube"), "mesh must be a Mesh; got str"),
        (lambda: LineDraw(np.zeros((3, 3)), np.zeros((3, 4))), "mode 'lines' needs an even number of points; got 3"),
        (lambda: LineDraw(np.zeros((2, 3)), np.zeros((3, 4))), "2 positions but 3 colors"),
        (lambda: LineDraw(np.zeros((2, 3)), np.zeros((2, 4)), "loop"), "mode must be 'lines' or 'line_strip'"),
        (lambda: PointDraw(np.zeros((2, 2)), np.zeros((2, 4))), r"PointDraw positions must have shape \(n, 3\)"),
        (lambda: PointDraw(np.zeros((1, 3)), np.zeros((1, 4)), size_px=0), "size_px must be > 0"),
        (lambda: RenderFrame(Camera(), meshes=(1,)), "RenderFrame.meshes must hold MeshDraw; got int"),
        (lambda: RenderFrame(Camera(), background=(0, 0, 2, 1)), "background must be 4 numbers"),
    ],
)
def test_invalid_draws_are_rejected(make, message):
    with pytest.raises((ValueError, TypeError), match=message):
        make()


def test_line_arrays_become_read_only_float32():
    line = LineDraw(np.zeros((2, 3)), np.ones((2, 4)), "line_strip", 2.0)
    assert line.positions.dtype == np.float32 and line.colors.dtype == np.float32
    assert not line.positions.flags.writeable


def test_frame_lists_become_tuples():
    frame = RenderFrame(Camera(), meshes=[MeshDraw("a", cube())])
    assert isinstance(frame.meshes, tuple) and len(frame.meshes) == 1


def test_grid_lines_cover_the_square_in_xz_with_one_line_per_step():
    grid = grid_lines(size=4.0, step=1.0)
    assert grid.mode == "lines"
    p = grid.positions
    assert np.all(p[:, 1] == 0)
    assert p[:, 0].min() == -2 and p[:, 0].max() == 2 and p[:, 2].min() == -2 and p[:, 2].max() == 2
    segments = p.reshape(-1, 2, 3)
    along_x = segments[segments[:, 0, 2] == segments[:, 1, 2]]
    along_z = segments[segments[:, 0, 0] == segments[:, 1, 0]]
    assert sorted(along_x[:, 0, 2].tolist()) == [-2, -1, 0, 1, 2]
    assert sorted(along_z[:, 0, 0].tolist()) == [-2, -1, 0, 1, 2]
    assert len(segments) == 10


def test_grid_major_lines_are_brighter():
    grid = grid_lines(size=40.0, step=1.0, major_every=10)
    segments = grid.positions.reshape(-1, 2, 3)
    brightness = grid.colors.reshape(-1, 2, 4)[:, 0, 0]
    along_x = segments[:, 0, 2] == segments[:, 1, 2]
    offsets = segments[along_x, 0, 2]
    major = np.isin(offsets, [-20, -10, 0, 10, 20])
    assert brightness[along_x][major].min() > brightness[along_x][~major].max()


def test_axes_lines_are_red_x_green_y_blue_z():
    axes = axes_lines(2.0)
    segments = axes.positions.reshape(3, 2, 3)
    colors = axes.colors.reshape(3, 2, 4)[:, 0, :3]
    for axis in range(3):
        np.testing.assert_allclose(segments[axis, 0], 0)
        assert segments[axis, 1, axis] == 2.0 and np.count_nonzero(segments[axis, 1]) == 1
        assert np.argmax(colors[axis]) == axis


def test_grid_rejects_absurd_line_counts():
    with pytest.raises(ValueError, match="would need"):
        grid_lines(size=1e6, step=1e-3)
