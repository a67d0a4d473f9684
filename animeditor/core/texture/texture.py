"""Textures as values: atlas grids, image-asset settings, decoded images, and an object's texture binding.

A texture is an ``image`` asset. Its ``settings`` say how the picture is cut into frames: a sprite
sheet of ``rows × cols`` cells read left to right, top to bottom (``frame_count`` < rows·cols for a
partly filled sheet), how it is filtered (``"linear"``, or ``"nearest"`` for pixel art) and whether
its colours are already multiplied by alpha. An object uses a texture through ``data["texture"]``
(:class:`TextureSettings`): which asset, how texture coordinates outside [0, 1] wrap, and how it is
blended (``"alpha"``, or ``"additive"`` for fire and explosions, which only ever brighten).

Decoding files is io's business (``animeditor.io.media.textures``); this module only describes the result.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

WRAP_MODES: tuple[str, ...] = ("repeat", "clamp", "mirror")
BLEND_MODES: tuple[str, ...] = ("alpha", "additive")
FILTERS: tuple[str, ...] = ("linear", "nearest")
IMAGE_SETTING_NAMES: tuple[str, ...] = ("rows", "cols", "frame_count", "filter", "premultiplied")
TEXTURE_SETTING_NAMES: tuple[str, ...] = ("asset", "wrap", "blend_mode", "lit")

_UIDS = itertools.count(1)  # like Mesh.uid: never reused, so it can key GPU caches


def _positive_int(owner: str, name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{owner}: {name!r} must be an integer ≥ 1; got {value!r}")
    return int(value)


def _choice(owner: str, name: str, value: Any, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise ValueError(f"{owner}: {name!r} must be one of {', '.join(choices)}; got {value!r}")
    return value


def _own_message(exc: ValueError) -> str:
    """The message of a value's own check without its generic owner ("atlas grid: ..."), for a caller
    that names the owner better ("asset 'fire': ...")."""
    text = str(exc)
    for prefix in ("atlas grid: ", "image settings: ", "texture: "):
        text = text.removeprefix(prefix)
    return text


def _unknown(owner: str, given: Mapping, known: tuple[str, ...]) -> None:
    extra = [k for k in given if k not in known]
    if extra:
        raise ValueError(f"{owner}: unknown setting {extra[0]!r}; expected some of {', '.join(known)}")


@dataclass(frozen=True, slots=True)
class AtlasGrid:
    """A sprite sheet of ``rows × cols`` equal cells; frames run left to right, then top to bottom.

    ``frame_count`` (default rows·cols) may be smaller for a sheet whose last row is partly empty.
    """

    rows: int = 1
    cols: int = 1
    frame_count: int | None = None

    def __post_init__(self) -> None:
        rows = _positive_int("atlas grid", "rows", self.rows)
        cols = _positive_int("atlas grid", "cols", self.cols)
        count = rows * cols if self.frame_count is None else _positive_int("atlas grid", "frame_count",
                                                                           self.frame_count)
        if count > rows * cols:
            raise ValueError(f"atlas grid: frame_count {count} does not fit in {rows} rows × {cols} cols "
                             f"({rows * cols} cells)")
        object.__setattr__(self, "rows", rows)
        object.__setattr__(self, "cols", cols)
        object.__setattr__(self, "frame_count", count)

    def frame_rects(self, frames) -> np.ndarray:
        """Returns (k, 4) float64 rectangles (u0, v0, du, dv) of frames ((k,) ints, clipped to the sheet)
        in texture coordinates with v up (v = 1 at the image's top row), as OpenGL samples an image
        uploaded bottom row first."""
        f = np.clip(np.asarray(frames, dtype=np.int64).reshape(-1), 0, self.frame_count - 1)
        row, col = np.divmod(f, self.cols)
        du, dv = 1.0 / self.cols, 1.0 / self.rows
        return np.stack([col * du, 1.0 - (row + 1) * dv, np.full(f.shape, du), np.full(f.shape, dv)], axis=1)


@dataclass(frozen=True, slots=True)
class ImageSettings:
    """The settings of an ``image`` asset (``Asset.settings``); see the module docstring."""

    grid: AtlasGrid = AtlasGrid()
    filter: str = "linear"
    premultiplied: bool = False

    def __post_init__(self) -> None:
        _choice("image settings", "filter", self.filter, FILTERS)
        if not isinstance(self.premultiplied, bool):
            raise ValueError(f"image settings: 'premultiplied' must be true or false; got {self.premultiplied!r}")

    @classmethod
    def from_mapping(cls, settings: Mapping[str, Any] | None, owner: str = "image asset") -> ImageSettings:
        """Parse ``Asset.settings`` (None = defaults); ValueError naming the setting that is wrong."""
        settings = dict(settings or {})
        _unknown(owner, settings, IMAGE_SETTING_NAMES)
        try:
            grid = AtlasGrid(settings.get("rows", 1), settings.get("cols", 1), settings.get("frame_count"))
            return cls(grid, settings.get("filter", "linear"), settings.get("premultiplied", False))
        except ValueError as exc:
            raise ValueError(f"{owner}: {_own_message(exc)}") from None

    def to_mapping(self) -> dict[str, Any]:
        """The ``Asset.settings`` that give these settings back (fixed key order, for stable files)."""
        return {"rows": self.grid.rows, "cols": self.grid.cols, "frame_count": self.grid.frame_count,
                "filter": self.filter, "premultiplied": self.premultiplied}


@dataclass(frozen=True, slots=True, eq=False)
class TextureImage:
    """A decoded texture ready for the GPU.

    pixels: (h, w, 4) uint8 RGBA, top row first, read-only; w and h are whole multiples of the grid's
    cols and rows. ``premultiplied``: whether rgb is already multiplied by alpha. ``warnings``: what
    loading changed (a sheet shrunk to fit the GPU). Compares by identity; ``uid`` keys GPU caches.
    """

    pixels: np.ndarray
    grid: AtlasGrid = AtlasGrid()
    filter: str = "linear"
    premultiplied: bool = False
    name: str = ""
    warnings: tuple[str, ...] = ()
    uid: int = field(init=False, repr=False)
    opaque: bool = field(init=False, repr=False)

    def __post_init__(self) -> None:
        pixels = np.asarray(self.pixels)
        if pixels.ndim != 3 or pixels.shape[2] != 4 or pixels.dtype != np.uint8 or not pixels.size:
            raise ValueError(f"texture {self.name!r}: pixels must be a non-empty (h, w, 4) uint8 RGBA array; "
                             f"got {pixels.dtype} {pixels.shape}")
        h, w = pixels.shape[:2]
        if w % self.grid.cols or h % self.grid.rows:
            raise ValueError(f"texture {self.name!r}: a {w} × {h} px image does not split into "
                             f"{self.grid.cols} cols × {self.grid.rows} rows of whole pixels")
        _choice(f"texture {self.name!r}", "filter", self.filter, FILTERS)
        if pixels.flags.writeable or not pixels.flags.c_contiguous:
            pixels = np.ascontiguousarray(pixels).copy()
            pixels.flags.writeable = False
        object.__setattr__(self, "pixels", pixels)
        object.__setattr__(self, "warnings", tuple(self.warnings))
        object.__setattr__(self, "uid", next(_UIDS))
        object.__setattr__(self, "opaque", bool((pixels[:, :, 3] == 255).all()))

    @property
    def size_px(self) -> tuple[int, int]:
        """(width, height) of the whole image."""
        return self.pixels.shape[1], self.pixels.shape[0]

    @property
    def frame_size_px(self) -> tuple[int, int]:
        """(width, height) of one cell of the grid."""
        return self.pixels.shape[1] // self.grid.cols, self.pixels.shape[0] // self.grid.rows

    def frame_pixels(self, frame: int) -> np.ndarray:
        """Returns the (h, w, 4) uint8 pixels of one frame (a read-only view), top row first."""
        if not 0 <= frame < self.grid.frame_count:
            raise ValueError(f"texture {self.name!r} has frames 0..{self.grid.frame_count - 1}; got {frame}")
        w, h = self.frame_size_px
        row, col = divmod(int(frame), self.grid.cols)
        return self.pixels[row * h:(row + 1) * h, col * w:(col + 1) * w]


@dataclass(frozen=True, slots=True)
class TextureSettings:
    """An object's ``data["texture"]``: ``asset`` (an image asset id), ``wrap``, ``blend_mode``, and
    ``lit`` (None: the kind's default, lit meshes and unlit billboards)."""

    asset: str
    wrap: str = "repeat"
    blend_mode: str = "alpha"
    lit: bool | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.asset, str) or not self.asset:
            raise ValueError(f"texture: 'asset' must be the id of an image asset; got {self.asset!r}")
        _choice("texture", "wrap", self.wrap, WRAP_MODES)
        _choice("texture", "blend_mode", self.blend_mode, BLEND_MODES)
        if self.lit is not None and not isinstance(self.lit, bool):
            raise ValueError(f"texture: 'lit' must be true or false; got {self.lit!r}")

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], owner: str = "texture") -> TextureSettings:
        if not isinstance(data, Mapping):
            raise ValueError(f"{owner}: expected an object with 'asset'; got {data!r}")
        _unknown(owner, data, TEXTURE_SETTING_NAMES)
        try:
            return cls(data.get("asset"), data.get("wrap", "repeat"), data.get("blend_mode", "alpha"),
                       data.get("lit"))
        except ValueError as exc:
            raise ValueError(f"{owner}: {_own_message(exc)}") from None

    def to_mapping(self) -> dict[str, Any]:
        out: dict[str, Any] = {"asset": self.asset, "wrap": self.wrap, "blend_mode": self.blend_mode}
        if self.lit is not None:
            out["lit"] = self.lit
        return out


