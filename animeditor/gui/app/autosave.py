"""Autosave to a recovery file beside the user's settings — never over the project itself.

Every ``interval_s`` (2 minutes unless Preferences say otherwise) a document with changes not yet
autosaved is written atomically to ``<AppDataLocation>/recovery.animproj``, with a small sidecar
naming the project it came from. A clean close deletes both; if they are still there at the next
start, the editor crashed (or was killed) and offers to recover. After an unexpected error the
crash guard (``gui.app.crash_guard``) writes it at once with :meth:`Autosave.rescue`; a recovery file
that cannot be opened is renamed aside (:meth:`Autosave.set_aside`), so the next clean close does
not delete it.
"""

from __future__ import annotations

import json
import os
from dataclasses import replace
from pathlib import Path
from typing import Callable

from PySide6.QtCore import QObject, QStandardPaths, QTimer, Signal

from animeditor.core.document import Document

DEFAULT_INTERVAL_S = 120.0
RECOVERY_NAME = "recovery.animproj"
_INFO_NAME = "recovery.json"


def default_recovery_dir() -> Path:
    """The per-user application data folder (QStandardPaths.AppDataLocation)."""
    location = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation)
    return Path(location)


class Autosave(QObject):
    """Periodic recovery saves of the document returned by ``get_document``."""

    saved = Signal(str)   # path of the recovery file just written
    failed = Signal(str)  # why an autosave could not be written

    def __init__(self, get_document: Callable[[], Document], recovery_dir: Path | None = None,
                 interval_s: float = DEFAULT_INTERVAL_S, parent: QObject | None = None,
                 is_dirty: Callable[[], bool] | None = None) -> None:
        super().__init__(parent)
        self._get_document = get_document
        self._is_dirty = is_dirty
        self.recovery_dir = Path(recovery_dir) if recovery_dir is not None else default_recovery_dir()
        self._timer = QTimer(self)
        self._timer.timeout.connect(self._on_timer_timeout)
        self._saved_revision: tuple[int, int] | None = None
        self.set_interval(interval_s)

    @property
    def recovery_path(self) -> Path:
        return self.recovery_dir / RECOVERY_NAME

    @property
    def info_path(self) -> Path:
        return self.recovery_dir / _INFO_NAME

    @property
    def interval_s(self) -> float:
        return self._timer.interval() / 1000.0

    def set_interval(self, interval_s: float) -> None:
        """Autosave every ``interval_s`` seconds; 0 turns autosave off."""
        if interval_s < 0:
            raise ValueError(f"autosave interval must be ≥ 0 seconds; got {interval_s!r}")
        self._timer.stop()
        self._timer.setInterval(int(interval_s * 1000))
        if interval_s > 0:
            self._timer.start()

    def _on_timer_timeout(self) -> None:
        self.save_now()

    def save_now(self, *, force: bool = False) -> bool:
        """Write the recovery file if the document changed since the last autosave and has unsaved
        changes (or ``force``); a document with nothing unsaved removes the recovery file instead."""
        doc = self._get_document()
        stamp = (id(doc), doc.revision)
        if not force and self._is_dirty is not None and not self._is_dirty():
            self.discard()  # everything is saved (or undone back to saved): nothing to recover
            self._saved_revision = stamp
            return False
        if not force and stamp == self._saved_revision:
            return False
        try:
            self._write(doc)
        except (OSError, ValueError) as exc:
            self.failed.emit(f"autosave to {self.recovery_path} failed: {exc}")
            return False
        self._saved_revision = stamp
        self.saved.emit(str(self.recovery_path))
        return True

    def _write(self, doc: Document) -> None:
        from animeditor.io.atomic_write import write_atomic
        from animeditor.io.project.save import dumps_project

        self.recovery_dir.mkdir(parents=True, exist_ok=True)
        # Asset paths are rebased to the recovery folder so the recovery file names the same files.
        text = dumps_project(doc, base_dir=self.recovery_dir)
        write_atomic(self.recovery_path, text.encode("utf-8"))
        info = {"project_path": str(doc.path) if doc.path else None}
        write_atomic(self.info_path, json.dumps(info).encode("utf-8"))

    def rescue(self) -> Path | None:
        """After an unexpected error: write the recovery file now, whatever the timer and the last
        autosave say, if the document has unsaved changes; its path, or None when nothing is unsaved
        (nothing can be lost). Raises whatever writing raised (the caller reports it); emits no signal,
        so no slot runs while the caller handles an error."""
        if self._is_dirty is not None and not self._is_dirty():
            return None
        doc = self._get_document()
        self._write(doc)
        self._saved_revision = (id(doc), doc.revision)
        return self.recovery_path

    def set_aside(self) -> Path | None:
        """Keep a recovery file that could not be opened out of the way of the next clean close (which
        deletes ``recovery.animproj``): renamed to ``recovery-unopened-<n>.animproj`` beside it; the
        new path, or None if it could not be renamed."""
        for n in range(1, 1000):
            target = self.recovery_dir / f"recovery-unopened-{n}.animproj"
            if not target.exists():
                break
        try:
            os.replace(self.recovery_path, target)
        except OSError:
            return None
        try:
            self.info_path.unlink()
        except OSError:
            pass
        return target

    def mark_saved(self) -> None:
        """The document as it is now needs no autosave (just loaded, or saved by the user)."""
        doc = self._get_document()
        self._saved_revision = (id(doc), doc.revision)

    # ------------------------------------------------------------------ recovery
    def recovery_available(self) -> bool:
        return self.recovery_path.is_file()

    def recovered_project_path(self) -> Path | None:
        """The project the recovery file was autosaved from (None if it was never saved)."""
        try:
            info = json.loads(self.info_path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        path = info.get("project_path") if isinstance(info, dict) else None
        return Path(path) if isinstance(path, str) else None

    def load_recovery(self) -> Document:
        """The autosaved document, pointing at its original project file (raises ProjectError)."""
        from animeditor.io.project.load import load_project

        doc = load_project(self.recovery_path)
        original = self.recovered_project_path()
        absolute = {aid: doc.resolve_asset(aid) for aid in doc.assets}
        doc.path = original
        if original is not None:
            for aid, path in absolute.items():
                rel = Path(os.path.relpath(path, original.parent)).as_posix()
                doc.set_asset(aid, replace(doc.assets[aid], path=rel))
        else:
            for aid, path in absolute.items():
                doc.set_asset(aid, replace(doc.assets[aid], path=path.as_posix()))
        return doc

    def discard(self) -> None:
        """Delete the recovery file (a clean close)."""
        for path in (self.recovery_path, self.info_path):
            try:
                path.unlink()
            except FileNotFoundError:
                pass

    def stop(self) -> None:
        self._timer.stop()
