"""Loading project files (.animproj): parse, migrate, validate, build — all or nothing.

Every problem (not JSON, wrong types, NaN/Inf, unknown names, equal key times, dangling targets,
missing asset files, a newer format_version) is collected into one :class:`ProjectError` naming each
JSON path, what was expected and what was found; nothing half-loaded reaches the caller. Keys are
validated column-wise (a fast path over whole arrays) and fall back to per-key schema checks only
to name the exact problem. Files of the current format are first decoded by msgspec straight into
key rows (``io.project.fast_load``): a million keys load in less time than ``json.load`` alone
takes; any file the fast path does not take, or finds a problem in, loads again through the
standard library's parser, so what is accepted and every message are the standard path's.
"""

from __future__ import annotations

import json
import math
import os
import stat
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve
from animeditor.core.curves.edits import TIME_EPSILON_S
from animeditor.core.document import Asset, Document
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.core.target import target_object_id
from animeditor.io.project.json_schema import Validator, join_path, project_schema
from animeditor.io.project.errors import Problem, ProjectError, describe
from animeditor.io.project.fast_load import KeyRows, QuaternionKeyRows
from animeditor.io.project.fast_load import decode as fast_decode
from animeditor.io.project.migrations import FORMAT, FORMAT_VERSION, migrate

_KEY_FIELDS = frozenset(("id", "t", "value", "interp", "easing", "handle_left", "handle_right",
                         "handle_left_type", "handle_right_type", "back", "amplitude", "period"))
_NUMBER_TYPES = frozenset((int, float))
MIN_PERIOD_S = 1e-6  # an elastic period shorter than this is not a motion but noise (and overflows)
MAX_MAGNITUDE = 1e12  # the schema's bound on numbers of keys (resources/schema: $defs/number)


def _reject_constant(name: str) -> float:
    # NaN/Infinity are not JSON; keep them as floats so validation names their path.
    return float(name.replace("Infinity", "inf"))


class OversizedNumber(float):
    """An integer literal too long for any number the model holds: infinite, so validation names its path.

    Python refuses to convert integer text of more than 4,300 digits (a ``ValueError`` from
    ``json.loads``), and a float cannot hold one of more than 308; no field of a project needs one
    of more than :data:`MAX_INTEGER_DIGITS`.
    """

    digits: int

    def __new__(cls, text: str) -> "OversizedNumber":
        value = super().__new__(cls, "-inf" if text.startswith("-") else "inf")
        value.digits = len(text.lstrip("-"))
        return value

    def __repr__(self) -> str:
        return f"an integer of {self.digits} digits"


MAX_INTEGER_DIGITS = 19  # any integer a project may hold (frames, versions, counts) has fewer digits


def _parse_int(text: str) -> int | float:
    if len(text) > MAX_INTEGER_DIGITS:
        return OversizedNumber(text)
    return int(text)


MAX_NESTING = 200  # no project value nests deeper than ~10 levels; Python's parser gives up near 1,000
_SHOWN_LEVELS = 12  # of the path to a too-deep value, enough to see where it starts


def nesting_path(text: str, limit: int = MAX_NESTING) -> str | None:
    """The JSON path where ``text`` first nests deeper than ``limit`` (``objects.a.name[0][0]…``), or None."""
    stack: list[list] = []  # per open container: [kind, key or index]
    i, n = 0, len(text)
    expecting_key = False
    while i < n:
        ch = text[i]
        if ch == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            if expecting_key and stack and stack[-1][0] == "{":
                try:
                    stack[-1][1] = json.loads(text[i:j + 1])
                except ValueError:
                    return None
                expecting_key = False
            i = j + 1
            continue
        if ch in "[{":
            stack.append([ch, 0 if ch == "[" else None])
            expecting_key = ch == "{"
            if len(stack) > limit:
                path = ""
                for kind, part in stack[:_SHOWN_LEVELS]:
                    path = join_path(path, part if kind == "[" else str(part))
                return path + "…"
        elif ch in "]}":
            if stack:
                stack.pop()
            expecting_key = False
        elif ch == ",":
            if stack and stack[-1][0] == "[":
                stack[-1][1] += 1
            expecting_key = bool(stack) and stack[-1][0] == "{"
        i += 1
    return None


