"""Frame export: PNG folders read back exactly; GIF and MP4 read back with their frame counts and colours."""

import subprocess

import numpy as np
import pytest
from PIL import Image

from animeditor.io.media.image_export import ExportError, write_frames


def frames(n=5, h=24, w=32, channels=4):
    """Distinct frames: a solid colour per frame plus a moving white square (so no two are alike)."""
    out = []
    for i in range(n):
        frame = np.zeros((h, w, channels), np.uint8)
        frame[..., 0] = 40 * i
        frame[..., 1] = 200 - 30 * i
        frame[..., 2] = 90
        if channels == 4:
            frame[..., 3] = 255 - i
        frame[2:8, 2 + 4 * i:8 + 4 * i, :3] = 255
        out.append(frame)
    return out


def test_png_folder_numbers_files_and_keeps_pixels_exactly(tmp_path):
    source = frames()
    seen = []
    count = write_frames(iter(source), tmp_path / "out", fps=24, first_frame=10, on_frame=seen.append)
    assert count == 5 and seen == [0, 1, 2, 3, 4]
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert names == [f"frame_{i:04d}.png" for i in range(10, 15)]
    for i, frame in enumerate(source):
        with Image.open(tmp_path / "out" / f"frame_{10 + i:04d}.png") as image:
            assert np.array_equal(np.asarray(image), frame)


def test_png_numbering_starts_at_one_by_default(tmp_path):
    write_frames(frames(2, channels=3), tmp_path / "seq", fps=12)
    assert sorted(p.name for p in (tmp_path / "seq").iterdir()) == ["frame_0001.png", "frame_0002.png"]


def test_gif_has_every_frame_and_the_frame_duration(tmp_path):
    path = tmp_path / "anim.gif"
    assert write_frames(frames(), path, fps=20) == 5
    with Image.open(path) as gif:
        assert gif.n_frames == 5
        assert gif.info["duration"] == pytest.approx(50, abs=10)   # GIF stores centiseconds
        gif.seek(3)
        rgb = np.asarray(gif.convert("RGB"))
    np.testing.assert_allclose(rgb[20, 20], [120, 110, 90], atol=12)   # palette quantisation


def _decode_mp4(path, w, h):
    """All frames via the ffmpeg binary imageio uses: an independent decoder, (n, h, w, 3) uint8."""
    import imageio_ffmpeg

    raw = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-v", "error", "-i", str(path), "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
        capture_output=True, check=True,
    ).stdout
    return np.frombuffer(raw, np.uint8).reshape(-1, h, w, 3)


def test_mp4_has_every_frame_at_the_given_rate(tmp_path):
    import imageio_ffmpeg

    path = tmp_path / "anim.mp4"
    assert write_frames(frames(6), path, fps=24) == 6
    n, seconds = imageio_ffmpeg.count_frames_and_secs(str(path))
    assert n == 6 and seconds == pytest.approx(6 / 24, abs=0.05)
    decoded = _decode_mp4(path, 32, 24)
    assert len(decoded) == 6
    np.testing.assert_allclose(decoded[4, 20, 20], [160, 80, 90], atol=12)   # lossy H.264


def test_mp4_pads_odd_sizes_to_even(tmp_path):
    path = tmp_path / "odd.mp4"
    write_frames(frames(3, h=23, w=31, channels=3), path, fps=10)
    decoded = _decode_mp4(path, 32, 24)
    assert len(decoded) == 3


@pytest.mark.parametrize("name", ["anim.avi", "anim.webm", "frames.jpeg"])
def test_other_extensions_are_refused(tmp_path, name):
    with pytest.raises(ExportError, match=r"expected a folder \(for PNG frames\), a \.gif or an \.mp4"):
        write_frames(frames(1), tmp_path / name, fps=24)


@pytest.mark.parametrize("name", ["seq", "a.gif", "a.mp4"])
def test_bad_frames_are_refused(tmp_path, name):
    with pytest.raises(ExportError, match=r"frame 0: expected an \(h, w, 3\|4\) uint8 image; got shape \(4, 4\)"):
        write_frames([np.zeros((4, 4), np.uint8)], tmp_path / name, fps=24)
    with pytest.raises(ExportError, match="frame 1: size 8x6 differs from the first frame's 32x24"):
        write_frames([frames(1)[0], np.zeros((6, 8, 4), np.uint8)], tmp_path / name, fps=24)
    with pytest.raises(ExportError, match="no frames to write"):
        write_frames([], tmp_path / name, fps=24)
    with pytest.raises(ExportError, match="fps must be a positive number; got 0"):
        write_frames(frames(1), tmp_path / name, fps=0)
