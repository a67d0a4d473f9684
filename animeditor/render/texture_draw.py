"""Draw-list values for textures: a mesh's texture binding and batches of billboards (pure numpy, no GL).

``MeshDraw.texture`` holds a :class:`TextureBinding` (image, UV matrix, the flipbook frame pair and
blend, wrap and blend mode). ``RenderFrame.billboards`` holds :class:`BillboardBatch` es: every
billboard sharing an atlas and its settings in one array of instances, which the GPU draws with one
instanced call, so a thousand animated sprites cost one upload and one draw, not a thousand.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animeditor.core.texture.billboard import BILLBOARD_MODES
from animeditor.core.texture.texture import BLEND_MODES, WRAP_MODES, AtlasGrid, TextureImage

# A 2 x 2 magenta/black checker: what an object whose texture cannot be loaded shows.
PLACEHOLDER_TEXTURE = TextureImage(
    np.array([[[255, 0, 255, 255], [0, 0, 0, 255]], [[0, 0, 0, 255], [255, 0, 255, 255]]], dtype=np.uint8),
    AtlasGrid(), "nearest", False, "missing texture")

# Per-instance layout, float32:
# [center xyz | size wh | frame_a frame_b blend | rgba | uv row 0 (m00 m01 m02) | uv row 1 (m10 m11 m12) | selected]
INSTANCE_FLOATS = 19
CENTER, SIZE, FRAMES, COLOR, UV, SELECTED = slice(0, 3), slice(3, 5), slice(5, 8), slice(8, 12), slice(12, 18), 18


def _choice(owner: str, name: str, value: str, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise ValueError(f"{owner}: {name} must be one of {', '.join(choices)}; got {value!r}")


@dataclass(frozen=True, slots=True, eq=False)
class TextureBinding:
    """How a mesh shows a texture.

    uv_matrix: (3, 3) mesh uv -> lookup coordinates (core.texture.uv_transform). ``frame_a``/``frame_b``/
    ``blend``: the atlas frames cross-faded (core.texture.flipbook); ``wrap`` and ``blend_mode`` as in core.texture.texture.
    """

    image: TextureImage
    uv_matrix: np.ndarray = None  # type: ignore[assignment]  (identity)
    frame_a: int = 0
    frame_b: int = 0
    blend: float = 0.0
    wrap: str = "repeat"
    blend_mode: str = "alpha"

    def __post_init__(self) -> None:
        if not isinstance(self.image, TextureImage):
            raise TypeError(f"TextureBinding image must be a TextureImage; got {type(self.image).__name__}")
        m = np.eye(3) if self.uv_matrix is None else np.array(self.uv_matrix, dtype=np.float64)
        if m.shape != (3, 3) or not np.isfinite(m).all():
            raise ValueError(f"TextureBinding uv_matrix must be a finite (3, 3) matrix; got shape {m.shape}")
        m.flags.writeable = False
        object.__setattr__(self, "uv_matrix", m)
        count = self.image.grid.frame_count
        for name in ("frame_a", "frame_b"):
            frame = int(getattr(self, name))
            if not 0 <= frame < count:
                raise ValueError(f"TextureBinding {name} must be in 0..{count - 1} (the atlas's frames); got {frame}")
            object.__setattr__(self, name, frame)
        blend = float(self.blend)
        if not 0.0 <= blend <= 1.0:
            raise ValueError(f"TextureBinding blend must be in [0, 1]; got {self.blend!r}")
        object.__setattr__(self, "blend", blend)
        _choice("TextureBinding", "wrap", self.wrap, WRAP_MODES)
        _choice("TextureBinding", "blend_mode", self.blend_mode, BLEND_MODES)

    @property
    def translucent(self) -> bool:
        """Whether drawing it blends with what is behind (additive, or texels that are not opaque)."""
        return self.blend_mode == "additive" or not self.image.opaque


@dataclass(frozen=True, slots=True, eq=False)
class BillboardBatch:
    """Billboards sharing one atlas and one set of settings, drawn with one instanced call.

    instances: (n, INSTANCE_FLOATS) float32, read-only, laid out as the comment above
    INSTANCE_FLOATS says; object_ids: (n,) the object of each row. ``mode``: spherical | cylindrical;
    ``lit``: shade the quads with the scene light (off by default: the frames carry their own light).
    """

    image: TextureImage
    instances: np.ndarray
    object_ids: tuple[str, ...] = ()
    mode: str = "spherical"
    blend_mode: str = "alpha"
    wrap: str = "repeat"
    lit: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.image, TextureImage):
            raise TypeError(f"BillboardBatch image must be a TextureImage; got {type(self.image).__name__}")
        instances = self.instances
        if not (isinstance(instances, np.ndarray) and instances.dtype == np.float32 and not instances.flags.writeable
                and instances.flags.c_contiguous):
            instances = np.array(instances, dtype=np.float32)
        if instances.ndim != 2 or instances.shape[1] != INSTANCE_FLOATS:
            raise ValueError(f"BillboardBatch instances must have shape (n, {INSTANCE_FLOATS}); got {instances.shape}")
        if not np.isfinite(instances).all():
            raise ValueError("BillboardBatch instances contain NaN or infinite values")
        instances.flags.writeable = False
        object.__setattr__(self, "instances", instances)
        object.__setattr__(self, "object_ids", tuple(self.object_ids))
        if self.object_ids and len(self.object_ids) != len(instances):
            raise ValueError(f"BillboardBatch has {len(instances)} instances but {len(self.object_ids)} object ids")
        _choice("BillboardBatch", "mode", self.mode, BILLBOARD_MODES)
        _choice("BillboardBatch", "blend_mode", self.blend_mode, BLEND_MODES)
        _choice("BillboardBatch", "wrap", self.wrap, WRAP_MODES)

    @classmethod
    def from_arrays(cls, image: TextureImage, centers, sizes, frame_a, frame_b, blend, colors, uv_matrices=None,
                    selected=None, object_ids=(), **settings) -> BillboardBatch:
        """A batch from per-billboard arrays: centers (n, 3), sizes (n, 2), frame_a/frame_b/blend (n,),
        colors (n, 4) RGBA (premultiplied on the GPU), uv_matrices (n, 3, 3) (None: identity),
        selected (n,) bools."""
        centers = np.asarray(centers, dtype=np.float64).reshape(-1, 3)
        n = len(centers)
        out = np.empty((n, INSTANCE_FLOATS), dtype=np.float32)
        out[:, CENTER] = centers
        out[:, SIZE] = np.asarray(sizes, dtype=np.float64).reshape(n, 2)
        out[:, 5] = np.asarray(frame_a).reshape(n) if np.ndim(frame_a) else frame_a
        out[:, 6] = np.asarray(frame_b).reshape(n) if np.ndim(frame_b) else frame_b
        out[:, 7] = np.asarray(blend).reshape(n) if np.ndim(blend) else blend
        out[:, COLOR] = np.clip(np.asarray(colors, dtype=np.float64).reshape(n, 4), 0.0, 1.0)
        if uv_matrices is None:
            out[:, UV] = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0)
        else:
            out[:, UV] = np.asarray(uv_matrices, dtype=np.float64).reshape(n, 3, 3)[:, :2, :].reshape(n, 6)
        out[:, SELECTED] = 0.0 if selected is None else np.asarray(selected, dtype=bool).reshape(n)
        frames = out[:, 5:7]
        if n and (frames.min() < 0 or frames.max() > image.grid.frame_count - 1):
            raise ValueError(f"BillboardBatch frames must be in 0..{image.grid.frame_count - 1} (the atlas's "
                             f"frames); got {frames.min():g}..{frames.max():g}")
        out.flags.writeable = False
        return cls(image, out, object_ids, **settings)

    def __len__(self) -> int:
        return len(self.instances)

    @property
    def centers(self) -> np.ndarray:
        """(n, 3) world positions of the quads' centres."""
        return self.instances[:, CENTER]

    @property
    def sizes(self) -> np.ndarray:
        """(n, 2) world width and height."""
        return self.instances[:, SIZE]

    @property
    def frames(self) -> np.ndarray:
        """(n, 3) frame a, frame b, blend."""
        return self.instances[:, FRAMES]

    @property
    def colors(self) -> np.ndarray:
        """(n, 4) RGBA tint and opacity."""
        return self.instances[:, COLOR]


__all__ = ["BillboardBatch", "COLOR", "CENTER", "FRAMES", "INSTANCE_FLOATS", "PLACEHOLDER_TEXTURE", "SELECTED", "SIZE",
           "TextureBinding", "UV"]
