"""Reading texture images and packing flipbook atlases (the only Pillow imports, with io/image_export).

- A still image (PNG, JPEG, BMP, TIFF, WebP, ...) is a texture, or a sprite sheet cut into
  ``rows × cols`` frames by its asset settings (:class:`animeditor.core.texture.texture.ImageSettings`).
- An animated GIF or APNG, or an image sequence (one file per frame, in order), is *packed*: its
  frames are laid out left to right, top to bottom in a near-square grid, as one atlas image.
  :func:`import_flipbook` writes that atlas as a PNG for the project to reference; an animated file
  named directly as an asset is packed each time it is loaded.
- Image bytes from an untrusted file (a glTF's textures) are decoded and encoded again before they
  are written (:func:`reencode_image`), with Pillow's decompression-bomb limit on.

Frames must all have one size. An atlas larger than the GPU's maximum texture size (the caller
passes it; :data:`DEFAULT_MAX_TEXTURE_SIZE_PX` otherwise) is not an error: its frames are shrunk
until it fits and the result carries a warning saying so. The renderer passes
:func:`texture_size_cap_px`: 8192 px on the long side, or the environment variable
``ANIMEDITOR_MAX_TEXTURE_PX`` (a whole number from 16 to 65536). Every problem is a
:class:`TextureError` naming the file, what was expected and what was found: a file that is
truncated or cannot be decoded, and one that would decode to more than twice Pillow's
``Image.MAX_IMAGE_PIXELS`` (2 × 89,478,485 by default, about 13377 × 13377; all frames of an animated
file together) — where Pillow itself refuses a file as a decompression bomb — refused from its header
before any pixel is decoded. Between once and twice the limit (Pillow only warns) an image is a big
texture, not a bomb: it is decoded once and shrunk to the cap with a warning, like any texture
over the cap.
"""

from __future__ import annotations

import io
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from animeditor.core.texture.texture import AtlasGrid, ImageSettings, TextureImage, fit_scale
from animeditor.io.atomic_write import write_atomic
from animeditor.io.media.meshes import AssetError

# What GL 3.3 guarantees is only 1024; every desktop driver of the last decade (and llvmpipe) does 8192+.
DEFAULT_MAX_TEXTURE_SIZE_PX = 8192
MAX_TEXTURE_ENV = "ANIMEDITOR_MAX_TEXTURE_PX"
_CAP_RANGE = (16, 65536)


class TextureError(AssetError):
    """An image file that cannot be used as a texture; the message names the file and the problem."""


@dataclass(frozen=True, slots=True)
class DecodedFrames:
    """Frames read from a file or sequence: (h, w, 4) uint8 RGBA each, all the same size, and each
    frame's display time in seconds where the file gives one (GIF, APNG), else None."""

    frames: tuple[np.ndarray, ...]
    durations_s: tuple[float | None, ...]
    source: str

    @property
    def fps_hint(self) -> float | None:
        """The frame rate the file was made for (from its mean frame duration), or None."""
        known = [d for d in self.durations_s if d]
        return len(known) / sum(known) if known else None


@dataclass(frozen=True, slots=True)
class FlipbookImport:
    """What :func:`import_flipbook` made: the asset's path and settings, frame count and (width,
    height) in pixels, fps hint, warnings."""

    atlas_path: Path
    settings: dict[str, Any]
    frame_count: int
    frame_size_px: tuple[int, int]
    fps_hint: float | None
    warnings: tuple[str, ...]


