"""The channel list of the curve editor: which curves it shows.

It lists the channels of the selected objects (all channels when no object is selected), in the
dope sheet's order, each with its curve colour; rotation channels say they are shown in degrees.
Selecting some items narrows the plot down to them; with none selected, every listed curve shows.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QIcon, QPixmap
from PySide6.QtWidgets import QAbstractItemView, QListWidget, QListWidgetItem, QWidget

from animeditor.gui.keys import theme
from animeditor.gui.curve_editor.display import unit_scale
from animeditor.gui.keys.channel_rows import build_rows


class CurveChannelList(QListWidget):
    """Channels listed for the curve editor; ``shown_changed`` when the shown set may differ."""

    shown_changed = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._listed: list[str] = []
        self.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        self.setToolTip("Channels shown (select some to show only those)")
        self.setStyleSheet(f"QListWidget {{ background: {theme.CHANNEL_PANEL.name()}; color: {theme.TEXT.name()}; "
                           f"border: none; }} QListWidget::item:selected {{ background: "
                           f"{theme.GROUP_ROW_ACTIVE.name()}; }}")
        self.itemSelectionChanged.connect(self.shown_changed)

    def rebuild(self, document, object_ids) -> None:
        """List the channels of ``object_ids`` (all when empty), keeping the picked ones picked."""
        objects = set(object_ids)
        rows = build_rows(document, set(), objects if objects else None)
        names = {r.group: r.label for r in rows if r.kind == "object"}
        keep = set(self.picked())
        self.blockSignals(True)
        self.clear()
        self._listed = []
        for r in rows:
            if r.kind != "channel":
                continue
            unit = " (°)" if unit_scale(document.curves[r.curve_id].target) != 1.0 else ""
            item = QListWidgetItem(f"{names.get(r.group, r.group)} · {r.label}{unit}")
            item.setData(Qt.ItemDataRole.UserRole, r.curve_id)
            swatch = QPixmap(10, 10)
            swatch.fill(theme.curve_color(document, r.curve_id))
            item.setIcon(QIcon(swatch))
            self.addItem(item)
            item.setSelected(r.curve_id in keep)
            self._listed.append(r.curve_id)
        self.blockSignals(False)
        self.shown_changed.emit()

    def picked(self) -> list[str]:
        return [item.data(Qt.ItemDataRole.UserRole) for item in self.selectedItems()]

    def pick(self, curve_ids) -> None:
        """Pick exactly these channels (an empty list shows them all)."""
        wanted = set(curve_ids)
        self.blockSignals(True)
        for i in range(self.count()):
            item = self.item(i)
            item.setSelected(item.data(Qt.ItemDataRole.UserRole) in wanted)
        self.blockSignals(False)
        self.shown_changed.emit()

    def shown_ids(self) -> list[str]:
        """The curves to draw: the picked ones, else every listed one."""
        picked = set(self.picked())
        return [c for c in self._listed if c in picked] or list(self._listed)
