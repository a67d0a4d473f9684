"""Help ▸ Keyboard Shortcuts: every shortcut, read from the actions themselves so it cannot go stale."""

from __future__ import annotations

from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (QDialog, QDialogButtonBox, QHeaderView, QMenu, QMenuBar, QTreeWidget,
                               QTreeWidgetItem, QVBoxLayout, QWidget)


def shortcut_rows(menu_bar: QMenuBar) -> list[tuple[str, str, str]]:
    """(menu path, action, shortcuts) for every action with a shortcut, in menu order."""
    rows: list[tuple[str, str, str]] = []

    def walk(menu: QMenu, path: str) -> None:
        for action in menu.actions():
            if action.isSeparator():
                continue
            label = action.text().replace("&", "")
            sub = action.menu()
            if sub is not None:
                walk(sub, f"{path} ▸ {label}")
                continue
            keys = [s.toString(QKeySequence.SequenceFormat.NativeText) for s in action.shortcuts()]
            if keys:
                rows.append((path, label, ", ".join(keys)))

    for action in menu_bar.actions():
        if action.menu() is not None:
            walk(action.menu(), action.text().replace("&", ""))
    return rows


def panel_shortcut_rows(title: str, panel: QWidget, skip: set) -> list[tuple[str, str, str]]:
    """(panel title, action, shortcuts) for the actions a panel holds itself (e.g. F2 in the outliner)."""
    rows = []
    seen = set()
    for action in panel.findChildren(QAction):
        keys = [s.toString(QKeySequence.SequenceFormat.NativeText) for s in action.shortcuts()]
        label = action.text().replace("&", "")
        if keys and action not in skip and (label, tuple(keys)) not in seen:
            seen.add((label, tuple(keys)))
            rows.append((title, label, ", ".join(keys)))
    return rows


class ShortcutsDialog(QDialog):
    """A table of menu, command and keys."""

    def __init__(self, rows: list[tuple[str, str, str]], parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Keyboard Shortcuts")
        self.table = QTreeWidget()
        self.table.setHeaderLabels(["Menu", "Command", "Shortcut"])
        self.table.setRootIsDecorated(False)
        self.table.setAlternatingRowColors(True)
        for row in rows:
            self.table.addTopLevelItem(QTreeWidgetItem(list(row)))
        self.table.header().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addWidget(self.table)
        layout.addWidget(buttons)
        self.resize(560, 600)
