"""File ▸ New / Open / Save / Save As / Open Recent / Import, with the unsaved-changes prompt.

Loading builds a fresh Document and swaps it into every view only when the file loaded completely;
a file with problems shows them all (their JSON paths) and leaves the open document untouched.
Every other failure of opening, recovering, dropping or importing a file is caught too: an error
of the file (an ``OSError``, an ``AssetError``, a ``GltfFormatError``, a ``MorphTopologyError``) is
an error dialog naming the file and the reason, anything else one saying "unexpected", with the
traceback under Details; the open document, its revision and its undo stack stay as they were. A
project that opens with warnings (an asset outside the project's folder) says so in the status bar,
with a button there listing them (:class:`LoadWarningsDialog`), never in the "could not open" dialog.
Saving goes through the atomic saver; a failed save says why in one sentence ("Cannot save
/x/y.animproj: the folder /x does not exist.", never a temporary file's name) and keeps the
document dirty.

Every question to the user goes through one small method (``ask_unsaved``, ``ask_open_path``,
``show_error``...), so tests replace a method instead of clicking a modal dialog.
"""

from __future__ import annotations

import html
import sys
import traceback
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from PySide6.QtCore import QObject, QSettings, Qt, Signal
from PySide6.QtGui import QImageReader
from PySide6.QtWidgets import (QDialog, QDialogButtonBox, QFileDialog, QHeaderView, QLabel, QMessageBox,
                               QStyle, QTextBrowser, QToolButton, QTreeWidget, QTreeWidgetItem, QVBoxLayout,
                               QWidget)

from animeditor.core.document import Document
from animeditor.gui.app.crash_guard import make_roomy
from animeditor.gui.commands import push_patch
from animeditor.gui.panels.flipbook_import import import_flipbook_into, is_animated_image, sequence_groups
from animeditor.gui.object_commands import add_image_asset, add_mesh_object

if TYPE_CHECKING:
    from animeditor.gui.app.window import EditorWindow

PROJECT_SUFFIX = ".animproj"
MESH_SUFFIXES = (".obj", ".ply", ".stl", ".off", ".glb", ".gltf")  # what io.media.meshes reads
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".gif", ".tif", ".tiff", ".webp")
BVH_SUFFIX = ".bvh"      # motion capture: File ▸ Import BVH… and drops open it as a new document
MAX_RECENT = 10
_RECENT_KEY = "files/recent"
_UNCHANGED = "Nothing was changed; the document you had open is still open."
_NOTHING_ADDED = "Nothing was added."


def new_document() -> Document:
    """The document File ▸ New starts from: 24 fps, frames 0–96, one cube at the origin."""
    from animeditor.core.scene_object import SceneObject

    doc = Document(fps=24.0, frame_start=0, frame_end=96)
    doc.set_object("cube", SceneObject(name="Cube", kind="mesh", data={"mesh": {"primitive": "cube"}}))
    return doc


def file_errors() -> tuple[type[BaseException], ...]:
    """The errors that say what is wrong with a file (their message is for the user, no traceback):
    any OSError (``io.atomic_write.WriteError`` too), ``AssetError`` (textures, morph imports),
    ``GltfFormatError`` and ``MorphTopologyError``."""
    from animeditor.core.mesh.morph import MorphTopologyError
    from animeditor.io.gltf.read import GltfFormatError
    from animeditor.io.media.meshes import AssetError

    return (OSError, AssetError, GltfFormatError, MorphTopologyError)


def describe_failure(exc: BaseException, path: str | Path, verb: str = "open") -> tuple[str, str | None]:
    """``(sentence, traceback or None)`` for ``exc`` raised while doing ``verb`` to ``path``: the
    error's own words for an error of the file (an OSError's reason, never a temporary file's name),
    "could not open X: unexpected TypeError: ..." with the traceback for anything else."""
    from animeditor.io.atomic_write import WriteError

    if isinstance(exc, WriteError):
        text = str(exc)
    elif isinstance(exc, OSError):
        text = f"cannot {verb} {path}: {exc.strerror or exc}"
    elif isinstance(exc, file_errors()):
        text = str(exc)
    else:
        message = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
        text = f"could not {verb} {path}: unexpected {type(exc).__name__}" + (f": {message}" if message else "")
        return _sentence(text), "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    return _sentence(text), None


def _sentence(text: str) -> str:
    text = text.strip()
    return text[:1].upper() + text[1:] + ("" if text.endswith((".", "!", "?")) else ".")


