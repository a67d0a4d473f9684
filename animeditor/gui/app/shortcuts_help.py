"""Help ▸ Keyboard Shortcuts: every key of every editor, generated from the ``gui.keymap`` tables.

The tables are what binds the keys (the key router) and labels the menus, so this list cannot go
stale: :func:`table_rows` reads every registered table (the main window imports every editor's
``bindings`` first), grouped by editor; the dialog's search field keeps the rows whose editor,
command or keys contain every word typed.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (QDialog, QDialogButtonBox, QHeaderView, QLabel, QLineEdit, QTreeWidget,
                               QTreeWidgetItem, QVBoxLayout, QWidget)

from animeditor.gui import keymap


def table_rows(tables: list[keymap.KeyTable] | None = None) -> list[tuple[str, str, str]]:
    """(editor title, command label, keys as a person reads them) for every binding of ``tables``
    (default: every registered table), in table then binding order."""
    rows = []
    for table in keymap.tables() if tables is None else tables:
        for binding in table:
            rows.append((table.title, binding.label, table.shortcut_text(binding.command)))
    return rows


def _matches(words: list[str], *texts: str) -> bool:
    haystack = " ".join(texts).lower()
    return all(word in haystack for word in words)


class ShortcutsDialog(QDialog):
    """A tree: one group per editor, a row per binding (command, keys, and its tip as a tooltip)."""

    def __init__(self, parent: QWidget | None = None, tables: list[keymap.KeyTable] | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Keyboard Shortcuts")
        self.tables = keymap.tables() if tables is None else list(tables)
        self.search = QLineEdit()
        self.search.setObjectName("shortcut_search")
        self.search.setPlaceholderText("Search: a command, a key (Ctrl+Z, G) or an editor")
        self.search.setClearButtonEnabled(True)
        self.search.textChanged.connect(self._filter)
        note = QLabel("Keys act on the editor under the mouse pointer; the window's keys work over every editor.")
        note.setWordWrap(True)
        self.tree = QTreeWidget()
        self.tree.setObjectName("shortcut_tree")
        self.tree.setHeaderLabels(["Command", "Keys"])
        self.tree.setAlternatingRowColors(True)
        self.tree.setUniformRowHeights(True)
        self.groups: list[QTreeWidgetItem] = []
        for table in self.tables:
            group = QTreeWidgetItem([table.title, ""])
            font = group.font(0)
            font.setBold(True)
            group.setFont(0, font)
            group.setFirstColumnSpanned(False)
            self.tree.addTopLevelItem(group)
            for binding in table:
                item = QTreeWidgetItem([binding.label, table.shortcut_text(binding.command)])
                item.setData(0, Qt.ItemDataRole.UserRole, (table.editor, binding.command))
                tip = binding.tip or binding.label
                item.setToolTip(0, tip)
                item.setToolTip(1, tip)
                group.addChild(item)
            self.groups.append(group)
        self.tree.expandAll()
        header = self.tree.header()
        header.setStretchLastSection(False)
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.ResizeToContents)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addWidget(self.search)
        layout.addWidget(note)
        layout.addWidget(self.tree, 1)
        layout.addWidget(buttons)
        self.resize(640, 720)
        self.search.setFocus()

    def _filter(self, text: str) -> None:
        words = text.lower().split()
        for group in self.groups:
            shown = 0
            for i in range(group.childCount()):
                item = group.child(i)
                hit = _matches(words, group.text(0), item.text(0), item.text(1))
                item.setHidden(not hit)
                shown += hit
            group.setHidden(shown == 0)

    def visible_rows(self) -> list[tuple[str, str, str]]:
        """(editor, command label, keys) of the rows shown (after the search)."""
        rows = []
        for group in self.groups:
            if group.isHidden():
                continue
            for i in range(group.childCount()):
                item = group.child(i)
                if not item.isHidden():
                    rows.append((group.text(0), item.text(0), item.text(1)))
        return rows
