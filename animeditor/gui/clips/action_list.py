"""The action list: the project's actions, and which one the selected object plays.

One row per action (name, frame range, what uses it: the objects it is active on, the strips that
play it). The selected object's active action is highlighted (bold, tinted). One click on an action
makes it the selected object's active action (one undo step: its channels come into the document,
where the dope sheet and the curve editor edit them; the channels of the action it leaves go back
into that action). Double click or F2 renames in place; the tool bar adds a new action (from the
object's current animation when it plays none), duplicates, deletes, unlinks (the object plays no
action) and pushes the active action down into a strip. Every change is one undo step.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QBrush, QColor, QFont, QKeySequence
from PySide6.QtWidgets import (QAbstractItemView, QHeaderView, QLabel, QToolBar, QTreeWidget, QTreeWidgetItem,
                               QVBoxLayout, QWidget)

from animeditor.core.actions.action import action_objects, active_action_of
from animeditor.core.actions.strips import strips_of
from animeditor.core.document import Document
from animeditor.gui.clips import commands
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.document_links import DocumentLinks

_ID_ROLE = Qt.ItemDataRole.UserRole
ACTIVE_TINT = QColor("#5a4a1e")


class ActionList(ContextView, QWidget):
    """The project's actions; a click assigns one to the selected object."""

    def __init__(self, context: EditorContext, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("action_list")
        self.editor_context = context
        commands.register_bindings(context)
        self._syncing = False
        self.tree = QTreeWidget()
        self.tree.setObjectName("action_tree")
        self.tree.setHeaderLabels(["Action", "Frames", "Used by"])
        self.tree.setRootIsDecorated(False)
        header = self.tree.header()
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(2, QHeaderView.ResizeMode.ResizeToContents)
        self.tree.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.tree.setEditTriggers(QAbstractItemView.EditTrigger.DoubleClicked
                                  | QAbstractItemView.EditTrigger.EditKeyPressed)
        self.tree.itemClicked.connect(self._on_item_clicked)
        self.tree.itemChanged.connect(self._on_item_changed)

        self.tool_bar = QToolBar()
        self.tool_bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        self.tool_bar.setStyleSheet("QToolButton { padding: 1px 3px; }")
        self.new_action = self._tool("New", "A new action for the selected object: its current animation when it "
                                            "plays no action, else empty (nothing selected: an unassigned action)",
                                     self.new)
        self.duplicate_action = self._tool("Duplicate", "Copy the chosen action with all its channels",
                                           self.duplicate_current, "duplicate_action")
        self.rename_action = QAction("Rename", self)
        self.rename_action.setToolTip("Rename the chosen action (double click, F2)")
        self.rename_action.triggered.connect(self.rename_current)
        self.rename_action.setShortcut(QKeySequence(commands.binding(context, "rename_action")))
        self.rename_action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
        self.addAction(self.rename_action)
        self.delete_action = self._tool("Delete", "Delete the chosen action with its channels (Delete); objects "
                                                  "playing it play nothing, its strips go", self.delete_current)
        self.unlink_action = self._tool("Unlink", "The selected object plays no action any more (its channels "
                                                  "stay in the action)", self.unlink)
        self.push_down_action = self._tool("Push Down", "Turn the selected object's active action into a strip on "
                                                        "top of its clip layers", self.push_down)
        self.hint = QLabel()
        self.hint.setWordWrap(True)
        self.hint.setContentsMargins(4, 2, 4, 2)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(self.tool_bar)
        layout.addWidget(self.tree)
        layout.addWidget(self.hint)
        self.selection.objects_changed.connect(self.rebuild)
        self._links = DocumentLinks(self)
        self._link(context.document)
        self.rebuild()

    def _tool(self, text: str, tip: str, slot, binding: str | None = None) -> QAction:
        action = self.tool_bar.addAction(text, slot)
        action.setToolTip(tip)
        if binding is not None:
            action.setShortcut(QKeySequence(commands.binding(self.editor_context, binding)))
            action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
            self.addAction(action)
        return action

    def _link(self, document: Document) -> None:
        self._links.link(document, [("actions_changed", self.rebuild), ("objects_changed", self.rebuild)])

    def set_document(self, document: Document) -> None:
        self.editor_context.set_document(document)
        self._link(document)
        self.rebuild()

    # ------------------------------------------------------------------ showing
    def target_object(self) -> str | None:
        oid = self.selection.active_object
        return oid if oid in self.document.objects else None

    def item_for(self, action_id: str) -> QTreeWidgetItem | None:
        for i in range(self.tree.topLevelItemCount()):
            item = self.tree.topLevelItem(i)
            if item.data(0, _ID_ROLE) == action_id:
                return item
        return None

    def current_action(self) -> str | None:
        item = self.tree.currentItem()
        aid = item.data(0, _ID_ROLE) if item is not None else None
        return aid if aid in self.document.actions else None

    def rebuild(self) -> None:
        doc = self.document
        oid = self.target_object()
        active = active_action_of(doc.objects[oid]) if oid is not None else None
        current = self.current_action() or active
        self._syncing = True
        try:
            self.tree.clear()
            users: dict[str, list[str]] = {aid: [] for aid in doc.actions}
            for obj_id, obj in doc.objects.items():
                aid = active_action_of(obj)
                if aid in users:
                    users[aid].append(obj.name)
                try:
                    for strip in strips_of(obj):
                        if strip.action in users:
                            users[strip.action].append(f"{obj.name} ▸ strip {strip.name}")
                except (ValueError, KeyError, TypeError):
                    pass
            for aid, action in doc.actions.items():
                start, end = action.frame_range
                item = QTreeWidgetItem([action.name, f"{start}–{end}", ", ".join(users[aid]) or "–"])
                item.setData(0, _ID_ROLE, aid)
                item.setFlags(item.flags() | Qt.ItemFlag.ItemIsEditable)
                item.setToolTip(0, f"{action.name}: animates {', '.join(sorted(action_objects(doc, aid))) or 'nothing'}")
                if aid == active:
                    font = QFont(item.font(0))
                    font.setBold(True)
                    for col in range(3):
                        item.setFont(col, font)
                        item.setBackground(col, QBrush(ACTIVE_TINT))
                    item.setText(0, f"{action.name}")
                    item.setToolTip(0, f"The active action of {doc.objects[oid].name}: the dope sheet and the "
                                       "curve editor edit it")
                self.tree.addTopLevelItem(item)
                if aid == current:
                    self.tree.setCurrentItem(item)
        finally:
            self._syncing = False
        if oid is None:
            self.hint.setText("Select an object; a click on an action makes it the object's active action.")
        else:
            name = doc.objects[oid].name
            what = doc.actions[active].name if active is not None else "no action"
            self.hint.setText(f"{name} plays {what}. Click an action to make it active (the dope sheet and "
                              "curve editor edit the active action).")
        self.unlink_action.setEnabled(active is not None)
        self.push_down_action.setEnabled(oid is not None)
        has = bool(doc.actions)
        for action in (self.duplicate_action, self.delete_action, self.rename_action):
            action.setEnabled(has)

    # ------------------------------------------------------------------ editing
    def _on_item_clicked(self, item: QTreeWidgetItem, _column: int) -> None:
        oid = self.target_object()
        aid = item.data(0, _ID_ROLE)
        if oid is not None and aid in self.document.actions:
            commands.make_active(self.editor_context, oid, aid)

    def _on_item_changed(self, item: QTreeWidgetItem, column: int) -> None:
        if self._syncing or column != 0:
            return
        aid = item.data(0, _ID_ROLE)
        if aid in self.document.actions and not commands.rename_action(self.editor_context, aid, item.text(0)):
            self.rebuild()

    def new(self) -> str:
        aid = commands.new_action(self.editor_context, self.target_object())
        item = self.item_for(aid)
        if item is not None:
            self.tree.setCurrentItem(item)
        return aid

    def duplicate_current(self) -> str | None:
        aid = self.current_action()
        if aid is None:
            return None
        new = commands.duplicate_action(self.editor_context, aid)
        item = self.item_for(new)
        if item is not None:
            self.tree.setCurrentItem(item)
        return new

    def rename_current(self) -> None:
        item = self.tree.currentItem()
        if item is not None:
            self.tree.editItem(item, 0)

    def delete_current(self) -> bool:
        aid = self.current_action()
        if aid is None:
            return False
        commands.delete_action(self.editor_context, aid)
        return True

    def unlink(self) -> bool:
        oid = self.target_object()
        return oid is not None and commands.make_active(self.editor_context, oid, None)

    def push_down(self) -> str | None:
        oid = self.target_object()
        if oid is None:
            return None
        try:
            return commands.push_down(self.editor_context, oid)
        except ValueError as error:
            self.hint.setText(str(error))
            return None


__all__ = ["ActionList"]
