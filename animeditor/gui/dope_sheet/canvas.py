"""The dope sheet's key area: painting (see ``dope_sheet_paint``) and the mouse/keyboard tools.

Tools, as in Blender's Dope Sheet: click selects a key (the keys under a summary diamond), Shift
extends, Ctrl toggles; dragging on empty space box-selects; dragging a key moves the selected keys
in time, snapped to whole frames unless Alt is held; ``G`` grabs and ``S`` scales the selected keys
about the playhead (click or Enter confirms, Esc or right-click cancels); the ruler scrubs; the wheel
zooms time about the cursor, Shift+wheel scrolls the rows, Ctrl+wheel and middle drag pan.
Keys of locked channels do not move (they are greyed, and the status bar says which channel is locked).
Rotation tracks' keys (their own rows, and in their group's summary) take every one of these tools
with the curve keys (``track_keys``).
Drags, G and S run the editors' shared ``gui.keys.transform.KeyTransform`` (``track_keys.SheetTransform``:
the track keys too); :class:`DopeSheetConversion`
turns mouse x into the edit (whole frames unless Alt) and previews it as ``view.preview`` (where the
selected diamonds are drawn); the release, click or Enter pushes one undo command.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QPoint, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QCursor, QPainter
from PySide6.QtWidgets import QWidget

from animeditor.core.curves import retime
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.dope_sheet import track_keys
from animeditor.gui.dope_sheet.bindings import TABLE
from animeditor.gui.dope_sheet.paint import KEY_RADIUS_PX, KeyLayers, paint_key_area
from animeditor.gui.dope_sheet.view import DopeSheetView
from animeditor.core.channel_flags import locked_message
from animeditor.gui.commands import locked_channel_listeners
from animeditor.gui.context import EditorContext
from animeditor.gui.keys.menus import KeyMenuActions, key_context_menu
from animeditor.gui.keys.time_ruler import RULER_HEIGHT_PX
from animeditor.gui.keys.transform import MOVE, SCALE, KeyTransform

_DRAG_START_PX = 3
_HIT_PX = KEY_RADIUS_PX + 2.5
_TOOL_KEYS = {Qt.Key.Key_Escape, Qt.Key.Key_Return, Qt.Key.Key_Enter}


def tell_locked(document, channels) -> None:
    """Say which channels are locked, as ``push_patch`` does (the main window's status bar listens)."""
    message = locked_message(document, channels)
    for listener in list(locked_channel_listeners):
        try:
            listener(message)
        except RuntimeError:  # its window was closed
            pass


class DopeSheetConversion:
    """The dope sheet's step of a :class:`KeyTransform`: mouse x to a move by whole frames (Alt:
    free) or to a time scale about the playhead (the factor: how much farther from the playhead the
    mouse is than where it started; scaled keys snap to frames unless Alt); the preview is where
    the selected diamonds are drawn (``view.preview``; a plain shift for a move, which the key
    layers draw by blitting the selected layer further along)."""

    def __init__(self, canvas: "DopeSheetCanvas") -> None:
        self.canvas = canvas

    def edit_for(self, transform: KeyTransform, pos: QPointF, modifiers) -> retime.Retime:
        canvas = self.canvas
        doc = canvas.document
        snap = not modifiers & Qt.KeyboardModifier.AltModifier
        if transform.kind == MOVE:
            dframes = (pos.x() - transform.start_pos.x()) / canvas.view.axis.px_per_frame
            if snap:
                dframes = float(round(dframes))
            return retime.Move(dframes / doc.fps, fps=doc.fps)
        x_pivot = canvas.frame_to_x(doc.frame)
        reference = transform.start_pos.x() - x_pivot
        if abs(reference) < 8:  # started on the playhead: measure from 100 px away instead
            reference = 100.0
        factor = max((pos.x() - x_pivot) / reference, 0.01)
        return retime.Scale(doc.time_s, factor, snap_fps=doc.fps if snap else None)

    def show(self, transform: KeyTransform) -> None:
        view = self.canvas.view
        view.preview = transform.map_frames if transform.running else None
        view.preview_shift_frames = transform.shift_frames if transform.running else None
        self.canvas.update()


class DopeSheetCanvas(QWidget):
    """Keys, ruler and playhead of the dope sheet, with its tools."""

    view_changed = Signal()  # zoom, pan or vertical scroll changed

    def __init__(self, view: DopeSheetView, stack, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.view = view
        self.document = view.document
        self.selection = view.selection
        self.stack = stack
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setMouseTracking(True)  # G/S follow the mouse without a button held
        self.setAttribute(Qt.WidgetAttribute.WA_OpaquePaintEvent, True)
        self.setMinimumSize(200, RULER_HEIGHT_PX + 40)
        self._mode: str | None = None   # scrub | pan | press_key | box | cancelled (while no transform runs)
        self.transform: KeyTransform | None = None  # a running drag, G or S
        self._press = QPointF()
        self._last_pan = QPointF()
        self._last_mouse: QPointF | None = None
        self._press_pairs: list[tuple[str, str]] = []
        self._box: QRectF | None = None
        self._menu = None
        self._layers = KeyLayers()

    # ----------------------------------------------------------------- mapping (tests use these)
    def frame_to_x(self, frame: float) -> float:
        return float(self.view.axis.frame_to_x(frame))

    def x_to_frame(self, x: float) -> float:
        return float(self.view.axis.x_to_frame(x))

    def row_y(self, curve_id: str, kind: str = "channel") -> float:
        """Widget y of the centre of the channel row of ``curve_id`` (``kind="track"``: of the rotation
        track ``curve_id``'s row; ``"object"``: of the group row holding it)."""
        row = self.view.index.find(curve_id, kind)
        if row is None:
            raise KeyError(f"no {kind} row shows channel {curve_id!r} (collapsed or filtered out?)")
        return RULER_HEIGHT_PX + row.center_px - self.view.scroll_px

    def key_pos(self, curve_id: str, key_id: str) -> QPoint:
        """Widget position of a key's diamond in its channel row (a rotation track's key in the
        track's row when ``curve_id`` is a track's id)."""
        track = curve_id not in self.document.curves
        channel = self.document.rotation_tracks[curve_id] if track else self.document.curves[curve_id]
        frame = float(channel.times[channel.index_of(key_id)]) * self.document.fps
        return QPoint(round(self.frame_to_x(frame)), round(self.row_y(curve_id, "track" if track else "channel")))

    # ----------------------------------------------------------------- hit tests
    def keys_at(self, pos: QPointF) -> list[tuple[str, str]]:
        """The key under ``pos`` (nearest within a few pixels), or every key under a summary diamond."""
        i = self.view.index.row_at(pos.y() - RULER_HEIGHT_PX + self.view.scroll_px)
        if i is None:
            return []
        row = self.view.rows[i]
        tol = _HIT_PX / self.view.axis.px_per_frame
        frame = self.x_to_frame(pos.x())
        hits = self.view.keys_and_frames(row, frame - tol, frame + tol)
        if not hits:
            return []
        nearest = min(hits, key=lambda hit: abs(hit[1] - frame))
        if row.kind != "object":
            return [nearest[0]]
        best = abs(nearest[1] - frame)
        return [pair for pair, f in hits if abs(abs(f - frame) - best) < 1e-6]

    def keys_in_rect(self, rect: QRectF) -> list[tuple[str, str]]:
        """Keys whose diamonds' centres lie in ``rect`` (widget coordinates)."""
        rect = rect.normalized()
        y0 = rect.top() - RULER_HEIGHT_PX + self.view.scroll_px
        y1 = rect.bottom() - RULER_HEIGHT_PX + self.view.scroll_px
        f0, f1 = self.x_to_frame(rect.left()), self.x_to_frame(rect.right())
        out = []
        for i in self.view.index.visible(y0, y1 + 1):
            row = self.view.rows[i]
            if y0 <= row.center_px <= y1:
                out += self.view.keys_in_frames(row, f0, f1)
        return out

    # ----------------------------------------------------------------- painting
    def paintEvent(self, event) -> None:  # noqa: N802 - Qt override
        painter = QPainter(self)
        paint_key_area(painter, self.view, self._layers, self.width(), self.height(), self._box, self._hint())
        painter.end()

    def _hint(self) -> str | None:
        t = self.transform
        return t.describe() if t is not None and t.running else None

    # ----------------------------------------------------------------- transforms (drag, G, S)
    def start_transform(self, kind: str, pos: QPointF | None = None, modal: bool = True) -> bool:
        """Begin moving (``"move"``) or scaling (``"scale"``) the selected keys with the mouse, from
        ``pos`` (default: where the mouse is); ``modal`` (G, S) until a click or Enter, else (a drag)
        until the button is released."""
        if self.transform is not None:
            return False
        if pos is None:
            pos = self._last_mouse
            if pos is None or not self.rect().contains(pos.toPoint()):
                pos = QPointF(self.mapFromGlobal(QCursor.pos()))
        transform = track_keys.start_sheet_transform(
            self.document, self.stack, self.selection, kind, DopeSheetConversion(self), pos, modal=modal,
            on_locked=lambda locked: tell_locked(self.document, locked))
        if transform is None:
            return False
        self.transform = transform
        self.transform.follow(pos)
        return True

    def commit_transform(self) -> None:
        """End the drag/G/S: push ONE undo command with the previewed change."""
        transform, self.transform = self.transform, None
        if transform is not None:
            transform.commit()

    def cancel_transform(self) -> None:
        """End the drag/G/S leaving the document as it was."""
        if self.transform is not None:
            self.transform.cancel()
            self._forget_ended(self.transform)

    def abandon_stale_transform(self) -> None:
        """Cancel a running drag/G/S whose curves changed under it (an undo, a script): what it
        previews no longer matches the document."""
        if self.transform is not None and self.transform.abandon_if_stale():
            self._forget_ended(self.transform)

    def _forget_ended(self, transform: KeyTransform) -> None:
        # A transform that ended other than by a release: a modal one confirmed or cancelled, a
        # drag cancelled (the rest of that drag is ignored).
        if self.transform is transform and not transform.running:
            self.transform = None
            if not transform.modal:
                self._mode = "cancelled"

    # ----------------------------------------------------------------- mouse
    def mousePressEvent(self, event) -> None:  # noqa: N802 - Qt override
        pos = event.position()
        button = event.button()
        self.setFocus(Qt.FocusReason.MouseFocusReason)
        if self.transform is not None:
            self._transform_button(button)
            return
        if button == Qt.MouseButton.MiddleButton:
            self._mode, self._last_pan = "pan", pos
            return
        if button == Qt.MouseButton.RightButton:
            # Copy / Paste / Delete / Select All take the rotation tracks' keys too, as Ctrl+C,
            # Ctrl+V, X and A do.
            actions = KeyMenuActions(copy=track_keys.copy_selected, paste=track_keys.paste,
                                     delete=track_keys.delete_selected, selected=track_keys.any_selected,
                                     pasteable=lambda ctx: track_keys.copied_count(ctx) > 0,
                                     select_all=lambda ctx: track_keys.select_all(ctx, {r.object_id for r in self.view.rows}))
            self._menu = key_context_menu(self, EditorContext(self.document, self.stack, self.selection), actions)
            self._menu.popup(event.globalPosition().toPoint())
            return
        if button != Qt.MouseButton.LeftButton:
            return
        self._press = pos
        if pos.y() < RULER_HEIGHT_PX:
            self._mode = "scrub"
            self._scrub(pos.x())
            return
        pairs = self.keys_at(pos)
        mods = event.modifiers()
        if not pairs:
            self._mode, self._box = "box", QRectF(pos, pos)
            return
        if mods & Qt.KeyboardModifier.ControlModifier:
            self.selection.select_keys(pairs, toggle=True)
        elif mods & Qt.KeyboardModifier.ShiftModifier:
            self.selection.select_keys(pairs, extend=True)
        elif not set(pairs) & self.selection.keys:
            self.selection.select_keys(pairs)
        self._press_pairs = pairs
        self._mode = "press_key"

    def mouseMoveEvent(self, event) -> None:  # noqa: N802 - Qt override
        pos = event.position()
        self._last_mouse = pos
        mode = self._mode
        if mode == "pan":
            delta = pos - self._last_pan
            self._last_pan = pos
            self.view.axis.pan(delta.x())
            self.view.scroll_px -= int(delta.y())
            self.view.clamp_scroll(self.height() - RULER_HEIGHT_PX)
            self.view_changed.emit()
            self.update()
        elif mode == "scrub":
            self._scrub(pos.x())
        elif self.transform is not None:
            self.transform.follow(pos, event.modifiers())
        elif mode == "press_key":
            if (pos - self._press).manhattanLength() >= _DRAG_START_PX:
                self._mode = None
                if self.start_transform(MOVE, self._press, modal=False):
                    self.transform.follow(pos, event.modifiers())
        elif mode == "box":
            self._box = QRectF(self._press, pos)
            self.update()

    def mouseReleaseEvent(self, event) -> None:  # noqa: N802 - Qt override
        mode = self._mode
        if self.transform is not None and self.transform.modal:
            return
        if event.button() == Qt.MouseButton.MiddleButton and mode == "pan":
            self._mode = None
            return
        if event.button() != Qt.MouseButton.LeftButton:
            return
        mods = event.modifiers()
        if self.transform is not None:
            self.transform.follow(event.position(), mods)
            self.commit_transform()
        elif mode == "press_key" and not mods & (Qt.KeyboardModifier.ShiftModifier | Qt.KeyboardModifier.ControlModifier):
            self.selection.select_keys(self._press_pairs)
        elif mode == "box":
            self._finish_box(QRectF(self._press, event.position()), mods)
        self._mode = None

    def _transform_button(self, button) -> None:
        transform = self.transform
        transform.button_press(button)
        self._forget_ended(transform)

    def _transform_key(self, key) -> None:
        transform = self.transform
        transform.key_press(key)
        self._forget_ended(transform)

    def _finish_box(self, rect: QRectF, mods) -> None:
        self._box = None
        self.update()
        shift = bool(mods & Qt.KeyboardModifier.ShiftModifier)
        ctrl = bool(mods & Qt.KeyboardModifier.ControlModifier)
        if abs(rect.width()) + abs(rect.height()) < _DRAG_START_PX:
            if not (shift or ctrl):
                self.selection.select_keys([])  # a click on empty space deselects
            return
        pairs = self.keys_in_rect(rect)
        if ctrl:
            self.selection.select_keys(self.selection.keys - set(pairs))
        else:
            self.selection.select_keys(pairs, extend=shift)

    def _scrub(self, x: float) -> None:
        self.document.set_frame(round(self.x_to_frame(x)))

    def wheelEvent(self, event) -> None:  # noqa: N802 - Qt override
        delta = event.angleDelta()
        mods = event.modifiers()
        steps = (delta.y() or delta.x()) / 120.0
        if mods & Qt.KeyboardModifier.ShiftModifier:
            self.view.scroll_px -= int(steps * 3 * 20)
            self.view.clamp_scroll(self.height() - RULER_HEIGHT_PX)
        elif mods & Qt.KeyboardModifier.ControlModifier or (delta.x() and not delta.y()):
            self.view.axis.pan(steps * 60)
        else:
            self.view.axis.zoom(1.2 ** steps, event.position().x())
        self.view_changed.emit()
        self.update()
        event.accept()

    # ----------------------------------------------------------------- keyboard
    # The keys are the dope sheet's binding table (``dope_sheet.bindings``): the window's key router
    # sends a key pressed over the dope sheet to ``run_command`` whatever has focus; with the focus
    # here, ``keyPressEvent`` looks the key up in the same table. Enter/Esc of a running G/S and Esc of
    # a box selection are the running tool's, not bindings.
    def event(self, event) -> bool:  # noqa: A003 - Qt override
        # Claim our keys before window-level shortcuts (the main window's Delete, I, Ctrl+C...) see them.
        if event.type() == QEvent.Type.ShortcutOverride and self._handles(event):
            event.accept()
            return True
        return super().event(event)

    def _handles(self, event) -> bool:
        if self.transform is not None or self._mode == "box":
            return event.key() in _TOOL_KEYS
        return TABLE.command_for(event) is not None

    def keyPressEvent(self, event) -> None:  # noqa: N802 - Qt override
        key = event.key()
        if self.transform is not None:
            self._transform_key(key)
        elif key == Qt.Key.Key_Escape and self._mode == "box":
            self._box, self._mode = None, "cancelled"
            self.update()
        else:
            command = TABLE.command_for(event)
            if command is None or not self.run_command(command):
                super().keyPressEvent(event)

    def run_command(self, command: str) -> bool:
        """Run a command of the dope sheet's binding table; False when it does not apply now (a tool
        is running, or the command is not the dope sheet's)."""
        if self.transform is not None or self._mode is not None:
            return self.transform is not None or self._mode == "box"  # swallowed while a tool runs
        ctx = EditorContext(self.document, self.stack, self.selection)
        if command == "grab":
            return self._start_modal(MOVE)
        if command == "scale":
            return self._start_modal(SCALE)
        if command == "delete":
            track_keys.delete_selected(ctx)
        elif command == "insert_key":
            key_actions.insert_keys(ctx)
        elif command == "select_all":
            track_keys.select_all(ctx, {r.object_id for r in self.view.rows})
        elif command == "select_none":
            self.selection.select_keys([])
        elif command == "frame_all":
            self.frame_all()
        elif command == "frame_selected":
            self.frame_selected()
        elif command == "copy":
            track_keys.copy_selected(ctx)
        elif command == "paste":
            track_keys.paste(ctx)
        else:
            return False
        return True

    def _start_modal(self, kind: str) -> bool:
        started = self.start_transform(kind)
        if started:
            self.setFocus(Qt.FocusReason.OtherFocusReason)  # Enter and Esc of the running G/S come here
        return started

    def frame_all(self) -> None:
        """Fit the time axis to the keys of the rows shown (the frame range without keys): Blender's View All."""
        span = self.view.key_frame_range() or (self.document.frame_start, self.document.frame_end)
        self.view.axis.fit(span[0], span[1], self.width())
        self.view_changed.emit()
        self.update()

    def frame_selected(self) -> None:
        """Fit the time axis to the selected keys (all keys shown when none is selected)."""
        doc = self.document
        fps = doc.fps
        frames = [float(doc.curves[c].times[doc.curves[c].index_of(k)]) * fps
                  for c, ids in key_actions.selected_keys_by_curve(doc, self.selection).items() for k in ids]
        frames += [float(doc.rotation_tracks[t].times[doc.rotation_tracks[t].index_of(k)]) * fps
                   for t, ids in track_keys.selected_track_keys(doc, self.selection).items() for k in ids]
        if not frames:
            self.frame_all()
            return
        first, last = min(frames), max(frames)
        if last - first < 10:  # one key, or a few close together: some frames either side
            middle = (first + last) / 2
            first, last = middle - 5, middle + 5
        self.view.axis.fit(first, last, self.width())
        self.view_changed.emit()
        self.update()
