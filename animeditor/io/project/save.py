"""Saving project files: deterministic JSON, written atomically.

The same document always gives the same bytes (save → load → save is byte-identical): objects,
curves and tracks keep the document's order, fields a fixed order, floats their shortest exact
repr. Each key is one line, so diffs of project files stay readable.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import replace
from pathlib import Path
from typing import Any

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document
from animeditor.core.rotation.track import ROTATION_INTERPOLATIONS, RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.io.atomic_write import write_atomic
from animeditor.io.project.migrations import FORMAT, FORMAT_VERSION

_EASED = frozenset(V.INTERP_CODE[n] for n in V.EASING_INTERPOLATIONS)


def _plain(value: Any) -> Any:
    """JSON-ready copy of a JSON-like value (mapping proxies and tuples become dicts and lists)."""
    if isinstance(value, dict) or hasattr(value, "items"):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"cannot save the non-finite number {value!r}")
    if hasattr(value, "item"):  # numpy scalar
        return value.item()
    return value


def _dump(value: Any) -> str:
    return json.dumps(value, ensure_ascii=False, allow_nan=False, separators=(", ", ": "))


def _object_json(obj: SceneObject) -> dict:
    out: dict[str, Any] = {"name": obj.name, "kind": obj.kind}
    if obj.parent is not None:
        out["parent"] = obj.parent
    out["rotation_mode"] = obj.rotation_mode
    out["properties"] = {k: list(v) for k, v in obj.properties.items()}
    if obj.component_names:
        out["component_names"] = {k: list(v) for k, v in obj.component_names.items()}
    if obj.data:
        out["data"] = _plain(obj.data)
    out["visible"] = obj.visible
    return out


def _key_lines(curve: Curve) -> list[str]:
    times = curve.times.tolist()
    values = curve.values.tolist()
    hl = curve.handle_left.tolist()
    hr = curve.handle_right.tolist()
    interp = curve.interp.tolist()
    easing = curve.easing.tolist()
    hlt = curve.handle_left_type.tolist()
    hrt = curve.handle_right_type.tolist()
    lines = []
    for i, kid in enumerate(curve.key_ids):
        key = {"id": kid, "t": times[i], "value": values[i], "interp": V.INTERPOLATIONS[interp[i]]}
        if interp[i] in _EASED:
            key["easing"] = V.EASINGS[easing[i]]
            if interp[i] == V.BACK:
                key["back"] = float(curve.back[i])
            if interp[i] == V.ELASTIC:
                key["amplitude"] = float(curve.amplitude[i])
                key["period"] = float(curve.period_s[i])
        key["handle_left"] = hl[i]
        key["handle_right"] = hr[i]
        key["handle_left_type"] = V.HANDLE_TYPES[hlt[i]]
        key["handle_right_type"] = V.HANDLE_TYPES[hrt[i]]
        lines.append(_dump(key))
    return lines


def _keys_block(lines: list[str], inner: str) -> str:
    """``"keys": [...]`` with one key per line."""
    if not lines:
        return f'{inner}"keys": []'
    body = (",\n" + inner + "  ").join(lines)
    return f'{inner}"keys": [\n{inner}  {body}\n{inner}]'


def _curve_text(curve: Curve, indent: str) -> str:
    head = {"target": curve.target,
            "extrapolation": {"before": curve.extrapolation_before, "after": curve.extrapolation_after},
            "auto_smoothing": curve.auto_smoothing}
    head.update(_flags(curve))
    inner = indent + "  "
    parts = [f'{inner}"{k}": {_dump(v)}' for k, v in head.items()]
    parts.append(_keys_block(_key_lines(curve), inner))
    return "{\n" + ",\n".join(parts) + "\n" + indent + "}"


def _flags(channel) -> dict:
    """The channel toggles that are on (``"mute": true``...); off ones are never written, so files
    without toggles save byte-identically to before they existed."""
    return {name: True for name in ("mute", "lock", "hide") if getattr(channel, name)}


def _track_text(track: RotationTrack, indent: str) -> str:
    inner = indent + "  "
    parts = [f'{inner}"target": {_dump(track.target)}', f'{inner}"shortest_arc": {_dump(track.shortest_arc)}']
    parts += [f'{inner}"{k}": true' for k in _flags(track)]
    keys = [_dump({"id": kid, "t": float(track.times[i]), "value": track.values[i].tolist(),
                   "interp": ROTATION_INTERPOLATIONS[int(track.interp[i])]})
            for i, kid in enumerate(track.key_ids)]
    parts.append(_keys_block(keys, inner))
    return "{\n" + ",\n".join(parts) + "\n" + indent + "}"


def _action_text(action, indent: str) -> str:
    inner = indent + "  "
    deeper = inner + "  "
    parts = [f'{inner}"name": {_dump(action.name)}', f'{inner}"frame_range": {_dump(list(action.frame_range))}',
             f'{inner}"curves": ' + _mapping_text([(cid, _curve_text(c, deeper)) for cid, c in action.stored_curves.items()],
                                                  inner),
             f'{inner}"rotation_tracks": ' + _mapping_text([(tid, _track_text(t, deeper))
                                                            for tid, t in action.stored_tracks.items()], inner)]
    return "{\n" + ",\n".join(parts) + "\n" + indent + "}"


def _mapping_text(items: list[tuple[str, str]], indent: str) -> str:
    if not items:
        return "{}"
    inner = indent + "  "
    return "{\n" + ",\n".join(f"{inner}{_dump(k)}: {v}" for k, v in items) + "\n" + indent + "}"


def _asset_paths(document: Document, base_dir: Path | None) -> dict[str, str]:
    """Asset paths as they must be written for a project file in ``base_dir`` (rebased when the
    project moves to another folder, so relative paths keep naming the same files)."""
    out = {}
    for aid, asset in document.assets.items():
        p = Path(asset.path)
        if base_dir is None or p.is_absolute() or document.path is None or document.path.parent == base_dir:
            out[aid] = asset.path
        else:
            out[aid] = Path(os.path.relpath(document.resolve_asset(aid), base_dir)).as_posix()
    return out


def dumps_project(document: Document, *, base_dir: Path | None = None) -> str:
    """The project file's text for ``document`` (deterministic); ``base_dir`` is the folder it
    will be written to (asset paths are rebased to it)."""
    asset_paths = _asset_paths(document, base_dir)
    view = dict(_plain(document.view))
    view["time_s"] = document.time_s
    top: list[tuple[str, str]] = [
        ("format", _dump(FORMAT)),
        ("format_version", _dump(FORMAT_VERSION)),
        ("fps", _dump(document.fps)),
        ("frame_range", _dump([document.frame_start, document.frame_end])),
        ("preview_range", _dump(list(document.preview_range) if document.preview_range else None)),
        ("objects", _mapping_text([(oid, _dump(_object_json(o))) for oid, o in document.objects.items()], "  ")),
        ("curves", _mapping_text([(cid, _curve_text(c, "    ")) for cid, c in document.curves.items()], "  ")),
        ("rotation_tracks", _mapping_text([(tid, _track_text(t, "    "))
                                           for tid, t in document.rotation_tracks.items()], "  ")),
        *([("actions", _mapping_text([(aid, _action_text(a, "    ")) for aid, a in document.actions.items()], "  "))]
          if document.actions else []),
        ("assets", _mapping_text([(aid, _dump({"kind": a.kind, "path": asset_paths[aid], **({"settings": _plain(a.settings)}
                                                                               if a.settings else {})}))
                                  for aid, a in document.assets.items()], "  ")),
        ("view", _dump(view)),
    ]
    return "{\n" + ",\n".join(f"  {_dump(k)}: {v}" for k, v in top) + "\n}\n"


def save_project(document: Document, path: str | Path) -> None:
    """Write ``document`` to ``path`` atomically (old file intact on failure); sets ``document.path``.

    The assets keep naming the same files, now from the new folder: the paths that change are
    rebased with one :meth:`Document.apply_patch` (the revision moves on and the signals fire, so
    caches and views see the new paths). Saving is not an edit: the patch is not an undo step (the
    caller pushes nothing), so undo/redo and the undo stack's clean state are unaffected.
    """
    path = Path(path).resolve()
    asset_paths = _asset_paths(document, path.parent)
    text = dumps_project(document, base_dir=path.parent)
    write_atomic(path, text.encode("utf-8"), verb="save")
    rebase = {("assets", aid): replace(document.assets[aid], path=rel)
              for aid, rel in asset_paths.items() if document.assets[aid].path != rel}
    document.path = path  # first, so a listener resolving the rebased paths resolves them from here
    if rebase:
        document.apply_patch(rebase)
