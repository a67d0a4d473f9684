"""The channel list of the curve editor: which curves it shows, and their toggles.

It lists the channels of the selected objects (of the selected bones, for an armature whose bones
are selected; all channels when nothing is selected), in the dope sheet's order: one group row per
owner (object or bone), then its channels, each with its curve colour; rotation channels say they
are shown in degrees. A channel row under its group reads "Rotation X (°)" (its item text, and
tooltip, is the full "Airplane (Euler XYZ) · Rotation X (°)"); names elide in the middle
("Airplane wit…(Euler XYZ)") with the full name in the tooltip; the toggles stay at the right edge. Selecting some rows narrows the plot down to them (a group row stands for its
channels); with none selected, every listed curve shows.

Each row ends with Blender's channel toggles, clickable: a speaker for **mute**, a padlock for
**lock**, an eye for **hide**, a star for **solo**. A group row's toggle shows and sets all of its
channels. Mute, lock and hide are the channels' own flags (the list only asks for them to change:
``flag_toggled(targets, flag)``, the editor runs the undoable command); solo is the curve editor's
view state (kept here, not saved, not undoable): while any channel is soloed only the soloed ones
show. Hidden channels are listed (greyed, so they can be shown again) but not drawn.

A quaternion rotation track of a listed owner is listed as four rows, "Quaternion W" ... "Quaternion
Z" (``gui.curve_editor.tracks``: drawn, read-only), after the owner's location rows; an owner with
only a track gets its own group row. Their mute / lock / hide toggles are the track's flags (all
four rows show the same), solo and picking work per component as for curves.
"""

from __future__ import annotations

import math

from PySide6.QtCore import QPointF, QRect, QRectF, QSize, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QFont, QIcon, QPainter, QPainterPath, QPen, QPixmap, QPolygonF
from PySide6.QtWidgets import (QAbstractItemView, QListWidget, QListWidgetItem, QStyledItemDelegate,
                               QStyleOptionViewItem, QWidget)

from animeditor.core.properties import all_properties
from animeditor.core.skeleton.armature import armature_of
from animeditor.core.target import parse_target
from animeditor.gui.keys import theme
from animeditor.gui.curve_editor.display import unit_scale
from animeditor.gui.curve_editor.tracks import component_color, component_label
from animeditor.gui.keys.channel_rows import ChannelRow, build_rows

TOGGLES = ("mute", "lock", "hide", "solo")
TOGGLE_TIPS = {"mute": "Mute: not evaluated (the property keeps its rest value)",
               "lock": "Lock: keys cannot be edited", "hide": "Hide: not drawn in the curve editor",
               "solo": "Solo: show only the soloed channels in the curve editor"}
ICON_PX = 16
_ROLE = Qt.ItemDataRole.UserRole          # a channel's curve id (None for a group row)
_GROUP_ROLE = Qt.ItemDataRole.UserRole + 1  # a group row: (owner, curve ids)
_SHORT_ROLE = Qt.ItemDataRole.UserRole + 2  # a channel row's name without its group's
_TRACK_ROLE = Qt.ItemDataRole.UserRole + 3  # a track component's row: (track id, 0..3); a group's: its components
_ON = QColor("#e8e8e8")
_OFF = QColor("#6c6c6c")
_ACCENT = {"mute": QColor("#f07070"), "lock": QColor("#f0c060"), "hide": QColor("#9ab8f0"), "solo": QColor("#ffd040")}


def _flag(curve, name: str) -> bool:
    return bool(getattr(curve, name, False))


def _owner_rank(document, owner: str) -> tuple:
    """Where an owner's group goes: objects in document order, an armature's bones after it in bone order."""
    objects = list(document.objects)
    try:
        t = parse_target(owner + "/location")
    except ValueError:
        return (len(objects), 0, owner)
    base = objects.index(t.object_id) if t.object_id in objects else len(objects)
    if t.bone is None:
        return (base, -1, "")
    try:
        rank = armature_of(document.objects[t.object_id]).index.get(t.bone, 1 << 20)
    except (KeyError, ValueError, TypeError):
        rank = 1 << 20
    return (base, rank, t.bone)