def load_or_report(path: str, report: Callable[[str, list], None], *, warnings: list | None = None,
                   unexpected: Callable[[str, BaseException], None] | None = None) -> Document | None:
    """The project at ``path``, or None after saying why: ``report(path, problems)`` for a file with
    problems (each with its JSON path), ``unexpected(path, exception)`` for any other exception
    (without it, ``report`` gets one problem naming the exception). ``warnings`` (a list) gets the
    loader's warnings of a project that opened."""
    from animeditor.io.project.errors import Problem, ProjectError
    from animeditor.io.project.load import load_project

    try:
        return load_project(path, warnings=warnings)
    except ProjectError as exc:
        report(str(path), exc.problems)
    except Exception as exc:  # noqa: BLE001 - a bug or a surprise of the loader: said, never a crash
        if unexpected is not None:
            unexpected(str(path), exc)
        else:
            report(str(path), [Problem("", "a project animeditor can open", describe_failure(exc, path)[0])])
    return None


def error_dialog(parent: QWidget | None, title: str, text: str, details: str | None = None) -> None:
    """A modal error message; ``details`` (a traceback) behind its "Show Details…" button."""
    if not details:
        QMessageBox.critical(parent, title, text)
        return
    box = QMessageBox(QMessageBox.Icon.Critical, title, text, QMessageBox.StandardButton.Close, parent)
    box.setObjectName("error_dialog")
    box.setTextFormat(Qt.TextFormat.PlainText)
    box.setDetailedText(details)
    make_roomy(box)
    box.exec()


class LoadProblemsDialog(QDialog):
    """Every problem of a project that did not load: JSON path, what was expected, what was found."""

    def __init__(self, path: str, problems, parent: QWidget | None = None, note: str = "") -> None:
        super().__init__(parent)
        self.setWindowTitle("Could not open project")
        self.setObjectName("load_problems_dialog")
        layout = QVBoxLayout(self)
        n = len(problems)
        head = QLabel(f"<b>{html.escape(Path(path).name)}</b> could not be opened: {n} problem{'s' if n != 1 else ''}."
                      "<br>Nothing was changed; the document you had open is still open."
                      + (f"<br>{html.escape(note)}" if note else ""))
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


