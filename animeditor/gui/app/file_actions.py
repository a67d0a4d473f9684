"""File ▸ New / Open / Save / Save As / Open Recent / Import, with the unsaved-changes prompt.

Loading builds a fresh Document and swaps it into every view only when the file loaded completely;
a file with problems shows them all (their JSON paths) and leaves the open document untouched.
Saving goes through the atomic saver; a failed save says why and keeps the document dirty.

Every question to the user goes through one small method (``ask_unsaved``, ``ask_open_path``,
``show_error``...), so tests replace a method instead of clicking a modal dialog.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Callable

from PySide6.QtCore import QObject, QSettings, Signal
from PySide6.QtGui import QImageReader
from PySide6.QtWidgets import (QDialog, QDialogButtonBox, QFileDialog, QHeaderView, QLabel, QMessageBox,
                               QTreeWidget, QTreeWidgetItem, QVBoxLayout, QWidget)

from animeditor.core.document import Document
from animeditor.gui.commands import push_patch
from animeditor.gui.panels.flipbook_import import import_flipbook_into, is_animated_image, sequence_groups
from animeditor.gui.object_commands import add_image_asset, add_mesh_object

if TYPE_CHECKING:
    from animeditor.gui.app.window import EditorWindow

PROJECT_SUFFIX = ".animproj"
MESH_SUFFIXES = (".obj", ".ply", ".stl", ".off", ".glb", ".gltf")  # what io.media.meshes reads
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".gif", ".tif", ".tiff", ".webp")
MAX_RECENT = 10
_RECENT_KEY = "files/recent"


def new_document() -> Document:
    """The document File ▸ New starts from: 24 fps, frames 0–96, one cube at the origin."""
    from animeditor.core.scene_object import SceneObject

    doc = Document(fps=24.0, frame_start=0, frame_end=96)
    doc.set_object("cube", SceneObject(name="Cube", kind="mesh", data={"mesh": {"primitive": "cube"}}))
    return doc


def load_or_report(path: str, report: Callable[[str, list], None]) -> Document | None:
    """The project at ``path``, or None after ``report(path, problems)`` (each with its JSON path)."""
    from animeditor.io.project.errors import ProjectError
    from animeditor.io.project.load import load_project

    try:
        return load_project(path)
    except ProjectError as exc:
        report(str(path), exc.problems)
        return None


class LoadProblemsDialog(QDialog):
    """Every problem of a project that did not load: JSON path, what was expected, what was found."""

    def __init__(self, path: str, problems, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Could not open project")
        self.setObjectName("load_problems_dialog")
        layout = QVBoxLayout(self)
        n = len(problems)
        head = QLabel(f"<b>{Path(path).name}</b> could not be opened: {n} problem{'s' if n != 1 else ''}.<br>"
                      "Nothing was changed; the document you had open is still open.")
        head.setWordWrap(True)
        layout.addWidget(head)
        self.problem_list = QTreeWidget()
        self.problem_list.setHeaderLabels(["Where (JSON path)", "Expected", "Found"])
        self.problem_list.setRootIsDecorated(False)
        for p in problems:
            item = QTreeWidgetItem([p.path or "(file)", p.expected, p.found])
            for column in range(3):
                item.setToolTip(column, item.text(column))
            self.problem_list.addTopLevelItem(item)
        self.problem_list.header().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        layout.addWidget(self.problem_list)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(self.reject)
        buttons.accepted.connect(self.accept)
        layout.addWidget(buttons)
        self.resize(720, 320)

    def problem_rows(self) -> list[tuple[str, str, str]]:
        rows = []
        for i in range(self.problem_list.topLevelItemCount()):
            item = self.problem_list.topLevelItem(i)
            rows.append((item.text(0), item.text(1), item.text(2)))
        return rows


class FileActions(QObject):
    """The file operations of one main window."""

    recent_changed = Signal()

    def __init__(self, window: "EditorWindow", settings: QSettings) -> None:
        super().__init__(window)
        self.window = window
        self.settings = settings

    # ------------------------------------------------------------------ questions (overridable)
    def ask_unsaved(self) -> str:
        """'save', 'discard' or 'cancel' for the unsaved changes of the open document."""
        box = QMessageBox(QMessageBox.Icon.Warning, "Unsaved changes",
                          f"Save the changes to {self.window.project_name()} before closing it?",
                          QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
                          | QMessageBox.StandardButton.Cancel, self.window)
        box.setDefaultButton(QMessageBox.StandardButton.Save)
        answer = box.exec()
        return {QMessageBox.StandardButton.Save: "save",
                QMessageBox.StandardButton.Discard: "discard"}.get(QMessageBox.StandardButton(answer), "cancel")

    def ask_open_path(self) -> str | None:
        path, _ = QFileDialog.getOpenFileName(self.window, "Open project", self._last_folder(),
                                              f"animeditor projects (*{PROJECT_SUFFIX});;All files (*)")
        return path or None

    def ask_save_path(self) -> str | None:
        doc = self.window.document
        start = str(doc.path) if doc.path else str(Path(self._last_folder()) / f"untitled{PROJECT_SUFFIX}")
        path, _ = QFileDialog.getSaveFileName(self.window, "Save project as", start,
                                              f"animeditor projects (*{PROJECT_SUFFIX})")
        if not path:
            return None
        return path if path.endswith(PROJECT_SUFFIX) else path + PROJECT_SUFFIX

    def ask_import_path(self, kind: str) -> str | None:
        suffixes = MESH_SUFFIXES if kind == "mesh" else IMAGE_SUFFIXES
        pattern = " ".join(f"*{s}" for s in suffixes)
        path, _ = QFileDialog.getOpenFileName(self.window, f"Import {kind}", self._last_folder(),
                                              f"{kind.capitalize()} files ({pattern});;All files (*)")
        return path or None

    def show_error(self, title: str, text: str) -> None:
        QMessageBox.critical(self.window, title, text)

    def show_load_problems(self, path: str, problems) -> None:
        LoadProblemsDialog(path, problems, self.window).exec()

    # ------------------------------------------------------------------ operations
    def maybe_save(self) -> bool:
        """True when it is fine to drop the open document (saved, discarded, or nothing to save)."""
        if not self.window.is_dirty():
            return True
        answer = self.ask_unsaved()
        if answer == "save":
            return self.save()
        return answer == "discard"

    def new(self) -> bool:
        if not self.maybe_save():
            return False
        self.window.set_document(new_document())
        return True

    def open(self, path: str | None = None) -> bool:
        """Open a project (asking for the path when none is given); False if nothing was opened."""
        if not self.maybe_save():
            return False
        path = path or self.ask_open_path()
        if not path:
            return False
        document = self.load(path)
        if document is None:
            return False
        self.window.set_document(document)
        self._add_recent(path)
        return True

    def load(self, path: str) -> Document | None:
        """The project at ``path``, or None after showing every problem it has."""
        return load_or_report(path, self.show_load_problems)

    def remember(self, path: str) -> None:
        """Put an opened project on the Open Recent list."""
        self._add_recent(path)

    def save(self) -> bool:
        doc = self.window.document
        if doc.path is None:
            return self.save_as()
        return self._write(doc.path)

    def save_as(self, path: str | None = None) -> bool:
        path = path or self.ask_save_path()
        if not path:
            return False
        return self._write(Path(path))

    def _write(self, path: Path) -> bool:
        from animeditor.io.project.save import save_project

        # The viewport camera is view state: saved with the project, never an undo step.
        self.window.document.view["camera"] = self.window.viewport.camera_view_state()
        try:
            save_project(self.window.document, path)
        except (OSError, ValueError) as exc:
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
            self.show_error("Could not save", f"The project could not be saved to\n{path}\n\n{reason}.\n\n"
                            "Nothing was written there; your changes are still open and unsaved.")
            return False
        self.window.undo_stack.setClean()
        self.window.autosave.save_now()  # clean now: drops a recovery file that is no longer needed
        self.window.update_title()
        self._add_recent(str(path))
        return True

    def import_mesh(self, path: str | None = None) -> str | None:
        """Add a mesh file as an asset with an object showing it; returns the object id."""
        path = path or self.ask_import_path("mesh")
        if not path:
            return None
        from animeditor.io.media.meshes import AssetError, load_mesh

        try:
            load_mesh(path)  # refuse a file the renderer could not show, now rather than at draw time
        except AssetError as exc:
            self.show_error("Could not import mesh", str(exc))
            return None
        w = self.window
        object_id = add_mesh_object(w.editor_context, path)
        w.selection.select_objects([object_id])
        return object_id

    def import_image(self, path: str | None = None) -> str | None:
        """Register an image file as an asset; returns the asset id."""
        path = path or self.ask_import_path("image")
        if not path:
            return None
        reader = QImageReader(str(path))
        if not reader.canRead():
            self.show_error("Could not import image", f"{path}: not a readable image ({reader.errorString()}); "
                            f"expected one of {', '.join(IMAGE_SUFFIXES)}")
            return None
        w = self.window
        if is_animated_image(path):   # an animated GIF/APNG becomes a flipbook billboard
            imported = import_flipbook_into(w, [path])
            return imported[0] if imported else None
        return add_image_asset(w.editor_context, path)

    def ask_import_sequence(self) -> list[str]:
        pattern = " ".join(f"*{s}" for s in IMAGE_SUFFIXES)
        paths, _ = QFileDialog.getOpenFileNames(self.window, "Import image sequence", self._last_folder(),
                                                f"Image files ({pattern})")
        return sorted(paths)

    def import_image_sequence(self, paths: list[str] | None = None) -> str | None:
        """Pack numbered images (or an animated GIF/APNG) into a flipbook billboard; returns its object id."""
        paths = paths or self.ask_import_sequence()
        imported = import_flipbook_into(self.window, paths) if paths else None
        return imported[1] if imported else None

    def import_morph(self, paths: list[str] | None = None) -> str | None:
        """A glTF file with morph targets (a morph mesh) or several mesh files with the same vertices
        (keyed mesh states, an OBJ sequence); one undo step; returns the new object's id."""
        if not paths:
            pattern = " ".join(f"*{s}" for s in MESH_SUFFIXES)
            paths, _ = QFileDialog.getOpenFileNames(self.window, "Import morph", self._last_folder(),
                                                    f"Mesh files ({pattern})")
        if not paths:
            return None
        from animeditor.io.media.morph_import import MorphImportError, morph_import_patch

        w = self.window
        try:
            patch, object_id = morph_import_patch(w.document, paths)
        except MorphImportError as exc:  # nothing was added
            self.show_error("Could not import morph", str(exc))
            return None
        push_patch(w.undo_stack, w.document, patch, f"Import morph '{patch[('objects', object_id)].name}'")
        w.selection.select_objects([object_id])
        return object_id

    def open_dropped(self, paths: list[str]) -> None:
        """Files dropped on the window: a project opens, meshes and images are imported."""
        projects = [p for p in paths if Path(p).suffix.lower() == PROJECT_SUFFIX]
        if projects:
            self.open(projects[0])
        for p in paths:
            suffix = Path(p).suffix.lower()
            if suffix in MESH_SUFFIXES:
                self.import_mesh(p)
        # Numbered images dropped together are one flipbook; others are imported one by one.
        for group in sequence_groups([p for p in paths if Path(p).suffix.lower() in IMAGE_SUFFIXES]):
            if len(group) > 1:
                self.import_image_sequence([str(g) for g in group])
            else:
                self.import_image(str(group[0]))

    @staticmethod
    def accepts(path: str) -> bool:
        """Whether a dropped file is something the window can take."""
        suffix = Path(path).suffix.lower()
        return suffix == PROJECT_SUFFIX or suffix in MESH_SUFFIXES or suffix in IMAGE_SUFFIXES

    # ------------------------------------------------------------------ recent files
    def recent_files(self) -> list[str]:
        value = self.settings.value(_RECENT_KEY, [])
        if isinstance(value, str):  # QSettings gives a bare string for a one-element list
            value = [value]
        return [str(v) for v in value or []]

    def _add_recent(self, path: str) -> None:
        path = str(Path(path).resolve())
        recent = [path] + [p for p in self.recent_files() if p != path]
        self.settings.setValue(_RECENT_KEY, recent[:MAX_RECENT])
        self.recent_changed.emit()

    def clear_recent(self) -> None:
        self.settings.setValue(_RECENT_KEY, [])
        self.recent_changed.emit()

    def _last_folder(self) -> str:
        recent = self.recent_files()
        return str(Path(recent[0]).parent) if recent else str(Path.home())
