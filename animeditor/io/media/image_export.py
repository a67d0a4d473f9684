"""Writing rendered frames: a folder of numbered PNGs, an animated GIF or an H.264 MP4.

Frames stream in one at a time (a long render never holds the whole animation in memory except
for GIF, which Pillow assembles on close). imageio and its ffmpeg binary are imported only when a
GIF or MP4 is written.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

VIDEO_SUFFIXES = (".gif", ".mp4")


class ExportError(ValueError):
    """Frames or an output path that cannot be written; the message says what was expected."""


def _check_frame(index: int, frame: np.ndarray, first_shape: tuple | None) -> np.ndarray:
    frame = np.asarray(frame)
    if frame.dtype != np.uint8 or frame.ndim != 3 or frame.shape[2] not in (3, 4):
        raise ExportError(
            f"frame {index}: expected an (h, w, 3|4) uint8 image; got shape {frame.shape} dtype {frame.dtype}"
        )
    if first_shape is not None and frame.shape[:2] != first_shape[:2]:
        raise ExportError(
            f"frame {index}: size {frame.shape[1]}x{frame.shape[0]} differs from the first frame's "
            f"{first_shape[1]}x{first_shape[0]}"
        )
    return frame


def output_kind(out_path: str | Path) -> str:
    """'png' (a folder: a path without a suffix, or an existing directory), 'gif' or 'mp4'."""
    path = Path(out_path)
    if path.is_dir() or path.suffix == "":
        return "png"
    suffix = path.suffix.lower()
    if suffix in VIDEO_SUFFIXES:
        return suffix[1:]
    raise ExportError(
        f"cannot export to {str(path)!r}: expected a folder (for PNG frames), a .gif or an .mp4; got {suffix!r}"
    )


def write_frames(
    frames_iter: Iterable[np.ndarray],
    out_path: str | Path,
    fps: float,
    *,
    first_frame: int = 1,
    on_frame: Callable[[int], None] | None = None,
) -> int:
    """Write (h, w, 3|4) uint8 frames to ``out_path``; returns how many were written.

    - a folder: ``frame_0001.png``, ... numbered from ``first_frame`` (pass the scene frame number
      of the first image to number files by scene frame); RGBA is kept;
    - ``.gif``: looping, 1/fps seconds per frame (GIF stores hundredths of a second), alpha dropped;
    - ``.mp4``: H.264 at ``fps``, alpha dropped; an odd width or height is padded by one pixel,
      since the yuv420p video most players need is subsampled in 2 x 2 blocks.

    ``on_frame(i)`` is called after each frame (for progress); stopping the iterator early (or an
    exception from it or from ``on_frame``) ends the export with the frames so far written.
    """
    kind = output_kind(out_path)
    if not (fps > 0 and np.isfinite(fps)):
        raise ExportError(f"fps must be a positive number; got {fps!r}")
    out_path = Path(out_path)
    writer = {"png": _write_pngs, "gif": _write_gif, "mp4": _write_mp4}[kind]
    return writer(frames_iter, out_path, float(fps), first_frame, on_frame or (lambda i: None))


def _write_pngs(frames, folder: Path, fps, first_frame, on_frame) -> int:
    from PIL import Image

    folder.mkdir(parents=True, exist_ok=True)
    count, shape = 0, None
    for index, frame in enumerate(frames):
        frame = _check_frame(index, frame, shape)
        shape = frame.shape
        Image.fromarray(frame).save(folder / f"frame_{first_frame + index:04d}.png")
        count += 1
        on_frame(index)
    if count == 0:
        raise ExportError(f"no frames to write to {str(folder)!r}")
    return count


def _write_gif(frames, path: Path, fps, first_frame, on_frame) -> int:
    import imageio.v3 as iio

    path.parent.mkdir(parents=True, exist_ok=True)
    count, shape = 0, None
    with iio.imopen(path, "w", plugin="pillow") as writer:
        for index, frame in enumerate(frames):
            frame = _check_frame(index, frame, shape)
            shape = frame.shape
            writer.write(np.ascontiguousarray(frame[..., :3]), duration=1000.0 / fps, loop=0)
            count += 1
            on_frame(index)
    if count == 0:
        path.unlink(missing_ok=True)
        raise ExportError(f"no frames to write to {str(path)!r}")
    return count


def _write_mp4(frames, path: Path, fps, first_frame, on_frame) -> int:
    import imageio.v2 as iio2

    path.parent.mkdir(parents=True, exist_ok=True)
    count, shape, writer = 0, None, None
    try:
        for index, frame in enumerate(frames):
            frame = _check_frame(index, frame, shape)
            shape = frame.shape
            rgb = frame[..., :3]
            pad = ((0, rgb.shape[0] % 2), (0, rgb.shape[1] % 2), (0, 0))
            if any(p[1] for p in pad):
                rgb = np.pad(rgb, pad, mode="edge")
            if writer is None:
                # macro_block_size=1: we pad to even sizes ourselves instead of letting imageio rescale.
                writer = iio2.get_writer(path, format="FFMPEG", mode="I", fps=fps, codec="libx264",
                                         quality=8, pixelformat="yuv420p", macro_block_size=1)
            writer.append_data(np.ascontiguousarray(rgb))
            count += 1
            on_frame(index)
    finally:
        if writer is not None:
            writer.close()
    if count == 0:
        raise ExportError(f"no frames to write to {str(path)!r}")
    return count
