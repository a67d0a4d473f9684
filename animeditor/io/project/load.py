"""Loading project files (.animproj): parse, migrate, validate, build — all or nothing.

Every problem (not JSON, wrong types, NaN/Inf, unknown names, equal key times, dangling targets,
missing asset files, a newer format_version) is collected into one :class:`ProjectError` naming each
JSON path, what was expected and what was found; nothing half-loaded reaches the caller. Keys are
validated column-wise (a fast path over whole arrays) and fall back to per-key schema checks only
to name the exact problem, so a million keys load in a few times ``json.load``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve
from animeditor.core.document import Asset, Document
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.core.target import target_object_id
from animeditor.io.project.json_schema import Validator, join_path, project_schema
from animeditor.io.project.errors import Problem, ProjectError, describe
from animeditor.io.project.migrations import FORMAT, FORMAT_VERSION, migrate

_KEY_FIELDS = frozenset(("id", "t", "value", "interp", "easing", "handle_left", "handle_right",
                         "handle_left_type", "handle_right_type", "back", "amplitude", "period"))
_NUMBER_TYPES = frozenset((int, float))
MAX_MAGNITUDE = 1e12  # the schema's bound on numbers of keys (resources/schema: $defs/number)


def _reject_constant(name: str) -> float:
    # NaN/Infinity are not JSON; keep them as floats so validation names their path.
    return float(name.replace("Infinity", "inf"))


def parse_json(data: bytes | str, problems: list[Problem]) -> Any:
    """Parse JSON text; a syntax error becomes a problem with line and column."""
    try:
        text = data.decode("utf-8") if isinstance(data, bytes) else data
    except UnicodeDecodeError as exc:
        problems.append(Problem("", "UTF-8 text", f"undecodable bytes at offset {exc.start}"))
        return None
    try:
        return json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        problems.append(Problem("", "JSON", f"{exc.msg} at line {exc.lineno} column {exc.colno}"))
    except RecursionError:
        problems.append(Problem("", "JSON nested at most a few hundred levels", "deeper nesting"))
    return None


def _key_columns(keys: list) -> dict | None:
    """Columns of a curve's keys if every key is well-formed; None to fall back to per-key checks."""
    n = len(keys)
    try:
        if set().union(*keys) - _KEY_FIELDS:
            return None
        ids = [k["id"] for k in keys]
        ts = [k["t"] for k in keys]
        vs = [k["value"] for k in keys]
        hl = [k["handle_left"] for k in keys]
        hr = [k["handle_right"] for k in keys]
        interp = [V.INTERP_CODE[k["interp"]] for k in keys]
        hlt = [V.HANDLE_CODE[k["handle_left_type"]] for k in keys]
        hrt = [V.HANDLE_CODE[k["handle_right_type"]] for k in keys]
        easing = [V.EASING_CODE[k.get("easing", "auto")] for k in keys]
        back = [k.get("back", V.DEFAULT_BACK) for k in keys]
        amp = [k.get("amplitude", V.DEFAULT_AMPLITUDE) for k in keys]
        per = [k.get("period", V.DEFAULT_PERIOD_S) for k in keys]
    except (KeyError, TypeError, AttributeError):
        return None
    if {type(i) for i in ids} - {str} or any(not i for i in ids):
        return None
    for column in (ts, vs, back, amp, per):
        if {type(x) for x in column} - _NUMBER_TYPES:
            return None
    for column in (hl, hr):
        if {type(x) for x in column} - {list} or {len(x) for x in column} - {2}:
            return None
        if {type(x) for p in column for x in p} - _NUMBER_TYPES:
            return None
    cols = dict(
        key_ids=ids, times=np.array(ts, dtype=np.float64), values=np.array(vs, dtype=np.float64),
        handle_left=np.array(hl, dtype=np.float64).reshape(n, 2),
        handle_right=np.array(hr, dtype=np.float64).reshape(n, 2),
        interp=np.array(interp, dtype=np.int8), handle_left_type=np.array(hlt, dtype=np.int8),
        handle_right_type=np.array(hrt, dtype=np.int8), easing=np.array(easing, dtype=np.int8),
        back=np.array(back, dtype=np.float64), amplitude=np.array(amp, dtype=np.float64),
        period_s=np.array(per, dtype=np.float64),
    )
    for name in ("times", "values", "handle_left", "handle_right", "back", "amplitude", "period_s"):
        column = cols[name]
        if column.size and not (np.abs(column).max() <= MAX_MAGNITUDE):  # False for NaN too
            return None
    return cols


def _raw_reference_problems(raw: dict) -> list[Problem]:
    """Targets naming missing objects, found on the raw JSON: reported with the schema's problems
    (when the schema already failed, the document is never built, but ``check`` lists everything)."""
    objects = raw.get("objects")
    if not isinstance(objects, dict):
        return []
    out = []
    for collection in ("curves", "rotation_tracks"):
        items = raw.get(collection)
        if not isinstance(items, dict):
            continue
        for cid, c in items.items():
            object_id = target_object_id(c.get("target")) if isinstance(c, dict) else None
            if object_id is not None:
                if object_id not in objects:
                    out.append(Problem(f"{collection}.{cid}.target", "the id of an object",
                                       f"{object_id!r} (no such object)"))
    return out