def texture_size_cap_px() -> int:
    """The longest side, in pixels, a texture is loaded at: ``ANIMEDITOR_MAX_TEXTURE_PX`` when set
    (16 to 65536), else :data:`DEFAULT_MAX_TEXTURE_SIZE_PX`. Larger images are shrunk once, on load,
    with a warning. TextureError for a setting that is not such a number."""
    import os

    text = os.environ.get(MAX_TEXTURE_ENV, "").strip()
    if not text:
        return DEFAULT_MAX_TEXTURE_SIZE_PX
    low, high = _CAP_RANGE
    if not text.isdigit() or not low <= int(text) <= high:
        shown = text if len(text) <= 20 else text[:17] + "..."
        raise TextureError(f"{MAX_TEXTURE_ENV} must be a whole number of pixels from {low} to {high}; "
                           f"got {shown!r}")
    return int(text)


def _bomb(path: Path, limit: int, size: str) -> TextureError:
    reason = f"would decode to more than {limit} pixels{size}; refused as a possible decompression bomb"
    return _image_error(path, reason)


def _image_error(path: Path, reason: str) -> TextureError:
    return TextureError(f"image file {str(path)!r} {reason}", reason=reason)


def _pixel_limit() -> int:
    """Pillow's own refusal threshold (``DecompressionBombError``): twice ``Image.MAX_IMAGE_PIXELS``."""
    from PIL import Image

    return 2 * (Image.MAX_IMAGE_PIXELS or _FALLBACK_MAX_PIXELS)


def _open_checked(path: Path):
    import struct
    import warnings

    from PIL import Image, UnidentifiedImageError

    try:
        exists, regular = path.exists(), path.is_file()
    except (OSError, ValueError) as exc:   # no permission to look, a name too long, a NUL byte
        raise _image_error(path, f"cannot be read: {getattr(exc, 'strerror', None) or exc}") from None
    if not exists:
        raise _image_error(path, "does not exist")
    if not regular:
        raise _image_error(path, "is not a regular file")
    limit = _pixel_limit()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)  # sizes are checked here
            image = Image.open(path)
    except Image.DecompressionBombError as exc:
        found = re.search(r"\((\d+) pixels\)", str(exc))
        raise _bomb(path, limit, f" ({found.group(1)} px)" if found else "") from None
    except UnidentifiedImageError:
        raise _image_error(path, "is not an image Pillow can read; expected PNG, APNG, GIF, JPEG, BMP, TIFF "
                                 "or WebP") from None
    except OSError as exc:
        raise _image_error(path, f"cannot be read: {exc}") from None
    except (ValueError, SyntaxError, TypeError, EOFError, struct.error) as exc:   # a header Pillow chokes on
        raise _image_error(path, f"is damaged: {type(exc).__name__}: {exc}") from None
    w, h = image.size
    if w * h > limit:
        image.close()
        raise _bomb(path, limit, f" ({w} × {h} px)")
    return image


def _rgba(image) -> np.ndarray:
    return np.array(image.convert("RGBA"), dtype=np.uint8)


def read_image_frames(path: str | Path) -> DecodedFrames:
    """Every frame of an image file (one for a still image), composited as a viewer shows them."""
    import warnings

    from PIL import Image

    path = Path(path)
    limit = _pixel_limit()
    with _open_checked(path) as image:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", Image.DecompressionBombWarning)  # sizes are checked here
                count = int(getattr(image, "n_frames", 1))
                # An APNG may carry a still "default image" for viewers without animation: not a frame.
                first = 1 if count > 1 and image.info.get("default_image") else 0
                w, h = image.size
                if (count - first) * w * h > limit:
                    raise _bomb(path, limit, f" ({count - first} frames of {w} × {h} px)")
                frames, durations = [], []
                for index in range(first, count):
                    image.seek(index)
                    frames.append(_rgba(image))
                    duration_ms = image.info.get("duration")
                    durations.append(float(duration_ms) / 1000.0 if count > 1 and duration_ms else None)
        except TextureError:
            raise
        except Image.DecompressionBombError:
            raise _bomb(path, limit, "") from None
        except MemoryError:
            raise _image_error(path, "is too large to decode in the memory available") from None
        except Exception as exc:  # noqa: BLE001 - Pillow's decoders raise OSError, SyntaxError, struct.error...
            detail = " ".join(str(exc).split()) or type(exc).__name__
            raise _image_error(path, f"is damaged or truncated: {detail}") from None
    return DecodedFrames(tuple(frames), tuple(durations), str(path))


