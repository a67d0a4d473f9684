"""The clip track canvas: each shown object's clip layers as bars along time.

Rows per object, top to bottom: the object's row (its active action, if any, as an orange bar: the
"tweak" layer that plays on top of the strips and that the dope sheet edits), then its strips from
the top layer down to the bottom one (the stack is blended bottom first). x is frames, as the dope
sheet's ruler (``gui.keys.time_ruler``); the playhead is the blue line; a click or drag in the ruler
scrubs; the wheel zooms about the cursor, a middle drag pans.

Dragging a strip's body moves it (``start_s``), its right end changes how often it repeats (the
strip's repeat handle, as Blender's), its left end trims the action's first frames (its
``action_range`` start, the strip's end staying put), the small squares at its top corners set the
blend-in and blend-out times (the slanted lines show the ramps). Drags snap to whole frames (Alt:
not), preview without touching the document and push one undo step on release; Esc or a right click
cancels; a drag whose document changed underneath is abandoned. Double click a strip: edit its action
(see ``clip_editor``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QColor, QPainter, QPen, QPolygonF
from PySide6.QtWidgets import QWidget

from animeditor.core.actions.action import active_action_of
from animeditor.core.actions.strips import Strip, strip_timing, strips_of
from animeditor.gui.clips import commands
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.keys import theme
from animeditor.gui.keys.time_ruler import RULER_HEIGHT_PX, TimeAxis, paint_ruler

ROW_HEIGHT_PX = 26
GUTTER_PX = 150
EDGE_PX = 5            # how close to an end (or a blend handle) a press grabs it
HANDLE_PX = 7
STRIP_FILL = QColor("#4b6a8f")
STRIP_ADD_FILL = QColor("#6a5a8f")
STRIP_SELECTED = QColor("#ffa833")
ACTIVE_FILL = QColor("#8f6a2e")
RAMP = QColor(255, 255, 255, 150)
MIN_REPEAT = 0.01


@dataclass(frozen=True)
class ClipRow:
    object_id: str
    kind: str              # "object" (the object's row: its active action) or "strip"
    strip: Strip | None
    top_px: int            # below the ruler


class StripCanvas(ContextView, QWidget):
    """Bars of strips; ``strip_selected`` when the chosen strip changes."""

    strip_selected = Signal()
    edit_action_requested = Signal()   # a double click on a strip

    def __init__(self, context: EditorContext, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("strip_canvas")
        self.editor_context = context
        self.axis = TimeAxis()
        self.selected: tuple[str, str] | None = None   # (object id, strip name)
        self.rows: list[ClipRow] = []
        self._drag: dict | None = None
        self._scrubbing = False
        self._pan_x: float | None = None
        self.setMouseTracking(True)
        self.setFocusPolicy(Qt.FocusPolicy.ClickFocus)
        self.setMinimumHeight(RULER_HEIGHT_PX + 3 * ROW_HEIGHT_PX)
        self.rebuild()

    # ------------------------------------------------------------------ layout
    def shown_objects(self) -> list[str]:
        doc = self.document
        chosen = self.selection.active_object
        out = []
        for oid, obj in doc.objects.items():
            try:
                has = bool(strips_of(obj)) or active_action_of(obj) is not None
            except (ValueError, KeyError, TypeError):
                has = False
            if has or oid == chosen:
                out.append(oid)
        return out

    def rebuild(self) -> None:
        rows: list[ClipRow] = []
        y = 0
        for oid in self.shown_objects():
            rows.append(ClipRow(oid, "object", None, y))
            y += ROW_HEIGHT_PX
            try:
                strips = strips_of(self.document.objects[oid])
            except (ValueError, KeyError, TypeError):
                strips = ()
            for strip in reversed(strips):
                rows.append(ClipRow(oid, "strip", strip, y))
                y += ROW_HEIGHT_PX
        self.rows = rows
        if self.selected is not None and self.strip(*self.selected) is None:
            self.selected = None
            self.strip_selected.emit()
        self.setMinimumHeight(RULER_HEIGHT_PX + max(y, 3 * ROW_HEIGHT_PX))
        self.update()

    def strip(self, object_id: str, name: str) -> Strip | None:
        obj = self.document.objects.get(object_id)
        if obj is None:
            return None
        try:
            return next((s for s in strips_of(obj) if s.name == name), None)
        except (ValueError, KeyError, TypeError):
            return None

    def select(self, object_id: str | None, name: str | None = None) -> None:
        new = None if object_id is None or name is None else (object_id, name)
        if new != self.selected:
            self.selected = new
            self.strip_selected.emit()
            self.update()

    def fit(self) -> None:
        doc = self.document
        first, last = float(doc.frame_start), float(doc.frame_end)
        for row in self.rows:
            if row.strip is not None:
                s, e = self._span_frames(row.strip)
                first, last = min(first, s), max(last, e)
        self.axis.fit(first, last, max(self.width() - GUTTER_PX, 200))
        self.update()

    # ------------------------------------------------------------------ geometry
    def _timing(self, strip: Strip):
        action = self.document.actions.get(strip.action)
        rng = action.frame_range if action is not None else (0, 1)
        return strip_timing(strip, rng, self.document.fps)

    def _span_frames(self, strip: Strip) -> tuple[float, float]:
        t = self._timing(strip)
        return t.start_s * self.document.fps, t.end_s * self.document.fps

    def _x(self, frame: float) -> float:
        return float(self.axis.frame_to_x(frame)) + GUTTER_PX

    def _frame_at(self, x: float) -> float:
        return float(self.axis.x_to_frame(x - GUTTER_PX))

    def row_of(self, object_id: str, name: str | None = None) -> ClipRow | None:
        for row in self.rows:
            if row.object_id == object_id and (row.strip.name if row.strip is not None else None) == name:
                return row
        return None

    def bar_rect(self, object_id: str, name: str, strip: Strip | None = None) -> QRectF:
        """The bar of strip ``name`` (widget coordinates); ``strip`` overrides its values (a preview)."""
        row = self.row_of(object_id, name)
        strip = strip or (row.strip if row is not None else None)
        if row is None or strip is None:
            return QRectF()
        s, e = self._span_frames(strip)
        x0, x1 = self._x(s), self._x(e)
        return QRectF(x0, RULER_HEIGHT_PX + row.top_px + 3, max(x1 - x0, 2.0), ROW_HEIGHT_PX - 6)

    def handle_pos(self, object_id: str, name: str, part: str) -> QPointF:
        """Where to grab ``part`` ("body", "left", "right", "blend_in", "blend_out") of a strip."""
        strip = self.strip(object_id, name)
        rect = self.bar_rect(object_id, name)
        fps = self.document.fps
        if part == "left":
            return QPointF(rect.left() + 2, rect.center().y() + 3)
        if part == "right":
            return QPointF(rect.right() - 2, rect.center().y() + 3)
        if part == "blend_in":
            return QPointF(self._x(self._span_frames(strip)[0] + strip.blend_in_s * fps) + 1, rect.top() + 2)
        if part == "blend_out":
            return QPointF(self._x(self._span_frames(strip)[1] - strip.blend_out_s * fps) - 1, rect.top() + 2)
        return rect.center() + QPointF(0, 4)

    def hit(self, pos: QPointF) -> tuple[str, str, str] | None:
        """(object id, strip name, part) under ``pos``, or None."""
        fps = self.document.fps
        for row in self.rows:
            if row.strip is None:
                continue
            rect = self.bar_rect(row.object_id, row.strip.name)
            grab = rect.adjusted(-EDGE_PX, 0, EDGE_PX, 0)
            if not grab.contains(pos):
                continue
            s, e = self._span_frames(row.strip)
            if pos.y() <= rect.top() + HANDLE_PX:
                bi = self._x(s + row.strip.blend_in_s * fps)
                bo = self._x(e - row.strip.blend_out_s * fps)
                if abs(pos.x() - bi) <= EDGE_PX and (abs(pos.x() - bi) <= abs(pos.x() - bo)):
                    return row.object_id, row.strip.name, "blend_in"
                if abs(pos.x() - bo) <= EDGE_PX:
                    return row.object_id, row.strip.name, "blend_out"
            if abs(pos.x() - rect.right()) <= EDGE_PX:
                return row.object_id, row.strip.name, "right"
            if abs(pos.x() - rect.left()) <= EDGE_PX:
                return row.object_id, row.strip.name, "left"
            return row.object_id, row.strip.name, "body"
        return None

    # ------------------------------------------------------------------ dragging
    def _dragged(self, drag: dict, x: float, snap: bool) -> Strip:
        """The strip as the drag makes it, the mouse at ``x``."""
        orig: Strip = drag["strip"]
        fps = self.document.fps
        timing = self._timing(orig)
        d_f = (x - drag["press_x"]) / self.axis.px_per_frame
        snap_f = (lambda f: float(round(f))) if snap else (lambda f: f)
        start_f, end_f = timing.start_s * fps, timing.end_s * fps
        part = drag["part"]
        if part == "body":
            return replace(orig, start_s=snap_f(start_f + d_f) / fps)
        if part == "right":
            if timing.cycle_s <= 0:
                return orig
            new_end = max(snap_f(end_f + d_f), start_f + 1e-3)
            return replace(orig, repeat=max((new_end - start_f) / fps * orig.scale / timing.cycle_s, MIN_REPEAT))
        if part == "left":
            f0 = timing.action_start_s * fps
            f1 = f0 + timing.cycle_s * fps
            new_start = snap_f(start_f + d_f)
            shift_f = new_start - start_f
            new_f0 = f0 + shift_f * orig.scale
            if new_f0 > f1 - 1.0:                  # keep at least one frame of the action
                new_f0 = f1 - 1.0
                new_start = start_f + (new_f0 - f0) / orig.scale
            return replace(orig, start_s=new_start / fps, action_range=(new_f0, f1))
        t_s = snap_f(self._frame_at(x)) / fps
        length = timing.end_s - timing.start_s
        if part == "blend_in":
            return replace(orig, blend_in_s=min(max(t_s - timing.start_s, 0.0), max(length - orig.blend_out_s, 0.0)))
        return replace(orig, blend_out_s=min(max(timing.end_s - t_s, 0.0), max(length - orig.blend_in_s, 0.0)))

    def preview(self) -> Strip | None:
        return self._drag["preview"] if self._drag else None

    def cancel_drag(self) -> None:
        if self._drag is not None:
            self._drag = None
            self.update()

    def mousePressEvent(self, event) -> None:  # noqa: N802 - Qt override
        pos = event.position()
        if event.button() == Qt.MouseButton.RightButton and self._drag is not None:
            self.cancel_drag()
            return
        if event.button() == Qt.MouseButton.MiddleButton:
            self._pan_x = pos.x()
            return
        if event.button() != Qt.MouseButton.LeftButton:
            return
        if pos.y() < RULER_HEIGHT_PX and pos.x() >= GUTTER_PX:
            self._scrubbing = True
            self._scrub(pos.x())
            return
        hit = self.hit(pos)
        if hit is None:
            self.select(None)
            return
        oid, name, part = hit
        self.select(oid, name)
        strip = self.strip(oid, name)
        self._drag = {"object_id": oid, "name": name, "part": part, "press_x": pos.x(), "strip": strip,
                      "preview": strip, "revision": self.document.revision}
        self.update()

    def mouseMoveEvent(self, event) -> None:  # noqa: N802 - Qt override
        pos = event.position()
        if self._pan_x is not None:
            self.axis.pan(pos.x() - self._pan_x)
            self._pan_x = pos.x()
            self.update()
            return
        if self._scrubbing:
            self._scrub(pos.x())
            return
        if self._drag is not None:
            snap = not (event.modifiers() & Qt.KeyboardModifier.AltModifier)
            self._drag["preview"] = self._dragged(self._drag, pos.x(), snap)
            self.update()
            return
        hit = self.hit(pos)
        part = hit[2] if hit else None
        cursor = {"left": Qt.CursorShape.SizeHorCursor, "right": Qt.CursorShape.SizeHorCursor,
                  "blend_in": Qt.CursorShape.SplitHCursor, "blend_out": Qt.CursorShape.SplitHCursor,
                  "body": Qt.CursorShape.SizeAllCursor}.get(part, Qt.CursorShape.ArrowCursor)
        self.setCursor(cursor)

    def mouseReleaseEvent(self, event) -> None:  # noqa: N802 - Qt override
        if event.button() == Qt.MouseButton.MiddleButton:
            self._pan_x = None
            return
        if event.button() != Qt.MouseButton.LeftButton:
            return
        if self._scrubbing:
            self._scrubbing = False
            return
        drag, self._drag = self._drag, None
        if drag is None:
            return
        self.update()
        if drag["revision"] != self.document.revision or self.strip(drag["object_id"], drag["name"]) != drag["strip"]:
            return   # the document changed underneath: abandoned
        orig, new = drag["strip"], drag["preview"]
        changes = {f: getattr(new, f) for f in ("start_s", "repeat", "action_range", "blend_in_s", "blend_out_s")
                   if getattr(new, f) != getattr(orig, f)}
        if changes:
            verb = {"body": "Move", "right": "Repeat", "left": "Trim", "blend_in": "Blend in of",
                    "blend_out": "Blend out of"}[drag["part"]]
            commands.update_strip(self.editor_context, drag["object_id"], drag["name"],
                                  f"{verb} strip {drag['name']}", **changes)

    def mouseDoubleClickEvent(self, event) -> None:  # noqa: N802 - Qt override
        hit = self.hit(event.position())
        if hit is not None and event.button() == Qt.MouseButton.LeftButton:
            self._drag = None
            self.select(hit[0], hit[1])
            self.edit_action_requested.emit()

    def keyPressEvent(self, event) -> None:  # noqa: N802 - Qt override
        if event.key() == Qt.Key.Key_Escape and self._drag is not None:
            self.cancel_drag()
            return
        if event.key() == Qt.Key.Key_Home:
            self.fit()
            return
        super().keyPressEvent(event)

    def wheelEvent(self, event) -> None:  # noqa: N802 - Qt override
        steps = event.angleDelta().y() / 120.0
        if steps:
            self.axis.zoom(1.15 ** steps, event.position().x() - GUTTER_PX)
            self.update()

    def _scrub(self, x: float) -> None:
        doc = self.document
        self.document.set_time(round(self._frame_at(x)) / doc.fps)

    # ------------------------------------------------------------------ painting
    def paintEvent(self, _event) -> None:  # noqa: N802 - Qt override
        doc = self.document
        p = QPainter(self)
        w, h = self.width(), self.height()
        p.fillRect(self.rect(), theme.BACKGROUND)
        fps = doc.fps
        # rows
        for i, row in enumerate(self.rows):
            y = RULER_HEIGHT_PX + row.top_px
            color = theme.GROUP_ROW if row.kind == "object" else (theme.ROW_EVEN if i % 2 else theme.ROW_ODD)
            p.fillRect(QRectF(0, y, w, ROW_HEIGHT_PX), color)
        # the scene's frame range
        x0, x1 = self._x(doc.frame_start), self._x(doc.frame_end)
        p.fillRect(QRectF(GUTTER_PX, RULER_HEIGHT_PX, max(x0 - GUTTER_PX, 0), h), theme.OUT_OF_RANGE)
        p.fillRect(QRectF(x1, RULER_HEIGHT_PX, max(w - x1, 0), h), theme.OUT_OF_RANGE)
        p.setClipRect(QRectF(GUTTER_PX, RULER_HEIGHT_PX, w - GUTTER_PX, h))
        for row in self.rows:
            y = RULER_HEIGHT_PX + row.top_px
            if row.kind == "object":
                aid = active_action_of(doc.objects[row.object_id])
                if aid in doc.actions:
                    s, e = doc.actions[aid].frame_range
                    rect = QRectF(self._x(s), y + 5, max(self._x(e) - self._x(s), 2), ROW_HEIGHT_PX - 10)
                    p.fillRect(rect, ACTIVE_FILL)
                    p.setPen(QPen(theme.TEXT, 1))
                    p.drawText(QRectF(rect.left() + 4, rect.top(), w, rect.height()), Qt.AlignmentFlag.AlignVCenter,
                               f"{doc.actions[aid].name} — active (edited in the Dope Sheet), plays on top")
                continue
            self._paint_strip(p, row, fps)
        p.setClipping(False)
        # the gutter: names
        p.fillRect(QRectF(0, RULER_HEIGHT_PX, GUTTER_PX, h), theme.CHANNEL_PANEL)
        for row in self.rows:
            y = RULER_HEIGHT_PX + row.top_px
            if row.kind == "object":
                p.fillRect(QRectF(0, y, GUTTER_PX, ROW_HEIGHT_PX), theme.GROUP_ROW)
                p.setPen(QPen(theme.TEXT, 1))
                p.drawText(QRectF(6, y, GUTTER_PX - 8, ROW_HEIGHT_PX), Qt.AlignmentFlag.AlignVCenter,
                           doc.objects[row.object_id].name)
            else:
                chosen = self.selected == (row.object_id, row.strip.name)
                p.setPen(QPen(STRIP_SELECTED if chosen else theme.TEXT_DIM, 1))
                p.drawText(QRectF(18, y, GUTTER_PX - 20, ROW_HEIGHT_PX), Qt.AlignmentFlag.AlignVCenter,
                           row.strip.name)
        if not self.rows:
            p.setPen(QPen(theme.TEXT_DIM, 1))
            p.drawText(QRectF(GUTTER_PX + 10, RULER_HEIGHT_PX + 10, w - GUTTER_PX - 20, 40),
                       Qt.AlignmentFlag.AlignLeft, "Select an object: its clip layers show here.")
        p.fillRect(QRectF(0, 0, GUTTER_PX, RULER_HEIGHT_PX), theme.RULER)
        paint_ruler(p, GUTTER_PX, w - GUTTER_PX, self.axis, frame_end=doc.frame_end, current_frame=doc.frame)
        px = self._x(doc.frame)
        if px >= GUTTER_PX:
            p.setPen(QPen(theme.PLAYHEAD, 2))
            p.drawLine(QPointF(px, RULER_HEIGHT_PX), QPointF(px, h))
        p.end()

    def _paint_strip(self, p: QPainter, row: ClipRow, fps: float) -> None:
        strip = row.strip
        dragging = self._drag is not None and (self._drag["object_id"], self._drag["name"]) == (row.object_id, strip.name)
        if dragging:
            strip = self._drag["preview"]
        rect = self.bar_rect(row.object_id, strip.name, strip)
        chosen = self.selected == (row.object_id, strip.name)
        fill = STRIP_ADD_FILL if strip.mode == "add" else STRIP_FILL
        p.setRenderHint(QPainter.RenderHint.Antialiasing, False)
        p.fillRect(rect, fill.lighter(125) if dragging else fill)
        timing = self._timing(strip)
        # cycle boundaries of a repeated strip
        if timing.cycle_s > 0:
            period_f = timing.cycle_s / strip.scale * fps
            n = int(math.floor(strip.repeat + 1e-9))
            p.setPen(QPen(QColor(255, 255, 255, 70), 1, Qt.PenStyle.DashLine))
            for k in range(1, n + 1):
                x = self._x(timing.start_s * fps + k * period_f)
                if x < rect.right() - 1:
                    p.drawLine(QPointF(x, rect.top()), QPointF(x, rect.bottom()))
        # blend ramps and their handles
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        bi = self._x(timing.start_s * fps + strip.blend_in_s * fps)
        bo = self._x(timing.end_s * fps - strip.blend_out_s * fps)
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(QColor(0, 0, 0, 70))
        if strip.blend_in_s > 0:
            p.drawPolygon(QPolygonF([rect.topLeft(), QPointF(bi, rect.top()), rect.bottomLeft()]))
        if strip.blend_out_s > 0:
            p.drawPolygon(QPolygonF([QPointF(bo, rect.top()), rect.topRight(), rect.bottomRight()]))
        p.setPen(QPen(RAMP, 1.5))
        p.drawLine(rect.bottomLeft(), QPointF(bi, rect.top()))
        p.drawLine(QPointF(bo, rect.top()), rect.bottomRight())
        p.setPen(QPen(theme.KEY_OUTLINE, 1))
        p.setBrush(theme.TEXT)
        for x in (bi, bo):
            p.drawRect(QRectF(x - 3, rect.top() - 1, 6, 6))
        # outline, label, the repeat handle
        p.setBrush(Qt.BrushStyle.NoBrush)
        p.setPen(QPen(STRIP_SELECTED if chosen else QColor(0, 0, 0, 160), 2 if chosen else 1))
        p.drawRect(rect)
        p.setRenderHint(QPainter.RenderHint.Antialiasing, False)
        p.fillRect(QRectF(rect.right() - 3, rect.top() + 3, 3, rect.height() - 6), QColor(255, 255, 255, 120))
        action = self.document.actions.get(strip.action)
        label = f"{strip.name}  ({action.name if action else strip.action})"
        if abs(strip.repeat - 1.0) > 1e-9:
            label += f"  ×{strip.repeat:.2f}"
        if strip.mode == "add":
            label += "  [add]"
        p.setPen(QPen(theme.TEXT, 1))
        p.drawText(rect.adjusted(6, 1, -6, 0), Qt.AlignmentFlag.AlignVCenter, label)


__all__ = ["ClipRow", "StripCanvas", "GUTTER_PX", "ROW_HEIGHT_PX"]
