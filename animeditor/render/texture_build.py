"""Textures into the draw list: textured meshes and billboard batches from a document and its pose.

Images are cached like mesh files (resolved path + modification time + size + settings + the texture
size cap, :func:`io.media.textures.texture_size_cap_px`), broken ones as their error, so a
frame reads no file unless it changed. Billboards are gathered *per batch*, not per object: which
objects form which batch, their rest values and which curve drives which of their properties are
worked out once per document revision; each frame then fills whole arrays — world matrices
through one C-level ``map`` over the pose, animated values from the pose's curve channels,
flipbook frames and UV matrices in single vectorised calls — with no Python loop per billboard.
(Pose modifiers rewrite transforms only, so the curve channels are the evaluated values of the
colour, flipbook and UV properties.)
"""

from __future__ import annotations

import functools
import os
import weakref
from collections import OrderedDict
from collections.abc import Collection, Mapping
from dataclasses import dataclass, replace
from operator import attrgetter
from pathlib import Path

import numpy as np

from animeditor.core.texture.billboard import BillboardSettings
from animeditor.core.document import Document
from animeditor.core.texture.flipbook import LOOP_CODE, Flipbook, flipbook_frame_pairs, frame_pairs
from animeditor.core.scene_object import SceneObject
from animeditor.core.target import parse_target
from animeditor.core.texture.texture import TextureImage, TextureSettings
from animeditor.core.texture.uv_transform import uv_matrices
from animeditor.io.media.meshes import AssetError
from animeditor.io.media.textures import load_texture_image, texture_size_cap_px
from animeditor.render.frame import MeshDraw
from animeditor.render.mesh_cache import cached_or_raise
from animeditor.render.texture_draw import (
    CENTER, COLOR, INSTANCE_FLOATS, PLACEHOLDER_TEXTURE, SELECTED, SIZE, UV, BillboardBatch, TextureBinding)

_IMAGE_CACHE: OrderedDict[tuple, TextureImage] = OrderedDict()
_IMAGE_CACHE_LIMIT = 32
_LAYOUTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_WORLD = attrgetter("world_matrix")
# A billboard's rest/animated values, one row each:
# [color rgba | flipbook_frame | uv_offset uv | uv_scale uv | uv_rotation]   (property, first column, width)
_VALUE_PROPS = (("color", 0, 4), ("flipbook_frame", 4, 1), ("uv_offset", 5, 2), ("uv_scale", 7, 2),
                ("uv_rotation", 9, 1))
_VALUE_WIDTH = 10


@functools.lru_cache(maxsize=256)
def _real_path(path: Path) -> Path:
    # Path.resolve costs tens of microseconds, and every frame asks for every batch's image.
    return path.resolve()


def _image_source(document: Document, asset_id: str) -> tuple[Path, dict, tuple]:
    """(real path, settings, settings key) of an image asset; AssetError when it is not one."""
    asset = document.assets.get(asset_id)
    if asset is None:
        raise AssetError(f"texture asset {asset_id!r} is not an asset of the project")
    if asset.kind != "image":
        raise AssetError(f"texture asset {asset_id!r} is a {asset.kind} asset; expected an image")
    settings = dict(asset.settings or {})
    return _real_path(Path(document.resolve_asset(asset_id))), settings, tuple(sorted(settings.items()))


def _cached_image(path: Path, settings: dict, settings_key: tuple) -> TextureImage:
    """The image, decoded (and shrunk to the texture size cap) once per file version, settings and
    cap; an unusable file is remembered as its AssetError and raised again without being read."""
    try:
        stat = os.stat(path)
    except FileNotFoundError:
        raise AssetError(f"image file {str(path)!r} does not exist", reason="does not exist") from None
    except (OSError, ValueError) as error:
        reason = f"cannot be read ({getattr(error, 'strerror', None) or error})"
        raise AssetError(f"image file {str(path)!r}: {reason}", reason=reason) from None
    cap = texture_size_cap_px()
    key = (path, stat.st_mtime_ns, stat.st_size, settings_key, cap)
    return cached_or_raise(_IMAGE_CACHE, key, lambda: load_texture_image(path, settings, max_size_px=cap),
                           _IMAGE_CACHE_LIMIT)


def asset_texture(document: Document, asset_id: str) -> TextureImage:
    """The decoded image of an image asset, loaded again only when its file or settings change.

    Raises AssetError (TextureError) when the asset is missing, not an image, or unreadable.
    """
    return _cached_image(*_image_source(document, asset_id))


def _texture_from(source, object_id: str, problems: list[str]) -> TextureImage:
    """The image of ``source`` (an _image_source result, or the AssetError finding it raised)."""
    error = source if isinstance(source, AssetError) else None
    if error is None:
        try:
            image = _cached_image(*source)
        except AssetError as exc:
            error = exc
    if error is not None:
        problems.append(f"object {object_id!r}: {error}")
        return PLACEHOLDER_TEXTURE
    if image.warnings:
        problems.extend(f"object {object_id!r}: {w}" for w in image.warnings)
    return image


