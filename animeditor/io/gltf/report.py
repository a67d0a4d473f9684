"""What a glTF export did: every approximation with its measured error, warnings and notes."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


class GltfExportError(ValueError):
    """A document or output path that cannot be exported; the message says what was expected."""


class ExportCancelled(Exception):
    """The user cancelled the export; nothing was written."""


@dataclass(frozen=True, slots=True)
class Approximation:
    """A channel glTF cannot hold exactly: ``target`` (``"<object>/<glTF path>"``), what it came
    from, how it was represented, its key count, and the largest error measured against the model
    at the keys and the quarter points of every key interval (in ``unit``: m, rad, or none)."""

    target: str
    source: str
    method: str
    keys: int
    max_error: float
    unit: str

    def line(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        return (f"{self.target} ({self.source}): {self.method}, {self.keys} keys, "
                f"largest error {self.max_error:.3g}{unit}")


@dataclass(frozen=True, slots=True)
class ExportReport:
    """The result of :func:`animeditor.io.gltf.export.export_gltf`."""

    path: Path | None
    byte_count: int
    node_count: int
    mesh_count: int
    channel_count: int
    exact_channel_count: int
    approximations: tuple[Approximation, ...] = ()
    warnings: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    extensions_used: tuple[str, ...] = ()

    @property
    def max_error(self) -> float:
        """The largest error of any approximation (0 when everything is exact)."""
        return max((a.max_error for a in self.approximations), default=0.0)

    def lines(self) -> list[str]:
        """The report as text lines for a terminal or a dialog."""
        where = str(self.path) if self.path is not None else "(memory)"
        out = [f"{where}: {self.byte_count} bytes, {self.node_count} nodes, {self.mesh_count} meshes, "
               f"{self.channel_count} animation channels ({self.exact_channel_count} exact)"]
        if self.extensions_used:
            out.append("extensions used (not required): " + ", ".join(self.extensions_used))
        out += ["approximation: " + a.line() for a in self.approximations]
        out += ["warning: " + w for w in self.warnings]
        out += ["note: " + n for n in self.notes]
        return out


__all__ = ["Approximation", "ExportCancelled", "ExportReport", "GltfExportError"]
