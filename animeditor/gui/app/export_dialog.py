"""File ▸ Export…: render the animation to PNG frames, a GIF or an MP4 through ``render.offline``.

The picture is the viewport's view (its camera is written into the project's view state first),
at a chosen size and frame range. Rendering shows progress and can be cancelled; the frames
written so far are kept, and an error says what went wrong and what was written.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (QComboBox, QDialog, QDialogButtonBox, QFileDialog, QFormLayout,
                               QHBoxLayout, QLineEdit, QProgressDialog, QPushButton, QSpinBox, QWidget)

from animeditor.gui.app.background_task import run_with_progress

if TYPE_CHECKING:
    from animeditor.gui.app.window import EditorWindow

FORMATS: tuple[tuple[str, str], ...] = (("PNG frames (a folder)", ""), ("GIF animation", ".gif"),
                                        ("MP4 video (H.264)", ".mp4"), ("glTF 2.0 binary (.glb)", ".glb"),
                                        ("glTF 2.0 JSON (.gltf)", ".gltf"))
GLTF_SUFFIXES = (".glb", ".gltf")   # exported as glTF (gui.app.gltf_actions), not rendered


@dataclass(frozen=True, slots=True)
class ExportSettings:
    """``out_path``: a folder (PNG frames), a .gif or an .mp4; frames ``first..last`` inclusive."""

    out_path: str
    width_px: int
    height_px: int
    first_frame: int
    last_frame: int


class ExportDialog(QDialog):
    """Output, size and frame range of an export."""

    def __init__(self, window: "EditorWindow") -> None:
        super().__init__(window)
        self.setWindowTitle("Export animation")
        doc = window.document
        stem = doc.path.with_suffix("") if doc.path is not None else Path.home() / "animation"
        self.kind = QComboBox()
        for label, suffix in FORMATS:
            self.kind.addItem(label, suffix)
        self.kind.currentIndexChanged.connect(self._on_kind_chosen)
        self.path = QLineEdit(str(stem) + "_frames")
        browse = QPushButton("Browse…")
        browse.clicked.connect(self._on_browse_clicked)
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        h.addWidget(self.path, 1)
        h.addWidget(browse)
        self.width_px, self.height_px = QSpinBox(), QSpinBox()
        for spin, value in ((self.width_px, 1280), (self.height_px, 720)):
            spin.setRange(16, 8192)
            spin.setValue(value)
            spin.setSuffix(" px")
        self.first, self.last = QSpinBox(), QSpinBox()
        for spin, value in ((self.first, doc.frame_start), (self.last, doc.frame_end)):
            spin.setRange(-100000, 100000)
            spin.setValue(value)
        form = QFormLayout(self)
        form.addRow("Format", self.kind)
        form.addRow("Output", row)
        form.addRow("Width", self.width_px)
        form.addRow("Height", self.height_px)
        form.addRow("First frame", self.first)
        form.addRow("Last frame", self.last)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        buttons.button(QDialogButtonBox.StandardButton.Ok).setText("Render")
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)

    def _on_kind_chosen(self, _index: int) -> None:
        path = Path(self.path.text())
        base = path.with_suffix("") if path.suffix.lower() in (".gif", ".mp4") + GLTF_SUFFIXES else path
        self.path.setText(str(base) + self.kind.currentData())

    def _on_browse_clicked(self) -> None:
        if self.kind.currentData() == "":
            chosen = QFileDialog.getExistingDirectory(self, "Folder for the PNG frames", self.path.text())
        else:
            chosen, _ = QFileDialog.getSaveFileName(self, "Export to", self.path.text(),
                                                    f"{self.kind.currentText()} (*{self.kind.currentData()})")
        if chosen:
            self.path.setText(chosen)

    def settings(self) -> ExportSettings:
        return ExportSettings(self.path.text().strip(), self.width_px.value(), self.height_px.value(),
                              self.first.value(), self.last.value())


def ask_export_settings(window: "EditorWindow") -> ExportSettings | None:
    dialog = ExportDialog(window)
    return dialog.settings() if dialog.exec() else None


def run_export(window: "EditorWindow", settings: ExportSettings) -> int | None:
    """Render with a progress dialog; returns the number of frames written (None after an error).

    A ``.glb``/``.gltf`` output is a glTF export instead (:mod:`animeditor.gui.app.gltf_actions`, with its
    own cancellable progress); it returns the number of animation channels written.

    The frames are rendered on a worker thread: its headless EGL context is current on that thread
    only, so the viewport repainting meanwhile (which makes Qt's context current on this thread)
    cannot pull the render's framebuffer out from under it. The document is only read there, while
    the window-modal progress dialog keeps the user from editing it.
    """
    from animeditor.io.media.image_export import ExportError
    from animeditor.render.gl.context import GLUnavailableError
    from animeditor.render.offline import frame_numbers, render_to_file

    if Path(settings.out_path).suffix.lower() in GLTF_SUFFIXES:
        from animeditor.gui.app.gltf_actions import export_gltf_with_progress

        report = export_gltf_with_progress(window, settings.out_path)
        return None if report is None else report.channel_count
    doc = window.document
    window.playback.pause()
    doc.view["camera"] = window.viewport.camera_view_state()  # render what the viewport shows
    try:
        frames = frame_numbers(doc, (settings.first_frame, settings.last_frame))
    except ValueError as exc:
        window.file_actions.show_error("Cannot export", str(exc))
        return None
    progress = QProgressDialog(f"Rendering {len(frames)} frames to {settings.out_path}…", "Cancel", 0,
                               len(frames), window)
    progress.setWindowTitle("Export")
    progress.setWindowModality(Qt.WindowModality.WindowModal)
    progress.setMinimumDuration(300)
    state = {"written": 0, "count": None, "error": None}

    def work(cancelled) -> None:
        try:
            state["count"] = render_to_file(doc, settings.out_path, frames, settings.width_px, settings.height_px,
                                            on_frame=lambda i: state.__setitem__("written", i + 1),
                                            cancel=cancelled)
        except (ExportError, GLUnavailableError, OSError) as exc:
            state["error"] = exc

    run_with_progress(progress, work, lambda: state["written"], "animeditor-export")
    written = state["written"]
    if state["error"] is not None:
        kept = f"{written} frame{'s' * (written != 1)} had been written." if written else "Nothing was written."
        window.file_actions.show_error("Export failed", f"{state['error']}\n\n{kept}")
        return None
    count = state["count"]
    cancelled = count < len(frames)
    window.statusBar().showMessage(f"Exported {count} of {len(frames)} frames to {settings.out_path}"
                                   + (" (cancelled)" if cancelled else ""), 8000)
    return count
