"""The curve editor's mouse tool: select keys, drag keys and handles, box select, G and S.

Everything is decided in pixels (scene coordinates of the plot) and applied in model units through
the curves' display mappings. Key drags and the modal G (grab) and S (scale) run the editors'
shared ``gui.keys.transform.KeyTransform``: :class:`CurveConversion` turns scene positions into the
edit (a move by Δframes, whole unless Alt, and Δvalue, Shift locking the axis the mouse moved most
along; or a scale of time about the playhead and of value about the selected keys' middle, by how
much farther from that point the mouse is than where it started) and shows the patched curves
through the editor's *preview*, computed by the fast windowed ``preview.preview_moves`` for moves.
The document is untouched until the release (a drag) or a click / Enter (G, S), which pushes ONE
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
from animeditor.gui.commands import push_patch
from animeditor.gui.curve_editor.preview import preview_moves
from animeditor.gui.keys.transform import MOVE, KeyTransform, curves_changed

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
    scene positions of the plot. ``value_pivot`` (display units) is where S scales values about."""

    def __init__(self, editor, value_pivot: float = 0.0) -> None:
        self.editor = editor
        self.value_pivot = value_pivot
        self._start_data: QPointF | None = None  # the start position in plot coordinates (the view holds still)

    def edit_for(self, transform: KeyTransform, scene_pos: QPointF, modifiers) -> retime.Retime:
        editor = self.editor
        doc = editor.document
        fps = doc.fps
        snap = not modifiers & Qt.KeyboardModifier.AltModifier
        if transform.kind == MOVE:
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
            if snap:
                dx_frames = float(round(dx_frames))
            return retime.Move(dx_frames / fps, {c: dy_display / editor.mapping(c).scale for c in transform.keys},
                               fps=fps)
        px, py = editor.data_to_scene(float(doc.frame), self.value_pivot)
        start = transform.start_pos
        reference = float(np.hypot(start.x() - px, start.y() - py))
        if reference < 8:  # started on the pivot: measure from 100 px away instead
            reference = 100.0
        factor = max(float(np.hypot(scene_pos.x() - px, scene_pos.y() - py)) / reference, 0.01)
        pivots = {c: float(editor.mapping(c).to_value(self.value_pivot)) for c in transform.keys}
        return retime.Scale(doc.time_s, factor, snap_fps=fps if snap else None, value_factor=factor,
                            value_pivot=pivots)

    def show(self, transform: KeyTransform) -> None:
        self.editor.set_preview(transform.preview() if transform.running else {})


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
        """Begin moving (``"move"``) or scaling (``"scale"``) the selected keys from ``scene_pos``;
        ``modal`` (G, S) until a click or Enter, else (a drag) until the button is released."""
        editor = self.editor
        doc = editor.document
        keys = key_actions.selected_keys_by_curve(doc, editor.selection)
        if not keys or self.active():
            return False
        self.transform = KeyTransform(doc, editor.undo_stack, keys, kind,
                                      CurveConversion(editor, self._value_middle(keys)), QPointF(scene_pos),
                                      modal=modal, previewer=preview_curves)
        self.transform.follow(scene_pos)
        return True

    def _value_middle(self, keys) -> float:
        # the middle of the selected keys' display values: where S scales values about
        lo, hi = np.inf, -np.inf
        for cid, ids in keys.items():
            curve = self.editor.document.curves[cid]
            shown = self.editor.mapping(cid).to_display(np.asarray(curve.values)[[curve.index_of(k) for k in ids]])
            lo, hi = min(lo, float(np.min(shown))), max(hi, float(np.max(shown)))
        return (lo + hi) / 2.0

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
