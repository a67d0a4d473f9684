"""The main window: viewport in the centre, panels in rearrangeable docks, menus, status bar.

It owns the :class:`gui.context.EditorContext` (the one Document being edited, the undo stack, the
selection, the key clipboard) every view and action works on, and playback, file actions and
autosave. New/Open build a fresh Document, swap it into the context and tell every view with
``set_document``; the window title shows the project name and ``*`` while the undo stack is not clean.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QSettings, Qt, QTimer
from PySide6.QtGui import QCloseEvent, QDragEnterEvent, QDropEvent, QUndoStack
from PySide6.QtWidgets import (QApplication, QDockWidget, QLabel, QMainWindow, QMessageBox, QUndoView,
                               QVBoxLayout, QWidget)

from animeditor.core.document import Document
from animeditor.gui.app.autosave import Autosave
from animeditor.gui.context import EditorContext
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.app.file_actions import FileActions, new_document
from animeditor.gui.app.menus import EditorActions
from animeditor.gui.panels.outliner import Outliner
from animeditor.gui.transport.playback import Playback
from animeditor.gui.app.preferences import Preferences
from animeditor.gui.app.rebuilt_view import RebuiltView
from animeditor.gui.panels.properties_panel import PropertiesPanel
from animeditor.gui.selection import Selection
from animeditor.gui.app.key_router import KeyRouter, attach

_LAYOUT_VERSION = 1
APP_TITLE = "animeditor"
# Every editor package's key-binding table, imported in the order Help lists them (gui.keymap).
_BINDING_MODULES = ("animeditor.gui.app.bindings", "animeditor.gui.viewport.bindings",
                    "animeditor.gui.panels.outliner", "animeditor.gui.panels.bindings",
                    "animeditor.gui.fields.bindings", "animeditor.gui.inspector.bindings",
                    "animeditor.gui.dope_sheet.bindings", "animeditor.gui.curve_editor.bindings",
                    "animeditor.gui.clips.commands", "animeditor.gui.transport.bindings")


def import_binding_tables() -> None:
    """Import every editor's ``bindings`` (those this installation has), registering its table."""
    import importlib
    import importlib.util

    for name in _BINDING_MODULES:
        if importlib.util.find_spec(name) is not None:
            importlib.import_module(name)


class UndoHistory(QWidget):
    """Edit ▸ Undo History: every undo step of ``stack`` by name (a QUndoView), the current one
    highlighted, ``<original>`` on top; clicking a row goes back to it."""

    def __init__(self, stack: QUndoStack, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.view = QUndoView(stack)
        self.view.setEmptyLabel("<original>")
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.view)