def image_frame_count(path: str | Path) -> int:
    """How many animation frames an image file has (1 for a still image), without decoding them."""
    path = Path(path)
    with _open_checked(path) as image:
        count = int(getattr(image, "n_frames", 1))
        return count - 1 if count > 1 and image.info.get("default_image") else count


def read_image_sequence(paths: Sequence[str | Path]) -> DecodedFrames:
    """One frame per file, in the order given (the first frame of an animated file)."""
    if not paths:
        raise TextureError("image sequence: expected at least one image file; got none")
    frames = []
    for p in paths:
        frames.append(read_image_frames(p).frames[0])
    _check_same_size(frames, [str(p) for p in paths])
    return DecodedFrames(tuple(frames), (None,) * len(frames), str(paths[0]))


def _check_same_size(frames: Sequence[np.ndarray], names: Sequence[str]) -> None:
    h0, w0 = frames[0].shape[:2]
    for i, frame in enumerate(frames):
        h, w = frame.shape[:2]
        if (w, h) != (w0, h0):
            raise TextureError(f"frame {i} ({names[i]!r}) is {w} × {h} px but frame 0 ({names[0]!r}) is "
                               f"{w0} × {h0} px; expected every frame of a flipbook to have the same size")


def _resize(pixels: np.ndarray, size_px: tuple[int, int]) -> np.ndarray:
    from PIL import Image

    # Resample with premultiplied alpha ("RGBa"), so transparent texels do not bleed their colour in.
    image = Image.fromarray(pixels, "RGBA").convert("RGBa").resize(size_px, Image.Resampling.LANCZOS)
    return np.array(image.convert("RGBA"), dtype=np.uint8)


def pack_atlas(frames: Sequence[np.ndarray], *, name: str = "flipbook",
               max_size_px: int = DEFAULT_MAX_TEXTURE_SIZE_PX) -> tuple[np.ndarray, AtlasGrid, tuple[str, ...]]:
    """Lay (h, w, 4) uint8 frames out left to right, top to bottom in a near-square grid.

    Returns the (H, W, 4) atlas (unused cells transparent), its grid and warnings (frames shrunk so
    that the atlas fits within ``max_size_px`` on both sides).
    """
    if not frames:
        raise TextureError(f"{name}: expected at least one frame to pack; got none")
    _check_same_size(frames, [f"{name} frame {i}" for i in range(len(frames))])
    n = len(frames)
    h, w = frames[0].shape[:2]
    # Columns for a square-ish atlas, whatever the frames' aspect.
    cols = max(1, min(n, math.ceil(math.sqrt(n * h / w))))
    rows = math.ceil(n / cols)
    warnings = []
    scale = fit_scale((cols * w, rows * h), max_size_px)
    if scale < 1.0:
        new_w, new_h = max(1, int(w * scale)), max(1, int(h * scale))
        warnings.append(f"{name}: {n} frames of {w} × {h} px make a {cols * w} × {rows * h} px atlas, larger than "
                        f"the {max_size_px} px texture size limit{_LIMIT_SOURCE}; frames shrunk to {new_w} × {new_h} px")
        frames = [_resize(f, (new_w, new_h)) for f in frames]
        w, h = new_w, new_h
    atlas = np.zeros((rows * h, cols * w, 4), dtype=np.uint8)
    for i, frame in enumerate(frames):
        r, c = divmod(i, cols)
        atlas[r * h:(r + 1) * h, c * w:(c + 1) * w] = frame
    return atlas, AtlasGrid(rows, cols, n), tuple(warnings)


_LIMIT_SOURCE = " (set by ANIMEDITOR_MAX_TEXTURE_PX, 8192 px by default)"