def _texture_or_placeholder(document: Document, object_id: str, asset_id: str, problems: list[str]) -> TextureImage:
    try:
        source = _image_source(document, asset_id)
    except AssetError as error:
        source = error
    return _texture_from(source, object_id, problems)


def with_texture(draw: MeshDraw, document: Document, obj: SceneObject, object_pose, time_s: float,
                 problems: list[str]) -> MeshDraw:
    """``draw`` with the object's ``data["texture"]`` bound (flipbook frame at ``time_s``, UV transform)
    if it has one. A texture that cannot be used becomes the placeholder checker, its error in ``problems``.
    """
    if "texture" not in obj.data:
        return draw
    try:
        settings = TextureSettings.from_mapping(obj.data["texture"], f"object {draw.object_id!r} texture")
        flipbook = Flipbook.from_mapping(obj.data.get("flipbook"), f"object {draw.object_id!r} flipbook")
    except ValueError as error:
        problems.append(str(error))
        return replace(draw, texture=TextureBinding(PLACEHOLDER_TEXTURE), lit=False)
    image = _texture_or_placeholder(document, draw.object_id, settings.asset, problems)
    value = object_pose.value
    pairs = flipbook_frame_pairs(flipbook, image.grid.frame_count, [time_s], value("flipbook_frame")[0])
    matrix = uv_matrices(value("uv_offset"), value("uv_scale"), value("uv_rotation")[0])
    binding = TextureBinding(image, matrix, int(pairs.frame_a[0]), int(pairs.frame_b[0]), float(pairs.blend[0]),
                             settings.wrap, settings.blend_mode)
    return replace(draw, texture=binding, lit=draw.lit if settings.lit is None else settings.lit)


@dataclass(frozen=True, slots=True)
class _Group:
    """Billboard objects that share an atlas and settings (one batch per frame); arrays have a row per object."""

    settings: TextureSettings
    mode: str
    ids: tuple[str, ...]
    index: dict                # object id -> row
    base_sizes: np.ndarray     # (n, 2) data["billboard"]["size"]
    rest: np.ndarray           # (n, _VALUE_WIDTH) rest values
    fps: np.ndarray            # (n,)
    start_s: np.ndarray        # (n,)
    loop: np.ndarray           # (n,) LOOP_CODE
    by_property: np.ndarray    # (n,) bool: timing "flipbook_frame"
    blend_frames: np.ndarray   # (n,) bool
    targets: tuple[str, ...]   # curve targets driving one of the values ...
    target_rows: np.ndarray    # ... of this row
    target_cols: np.ndarray    # ... and this column of ``rest``
    image_source: object       # _image_source(...) of the asset, or the AssetError that found it unusable
    template: np.ndarray       # (n, INSTANCE_FLOATS) float32: the columns no curve animates, filled in
    colors_animated: bool
    uv_animated: bool


_VALUE_COLUMN = {prop: col for prop, col, _width in _VALUE_PROPS}


class _Layout:
    """Which billboards form which batch and where their animated values come from (per revision)."""

    def __init__(self, document: Document) -> None:
        self.problems: list[str] = []
        members: dict[tuple, list[tuple[str, Flipbook, BillboardSettings, TextureSettings]]] = {}
        for oid, obj in document.objects.items():
            if obj.kind != "billboard" or not obj.visible:
                continue
            try:
                texture = TextureSettings.from_mapping(obj.data.get("texture"), f"object {oid!r} texture")
                flipbook = Flipbook.from_mapping(obj.data.get("flipbook"), f"object {oid!r} flipbook")
                billboard = BillboardSettings.from_mapping(obj.data.get("billboard"), f"object {oid!r} billboard")
            except ValueError as error:
                self.problems.append(str(error))
                continue
            key = (texture.asset, billboard.mode, texture.blend_mode, texture.wrap, bool(texture.lit))
            members.setdefault(key, []).append((oid, flipbook, billboard, texture))
        targets_of = _targets_by_object(document)
        self.groups = [self._group(document, rows, targets_of) for rows in members.values()]

    @staticmethod
    def _group(document: Document, rows: list, targets_of: dict) -> _Group:
        ids = tuple(oid for oid, *_ in rows)
        rest = np.empty((len(ids), _VALUE_WIDTH))
        targets, target_rows, target_cols = [], [], []
        for row, oid in enumerate(ids):
            obj = document.objects[oid]
            for prop, col, width in _VALUE_PROPS:
                rest[row, col:col + width] = obj.value(prop)
            for target, prop, component in targets_of.get(oid, ()):
                targets.append(target)
                target_rows.append(row)
                target_cols.append(_VALUE_COLUMN[prop] + component)
        flipbooks = [f for _o, f, _b, _t in rows]
        texture = rows[0][3]
        try:
            source = _image_source(document, texture.asset)
        except AssetError as error:
            source = error
        cols = set(target_cols)
        colors_animated = bool(cols & set(range(0, 4)))
        uv_animated = bool(cols & set(range(5, 10)))
        template = np.zeros((len(ids), INSTANCE_FLOATS), dtype=np.float32)
        template[:, COLOR] = np.clip(rest[:, 0:4], 0.0, 1.0)
        template[:, UV] = _uv_rows(rest)
        return _Group(
            settings=texture, mode=rows[0][2].mode, ids=ids, index={oid: i for i, oid in enumerate(ids)},
            base_sizes=np.array([b.size for _o, _f, b, _t in rows]), rest=rest,
            fps=np.array([f.fps for f in flipbooks]), start_s=np.array([f.start_time_s for f in flipbooks]),
            loop=np.array([LOOP_CODE[f.loop] for f in flipbooks]),
            by_property=np.array([f.timing == "flipbook_frame" for f in flipbooks]),
            blend_frames=np.array([f.blend_frames for f in flipbooks]),
            targets=tuple(targets), target_rows=np.array(target_rows, dtype=np.intp),
            target_cols=np.array(target_cols, dtype=np.intp), image_source=source, template=template,
            colors_animated=colors_animated, uv_animated=uv_animated)