def _track_owners(document, objects: set[str], bone_owners: dict[str, set[str]]) -> dict[str, list[str]]:
    """``{owner: [track ids]}`` of the rotation tracks listed for these objects (all when empty)."""
    out: dict[str, list[str]] = {}
    for tid, track in document.rotation_tracks.items():
        try:
            t = parse_target(track.target)
        except ValueError:
            continue
        if (objects and t.object_id not in objects) or (t.object_id in bone_owners
                                                         and t.owner not in bone_owners[t.object_id]):
            continue
        out.setdefault(t.owner, []).append(tid)
    return out


class _ToggleDelegate(QStyledItemDelegate):
    """Draws a row's text elided in the middle, then its four toggle icons at the right."""

    def __init__(self, channel_list: "CurveChannelList") -> None:
        super().__init__(channel_list)
        self.channel_list = channel_list

    def sizeHint(self, option, index) -> QSize:  # noqa: N802 - Qt override
        # as wide as the list (the text elides; the toggles sit at the right edge, never scrolled off)
        size = super().sizeHint(option, index)
        return QSize(max(self.channel_list.viewport().width() - 2, 40), max(size.height(), 20))

    def initStyleOption(self, option, index) -> None:  # noqa: N802 - Qt override
        super().initStyleOption(option, index)
        short = index.data(_SHORT_ROLE)
        if short:  # a channel under its group row reads "Rotation X (°)"; the full name is its text and tooltip
            option.text = short

    def paint(self, painter: QPainter, option: QStyleOptionViewItem, index) -> None:
        item = self.channel_list.itemFromIndex(index)
        group = item is not None and item.data(_GROUP_ROLE) is not None
        if group:
            painter.fillRect(option.rect, theme.GROUP_ROW)
        text_option = QStyleOptionViewItem(option)
        right = self.channel_list.viewport().width() - self.channel_list.toggles_width()
        text_option.rect = QRect(option.rect.left() + (0 if group else 10), option.rect.top(),
                                 max(right - option.rect.left() - (0 if group else 10), 0), option.rect.height())
        text_option.textElideMode = Qt.TextElideMode.ElideMiddle
        states = self.channel_list.states(item) if item is not None else {}
        if states.get("hide") or states.get("lock"):
            text_option.palette.setColor(text_option.palette.ColorRole.Text, theme.TEXT_DIM)
            text_option.palette.setColor(text_option.palette.ColorRole.HighlightedText, theme.TEXT_DIM)
        super().paint(painter, text_option, index)
        painter.save()
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        for name in TOGGLES:
            rect = self.channel_list.toggle_rect(option.rect, name)
            draw_toggle(painter, QRectF(rect), name, states.get(name, False))
        painter.restore()


