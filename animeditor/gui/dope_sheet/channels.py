"""The channel list left of the dope sheet's keys: object groups (collapsible), channel names, toggles.

Clicking a group selects its object (Shift extends), clicking its triangle or double-clicking it
collapses it; clicking a channel (a curve or a rotation track, "Rotation (Quaternion)") selects all
of its keys (Shift extends, Ctrl toggles). Names too
long for the column are elided in the middle ("Airplane (Eu…ernion)"); hovering a row shows its
full name.

At the right of every row, as in Blender's Dope Sheet, two toggles: the checkbox (ticked: the
channel plays; unticked: muted, its property keeps its rest value) and the padlock (closed: locked,
its keys cannot be moved or deleted). On a group row they show and set all of the group's channels
(its rotation tracks included; a dash when mixed). Each click is one undo step
(``gui.keys.channel_flags.toggle_channel_flag``). The curve editor's list has the eye (hide); the
dope sheet has no use for it.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QColor, QFont, QPainter, QPainterPath, QPen, QPixmap, QPolygonF
from PySide6.QtWidgets import QToolTip, QWidget

from animeditor.core.channel_flags import channel_name
from animeditor.gui.context import EditorContext
from animeditor.gui.dope_sheet.rows import SheetRow
from animeditor.gui.dope_sheet.view import DopeSheetView
from animeditor.gui.keys import theme
from animeditor.gui.keys.channel_flags import toggle_channel_flag
from animeditor.gui.keys.time_ruler import RULER_HEIGHT_PX

_TRIANGLE_PX = 20
_INDENT_PX = 24
TOGGLE_PX = 16          # one toggle's square (hit area)
_TOGGLE_GAP_PX = 2
_RIGHT_PAD_PX = 4
TOGGLES: tuple[str, ...] = ("mute", "lock")   # left to right
_TIPS = {"mute": "Mute: untick to stop this channel playing (its property keeps its rest value)",
         "lock": "Lock: its keys cannot be moved, deleted or edited"}
_ICON_ON = QColor("#e6e6e6")
_ICON_OFF = QColor("#7c7c7c")
_LOCKED = QColor("#f0c060")


class ChannelList(QWidget):
    """Channel names and toggles, aligned with the key rows of the canvas."""

    view_changed = Signal()    # scrolled
    layout_changed = Signal()  # a group collapsed or expanded

    def __init__(self, view: DopeSheetView, stack=None, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.view = view
        self.stack = stack
        self.setMinimumWidth(120)
        self.setMouseTracking(True)
        self.setAttribute(Qt.WidgetAttribute.WA_OpaquePaintEvent, True)
        self._bold = QFont(self.font())
        self._bold.setBold(True)

    def row_at(self, y: float) -> SheetRow | None:
        i = self.view.index.row_at(y - RULER_HEIGHT_PX + self.view.scroll_px)
        return None if i is None else self.view.rows[i]

    # ----------------------------------------------------------------- toggles
    def toggle_rect(self, row: SheetRow, flag: str) -> QRectF:
        """Where the ``flag`` toggle of ``row`` is (widget coordinates)."""
        n = len(TOGGLES)
        i = TOGGLES.index(flag)
        x = self.width() - _RIGHT_PAD_PX - (n - i) * TOGGLE_PX - (n - 1 - i) * _TOGGLE_GAP_PX
        y = RULER_HEIGHT_PX + row.top_px - self.view.scroll_px + (row.height_px - TOGGLE_PX) / 2
        return QRectF(x, y, TOGGLE_PX, TOGGLE_PX)

    def toggle_at(self, pos: QPointF) -> tuple[SheetRow, str] | None:
        row = self.row_at(pos.y())
        if row is None:
            return None
        for flag in TOGGLES:
            if self.toggle_rect(row, flag).adjusted(-1, -2, 1, 2).contains(pos):
                return row, flag
        return None

    def row_channels(self, row: SheetRow) -> list[tuple[str, str]]:
        """The channels a row's toggles act on: its curve or rotation track, or every channel of its
        group (the owner's curves and rotation tracks)."""
        doc = self.view.document
        return [(collection, cid) for collection, cid in row.channels() if cid in getattr(doc, collection)]

    def flag_state(self, row: SheetRow, flag: str) -> bool | None:
        """True when every channel of the row has ``flag`` on, False when none, None when mixed."""
        doc = self.view.document
        states = set()
        for collection, cid in self.row_channels(row):
            channel = getattr(doc, collection).get(cid)
            if channel is not None:
                states.add(bool(getattr(channel, flag, False)))
        return states.pop() if len(states) == 1 else (None if states else False)

    def toggle(self, row: SheetRow, flag: str) -> bool:
        """Click on a toggle: flip ``flag`` of the row's channels, one undo step; returns the new state."""
        view = self.view
        ctx = EditorContext(view.document, self.stack, view.selection)
        on = toggle_channel_flag(ctx, self.row_channels(row), flag)
        self.update()
        return on

    # ----------------------------------------------------------------- painting
    def paintEvent(self, event) -> None:  # noqa: N802 - Qt override
        p = QPainter(self)
        w, h = self.width(), self.height()
        view = self.view
        area = event.rect()
        if area.bottom() < RULER_HEIGHT_PX:  # a time change: only the frame readout at the top
            self._paint_header(p, w, h)
            p.end()
            return
        p.fillRect(area, theme.CHANNEL_PANEL)
        active = set(view.selection.bones and [view.selection.active_owner] or view.selection.objects)
        toggles_px = len(TOGGLES) * (TOGGLE_PX + _TOGGLE_GAP_PX) + _RIGHT_PAD_PX
        p.save()
        p.setClipRect(0, RULER_HEIGHT_PX, w, h - RULER_HEIGHT_PX)
        y0 = max(area.top(), RULER_HEIGHT_PX) - RULER_HEIGHT_PX + view.scroll_px
        y1 = area.bottom() + 1 - RULER_HEIGHT_PX + view.scroll_px
        for i in view.index.visible(y0, y1):
            row = view.rows[i]
            y = RULER_HEIGHT_PX + row.top_px - view.scroll_px
            rect = QRectF(0, y, w, row.height_px)
            states = {flag: self.flag_state(row, flag) for flag in TOGGLES}
            if row.kind == "object":
                p.fillRect(rect, theme.GROUP_ROW_ACTIVE if row.group in active else theme.GROUP_ROW)
                self._triangle(p, y + row.height_px / 2, row.group in view.collapsed)
                p.setFont(self._bold)
                text_rect = rect.adjusted(_TRIANGLE_PX, 0, -toggles_px - 2, 0)
                p.setPen(QPen(theme.TEXT_DIM if states["mute"] else theme.TEXT, 1))
            else:
                p.fillRect(rect, theme.ROW_EVEN if i % 2 == 0 else theme.ROW_ODD)
                p.fillRect(QRectF(_INDENT_PX - 12, y + 5, 4, row.height_px - 10), self._row_color(row))
                p.setFont(self.font())
                text_rect = rect.adjusted(_INDENT_PX, 0, -toggles_px - 2, 0)
                dim = states["mute"] or not view.has_selected(row.channel_id)
                p.setPen(QPen(theme.TEXT_DIM if dim else theme.TEXT, 1))
            if states["mute"]:
                p.setPen(QPen(QColor(theme.TEXT_DIM).darker(140), 1))
            label = p.fontMetrics().elidedText(row.label, Qt.TextElideMode.ElideMiddle, max(int(text_rect.width()), 0))
            p.drawText(text_rect, Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignLeft, label)
            for flag in TOGGLES:
                r = self.toggle_rect(row, flag)
                p.drawPixmap(QPointF(r.x(), r.y()), toggle_pixmap(flag, states[flag], p.device().devicePixelRatioF()))
        p.restore()
        self._paint_header(p, w, h)
        p.end()

    def _row_color(self, row: SheetRow) -> QColor:
        """The colour strip of a channel row: the curve's colour, a rotation track's own shade."""
        doc = self.view.document
        if row.kind != "track":
            return theme.curve_color(doc, row.curve_id)
        objects = list(doc.objects)
        return theme.channel_color("rotation_quaternion", 0, objects.index(row.object_id) if row.object_id in objects else 0)

    def _paint_header(self, p: QPainter, w: int, h: int) -> None:
        doc = self.view.document
        p.fillRect(QRectF(0, 0, w, RULER_HEIGHT_PX), theme.RULER)
        p.setPen(QPen(theme.TEXT_DIM, 1))
        p.drawText(QRectF(8, 0, w - 16, RULER_HEIGHT_PX), Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignLeft,
                   f"Frame {doc.frame:g}   {doc.time_s:.2f} s")
        p.setPen(QPen(theme.GRID_MAJOR, 1))
        p.drawLine(QPointF(w - 0.5, 0), QPointF(w - 0.5, h))

    def _triangle(self, p: QPainter, cy: float, collapsed: bool) -> None:
        p.save()
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(theme.TEXT_DIM)
        cx = _TRIANGLE_PX / 2
        if collapsed:
            pts = [QPointF(cx - 3, cy - 5), QPointF(cx + 4, cy), QPointF(cx - 3, cy + 5)]
        else:
            pts = [QPointF(cx - 5, cy - 3), QPointF(cx + 5, cy - 3), QPointF(cx, cy + 4)]
        p.drawPolygon(QPolygonF(pts))
        p.restore()

    # ----------------------------------------------------------------- mouse
    def mousePressEvent(self, event) -> None:  # noqa: N802 - Qt override
        if event.button() != Qt.MouseButton.LeftButton:
            return
        hit = self.toggle_at(event.position())
        if hit is not None:
            self.toggle(*hit)
            return
        row = self.row_at(event.position().y())
        if row is None:
            return
        mods = event.modifiers()
        sel = self.view.selection
        if row.kind == "object":
            if event.position().x() < _TRIANGLE_PX:
                self.toggle_collapsed(row.group)
            elif row.bone is not None and row.object_id in self.view.document.objects:
                sel.select_bones([(row.object_id, row.bone)], extend=bool(mods & Qt.KeyboardModifier.ShiftModifier))
            elif row.object_id in self.view.document.objects:
                sel.select_objects([row.object_id], extend=bool(mods & Qt.KeyboardModifier.ShiftModifier))
            return
        channel = self.view.row_channel(row)
        if channel is None:
            return
        pairs = [(row.channel_id, kid) for kid in channel.key_ids]
        if mods & Qt.KeyboardModifier.ControlModifier:
            sel.select_keys(pairs, toggle=True)
        else:
            sel.select_keys(pairs, extend=bool(mods & Qt.KeyboardModifier.ShiftModifier))

    def mouseDoubleClickEvent(self, event) -> None:  # noqa: N802 - Qt override
        if self.toggle_at(event.position()) is not None:
            self.mousePressEvent(event)  # a fast second click on a toggle toggles again
            return
        row = self.row_at(event.position().y())
        if row is not None and row.kind == "object" and event.position().x() >= _TRIANGLE_PX:
            self.toggle_collapsed(row.group)

    def toggle_collapsed(self, group: str) -> None:
        """Collapse or expand a group: an object's id or a bone's owner path."""
        self.view.collapsed ^= {group}
        self.layout_changed.emit()

    def wheelEvent(self, event) -> None:  # noqa: N802 - Qt override
        self.view.scroll_px -= int(event.angleDelta().y() / 120.0 * 60)
        self.view.clamp_scroll(self.height() - RULER_HEIGHT_PX)
        self.view_changed.emit()
        event.accept()

    # ----------------------------------------------------------------- tooltips
    def tooltip_at(self, pos: QPointF) -> str:
        """What hovering ``pos`` shows: a toggle's meaning, or the row's full name."""
        hit = self.toggle_at(pos)
        if hit is not None:
            row, flag = hit
            state = self.flag_state(row, flag)
            now = {True: "on", False: "off", None: "mixed"}[state]
            return f"{_TIPS[flag]} — {now}"
        row = self.row_at(pos.y())
        if row is None:
            return ""
        if row.kind == "object":
            n = len(row.channel_ids)
            return f"{row.label} — {n} channel{'s' * (n != 1)}"
        if row.kind == "track":
            track = self.view.row_channel(row)
            name = channel_name(self.view.document, track.target) if track is not None else row.label
            return f"{name} — {len(track) if track is not None else 0} keys (a rotation track: W X Y Z together)"
        group = next((r for r in self.view.rows if r.kind == "object" and r.group == row.group), None)
        return f"{group.label} · {row.label}" if group is not None else row.label

    def event(self, event) -> bool:  # noqa: A003 - Qt override
        if event.type() == QEvent.Type.ToolTip:
            text = self.tooltip_at(QPointF(event.pos()))
            if text:
                QToolTip.showText(event.globalPos(), text, self)
            else:
                QToolTip.hideText()
                event.ignore()
            return True
        return super().event(event)


_PIXMAPS: dict[tuple[str, object, float], QPixmap] = {}


def toggle_pixmap(flag: str, state: bool | None, dpr: float = 1.0) -> QPixmap:
    """A toggle's icon (``TOGGLE_PX`` square), painted once per flag, state and pixel ratio."""
    key = (flag, state, dpr)
    pixmap = _PIXMAPS.get(key)
    if pixmap is None:
        pixmap = QPixmap(round(TOGGLE_PX * dpr), round(TOGGLE_PX * dpr))
        pixmap.setDevicePixelRatio(dpr)
        pixmap.fill(Qt.GlobalColor.transparent)
        painter = QPainter(pixmap)
        paint_toggle(painter, QRectF(0, 0, TOGGLE_PX, TOGGLE_PX), flag, state)
        painter.end()
        _PIXMAPS[key] = pixmap
    return pixmap


def paint_toggle(p: QPainter, rect: QRectF, flag: str, state: bool | None) -> None:
    """Draw a channel toggle: the mute checkbox (ticked when the channel plays) or the padlock
    (closed and amber when locked); ``state`` None (a group with both) draws a dash / half shackle."""
    p.save()
    p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    c = rect.center()
    if flag == "mute":
        box = QRectF(c.x() - 5.5, c.y() - 5.5, 11, 11)
        playing = state is False
        p.setPen(QPen(_ICON_ON if playing else _ICON_OFF, 1.2))
        p.setBrush(QColor("#4a4a4a") if playing else QColor("#2b2b2b"))
        p.drawRoundedRect(box, 2, 2)
        if playing:
            p.setPen(QPen(_ICON_ON, 1.8, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap, Qt.PenJoinStyle.RoundJoin))
            p.drawPolyline(QPolygonF([QPointF(c.x() - 3, c.y()), QPointF(c.x() - 0.8, c.y() + 2.5),
                                      QPointF(c.x() + 3.2, c.y() - 2.8)]))
        elif state is None:
            p.setPen(QPen(_ICON_ON, 1.8, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap))
            p.drawLine(QPointF(c.x() - 3, c.y()), QPointF(c.x() + 3, c.y()))
    else:
        locked = state is True
        color = _LOCKED if locked else (_ICON_ON if state is None else _ICON_OFF)
        body = QRectF(c.x() - 4.5, c.y() - 0.5, 9, 6.5)
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(color)
        p.drawRoundedRect(body, 1.2, 1.2)
        shackle = QPainterPath()
        if locked:
            shackle.moveTo(c.x() - 2.8, c.y() - 0.5)
            shackle.lineTo(c.x() - 2.8, c.y() - 3)
            shackle.arcTo(QRectF(c.x() - 2.8, c.y() - 6, 5.6, 6), 180, -180)
            shackle.lineTo(c.x() + 2.8, c.y() - 0.5)
        else:  # open: the shackle swung up and to the side
            shackle.moveTo(c.x() + 2.8, c.y() - 0.5)
            shackle.lineTo(c.x() + 2.8, c.y() - 4)
            shackle.arcTo(QRectF(c.x() + 2.8, c.y() - 7, 5.6, 6), 180, -180)
            shackle.lineTo(c.x() + 8.4, c.y() - 3)
        p.setBrush(Qt.BrushStyle.NoBrush)
        p.setPen(QPen(color, 1.6, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap))
        p.drawPath(shackle)
    p.restore()