def _uv_rows(values: np.ndarray) -> np.ndarray:
    """Returns the (n, 6) first two rows of the UV matrices of (n, _VALUE_WIDTH) values."""
    return uv_matrices(values[:, 5:7], values[:, 7:9], values[:, 9])[:, :2, :].reshape(-1, 6)


def _targets_by_object(document: Document) -> dict[str, list[tuple[str, str, int]]]:
    """(target, property, component index) of every curve driving a billboard's colour, flipbook or UV value."""
    out: dict[str, list[tuple[str, str, int]]] = {}
    for curve in document.curves.values():
        try:
            t = parse_target(curve.target)
        except ValueError:
            continue
        obj = document.objects.get(t.object_id)
        if obj is None or obj.kind != "billboard" or t.property not in _VALUE_COLUMN:
            continue
        try:
            component = obj.component_index(t.property, t.component)
        except ValueError:
            continue  # reported by Document.problems(); never fatal while drawing
        out.setdefault(t.object_id, []).append((curve.target, t.property, component))
    return out


def _layout_for(document: Document) -> _Layout:
    # The project's path is part of the key: relative asset paths resolve against it.
    key = (document.revision, document.path)
    entry = _LAYOUTS.get(document)
    if entry is not None and entry[0] == key:
        return entry[1]
    layout = _Layout(document)
    _LAYOUTS[document] = (key, layout)
    return layout


def billboard_batches(document: Document, pose, selection: Collection[str] = (),
                      problems: list[str] | None = None) -> tuple[BillboardBatch, ...]:
    """The billboard batches of ``document`` in ``pose`` (an ``evaluate`` result): one per atlas and settings.

    Problems (bad settings, unreadable images, shrunk atlases) are appended to ``problems``.
    """
    layout = _layout_for(document)
    if problems is not None:
        problems.extend(layout.problems)
    sink = [] if problems is None else problems
    batches = []
    objects: Mapping = pose.objects
    channels: Mapping = pose.channels
    for group in layout.groups:
        image = _texture_from(group.image_source, group.ids[0], sink)
        # (n, 4, 4) world matrices; concatenating the (4, 4) rows is the quickest copy numpy offers.
        worlds = np.concatenate(list(map(_WORLD, map(objects.__getitem__, group.ids)))).reshape(-1, 4, 4)
        values = group.rest
        if group.targets:
            values = values.copy()
            values[group.target_rows, group.target_cols] = np.fromiter(
                map(channels.__getitem__, group.targets), dtype=np.float64, count=len(group.targets))
        instances = group.template.copy()
        instances[:, CENTER] = worlds[:, :3, 3]
        # World size: the settings' size times the object's world scale along its own x and y axes.
        axes = worlds[:, :3, :2]
        instances[:, SIZE] = group.base_sizes * np.sqrt(np.einsum("nij,nij->nj", axes, axes))
        position = np.where(group.by_property, values[:, 4], (pose.time_s - group.start_s) * group.fps)
        pairs = frame_pairs(position, image.grid.frame_count, group.loop, group.blend_frames)
        instances[:, 5] = pairs.frame_a
        instances[:, 6] = pairs.frame_b
        instances[:, 7] = pairs.blend
        if group.colors_animated:
            instances[:, COLOR] = np.clip(values[:, 0:4], 0.0, 1.0)
        if group.uv_animated:
            instances[:, UV] = _uv_rows(values)
        if selection:
            instances[[group.index[o] for o in selection if o in group.index], SELECTED] = 1.0
        batches.append(BillboardBatch(image, instances, group.ids, group.mode, group.settings.blend_mode,
                                      group.settings.wrap, bool(group.settings.lit)))
    return tuple(batches)


__all__ = ["asset_texture", "billboard_batches", "with_texture"]
