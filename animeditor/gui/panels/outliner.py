"""The outliner: the scene's objects as a tree (children under their parents), an armature's bones
as a tree under it (a bone's children under it; clicking a bone selects it, F2 renames it, Delete
deletes it with its channels).

Clicking selects (Ctrl/Shift extend), double-click or F2 renames in place; the tool bar and the
context menu add primitives, an empty or a mesh file, duplicate and delete (the menu renames too). Every change goes through
``object_commands`` (one undo step each); the tree is rebuilt from the document's signals.

Its keys are :data:`TABLE` (``gui.keymap``): the window's key router sends a key pressed over the
outliner to :meth:`Outliner.run_command` (F2, X/Delete, A, Alt+A, Shift+D), wherever focus is.
"""

from __future__ import annotations

from PySide6.QtCore import QItemSelectionModel, Qt, QTimer, Signal
from PySide6.QtGui import QAction
from PySide6.QtWidgets import (QAbstractItemView, QHeaderView, QMenu, QToolBar, QToolButton, QTreeWidget, QTreeWidgetItem,
                               QVBoxLayout, QWidget)

from animeditor.core.document import Document
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.keymap import Binding, KeyTable, register
from animeditor.core.skeleton.armature import armature_of
from animeditor.gui.bone_commands import add_armature, delete_bones, rename_bone
from animeditor.gui.object_commands import ADDABLE, add_object, delete_objects, duplicate_objects, rename_object

_ID_ROLE = Qt.ItemDataRole.UserRole
_BONE_ROLE = Qt.ItemDataRole.UserRole + 1   # the bone's name on a bone's item (its _ID_ROLE is the armature)
_KIND_LABEL = {"morph_mesh": "morph", "morph_sequence": "morph states"}  # others show their kind

TABLE = register(KeyTable("outliner", "Outliner", [
    Binding("rename", ("F2",), "Rename the active object or bone"),
    Binding("delete", ("X", "Delete"), "Delete the selected objects (or bones) with their animation"),
    Binding("select_all", ("A",), "Select all objects"),
    Binding("select_none", ("Alt+A",), "Deselect all objects"),
    Binding("duplicate", ("Shift+D",), "Duplicate the selected objects with their animation"),
]))


