"""Texture animation in glTF: flipbooks and UV animation as KHR_texture_transform on the base-colour
texture, animated through KHR_animation_pointer (both listed in ``extensionsUsed``, neither required:
a viewer without them shows the transform of the first frame, or none).

The editor looks a surface point up at ``st = M(t)·uv`` (``M`` from ``uv_offset``, ``uv_scale``,
``uv_rotation`` about the image centre, see :mod:`animeditor.core.texture.uv_transform`), wraps ``st`` into
[0, 1] and, for a flipbook, maps it into the current frame's cell of the atlas:
``texel = cell_origin(frame) + cell_size · wrap(st)``. glTF transforms the uv of its own image space,
whose v runs downwards (v_gltf = 1 − v), as ``T(offset) · R(rotation) · S(scale)`` and wraps once, by
the sampler. So the exported transform is ``F · T(cell) · S(cell size) · M(t) · F`` with F the v flip,
decomposed into offset, rotation and scale (our counter-clockwise rotation in v-up space is glTF's
counter-clockwise rotation in its v-down space: the angle carries over unchanged).

Exact: UV offset animation (the offset is affine in the curves), rotation angles, scale, and flipbook
frame changes (STEP keys on the offset and scale of the cell). Not representable, and reported:
frame blending (glTF shows frame a until the switch), wrapping inside an atlas cell when the UV
transform leaves [0, 1], and a rotation inside a non-square cell (a shear).
"""

from __future__ import annotations

import numpy as np

from animeditor.core.document import Document
from animeditor.core.texture.flipbook import Flipbook, flipbook_frame_pairs
from animeditor.core.texture.texture import AtlasGrid
from animeditor.core.texture.uv_transform import uv_matrices
from animeditor.io.gltf.channels import CUBICSPLINE, LINEAR, STEP, build_sampler
from animeditor.io.gltf.motion import ChannelPlan, property_pieces
from animeditor.io.gltf.pieces import fit_pieces, level_crossings, split_at, stack_pieces

TEXTURE_TRANSFORM = "KHR_texture_transform"
_FLIP = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 1.0], [0.0, 0.0, 1.0]])
_UV_PROPS = (("uv_offset", 2), ("uv_scale", 2), ("uv_rotation", 1))


def gltf_transforms(matrices: np.ndarray, rotation: np.ndarray | None = None) -> np.ndarray:
    """glTF (offset u, offset v, rotation, scale u, scale v) (m, 5) of (m, 3, 3) v-up lookup matrices.

    glTF's linear part is R(r)·S(s) with R(r) = [[cos r, sin r], [−sin r, cos r]] (v down); ``rotation``
    (m,) gives r when known (the keyed angle), else it is read off the matrices in (−π, π].
    """
    g = _FLIP @ matrices @ _FLIP
    lin = g[:, :2, :2]
    if rotation is None:
        rotation = np.arctan2(-lin[:, 1, 0], lin[:, 0, 0])
    c, s = np.cos(rotation), np.sin(rotation)
    scale_u = lin[:, 0, 0] * c - lin[:, 1, 0] * s
    scale_v = lin[:, 0, 1] * s + lin[:, 1, 1] * c
    return np.stack([g[:, 0, 2], g[:, 1, 2], rotation, scale_u, scale_v], axis=1)


def transform_matrices(grid: AtlasGrid, frames: np.ndarray, offset, scale, rotation) -> np.ndarray:
    """(m, 3, 3) v-up lookup matrices: the frames' cells of ``grid`` after the UV transforms."""
    rects = grid.frame_rects(frames)                      # (m, 4) u0, v0, du, dv (v up)
    cell = np.zeros((rects.shape[0], 3, 3))
    cell[:, 0, 0], cell[:, 1, 1], cell[:, 2, 2] = rects[:, 2], rects[:, 3], 1.0
    cell[:, 0, 2], cell[:, 1, 2] = rects[:, 0], rects[:, 1]
    return cell @ uv_matrices(offset, scale, rotation)