class MainWindow(QMainWindow):
    """The editor window. ``settings`` and ``recovery_dir`` default to the user's; tests pass their own."""

    def __init__(self, document: Document | None = None, *, settings: QSettings | None = None,
                 recovery_dir: Path | None = None, offer_recovery: bool = True) -> None:
        super().__init__()
        self.setObjectName("main_window")
        self.settings = settings if settings is not None else QSettings()
        self.prefs = Preferences.load(self.settings)
        self.editor_context = EditorContext(document if document is not None else new_document(), QUndoStack(self),
                                     Selection(self))
        self.prefs.apply_to(self.editor_context)
        self.file_actions = FileActions(self, self.settings)
        self.playback = Playback(self.document, self)
        self.playback.loop = self.prefs.loop_playback
        self.autosave = Autosave(lambda: self.document, recovery_dir, self.prefs.autosave_interval_s, self,
                                 is_dirty=self.is_dirty)
        self.autosave.mark_saved()
        self.recovered = False

        self._build_views()
        self._build_docks()
        self.actions_ = EditorActions(self)
        self._install_key_router()
        self._build_transport()
        self._build_status_bar()
        self._links = DocumentLinks(self)
        self._connect_document(self.document)
        self.undo_stack.cleanChanged.connect(self.update_title)
        self.selection.changed.connect(self._update_selection_status)
        self.playback.fps_measured.connect(self._on_playback_fps_measured)
        self.playback.playing_changed.connect(self._on_playback_playing_changed)
        self.autosave.failed.connect(lambda why: self.statusBar().showMessage(why, 8000))
        self.setAcceptDrops(True)
        self.resize(1400, 900)
        self._layout_pending = not self._restore_layout()
        if document is not None:
            self.viewport.restore_camera()
        self.update_title()
        self._update_time_status()
        self._update_selection_status()
        if offer_recovery and self.autosave.recovery_available():
            self.recovered = self._offer_recovery()

    @property
    def document(self) -> Document:
        return self.editor_context.document

    @property
    def undo_stack(self) -> QUndoStack:
        return self.editor_context.undo_stack

    @property
    def selection(self) -> Selection:
        return self.editor_context.selection

    # ------------------------------------------------------------------ building
    def _build_views(self) -> None:
        from animeditor.gui.viewport.viewport import Viewport

        ctx = self.editor_context
        self.viewport = Viewport(ctx)
        self.setCentralWidget(self.viewport)
        self.outliner = Outliner(ctx)
        self.outliner.import_mesh_requested.connect(self.file_actions.import_mesh)
        self.properties = PropertiesPanel(ctx)
        self.undo_history = UndoHistory(ctx.undo_stack)
        from animeditor.gui.inspector.rotation_inspector import RotationInspector

        self.rotation_inspector = RotationInspector(ctx)
        self.rotation_inspector.status_message.connect(lambda text: self.statusBar().showMessage(text, 8000))
        from animeditor.gui.commands import locked_channel_listeners  # "Ball · Location Z is locked"

        locked_channel_listeners.append(lambda text: self.statusBar().showMessage(text, 8000))
        from animeditor.gui.rotation_mode_command import status_listeners as rotation_mode_listeners

        rotation_mode_listeners.append(lambda text: self.statusBar().showMessage(text, 8000))
        # While the inspector is shown, the viewport draws the gimbal rig it shows.
        self.rotation_inspector.gimbal_changed.connect(
            lambda oid, order: self.viewport.set_gimbal(oid or None, order or None))
        from animeditor.gui.clips.action_list import ActionList
        from animeditor.gui.clips.clip_editor import ClipEditor

        self.action_list = ActionList(ctx)
        self.clip_editor = ClipEditor(ctx)

    def _install_key_router(self) -> None:
        """Keys go to the editor under the mouse (``gui.app.key_router``); the viewport, the inspector
        and the clip views get their tables' commands here."""
        from animeditor.gui.clips.commands import TABLE as CLIPS
        from animeditor.gui.inspector import bindings as inspector_bindings
        from animeditor.gui.viewport import bindings as viewport_bindings

        import_binding_tables()
        attach(self.viewport, viewport_bindings.TABLE, lambda c: viewport_bindings.run_command(self.viewport, c))
        attach(self.rotation_inspector, inspector_bindings.TABLE,
               lambda c: inspector_bindings.run_command(self.rotation_inspector, c))
        attach(self.action_list, CLIPS, self._run_action_list_command)
        attach(self.clip_editor, CLIPS, self._run_clip_editor_command)
        self.key_router = KeyRouter(self, self.actions_.run_window_command)
        self.key_router.install()
        from animeditor.gui.commands import status_listeners

        status_listeners.append(self._on_action_status)

    def _on_action_status(self, stack, text: str) -> None:
        """What a key action did ("Pasted 6 keys on Ball · Location X"), for this window's edits."""
        if stack is self.undo_stack:
            self.statusBar().showMessage(text, 5000)

    def _run_action_list_command(self, command: str) -> bool:
        listing = self.action_list
        if command == "rename_action":
            listing.rename_current()
        elif command == "duplicate_action":
            listing.duplicate_current()
        elif command == "delete":
            listing.delete_current()
        elif command == "cross_fade":
            self.actions_.cross_fade.trigger()
        else:
            return False
        return True

    def _run_clip_editor_command(self, command: str) -> bool:
        editor = self.clip_editor
        if command == "delete":
            editor.delete_strip()
        elif command == "frame_all":
            editor.canvas.fit()
        elif command == "cross_fade":
            self.actions_.cross_fade.trigger()
        elif command == "key_influence":
            under = self.key_router.widget_under_mouse()
            field = editor.influence
            if under is None or not (under is field or field.isAncestorOf(under)) or not field.isEnabled():
                return False   # elsewhere over the clip editor: the window's I (insert keys)
            editor.key_influence()
        else:
            return False
        return True

    def _dock(self, title: str, name: str, widget: QWidget) -> QDockWidget:
        dock = QDockWidget(title, self)
        dock.setObjectName(name)  # saveState/restoreState find docks by object name
        dock.setWidget(widget)
        dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable
                         | QDockWidget.DockWidgetFeature.DockWidgetFloatable
                         | QDockWidget.DockWidgetFeature.DockWidgetClosable)
        return dock

    def _build_docks(self) -> None:
        self.outliner_dock = self._dock("Outliner", "outliner_dock", self.outliner)
        self.properties_dock = self._dock("Properties", "properties_dock", self.properties)
        self.rotation_dock = self._dock("Rotation Inspector", "rotation_inspector_dock", self.rotation_inspector)
        self.dope_sheet_dock = self._dock("Dope Sheet", "dope_sheet_dock", QWidget())
        self._dope_sheet = RebuiltView(self.dope_sheet_dock, self._new_dope_sheet)
        self.curve_editor_dock = self._dock("Curve Editor", "curve_editor_dock", QWidget())
        # Built when its tab is first in front: it starts behind the dope sheet.
        self._curve_editor_view = RebuiltView(self.curve_editor_dock, self._new_curve_editor, lazy=True)
        self.undo_dock = self._dock("Undo History", "undo_history_dock", self.undo_history)
        self.actions_dock = self._dock("Actions", "actions_dock", self.action_list)
        self.clip_dock = self._dock("Clip Editor", "clip_editor_dock", self.clip_editor)
        self.setCorner(Qt.Corner.BottomLeftCorner, Qt.DockWidgetArea.LeftDockWidgetArea)
        self.setCorner(Qt.Corner.BottomRightCorner, Qt.DockWidgetArea.RightDockWidgetArea)
        self.setDockOptions(QMainWindow.DockOption.AnimatedDocks | QMainWindow.DockOption.AllowTabbedDocks
                            | QMainWindow.DockOption.AllowNestedDocks)
        # Placed plainly here: the saved layout (``_restore_layout``) or the default one (``_place_docks``)
        # arranges them. Restoring over docks already tabified leaves Qt's old tab bar on screen.
        for dock in self.docks():
            self.addDockWidget(Qt.DockWidgetArea.LeftDockWidgetArea, dock)

    def _new_dope_sheet(self) -> QWidget:
        from animeditor.gui.dope_sheet.dope_sheet import DopeSheet

        ctx = self.editor_context
        return DopeSheet(ctx.document, ctx.undo_stack, ctx.selection)

    def _new_curve_editor(self) -> QWidget:
        from animeditor.gui.curve_editor.curve_editor import CurveEditor

        ctx = self.editor_context
        return CurveEditor(ctx.document, ctx.undo_stack, ctx.selection)

    @property
    def dope_sheet(self):
        return self._dope_sheet.widget

    @property
    def curve_editor(self):
        """The curve editor (built on first use)."""
        return self._curve_editor_view.get()

    @property
    def _curve_editor(self):
        """The curve editor if it was built, else None."""
        return self._curve_editor_view.widget

    def docks(self) -> list[QDockWidget]:
        return [self.outliner_dock, self.properties_dock, self.rotation_dock, self.dope_sheet_dock,
                self.curve_editor_dock, self.undo_dock, self.actions_dock, self.clip_dock]

    def _place_docks(self) -> None:
        area = Qt.DockWidgetArea
        for dock in self.docks():
            self.removeDockWidget(dock)   # out of any tab group first, or Qt keeps the old group's tab bar
            dock.setFloating(False)
        self.addDockWidget(area.LeftDockWidgetArea, self.outliner_dock)
        self.addDockWidget(area.RightDockWidgetArea, self.properties_dock)
        self.addDockWidget(area.RightDockWidgetArea, self.rotation_dock)
        self.tabifyDockWidget(self.properties_dock, self.rotation_dock)
        self.addDockWidget(area.BottomDockWidgetArea, self.dope_sheet_dock)
        self.addDockWidget(area.BottomDockWidgetArea, self.curve_editor_dock)
        self.tabifyDockWidget(self.dope_sheet_dock, self.curve_editor_dock)
        self.tabifyDockWidget(self.curve_editor_dock, self.clip_dock)
        self.addDockWidget(area.LeftDockWidgetArea, self.undo_dock)
        self.addDockWidget(area.LeftDockWidgetArea, self.actions_dock)
        self.splitDockWidget(self.outliner_dock, self.actions_dock, Qt.Orientation.Vertical)
        for dock in self.docks():
            dock.setVisible(dock is not self.undo_dock)
        self.properties_dock.raise_()
        self.dope_sheet_dock.raise_()

    def _size_docks(self) -> None:
        """Default proportions: viewport dominant, side panels narrow, the timeline a third of the height."""
        h = Qt.Orientation.Horizontal
        self.resizeDocks([self.outliner_dock, self.properties_dock], [230, 330], h)
        self.resizeDocks([self.dope_sheet_dock], [max(200, self.height() // 3)], Qt.Orientation.Vertical)

    def reset_layout(self) -> None:
        """View ▸ Reset Layout: every panel back in its default place and size."""
        self._place_docks()
        self._size_docks()

    def _restore_layout(self) -> bool:
        geometry = self.settings.value("window/geometry")
        state = self.settings.value("window/state")
        if geometry is not None:
            self.restoreGeometry(geometry)
        if state is not None and self.restoreState(state, _LAYOUT_VERSION):
            return True
        self._place_docks()
        return False

    def save_layout(self) -> None:
        self.settings.setValue("window/geometry", self.saveGeometry())
        self.settings.setValue("window/state", self.saveState(_LAYOUT_VERSION))

    def showEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().showEvent(event)
        if self._layout_pending:  # sizes only make sense once the window has its real size
            self._layout_pending = False
            QTimer.singleShot(0, self._size_docks)

    def _build_transport(self) -> None:
        """The transport bar (``gui.transport``) as a thin toolbar along the bottom, as Blender's Timeline."""
        from PySide6.QtWidgets import QToolBar

        from animeditor.gui.transport.transport_bar import TransportBar

        self.transport = TransportBar(self.editor_context, self.playback)
        self.transport.status_message.connect(lambda text: self.statusBar().showMessage(text, 6000))
        self.playback.loop_changed.connect(self.actions_.loop.setChecked)
        self.transport_toolbar = QToolBar("Timeline", self)
        self.transport_toolbar.setObjectName("transport_toolbar")  # saveState finds it by name
        self.transport_toolbar.setMovable(False)
        self.transport_toolbar.addWidget(self.transport)
        self.addToolBar(Qt.ToolBarArea.BottomToolBarArea, self.transport_toolbar)

    # ------------------------------------------------------------------ status bar
    def _build_status_bar(self) -> None:
        bar = self.statusBar()
        self.time_label = QLabel()
        self.selection_label = QLabel()
        self.fps_label = QLabel("Playback: –")
        for label in (self.selection_label, self.time_label, self.fps_label):
            label.setContentsMargins(8, 0, 8, 0)
            bar.addPermanentWidget(label)

    def _update_time_status(self, _time_s: float | None = None) -> None:
        doc = self.document
        self.time_label.setText(f"Frame {doc.frame:.0f}  ({doc.time_s:.3f} s)   "
                                f"range {doc.frame_start}–{doc.frame_end} @ {doc.fps:g} fps")

    def _update_selection_status(self) -> None:
        sel, doc = self.selection, self.document
        names = [doc.objects[o].name for o in sel.objects if o in doc.objects]
        if not names:
            text = "Nothing selected"
        elif len(names) == 1:
            text = names[0]
        else:
            text = f"{len(names)} objects (active: {names[-1]})"
        if sel.active_bone is not None and names:
            text += f" ▸ {sel.active_bone[1]}" + (f" (+{len(sel.bones) - 1} bones)" if len(sel.bones) > 1 else "")
        n = len(sel.keys)
        if n:
            text += f" · {n} key{'s' * (n != 1)}"
        self.selection_label.setText(text)

    def _on_playback_fps_measured(self, fps: float) -> None:
        self.fps_label.setText(f"Playback: {fps:.1f} fps (target {self.document.fps:g})")

    def _on_playback_playing_changed(self, playing: bool) -> None:
        self.actions_.play.setText("&Pause" if playing else "&Play")

    # ------------------------------------------------------------------ the document
    def _views(self) -> list:
        """Everything that shows the document; each has ``set_document(document)``."""
        return [self.viewport, self.outliner, self.properties, self._dope_sheet, self.rotation_inspector,
                self._curve_editor_view, self.action_list, self.clip_editor, self.playback, self.transport]

    def _connect_document(self, document: Document) -> None:
        self._links.link(document, [("time_changed", self._update_time_status),
                                    ("settings_changed", self._update_time_status),
                                    ("objects_changed", self._on_document_items_changed),
                                    ("curves_changed", self._on_document_items_changed)])

    def _on_document_items_changed(self) -> None:
        sel, doc = self.selection, self.document
        gone = any(o not in doc.objects for o in sel.objects) or any(
            c not in doc.curves or k not in doc.curves[c].key_ids for c, k in sel.keys) or sel.missing_bones(doc)
        if gone:  # undo or delete took away something selected
            sel.prune(doc)
        self._update_selection_status()

    def set_document(self, document: Document) -> None:
        """Replace the whole document (New, Open, recovery): every view switches to it, undo restarts."""
        self.playback.pause()
        self._links.unlink()
        self.undo_stack.clear()
        self.editor_context.set_document(document)
        self.selection.select_keys([])
        self.selection.select_objects([])
        for view in self._views():
            view.set_document(document)
        self._connect_document(document)
        self.autosave.mark_saved()
        self.update_title()
        self._update_time_status()
        self._update_selection_status()

    def is_dirty(self) -> bool:
        return not self.undo_stack.isClean()

    def project_name(self) -> str:
        path = self.document.path
        return path.stem if path is not None else "Untitled"

    def update_title(self, *_args) -> None:
        self.setWindowTitle(f"{self.project_name()}{'*' if self.is_dirty() else ''} — {APP_TITLE}")

    def focus_area(self) -> str | None:
        """'objects' when the outliner or the viewport has focus, 'keys' in the dope sheet or curve editor,
        'actions' in the action list, 'strips' in the clip editor."""
        widget = QApplication.focusWidget()
        while widget is not None:
            if widget in (self.outliner, self.viewport):
                return "objects"
            if widget is self.action_list:
                return "actions"
            if widget is self.clip_editor:
                return "strips"
            if widget is self.dope_sheet or (widget is self._curve_editor and widget is not None):
                return "keys"
            widget = widget.parentWidget()
        return None

    # ------------------------------------------------------------------ preferences
    def apply_preferences(self, prefs: Preferences) -> None:
        self.prefs = prefs
        prefs.store(self.settings)
        prefs.apply_to(self.editor_context)
        self.autosave.set_interval(prefs.autosave_interval_s)
        self.playback.loop = prefs.loop_playback
        self.actions_.loop.setChecked(prefs.loop_playback)

    # ------------------------------------------------------------------ recovery
    def ask_recover(self, original: Path | None) -> bool:
        """Whether to open the autosaved document left by a crash (tests replace this method)."""
        where = f" of {original.name}" if original is not None else ""
        answer = QMessageBox.question(
            self, "Recover unsaved work?",
            f"animeditor did not close cleanly last time. An autosaved copy{where} was found.\n\n"
            "Recover it? (It opens as unsaved changes; the project file itself was not touched.)",
            QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No, QMessageBox.StandardButton.Yes)
        return answer == QMessageBox.StandardButton.Yes

    def _offer_recovery(self) -> bool:
        from animeditor.io.project.errors import ProjectError

        if not self.ask_recover(self.autosave.recovered_project_path()):
            return False
        path = str(self.autosave.recovery_path)
        try:
            document = self.autosave.load_recovery()
        except Exception as exc:  # noqa: BLE001 - a problem of the file or a surprise: said, file kept
            kept = self.autosave.set_aside()
            note = (f"The autosaved copy was kept as {kept}." if kept is not None
                    else f"The autosaved copy is still at {path}; move it aside before closing the editor.")
            if isinstance(exc, ProjectError):
                self.file_actions.show_load_problems(path, exc.problems, note)
            else:
                self.file_actions.show_failure("Could not recover", path, exc, after=note)
            return False
        if not self.file_actions.switch_to(document, path):
            return False
        self.undo_stack.resetClean()  # recovered work is unsaved until the user saves it
        self.update_title()
        return True

    # ------------------------------------------------------------------ closing and dropping
    def closeEvent(self, event: QCloseEvent) -> None:  # noqa: N802 - Qt override
        if not self.file_actions.maybe_save():
            event.ignore()
            return
        self.playback.pause()
        self.save_layout()
        self.autosave.stop()
        self.autosave.discard()  # a clean close: nothing to recover next time
        event.accept()

    def _dropped_paths(self, mime) -> list[str]:
        if not mime.hasUrls():
            return []
        return [u.toLocalFile() for u in mime.urls() if u.isLocalFile() and self.file_actions.accepts(u.toLocalFile())]

    def dragEnterEvent(self, event: QDragEnterEvent) -> None:  # noqa: N802 - Qt override
        if self._dropped_paths(event.mimeData()):
            event.acceptProposedAction()
        else:
            event.ignore()

    def dragMoveEvent(self, event) -> None:  # noqa: N802 - Qt override
        if self._dropped_paths(event.mimeData()):
            event.acceptProposedAction()

    def dropEvent(self, event: QDropEvent) -> None:  # noqa: N802 - Qt override
        paths = self._dropped_paths(event.mimeData())
        if paths:
            event.acceptProposedAction()
            # After the drop returns: opening may ask questions, which must not run inside the drag.
            QTimer.singleShot(0, lambda: self.file_actions.open_dropped(paths))