class LoadWarningsDialog(QDialog):
    """What a project that opened says may not be what its user means (each warning with its JSON path)."""

    def __init__(self, path: str, warnings, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Opened with warnings")
        self.setObjectName("load_warnings_dialog")
        self.warnings = list(warnings)
        layout = QVBoxLayout(self)
        n = len(self.warnings)
        head = QLabel(f"<b>{html.escape(Path(path).name)}</b> is open. {n} thing{'s' if n != 1 else ''} in it "
                      f"may not be what you mean:")
        head.setWordWrap(True)
        layout.addWidget(head)
        self.text = QTextBrowser()
        self.text.setOpenLinks(False)
        items = "".join(f"<li><b>{html.escape(w.path or '(file)')}</b>: {html.escape(w.found)}; "
                        f"usually {html.escape(w.expected)}.</li>" for w in self.warnings)
        self.text.setHtml(f"<ul style='margin-left: -20px'>{items}</ul>")
        layout.addWidget(self.text)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(self.reject)
        layout.addWidget(buttons)
        self.resize(640, 260)

    def warning_lines(self) -> list[str]:
        return [f"{w.path}: {w.found}" for w in self.warnings]


class FileActions(QObject):
    """The file operations of one main window."""

    recent_changed = Signal()

    def __init__(self, window: "EditorWindow", settings: QSettings) -> None:
        super().__init__(window)
        self.window = window
        self.settings = settings
        self.warnings_button: QToolButton | None = None  # in the status bar while a project's warnings stand
        self.warnings_dialog: LoadWarningsDialog | None = None
        self._warnings: tuple[str, list] = ("", [])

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

    def show_error(self, title: str, text: str, details: str | None = None) -> None:
        """An error dialog; ``details`` (a traceback) behind "Show Details…"."""
        error_dialog(self.window, title, text, details)

    def show_load_problems(self, path: str, problems, note: str = "") -> None:
        LoadProblemsDialog(path, problems, self.window, note).exec()

    def show_failure(self, title: str, path: str | Path, exc: BaseException, verb: str = "open",
                     after: str = "") -> None:
        """An error dialog for ``exc`` raised while doing ``verb`` to ``path`` (see :func:`describe_failure`);
        ``after`` (what did not change) follows the reason."""
        text, details = describe_failure(exc, path, verb)
        if details is not None:
            print(details, file=sys.stderr, end="")
        text += f"\n\n{after}" if after else ""
        if details is None:
            self.show_error(title, text)
        else:
            self.show_error(title, text, details)

    # ------------------------------------------------------------------ warnings of an opened project
    def show_load_warnings(self, path: str, warnings) -> None:
        """After ``path`` opened: its warnings once in the status bar, and a button there listing them
        (until another project is opened or a new one started); no warnings hide the button."""
        self._warnings = (str(path), list(warnings))
        n = len(self._warnings[1])
        if self.warnings_dialog is not None:
            self.warnings_dialog.close()
            self.warnings_dialog = None
        if not n:
            if self.warnings_button is not None:
                self.warnings_button.hide()
            return
        button = self._warnings_button()
        button.setText(f"{n} warning{'s' * (n != 1)}")
        button.setToolTip(f"{Path(path).name} opened with {n} warning{'s' * (n != 1)}: click to see "
                          f"{'them' if n != 1 else 'it'}")
        button.show()
        first = self._warnings[1][0]  # in short: the whole text is in the dialog the button opens
        more = f" (and {n - 1} more)" if n > 1 else ""
        self.window.statusBar().showMessage(f"Opened {Path(path).name} with {n} warning{'s' * (n != 1)}: "
                                            f"{first.path or 'the file'} is not {first.expected}{more}", 15000)

    def _warnings_button(self) -> QToolButton:
        if self.warnings_button is None:
            button = QToolButton()
            button.setObjectName("load_warnings_button")
            button.setAutoRaise(True)
            button.setIcon(button.style().standardIcon(QStyle.StandardPixmap.SP_MessageBoxWarning))
            button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
            button.setStyleSheet("QToolButton { color: #e8b34a; padding: 0 6px; }")
            button.clicked.connect(self.open_warnings)
            self.window.statusBar().insertPermanentWidget(0, button)
            self.warnings_button = button
        return self.warnings_button

    def open_warnings(self) -> LoadWarningsDialog:
        """The warnings of the project last opened, in a dialog that does not block the editor."""
        if self.warnings_dialog is None:
            self.warnings_dialog = LoadWarningsDialog(*self._warnings, parent=self.window)  # type: ignore[arg-type]
            self.warnings_dialog.finished.connect(lambda _r: setattr(self, "warnings_dialog", None))
            self.warnings_dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        self.warnings_dialog.show()
        self.warnings_dialog.raise_()
        return self.warnings_dialog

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
        self.show_load_warnings("", [])
        return True

    def open(self, path: str | None = None) -> bool:
        """Open a project (asking for the path when none is given); False if nothing was opened."""
        if not self.maybe_save():
            return False
        path = path or self.ask_open_path()
        if not path:
            return False
        warnings: list = []
        document = self.load(path, warnings)
        return document is not None and self.adopt(document, path, warnings)

    def load(self, path: str, warnings: list | None = None) -> Document | None:
        """The project at ``path``, or None after showing every problem it has (or why it could not be
        read at all); ``warnings`` gets its warnings."""
        return load_or_report(path, self.show_load_problems, warnings=warnings,
                              unexpected=lambda p, exc: self.show_failure(
                                  "Could not open project", p, exc, after=_UNCHANGED))

    def adopt(self, document: Document, path: str, warnings: list | None = None) -> bool:
        """Make the just-loaded ``document`` (from ``path``) the window's, put it on Open Recent and
        show its warnings. If a view fails to take it, the document that was open is put back and the
        failure shown; False then."""
        if not self.switch_to(document, path):
            return False
        self._add_recent(path)
        self.show_load_warnings(path, warnings or [])
        return True

    def switch_to(self, document: Document, path: str | Path) -> bool:
        """``window.set_document(document)``; if that raises, the previous document is put back (dirty
        if it was) and the error shown; whether the switch happened."""
        w = self.window
        previous, was_dirty = w.document, w.is_dirty()
        try:
            w.set_document(document)
            return True
        except Exception as exc:  # noqa: BLE001 - a view that cannot show the document: keep the old one
            try:
                w.set_document(previous)
                if was_dirty:
                    w.undo_stack.resetClean()
                    w.update_title()
            except Exception:  # noqa: BLE001 - the views are broken either way; the error below says so
                traceback.print_exc()
            self.show_failure("Could not open project", path, exc,
                              after="The document you had open is still open (its undo history was cleared).")
            return False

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

    def remembered_warnings(self) -> tuple[str, list]:
        """``(path, warnings)`` of the project last opened (no warnings: an empty list)."""
        return self._warnings

    def _write(self, path: Path) -> bool:
        from animeditor.io.project.save import save_project

        # The viewport camera is view state: saved with the project, never an undo step.
        self.window.document.view["camera"] = self.window.viewport.camera_view_state()
        after = "Nothing was written; your changes are still open and unsaved."
        try:
            save_project(self.window.document, path)
        except ValueError as exc:  # something the project file cannot hold, in the saver's words
            self.show_error("Could not save", f"{_sentence(f'cannot save {path}: {exc}')}\n\n{after}")
            return False
        except Exception as exc:  # noqa: BLE001 - a WriteError's sentence ("cannot save X: the folder
            # ... does not exist"), another OSError's reason, or a surprise with its traceback
            self.show_failure("Could not save", path, exc, "save", after)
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
        from animeditor.io.media.meshes import load_mesh

        w = self.window
        try:
            load_mesh(path)  # refuse a file the renderer could not show, now rather than at draw time
            object_id = add_mesh_object(w.editor_context, path)
        except Exception as exc:  # noqa: BLE001 - an error of the file or a surprise: said, nothing added
            self.show_failure("Could not import mesh", path, exc, "import", _NOTHING_ADDED)
            return None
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
        try:
            if is_animated_image(path):   # an animated GIF/APNG becomes a flipbook billboard
                imported = import_flipbook_into(w, [path])
                return imported[0] if imported else None
            return add_image_asset(w.editor_context, path)
        except Exception as exc:  # noqa: BLE001 - (a TextureError is shown by import_flipbook_into)
            self.show_failure("Could not import image", path, exc, "import", _NOTHING_ADDED)
            return None

    def ask_import_sequence(self) -> list[str]:
        pattern = " ".join(f"*{s}" for s in IMAGE_SUFFIXES)
        paths, _ = QFileDialog.getOpenFileNames(self.window, "Import image sequence", self._last_folder(),
                                                f"Image files ({pattern})")
        return sorted(paths)

    def import_image_sequence(self, paths: list[str] | None = None) -> str | None:
        """Pack numbered images (or an animated GIF/APNG) into a flipbook billboard; returns its object id."""
        paths = paths or self.ask_import_sequence()
        if not paths:
            return None
        try:
            imported = import_flipbook_into(self.window, paths)
        except Exception as exc:  # noqa: BLE001 - (a TextureError is shown by import_flipbook_into)
            self.show_failure("Could not import image sequence", paths[0], exc, "import", _NOTHING_ADDED)
            return None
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
            push_patch(w.undo_stack, w.document, patch, f"Import morph '{patch[('objects', object_id)].name}'")
        except MorphImportError as exc:  # nothing was added
            self.show_error("Could not import morph", str(exc))
            return None
        except Exception as exc:  # noqa: BLE001 - an error of the files or a surprise: said, nothing added
            self.show_failure("Could not import morph", paths[0], exc, "import", _NOTHING_ADDED)
            return None
        w.selection.select_objects([object_id])
        return object_id

    # ------------------------------------------------------------------ BVH (motion capture)
    def ask_bvh_path(self) -> str | None:
        path, _ = QFileDialog.getOpenFileName(self.window, "Import BVH", self._last_folder(),
                                              f"BVH motion capture (*{BVH_SUFFIX});;All files (*)")
        return path or None

    def import_bvh(self, path: str | None = None) -> bool:
        """File ▸ Import BVH…: a motion capture file as a new, unsaved document (an armature and one
        action, ``io.bvh.importer`` with its defaults: Euler curves in each joint's channel order, the
        file's units and Y up; the CLI has the options). A file that cannot be read is an error dialog
        naming its line; the open document stays. False when nothing was imported."""
        from animeditor.io.bvh.importer import import_bvh
        from animeditor.io.bvh.reader import BvhFormatError

        if not self.maybe_save():
            return False
        path = path or self.ask_bvh_path()
        if not path:
            return False
        try:
            document, report = import_bvh(path)
        except BvhFormatError as exc:
            self.show_error("Could not import BVH", f"{exc}\n\n{_UNCHANGED}")
            return False
        except Exception as exc:  # noqa: BLE001 - an OSError (a sentence), or a surprise (with its traceback)
            self.show_failure("Could not import BVH", path, exc, "import", _UNCHANGED)
            return False
        if not self.switch_to(document, path):
            return False
        self.window.statusBar().showMessage(report.lines()[0], 12000)
        return True

    def open_dropped(self, paths: list[str]) -> None:
        """Files dropped on the window: a project opens (else the first BVH file, as a new
        document), meshes and images are imported (each one says why if it fails; the others still
        go in)."""
        projects = [p for p in paths if Path(p).suffix.lower() == PROJECT_SUFFIX]
        motions = [p for p in paths if Path(p).suffix.lower() == BVH_SUFFIX]
        if projects:
            self.open(projects[0])
        elif motions:
            self.import_bvh(motions[0])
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
        return suffix in (PROJECT_SUFFIX, BVH_SUFFIX) or suffix in MESH_SUFFIXES or suffix in IMAGE_SUFFIXES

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