def parse_json(data: bytes | str, problems: list[Problem]) -> Any:
    """Parse JSON text; a syntax error becomes a problem with line and column, too deep a nesting or too
    long an integer a problem at its JSON path."""
    try:
        text = data.decode("utf-8") if isinstance(data, bytes) else data
    except UnicodeDecodeError as exc:
        problems.append(Problem("", "UTF-8 text", f"undecodable bytes at offset {exc.start}"))
        return None
    try:
        return json.loads(text, parse_constant=_reject_constant, parse_int=_parse_int)
    except json.JSONDecodeError as exc:
        problems.append(Problem("", "JSON", f"{exc.msg} at line {exc.lineno} column {exc.colno}"))
    except RecursionError:  # only then scan for the place (the scan is slow Python; real files never get here)
        problems.append(Problem(nesting_path(text) or "", f"a value nested at most {MAX_NESTING} levels deep",
                                "deeper nesting"))
    except ValueError as exc:  # anything else the parser refuses
        problems.append(Problem("", "JSON", str(exc)))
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


class _NotFast(Exception):
    """The fast path met something it leaves to the standard path (which names the problem)."""


def _bounded(*columns: np.ndarray) -> bool:
    return all(c.size == 0 or bool(np.abs(c).max() <= MAX_MAGNITUDE) for c in columns)  # False for NaN too


def _row_columns(keys: KeyRows) -> dict:
    """Columns of decoded key rows (types, names and enums already checked by the decoder)."""
    n = len(keys)
    interp, easing, handle = V.INTERP_CODE, V.EASING_CODE, V.HANDLE_CODE
    cols = dict(
        key_ids=[k.id for k in keys], times=np.fromiter([k.t for k in keys], np.float64, n),
        values=np.fromiter([k.value for k in keys], np.float64, n),
        handle_left=np.array([k.handle_left for k in keys], dtype=np.float64).reshape(n, 2),
        handle_right=np.array([k.handle_right for k in keys], dtype=np.float64).reshape(n, 2),
        interp=np.fromiter([interp[k.interp] for k in keys], np.int8, n),
        handle_left_type=np.fromiter([handle[k.handle_left_type] for k in keys], np.int8, n),
        handle_right_type=np.fromiter([handle[k.handle_right_type] for k in keys], np.int8, n),
        easing=np.fromiter([easing[k.easing] for k in keys], np.int8, n),
        back=np.fromiter([k.back for k in keys], np.float64, n),
        amplitude=np.fromiter([k.amplitude for k in keys], np.float64, n),
        period_s=np.fromiter([k.period for k in keys], np.float64, n),
    )
    if not _bounded(cols["times"], cols["values"], cols["handle_left"], cols["handle_right"], cols["back"],
                    cols["amplitude"], cols["period_s"]):
        raise _NotFast
    return cols


def _flat_numbers(values: list, integer: bool) -> np.ndarray | None:
    """A long list of plain numbers as an array, or None when some item is not one (bools, strings,
    nested lists...: the validator then reports each)."""
    if not set(map(type, values)) <= ({int} if integer else {int, float}):
        return None
    return np.asarray(values, dtype=np.float64)


def _joint_index_hook(values: list, path: str) -> bool:
    a = _flat_numbers(values, True)
    return a is not None and (a.size == 0 or (a.min() >= 0 and a.max() <= 4095))


def _weight_hook(values: list, path: str) -> bool:
    a = _flat_numbers(values, False)
    return a is not None and (a.size == 0 or (bool(np.isfinite(a).all()) and a.min() >= 0 and a.max() <= 1e12))


def _rotation_keys_hook(keys: list, path: str) -> bool:
    # Decoded rows were checked against the schema's key type by the decoder; plain ones are walked.
    if isinstance(keys, QuaternionKeyRows):
        t = np.fromiter([k.t for k in keys], np.float64, len(keys))
        v = np.array([k.value for k in keys], dtype=np.float64)
        if not _bounded(t, v):
            raise _NotFast
        return True
    return False


def _with_strip_influences(o: dict) -> dict:
    """An object's raw form with ``strip_influence`` components for its strips when the file does
    not list them (each strip's influence then starts at 1)."""
    strips = ((o.get("data") or {}).get("animation") or {}).get("strips")
    if not strips or "strip_influence" in (o.get("component_names") or {}):
        return o
    names = [s.get("name") for s in strips if isinstance(s, dict)]
    if not all(isinstance(n, str) for n in names):
        return o
    o = dict(o)
    o["component_names"] = {**(o.get("component_names") or {}), "strip_influence": names}
    props = dict(o.get("properties") or {})
    props.setdefault("strip_influence", [1.0] * len(names))
    o["properties"] = props
    return o


