"""The curve editor's mouse tool: select keys, drag keys and handles, box select, G, S and R.

Everything is decided in pixels (scene coordinates of the plot) and applied in model units through
the curves' display mappings. Key drags and the modal G (grab) and S (scale) run the editors'
shared ``gui.keys.transform.KeyTransform``: :class:`CurveConversion` turns scene positions into the
edit (a move by Δframes, whole unless Alt, and Δvalue, Shift locking the axis the mouse moved most
along; or a scale of time about the playhead and of value about the selected keys' middle, by how
much farther from that point the mouse is than where it started) and shows the patched curves
through the editor's *preview*, computed by the fast windowed ``preview.preview_moves`` for moves.
R turns the selected keys' handles (:mod:`rotate`) by the on-screen angle the mouse sweeps about
the keys' middle. G, S and R take Blender's modal keys (``gui.keys.transform.ModalInput``): X / Y
constrain to time / value, a typed amount is exact (frames along X, display units along Y, a factor
for S, degrees for R; while free, Tab goes from the time amount to the value amount); Ctrl snaps (a move's value to the grid's minor step, a scale's factor to
0.1, R to 5°; time snaps to whole frames unless Alt). The conversion keeps a readout of the edit
(Δtime / Δvalue, factor, angle) that the editor's header shows while any transform runs, a plain
key drag included.
The document is untouched until the release (a drag) or a click / Enter (G, S, R), which pushes ONE
undo command; Escape (or the right button) cancels.

Handle drags are not key transforms and stay this tool's own: they go through
``core.curves.edits.set_handles``, which applies Blender's handle-type rules (aligned stays
collinear; moving an auto/auto-clamped handle makes the key's handles aligned; a moved vector
handle turns free).
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt

from animeditor.core.curves import edits, retime
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.commands import push_patch, tell
from animeditor.gui.curve_editor.preview import preview_moves
from animeditor.gui.curve_editor.tracks import READ_ONLY_MESSAGE
from animeditor.gui.curve_editor.rotate import RotateHandles
from animeditor.gui.keys.transform import MOVE, SCALE, KeyTransform, curves_changed

HIT_PX = 8.0
KEY_BIAS_PX = 3.0


def preview_curves(originals, keys, edit: retime.Retime) -> dict:
    """The curve editor's previewer: moves through the windowed ``preview_moves`` (several curves
    in one core call), scales through ``core.curves.retime`` itself."""
    if not isinstance(edit, retime.Move):
        return retime.retime(originals, keys, edit)
    cids = list(keys)
    moved = preview_moves([(originals[c], keys[c], edit.dt_s, retime.per_curve(edit.dvalue, c)) for c in cids])
    return dict(zip(cids, moved))


class CurveConversion:
    """The curve editor's step of a :class:`KeyTransform` (see the module docstring); positions are
    scene positions of the plot. ``value_pivot`` (display units) is where S scales values about;
    ``key_center`` (plot coordinates) the middle of the selected keys, what R's mouse angle turns
    about. ``readout`` is the last edit as a person reads it (the editor's header shows it)."""

    def __init__(self, editor, value_pivot: float = 0.0, key_center: tuple[float, float] = (0.0, 0.0)) -> None:
        self.editor = editor
        self.value_pivot = value_pivot
        self.key_center = key_center
        self.readout = ""
        self._start_data: QPointF | None = None  # the start position in plot coordinates (the view holds still)

    def edit_for(self, transform: KeyTransform, scene_pos: QPointF, modifiers):
        modal_input = transform.input
        axis = modal_input.axis if modal_input is not None else None
        typed = None  # (time, value) typed amounts, or None when the mouse decides
        if modal_input is not None and modal_input.typed:
            first, second = modal_input.pair()
            typed = (first, second)
        if transform.kind == MOVE:
            edit, text = self._move(transform, scene_pos, modifiers, typed, axis)
        elif transform.kind == SCALE:
            edit, text = self._scale(transform, scene_pos, modifiers, typed, axis)
        else:
            edit, text = self._rotate(transform, scene_pos, modifiers, None if typed is None else typed[0] or 0.0)
        extra = modal_input.describe() if modal_input is not None else ""
        self.readout = text + (f"   [{extra}]" if extra else "")
        return edit

    def _move(self, transform, scene_pos, modifiers, typed, axis):
        editor = self.editor
        fps = editor.document.fps
        if self._start_data is None:
            self._start_data = editor.scene_to_data(transform.start_pos)
        data, down = editor.scene_to_data(scene_pos), self._start_data
        dx_frames, dy_display = data.x() - down.x(), data.y() - down.y()
        if modifiers & Qt.KeyboardModifier.ShiftModifier:  # lock to the axis the mouse moved most along
            delta = scene_pos - transform.start_pos
            if abs(delta.x()) >= abs(delta.y()):
                dy_display = 0.0
            else:
                dx_frames = 0.0
        if axis == "x":
            dy_display = 0.0
        elif axis == "y":
            dx_frames = 0.0
        if typed is not None:  # exact amounts: frames along X, display units along Y (free: time Tab value)
            first, second = (t or 0.0 for t in typed)
            dx_frames, dy_display = {"x": (first, 0.0), "y": (0.0, first)}.get(axis, (first, second))
        else:
            if not modifiers & Qt.KeyboardModifier.AltModifier or modifiers & Qt.KeyboardModifier.ControlModifier:
                dx_frames = float(round(dx_frames))
            if modifiers & Qt.KeyboardModifier.ControlModifier:
                step = editor.value_grid_step()
                dy_display = float(round(dy_display / step) * step) if step > 0 else dy_display
        edit = retime.Move(dx_frames / fps, {c: dy_display / editor.mapping(c).scale for c in transform.keys},
                           fps=fps)
        return edit, f"Move   Δt {_signed(dx_frames)} frames   Δv {_signed(dy_display)}{editor.value_unit(transform.keys)}"

    def _scale(self, transform, scene_pos, modifiers, typed, axis):
        editor = self.editor
        doc = editor.document
        fps = doc.fps
        value_factor = None
        if typed is not None:  # a uniform factor, or time Tab value factors
            factor = typed[0] if typed[0] is not None else 1.0
            if axis is None and typed[1] is not None:
                value_factor = typed[1]
        else:
            px, py = editor.data_to_scene(float(doc.frame), self.value_pivot)
            start = transform.start_pos
            reference = float(np.hypot(start.x() - px, start.y() - py))
            if reference < 8:  # started on the pivot: measure from 100 px away instead
                reference = 100.0
            factor = max(float(np.hypot(scene_pos.x() - px, scene_pos.y() - py)) / reference, 0.01)
            if modifiers & Qt.KeyboardModifier.ControlModifier:
                factor = max(round(factor * 10.0) / 10.0, 0.1)
        time_factor = 1.0 if axis == "y" else max(factor, 0.01)  # time cannot be reversed
        value_factor = 1.0 if axis == "x" else (factor if value_factor is None else value_factor)
        snap = not modifiers & Qt.KeyboardModifier.AltModifier or bool(modifiers & Qt.KeyboardModifier.ControlModifier)
        pivots = {c: float(editor.mapping(c).to_value(self.value_pivot)) for c in transform.keys}
        edit = retime.Scale(doc.time_s, time_factor, snap_fps=fps if snap else None, value_factor=value_factor,
                            value_pivot=pivots)
        note = "" if time_factor == factor or axis == "y" else " (time factor kept above 0)"
        return edit, (f"Scale   time ×{time_factor:.3f} about frame {doc.frame:g}   value ×{value_factor:.3f} "
                      f"about {self.value_pivot:.4g}{note}")

    def _rotate(self, transform, scene_pos, modifiers, typed):
        editor = self.editor
        if typed is not None:
            degrees = typed
        else:
            cx, cy = editor.data_to_scene(*self.key_center)
            start = transform.start_pos
            a0 = np.arctan2(-(start.y() - cy), start.x() - cx)
            a1 = np.arctan2(-(scene_pos.y() - cy), scene_pos.x() - cx)
            degrees = float(np.degrees((a1 - a0 + np.pi) % (2 * np.pi) - np.pi))
            if modifiers & Qt.KeyboardModifier.ControlModifier:
                degrees = float(round(degrees / 5.0) * 5.0)
        edit = RotateHandles(np.radians(degrees), {c: editor.screen_aspect(c) for c in transform.keys})
        return edit, f"Rotate handles   {_signed(degrees)}°"

    def show(self, transform: KeyTransform) -> None:
        self.editor.set_preview(transform.preview() if transform.running else {})
        self.editor.set_readout(self.readout if transform.running else "")
        if not transform.running:
            self.editor.transform_ended()


def _signed(x: float) -> str:
    """``+10``, ``-0.5``, ``+0.1235``: a delta as a person reads it."""
    x = float(x)
    if x == round(x):
        return f"{x:+.0f}"
    return f"{x:+.4g}"


class CurveTool:
    """Mouse handling for a :class:`CurveEditor` (``editor``)."""

    def __init__(self, editor) -> None:
        self.editor = editor
        self.state: str | None = None   # handle | box | cancelled (while no transform runs)
        self.transform: KeyTransform | None = None  # a running key drag, G or S
        self._down = QPointF()           # scene position where the drag started
        self._down_data = QPointF()
        self._originals: dict = {}
        self._handle: tuple[str, str, str] | None = None
        self._preview: dict = {}

    # ----------------------------------------------------------------- hit testing
    def hit(self, scene_pos: QPointF):
        """What is under ``scene_pos``: ``("handle", curve_id, key_id, side)``, ``("key", curve_id,
        key_id)`` or None: the nearest within ``HIT_PX``, a key winning over a handle less than
        ``KEY_BIAS_PX`` nearer (handles are drawn only for selected keys, and often sit on them)."""
        to_scene = self.editor.data_to_scene
        px, py = scene_pos.x(), scene_pos.y()
        best, best_d = None, HIT_PX + KEY_BIAS_PX
        for cid in self.editor.displayed_ids():
            if not self.editor.editable(cid):
                continue  # a locked curve's keys are not picked
            marks = self.editor.marks(cid)
            ids = self.editor.curve(cid).key_ids
            candidates = [("key", marks.x, marks.y, None, KEY_BIAS_PX)]
            candidates += [(name, side.points[:, 0], side.points[:, 1], side.index, 0.0)
                           for name, side in (("left", marks.left), ("right", marks.right))]
            for kind, x, y, index, bias in candidates:
                if not len(x):
                    continue
                sx, sy = to_scene(x, y)
                d = np.hypot(sx - px, sy - py)
                i = int(np.argmin(d))
                if d[i] <= HIT_PX and d[i] - bias < best_d:
                    best_d = float(d[i]) - bias
                    if kind == "key":
                        best = ("key", cid, ids[i])
                    else:
                        best = ("handle", cid, ids[int(index[i])], kind)
        return best

    def keys_in_scene_rect(self, rect: QRectF) -> list[tuple[str, str]]:
        rect = rect.normalized()
        out = []
        for cid in self.editor.displayed_ids():
            if not self.editor.editable(cid):
                continue
            marks = self.editor.marks(cid)
            if not len(marks.x):
                continue
            sx, sy = self.editor.data_to_scene(marks.x, marks.y)
            inside = (sx >= rect.left()) & (sx <= rect.right()) & (sy >= rect.top()) & (sy <= rect.bottom())
            ids = self.editor.curve(cid).key_ids
            out += [(cid, ids[i]) for i in np.flatnonzero(inside)]
        return out

    # ----------------------------------------------------------------- clicks
    def click(self, scene_pos: QPointF, modifiers) -> None:
        sel = self.editor.selection
        hit = self.hit(scene_pos)
        shift = bool(modifiers & Qt.KeyboardModifier.ShiftModifier)
        ctrl = bool(modifiers & Qt.KeyboardModifier.ControlModifier)
        if hit is None:
            if self.editor.track_key_at(scene_pos) is not None:   # read-only here: say where they are edited
                tell(self.editor.undo_stack, READ_ONLY_MESSAGE)
                return
            if not (shift or ctrl):
                sel.select_keys([])
            return
        if hit[0] == "handle":
            return  # a click on a handle keeps the selection that shows it
        pair = (hit[1], hit[2])
        if ctrl:
            sel.select_keys([pair], toggle=True)
        else:
            sel.select_keys([pair], extend=shift)

    def context_menu(self, screen_pos) -> None:
        """The right-click key menu (the view box asks the tool, which asks the editor)."""
        self.editor.context_menu(screen_pos)

    # ----------------------------------------------------------------- transforms (drag, G, S)
    def start_transform(self, kind: str, scene_pos: QPointF, modal: bool = True) -> bool:
        """Begin moving (``"move"``), scaling (``"scale"``) or rotating the handles of (``"rotate"``)
        the selected keys from ``scene_pos``; ``modal`` (G, S, R: typed amounts and X / Y
        constraints) until a click or Enter, else (a drag) until the button is released. Keys of
        locked or hidden curves stay put."""
        editor = self.editor
        doc = editor.document
        keys = {cid: ids for cid, ids in key_actions.selected_keys_by_curve(doc, editor.selection).items()
                if editor.editable(cid)}
        if not keys or self.active():
            return False
        center = self._key_center(keys)
        self.transform = KeyTransform(doc, editor.undo_stack, keys, kind,
                                      CurveConversion(editor, center[1], center), QPointF(scene_pos),
                                      modal=modal, previewer=preview_curves, typed_input=modal)
        self.transform.follow(scene_pos)
        return True

    def _key_center(self, keys) -> tuple[float, float]:
        # the middle of the selected keys in plot coordinates (frames, display values): where S
        # scales values about and what R's mouse angle turns about
        lo, hi = np.array([np.inf, np.inf]), np.array([-np.inf, -np.inf])
        fps = self.editor.document.fps
        for cid, ids in keys.items():
            curve = self.editor.document.curves[cid]
            idx = [curve.index_of(k) for k in ids]
            xy = np.stack([np.asarray(curve.times)[idx] * fps,
                           self.editor.mapping(cid).to_display(np.asarray(curve.values)[idx])], axis=1)
            lo, hi = np.minimum(lo, xy.min(axis=0)), np.maximum(hi, xy.max(axis=0))
        mid = (lo + hi) / 2.0
        return float(mid[0]), float(mid[1])

    def modal_key(self, key) -> bool:
        """A key pressed while a G, S or R runs: Esc, Enter and the modal keys (X, Y, digits, ...).
        True if the transform took it."""
        transform = self.transform
        if not self.modal():
            return False
        used = transform.key_press(key)
        self._forget_ended(transform)
        return used

    def modal(self) -> bool:
        """Whether a G or S is running (it follows the mouse with no button held)."""
        return self.transform is not None and self.transform.modal

    def follow(self, scene_pos: QPointF, modifiers) -> None:
        """The mouse moved with no button held: a running G or S follows it."""
        if self.modal():
            self.transform.follow(scene_pos, modifiers)

    def modal_button(self, button) -> bool:
        """A button pressed during G or S: the left one confirms, the others cancel. True if used."""
        transform = self.transform
        if not self.modal():
            return False
        transform.button_press(button)
        self._forget_ended(transform)
        return True

    def confirm(self) -> bool:
        """Enter: confirm a running G or S. True if one ran."""
        transform = self.transform
        if not self.modal():
            return False
        transform.key_press(Qt.Key.Key_Return)
        self._forget_ended(transform)
        return True

    def _forget_ended(self, transform: KeyTransform) -> None:
        # A transform that ended other than by a release: a modal one confirmed or cancelled, a
        # drag cancelled (the rest of that drag is ignored).
        if self.transform is transform and not transform.running:
            self.transform = None
            if not transform.modal:
                self.state = "cancelled"

    # ----------------------------------------------------------------- drags
    def active(self) -> bool:
        return self.transform is not None or self.state in ("handle", "box")

    def begin_drag(self, down_scene: QPointF, scene_pos: QPointF, modifiers) -> None:
        editor = self.editor
        if self.transform is not None:
            return
        self._down = QPointF(down_scene)
        self._down_data = editor.scene_to_data(down_scene)
        hit = self.hit(down_scene)
        doc = editor.document
        if hit is None:
            self.state = "box"
        elif hit[0] == "handle":
            self.state = "handle"
            self._handle = (hit[1], hit[2], hit[3])
            self._originals = {hit[1]: doc.curves[hit[1]]}
        else:
            pair = (hit[1], hit[2])
            if pair not in editor.selection.keys:
                editor.selection.select_keys([pair], extend=bool(modifiers & Qt.KeyboardModifier.ShiftModifier))
            self.start_transform(MOVE, down_scene, modal=False)
        self.drag_to(scene_pos, modifiers)

    def drag_to(self, scene_pos: QPointF, modifiers) -> None:
        editor = self.editor
        if self.transform is not None:
            if not self.transform.modal:
                self.transform.follow(scene_pos, modifiers)
        elif self.state == "box":
            editor.show_box(QRectF(self._down_data, editor.scene_to_data(scene_pos)))
        elif self.state == "handle":
            data = editor.scene_to_data(scene_pos)
            cid, kid, side = self._handle
            point = (data.x() / editor.document.fps, editor.mapping(cid).to_value(data.y()))
            self._preview = {cid: edits.set_handles(self._originals[cid], kid, **{side: point})}
            editor.set_preview(self._preview)

    def end_drag(self, scene_pos: QPointF, modifiers) -> None:
        editor = self.editor
        state = self.state
        transform = self.transform
        if transform is not None:
            if not transform.modal:
                transform.follow(scene_pos, modifiers)
                self.transform = None
                transform.commit()
            return
        if state == "handle":
            self.drag_to(scene_pos, modifiers)
            patch = {("curves", cid): c for cid, c in self._preview.items()}
            editor.set_preview({})
            push_patch(editor.undo_stack, editor.document, patch, "Move Handle")
        elif state == "box":
            editor.show_box(None)
            pairs = self.keys_in_scene_rect(QRectF(self._down, scene_pos))
            sel = editor.selection
            if modifiers & Qt.KeyboardModifier.ControlModifier:
                sel.select_keys(sel.keys - set(pairs))
            else:
                sel.select_keys(pairs, extend=bool(modifiers & Qt.KeyboardModifier.ShiftModifier))
        self._reset()

    def cancel(self) -> bool:
        """Abandon a running drag, G or S (the document was never touched). True if one was running."""
        if self.transform is not None:
            transform = self.transform
            transform.cancel()
            self._forget_ended(transform)
            return True
        if not self.active():
            return False
        self.editor.set_preview({})
        self.editor.show_box(None)
        self._reset()
        self.state = "cancelled"  # until the mouse button comes up
        return True

    def abandon_if_stale(self) -> None:
        """Cancel a drag, G or S whose curves changed under it (an undo during the drag)."""
        transform = self.transform
        if transform is not None:
            if transform.abandon_if_stale():
                self._forget_ended(transform)
        elif self.state == "handle" and curves_changed(self.editor.document, self._originals):
            self.cancel()

    def _reset(self) -> None:
        self.state = None
        self._originals = {}
        self._handle = None
        self._preview = {}