class Outliner(ContextView, QWidget):
    """Object list with add / import / duplicate / rename / delete."""

    import_mesh_requested = Signal()
    keymap_editor = TABLE.editor

    def __init__(self, context: EditorContext, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.editor_context = context
        document = context.document
        self._syncing = False

        self.tree = QTreeWidget()
        self.tree.setObjectName("outliner_tree")
        self.tree.setHeaderLabels(["Object", "Kind"])
        header = self.tree.header()
        header.setStretchLastSection(False)
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.ResizeToContents)
        self.tree.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.tree.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.tree.customContextMenuRequested.connect(self._on_context_menu_requested)
        self.tree.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        self.tree.setEditTriggers(QAbstractItemView.EditTrigger.DoubleClicked
                                  | QAbstractItemView.EditTrigger.EditKeyPressed)
        self.tree.itemSelectionChanged.connect(self._on_tree_selection_changed)
        self.tree.itemChanged.connect(self._on_item_changed)

        self.tool_bar = QToolBar()
        self.tool_bar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        self.tool_bar.setStyleSheet("QToolButton { padding: 1px 3px; }")
        add_button = QToolButton()
        add_button.setText("Add")
        add_button.setToolTip("Add an object at the origin")
        add_button.setPopupMode(QToolButton.ToolButtonPopupMode.InstantPopup)
        self.add_menu = QMenu(add_button)
        for label, kind in ADDABLE:
            action = self.add_menu.addAction(label)
            action.triggered.connect(lambda _checked=False, k=kind: self.add(k))
        self.add_menu.addAction("Armature", self.add_armature)
        self.add_menu.addSeparator()
        self.import_action = self.add_menu.addAction("Mesh from File…", self.import_mesh_requested.emit)
        self.import_action.setToolTip("Import a mesh file (.obj .ply .stl .off .glb .gltf)")
        add_button.setMenu(self.add_menu)
        self.tool_bar.addWidget(add_button)
        self.duplicate_action = self._tool("Duplicate", "Duplicate the selected objects with their animation",
                                           self.duplicate_selected, "duplicate")
        # Not on the tool bar (double-click or F2 renames in place; the context menu has it).
        self.rename_action = QAction("Rename", self)
        self.rename_action.setToolTip("Rename the active object (F2)")
        self.rename_action.triggered.connect(self.rename_active)
        self.rename_action.setShortcuts(TABLE.sequences("rename"))
        self.rename_action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
        self.addAction(self.rename_action)
        # No shortcut of its own: the window's Delete acts here when the tree has focus.
        self.delete_action = self._tool("Delete", "Delete the selected objects and their animation (Delete)",
                                        self.delete_selected, None)

        self.setMinimumWidth(self.tool_bar.sizeHint().width())  # every tool visible, none in an overflow menu
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        layout.addWidget(self.tool_bar)
        layout.addWidget(self.tree)

        self.selection.objects_changed.connect(self._on_selection_objects_changed)
        self.selection.bones_changed.connect(self._on_selection_objects_changed)
        self._links = DocumentLinks(self)
        self._links.link(document, [("objects_changed", self.rebuild)])
        self.rebuild()

    def _tool(self, text: str, tip: str, slot, command: str | None) -> QAction:
        action = self.tool_bar.addAction(text, slot)
        action.setToolTip(tip)
        if command is not None:  # only while the outliner has focus (over it, the key router runs it)
            action.setShortcuts(TABLE.sequences(command))
            action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
            self.addAction(action)
        return action

    def run_command(self, command: str) -> bool:
        """Run a command of :data:`TABLE` (the key router calls this for keys pressed over the outliner)."""
        if command == "rename":
            self.rename_active()
        elif command == "delete":
            self.delete_selected()
        elif command == "select_all":
            self.selection.select_objects(list(self.document.objects))
        elif command == "select_none":
            self.selection.select_objects([])
        elif command == "duplicate":
            self.duplicate_selected()
        else:
            return False
        return True

    # ------------------------------------------------------------------ document
    def set_document(self, document: Document) -> None:
        self.editor_context.set_document(document)  # a no-op when the window already swapped it
        self._links.link(document, [("objects_changed", self.rebuild)])
        self.rebuild()

    def rebuild(self) -> None:
        """Rebuild the tree from the document (parents before children), keeping the selection."""
        self._syncing = True
        try:
            self.tree.clear()
            self._bone_items: dict[str, dict[str, QTreeWidgetItem]] = {}
            items: dict[str, QTreeWidgetItem] = {}
            objects = self.document.objects
            pending = list(objects)
            while pending:
                progressed = False
                for oid in list(pending):
                    parent = objects[oid].parent
                    if parent is not None and parent in objects and parent not in items:
                        continue  # wait for the parent's item
                    item = QTreeWidgetItem([objects[oid].name, _KIND_LABEL.get(objects[oid].kind, objects[oid].kind)])
                    item.setData(0, _ID_ROLE, oid)
                    item.setToolTip(0, f"id: {oid}")
                    item.setFlags(item.flags() | Qt.ItemFlag.ItemIsEditable)
                    host = items.get(parent) if parent is not None else None
                    if host is None:
                        self.tree.addTopLevelItem(item)
                    else:
                        host.addChild(item)
                    items[oid] = item
                    if objects[oid].kind == "armature":
                        self._add_bones(oid, item)
                    pending.remove(oid)
                    progressed = True
                if not progressed:  # a parent cycle (the loader reports it): show the rest flat
                    for oid in pending:
                        item = QTreeWidgetItem([objects[oid].name, _KIND_LABEL.get(objects[oid].kind, objects[oid].kind)])
                        item.setData(0, _ID_ROLE, oid)
                        self.tree.addTopLevelItem(item)
                        items[oid] = item
                    break
            self.tree.expandAll()
            self._items = items
        finally:
            self._syncing = False
        self._on_selection_objects_changed()

    def _add_bones(self, armature_id: str, host: QTreeWidgetItem) -> None:
        try:
            armature = armature_of(self.document.objects[armature_id])
        except (ValueError, KeyError, TypeError):
            return
        made: dict[str, QTreeWidgetItem] = {}
        for i in armature.order:  # parents first
            bone = armature.bones[i]
            item = QTreeWidgetItem([bone.name, "bone"])
            item.setData(0, _ID_ROLE, armature_id)
            item.setData(0, _BONE_ROLE, bone.name)
            item.setToolTip(0, f"bone of {armature_id}")
            item.setFlags(item.flags() | Qt.ItemFlag.ItemIsEditable)
            (made.get(bone.parent) or host).addChild(item)
            made[bone.name] = item
        self._bone_items[armature_id] = made

    def item_for(self, object_id: str) -> QTreeWidgetItem | None:
        return self._items.get(object_id)

    def bone_item(self, armature_id: str, bone: str) -> QTreeWidgetItem | None:
        """The tree item of a bone (under its armature), or None."""
        return self._bone_items.get(armature_id, {}).get(bone)

    # ------------------------------------------------------------------ selection sync
    def _on_tree_selection_changed(self) -> None:
        if self._syncing:
            return
        current = self.tree.currentItem()
        if current is not None and current.data(0, _BONE_ROLE) is not None and current.isSelected():
            bones = [(item.data(0, _ID_ROLE), item.data(0, _BONE_ROLE)) for item in self.tree.selectedItems()
                     if item.data(0, _BONE_ROLE) is not None]
            active_bone = (current.data(0, _ID_ROLE), current.data(0, _BONE_ROLE))
            self.selection.select_bones([b for b in bones if b != active_bone] + [active_bone])
            return
        ids = [item.data(0, _ID_ROLE) for item in self.tree.selectedItems() if item.data(0, _BONE_ROLE) is None]
        active = current.data(0, _ID_ROLE) if current is not None else None
        if active in ids:  # the clicked (current) item becomes the active object
            ids = [i for i in ids if i != active] + [active]
        self.selection.select_objects(ids)

    def _on_selection_objects_changed(self) -> None:
        self._syncing = True
        try:
            model = self.tree.selectionModel()
            model.clearSelection()
            bones = self.selection.bones
            wanted = [self.bone_item(a, b) for a, b in bones] if bones else \
                [self._items.get(oid) for oid in self.selection.objects]
            for item in wanted:
                if item is not None:
                    index = self.tree.indexFromItem(item)
                    model.select(index, QItemSelectionModel.SelectionFlag.Select
                                 | QItemSelectionModel.SelectionFlag.Rows)
            active = self.bone_item(*self.selection.active_bone) if bones else \
                self._items.get(self.selection.active_object or "")
            if active is not None:
                self.tree.setCurrentItem(active, 0, QItemSelectionModel.SelectionFlag.NoUpdate)
        finally:
            self._syncing = False

    def _on_context_menu_requested(self, pos) -> None:
        menu = QMenu(self)
        menu.addMenu(self.add_menu).setText("Add")
        if self.selection.objects:
            menu.addSeparator()
            for action in (self.duplicate_action, self.rename_action, self.delete_action):
                menu.addAction(action)
        menu.exec(self.tree.viewport().mapToGlobal(pos))

    # ------------------------------------------------------------------ edits
    def add(self, kind: str) -> str:
        object_id = add_object(self.editor_context, kind)
        self.selection.select_objects([object_id])
        return object_id

    def add_armature(self) -> str:
        return add_armature(self.editor_context)

    def delete_selected(self) -> int:
        """Delete the selected bones (when bones are selected), else the selected objects."""
        if self.selection.bones:
            return delete_bones(self.editor_context)
        return delete_objects(self.editor_context, self.selection.objects)

    def duplicate_selected(self) -> list[str]:
        new_ids = duplicate_objects(self.editor_context, self.selection.objects)
        if new_ids:
            self.selection.select_objects(new_ids)
        return new_ids

    def rename_active(self) -> None:
        bone = self.selection.active_bone
        item = self.bone_item(*bone) if bone is not None else self._items.get(self.selection.active_object or "")
        if item is not None:
            self.tree.editItem(item, 0)

    def _on_item_changed(self, item: QTreeWidgetItem, column: int) -> None:
        if self._syncing or column != 0:
            return
        oid = item.data(0, _ID_ROLE)
        if oid not in self.document.objects:
            return
        # Later, not inside the tree's own signal: the rename rebuilds the tree, deleting this item.
        name = item.text(0)
        bone = item.data(0, _BONE_ROLE)
        if bone is not None:
            QTimer.singleShot(0, lambda: self._rename_bone(oid, bone, name))
            return
        QTimer.singleShot(0, lambda: self._rename(oid, name))

    def _rename_bone(self, armature_id: str, bone: str, name: str) -> None:
        if armature_id in self.document.objects and rename_bone(self.editor_context, armature_id, bone, name) is None:
            self.rebuild()  # an empty or unchanged name: show the old one again

    def _rename(self, object_id: str, name: str) -> None:
        if object_id in self.document.objects and not rename_object(self.editor_context, object_id, name):
            self.rebuild()  # an empty or unchanged name: show the old one again