def _asset_users(raw: dict) -> dict[str, tuple[str, ...]]:
    """For each asset id, the objects whose data names it (anywhere in ``data``), for messages."""
    found: dict[str, list[str]] = {}

    def visit(value: Any, oid: str) -> None:
        if isinstance(value, dict):
            ref = value.get("asset")
            if isinstance(ref, str):
                found.setdefault(ref, [])
                if oid not in found[ref]:
                    found[ref].append(oid)
            for v in value.values():
                visit(v, oid)
        elif isinstance(value, list):
            for v in value:
                if isinstance(v, (dict, list)):   # numbers name no asset (a skin's weights are long lists of them)
                    visit(v, oid)

    objects = raw.get("objects")
    if isinstance(objects, dict):
        for oid, o in objects.items():
            if isinstance(o, dict):
                visit(o.get("data"), f"objects.{oid}")
    return {k: tuple(v) for k, v in found.items()}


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
        self.warnings: list[Problem] = []  # things the user may mean (an asset outside the project's folder)
        self.columns: dict[int, dict] = {}

    def _keys_hook(self, keys: list, path: str) -> bool:
        if isinstance(keys, KeyRows):
            self.columns[id(keys)] = _row_columns(keys)
            return True
        cols = _key_columns(keys)
        if cols is None:
            return False
        self.columns[id(keys)] = cols
        return True

    def load(self, raw: Any) -> Document:
        if self.problems:
            raise ProjectError(self.problems)
        raw = self._check_format(raw)
        validator = Validator(project_schema(), array_hooks={"#/$defs/key": self._keys_hook,
                                                             "#/$defs/rotation_key": _rotation_keys_hook,
                                                             "#/$defs/joint_index": _joint_index_hook,
                                                             "#/$defs/weight": _weight_hook})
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
        users = _asset_users(raw)
        for aid, a in raw.get("assets", {}).items():
            asset = Asset(a["kind"], a["path"], a.get("settings"))
            assets[aid] = asset
            if self.base_dir is not None:
                self._check_asset_file(aid, a["path"], users.get(aid, ()))
        objects: dict[str, SceneObject] = {}
        for oid, o in raw["objects"].items():
            o = _with_strip_influences(o)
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
        from animeditor.core.actions.action import Action

        actions: dict = {}
        for aid, a in raw.get("actions", {}).items():
            stored_c = {}
            for cid, c in a.get("curves", {}).items():
                curve = self._build_curve(cid, c, f"actions.{aid}.curves.{cid}")
                if curve is not None:
                    stored_c[cid] = curve
            stored_t = {}
            for tid, t in a.get("rotation_tracks", {}).items():
                track = self._build_track(tid, t, f"actions.{aid}.rotation_tracks.{tid}")
                if track is not None:
                    stored_t[tid] = track
            try:
                actions[aid] = Action(a["name"], tuple(a["frame_range"]), stored_c, stored_t)
            except ValueError as exc:
                self.problems.append(Problem(f"actions.{aid}", "a valid action", str(exc)))
        tracks: dict[str, RotationTrack] = {}
        for tid, t in raw.get("rotation_tracks", {}).items():
            track = self._build_track(tid, t)
            if track is not None:
                tracks[tid] = track
        view = dict(raw.get("view", {}))
        time_s = view.get("time_s")
        if not (isinstance(time_s, (int, float)) and not isinstance(time_s, bool) and math.isfinite(time_s)
                and abs(time_s) <= MAX_MAGNITUDE):
            time_s = None
        preview = raw.get("preview_range")
        doc = Document.from_parts(fps=fps, frame_range=(int(start), int(end)), objects=objects, curves=curves,
                                  rotation_tracks=tracks, assets=assets, actions=actions, view=view, time_s=time_s,
                                  preview_range=None if preview is None else tuple(int(x) for x in preview))
        from animeditor.core.skeleton.skin import skeleton_problems

        from animeditor.core.actions.action import action_problems

        self.problems += [Problem(*p) for p in skeleton_problems(doc)]
        if not self.problems:   # actions name bones: only once the bones are known to be sound
            self.problems += [Problem(*p) for p in action_problems(doc)]
        if self.problems:
            return doc
        from animeditor.core.skeleton.skin import skin_of

        for oid, obj in objects.items():
            skin = skin_of(obj)
            if skin is not None and skin.weights_were_normalised:
                self.warnings.append(Problem(f"objects.{oid}.data.skin.vertex_weights",
                                             "weights summing to 1 per vertex",
                                             "weights that did not; they were normalised on load"))
        from animeditor.core.paths.follow_path import follow_path_problems

        self.problems += [Problem(*p) for p in doc.problems() + follow_path_problems(doc)]
        from animeditor.core.mesh.morph_objects import morph_problems

        self.problems += [Problem(*p) for p in morph_problems(doc)]
        from animeditor.core.texture.texture import texture_problems

        self.problems += [Problem(*p) for p in texture_problems(doc)]
        return doc

    def _check_asset_file(self, aid: str, path_text: str, users: tuple[str, ...]) -> None:
        """Where an asset's file is: a problem if it cannot be used, a warning if it is outside the project's folder."""
        where = f"assets.{aid}.path"
        used = f"; used by {', '.join(users)}" if users else ""
        shown = path_text if len(path_text) <= 120 else path_text[:117] + "..."
        try:
            given = Path(path_text)
            resolved = given if given.is_absolute() else self.base_dir / given
            info = resolved.stat()
        except FileNotFoundError:
            self.problems.append(Problem(where, "an existing file (relative to the project)", f"{shown!r} (missing{used})"))
            return
        except (OSError, ValueError) as exc:  # a name too long, a NUL byte, no permission to look
            reason = getattr(exc, "strerror", None) or str(exc)
            self.problems.append(Problem(where, "a readable file (relative to the project)", f"{shown!r} ({reason}{used})"))
            return
        if stat.S_ISDIR(info.st_mode):
            self.problems.append(Problem(where, "a file", f"{shown!r} (a folder{used})"))
            return
        if not stat.S_ISREG(info.st_mode):
            kind = "a fifo" if stat.S_ISFIFO(info.st_mode) else "a device or socket"
            self.problems.append(Problem(where, "a regular file", f"{shown!r} ({kind}{used})"))
            return
        if not os.access(resolved, os.R_OK):
            self.problems.append(Problem(where, "a readable file", f"{shown!r} (permission denied{used})"))
            return
        folder = self.base_dir.resolve()
        real = resolved.resolve()
        if given.is_absolute():
            why = "an absolute path"
        elif not real.is_relative_to(folder):
            why = "a link to a file" if Path(os.path.normpath(resolved)).is_relative_to(folder) else "a path"
            why += " outside the project's folder"
        else:
            return
        self.warnings.append(Problem(where, "a file inside the project's folder",
                                     f"{shown!r} ({why}: {real}{used}); it is read because the project names it"))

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

    def _build_curve(self, cid: str, c: dict, path: str | None = None) -> Curve | None:
        path = path or f"curves.{cid}"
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
            equal = np.flatnonzero(np.diff(sorted_t) <= TIME_EPSILON_S)
            for j in equal[:20]:
                a, b = int(order[j]), int(order[j + 1])
                if times[b] == times[a]:
                    self.problems.append(Problem(f"{path}.keys[{b}].t", f"a time different from keys[{a}].t",
                                                 f"{float(times[b])!r} again"))
                else:
                    self.problems.append(Problem(f"{path}.keys[{b}].t", f"a time at least {TIME_EPSILON_S:g} s from "
                                                 f"keys[{a}].t ({times[a]!r}; closer keys are one key to the editor)",
                                                 repr(float(times[b]))))
            if len(equal):
                return None
            if not np.all(np.diff(times) > 0):
                cols = {k: ([v[i] for i in order] if k == "key_ids" else v[order]) for k, v in cols.items()}
        period = cols["period_s"]
        for j in np.flatnonzero((period != 0) & (np.abs(period) < MIN_PERIOD_S))[:20]:
            self.problems.append(Problem(f"{path}.keys[{int(j)}].period", f"0 (the default) or a period of at least "
                                         f"{MIN_PERIOD_S:g} s", repr(float(period[j]))))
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
                                     auto_smoothing=c.get("auto_smoothing", "none"), mute=c.get("mute", False),
                                     lock=c.get("lock", False), hide=c.get("hide", False), **cols)
        except ValueError as exc:
            self.problems.append(Problem(path, "a valid curve", str(exc)))
            return None

    def _build_track(self, tid: str, t: dict, path: str | None = None) -> RotationTrack | None:
        path = path or f"rotation_tracks.{tid}"
        keys = t["keys"]
        n = len(keys)
        if isinstance(keys, QuaternionKeyRows):
            ids = [k.id for k in keys]
            times = np.fromiter([k.t for k in keys], np.float64, n)
            values = np.array([k.value for k in keys], dtype=np.float64).reshape(n, 4)
            interp = [k.interp for k in keys]
        else:
            ids = [k["id"] for k in keys]
            times = np.array([float(k["t"]) for k in keys], dtype=np.float64).reshape(n)
            values = np.array([k["value"] for k in keys], dtype=np.float64).reshape(n, 4)
            interp = [k["interp"] for k in keys]
        for i in np.flatnonzero(np.einsum("ij,ij->i", values, values) < 1e-24)[:20]:
            shown = values[i].tolist() if isinstance(keys, QuaternionKeyRows) else keys[int(i)]["value"]
            self.problems.append(Problem(f"{path}.keys[{int(i)}].value", "a non-zero quaternion (w, x, y, z)",
                                         str(shown)))
        order = np.argsort(times, kind="stable")
        for j in np.flatnonzero(np.diff(times[order]) <= TIME_EPSILON_S)[:20]:
            a, b = int(order[j]), int(order[j + 1])
            if times[a] == times[b]:
                self.problems.append(Problem(f"{path}.keys[{b}].t", "a time no other key of the track has",
                                             f"{float(times[b])!r} again"))
            else:
                self.problems.append(Problem(f"{path}.keys[{b}].t", f"a time at least {TIME_EPSILON_S:g} s from "
                                             f"keys[{a}].t ({times[a]!r}; closer keys are one key to the editor)",
                                             repr(float(times[b]))))
        if len(set(ids)) != len(ids):
            self.problems.append(Problem(f"{path}.keys", "ids unique in the track", "a repeated id"))
        if self.problems:
            return None
        code = ROTATION_INTERP_CODE
        return RotationTrack.from_arrays(t["target"], [ids[i] for i in order], times[order], values[order],
                                         np.array([code[interp[i]] for i in order], dtype=np.int8),
                                         shortest_arc=t.get("shortest_arc", True), mute=t.get("mute", False),
                                         lock=t.get("lock", False), hide=t.get("hide", False))


