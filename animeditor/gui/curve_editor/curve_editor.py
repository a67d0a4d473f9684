"""The curve editor (Blender's Graph Editor) on a pyqtgraph plot: x in frames, y in display units.

Shows the channels of the selected objects or bones (all curves when none is selected; pick some in
the channel list to narrow it down) and frames them when the selection changes; each curve is
evaluated densely from the model in its own colour with the extrapolation dashed (a muted curve
dashed and dim, a locked one grey with greyed keys that cannot be picked; hidden ones not at all),
keys as diamonds and the Bezier handles of the selected keys. Keys and handles drag, and G / S / R
grab, scale and rotate the handles of the selected keys (:mod:`tool`, through the editors' shared
``gui.keys.transform``) with a readout over the plot while they run; the toolbar and the right-click menu set interpolation, easing,
handle type and extrapolation of the selected keys (:mod:`key_actions`), "Normalize" scales each
curve to -1...1 for display only, and the playhead line and the frame axis scrub.

Quaternion rotation tracks of the listed owners are drawn too, as four component curves W X Y Z
sampled from the track (:mod:`tracks`), framed with the curves; they are read-only here (their keys
are not picked, so clicks, box selects and G / S / R leave them; a click on one says where they are
edited), while the channel list's toggles and H / Alt+H apply to them.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QCursor, QPixmapCache
from PySide6.QtWidgets import QGraphicsItem, QGraphicsRectItem, QHBoxLayout, QLabel, QSplitter, QToolButton, QVBoxLayout, QWidget

from animeditor.core import vocabulary as V
from animeditor.core.document import Document
from animeditor.gui.keys import theme
from animeditor.gui.keys import menus as key_menus
from animeditor.gui.curve_editor.channels import CurveChannelList
from animeditor.gui.curve_editor.display import DisplayMap, SampleCache, display_map, unit_scale
from animeditor.gui.context import EditorContext
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.curve_editor.keys import claims_key, handle_key, run_command
from animeditor.gui.keys.channel_flags import set_channel_flag, toggle_channel_flag
from animeditor.gui.curve_editor.layers import (CurveLayerItem, CurvePaths, HandleMarks, KeyLayerItem, KeyMarks,
                                        handle_pen)
from animeditor.gui.curve_editor.framing import frame_curves
from animeditor.gui.curve_editor import tracks as track_view
from animeditor.gui.curve_editor.plot import CurvePlotWidget, CurveViewBox, ScrubAxis
from animeditor.gui.curve_editor.tool import CurveTool

MOUSE_HELP = ("Click: select key · Shift: extend · Ctrl: toggle · drag on empty space (with or without Ctrl): box select\n"
              "Drag a key: move in time and value (whole frames; Alt: free; Shift: lock to one axis)\n"
              "G: grab · S: scale (time about the playhead, value about the keys' middle) · R: rotate handles\n"
              "  while they run: X / Y constrain · type an amount (G Y 0.5) · Ctrl snaps · click or Enter confirms\n"
              "Drag a handle of a selected key: shape the curve (auto handles become aligned, vector free)\n"
              "Esc or right button while dragging: cancel · right click: key menu · wheel: zoom · middle drag: pan\n"
              "Home: frame all · F: frame selected · Delete/X · Ctrl+C/Ctrl+V · T/V/Shift+E/Ctrl+E: key menus\n"
              "H / Shift+H / Alt+H: hide selected / hide others / show all · channel icons: mute, lock, hide, solo\n"
              "Drag the playhead or click the frame axis to scrub")

_NO_KEYS: frozenset = frozenset()  # one object, so "no key selected" hits the caches


class CurveEditor(QWidget):
    """Curve editor for the bottom dock. Its keys are ``bindings.TABLE`` (``keymap_editor``): the
    window's key router calls :meth:`run_command` for a key pressed over it, whatever has focus."""

    keymap_editor = "curve_editor"

    def __init__(self, document: Document, undo_stack, selection, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.undo_stack = undo_stack
        self.selection = selection
        self.normalize = False
        self._displayed: list[str] = []
        self._preview: dict = {}
        self._maps: dict[str, tuple[object, bool, DisplayMap]] = {}
        self._marks: dict[str, tuple] = {}
        self._masks: dict[str, tuple] = {}
        self._selected: dict[str, set[str]] = {}
        self._samples = SampleCache()
        self._tracks_displayed: list[tuple[str, int]] = []   # track components drawn (read-only)
        self._track_samples = track_view.TrackSampleCache()
        self._track_maps: dict[tuple[str, int], tuple] = {}
        self._track_paths_cache: dict[tuple[str, int], tuple] = {}   # component -> (samples, mapping, CurveSamples)
        self._track_marks: dict[tuple[str, int], tuple] = {}
        self._track_pens_cache: dict[tuple[str, int], tuple] = {}
        self._pens: dict[str, tuple] = {}
        self._framed = False
        self._menu = None

        self.tool = CurveTool(self)
        self.view_box = CurveViewBox(self.tool)
        self.plot = CurvePlotWidget(self.view_box, ScrubAxis(self._scrub_to_frame), self)
        self.plot.key_handler = partial(handle_key, self)
        self.plot.claims_key = partial(claims_key, editor=self)
        self.plot.tool = self.tool
        self._style_plot()
        # Qt keeps the layers' device pixmaps in QPixmapCache; its default 10 MB holds two full-size
        # layers, and evicting one another they would be redrawn on every repaint.
        QPixmapCache.setCacheLimit(max(QPixmapCache.cacheLimit(), 96 * 1024))
        plot_item = self.plot.getPlotItem()
        self.static_curves = CurveLayerItem(grid_axes=(plot_item.getAxis("bottom"), plot_item.getAxis("left")))
        self.active_curves = CurveLayerItem(cached=False)
        self.static_keys, self.active_keys = KeyLayerItem(), KeyLayerItem(cached=False)
        for z, item in enumerate((self.static_curves, self.active_curves, self.static_keys, self.active_keys)):
            item.setZValue(10 + z)
            self.view_box.addItem(item, ignoreBounds=True)
        self.playhead = pg.InfiniteLine(angle=90, movable=True, pen=pg.mkPen(theme.PLAYHEAD, width=2),
                                        hoverPen=pg.mkPen(theme.PLAYHEAD.lighter(130), width=3),
                                        label="{value:.0f}", labelOpts={"position": 0.97, "color": "w",
                                                                        "fill": theme.PLAYHEAD, "movable": False})
        self.playhead.setZValue(30)
        self.playhead.sigDragged.connect(self._on_playhead_dragged)
        self.view_box.addItem(self.playhead, ignoreBounds=True)
        self.box_item = QGraphicsRectItem()
        self.box_item.setPen(handle_pen(theme.BOX_EDGE, 1))
        self.box_item.setBrush(theme.BOX_FILL)
        self.box_item.setZValue(40)
        self.box_item.hide()
        self.view_box.addItem(self.box_item, ignoreBounds=True)

        # the running transform's readout, over the plot's top left corner (outside any layout, so
        # its changing text never moves the plot under the mouse)
        # (opaque: a translucent label would make every drag step repaint the plot under it)
        self.readout = QLabel("", self.plot)
        self.readout.setObjectName("transformReadout")
        palette = self.readout.palette()
        palette.setColor(palette.ColorRole.Window, QColor(22, 22, 22))
        palette.setColor(palette.ColorRole.WindowText, theme.SELECTED)
        self.readout.setPalette(palette)
        self.readout.setAutoFillBackground(True)
        font = self.readout.font()
        font.setBold(True)
        self.readout.setFont(font)
        self.readout.setMargin(4)
        self.readout.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents, True)
        self.readout.hide()

        self.empty_label = QLabel("", self.plot)  # why nothing is drawn (see empty_hint)
        self.empty_label.setStyleSheet(f"color: {theme.TEXT_DIM.name()};")
        self.empty_label.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents, True)
        self.empty_label.hide()

        self.channel_list = CurveChannelList(self)
        self.channel_list.shown_changed.connect(self._update_displayed)
        self.channel_list.flag_toggled.connect(self.toggle_flag)
        splitter = QSplitter(Qt.Orientation.Horizontal, self)
        splitter.addWidget(self.channel_list)
        splitter.addWidget(self.plot)
        splitter.setStretchFactor(1, 1)
        splitter.setSizes([250, 800])
        splitter.setHandleWidth(2)
        splitter.setStyleSheet(theme.SPLITTER_STYLE)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(self._build_toolbar())
        layout.addWidget(splitter, 1)
        self.setFocusProxy(self.plot)

        self.view_box.sigXRangeChanged.connect(self._on_range_changed)
        self.view_box.sigResized.connect(self._on_range_changed)
        selection.changed.connect(self._on_selection_changed)
        self._document_links = DocumentLinks(self)  # undone when Qt destroys the widget
        self._document_links.link(document, [
            ("curves_changed", self._rebuild_channels),
            ("objects_changed", self._rebuild_channels),
            ("curve_changed", self._on_curve_changed),
            ("rotation_track_changed", self._on_rotation_track_changed),
            ("time_changed", self._on_time_changed),
            ("settings_changed", self._on_settings_changed),
        ])
        self._on_selection_changed()
        self._on_time_changed(document.time_s)

    # ----------------------------------------------------------------- construction
    def _style_plot(self) -> None:
        self.plot.setBackground(theme.BACKGROUND)
        item = self.plot.getPlotItem()
        item.hideButtons()
        for name in ("left", "bottom"):
            axis = item.getAxis(name)
            axis.setTextPen(theme.TEXT_DIM)
            axis.setPen(theme.GRID_MAJOR)
            # Replaying an axis' labels costs ~1 ms a repaint, a cached pixmap a blit (pyqtgraph
            # invalidates it when the range changes).
            axis.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)

        item.getAxis("left").setWidth(52)
        self.view_box.setMouseEnabled(x=True, y=True)

    def _build_toolbar(self) -> QWidget:
        bar = QWidget(self)
        bar.setObjectName("editorHeader")
        bar.setAttribute(Qt.WidgetAttribute.WA_StyledBackground, True)
        bar.setStyleSheet(theme.HEADER_STYLE)
        row = QHBoxLayout(bar)
        row.setContentsMargins(6, 2, 6, 2)
        ctx = EditorContext(self.document, self.undo_stack, self.selection)
        self._toolbar_menus = []
        for title, build in (("Interpolation", key_menus.interpolation_menu), ("Easing", key_menus.easing_menu),
                             ("Handle Type", key_menus.handle_type_menu),
                             ("Extrapolation", key_menus.extrapolation_menu)):
            button = QToolButton(bar, text=title + " ▾")
            menu = build(button, ctx)
            self._toolbar_menus.append(menu)
            button.setMenu(menu)
            button.setPopupMode(QToolButton.ToolButtonPopupMode.InstantPopup)
            button.setToolTip(f"{title} of the selected keys" if title != "Extrapolation" else
                              "Extrapolation of the selected keys' curves (or the selected objects' curves)")
            row.addWidget(button)
        row.addSpacing(12)
        self.normalize_button = QToolButton(bar, text="Normalize", checkable=True)
        self.normalize_button.setToolTip("Show each curve scaled to -1…1 (display only; edits stay in real units)")
        self.normalize_button.toggled.connect(self.set_normalize)
        row.addWidget(self.normalize_button)
        for title, slot, tip in (("Frame All", self.frame_all, "Fit all shown curves (Home)"),
                                 ("Frame Selected", self.frame_selected, "Fit the selected keys (F)")):
            button = QToolButton(bar, text=title)
            button.setToolTip(tip)
            button.clicked.connect(slot)
            row.addWidget(button)
        row.addStretch(1)
        help_label = QLabel("Mouse & keys (hover)", bar)
        help_label.setToolTip(MOUSE_HELP)
        row.addWidget(help_label)
        return bar

    # ----------------------------------------------------------------- transforms' helpers
    def transform_ended(self) -> None:
        """A transform ended (committed, cancelled, abandoned): give the keyboard back."""
        if getattr(self, "_keyboard_grabbed", False):
            self._keyboard_grabbed = False
            self.plot.releaseKeyboard()

    def set_readout(self, text: str) -> None:
        """The running transform's Δtime / Δvalue (factor, angle) over the plot; "" hides it."""
        if not text:
            self.readout.hide()
            return
        if text != self.readout.text():
            self.readout.setText(text)
            hint = self.readout.sizeHint()
            if hint.width() > self.readout.width() or hint.height() != self.readout.height():
                self.readout.resize(hint.width() + 40, hint.height())  # room to grow: fewer resizes
        if self.readout.isHidden():
            self.readout.move(int(self.plot.getPlotItem().getAxis("left").width()) + 8, 6)
            self.readout.show()
            self.readout.raise_()

    def editable(self, curve_id: str) -> bool:
        """Whether the keys of this curve may be picked and moved (not locked, not hidden)."""
        curve = self.document.curves.get(curve_id)
        return curve is not None and not curve.lock and not curve.hide

    def value_unit(self, curve_ids) -> str:
        """The unit of the shown values of these curves: "°" when all are shown in degrees."""
        if self.normalize:
            return ""
        scales = {unit_scale(self.document.curves[c].target) for c in curve_ids}
        return "°" if scales and all(sc != 1.0 for sc in scales) else ""

    def value_grid_step(self) -> float:
        """The value axis' minor grid step (display units): what Ctrl snaps a moved value to."""
        (_x0, _x1), (y0, y1) = self.view_box.viewRange()
        axis = self.plot.getPlotItem().getAxis("left")
        levels = axis.tickSpacing(y0, y1, max(self.view_box.height(), 1.0))
        return float(levels[-1][0]) if levels else 0.0

    def screen_aspect(self, curve_id: str) -> float:
        """Pixels per second over pixels per value unit of this curve (how R turns its handles on screen)."""
        px_w, px_h = self.view_box.viewPixelSize()  # plot units per pixel
        per_second = self.document.fps / max(px_w, 1e-300)
        per_value = self.mapping(curve_id).scale / max(px_h, 1e-300)
        return per_second / per_value

    # ----------------------------------------------------------------- what is shown
    def displayed_ids(self) -> list[str]:
        """Ids of the curves drawn, in channel-list order."""
        return self._displayed

    def curve(self, curve_id: str):
        """The curve as drawn: the drag preview if one is running, else the document's."""
        return self._preview.get(curve_id) or self.document.curves[curve_id]

    def mapping(self, curve_id: str) -> DisplayMap:
        """Display mapping of a curve (from the document's curve, so it holds still during a drag)."""
        curve = self.document.curves[curve_id]
        hit = self._maps.get(curve_id)
        if hit is not None and hit[0] is curve and hit[1] == self.normalize:
            return hit[2]
        m = display_map(curve, self.normalize)
        self._maps[curve_id] = (curve, self.normalize, m)
        return m

    def marks(self, curve_id: str, original: bool = False) -> KeyMarks:
        """Keys and visible handles of a curve in plot coordinates (cached); of the document's curve
        rather than the drag preview with ``original``."""
        curve = self.document.curves[curve_id] if original else self.curve(curve_id)
        m = self.mapping(curve_id)
        selected = self._selected.get(curve_id, _NO_KEYS)
        hit = self._marks.get((curve_id, original))
        fps = self.document.fps
        if hit is not None and hit[0] is curve and hit[1] == (m, fps) and hit[2] is selected:
            return hit[3]
        mask = self._selected_mask(curve_id, curve, selected)
        idx = np.flatnonzero(mask)
        keys_xy = np.stack([curve.times * fps, m.to_display(curve.values)], axis=1)
        # Blender draws a left handle where the segment before is Bezier, a right one where it starts one.
        bezier = curve.interp == V.BEZIER
        left_idx = idx[(idx == 0) | bezier[np.maximum(idx - 1, 0)]]
        right_idx = idx[bezier[idx]]

        def side(points, types, index):
            xy = np.stack([points[index, 0] * fps, m.to_display(points[index, 1])], axis=1)
            return HandleMarks(keys_xy[index], xy, np.asarray(types)[index], index)

        marks = KeyMarks(keys_xy[:, 0], keys_xy[:, 1], mask,
                         side(curve.handle_left, curve.handle_left_type, left_idx),
                         side(curve.handle_right, curve.handle_right_type, right_idx),
                         locked=bool(curve.lock))
        self._marks[(curve_id, original)] = (curve, (m, fps), selected, marks)
        return marks

    def _selected_mask(self, curve_id: str, curve, selected: set[str]) -> np.ndarray:
        # A drag preview keeps the key_ids tuple of the curve it came from: reuse the mask then.
        hit = self._masks.get(curve_id)
        if hit is not None and hit[0] is curve.key_ids and hit[1] is selected:
            return hit[2]
        mask = np.zeros(len(curve), dtype=bool)
        for kid in selected:
            if kid in curve.key_ids:
                mask[curve.index_of(kid)] = True
        self._masks[curve_id] = (curve.key_ids, selected, mask)
        return mask

    def _pens_for(self, curve_id: str):
        """Curve pens, 1 px (Qt's fast cosmetic stroker: what keeps a hundred long curves cheap to
        redraw); curves with selected keys are stroked thick, as Blender emphasises selected curves.
        A muted curve is drawn dashed and dim, a locked one grey."""
        curve = self.document.curves[curve_id]
        muted, locked = bool(curve.mute), bool(curve.lock)
        emphasised = (bool(self._selected.get(curve_id)) or curve_id in self._preview) and not locked
        token = (curve.target, emphasised, muted, locked)
        hit = self._pens.get(curve_id)
        if hit is not None and hit[0] == token:
            return hit[1], hit[2], emphasised
        color = QColor(theme.curve_color(self.document, curve_id))
        if locked:
            grey = int(0.3 * color.red() + 0.59 * color.green() + 0.11 * color.blue())
            color = QColor(grey, grey, grey).darker(130)
        if muted:
            color.setAlpha(110)
        pen = handle_pen(color, 1.0, dashed=muted)
        dashed = handle_pen(QColor(color.red(), color.green(), color.blue(), min(color.alpha(), 170)), 1.0, True)
        self._pens[curve_id] = (token, pen, dashed)
        return pen, dashed, emphasised

    # ----------------------------------------------------------------- drawing
    def refresh(self, static: bool = True, active: bool = True) -> None:
        """Rebuild the layers' contents (samples and marks come from caches when unchanged).

        The static layers hold the curves not being dragged and, of the dragged ones, the keys that
        stay put; the active layers hold the dragged curves and their moving keys and handles."""
        (x0, x1), _ = self.view_box.viewRange()
        margin = (x1 - x0) * 0.02
        count = int(max(self.view_box.width(), 100)) + 2
        fps = self.document.fps
        moving = [c for c in self._displayed if c in self._preview]
        span = (x0 - margin, x1 + margin, count, fps)
        if static:
            still = [c for c in self._displayed if c not in self._preview]
            tracks = self._tracks_displayed
            self.static_curves.set_curves(self._track_paths(*span) + self._paths(still, *span))
            self.static_keys.set_marks([self.track_marks(c) for c in tracks] + [self.marks(c) for c in still]
                                       + [self.marks(c, original=True) for c in moving],
                                       ["all"] * (len(tracks) + len(still)) + ["unselected"] * len(moving))
        if active:
            self.active_curves.set_curves(self._paths(moving, *span))
            self.active_keys.set_marks([self.marks(c) for c in moving], ["selected"] * len(moving))

    def _paths(self, curve_ids, first_frame: float, last_frame: float, count: int, fps: float) -> list[CurvePaths]:
        items = [(c, self.curve(c), self.mapping(c)) for c in curve_ids]
        out = []
        for cid, samples in zip(curve_ids, self._samples.get_many(items, fps, first_frame, last_frame, count)):
            pen, dashed, thick = self._pens_for(cid)
            out.append(CurvePaths(samples.solid, samples.dashed, pen, dashed, thick))
        return out

    # ----------------------------------------------------------------- quaternion tracks (read-only)
    def displayed_tracks(self) -> list[tuple[str, int]]:
        """The rotation-track components drawn, ``(track id, 0..3)`` for w x y z, in list order."""
        return list(self._tracks_displayed)

    def track_mapping(self, component: tuple[str, int]) -> DisplayMap:
        """Display mapping of a track component (unitless; "Normalize" scales it to -1...1)."""
        track = self.document.rotation_tracks[component[0]]
        hit = self._track_maps.get(component)
        if hit is not None and hit[0] is track and hit[1] == self.normalize:
            return hit[2]
        m = track_view.component_map(track, component[1], self.normalize)
        self._track_maps[component] = (track, self.normalize, m)
        return m

    def track_samples(self, component: tuple[str, int]):
        """The component as drawn now (``display.CurveSamples``: plot coordinates), over the current view."""
        (x0, x1), _ = self.view_box.viewRange()
        margin = (x1 - x0) * 0.02
        count = int(max(self.view_box.width(), 100)) + 2
        return self._track_component(component, x0 - margin, x1 + margin, count, self.document.fps)[0]

    def _track_component(self, component, first_frame, last_frame, count, fps):
        tid, k = component
        track = self.document.rotation_tracks[tid]
        samples = self._track_samples.get(tid, track, fps, first_frame, last_frame, count)
        mapping = self.track_mapping(component)
        hit = self._track_paths_cache.get(component)
        if hit is not None and hit[0] is samples and hit[1] == mapping:   # the same view: the same paths
            return hit[2], track
        drawn = track_view.component_samples(samples, k, mapping)
        self._track_paths_cache[component] = (samples, mapping, drawn)
        return drawn, track

    def track_marks(self, component: tuple[str, int]) -> KeyMarks:
        """A track component's keys in plot coordinates (no handles; selected where the dope sheet
        selected them: the selection holds ``(track id, key id)`` pairs for track keys)."""
        tid, k = component
        track = self.document.rotation_tracks[tid]
        mapping, fps = self.track_mapping(component), self.document.fps
        # the selection's (track id, key id) pairs are the dope sheet's track keys (``_selected`` by id)
        selected = self._selected.get(tid, _NO_KEYS) if tid not in self.document.curves else _NO_KEYS
        hit = self._track_marks.get(component)
        if hit is not None and hit[0] is track and hit[1] == (mapping, fps) and hit[2] is selected:
            return hit[3]
        marks = track_view.component_marks(track, k, mapping, fps, selected)
        self._track_marks[component] = (track, (mapping, fps), selected, marks)
        return marks

    def _track_paths(self, first_frame: float, last_frame: float, count: int, fps: float) -> list[CurvePaths]:
        out = []
        for component in self._tracks_displayed:
            samples, track = self._track_component(component, first_frame, last_frame, count, fps)
            pen, dashed = self._track_pens(component, track)
            out.append(CurvePaths(samples.solid, samples.dashed, pen, dashed))
        return out

    def _track_pens(self, component, track):
        """A component's pens (cached): its colour, dashed and dim when muted, grey when locked."""
        token = (track.target, bool(track.mute), bool(track.lock))
        hit = self._track_pens_cache.get(component)
        if hit is not None and hit[0] == token:
            return hit[1], hit[2]
        color = QColor(track_view.component_color(self.document, *component))
        if track.lock:
            grey = int(0.3 * color.red() + 0.59 * color.green() + 0.11 * color.blue())
            color = QColor(grey, grey, grey).darker(130)
        if track.mute:
            color.setAlpha(110)
        dashed = QColor(color.red(), color.green(), color.blue(), min(color.alpha(), 170))
        pens = (handle_pen(color, 1.0, dashed=bool(track.mute)), handle_pen(dashed, 1.0, True))
        self._track_pens_cache[component] = (token, *pens)
        return pens

    def track_key_at(self, scene_pos: QPointF, radius_px: float = 7.0) -> tuple[str, int] | None:
        """The drawn track component with a key within ``radius_px`` of ``scene_pos``, or None."""
        for component in self._tracks_displayed:
            marks = self.track_marks(component)
            if not len(marks.x):
                continue
            sx, sy = self.data_to_scene(marks.x, marks.y)
            if float(np.min(np.hypot(sx - scene_pos.x(), sy - scene_pos.y()))) <= radius_px:
                return component
        return None

    def _on_rotation_track_changed(self, _track_id: str) -> None:
        # a track added, removed, re-keyed or its flags changed: list again (cheap: rows only)
        self._rebuild_channels()

    def set_preview(self, curves: dict) -> None:
        """Draw these curves instead of the document's (a drag in progress); ``{}`` ends it."""
        moved_set = set(curves) != set(self._preview)
        self._preview = dict(curves)
        self.refresh(static=moved_set, active=True)

    def show_box(self, rect: QRectF | None) -> None:
        if rect is None:
            self.box_item.hide()
        else:
            self.box_item.setRect(rect.normalized())
            self.box_item.show()

    def data_to_scene(self, x, y):
        """Plot coordinates (arrays) to scene pixels."""
        self.view_box.updateMatrix()  # pyqtgraph applies a new range lazily
        t = self.view_box.childGroup.sceneTransform()
        return x * t.m11() + y * t.m21() + t.dx(), x * t.m12() + y * t.m22() + t.dy()

    def scene_to_data(self, scene_pos: QPointF) -> QPointF:
        return self.view_box.mapSceneToView(scene_pos)

    def plot_pos(self, frame: float, display_value: float):
        """Widget position (in ``self.plot.viewport()``) of a plot point; tests aim with it."""
        return self.plot.mapFromScene(self.view_box.mapViewToScene(QPointF(frame, display_value)))

    def key_pos(self, curve_id: str, key_id: str):
        curve = self.curve(curve_id)
        i = curve.index_of(key_id)
        return self.plot_pos(float(curve.times[i]) * self.document.fps,
                             float(self.mapping(curve_id).to_display(curve.values[i])))

    def handle_pos(self, curve_id: str, key_id: str, side: str):
        curve = self.curve(curve_id)
        t, v = (curve.handle_left if side == "left" else curve.handle_right)[curve.index_of(key_id)]
        return self.plot_pos(float(t) * self.document.fps, float(self.mapping(curve_id).to_display(v)))

    # ----------------------------------------------------------------- commands and channel toggles
    def run_command(self, command: str) -> bool:
        """Run a command of ``bindings.TABLE`` (the key router's entry); True if it was one."""
        return run_command(self, command)

    def toggle_flag(self, targets, flag: str) -> None:
        """Toggle ``mute`` / ``lock`` / ``hide`` of channels (``("curves", id)`` keys or owners):
        one undo step (the channel-flags command)."""
        toggle_channel_flag(EditorContext(self.document, self.undo_stack, self.selection), list(targets), flag)

    def _chosen_curves(self) -> set[str]:
        # what H hides: the curves picked in the channel list and those with selected keys
        return set(self.channel_list.picked()) | {c for c, ids in self._selected.items() if ids}

    def hide_curves(self, selected: bool = True) -> bool:
        """H: hide the selected curves (picked in the list or with selected keys) and the picked
        rotation tracks; Shift+H (``selected=False``): hide the other shown ones. One undo step;
        False if none."""
        chosen = self._chosen_curves()
        picked_tracks = {c[0] for c in self.channel_list.picked_tracks()}
        targets = [("curves", c) for c in self._displayed if (c in chosen) == selected]
        targets += [("rotation_tracks", t) for t in dict.fromkeys(c[0] for c in self._tracks_displayed)
                    if (t in picked_tracks) == selected]
        if not targets:
            return False
        return set_channel_flag(EditorContext(self.document, self.undo_stack, self.selection), targets, "hide", True)

    def reveal_curves(self) -> bool:
        """Alt+H: show every hidden curve and rotation track of the list (one undo step); False if
        none was hidden."""
        doc = self.document
        hidden = [("curves", c) for c in self.channel_list.listed_ids() if c in doc.curves and doc.curves[c].hide]
        hidden += [("rotation_tracks", t) for t in dict.fromkeys(c[0] for c in self.channel_list.listed_tracks())
                   if t in doc.rotation_tracks and doc.rotation_tracks[t].hide]
        if not hidden:
            return False
        return set_channel_flag(EditorContext(doc, self.undo_stack, self.selection), hidden, "hide", False)

    # ----------------------------------------------------------------- model and selection
    def _rebuild_channels(self, *args) -> None:
        self.tool.abandon_if_stale()
        self.channel_list.rebuild(self.document, self.selection.objects, self.selection.bones)

    def _update_displayed(self) -> None:
        was_empty = not self._displayed and not self._tracks_displayed
        self._displayed = self.channel_list.shown_ids()
        self._tracks_displayed = self.channel_list.shown_tracks()
        tracks_alive = set(self.document.rotation_tracks)
        self._track_samples.forget(tracks_alive)
        self._track_maps = {c: v for c, v in self._track_maps.items() if c[0] in tracks_alive}
        shown = set(self._tracks_displayed)
        self._track_paths_cache = {c: v for c, v in self._track_paths_cache.items() if c in shown}
        self._track_marks = {c: v for c, v in self._track_marks.items() if c in shown}
        alive = set(self.document.curves)
        self._preview = {c: v for c, v in self._preview.items() if c in alive}
        for cache in (self._maps, self._marks, self._masks, self._pens):
            for key in [k for k in cache if (k[0] if isinstance(k, tuple) else k) not in alive]:
                del cache[key]
        self._samples.forget(alive)
        self.refresh()
        self._update_empty_hint()
        if was_empty and (self._displayed or self._tracks_displayed) and self.isVisible():
            self.frame_all()

    def empty_hint(self) -> str:
        """Why nothing is drawn ("" when something is): no curves or rotation tracks for the
        selection, or every listed one hidden."""
        if self._displayed or self._tracks_displayed:
            return ""
        if self.channel_list.listed_ids() or self.channel_list.listed_tracks():
            return "Every listed curve is hidden (Alt+H shows them; the eye icons one by one)"
        owners = [self.document.objects[o].name or o for o in self.selection.objects if o in self.document.objects]
        if not owners:
            return "No animation curves in this document"
        names = ", ".join(owners[:3]) + ("…" if len(owners) > 3 else "")
        return f"No curves for {names} · key a property with I to make one"

    def _update_empty_hint(self) -> None:
        text = self.empty_hint()
        hint = self.empty_label
        hint.setText(text)
        hint.setVisible(bool(text))
        if text:
            hint.adjustSize()
            hint.move(max((self.plot.width() - hint.width()) // 2, 0), max(self.plot.height() // 2 - 30, 0))
            hint.raise_()

    def _on_curve_changed(self, curve_id: str) -> None:
        self.tool.abandon_if_stale()
        self.channel_list.refresh_states()
        if self.channel_list.shown_ids() != self._displayed:  # a channel was hidden or shown
            self._update_displayed()
            return
        if curve_id in self._displayed and curve_id in self.document.curves:
            self.refresh(static=curve_id not in self._preview, active=curve_id in self._preview)

    def _on_selection_changed(self) -> None:
        selected: dict[str, set[str]] = {}
        for cid, kid in self.selection.keys:
            selected.setdefault(cid, set()).add(kid)
        old = self._selected
        self._selected = {c: (old[c] if old.get(c) == s else s) for c, s in selected.items()}
        listed_for = (tuple(self.selection.objects), tuple(self.selection.bones))
        if getattr(self, "_listed_for", None) != listed_for:
            first = not hasattr(self, "_listed_for")
            self._listed_for = listed_for
            self._rebuild_channels()
            if not first:  # follow the selection: frame the newly listed curves
                if self.isVisible():
                    self.frame_all()
                else:
                    self._framed = False  # frame them when shown
        else:
            self.refresh()

    def _on_time_changed(self, time_s: float) -> None:
        self.playhead.setValue(time_s * self.document.fps)

    def _on_settings_changed(self) -> None:
        self._on_time_changed(self.document.time_s)
        self.refresh()

    def _on_range_changed(self, *args) -> None:
        self.refresh()

    def _on_playhead_dragged(self, line) -> None:
        self._scrub_to_frame(line.value())

    def _scrub_to_frame(self, frame: float) -> None:
        self.document.set_frame(round(frame))
        self._on_time_changed(self.document.time_s)  # snap the line even if the time did not change

    def set_normalize(self, on: bool) -> None:
        """Show curves scaled to -1...1 (display only)."""
        if self.normalize_button.isChecked() != on:
            self.normalize_button.setChecked(on)
            return
        self.normalize = bool(on)
        self.refresh()
        self.frame_all()

    def resizeEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().resizeEvent(event)
        self._update_empty_hint()

    def showEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().showEvent(event)
        if not self._framed:
            self._framed = True
            self.frame_all()

    # ----------------------------------------------------------------- framing
    def frame_all(self) -> None:
        """Fit every shown curve and rotation-track component (Home)."""
        fps = self.document.fps
        extra = [track_view.frame_points(self.document.rotation_tracks[c[0]], c[1], self.track_mapping(c), fps)
                 for c in self._tracks_displayed]
        frame_curves(self, self._displayed, selected_only=False, extra=extra)

    def frame_selected(self) -> None:
        """Fit the selected keys and their handles (F); everything when no key is selected."""
        if not frame_curves(self, [c for c in self._displayed if self._selected.get(c)], selected_only=True):
            self.frame_all()

    def start_modal_transform(self, kind: str) -> bool:
        """G (``"move"``) or S (``"scale"``): the selected keys follow the mouse from where it is
        (where it last moved over the plot, else the cursor)."""
        viewport = self.plot.viewport()
        scene_pos = self.plot.last_scene_pos
        if scene_pos is None or not viewport.rect().contains(self.plot.mapFromScene(scene_pos)):
            scene_pos = self.plot.mapToScene(viewport.mapFromGlobal(QCursor.pos()))
        if not self.tool.start_transform(kind, QPointF(scene_pos)):
            return False
        # Blender's modal transform takes every key until it ends, wherever focus was: the plot
        # grabs the keyboard (the window's key router leaves a grabbing widget its keys)
        self.plot.setFocus()
        self.plot.grabKeyboard()
        self._keyboard_grabbed = True
        return True

    def context_menu(self, screen_pos) -> None:
        self._menu = key_menus.key_context_menu(self, EditorContext(self.document, self.undo_stack, self.selection))
        self._menu.popup(screen_pos if screen_pos is not None else QCursor.pos())