class _Loader:
    def __init__(self, base_dir: Path | None) -> None:
        self.base_dir = base_dir
        self.problems: list[Problem] = []
        self.columns: dict[int, dict] = {}

    def _keys_hook(self, keys: list, path: str) -> bool:
        cols = _key_columns(keys)
        if cols is None:
            return False
        self.columns[id(keys)] = cols
        return True

    def load(self, raw: Any) -> Document:
        if self.problems:
            raise ProjectError(self.problems)
        raw = self._check_format(raw)
        validator = Validator(project_schema(), array_hooks={"#/$defs/key": self._keys_hook})
        self.problems += validator.validate(raw)
        if self.problems:
            self.problems += _raw_reference_problems(raw)
            raise ProjectError(self.problems)
        doc = self._build(raw)
        if self.problems:
            raise ProjectError(self.problems)
        return doc

    def _check_format(self, raw: Any) -> Any:
        if not isinstance(raw, dict):
            raise ProjectError([Problem("", "a JSON object (an animeditor project)", describe(raw))])
        if raw.get("format") != FORMAT:
            raise ProjectError([Problem("format", repr(FORMAT), describe(raw.get("format", None))
                                        if "format" in raw else "nothing")])
        version = raw.get("format_version")
        if isinstance(version, bool) or not isinstance(version, int):
            raise ProjectError([Problem("format_version", "an integer", describe(version))])
        if version > FORMAT_VERSION:
            raise ProjectError([Problem("format_version", f"at most {FORMAT_VERSION} (this animeditor's version); "
                                        "the file was saved by a newer animeditor", str(version))])
        if version < 1:
            raise ProjectError([Problem("format_version", "a version ≥ 1", str(version))])
        return migrate(raw)

    def _build(self, raw: dict) -> Document:
        fps = float(raw["fps"])
        start, end = raw["frame_range"]
        if end < start:
            self.problems.append(Problem("frame_range", "[start, end] with end ≥ start", str([start, end])))
        assets: dict[str, Asset] = {}
        for aid, a in raw.get("assets", {}).items():
            asset = Asset(a["kind"], a["path"], a.get("settings"))
            assets[aid] = asset
            if self.base_dir is not None and not (self.base_dir / a["path"]).is_file() and not Path(a["path"]).is_file():
                self.problems.append(Problem(f"assets.{aid}.path", "an existing file (relative to the project)",
                                             f"{a['path']!r} (missing)"))
        objects: dict[str, SceneObject] = {}
        for oid, o in raw["objects"].items():
            try:
                objects[oid] = SceneObject(
                    name=o["name"], kind=o["kind"], parent=o.get("parent"),
                    rotation_mode=o.get("rotation_mode", "xyz"), properties=o.get("properties", {}),
                    component_names=o.get("component_names", {}), data=o.get("data", {}),
                    visible=o.get("visible", True))
            except (ValueError, KeyError) as exc:
                self.problems.append(Problem(f"objects.{oid}", "a valid object", str(exc).strip("'\"")))
            self._check_object_data(assets, oid, o)
        curves: dict[str, Curve] = {}
        for cid, c in raw["curves"].items():
            curve = self._build_curve(cid, c)
            if curve is not None:
                curves[cid] = curve
        tracks: dict[str, RotationTrack] = {}
        for tid, t in raw.get("rotation_tracks", {}).items():
            track = self._build_track(tid, t)
            if track is not None:
                tracks[tid] = track
        view = dict(raw.get("view", {}))
        time_s = view.get("time_s")
        if not (isinstance(time_s, (int, float)) and not isinstance(time_s, bool) and math.isfinite(time_s)):
            time_s = None
        preview = raw.get("preview_range")
        doc = Document.from_parts(fps=fps, frame_range=(int(start), int(end)), objects=objects, curves=curves,
                                  rotation_tracks=tracks, assets=assets, view=view, time_s=time_s,
                                  preview_range=None if preview is None else tuple(int(x) for x in preview))
        from animeditor.core.paths.follow_path import follow_path_problems

        self.problems += [Problem(*p) for p in doc.problems() + follow_path_problems(doc)]
        from animeditor.core.mesh.morph_objects import morph_problems

        self.problems += [Problem(*p) for p in morph_problems(doc)]
        from animeditor.core.texture.texture import texture_problems

        self.problems += [Problem(*p) for p in texture_problems(doc)]
        return doc

    def _check_object_data(self, assets: Mapping[str, Asset], oid: str, o: dict) -> None:
        mesh = o.get("data", {}).get("mesh")  # its shape was checked by the schema
        if mesh is None:
            return
        path = f"objects.{oid}.data.mesh"
        if "asset" in mesh:
            if mesh["asset"] not in assets:
                self.problems.append(Problem(f"{path}.asset", "the id of an asset", f"{mesh['asset']!r} (no such asset)"))
            return
        from animeditor.core.mesh.primitives import make_primitive, primitive_parameters

        params = {k: v for k, v in mesh.items() if k != "primitive"}
        allowed = primitive_parameters(mesh["primitive"])
        unknown = [name for name in params if name not in allowed]
        for name in unknown:
            self.problems.append(Problem(f"{path}.{name}", f"a parameter of {mesh['primitive']!r} "
                                         f"({', '.join(allowed) or 'none'})", repr(name)))
        if not unknown:
            try:  # cheap: primitives are small; this catches values out of range (segments=1, size=-2)
                make_primitive(mesh["primitive"], **params)
            except (ValueError, TypeError) as exc:
                self.problems.append(Problem(path, "valid primitive parameters", str(exc)))

    def _build_curve(self, cid: str, c: dict) -> Curve | None:
        path = f"curves.{cid}"
        cols = self.columns.get(id(c["keys"]))
        if cols is None:  # validated per key, so well-formed, just not on the fast path's terms
            cols = _key_columns(c["keys"])
        if cols is None:
            self.problems.append(Problem(f"{path}.keys", "well-formed keys", "keys the loader cannot read"))
            return None
        times = cols["times"]
        if len(times) > 1:
            order = np.argsort(times, kind="stable")
            sorted_t = times[order]
            equal = np.flatnonzero(np.diff(sorted_t) == 0)
            for j in equal[:20]:
                a, b = int(order[j]), int(order[j + 1])
                self.problems.append(Problem(f"{path}.keys[{b}].t", f"a time different from keys[{a}].t",
                                             f"{times[b]!r} again"))
            if len(equal):
                return None
            if not np.all(np.diff(times) > 0):
                cols = {k: ([v[i] for i in order] if k == "key_ids" else v[order]) for k, v in cols.items()}
        ids = cols["key_ids"]
        if len(set(ids)) != len(ids):
            seen: set[str] = set()
            for i, kid in enumerate(c["keys"]):
                if kid["id"] in seen:
                    self.problems.append(Problem(f"{path}.keys[{i}].id", "an id unique in the curve", repr(kid["id"])))
                seen.add(kid["id"])
            return None
        extrap = c.get("extrapolation", {})
        try:
            return Curve.from_arrays(c["target"], extrapolation_before=extrap.get("before", "constant"),
                                     extrapolation_after=extrap.get("after", "constant"),
                                     auto_smoothing=c.get("auto_smoothing", "none"), **cols)
        except ValueError as exc:
            self.problems.append(Problem(path, "a valid curve", str(exc)))
            return None

    def _build_track(self, tid: str, t: dict) -> RotationTrack | None:
        path = f"rotation_tracks.{tid}"
        keys = t["keys"]
        for i, k in enumerate(keys):
            if math.fsum(x * x for x in k["value"]) < 1e-24:
                self.problems.append(Problem(f"{path}.keys[{i}].value", "a non-zero quaternion (w, x, y, z)",
                                             str(k["value"])))
        times = [k["t"] for k in keys]
        for i in range(1, len(keys)):
            if times[i] in times[:i]:
                self.problems.append(Problem(f"{path}.keys[{i}].t", "a time no other key of the track has",
                                             f"{times[i]!r} again"))
        ids = [k["id"] for k in keys]
        if len(set(ids)) != len(ids):
            self.problems.append(Problem(f"{path}.keys", "ids unique in the track", "a repeated id"))
        if self.problems:
            return None
        return RotationTrack.from_keys(t["target"], [(k["id"], k["t"], k["value"], k["interp"]) for k in keys],
                                       shortest_arc=t.get("shortest_arc", True))


def loads_project(data: bytes | str, *, base_dir: str | Path | None = None, path: Path | None = None) -> Document:
    """Load a project from its text; asset paths are checked relative to ``base_dir``."""
    loader = _Loader(Path(base_dir) if base_dir is not None else None)
    raw = parse_json(data, loader.problems)
    try:
        doc = loader.load(raw)
    except ProjectError as exc:
        raise ProjectError(exc.problems, source=str(path) if path else None) from None
    doc.path = path
    return doc


def load_project(path: str | Path) -> Document:
    """Load ``path``; raise :class:`ProjectError` listing every problem (nothing half-loaded)."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ProjectError([Problem("", "a readable project file", f"{exc.strerror or exc} ({path})")],
                           source=str(path)) from None
    return loads_project(data, base_dir=path.parent, path=path.resolve())


def check_project(path: str | Path) -> list[Problem]:
    """Every problem of the project at ``path`` (empty when it loads)."""
    try:
        load_project(path)
    except ProjectError as exc:
        return exc.problems
    return []
