"""File ▸ Export…: render the animation to PNG frames, a GIF or an MP4, or write it as glTF.

The picture is the viewport's view (its camera is written into the project's view state first),
at a chosen size, frame rate and frame range; a glTF export takes none of those (the dialog shows
only its format and output). The default output is named for the project (``showcase_frames``,
``showcase.gif``, ``showcase.glb``) in the folder used last; the format, size, frame rate and folder
are remembered across invocations (the window's QSettings, ``export/...``). The button says what
it does: Render (frames, GIF, MP4) or Export (glTF).

Rendering shows progress and can be cancelled; the frames written so far are kept, and an error
says what went wrong and what was written. The progress dialog stays up until the writer has
finished and closed the file (a GIF is assembled when its writer closes: it used to be 0 bytes
while the dialog had already gone); then a message says what was written, with "Open Folder".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (QComboBox, QDialog, QDialogButtonBox, QDoubleSpinBox, QFileDialog, QFormLayout,
                               QHBoxLayout, QLineEdit, QProgressDialog, QPushButton, QSpinBox, QWidget)

from animeditor.gui.app.background_task import run_with_progress, show_done

if TYPE_CHECKING:
    from animeditor.gui.app.window import EditorWindow

FORMATS: tuple[tuple[str, str], ...] = (("PNG frames (a folder)", ""), ("GIF animation", ".gif"),
                                        ("MP4 video (H.264)", ".mp4"), ("glTF 2.0 binary (.glb)", ".glb"),
                                        ("glTF 2.0 JSON (.gltf)", ".gltf"))
GLTF_SUFFIXES = (".glb", ".gltf")   # exported as glTF (gui.app.gltf_actions), not rendered
FRAMES_SUFFIX = "_frames"           # a PNG folder is named <project>_frames
_KEY = "export/"                    # QSettings group of the remembered choices


@dataclass(frozen=True, slots=True)
class ExportSettings:
    """``out_path``: a folder (PNG frames), a .gif, an .mp4, a .glb or a .gltf; frames ``first..last``
    inclusive (scene frames); ``fps``: the output's frame rate (None: the scene's; another rate
    samples the same time span at that rate)."""

    out_path: str
    width_px: int
    height_px: int
    first_frame: int
    last_frame: int
    fps: float | None = None


def default_output(window: "EditorWindow", suffix: str, folder: str | None = None) -> Path:
    """Where an export goes by default: the project's name (``Untitled`` before a save) with the
    format's suffix (``_frames`` for a PNG folder), in ``folder`` (default: the project's folder,
    else the home folder)."""
    doc = window.document
    if folder:
        where = Path(folder)
    elif doc.path is not None:
        where = doc.path.parent
    else:
        where = Path.home()
    name = window.project_name()
    return where / (name + (suffix if suffix else FRAMES_SUFFIX))


def _settings(window):
    return getattr(window, "settings", None)


class ExportDialog(QDialog):
    """Format, output, and for rendered formats the size, frame rate and frame range."""

    def __init__(self, window: "EditorWindow") -> None:
        super().__init__(window)
        self.setWindowTitle("Export Animation")
        self.window_ = window
        doc = window.document
        stored = _settings(window)

        def remembered(key: str, default, kind=str):
            if stored is None:
                return default
            value = stored.value(_KEY + key)
            try:
                return default if value is None else kind(value)
            except (TypeError, ValueError):
                return default

        self.kind = QComboBox()
        self.kind.setObjectName("export_format")
        for label, suffix in FORMATS:
            self.kind.addItem(label, suffix)
        self._folder = remembered("folder", "")
        suffix = remembered("format", "")
        index = max(0, self.kind.findData(suffix))
        self.kind.setCurrentIndex(index)
        self.path = QLineEdit(str(default_output(window, self.kind.currentData(), self._folder)))
        self.path.setObjectName("export_path")
        self.path.setMinimumWidth(max(420, self.path.fontMetrics().horizontalAdvance(self.path.text()) + 24))
        self.path.setToolTip("The folder of PNG frames, or the file to write")
        browse = QPushButton("Browse…")
        browse.clicked.connect(self._on_browse_clicked)
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        h.addWidget(self.path, 1)
        h.addWidget(browse)
        self.width_px, self.height_px = QSpinBox(), QSpinBox()
        for spin, key, value in ((self.width_px, "width", 1280), (self.height_px, "height", 720)):
            spin.setRange(16, 8192)
            spin.setValue(remembered(key, value, int))
            spin.setSuffix(" px")
        self.fps = QDoubleSpinBox()
        self.fps.setObjectName("export_fps")
        self.fps.setRange(1.0, 240.0)
        self.fps.setDecimals(3)
        self.fps.setSuffix(" fps")
        self.fps.setValue(remembered("fps", doc.fps, float))
        self.fps.setToolTip(f"Frames per second of the output (the scene plays at {doc.fps:g} fps; another "
                            "rate samples the same time span at that rate)")
        self.first, self.last = QSpinBox(), QSpinBox()
        for spin, value in ((self.first, doc.frame_start), (self.last, doc.frame_end)):
            spin.setRange(-100000, 100000)
            spin.setValue(value)
        self.form = form = QFormLayout(self)
        form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.ExpandingFieldsGrow)
        form.addRow("Format", self.kind)
        form.addRow("Output", row)
        form.addRow("Width", self.width_px)
        form.addRow("Height", self.height_px)
        form.addRow("Frame rate", self.fps)
        form.addRow("First frame", self.first)
        form.addRow("Last frame", self.last)
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        self.ok_button = self.buttons.button(QDialogButtonBox.StandardButton.Ok)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        form.addRow(self.buttons)
        self.kind.currentIndexChanged.connect(self._on_kind_chosen)
        self._show_fields()

    # ------------------------------------------------------------------ per format
    def is_gltf(self) -> bool:
        return self.kind.currentData() in GLTF_SUFFIXES

    def render_fields(self) -> list[QWidget]:
        """The fields only rendered formats have (size, frame rate, frame range)."""
        return [self.width_px, self.height_px, self.fps, self.first, self.last]

    def _show_fields(self) -> None:
        gltf = self.is_gltf()
        for field in self.render_fields():
            self.form.setRowVisible(field, not gltf)
        self.ok_button.setText("Export" if gltf else "Render")
        self.ok_button.setToolTip("Write the glTF file" if gltf else "Render the frames and write them")
        self.adjustSize()

    def _on_kind_chosen(self, _index: int) -> None:
        path = Path(self.path.text())
        known = (".gif", ".mp4") + GLTF_SUFFIXES
        base = path.with_suffix("") if path.suffix.lower() in known else path
        name = base.name[:-len(FRAMES_SUFFIX)] if base.name.endswith(FRAMES_SUFFIX) else base.name
        suffix = self.kind.currentData()
        self.path.setText(str(base.with_name(name + (suffix if suffix else FRAMES_SUFFIX))))
        self._show_fields()

    def _on_browse_clicked(self) -> None:
        if self.kind.currentData() == "":
            chosen = QFileDialog.getExistingDirectory(self, "Folder for the PNG frames", self.path.text())
        else:
            chosen, _ = QFileDialog.getSaveFileName(self, "Export to", self.path.text(),
                                                    f"{self.kind.currentText()} (*{self.kind.currentData()})")
        if chosen:
            self.path.setText(chosen)

    # ------------------------------------------------------------------ result
    def settings(self) -> ExportSettings:
        doc = self.window_.document
        fps = self.fps.value()
        return ExportSettings(self.path.text().strip(), self.width_px.value(), self.height_px.value(),
                              self.first.value(), self.last.value(),
                              None if math.isclose(fps, doc.fps, rel_tol=1e-9) else fps)

    def remember(self) -> None:
        """Store the choices for the next export (the window's QSettings)."""
        stored = _settings(self.window_)
        if stored is None:
            return
        out = Path(self.path.text().strip())
        stored.setValue(_KEY + "format", self.kind.currentData())
        stored.setValue(_KEY + "folder", str(out.parent))
        if not self.is_gltf():
            stored.setValue(_KEY + "width", self.width_px.value())
            stored.setValue(_KEY + "height", self.height_px.value())
            stored.setValue(_KEY + "fps", self.fps.value())
        stored.sync()

    def accept(self) -> None:
        self.remember()
        super().accept()


def ask_export_settings(window: "EditorWindow") -> ExportSettings | None:
    dialog = ExportDialog(window)
    try:
        return dialog.settings() if dialog.exec() else None
    finally:
        dialog.deleteLater()


def output_frames(first: int, last: int, scene_fps: float, fps: float | None) -> list[float]:
    """The scene frames an output at ``fps`` (None: the scene's) samples over ``first..last``."""
    if fps is None or math.isclose(fps, scene_fps, rel_tol=1e-9):
        return [float(f) for f in range(int(first), int(last) + 1)]
    step = scene_fps / float(fps)
    count = int(math.floor((last - first) / step + 1e-9)) + 1
    return [first + i * step for i in range(count)]


def _describe(path: Path, count: int) -> str:
    if path.is_dir():
        return f"{count} PNG frame{'s' * (count != 1)} in {path}"
    size = path.stat().st_size if path.exists() else 0
    return f"{path} ({count} frame{'s' * (count != 1)}, {size / 1e6:.2f} MB)"


def run_export(window: "EditorWindow", settings: ExportSettings) -> int | None:
    """Render with a progress dialog; returns the number of frames written (None after an error).

    A ``.glb``/``.gltf`` output is a glTF export instead (:mod:`animeditor.gui.app.gltf_actions`, with its
    own cancellable progress); it returns the number of animation channels written.

    The frames are rendered on a worker thread: its headless EGL context is current on that thread
    only, so the viewport repainting meanwhile (which makes Qt's context current on this thread)
    cannot pull the render's framebuffer out from under it. The document is only read there, while
    the window-modal progress dialog keeps the user from editing it. The dialog's last step is the
    writer closing the file; only then does the completion message appear.
    """
    from animeditor.io.media.image_export import ExportError, output_kind, write_frames
    from animeditor.render.gl.context import GLUnavailableError
    from animeditor.render.offline import render_frames

    out = Path(settings.out_path)
    if out.suffix.lower() in GLTF_SUFFIXES:
        from animeditor.gui.app.gltf_actions import export_gltf_with_progress

        report = export_gltf_with_progress(window, settings.out_path)
        return None if report is None else report.channel_count
    doc = window.document
    window.playback.pause()
    doc.view["camera"] = window.viewport.camera_view_state()  # render what the viewport shows
    try:
        if settings.last_frame < settings.first_frame:
            raise ValueError(f"the last frame ({settings.last_frame}) is before the first ({settings.first_frame})")
        output_kind(out)
        frames = output_frames(settings.first_frame, settings.last_frame, doc.fps, settings.fps)
    except (ValueError, ExportError) as exc:
        window.file_actions.show_error("Cannot export", f"{exc}\n\nNothing was written.")
        return None
    fps = doc.fps if settings.fps is None else settings.fps
    n = len(frames)
    progress = QProgressDialog(f"Rendering {n} frames to {out}…", "Cancel", 0, n + 1, window)
    progress.setWindowTitle("Export")
    progress.setWindowModality(Qt.WindowModality.WindowModal)
    progress.setMinimumDuration(300)
    progress.setMinimumWidth(min(900, max(420, progress.fontMetrics().horizontalAdvance(str(out)) + 120)))
    state = {"written": 0, "count": None, "error": None, "writing": False}

    def work(cancelled) -> None:
        images = render_frames(doc, frames, settings.width_px, settings.height_px, cancel=cancelled)
        try:
            state["count"] = write_frames(images, out, fps, first_frame=int(settings.first_frame),
                                          on_frame=lambda i: state.__setitem__("written", i + 1))
        except (ExportError, GLUnavailableError, OSError) as exc:
            state["error"] = exc
        finally:
            images.close()

    def value() -> int:
        if state["written"] >= n and not state["writing"] and n > 1 and out.suffix:
            state["writing"] = True
            progress.setLabelText(f"Writing {out.name}…")
        return state["written"]

    run_with_progress(progress, work, value, "animeditor-export")
    written = state["written"]
    if state["error"] is not None:
        kept = f"{written} frame{'s' * (written != 1)} had been written." if written else "Nothing was written."
        window.file_actions.show_error("Export failed", f"{state['error']}\n\n{kept}")
        return None
    count = state["count"]
    cancelled = count < n
    done = f"Exported {count} of {n} frames to {out}" + (" (cancelled)" if cancelled else "")
    window.statusBar().showMessage(done, 8000)
    show_done(window, "Export finished" if not cancelled else "Export cancelled",
              f"Wrote {_describe(out, count)}." if not cancelled else f"Cancelled: {_describe(out, count)} kept.",
              out if out.is_dir() else out.parent)
    return count
