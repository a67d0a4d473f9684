"""The texture panel: the active object's texture, atlas grid, flipbook playback and blending, with a
preview of the frame it shows at the playhead.

Shown by the properties panel for objects with ``data["texture"]`` (billboards, textured meshes).
The grid (rows, cols, frame count) and the filter belong to the image *asset*, so changing them
changes every object that uses it; fps, start, loop, timing and frame blending belong to the
object's flipbook; blend mode and wrap to its texture. Every change is one undo step (typing into
one field merges until editing finishes); fps and start are ``gui.fields`` number fields. The preview cross-fades the two frames of the pair as
the viewport does.
"""

from __future__ import annotations

import functools
import itertools
import os
from dataclasses import replace
from pathlib import Path

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtGui import QImage, QPixmap
from PySide6.QtWidgets import (QAbstractSpinBox, QCheckBox, QComboBox, QFormLayout, QGroupBox, QHBoxLayout, QLabel,
                               QSpinBox, QWidget)

from animeditor.core.texture.billboard import BILLBOARD_MODES, BillboardSettings
from animeditor.core.document import Document
from animeditor.core.texture.flipbook import LOOP_MODES, TIMINGS, Flipbook, flipbook_frame_pairs
from animeditor.core.scene_object import with_data
from animeditor.core.target import format_target
from animeditor.core.texture.texture import BLEND_MODES, FILTERS, WRAP_MODES, AtlasGrid, ImageSettings, TextureSettings
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.commands import push_patch
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.fields import NumberField
from animeditor.gui.panels.flipbook_import import is_animated_image
from animeditor.io.media.meshes import AssetError
from animeditor.render.texture_build import asset_texture

PREVIEW_PX = 96
_merge_ids = itertools.count(60_000)  # one per editing session of one field
_LABELS = {"fps": "Own fps", "flipbook_frame": "Keys on flipbook_frame", "linear": "Linear (smooth)",
           "nearest": "Nearest (pixel art)", "ping_pong": "Ping-pong"}


def _combo(name: str, items: tuple[str, ...]) -> QComboBox:
    box = QComboBox()
    box.setObjectName(name)
    for item in items:
        box.addItem(_LABELS.get(item, item.replace("_", " ").capitalize()), item)
    return box


def _show_combo(box: QComboBox, value: str) -> None:
    box.blockSignals(True)
    box.setCurrentIndex(box.findData(value))
    box.blockSignals(False)


def _show_spin(spin: QAbstractSpinBox | NumberField, value: float) -> None:
    if isinstance(spin, NumberField):
        spin.show_value(value)   # a field being typed into keeps its text
        return
    # A box already showing the value is left alone: rewriting it would reformat what is being typed.
    tolerance = 0.5
    if abs(spin.value() - value) >= tolerance:
        spin.blockSignals(True)
        spin.setValue(value)
        spin.blockSignals(False)


@functools.lru_cache(maxsize=64)
def _animated(path: str, _mtime_ns: int) -> bool:
    return is_animated_image(path)