def draw_toggle(p: QPainter, r: QRectF, name: str, state) -> None:
    """One toggle icon in ``r``; ``state`` True (on), False (off) or None (a group's mixed channels)."""
    on = state is True
    color = _ACCENT[name] if on else (_ON if state is None else _OFF)
    if state is None:
        color = QColor(color)
        color.setAlpha(170)
    pen = QPen(color, 1.4)
    p.setPen(pen)
    p.setBrush(Qt.BrushStyle.NoBrush)
    c = r.center()
    s = min(r.width(), r.height()) / 16.0
    if name == "mute":  # a speaker; muted: crossed out
        body = QPolygonF([QPointF(c.x() - 6 * s, c.y() - 2 * s), QPointF(c.x() - 3 * s, c.y() - 2 * s),
                          QPointF(c.x() + 1 * s, c.y() - 5.5 * s), QPointF(c.x() + 1 * s, c.y() + 5.5 * s),
                          QPointF(c.x() - 3 * s, c.y() + 2 * s), QPointF(c.x() - 6 * s, c.y() + 2 * s)])
        p.setBrush(QBrush(color))
        p.drawPolygon(body)
        p.setBrush(Qt.BrushStyle.NoBrush)
        if on:
            p.drawLine(QPointF(c.x() + 3 * s, c.y() - 3 * s), QPointF(c.x() + 7 * s, c.y() + 3 * s))
            p.drawLine(QPointF(c.x() + 3 * s, c.y() + 3 * s), QPointF(c.x() + 7 * s, c.y() - 3 * s))
        else:
            arc = QRectF(c.x() - 2 * s, c.y() - 4 * s, 8 * s, 8 * s)
            p.drawArc(arc, -50 * 16, 100 * 16)
    elif name == "lock":  # a padlock: closed when locked, its shackle open when not
        p.setBrush(QBrush(color))
        p.drawRoundedRect(QRectF(c.x() - 5 * s, c.y() - 0.5 * s, 10 * s, 7 * s), 1.5 * s, 1.5 * s)
        p.setBrush(Qt.BrushStyle.NoBrush)
        shackle = QPainterPath()
        left = c.x() - 3.2 * s
        lift = 0.0 if on else 2.5 * s  # unlocked: the shackle lifted out of the body
        shackle.moveTo(left, c.y() - 0.5 * s - lift)
        shackle.lineTo(left, c.y() - 3.5 * s - lift)
        shackle.arcTo(QRectF(left, c.y() - 6.7 * s - lift, 6.4 * s, 6.4 * s), 180, -180)
        shackle.lineTo(left + 6.4 * s, c.y() - (0.5 * s if on else 3.5 * s) - (0.0 if on else lift - 2.5 * s))
        p.drawPath(shackle)
    elif name == "hide":  # an eye: open when shown, closed (lashes down) when hidden
        eye = QPainterPath()
        eye.moveTo(c.x() - 6.5 * s, c.y())
        eye.quadTo(c.x(), c.y() - 6.5 * s, c.x() + 6.5 * s, c.y())
        eye.quadTo(c.x(), c.y() + 6.5 * s, c.x() - 6.5 * s, c.y())
        if on:  # closed: the lower lid and lashes
            closed = QPainterPath()
            closed.moveTo(c.x() - 6.5 * s, c.y() - 1 * s)
            closed.quadTo(c.x(), c.y() + 5 * s, c.x() + 6.5 * s, c.y() - 1 * s)
            p.drawPath(closed)
            for dx in (-3.5, 0.0, 3.5):
                p.drawLine(QPointF(c.x() + dx * s, c.y() + 2 * s), QPointF(c.x() + dx * 1.3 * s, c.y() + 4.5 * s))
        else:
            p.drawPath(eye)
            p.setBrush(QBrush(color))
            p.drawEllipse(c, 2.2 * s, 2.2 * s)
    else:  # solo: a star, filled when soloed
        points = []
        for i in range(10):
            radius = (6.5 if i % 2 == 0 else 2.8) * s
            angle = -math.pi / 2 + i * math.pi / 5
            points.append(QPointF(c.x() + radius * math.cos(angle), c.y() + radius * math.sin(angle)))
        if on:
            p.setBrush(QBrush(color))
        p.drawPolygon(QPolygonF(points))