def texture_problems(document) -> list[tuple[str, str, str]]:
    """Problems of textured objects as ``(json_path, expected, found)``: bad ``data["texture"]``,
    ``data["flipbook"]`` or ``data["billboard"]`` settings, a texture naming a missing or non-image
    asset, bad image-asset settings."""
    from animeditor.core.texture.billboard import BillboardSettings
    from animeditor.core.texture.flipbook import Flipbook

    out = []
    for aid, asset in document.assets.items():
        if asset.kind == "image":
            try:
                ImageSettings.from_mapping(asset.settings, f"asset {aid!r}")
            except ValueError as exc:
                out.append((f"assets.{aid}.settings", "valid image settings", str(exc)))
    for oid, obj in document.objects.items():
        checks = (("texture", TextureSettings), ("flipbook", Flipbook), ("billboard", BillboardSettings))
        for key, parse in checks:
            if key not in obj.data:
                continue
            try:
                settings = parse.from_mapping(obj.data[key])
            except ValueError as exc:
                out.append((f"objects.{oid}.data.{key}", f"valid {key} settings", str(exc)))
                continue
            if key == "texture":
                asset = document.assets.get(settings.asset)
                if asset is None or asset.kind != "image":
                    found = "no such asset" if asset is None else f"a {asset.kind} asset"
                    out.append((f"objects.{oid}.data.texture.asset", "the id of an image asset",
                                f"{settings.asset!r} ({found})"))
        if obj.kind == "billboard" and "texture" not in obj.data:
            out.append((f"objects.{oid}.data.texture", "a texture (a billboard shows an image)", "nothing"))
    return out


def fit_scale(size_px: tuple[int, int], max_size_px: int) -> float:
    """The largest factor ≤ 1 that brings both sides of ``size_px`` within ``max_size_px``."""
    return min(1.0, max_size_px / max(size_px)) if max(size_px) > 0 else 1.0


__all__ = ["AtlasGrid", "BLEND_MODES", "FILTERS", "ImageSettings", "TextureImage", "TextureSettings",
           "WRAP_MODES", "fit_scale", "texture_problems"]
