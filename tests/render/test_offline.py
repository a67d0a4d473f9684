"""Offline rendering: scene cameras (their matrices against closed forms), frames through a camera
object, and the frame loop writing PNGs, GIFs and MP4s (read back with Pillow / imageio)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.rotation.euler import quat_from_euler
from animeditor.core.scene_object import SceneObject
from animeditor.render.offline import ObjectCamera, find_camera, frame_numbers, render_frames, render_to_file


def _stage(camera_moves: bool = False) -> Document:
    """A red cube at the origin; a camera 6 m away on +Z looking at it (−Z), optionally sliding sideways."""
    doc = Document(fps=24.0, frame_start=0, frame_end=4)
    doc.apply_patch({
        ("objects", "cube"): SceneObject("Cube", kind="mesh", properties={"color": (1.0, 0.0, 0.0, 1.0)},
                                         data={"mesh": {"primitive": "cube", "size": 1.0}}),
        ("objects", "cam"): SceneObject("Eye", kind="camera", properties={"location": (0.0, 0.0, 6.0)},
                                        data={"camera": {"fov_y_rad": math.radians(40.0)}}),
    })
    if camera_moves:
        doc.apply_patch({("curves", "x"): Curve.from_keys("cam/location[0]", [Key("a", 0.0, 0.0, interp="linear"),
                                                                             Key("b", 4 / 24, 3.0)])})
    return doc


def test_object_camera_view_is_the_inverse_of_its_unscaled_world_matrix():
    q = quat_from_euler([0.3, -0.7, 0.2], "xyz")
    from animeditor.core.rotation.matrix import compose_trs

    world = compose_trs([1.0, 2.0, 3.0], q, [2.0, 2.0, 2.0])
    camera = ObjectCamera(world=world, fov_y_rad=1.0, near_m=0.5, far_m=50.0)
    unscaled = compose_trs([1.0, 2.0, 3.0], q, [1.0, 1.0, 1.0])
    np.testing.assert_allclose(camera.view_matrix() @ unscaled, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(camera.forward(), -unscaled[:3, 2], atol=1e-12)
    # A point 10 m ahead projects to the image centre; near and far are the camera's own.
    ahead = unscaled @ np.array([0.0, 0.0, -10.0, 1.0])
    clip = camera.projection_matrix(1.5) @ camera.view_matrix() @ ahead
    np.testing.assert_allclose(clip[:2] / clip[3], [0.0, 0.0], atol=1e-12)
    assert (camera.near, camera.far) == (0.5, 50.0)
    assert camera != ObjectCamera(world=np.eye(4), fov_y_rad=1.0, near_m=0.5, far_m=50.0)


def test_camera_lookup_and_frame_spans_say_what_exists():
    doc = _stage()
    assert find_camera(doc, "Eye") == "cam" and find_camera(doc, "cam") == "cam"
    with pytest.raises(ValueError, match=r"no camera object 'cube'; the project's cameras: 'cam' \(Eye\)"):
        find_camera(doc, "cube")
    assert frame_numbers(doc, None) == [0, 1, 2, 3, 4] and frame_numbers(doc, (2, 3)) == [2, 3]
    with pytest.raises(ValueError):
        frame_numbers(doc, (3, 2))


@pytest.mark.gl
def test_the_scene_camera_sees_the_cube_in_the_middle_and_follows_its_animation():
    images = list(render_frames(_stage(camera_moves=True), [0, 4], 64, 48, "cam"))
    first, last = images
    assert first.shape == (48, 64, 4)
    red = lambda img, y, x: img[y, x, 0] > 120 and img[y, x, 1] < 80  # noqa: E731
    assert red(first, 24, 32) and not red(first, 2, 2)
    # 3 m to the right the cube has left the middle of the picture (it is seen off to the left).
    assert not red(last, 24, 32)
    columns = np.flatnonzero(np.any((last[:, :, 0] > 120) & (last[:, :, 1] < 80), axis=0))
    assert columns.size and columns.max() < 32


@pytest.mark.gl
@pytest.mark.parametrize("suffix", ["", ".gif", ".mp4"])
def test_render_to_file_writes_every_frame(tmp_path, suffix):
    out = tmp_path / f"clip{suffix}"
    seen = []
    # The camera moves, so no two frames are alike (a GIF writer merges repeated frames).
    assert render_to_file(_stage(camera_moves=True), out, [1, 2, 3], 32, 24, "cam", on_frame=seen.append) == 3
    assert seen == [0, 1, 2]
    if suffix == "":
        from PIL import Image

        assert sorted(p.name for p in out.iterdir()) == ["frame_0001.png", "frame_0002.png", "frame_0003.png"]
        with Image.open(out / "frame_0002.png") as image:
            assert image.size == (32, 24)
    elif suffix == ".gif":
        from PIL import Image

        with Image.open(out) as image:
            assert image.n_frames == 3 and image.size == (32, 24)
    else:
        import imageio_ffmpeg

        assert imageio_ffmpeg.count_frames_and_secs(str(out))[0] == 3


@pytest.mark.gl
def test_cancelling_keeps_the_frames_written_so_far(tmp_path):
    out = tmp_path / "frames"
    written = []
    count = render_to_file(_stage(), out, [0, 1, 2, 3, 4], 32, 24, None, on_frame=written.append,
                           cancel=lambda: len(written) >= 2)
    assert count == 2 and len(list(out.iterdir())) == 2
