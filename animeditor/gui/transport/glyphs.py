"""Painted icons of the transport buttons, drawn with QPainter so they look alike on every style.

``icon(name)`` for ``"jump_start"``, ``"jump_end"``, ``"prev_key"``, ``"next_key"``, ``"play"``,
``"play_reverse"``, ``"pause"``, ``"stop"``, ``"record"`` and ``"loop"``; cached per name.
"""

from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QIcon, QPainter, QPainterPath, QPen, QPixmap, QPolygonF

GLYPH = QColor("#dcdcdc")
RECORD_RED = QColor("#e04040")
_SIZE_PX = 32  # drawn at 32 px, shown at 16: crisp at a device pixel ratio of 2 too

_CACHE: dict[str, QIcon] = {}


def _triangle(p: QPainter, x0: float, x1: float, cy: float, half_h: float) -> None:
    """A filled triangle with its base at x0 and its tip at x1 (either way round)."""
    p.drawPolygon(QPolygonF([QPointF(x0, cy - half_h), QPointF(x1, cy), QPointF(x0, cy + half_h)]))


def _diamond(p: QPainter, cx: float, cy: float, r: float) -> None:
    p.drawPolygon(QPolygonF([QPointF(cx, cy - r), QPointF(cx + r, cy), QPointF(cx, cy + r), QPointF(cx - r, cy)]))


def _paint(p: QPainter, name: str) -> None:
    s = float(_SIZE_PX)
    c = s / 2
    p.setPen(Qt.PenStyle.NoPen)
    p.setBrush(GLYPH)
    if name == "play":
        _triangle(p, 9, 25, c, 9)
    elif name == "play_reverse":
        _triangle(p, 23, 7, c, 9)
    elif name == "pause":
        p.drawRect(QRectF(9, 7, 5, 18))
        p.drawRect(QRectF(18, 7, 5, 18))
    elif name == "stop":
        p.drawRect(QRectF(8, 8, 16, 16))
    elif name == "jump_start":
        p.drawRect(QRectF(6, 7, 3, 18))
        _triangle(p, 18, 9, c, 8)
        _triangle(p, 27, 18, c, 8)
    elif name == "jump_end":
        p.drawRect(QRectF(23, 7, 3, 18))
        _triangle(p, 14, 23, c, 8)
        _triangle(p, 5, 14, c, 8)
    elif name == "prev_key":
        p.drawRect(QRectF(5, 8, 3, 16))
        _triangle(p, 16, 9, c, 7)
        _diamond(p, 22, c, 6)
    elif name == "next_key":
        p.drawRect(QRectF(24, 8, 3, 16))
        _triangle(p, 16, 23, c, 7)
        _diamond(p, 10, c, 6)
    elif name == "record":
        p.setBrush(RECORD_RED)
        p.setPen(QPen(QColor("#f4f4f4"), 2))
        p.drawEllipse(QPointF(c, c), 8, 8)
    elif name == "loop":
        p.setBrush(Qt.BrushStyle.NoBrush)
        p.setPen(QPen(GLYPH, 3, Qt.PenStyle.SolidLine, Qt.PenCapStyle.FlatCap))
        path = QPainterPath()
        path.moveTo(10, 21)
        path.arcTo(QRectF(5, 9, 12, 12), 270, -180)
        path.lineTo(22, 9)
        path.moveTo(22, 11)
        path.arcTo(QRectF(15, 11, 12, 12), 90, -180)
        path.lineTo(10, 23)
        p.drawPath(path)
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(GLYPH)
        _triangle(p, 19, 25, 10, 5)
        _triangle(p, 13, 7, 23, 5)
    else:
        raise KeyError(f"no transport glyph named {name!r}")


def icon(name: str) -> QIcon:
    """The icon of a transport button (see the module docstring for the names)."""
    cached = _CACHE.get(name)
    if cached is not None:
        return cached
    pixmap = QPixmap(_SIZE_PX, _SIZE_PX)
    pixmap.fill(Qt.GlobalColor.transparent)
    p = QPainter(pixmap)
    p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    _paint(p, name)
    p.end()
    result = QIcon(pixmap)
    _CACHE[name] = result
    return result


NAMES: tuple[str, ...] = ("jump_start", "jump_end", "prev_key", "next_key", "play", "play_reverse", "pause",
                          "stop", "record", "loop")