class CurveChannelList(QListWidget):
    """Channels listed for the curve editor; ``shown_changed`` when the shown set may differ,
    ``flag_toggled(targets, flag)`` when a mute / lock / hide icon was clicked (``targets``: the
    channel keys ``("curves", id)`` of the row, or of a group row's channels)."""

    shown_changed = Signal()
    flag_toggled = Signal(list, str)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._listed: list[str] = []
        self._listed_tracks: list[tuple[str, int]] = []
        self._group_tracks: dict[str, list[str]] = {}
        self._document = None
        self.solo: set[str] = set()
        self.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        self.setTextElideMode(Qt.TextElideMode.ElideMiddle)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setResizeMode(QListWidget.ResizeMode.Adjust)
        self.setMouseTracking(True)
        self.setItemDelegate(_ToggleDelegate(self))
        self.setStyleSheet(f"QListWidget {{ background: {theme.CHANNEL_PANEL.name()}; color: {theme.TEXT.name()}; "
                           f"border: none; }} QListWidget::item:selected {{ background: "
                           f"{theme.GROUP_ROW_ACTIVE.name()}; }}")
        self.itemSelectionChanged.connect(self.shown_changed)

    # ----------------------------------------------------------------- rows
    def rebuild(self, document, object_ids, bones=()) -> None:
        """List the channels of ``object_ids`` (all when empty; of an armature with selected
        ``bones`` (``(armature, bone)`` pairs), only those bones'), keeping the picked ones picked."""
        self._document = document
        objects = set(object_ids)
        rows = build_rows(document, set(), objects if objects else None)
        bone_owners: dict[str, set[str]] = {}
        for armature, bone in bones:
            bone_owners.setdefault(armature, set()).add(f"{armature}/bones[{bone}]")
        rows = [r for r in rows if r.object_id not in bone_owners or r.group in bone_owners[r.object_id]]
        rows = self._with_tracks(document, rows, _track_owners(document, objects, bone_owners))
        names = {r.group: r.label for r in rows if r.kind == "object"}
        keep = set(self.picked()) | set(self.picked_tracks())
        self.blockSignals(True)
        self.clear()
        self._listed = []
        self._listed_tracks = []
        bold = QFont(self.font())
        bold.setBold(True)
        for r in rows:
            if r.kind == "object":
                item = QListWidgetItem(r.label)
                item.setData(_GROUP_ROLE, (r.group, tuple(c for c in r.curve_ids if c in document.curves)))
                components = tuple((tid, k) for tid in self._group_tracks.get(r.group, ()) for k in range(4))
                item.setData(_TRACK_ROLE, components)
                item.setFont(bold)
                n = len(r.curve_ids) + len(components)
                item.setToolTip(f"{r.label}: {n} channel{'s' if n != 1 else ''} "
                                "(select to show only these; the icons set all of them)")
                self.addItem(item)
                continue
            if r.kind == "track":
                self._add_track_row(document, r, names, keep)
                continue
            unit = " (°)" if unit_scale(document.curves[r.curve_id].target) != 1.0 else ""
            text = f"{names.get(r.group, r.group)} · {r.label}{unit}"
            item = QListWidgetItem(text)
            item.setData(_ROLE, r.curve_id)
            item.setData(_SHORT_ROLE, f"{r.label}{unit}")
            item.setToolTip(f"{text}\n{document.curves[r.curve_id].target}")
            swatch = QPixmap(10, 10)
            swatch.fill(theme.curve_color(document, r.curve_id))
            item.setIcon(QIcon(swatch))
            self.addItem(item)
            item.setSelected(r.curve_id in keep)
            self._listed.append(r.curve_id)
        self.solo &= set(self._listed) | set(self._listed_tracks)
        self.blockSignals(False)
        self.shown_changed.emit()

    def _with_tracks(self, document, rows: list[ChannelRow], tracks: dict[str, list[str]]) -> list[ChannelRow]:
        """``rows`` with a ``"track"`` row (``curve_ids``: the track id) per listed rotation track, after
        its owner's location rows; owners with only tracks get a group row, in owner order."""
        self._group_tracks = tracks
        if not tracks:
            return rows
        order = {spec.name: i for i, spec in enumerate(all_properties())}
        after = order.get("rotation_quaternion", 0)
        blocks: dict[str, list[ChannelRow]] = {}
        for r in rows:
            blocks.setdefault(r.group, []).append(r)
        for owner in tracks:
            if owner not in blocks:
                t = parse_target(owner + "/location")
                obj = document.objects.get(t.object_id)
                name = obj.name if obj is not None and obj.name else t.object_id
                label = name if t.bone is None else f"{name} ▸ {t.bone}"
                blocks[owner] = [ChannelRow("object", t.object_id, (), label, 0, 0, owner, t.bone)]
        out: list[ChannelRow] = []
        for owner in sorted(blocks, key=lambda o: _owner_rank(document, o)):
            block = blocks[owner]
            extra = [ChannelRow("track", block[0].object_id, (tid,), "Quaternion Rotation", 0, 0, owner, block[0].bone)
                     for tid in tracks.get(owner, ())]
            at = len(block)
            for i, r in enumerate(block[1:], start=1):
                try:
                    prop = parse_target(document.curves[r.curve_id].target).property
                except (KeyError, ValueError):
                    continue
                if order.get(prop, len(order)) > after:
                    at = i
                    break
            out += block[:at] + extra + block[at:]
        return out

    def _add_track_row(self, document, r: ChannelRow, names: dict, keep: set) -> None:
        """The four component rows of one rotation track."""
        tid = r.curve_id
        track = document.rotation_tracks[tid]
        group = names.get(r.group, r.group)
        for k in range(4):
            label = component_label(k)
            text = f"{group} · {label}"
            item = QListWidgetItem(text)
            item.setData(_TRACK_ROLE, (tid, k))
            item.setData(_SHORT_ROLE, label)
            item.setToolTip(f"{text} (a rotation track: W X Y Z interpolated together; read-only here, its keys "
                            f"are edited in the dope sheet or the rotation inspector)\n{track.target}")
            swatch = QPixmap(10, 10)
            swatch.fill(component_color(document, tid, k))
            item.setIcon(QIcon(swatch))
            self.addItem(item)
            item.setSelected((tid, k) in keep)
            self._listed_tracks.append((tid, k))

    def channel_items(self) -> list[QListWidgetItem]:
        """The curves' rows (not the groups', nor the track components')."""
        return [self.item(i) for i in range(self.count()) if self.item(i).data(_ROLE) is not None]

    def track_items(self) -> list[QListWidgetItem]:
        """The rows of the rotation tracks' components, "Quaternion W" ..."""
        return [self.item(i) for i in range(self.count())
                if self.item(i).data(_GROUP_ROLE) is None and self.item(i).data(_TRACK_ROLE) is not None]

    def item_for(self, key) -> QListWidgetItem | None:
        """The row of a curve id, of a track component ``(track id, 0..3)``, or of an owner's group
        (``"ball"``, ``"rig/bones[arm]"``)."""
        for i in range(self.count()):
            item = self.item(i)
            group = item.data(_GROUP_ROLE)
            if group is not None:
                if group[0] == key:
                    return item
            elif item.data(_ROLE) == key or (isinstance(key, tuple) and item.data(_TRACK_ROLE) is not None
                                             and tuple(item.data(_TRACK_ROLE)) == key):
                return item
        return None

    def curve_ids_of(self, item: QListWidgetItem) -> tuple[str, ...]:
        group = item.data(_GROUP_ROLE)
        if group is not None:
            return tuple(group[1])
        cid = item.data(_ROLE)
        return (cid,) if cid is not None else ()

    def components_of(self, item: QListWidgetItem) -> tuple[tuple[str, int], ...]:
        """The track components a row stands for (a group: all of its tracks')."""
        data = item.data(_TRACK_ROLE)
        if data is None:
            return ()
        if item.data(_GROUP_ROLE) is not None:
            return tuple(tuple(c) for c in data)
        return (tuple(data),)

    # ----------------------------------------------------------------- toggles
    def toggles_width(self) -> int:
        return len(TOGGLES) * ICON_PX + 6

    def toggle_rect(self, row_rect: QRect, name: str) -> QRect:
        """Where a row's toggle is: at the list's right edge, whatever the row's width."""
        i = TOGGLES.index(name)
        right = self.viewport().width() - 4 - (len(TOGGLES) - 1 - i) * ICON_PX
        top = row_rect.top() + (row_rect.height() - ICON_PX) // 2
        return QRect(right - ICON_PX + 1, top, ICON_PX, ICON_PX)

    def toggle_at(self, pos) -> tuple[QListWidgetItem, str] | None:
        """The row and toggle under a viewport position, or None."""
        item = self.itemAt(pos)
        if item is None:
            return None
        rect = self.visualItemRect(item)
        for name in TOGGLES:
            if self.toggle_rect(rect, name).contains(pos):
                return item, name
        return None

    def toggle_pos(self, key, name: str):
        """Viewport position of a row's toggle (tests click it)."""
        item = self.item_for(key)
        return self.toggle_rect(self.visualItemRect(item), name).center()

    def states(self, item: QListWidgetItem) -> dict:
        """Each toggle's state for a row: True, False, or None (a group whose channels differ)."""
        doc = self._document
        cids = [c for c in self.curve_ids_of(item) if doc is not None and c in doc.curves]
        comps = [c for c in self.components_of(item) if doc is not None and c[0] in doc.rotation_tracks]
        out = {}
        for name in TOGGLES:
            values = {(c in self.solo) if name == "solo" else _flag(doc.curves[c], name) for c in cids}
            values |= {(c in self.solo) if name == "solo" else _flag(doc.rotation_tracks[c[0]], name) for c in comps}
            out[name] = values.pop() if len(values) == 1 else (None if values else False)
        return out

    def mousePressEvent(self, event) -> None:  # noqa: N802 - Qt override
        hit = self.toggle_at(event.position().toPoint())
        if hit is None or event.button() != Qt.MouseButton.LeftButton:
            return super().mousePressEvent(event)
        item, name = hit
        event.accept()
        doc = self._document
        cids = [c for c in self.curve_ids_of(item) if doc is not None and c in doc.curves]
        comps = [c for c in self.components_of(item) if doc is not None and c[0] in doc.rotation_tracks]
        if not cids and not comps:
            return
        on = self.states(item)[name] is not True  # a mixed group turns on
        if name == "solo":
            chosen = set(cids) | set(comps)
            self.solo = (self.solo | chosen) if on else (self.solo - chosen)
            self.viewport().update()
            self.shown_changed.emit()
        else:   # a track component's flags are its track's
            self.flag_toggled.emit([("curves", c) for c in cids]
                                   + [("rotation_tracks", t) for t in dict.fromkeys(c[0] for c in comps)], name)

    def mouseDoubleClickEvent(self, event) -> None:  # noqa: N802 - Qt override
        if self.toggle_at(event.position().toPoint()) is not None:
            event.accept()  # a fast second click on an icon is a second toggle, not a double click
            return self.mousePressEvent(event)
        super().mouseDoubleClickEvent(event)

    # ----------------------------------------------------------------- what is shown
    def picked(self) -> list[str]:
        """The curves of the rows picked (selected) in the list."""
        out: list[str] = []
        for item in self.selectedItems():
            out += self.curve_ids_of(item)
        return list(dict.fromkeys(out))

    def picked_tracks(self) -> list[tuple[str, int]]:
        """The track components of the rows picked in the list."""
        out: list[tuple[str, int]] = []
        for item in self.selectedItems():
            out += self.components_of(item)
        return list(dict.fromkeys(out))

    def pick(self, curve_ids) -> None:
        """Pick exactly these channels: curve ids and track components ``(track id, 0..3)`` (an
        empty list shows them all)."""
        wanted = set(curve_ids)
        self.blockSignals(True)
        for i in range(self.count()):
            item = self.item(i)
            component = item.data(_TRACK_ROLE) if item.data(_GROUP_ROLE) is None else None
            item.setSelected(item.data(_ROLE) in wanted or (component is not None and tuple(component) in wanted))
        self.blockSignals(False)
        self.shown_changed.emit()

    def listed_ids(self) -> list[str]:
        return list(self._listed)

    def listed_tracks(self) -> list[tuple[str, int]]:
        """The track components listed, ``(track id, 0..3)``, in list order."""
        return list(self._listed_tracks)

    def _shown(self) -> tuple[list[str], list[tuple[str, int]]]:
        doc = self._document
        curves = [c for c in self._listed if doc is None or c not in doc.curves or not _flag(doc.curves[c], "hide")]
        tracks = [c for c in self._listed_tracks
                  if doc is None or c[0] not in doc.rotation_tracks or not _flag(doc.rotation_tracks[c[0]], "hide")]
        if self.solo:
            curves = [c for c in curves if c in self.solo]
            tracks = [c for c in tracks if c in self.solo]
        picked = set(self.picked()) | set(self.picked_tracks())
        narrowed = [c for c in curves if c in picked], [c for c in tracks if c in picked]
        return narrowed if narrowed[0] or narrowed[1] else (curves, tracks)

    def shown_ids(self) -> list[str]:
        """The curves to draw: of the listed ones those not hidden, only the soloed ones while any
        is, narrowed to the picked ones when some are picked."""
        return self._shown()[0]

    def shown_tracks(self) -> list[tuple[str, int]]:
        """The track components to draw, chosen as :meth:`shown_ids` chooses curves (the two
        together: picking only track rows draws no curve)."""
        return self._shown()[1]

    def refresh_states(self) -> None:
        """Redraw the toggles after the channels' flags changed."""
        self.viewport().update()