def _fit_sheet(pixels: np.ndarray, grid: AtlasGrid, name: str, max_size_px: int) -> tuple[np.ndarray, tuple[str, ...]]:
    h, w = pixels.shape[:2]
    scale = fit_scale((w, h), max_size_px)
    if scale >= 1.0:
        return pixels, ()
    cell_w, cell_h = max(1, int(w // grid.cols * scale)), max(1, int(h // grid.rows * scale))
    size = (cell_w * grid.cols, cell_h * grid.rows)
    warning = (f"{name}: the {w} × {h} px sheet is larger than the {max_size_px} px texture size limit"
               f"{_LIMIT_SOURCE}; shrunk to {size[0]} × {size[1]} px")
    return _resize(pixels, size), (warning,)


def load_texture_image(path: str | Path, settings: Mapping[str, Any] | None = None, *,
                       max_size_px: int = DEFAULT_MAX_TEXTURE_SIZE_PX) -> TextureImage:
    """The texture of an image asset: ``settings`` are its ``Asset.settings`` (see core.texture.texture)."""
    path = Path(path)
    name = path.name
    settings = dict(settings or {})
    decoded = read_image_frames(path)
    animated = len(decoded.frames) > 1
    try:
        # An animated file's grid comes from packing; only its frame count may be cut short.
        parsed = ImageSettings.from_mapping({k: v for k, v in settings.items() if not animated or k in
                                             ("filter", "premultiplied")}, f"image {name!r}")
    except ValueError as exc:
        raise TextureError(str(exc)) from None
    if animated:
        gridded = [k for k in ("rows", "cols") if k in settings]
        if gridded:
            raise TextureError(f"image file {str(path)!r} is animated ({len(decoded.frames)} frames), so its frames "
                               f"are packed into a grid on load; expected no {gridded[0]!r} setting")
        count = settings.get("frame_count", len(decoded.frames))
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= len(decoded.frames):
            raise TextureError(f"image file {str(path)!r} has {len(decoded.frames)} frames; expected a frame_count "
                               f"from 1 to {len(decoded.frames)}, got {count!r}")
        pixels, grid, warnings = pack_atlas(decoded.frames[:count], name=name, max_size_px=max_size_px)
    else:
        grid = parsed.grid
        pixels = decoded.frames[0]
        h, w = pixels.shape[:2]
        if w % grid.cols or h % grid.rows:
            raise TextureError(f"image file {str(path)!r} is {w} × {h} px, which does not split into "
                               f"{grid.cols} cols × {grid.rows} rows of whole pixels; expected a width divisible "
                               f"by cols and a height divisible by rows")
        pixels, warnings = _fit_sheet(pixels, grid, name, max_size_px)
    return TextureImage(pixels, grid, parsed.filter, parsed.premultiplied, name, warnings)


def png_bytes(pixels: np.ndarray) -> bytes:
    """(h, w, 4) uint8 RGBA as PNG bytes; the same pixels always give the same bytes (no metadata)."""
    from PIL import Image

    pixels = np.ascontiguousarray(pixels, dtype=np.uint8)
    if pixels.ndim != 3 or pixels.shape[2] != 4:
        raise ValueError(f"expected (h, w, 4) RGBA pixels; got shape {pixels.shape}")
    out = io.BytesIO()
    Image.fromarray(pixels, "RGBA").save(out, format="PNG", optimize=False, compress_level=9)
    return out.getvalue()


_REENCODE_SUFFIX = {"PNG": ".png", "JPEG": ".jpg"}
_FALLBACK_MAX_PIXELS = 89_478_485   # Pillow's default Image.MAX_IMAGE_PIXELS, should a caller have turned it off


def reencode_image(data: bytes, name: str) -> tuple[bytes, str]:
    """Decode untrusted PNG or JPEG bytes with Pillow and encode the pixels again as the same format,
    so that only an image is ever written: (bytes, ``".png"`` or ``".jpg"``). A JPEG keeps its
    quantisation tables and subsampling ("keep"), a PNG its pixels exactly; metadata other than the
    colour profile is dropped. TextureError naming ``name`` for bytes that are not a PNG or JPEG,
    are damaged, or would decode to more than ``Image.MAX_IMAGE_PIXELS`` pixels (a decompression bomb)."""
    import struct
    import warnings

    from PIL import Image, UnidentifiedImageError

    limit = Image.MAX_IMAGE_PIXELS or _FALLBACK_MAX_PIXELS
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            with Image.open(io.BytesIO(data), formats=tuple(_REENCODE_SUFFIX)) as image:
                w, h = image.size
                if w * h > limit:
                    raise Image.DecompressionBombError(f" ({w} × {h} px)")
                image.load()
                out = io.BytesIO()
                icc = image.info.get("icc_profile")
                extra = {"icc_profile": icc} if icc else {}
                if image.format == "JPEG":
                    try:
                        image.save(out, format="JPEG", quality="keep", **extra)
                    except (ValueError, OSError):
                        out = io.BytesIO()
                        image.save(out, format="JPEG", quality=95, **extra)
                else:
                    keep = image.mode in ("1", "L", "LA", "P", "RGB", "RGBA", "I;16")
                    (image if keep else image.convert("RGBA")).save(out, format="PNG", **extra)
                suffix = _REENCODE_SUFFIX[image.format]
    except (Image.DecompressionBombError, Image.DecompressionBombWarning) as exc:
        size = str(exc) if str(exc).startswith(" (") else ""
        raise TextureError(f"image {name!r} would decode to more than {limit} pixels{size}; refused as a "
                           f"possible decompression bomb") from None
    except UnidentifiedImageError:
        raise TextureError(f"image {name!r} is not a PNG or JPEG image") from None
    except (OSError, EOFError, ValueError, SyntaxError, TypeError, struct.error) as exc:
        raise TextureError(f"image {name!r} is a damaged PNG or JPEG image ({exc})") from None
    return out.getvalue(), suffix


def write_png(pixels: np.ndarray, path: str | Path) -> None:
    """Write (h, w, 4) uint8 RGBA pixels as a PNG, atomically."""
    write_atomic(path, png_bytes(pixels))


def import_flipbook(paths: Sequence[str | Path], atlas_path: str | Path, *,
                    max_size_px: int = DEFAULT_MAX_TEXTURE_SIZE_PX) -> FlipbookImport:
    """Pack an animated GIF/APNG (one path) or an image sequence (several) into a PNG atlas at
    ``atlas_path`` and return the settings of the image asset that shows it."""
    paths = [Path(p) for p in paths]
    decoded = read_image_frames(paths[0]) if len(paths) == 1 else read_image_sequence(paths)
    pixels, grid, warnings = pack_atlas(decoded.frames, name=paths[0].name, max_size_px=max_size_px)
    atlas_path = Path(atlas_path)
    try:
        write_png(pixels, atlas_path)
    except OSError as exc:
        raise TextureError(f"cannot write the atlas {str(atlas_path)!r}: {exc.strerror or exc}") from None
    settings = ImageSettings(grid).to_mapping()
    frame_size = (pixels.shape[1] // grid.cols, pixels.shape[0] // grid.rows)
    return FlipbookImport(atlas_path, settings, grid.frame_count, frame_size, decoded.fps_hint, warnings)


__all__ = ["DEFAULT_MAX_TEXTURE_SIZE_PX", "MAX_TEXTURE_ENV", "DecodedFrames", "FlipbookImport", "TextureError", "image_frame_count",
           "import_flipbook",
           "load_texture_image", "pack_atlas", "png_bytes", "read_image_frames", "read_image_sequence",
           "reencode_image", "texture_size_cap_px", "write_png"]