class TextureMotion:
    """The glTF texture transform of one textured object as a function of time."""

    def __init__(self, document: Document, object_id: str, grid: AtlasGrid,
                 curves: dict[str, dict[int, object]], t0: float, t1: float) -> None:
        obj = document.objects[object_id]
        self.grid = grid
        self.flipbook = Flipbook.from_mapping(obj.data.get("flipbook"))
        self.fps = document.fps  # the curves are sampled at the document's fps (Blender's key snap)
        self.uv = [property_pieces(curves.get(prop, {}), obj.value(prop), t0, t1, self.fps) for prop, _ in _UV_PROPS]
        self.frame_curve = curves.get("flipbook_frame", {}).get(0)
        self.frame_rest = float(obj.value("flipbook_frame")[0])
        self.animated_uv = any(curves.get(prop) for prop, _ in _UV_PROPS)
        self.t0, self.t1 = t0, t1

    def frames(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(frame a, blend) at ``times``."""
        if self.grid.frame_count == 1:
            return np.zeros(times.shape, dtype=np.int64), np.zeros(times.shape)
        position = self.frame_curve.sample(times, self.fps) if self.frame_curve is not None else self.frame_rest
        pairs = flipbook_frame_pairs(self.flipbook, self.grid.frame_count, times, position)
        return pairs.frame_a, pairs.blend

    def values(self, times) -> np.ndarray:
        """(m, 5) glTF offset u, v, rotation, scale u, v at ``times``. The rotation is the keyed angle
        itself (not wrapped into (−π, π], so a spinning texture's channel stays continuous)."""
        times = np.asarray(times, dtype=np.float64).reshape(-1)
        offset, scale, rotation = (p.truth(times) for p in self.uv)
        frames, _ = self.frames(times)
        return gltf_transforms(transform_matrices(self.grid, frames, offset, scale, rotation[:, 0]), rotation[:, 0])

    def frame_breaks(self) -> np.ndarray:
        """Times in (t0, t1) where the shown atlas frame may change."""
        if self.grid.frame_count == 1:
            return np.zeros(0)
        span = np.array([self.t0, self.t1])
        if self.flipbook.timing == "fps":
            first = np.ceil((self.t0 - self.flipbook.start_time_s) * self.flipbook.fps)
            last = np.floor((self.t1 - self.flipbook.start_time_s) * self.flipbook.fps)
            if last - first > 1e6:
                raise ValueError(f"the flipbook changes frame {int(last - first)} times in the frame range; "
                                 f"too many to export")
            times = self.flipbook.start_time_s + np.arange(first, last + 1) / self.flipbook.fps
        else:
            if self.frame_curve is None:
                return np.zeros(0)
            from animeditor.io.gltf.pieces import curve_pieces

            p = curve_pieces(self.frame_curve, self.frame_rest, self.t0, self.t1, self.fps)
            seen = p.truth(np.linspace(self.t0, self.t1, 1025))
            levels = np.arange(np.floor(seen.min()), np.ceil(seen.max()) + 1)
            times = np.concatenate([p.breaks, level_crossings(p.truth, p.breaks, levels)])
        return times[(times > span[0]) & (times < span[1])]

    def blends(self) -> bool:
        """Whether frame blending shows in the range (glTF cannot cross-fade frames)."""
        if self.grid.frame_count == 1 or not self.flipbook.blend_frames:
            return False
        times = np.linspace(self.t0, self.t1, 257)
        return bool(np.any(self.frames(times)[1] > 1e-9))


def texture_plans(document: Document, object_id: str, material: int, grid: AtlasGrid,
                  curves: dict[str, dict[int, object]], t0: float, t1: float) -> tuple[list[ChannelPlan], list[str]]:
    """Pointer channels (offset, rotation, scale of the base-colour texture's transform) that change,
    and notes on what glTF cannot show."""
    motion = TextureMotion(document, object_id, grid, curves, t0, t1)
    notes: list[str] = []
    if motion.blends():
        notes.append(f"{object_id}: flipbook frame blending cannot be exported; glTF switches frames instead")
    stacked = stack_pieces(motion.uv)
    breaks = np.unique(np.concatenate([stacked.breaks, motion.frame_breaks()]))
    uv = split_at(stacked, breaks)
    base = f"/materials/{material}/pbrMetallicRoughness/baseColorTexture/extensions/{TEXTURE_TRANSFORM}"
    plans = []
    for name, columns, unit in (("offset", [0, 1], ""), ("rotation", [2], "rad"), ("scale", [3, 4], "")):
        def truth(t, columns=columns):
            return motion.values(t)[:, columns]

        # The transform is as smooth as its inputs where the frame holds; the fit checks it.
        pieces = fit_pieces(truth, uv.breaks, uv.degree)
        keys, fit = build_sampler(pieces, fps=document.fps, allowed=(STEP, LINEAR, CUBICSPLINE))
        if np.all(keys.values == keys.values[0]):
            continue
        plans.append(ChannelPlan(object_id, f"{base}/{name}", keys, fit, f"texture {name} (flipbook / UV curves)",
                                 unit, pieces.truth))
    if motion.animated_uv and grid.frame_count > 1:
        st = _leaves_unit_square(motion, t0, t1)
        if st:
            notes.append(f"{object_id}: the UV transform reaches outside its atlas cell; glTF wraps the whole atlas "
                         f"instead of the cell")
    return plans, notes


def _leaves_unit_square(motion: TextureMotion, t0: float, t1: float) -> bool:
    times = np.linspace(t0, t1, 65)
    offset, scale, rotation = (p.truth(times) for p in motion.uv)
    corners = np.array([[0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1]], dtype=np.float64)
    st = np.einsum("mij,cj->mci", uv_matrices(offset, scale, rotation[:, 0]), corners)[..., :2]
    return bool(np.any(st < -1e-9) or np.any(st > 1.0 + 1e-9))


def static_transform(document: Document, object_id: str, grid: AtlasGrid, curves, t0: float) -> dict | None:
    """The KHR_texture_transform of the first frame (None when it is the identity and nothing
    animates it: an animation pointer needs the property it animates to exist)."""
    motion = TextureMotion(document, object_id, grid, curves, t0, t0 + 1.0)
    v = motion.values(np.array([t0]))[0]
    if np.allclose(v, [0.0, 0.0, 0.0, 1.0, 1.0], atol=1e-12) and grid.frame_count == 1 and not motion.animated_uv:
        return None
    return {"offset": [float(v[0]), float(v[1])], "rotation": float(v[2]), "scale": [float(v[3]), float(v[4])]}


__all__ = ["TEXTURE_TRANSFORM", "TextureMotion", "gltf_transforms", "static_transform", "texture_plans",
           "transform_matrices"]