class FlipbookPanel(ContextView, QGroupBox):
    """Texture and flipbook settings of the active textured object; hidden for other objects."""

    def __init__(self, context: EditorContext, parent: QWidget | None = None) -> None:
        super().__init__("Texture", parent)
        self.setObjectName("flipbook_panel")
        self.editor_context = context
        document = context.document
        selection = context.selection
        self._merge = {}
        form = QFormLayout(self)
        self.asset_label = QLabel()
        self.asset_label.setWordWrap(True)
        form.addRow(self.asset_label)
        preview_row = QWidget()
        h = QHBoxLayout(preview_row)
        h.setContentsMargins(0, 0, 0, 0)
        self.preview = QLabel()
        self.preview.setObjectName("flipbook_preview")
        self.preview.setFixedSize(PREVIEW_PX, PREVIEW_PX)
        self.preview.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.preview.setStyleSheet("background-color: #202020;")
        self.frame_label = QLabel()
        self.frame_label.setWordWrap(True)
        h.addWidget(self.preview)
        h.addWidget(self.frame_label, 1)
        form.addRow(preview_row)
        grid_row = QWidget()
        g = QHBoxLayout(grid_row)
        g.setContentsMargins(0, 0, 0, 0)
        self.rows, self.cols, self.frame_count = (self._int_spin(n, p) for n, p in
                                                  (("atlas_rows", "Rows "), ("atlas_cols", "Cols "),
                                                   ("atlas_frames", "Frames ")))
        for spin in (self.rows, self.cols):
            g.addWidget(spin)
        self.grid_row = grid_row
        form.addRow("Atlas", grid_row)
        # its own row: three spin boxes side by side are wider than the dock is by default
        form.addRow("", self.frame_count)
        self.filter = _combo("texture_filter", FILTERS)
        form.addRow("Filter", self.filter)
        self.fps = self._float_spin("flipbook_fps", 0.01, 1000.0, 2, " fps")
        form.addRow("Speed", self.fps)
        self.start = self._float_spin("flipbook_start", -1e6, 1e6, 3, " s")
        form.addRow("Start", self.start)
        self.loop = _combo("flipbook_loop", LOOP_MODES)
        form.addRow("Loop", self.loop)
        self.timing = _combo("flipbook_timing", TIMINGS)
        self.timing.setToolTip("Play at the flipbook's own fps, or show the frame keyed on flipbook_frame "
                               "(constant keys for hand-timed frames)")
        form.addRow("Timing", self.timing)
        self.blend_frames = QCheckBox("Cross-fade between frames")
        self.blend_frames.setObjectName("flipbook_blend_frames")
        self.blend_frames.setToolTip("On: smooth slow motion. Off: frames switch crisply (pixel art)")
        form.addRow("Blending", self.blend_frames)
        self.blend_mode = _combo("texture_blend_mode", BLEND_MODES)
        self.blend_mode.setToolTip("Additive only adds light: fire, explosions, glows")
        form.addRow("Blend mode", self.blend_mode)
        self.wrap = _combo("texture_wrap", WRAP_MODES)
        form.addRow("Wrap", self.wrap)
        self.billboard_mode = _combo("billboard_mode", BILLBOARD_MODES)
        self.billboard_mode.setToolTip("Spherical: faces the view. Cylindrical: turns about the up axis only")
        form.addRow("Facing", self.billboard_mode)
        self._form = form
        self.rows.valueChanged.connect(lambda v: self._on_grid_edited("rows", v))
        self.cols.valueChanged.connect(lambda v: self._on_grid_edited("cols", v))
        self.frame_count.valueChanged.connect(lambda v: self._on_grid_edited("frame_count", v))
        self.filter.currentIndexChanged.connect(lambda _i: self._set_image(filter=self.filter.currentData()))
        self.fps.valueChanged.connect(lambda v: self._set_flipbook("flipbook_fps", fps=v))
        self.start.valueChanged.connect(lambda v: self._set_flipbook("flipbook_start", start_time_s=v))
        self.loop.currentIndexChanged.connect(lambda _i: self._set_flipbook("", loop=self.loop.currentData()))
        self.timing.currentIndexChanged.connect(lambda _i: self._set_flipbook("", timing=self.timing.currentData()))
        self.blend_frames.toggled.connect(lambda on: self._set_flipbook("", blend_frames=bool(on)))
        self.blend_mode.currentIndexChanged.connect(
            lambda _i: self._set_texture(blend_mode=self.blend_mode.currentData()))
        self.wrap.currentIndexChanged.connect(lambda _i: self._set_texture(wrap=self.wrap.currentData()))
        self.billboard_mode.currentIndexChanged.connect(self._on_billboard_mode_chosen)
        self.shown_frames: tuple[int, int, float] | None = None
        self._preview_rgba: np.ndarray | None = None
        selection.changed.connect(self.refresh)
        self._links = DocumentLinks(self)
        self._links.link(document, [("changed", self.refresh), ("time_changed", self._on_time_changed)])
        self.refresh()

    # ------------------------------------------------------------------ building
    def _int_spin(self, name: str, prefix: str) -> QSpinBox:
        spin = QSpinBox()
        spin.setObjectName(name)
        spin.setRange(1, 4096)
        spin.setPrefix(prefix)
        spin.setKeyboardTracking(False)   # one edit per value typed, not per digit
        return spin

    def _float_spin(self, name: str, low: float, high: float, decimals: int, suffix: str) -> NumberField:
        # A number field (gui.fields): drag to scrub, click to type an expression (the start takes
        # s / ms / f units); one edit per typed value or drag, merged until that session ends.
        spin = NumberField(decimals, 0.1 if decimals >= 2 else 1.0, suffix)
        spin.setObjectName(name)
        spin.setRange(low, high)
        spin.edit_finished.connect(lambda n=name: self._merge.pop(n, None))
        spin.set_target(self.editor_context, None)   # its units follow the document's fps
        return spin

    def set_document(self, document: Document) -> None:
        self.editor_context.set_document(document)  # a no-op when the window already swapped it
        self._links.link(document, [("changed", self.refresh), ("time_changed", self._on_time_changed)])
        self.refresh()

    # ------------------------------------------------------------------ showing
    def active_object(self) -> str | None:
        oid = self.selection.active_object
        if oid in self.document.objects and "texture" in self.document.objects[oid].data:
            return oid
        return None

    def _settings(self, oid: str) -> tuple[TextureSettings, Flipbook, BillboardSettings]:
        data = self.document.objects[oid].data
        return (TextureSettings.from_mapping(data["texture"]), Flipbook.from_mapping(data.get("flipbook")),
                BillboardSettings.from_mapping(data.get("billboard")))

    def refresh(self) -> None:
        oid = self.active_object()
        self.setVisible(oid is not None)
        if oid is None:
            return
        try:
            texture, flipbook, billboard = self._settings(oid)
        except ValueError as error:
            self.asset_label.setText(f"<b>Bad texture settings</b>: {error}")
            return
        asset = self.document.assets.get(texture.asset)
        image_settings = None
        if asset is not None and asset.kind == "image":
            try:
                image_settings = ImageSettings.from_mapping(asset.settings)
            except ValueError as error:
                self.asset_label.setText(f"<b>{texture.asset}</b>: {error}")
        animated = image_settings is not None and self._asset_is_animated(texture.asset)
        self.grid_row.setEnabled(image_settings is not None and not animated)
        self.grid_row.setToolTip("An animated file is packed into a grid when loaded" if animated else
                                 "The atlas grid of the image asset (changes every object using it)")
        if image_settings is not None:
            for spin, value in ((self.rows, image_settings.grid.rows), (self.cols, image_settings.grid.cols),
                                (self.frame_count, image_settings.grid.frame_count)):
                _show_spin(spin, value)
            self.frame_count.setMaximum(image_settings.grid.rows * image_settings.grid.cols)
            _show_combo(self.filter, image_settings.filter)
        _show_spin(self.fps, flipbook.fps)
        _show_spin(self.start, flipbook.start_time_s)
        _show_combo(self.loop, flipbook.loop)
        _show_combo(self.timing, flipbook.timing)
        self.fps.setEnabled(flipbook.timing == "fps")
        self.start.setEnabled(flipbook.timing == "fps")
        self.blend_frames.blockSignals(True)
        self.blend_frames.setChecked(flipbook.blend_frames)
        self.blend_frames.blockSignals(False)
        _show_combo(self.blend_mode, texture.blend_mode)
        _show_combo(self.wrap, texture.wrap)
        is_billboard = self.document.objects[oid].kind == "billboard"
        self._form.setRowVisible(self.billboard_mode, is_billboard)
        if is_billboard:
            _show_combo(self.billboard_mode, billboard.mode)
        self._show_preview(oid, texture, flipbook)

    def _asset_is_animated(self, asset_id: str) -> bool:
        path = self.document.resolve_asset(asset_id)
        try:
            return _animated(str(path), os.stat(path).st_mtime_ns)
        except OSError:
            return False

    def _on_time_changed(self, _time_s: float) -> None:
        oid = self.active_object()
        if oid is None or not self.isVisible():
            return
        try:
            texture, flipbook, _billboard = self._settings(oid)
        except ValueError:
            return
        self._show_preview(oid, texture, flipbook)

    def _flipbook_frame(self, oid: str) -> float:
        found = self.document.curve_for(format_target(oid, "flipbook_frame"))
        if found is not None and len(found[1]):
            return float(found[1].sample([self.document.time_s], fps=self.document.fps)[0])
        return self.document.objects[oid].value("flipbook_frame")[0]

    def _show_preview(self, oid: str, texture: TextureSettings, flipbook: Flipbook) -> None:
        try:
            image = asset_texture(self.document, texture.asset)
        except AssetError as error:
            self.asset_label.setText(f"<b>{texture.asset}</b>: {error}")
            self.preview.clear()
            self.frame_label.setText("")
            self.shown_frames = self._preview_rgba = None
            return
        grid = image.grid
        w, h = image.frame_size_px
        path = self.document.assets[texture.asset].path
        self.asset_label.setText(f"<b>{texture.asset}</b> — {Path(path).name}: {grid.frame_count} frame"
                                 f"{'s' if grid.frame_count != 1 else ''} of {w} × {h} px")
        pairs = flipbook_frame_pairs(flipbook, grid.frame_count, [self.document.time_s], self._flipbook_frame(oid))
        a, b, blend = int(pairs.frame_a[0]), int(pairs.frame_b[0]), float(pairs.blend[0])
        rgba = image.frame_pixels(a).astype(np.float32)
        if blend > 0.0:
            rgba = rgba * (1.0 - blend) + image.frame_pixels(b).astype(np.float32) * blend
        self._preview_rgba = np.ascontiguousarray(np.round(rgba).astype(np.uint8))
        self.shown_frames = (a, b, blend)
        qimage = QImage(self._preview_rgba.data, w, h, 4 * w, QImage.Format.Format_RGBA8888).copy()
        mode = (Qt.TransformationMode.FastTransformation if image.filter == "nearest"
                else Qt.TransformationMode.SmoothTransformation)
        self.preview.setPixmap(QPixmap.fromImage(qimage).scaled(PREVIEW_PX, PREVIEW_PX,
                                                                Qt.AspectRatioMode.KeepAspectRatio, mode))
        self.frame_label.setText(f"Frame {a} of {grid.frame_count}" +
                                 (f", {blend:.0%} of the way to {b}" if blend > 0 else ""))

    def preview_rgba(self) -> np.ndarray | None:
        """The (h, w, 4) uint8 frame the preview shows (frames a and b cross-faded), for tests."""
        return self._preview_rgba

    # ------------------------------------------------------------------ editing
    def _merge_id(self, field: str) -> int:
        if not field:
            return -1
        return self._merge.setdefault(field, next(_merge_ids))

    def _set_flipbook(self, field: str, **changes) -> None:
        """One flipbook setting; ``field`` names the spin box whose typing merges into one step."""
        oid = self.active_object()
        if oid is None or None in changes.values():
            return
        obj = self.document.objects[oid]
        try:
            flipbook = replace(Flipbook.from_mapping(obj.data.get("flipbook")), **changes)
        except ValueError:
            return   # the widgets' ranges keep values valid; a malformed object is shown, not edited
        push_patch(self.undo_stack, self.document, {("objects", oid): with_data(obj, flipbook=flipbook.to_mapping())},
                   f"Flipbook of {obj.name}: {', '.join(changes)}", self._merge_id(field))

    def _set_texture(self, **changes) -> None:
        oid = self.active_object()
        if oid is None or None in changes.values():
            return
        obj = self.document.objects[oid]
        texture = replace(TextureSettings.from_mapping(obj.data["texture"]), **changes)
        push_patch(self.undo_stack, self.document, {("objects", oid): with_data(obj, texture=texture.to_mapping())},
                   f"Texture of {obj.name}: {', '.join(changes)}")

    def _on_billboard_mode_chosen(self, _index: int) -> None:
        oid = self.active_object()
        mode = self.billboard_mode.currentData()
        if oid is None or mode is None or self.document.objects[oid].kind != "billboard":
            return
        obj = self.document.objects[oid]
        billboard = replace(BillboardSettings.from_mapping(obj.data.get("billboard")), mode=mode)
        push_patch(self.undo_stack, self.document, {("objects", oid): with_data(obj, billboard=billboard.to_mapping())},
                   f"{obj.name} faces the camera: {mode}")

    def _image_asset(self):
        oid = self.active_object()
        if oid is None:
            return None, None
        asset_id = TextureSettings.from_mapping(self.document.objects[oid].data["texture"]).asset
        asset = self.document.assets.get(asset_id)
        return (asset_id, asset) if asset is not None and asset.kind == "image" else (None, None)

    def _set_image(self, grid: AtlasGrid | None = None, **changes) -> None:
        asset_id, asset = self._image_asset()
        if asset is None or None in changes.values():
            return
        settings = ImageSettings.from_mapping(asset.settings)
        settings = replace(settings, **({"grid": grid} if grid is not None else {}), **changes)
        what = "atlas grid" if grid is not None else ", ".join(changes)
        push_patch(self.undo_stack, self.document,
                   {("assets", asset_id): replace(asset, settings=settings.to_mapping())}, f"Image {asset_id}: {what}")

    def _on_grid_edited(self, which: str, value: int) -> None:
        _asset_id, asset = self._image_asset()
        if asset is None:
            return
        try:
            old = ImageSettings.from_mapping(asset.settings).grid
        except ValueError:
            return
        rows = value if which == "rows" else old.rows
        cols = value if which == "cols" else old.cols
        if which == "frame_count":
            count = min(value, rows * cols)
        else:
            # A full sheet stays full; a partly filled one keeps its count where it still fits.
            count = rows * cols if old.frame_count == old.rows * old.cols else min(old.frame_count, rows * cols)
        self._set_image(grid=AtlasGrid(rows, cols, count))


__all__ = ["FlipbookPanel", "PREVIEW_PX"]
