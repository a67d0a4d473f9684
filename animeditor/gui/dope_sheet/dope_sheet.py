"""The dope sheet / timeline: every animated channel as a row of keys, grouped by object.

``DopeSheet(document, undo_stack, selection)`` is a header (the "Only Selected" filter, frame all,
key-colour legend), the channel list (:mod:`channels`, with the mute and lock toggles), the key
canvas with its ruler and tools (:mod:`canvas`) and a vertical scroll bar. It listens to the model:
the row layout is rebuilt only when curves or objects are added or removed (or a group collapses,
or the filter's selection changes); a changed curve or a time change only repaints, and painting
reuses per-curve caches and, on a time change, the cached key layers. Rotation tracks (quaternion
rotations) have rows too, and every key tool works on their keys (``track_keys``).

It follows the selection: selecting an object (or a bone) expands its group and scrolls it into
view; "Only Selected" (on by default, as Blender's) hides the other objects' rows. Its first view
shows the whole frame range, the last frame included, and keeps doing so as the dock is resized
until the user zooms or pans. Keys: ``keymap_editor`` names its table (``bindings``) and the
window's router calls ``run_command`` for keys pressed over it.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QHBoxLayout, QScrollBar, QSplitter, QToolButton, QVBoxLayout, QWidget

from animeditor.core.document import Document
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.keys import theme
from animeditor.gui.dope_sheet.canvas import DopeSheetCanvas
from animeditor.gui.dope_sheet.channels import ChannelList
from animeditor.gui.dope_sheet.view import DopeSheetView
from animeditor.gui.keys.legend import KeyLegend
from animeditor.gui.keys.time_ruler import RULER_HEIGHT_PX

TOOLS_HELP = ("Click: select key · Shift: extend · Ctrl: toggle · drag empty space: box select\n"
              "Drag keys: move (whole frames; Alt: free) · G: grab · S: scale about the playhead · Esc: cancel\n"
              "Delete/X: delete · Ctrl+C/Ctrl+V: copy/paste at the playhead · I: insert keys · A / Alt+A: select all / none\n"
              "Ruler: scrub · wheel: zoom · Shift+wheel: scroll rows · middle drag: pan · Home: frame all · "
              ".: frame selected\n"
              "Channel list: the checkbox mutes a channel (or an object's), the padlock locks its keys")


class DopeSheet(QWidget):
    """Dope sheet widget for the bottom dock; keys pressed over it run its binding table's commands."""

    keymap_editor = "dope_sheet"

    def __init__(self, document: Document, undo_stack, selection, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.undo_stack = undo_stack
        self.selection = selection
        self.view = DopeSheetView(document, selection)

        header = QWidget(self)
        header.setObjectName("editorHeader")
        header.setAttribute(Qt.WidgetAttribute.WA_StyledBackground, True)
        header.setStyleSheet(theme.HEADER_STYLE)
        bar = QHBoxLayout(header)
        bar.setContentsMargins(6, 2, 6, 2)
        self.only_selected_button = QToolButton(header, text="Only Selected", checkable=True)
        self.only_selected_button.setChecked(self.view.only_selected)
        self.only_selected_button.setToolTip("Show only the channels of the selected objects and bones "
                                             "(every channel while nothing is selected)")
        self.only_selected_button.toggled.connect(self._on_only_selected_toggled)
        frame_all = QToolButton(header, text="Frame All")
        frame_all.setToolTip("Fit all keys in view (Home)")
        header.setToolTip(TOOLS_HELP)
        bar.addWidget(self.only_selected_button)
        bar.addWidget(frame_all)
        bar.addStretch(1)
        bar.addWidget(KeyLegend(header))

        self.channels = ChannelList(self.view, undo_stack, self)
        self.canvas = DopeSheetCanvas(self.view, undo_stack, self)
        frame_all.clicked.connect(self.canvas.frame_all)
        self.scrollbar = QScrollBar(Qt.Orientation.Vertical, self)
        self.scrollbar.valueChanged.connect(self._on_scrollbar_moved)
        right = QWidget(self)
        right_layout = QHBoxLayout(right)
        right_layout.setContentsMargins(0, 0, 0, 0)
        right_layout.setSpacing(0)
        right_layout.addWidget(self.canvas, 1)
        right_layout.addWidget(self.scrollbar)
        self.splitter = QSplitter(Qt.Orientation.Horizontal, self)
        self.splitter.addWidget(self.channels)
        self.splitter.addWidget(right)
        self.splitter.setStretchFactor(1, 1)
        self.splitter.setSizes([190, 800])
        self.splitter.setHandleWidth(2)
        self.splitter.setStyleSheet(theme.SPLITTER_STYLE)
        self.splitter.splitterMoved.connect(self._on_splitter_moved)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(header)
        layout.addWidget(self.splitter, 1)
        self.setFocusProxy(self.canvas)

        self.canvas.view_changed.connect(self._on_canvas_view_changed)
        self.channels.view_changed.connect(self._on_view_changed)
        self.channels.layout_changed.connect(self._on_layout_changed)
        selection.changed.connect(self._on_selection_changed)
        selection.objects_changed.connect(self._on_selected_owner_changed)
        selection.bones_changed.connect(self._on_selected_owner_changed)
        self._document_links = DocumentLinks(self)  # undone when Qt destroys the widget
        self._document_links.link(document, [
            ("curves_changed", self._on_layout_changed),
            ("objects_changed", self._on_layout_changed),
            ("curve_changed", self._on_curve_changed),
            ("rotation_track_changed", self._on_rotation_track_changed),
            ("time_changed", self._on_time_changed),
            ("settings_changed", self._on_settings_changed),
        ])
        self._owner_changed = False
        self._auto_fit = True   # fit the frame range on each resize until the user zooms or pans
        self._fitted_axis: tuple[float, float] | None = None
        self.view.rebuild()

    # ----------------------------------------------------------------- model and selection
    def _on_layout_changed(self, *args) -> None:
        self.canvas.abandon_stale_transform()
        self.view.rebuild()
        self._on_view_changed()

    def _on_curve_changed(self, curve_id: str) -> None:
        self.canvas.abandon_stale_transform()
        self.view.selection_changed()  # masks are per curve object; a new curve needs new ones
        self.canvas.update()
        self.channels.update()   # its toggles show the curve's flags

    def _on_rotation_track_changed(self, _track_id: str) -> None:
        self.canvas.abandon_stale_transform()
        if frozenset(self.document.rotation_tracks) != self.view.track_ids_laid_out:
            self._on_layout_changed()    # a track added or removed: its row comes or goes
            return
        self.view.selection_changed()  # masks are per track object, as per curve
        self.canvas.update()
        self.channels.update()   # the track's row and its group's toggles

    def _on_time_changed(self, time_s: float) -> None:
        self.canvas.update()
        self.channels.update(0, 0, self.channels.width(), RULER_HEIGHT_PX)

    def _on_settings_changed(self) -> None:
        self.canvas.update()
        self.channels.update()

    def _on_selection_changed(self) -> None:
        self.view.selection_changed()
        if self._owner_changed:  # objects or bones (not only keys): the filter's rows, then reveal
            self._owner_changed = False
            if self.view.only_selected:
                self.view.rebuild()
            self._reveal_selected()
            self._on_view_changed()
        self.canvas.update()
        self.channels.update()

    def _on_selected_owner_changed(self) -> None:
        # Selection emits objects_changed / bones_changed before changed: act once, in changed.
        self._owner_changed = True

    def _reveal_selected(self) -> None:
        """Bring the selected object's (or bone's) rows into view, expanded."""
        owner = self.selection.active_owner
        if owner is not None:
            self.view.reveal(owner, max(self.canvas.height() - RULER_HEIGHT_PX, 0))

    def _on_only_selected_toggled(self, checked: bool) -> None:
        self.view.only_selected = checked
        self.canvas.abandon_stale_transform()
        self.view.rebuild()
        self._reveal_selected()
        self._on_view_changed()

    # ----------------------------------------------------------------- keys
    def run_command(self, command: str) -> bool:
        """Run a command of the dope sheet's binding table (``gui.dope_sheet.bindings``)."""
        return self.canvas.run_command(command)

    # ----------------------------------------------------------------- scrolling
    def _on_view_changed(self) -> None:
        visible = max(self.canvas.height() - RULER_HEIGHT_PX, 0)
        self.view.clamp_scroll(visible)
        self.scrollbar.blockSignals(True)
        self.scrollbar.setRange(0, max(0, self.view.index.height_px - visible))
        self.scrollbar.setPageStep(max(visible, 1))
        self.scrollbar.setSingleStep(20)
        self.scrollbar.setValue(self.view.scroll_px)
        self.scrollbar.blockSignals(False)
        self.canvas.update()
        self.channels.update()

    def _on_scrollbar_moved(self, value: int) -> None:
        self.view.scroll_px = value
        self.canvas.update()
        self.channels.update()

    def fit_frame_range(self) -> None:
        """Show the whole frame range, its first and last frames included (the first view)."""
        doc = self.document
        axis = self.view.axis
        axis.fit(doc.frame_start, doc.frame_end, max(self.canvas.width(), 200))
        self._fitted_axis = (axis.left_frame, axis.px_per_frame)
        self._on_view_changed()

    def _still_auto_fit(self) -> bool:
        """Whether the view is still the fitted first view (nobody zoomed, panned or set the axis)."""
        axis = self.view.axis
        if self._fitted_axis is not None and self._fitted_axis != (axis.left_frame, axis.px_per_frame):
            self._auto_fit = False
        return self._auto_fit

    def _on_canvas_view_changed(self) -> None:
        self._auto_fit = False   # the user zoomed or panned: keep their view
        self._on_view_changed()

    def _on_splitter_moved(self, *_args) -> None:
        if self.isVisible() and self._still_auto_fit():
            self.fit_frame_range()

    def showEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().showEvent(event)
        if self._still_auto_fit():
            self.fit_frame_range()
        self._on_view_changed()

    def resizeEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().resizeEvent(event)
        if self.isVisible() and self._still_auto_fit():
            self.fit_frame_range()
        self._on_view_changed()