def loads_project(data: bytes | str, *, base_dir: str | Path | None = None, path: Path | None = None,
                  warnings: list[Problem] | None = None) -> Document:
    """Load a project from its text; asset paths are checked relative to ``base_dir``.

    Problems raise :class:`ProjectError`; warnings (an asset outside the project's folder: read, since
    the project names it, but worth a word) are appended to ``warnings`` when a list is given.
    """
    base = Path(base_dir) if base_dir is not None else None
    doc = None
    raw = fast_decode(data)
    if raw is not None:
        loader = _Loader(base)
        try:
            doc = loader.load(raw)
        except (ProjectError, _NotFast):
            doc = None  # the standard path loads it again and names every problem as it always has
    if doc is None:
        loader = _Loader(base)
        raw = parse_json(data, loader.problems)
        try:
            doc = loader.load(raw)
        except ProjectError as exc:
            raise ProjectError(exc.problems, source=str(path) if path else None) from None
    if warnings is not None:
        warnings.extend(loader.warnings)
    doc.path = path
    return doc


def load_project(path: str | Path, *, warnings: list[Problem] | None = None) -> Document:
    """Load ``path``; raise :class:`ProjectError` listing every problem (nothing half-loaded)."""
    path = Path(path)
    try:
        if not path.is_file():
            raise IsADirectoryError(21, "not a file (a folder or a device)") if path.exists() else \
                FileNotFoundError(2, "No such file or directory")
        data = path.read_bytes()
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise ProjectError([Problem("", "a readable project file", f"{reason} ({path})")],
                           source=str(path)) from None
    return loads_project(data, base_dir=path.parent, path=path.resolve(), warnings=warnings)


def check_project_report(path: str | Path) -> tuple[list[Problem], list[Problem]]:
    """``(problems, warnings)`` of the project at ``path`` (no problems when it loads)."""
    warnings: list[Problem] = []
    try:
        load_project(path, warnings=warnings)
    except ProjectError as exc:
        return exc.problems, []
    return [], warnings


def check_project(path: str | Path) -> list[Problem]:
    """Every problem of the project at ``path`` (empty when it loads)."""
    return check_project_report(path)[0]
