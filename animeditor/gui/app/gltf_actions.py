"""File ▸ Export… to glTF, and File ▸ Import glTF…

Export runs :func:`animeditor.io.gltf.export.export_gltf` on a worker thread behind a cancellable
QProgressDialog (the document is only read there, while the window-modal dialog keeps the user
from editing it); the report (every approximation with its measured error, warnings, notes) is
shown afterwards. Import asks for the glTF file and for the project to make of it (its meshes and
images are written beside that project), imports, saves and opens it; any failure is an error
dialog (an unexpected one with its traceback under Details) and the open document stays.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QFileDialog, QProgressDialog

from animeditor.gui.app.background_task import run_with_progress, show_done

if TYPE_CHECKING:
    from animeditor.gui.app.window import EditorWindow
    from animeditor.io.gltf.export import ExportReport

GLTF_SUFFIXES = (".glb", ".gltf")


def export_gltf_with_progress(window: "EditorWindow", path: str, show_report: bool = True) -> "ExportReport | None":
    """Export the window's document to ``path`` with a cancellable progress dialog; the report, or
    None when it was cancelled or failed (an error dialog then says why; nothing is written)."""
    from animeditor.io.gltf.export import ExportCancelled, GltfExportError, export_gltf

    window.playback.pause()
    doc = window.document
    progress = QProgressDialog(f"Exporting glTF to {path}…", "Cancel", 0, 1000, window)
    progress.setWindowTitle("Export glTF")
    progress.setWindowModality(Qt.WindowModality.WindowModal)
    progress.setMinimumDuration(300)
    state: dict = {"fraction": 0.0, "report": None, "error": None}

    def work(cancelled) -> None:
        try:
            state["report"] = export_gltf(doc, path, progress=lambda f: state.__setitem__("fraction", f),
                                          cancel=cancelled)
        except ExportCancelled:
            pass
        except (GltfExportError, OSError, ValueError) as exc:
            state["error"] = exc

    run_with_progress(progress, work, lambda: int(1000 * state["fraction"]), "animeditor-gltf-export")
    if state["error"] is not None:
        window.file_actions.show_error("glTF export failed", f"{state['error']}\n\nNothing was written.")
        return None
    report = state["report"]
    if report is None:
        window.statusBar().showMessage("glTF export cancelled; nothing was written", 8000)
        return None
    window.statusBar().showMessage(f"Exported {path} ({report.channel_count} animation channels, "
                                   f"{len(report.approximations)} approximations)", 8000)
    if show_report:   # what was written, the report's details, and "Open Folder" (window-modal, not blocking)
        lines = report.lines()
        size = Path(path).stat().st_size if Path(path).exists() else 0
        informative = (f"{len(report.approximations)} channels approximated (largest error {report.max_error:.2g}), "
                       f"{len(report.warnings)} warnings, {len(report.notes)} notes."
                       if report.approximations or report.warnings or report.notes else "")
        show_done(window, "glTF export", f"Wrote {path} ({size / 1e6:.2f} MB). {lines[0]}", Path(path).parent,
                  details="\n".join(lines[1:]), informative=informative, name="gltf_export_report")
    return report


def import_gltf_dialog(window: "EditorWindow", source: str | None = None, project: str | None = None) -> bool:
    """Make a project of a glTF file and open it; False when nothing was imported."""
    from animeditor.io.gltf.read import GltfFormatError
    from animeditor.io.gltf.importer import import_gltf_project

    if not window.file_actions.maybe_save():
        return False
    if source is None:
        source, _ = QFileDialog.getOpenFileName(window, "Import glTF", str(Path.home()),
                                                "glTF 2.0 (*.glb *.gltf);;All files (*)")
        if not source:
            return False
    if project is None:
        default = str(Path(source).with_suffix(".animproj"))
        project, _ = QFileDialog.getSaveFileName(window, "Save the imported project as", default,
                                                 "animeditor projects (*.animproj)")
        if not project:
            return False
    if not project.lower().endswith(".animproj"):
        project += ".animproj"
    QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
    try:
        report = import_gltf_project(source, project)
    except (GltfFormatError, ValueError, KeyError, IndexError, TypeError) as exc:
        QApplication.restoreOverrideCursor()
        window.file_actions.show_error("glTF import failed", f"{source}: {exc}\n\nNothing was imported.")
        return False
    except Exception as exc:  # noqa: BLE001 - an OSError (a sentence), or a surprise (with its traceback)
        QApplication.restoreOverrideCursor()
        window.file_actions.show_failure("glTF import failed", source, exc, "import", "Nothing was imported.")
        return False
    QApplication.restoreOverrideCursor()
    warnings: list = []
    document = window.file_actions.load(project, warnings)
    # (the unsaved-changes question was asked above)
    if document is None or not window.file_actions.adopt(document, project, warnings):
        return False
    if report.warnings:
        window.statusBar().showMessage(f"Imported {source} with {len(report.warnings)} warnings: "
                                       + "; ".join(report.warnings[:2]), 12000)
    return True


__all__ = ["GLTF_SUFFIXES", "export_gltf_with_progress", "import_gltf_dialog"]
