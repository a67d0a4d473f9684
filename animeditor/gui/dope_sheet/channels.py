"""The channel list left of the dope sheet's keys: object groups (collapsible) and channel names.

Clicking a group selects its object (Shift extends), clicking its triangle or double-clicking it
collapses it; clicking a channel selects all of its keys (Shift extends, Ctrl toggles).
"""

from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QFont, QPainter, QPen, QPolygonF
from PySide6.QtWidgets import QWidget

from animeditor.gui.keys import theme
from animeditor.gui.keys.channel_rows import ChannelRow
from animeditor.gui.dope_sheet.view import DopeSheetView
from animeditor.gui.keys.time_ruler import RULER_HEIGHT_PX

_TRIANGLE_PX = 20
_INDENT_PX = 24


class ChannelList(QWidget):
    """Channel names, aligned with the key rows of the canvas."""

    view_changed = Signal()    # scrolled
    layout_changed = Signal()  # a group collapsed or expanded

    def __init__(self, view: DopeSheetView, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.view = view
        self.setMinimumWidth(120)
        self.setAttribute(Qt.WidgetAttribute.WA_OpaquePaintEvent, True)
        self._bold = QFont(self.font())
        self._bold.setBold(True)

    def row_at(self, y: float) -> ChannelRow | None:
        i = self.view.index.row_at(y - RULER_HEIGHT_PX + self.view.scroll_px)
        return None if i is None else self.view.rows[i]

    def paintEvent(self, event) -> None:  # noqa: N802 - Qt override
        p = QPainter(self)
        w, h = self.width(), self.height()
        view = self.view
        doc = view.document
        p.fillRect(0, 0, w, h, theme.CHANNEL_PANEL)
        active = set(view.selection.bones and [view.selection.active_owner] or view.selection.objects)
        p.save()
        p.setClipRect(0, RULER_HEIGHT_PX, w, h - RULER_HEIGHT_PX)
        for i in view.index.visible(view.scroll_px, view.scroll_px + h - RULER_HEIGHT_PX):
            row = view.rows[i]
            y = RULER_HEIGHT_PX + row.top_px - view.scroll_px
            rect = QRectF(0, y, w, row.height_px)
            if row.kind == "object":
                p.fillRect(rect, theme.GROUP_ROW_ACTIVE if row.group in active else theme.GROUP_ROW)
                self._triangle(p, y + row.height_px / 2, row.group in view.collapsed)
                p.setFont(self._bold)
                p.setPen(QPen(theme.TEXT, 1))
                p.drawText(rect.adjusted(_TRIANGLE_PX, 0, -4, 0),
                           Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignLeft, row.label)
                continue
            p.fillRect(rect, theme.ROW_EVEN if i % 2 == 0 else theme.ROW_ODD)
            p.fillRect(QRectF(_INDENT_PX - 12, y + 5, 4, row.height_px - 10), theme.curve_color(doc, row.curve_id))
            p.setFont(self.font())
            p.setPen(QPen(theme.TEXT if view.has_selected(row.curve_id) else theme.TEXT_DIM, 1))
            p.drawText(rect.adjusted(_INDENT_PX, 0, -4, 0),
                       Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignLeft, row.label)
        p.restore()
        p.fillRect(QRectF(0, 0, w, RULER_HEIGHT_PX), theme.RULER)
        p.setPen(QPen(theme.TEXT_DIM, 1))
        p.drawText(QRectF(8, 0, w - 16, RULER_HEIGHT_PX), Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignLeft,
                   f"Frame {doc.frame:g}   {doc.time_s:.2f} s")
        p.setPen(QPen(theme.GRID_MAJOR, 1))
        p.drawLine(QPointF(w - 0.5, 0), QPointF(w - 0.5, h))
        p.end()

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

    def mousePressEvent(self, event) -> None:  # noqa: N802 - Qt override
        row = self.row_at(event.position().y())
        if row is None or event.button() != Qt.MouseButton.LeftButton:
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
        curve = self.view.document.curves.get(row.curve_id)
        if curve is None:
            return
        pairs = [(row.curve_id, kid) for kid in curve.key_ids]
        if mods & Qt.KeyboardModifier.ControlModifier:
            sel.select_keys(pairs, toggle=True)
        else:
            sel.select_keys(pairs, extend=bool(mods & Qt.KeyboardModifier.ShiftModifier))

    def mouseDoubleClickEvent(self, event) -> None:  # noqa: N802 - Qt override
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
