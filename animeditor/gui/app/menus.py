"""The main window's menus, actions and shortcuts (File, Edit, View, Key, Animation, Armature, Playback, Help).

Every shortcut comes from a ``gui.keymap`` table: ``_add`` takes ``(table, command)`` and gives the
action that table's keys, so a menu's label and the key that runs it cannot disagree. The window
table's actions (``gui.app.bindings``) live on the window (``Qt.WindowShortcut``) and are what
:meth:`EditorActions.run_window_command` triggers for the key router; an editor's command in a menu
(View ▸ Frame All is the viewport's Home) has its keys only while that editor has focus (over it,
the key router runs it). Edit ▸ Delete / Select All act on objects when the outliner or the
viewport has focus and on keys otherwise.
"""

from __future__ import annotations

import importlib.util
from typing import TYPE_CHECKING, Callable

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QActionGroup
from PySide6.QtWidgets import QInputDialog, QMenu, QMessageBox, QWidget

from animeditor.core import vocabulary as V
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.dope_sheet import track_keys
from animeditor.gui.commands import push_patch
from animeditor.gui.app.preferences import PreferencesDialog
from animeditor.gui.app import bindings as window_bindings
from animeditor.gui.app.shortcuts_help import ShortcutsDialog, table_rows
from animeditor.gui.keymap import KeyTable
from animeditor.gui.viewport import bindings as viewport_bindings

if TYPE_CHECKING:
    from animeditor.gui.app.window import EditorWindow

FPS_CHOICES: tuple[float, ...] = (12.0, 23.976, 24.0, 25.0, 30.0, 48.0, 50.0, 60.0)


def _import_gltf(window) -> bool:
    from animeditor.gui.app.gltf_actions import import_gltf_dialog

    return import_gltf_dialog(window)


def _label(name: str) -> str:
    return name.replace("_", " ").capitalize()


