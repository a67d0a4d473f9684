"""The curve editor's mouse tool: select keys, drag keys and handles, box select.

Everything is decided in pixels (scene coordinates of the plot) and applied in model units through
the curves' display mappings. A drag computes the edited curves from the curves as they were when
it started (so it never accumulates error) and shows them through the editor's *preview*; the
document is untouched until release, which pushes ONE undo command; Escape (or the right button)
cancels. Handle drags go through ``core.curves.edits.set_handles``, which applies Blender's handle-type
rules (aligned stays collinear; moving an auto/auto-clamped handle makes the key's handles aligned;
a moved vector handle turns free).
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt

from animeditor.core.curves import edits
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.commands import push_patch
from animeditor.gui.curve_editor.preview import preview_moves

HIT_PX = 8.0
KEY_BIAS_PX = 3.0


class CurveTool:
    """Mouse handling for a :class:`CurveEditor` (``editor``)."""

    def __init__(self, editor) -> None:
        self.editor = editor
        self.state: str | None = None   # key | handle | box | cancelled
        self._down = QPointF()           # scene position where the drag started
        self._down_data = QPointF()
        self._originals: dict = {}
        self._keys: dict[str, list[str]] = {}
        self._handle: tuple[str, str, str] | None = None
        self._preview: dict = {}
        self._move = (0.0, 0.0)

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

    # ----------------------------------------------------------------- drags
    def active(self) -> bool:
        return self.state in ("key", "handle", "box")

    def begin_drag(self, down_scene: QPointF, scene_pos: QPointF, modifiers) -> None:
        editor = self.editor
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
            self._keys = key_actions.selected_keys_by_curve(doc, editor.selection)
            self._originals = {cid: doc.curves[cid] for cid in self._keys}
            self.state = "key"
        self.drag_to(scene_pos, modifiers)

    def drag_to(self, scene_pos: QPointF, modifiers) -> None:
        editor = self.editor
        if self.state == "box":
            editor.show_box(QRectF(self._down_data, editor.scene_to_data(scene_pos)))
            return
        if self.state not in ("key", "handle"):
            return
        data = editor.scene_to_data(scene_pos)
        fps = editor.document.fps
        if self.state == "handle":
            cid, kid, side = self._handle
            point = (data.x() / fps, editor.mapping(cid).to_value(data.y()))
            curve = edits.set_handles(self._originals[cid], kid, **{side: point})
            self._preview = {cid: curve}
        else:
            dx_frames = data.x() - self._down_data.x()
            dy_display = data.y() - self._down_data.y()
            if modifiers & Qt.KeyboardModifier.ShiftModifier:  # lock to the axis the mouse moved most along
                delta = scene_pos - self._down
                if abs(delta.x()) >= abs(delta.y()):
                    dy_display = 0.0
                else:
                    dx_frames = 0.0
            if not modifiers & Qt.KeyboardModifier.AltModifier:
                dx_frames = float(round(dx_frames))
            cids = list(self._keys)
            moved = preview_moves([(self._originals[c], self._keys[c], dx_frames / fps,
                                    dy_display / editor.mapping(c).scale) for c in cids])
            self._preview = dict(zip(cids, moved))
            self._move = (dx_frames / fps, dy_display)
        editor.set_preview(self._preview)

    def end_drag(self, scene_pos: QPointF, modifiers) -> None:
        editor = self.editor
        state = self.state
        if state in ("key", "handle"):
            self.drag_to(scene_pos, modifiers)
            patch = {("curves", cid): c for cid, c in self._preview.items()}
            if state == "key":  # the preview may be windowed: commit the edit itself
                dt_s, dy_display = self._move
                fps = editor.document.fps
                patch = {}
                for cid, ids in self._keys.items():
                    curve = edits.move_keys(self._originals[cid], ids, dt_s, dy_display / editor.mapping(cid).scale)
                    if dt_s != 0.0 and abs(dt_s * fps - round(dt_s * fps)) < 1e-9:
                        curve = key_actions.land_on_frames(curve, ids, fps)  # whole-frame moves stay on frames
                    patch[("curves", cid)] = curve
            editor.set_preview({})
            text = "Move Handle" if state == "handle" else "Move Keys"
            push_patch(editor.undo_stack, editor.document, patch, text)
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
        """Abandon a running drag (the document was never touched). True if one was running."""
        if not self.active():
            return False
        self.editor.set_preview({})
        self.editor.show_box(None)
        self._reset()
        self.state = "cancelled"  # until the mouse button comes up
        return True

    def abandon_if_stale(self) -> None:
        """Cancel a drag whose curves changed under it (an undo during the drag)."""
        if self.state in ("key", "handle") and any(
                self.editor.document.curves.get(cid) is not curve for cid, curve in self._originals.items()):
            self.cancel()

    def _reset(self) -> None:
        self.state = None
        self._originals = {}
        self._keys = {}
        self._handle = None
        self._preview = {}