class EditorActions:
    """Builds the menu bar of ``window`` and keeps every action as an attribute."""

    def __init__(self, window: "EditorWindow") -> None:
        self.w = window
        self.window_commands: dict[str, QAction] = {}   # "window" table command -> its action
        bar = window.menuBar()
        self._file_menu(bar.addMenu("&File"))
        self._edit_menu(bar.addMenu("&Edit"))
        self._view_menu(bar.addMenu("&View"))
        self._key_menu(bar.addMenu("&Key"))
        self._animation_menu(bar.addMenu("A&nimation"))
        self._armature_menu(bar.addMenu("&Armature"))
        self._playback_menu(bar.addMenu("&Playback"))
        self._help_menu(bar.addMenu("&Help"))
        for menu in bar.findChildren(QMenu):
            menu.setToolTipsVisible(True)

    def _add(self, menu: QMenu, text: str, slot: Callable | None, keys: tuple[KeyTable, str] | None = None,
             tip: str = "", checkable: bool = False, scope: QWidget | None = None) -> QAction:
        """A menu action; ``keys`` is ``(table, command)``: the action gets that table's keys. A window
        table command is registered for :meth:`run_window_command`; another table's keys work only
        while ``scope`` (the editor) has focus, the key router running them over it."""
        action = QAction(text, self.w)
        if keys is not None:
            self._bind(action, *keys, scope=scope)
        if tip:
            action.setToolTip(tip)
            action.setStatusTip(tip)
        action.setCheckable(checkable)
        if slot is not None:
            action.triggered.connect(lambda checked=False: slot(checked) if checkable else slot())
        menu.addAction(action)
        return action

    def _bind(self, action: QAction, table: KeyTable, command: str, scope: QWidget | None = None) -> None:
        action.setShortcuts(table.sequences(command))
        if table is window_bindings.TABLE:
            self.window_commands[command] = action
        elif scope is not None:
            action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
            scope.addAction(action)

    def run_window_command(self, command: str) -> bool:
        """Trigger the action of a ``"window"`` table command (the key router's fallback); False if
        there is none or it is disabled."""
        action = self.window_commands.get(command)
        if action is None or not action.isEnabled():
            return False
        action.trigger()
        return True

    # ------------------------------------------------------------------ File
    def _file_menu(self, menu: QMenu) -> None:
        fa = self.w.file_actions
        W = window_bindings.TABLE
        self.new = self._add(menu, "&New", fa.new, (W, "new"))
        self.open = self._add(menu, "&Open…", fa.open, (W, "open"))
        self.recent_menu = menu.addMenu("Open &Recent")
        fa.recent_changed.connect(self._rebuild_recent)
        self._rebuild_recent()
        menu.addSeparator()
        self.save = self._add(menu, "&Save", fa.save, (W, "save"))
        self.save_as = self._add(menu, "Save &As…", fa.save_as, (W, "save_as"))
        menu.addSeparator()
        self.import_mesh = self._add(menu, "Import &Mesh…", fa.import_mesh,
                                     tip="Add a mesh file (.obj .ply .stl .off .glb .gltf) as a new object")
        self.import_image = self._add(menu, "Import &Image…", fa.import_image,
                                      tip="Register an image file as an asset of the project")
        self.import_sequence = self._add(menu, "Import Image Se&quence…", fa.import_image_sequence,
                                         tip="Pack numbered images or an animated GIF/APNG into a flipbook billboard")
        self.import_morph = self._add(menu, "Import M&orph…", fa.import_morph,
                                      tip="A glTF file with morph targets, or mesh files with the same vertices "
                                          "(an OBJ sequence) as keyed mesh states")
        self.import_gltf = self._add(menu, "Import &glTF…", lambda: _import_gltf(self.w),
                                     tip="Make a project of a glTF 2.0 file (.glb, .gltf): nodes, meshes, animation")
        self.import_bvh = self._add(menu, "Import &BVH…", lambda: fa.import_bvh(),
                                    tip="Open a BVH motion capture file as a new document: its skeleton as an "
                                        "armature, its motion as one action")
        self.export = self._add(menu, "&Export…", self.export_animation, (W, "export"),
                                "Render the animation, as the viewport shows it, to PNG frames, a GIF or an MP4, "
                                "or export it as glTF 2.0 (.glb, .gltf)")
        menu.addSeparator()
        self.quit = self._add(menu, "&Quit", self.w.close, (W, "quit"))

    def export_animation(self) -> int | None:
        from animeditor.gui.app.export_dialog import ask_export_settings, run_export

        settings = ask_export_settings(self.w)
        return None if settings is None else run_export(self.w, settings)

    def _rebuild_recent(self) -> None:
        menu = self.recent_menu
        menu.clear()
        recent = self.w.file_actions.recent_files()
        for i, path in enumerate(recent):
            action = menu.addAction(f"&{i + 1}  {path}" if i < 9 else path)
            action.triggered.connect(lambda _c=False, p=path: self.w.file_actions.open(p))
        if recent:
            menu.addSeparator()
            menu.addAction("Clear Menu", self.w.file_actions.clear_recent)
        menu.setEnabled(bool(recent))

    # ------------------------------------------------------------------ Edit
    def _edit_menu(self, menu: QMenu) -> None:
        w = self.w
        W = window_bindings.TABLE
        self.undo = w.undo_stack.createUndoAction(w, "&Undo")
        self._bind(self.undo, W, "undo")
        menu.addAction(self.undo)
        self.redo = w.undo_stack.createRedoAction(w, "&Redo")
        self._bind(self.redo, W, "redo")
        menu.addAction(self.redo)
        menu.addSeparator()
        self.cut = self._add(menu, "Cu&t", self.cut_keys, (W, "cut"), "Cut the selected keys")
        self.copy = self._add(menu, "&Copy", self.copy_keys, (W, "copy"), "Copy the selected keys")
        self.paste = self._add(menu, "&Paste", self.paste_keys, (W, "paste"), "Paste copied keys at the current frame")
        self.delete = self._add(menu, "&Delete", self.delete_selected, (W, "delete"),
                                "Delete the selected keys (objects, when the outliner or viewport has focus)")
        self.select_all = self._add(menu, "Select &All", self.select_all_items, (W, "select_all"))
        menu.addSeparator()
        self.undo_history = w.undo_dock.toggleViewAction()
        self.undo_history.setText("Undo &History")
        menu.addAction(self.undo_history)
        self.preferences = self._add(menu, "Pre&ferences…", self.edit_preferences)

    def copy_keys(self) -> int:
        """Edit ▸ Copy: the selected keys, curves' and rotation tracks' (the status bar says what
        was copied); returns how many."""
        ctx = self.w.editor_context
        track_keys.copy_selected(ctx)
        return track_keys.copied_count(ctx)

    def cut_keys(self) -> int:
        n = self.copy_keys()
        if n:
            track_keys.delete_selected(self.w.editor_context)
        return n

    def paste_keys(self) -> int:
        """Edit ▸ Paste: the clipboard the dope sheet and the curve editor use too, track keys
        included (the status bar says what was pasted, or that there is nothing to paste)."""
        return track_keys.paste(self.w.editor_context)

    def delete_selected(self) -> int:
        w = self.w
        area = w.focus_area()
        if area == "actions":
            return int(w.action_list.delete_current())
        if area == "strips":
            return int(w.clip_editor.delete_strip())
        if area != "objects" and w.selection.keys:
            return track_keys.delete_selected(w.editor_context)
        return w.outliner.delete_selected()

    def select_all_items(self) -> None:
        w = self.w
        if w.focus_area() == "objects":
            w.selection.select_objects(list(w.document.objects))
        else:
            track_keys.select_all(w.editor_context, w.selection.objects or list(w.document.objects))

    def edit_preferences(self) -> None:
        dialog = PreferencesDialog(self.w.prefs, self.w)
        if dialog.exec():
            self.w.apply_preferences(dialog.preferences())

    # ------------------------------------------------------------------ View
    def _view_menu(self, menu: QMenu) -> None:
        w = self.w
        V3 = viewport_bindings.TABLE
        self.frame_all = self._add(menu, "Frame &All", lambda: w.viewport.frame_all(), (V3, "frame_all"),
                                   "Fit every object into the viewport", scope=w.viewport)
        self.frame_selected = self._add(menu, "Frame &Selected", lambda: w.viewport.frame_selected(),
                                        (V3, "frame_selected"), "Fit the selected objects into the viewport",
                                        scope=w.viewport)
        self.motion_path = self._add(menu, "Show &Motion Path", lambda on: w.viewport.set_show_motion_path(on),
                                     tip="Draw the selected object's trajectory over the frame range",
                                     checkable=True)
        self.interpolation_lab = self._add(menu, "&Interpolation Lab…", self.show_interpolation_lab,
                                           tip="Euler lerp, matrix lerp, nlerp, slerp and squad side by side; "
                                               "a quaternion calculator; quaternions vs matrices, measured")
        menu.addSeparator()
        panels = menu.addMenu("&Panels")
        for dock in w.docks():
            panels.addAction(dock.toggleViewAction())
        self.reset_layout = self._add(menu, "&Reset Layout", w.reset_layout, tip="Put every panel back in place")

    def show_interpolation_lab(self):
        """View ▸ Interpolation Lab: open it (or bring it forward) on the current document."""
        from animeditor.gui.inspector.interpolation_lab import show_interpolation_lab

        w = self.w
        dialog = getattr(self, "lab_dialog", None)
        try:
            alive = dialog is not None and dialog.isVisible()
        except RuntimeError:  # closed: Qt deleted it
            alive = False
        if alive:
            dialog.lab.set_document(w.document)
            dialog.raise_()
            dialog.activateWindow()
        else:
            self.lab_dialog = show_interpolation_lab(w, w.document, w.selection)
        return self.lab_dialog

    # ------------------------------------------------------------------ Key
    def _key_menu(self, menu: QMenu) -> None:
        w = self.w
        W = window_bindings.TABLE
        self.insert_key = self._add(menu, "&Insert Key", self.insert_keys, (W, "insert_key"),
                                    "Key location, rotation and scale of the selected objects at the current frame")
        self.delete_key = self._add(menu, "&Delete Key", self.delete_keys, (W, "delete_key"),
                                    "Delete the selected keys")
        menu.addSeparator()
        self.interpolation_menu = self._choices(menu, "I&nterpolation", V.INTERPOLATIONS,
                                                lambda n: key_actions.set_interpolation(w.editor_context, n))
        self.handle_menu = self._choices(menu, "&Handle Type", V.HANDLE_TYPES,
                                         lambda n: key_actions.set_handle_type(w.editor_context, n))
        self.easing_menu = self._choices(menu, "&Easing", V.EASINGS,
                                         lambda n: key_actions.set_easing(w.editor_context, n))
        self.extrapolation_menu = self._choices(menu, "E&xtrapolation", V.EXTRAPOLATIONS,
                                                lambda n: key_actions.set_extrapolation(w.editor_context, n, n))
        menu.addSeparator()
        self.euler_filter = self._add(menu, "Euler &Filter", self.run_euler_filter,
                                      tip="Remove ±360° jumps and gimbal flips from the selected objects' "
                                          "Euler rotation keys")
        if importlib.util.find_spec("animeditor.core.rotation.euler_filter") is None:
            self.euler_filter.setEnabled(False)
            self.euler_filter.setToolTip("Needs animeditor.core.rotation.euler_filter, which this installation lacks")
        menu.addSeparator()
        from animeditor.gui.keys.mocap_dialogs import MocapMenu  # Reduce, Smooth, Bake, Clean (motion capture)

        self.mocap = MocapMenu(w, menu)

    def _choices(self, parent: QMenu, title: str, names: tuple[str, ...], apply: Callable[[str], None]) -> QMenu:
        menu = parent.addMenu(title)
        for name in names:
            action = menu.addAction(_label(name))
            action.setData(name)
            action.triggered.connect(lambda _c=False, n=name: apply(n))
        return menu

    def insert_keys(self) -> int:
        w = self.w
        n = key_actions.insert_keys(w.editor_context)
        if not n:
            w.statusBar().showMessage("Nothing keyed: select an object first", 3000)
        return n

    def delete_keys(self) -> int:
        return track_keys.delete_selected(self.w.editor_context)

    def run_euler_filter(self) -> int:
        from animeditor.gui.keys.euler_filter_command import euler_filter_objects, selection_owners

        w = self.w
        n = euler_filter_objects(w.editor_context, selection_owners(w.editor_context))
        w.statusBar().showMessage(f"Euler filter changed {n} curve{'s' * (n != 1)}", 3000)
        return n

    # ------------------------------------------------------------------ Animation (actions and clip layers)
    def _animation_menu(self, menu: QMenu) -> None:
        from animeditor.gui.clips.commands import TABLE as CLIPS

        w = self.w
        self.new_action = self._add(menu, "&New Action", lambda: w.action_list.new(),
                                    tip="A new action for the selected object (its current animation when it "
                                        "plays none)")
        self.push_down = self._add(menu, "&Push Down", lambda: w.action_list.push_down(),
                                   tip="Turn the selected object's active action into a strip on top of its layers")
        self.cross_fade = self._add(menu, "&Cross-fade to…", self.cross_fade_selected, (CLIPS, "cross_fade"),
                                    "Fade the selected object from what it plays to another action, at the "
                                    "playhead (two overlapping strips with blend in/out)")
        menu.addSeparator()
        menu.addAction(w.actions_dock.toggleViewAction())
        menu.addAction(w.clip_dock.toggleViewAction())

    def cross_fade_selected(self) -> str | None:
        from animeditor.gui.clips.cross_fade import ask_cross_fade

        w = self.w
        oid = w.clip_editor.target_object()
        if oid is None or not w.document.actions:
            w.statusBar().showMessage("Nothing to cross-fade: select an object, and have an action to fade to", 4000)
            return None
        name = ask_cross_fade(w.editor_context, oid, w)
        if name is not None:
            w.clip_editor.canvas.select(oid, name)
            w.statusBar().showMessage(f"Cross-faded to strip {name}", 3000)
        return name

    # ------------------------------------------------------------------ Armature
    def _armature_menu(self, menu: QMenu) -> None:
        W = window_bindings.TABLE
        self.add_armature = self._add(menu, "Add &Armature", self.add_armature_object,
                                      tip="Add an armature object with one bone at the origin")
        self.add_bone = self._add(menu, "Add &Bone", self.add_bone_to_armature, (W, "add_bone"),
                                  "Add a bone to the selected armature, starting at the active bone's tail")
        self.delete_bone = self._add(menu, "&Delete Bone", self.delete_selected_bones,
                                     tip="Delete the selected bones with their channels; children keep their place")
        menu.addSeparator()
        self.bind_mesh = self._add(menu, "B&ind Mesh to Armature (Automatic Weights)", self.bind_selected_meshes,
                                   (W, "bind_mesh"), "Skin the selected mesh objects to every bone of the armature, "
                                             "weighted by distance to the bones")
        self.bake_ik = self._add(menu, "Bake &IK to Keys", self.bake_selected_ik,
                                 tip="Key the IK chains' rotations at every frame of the scene and switch IK "
                                     "off (ik_influence 0), so the animation plays and exports without IK")
        menu.addSeparator()
        self.weight_view = self._add(menu, "&Weight View", self.set_weight_view, (W, "weight_view"),
                                     "Colour the skinned meshes by the active bone's weights", checkable=True)

    def add_armature_object(self) -> str:
        from animeditor.gui.bone_commands import add_armature

        return add_armature(self.w.editor_context)

    def add_bone_to_armature(self) -> str | None:
        from animeditor.gui.bone_commands import add_bone

        name = add_bone(self.w.editor_context)
        if name is None:
            self.w.statusBar().showMessage("No bone added: select an armature or one of its bones", 3000)
        return name

    def delete_selected_bones(self) -> int:
        from animeditor.gui.bone_commands import delete_bones

        n = delete_bones(self.w.editor_context)
        if not n:
            self.w.statusBar().showMessage("Nothing deleted: select bones", 3000)
        return n

    def bind_selected_meshes(self) -> int:
        from animeditor.gui.bone_commands import bind_selected

        n, armature_id = bind_selected(self.w.editor_context)
        doc = self.w.document
        if n:
            self.w.statusBar().showMessage(f"Bound {n} mesh{'es' * (n != 1)} to {doc.objects[armature_id].name} "
                                           "with automatic weights", 5000)
        else:
            self.w.statusBar().showMessage("Nothing bound: select mesh objects and an armature (or a bone of it)",
                                           5000)
        return n

    def bake_selected_ik(self) -> bool:
        from animeditor.gui.bone_commands import bake_ik

        done = bake_ik(self.w.editor_context)
        doc = self.w.document
        if done:
            self.w.statusBar().showMessage(f"Baked IK into keys over frames {doc.frame_start}–{doc.frame_end}", 5000)
        else:
            self.w.statusBar().showMessage("Nothing baked: select an armature (or a bone of it) with an IK bone", 5000)
        return done

    def set_weight_view(self, on: bool) -> None:
        self.weight_view.setChecked(on)
        self.w.viewport.set_weight_view(on)

    # ------------------------------------------------------------------ Playback
    def _playback_menu(self, menu: QMenu) -> None:
        w = self.w
        pb = w.playback
        W = window_bindings.TABLE
        self.play = self._add(menu, "&Play / Pause", pb.toggle, (W, "play"))
        self.play_reverse = self._add(menu, "Play &Reverse", pb.toggle_reverse, (W, "play_reverse"))
        menu.addSeparator()
        self.prev_frame = self._add(menu, "Previous &Frame", lambda: pb.step(-1), (W, "prev_frame"))
        self.next_frame = self._add(menu, "&Next Frame", lambda: pb.step(1), (W, "next_frame"))
        self.prev_key = self._add(menu, "Pre&vious Key", lambda: self._jump_key(-1), (W, "prev_key"))
        self.next_key = self._add(menu, "Next &Key", lambda: self._jump_key(1), (W, "next_key"))
        self.jump_start = self._add(menu, "Jump to &Start", pb.jump_to_start, (W, "jump_start"))
        self.jump_end = self._add(menu, "Jump to &End", pb.jump_to_end, (W, "jump_end"))
        menu.addSeparator()
        self.loop = self._add(menu, "&Loop", self._set_loop, checkable=True,
                              tip="Loop over the frame range (or the preview range); off: stop at the end")
        self.loop.setChecked(pb.loop)
        self.fps_menu = menu.addMenu("Frame &Rate")
        self.fps_group = QActionGroup(w)
        for fps in FPS_CHOICES:
            action = self.fps_menu.addAction(f"{fps:g} fps")
            action.setCheckable(True)
            action.setData(fps)
            self.fps_group.addAction(action)
            action.triggered.connect(lambda _c=False, f=fps: self.set_fps(f))
        self.fps_menu.addSeparator()
        self.fps_menu.addAction("Custom…", self._ask_fps)
        self.fps_menu.aboutToShow.connect(self._check_fps)

    def _jump_key(self, direction: int) -> None:
        self.w.playback.pause()
        key_actions.jump_to_key(self.w.document, direction, selection=self.w.selection)

    def _set_loop(self, on: bool) -> None:
        self.w.playback.loop = on

    def set_fps(self, fps: float) -> None:
        """Change the document's frame rate (undoable); key times stay in seconds."""
        w = self.w
        if fps != w.document.fps:
            push_patch(w.undo_stack, w.document, {("settings", "fps"): float(fps)}, f"Frame rate {fps:g} fps")

    def _check_fps(self) -> None:
        for action in self.fps_group.actions():
            action.setChecked(action.data() == self.w.document.fps)

    def _ask_fps(self) -> None:
        fps, ok = QInputDialog.getDouble(self.w, "Frame rate", "Frames per second:", self.w.document.fps,
                                         1.0, 1000.0, 3)
        if ok:
            self.set_fps(fps)

    # ------------------------------------------------------------------ Help
    def _help_menu(self, menu: QMenu) -> None:
        self.shortcuts = self._add(menu, "&Keyboard Shortcuts", self.show_shortcuts,
                                   (window_bindings.TABLE, "shortcuts"))
        self.about = self._add(menu, "&About animeditor", self.show_about)

    def shortcut_rows(self) -> list[tuple[str, str, str]]:
        """(editor, command label, keys) for every binding of every registered table."""
        return table_rows()

    def show_shortcuts(self) -> None:
        self.shortcuts_dialog = ShortcutsDialog(self.w)
        self.shortcuts_dialog.exec()

    def show_about(self) -> None:
        from animeditor import __version__

        QMessageBox.about(self.w, "About animeditor",
                          f"<b>animeditor {__version__}</b><p>A keyframe-animation editor: F-curves with "
                          "Blender's semantics, quaternion rotation tracks, meshes, motion paths.</p>")
