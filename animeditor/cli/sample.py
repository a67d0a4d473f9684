"""``animeditor check`` and ``animeditor sample``: problems of a project; evaluated channel values and object transforms as JSON or CSV.

JSON: ``{"fps": 24, "times": [...], "channels": {"<target>": [v0, v1, ...]}}`` and, with
``--objects``, ``"objects": {"<id>": {"location": [[x, y, z], ...], "rotation_quaternion":
[[w, x, y, z], ...], "scale": [...], "world_matrix": [4x4 row-major lists, column-vector convention]}}``,
one entry per time; an armature's entry also has ``"bones": {"<bone name>": {"location": [...],
"rotation_quaternion": [...], "scale": [...], "world_matrix": [...]}}``, where location, rotation and
scale are the bone's local transform relative to its parent (rest ∘ pose: a glTF joint node's TRS) and
world_matrix its scene-space matrix. ``--action NAME`` samples one action alone (its channels as the
project's only animation, no clip layers). With ``--vertices OBJ_ID`` (repeatable): ``"vertices": {"<id>":
[per time: [[x, y, z], ...]]}``, the object's vertex positions in scene space after morphing and skinning.
"""

from __future__ import annotations

import csv
import json
import sys
from typing import IO

import numpy as np

from animeditor.cli.common import InputError, UsageError, load_or_fail
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate, sample_channels


def sample_report(doc: Document, times_s: np.ndarray, *, targets=None, objects: bool = False,
                  vertices: tuple[str, ...] = (), as_arrays: bool = False) -> dict:
    """The report as a JSON-ready dict (numbers in lists), or with ``as_arrays`` its numbers in
    numpy arrays of the same nesting (what :func:`write_json` writes fastest; the same JSON).

    Objects and bones are evaluated for all times at once (``core.evaluate_range``); vertices
    need each time's whole pose and are evaluated time by time."""
    times_s = np.asarray(times_s, dtype=np.float64).reshape(-1)
    out = (lambda a: a) if as_arrays else (lambda a: a.tolist())
    poses = None
    if objects:
        from animeditor.core.evaluate_range import evaluate_range

        poses = evaluate_range(doc, times_s)
    channels = sample_channels(doc, times_s, targets=set(targets) if targets else None,
                               values=None if poses is None else poses.curve_values)
    report: dict = {"fps": doc.fps, "times": out(times_s),
                    "channels": {k: out(v) for k, v in sorted(channels.items())}}
    if poses is not None:
        index = {oid: i for i, oid in enumerate(poses.object_ids)}
        per_object: dict[str, dict] = {}
        for oid in doc.objects:
            i = index[oid]
            entry = per_object[oid] = {"location": out(poses.location[:, i]),
                                       "rotation_quaternion": out(poses.rotation_quaternion[:, i]),
                                       "scale": out(poses.scale[:, i]), "world_matrix": out(poses.world_matrix[:, i])}
            bones = poses.armatures.get(oid)
            if bones is not None:
                at = {name: b for b, name in enumerate(bones.names)}
                entry["bones"] = {name: {"location": out(bones.local_location[:, at[name]]),
                                         "rotation_quaternion": out(bones.local_rotation[:, at[name]]),
                                         "scale": out(bones.local_scale[:, at[name]]),
                                         "world_matrix": out(bones.world_matrix[:, at[name]])}
                                  for name in _bone_names(doc, oid)}
        report["objects"] = per_object
    if vertices:
        from animeditor.render.skin_build import evaluated_vertices

        per_vertices: dict[str, list] = {oid: [] for oid in vertices}
        for t in times_s:
            pose = evaluate(doc, float(t))
            for oid in vertices:
                per_vertices[oid].append(evaluated_vertices(doc, pose, oid).tolist())
        report["vertices"] = per_vertices
    return report


def _bone_names(doc: Document, oid: str) -> list[str]:
    """An armature's bones in the order of its data (how the report lists them)."""
    from animeditor.core.skeleton.armature import armature_of

    return [b.name for b in armature_of(doc.objects[oid]).bones]


def write_json(report: dict, out: IO[str]) -> None:
    """``json.dump(report, out, indent=1, allow_nan=False)`` and a newline, the same bytes, with
    numpy arrays in the report written as the nested lists they hold: their numbers formatted by
    one ``repr`` of the whole array's list (C code), not one Python call per number."""
    _write_value(report, 0, out)
    out.write("\n")


def _write_value(value, level: int, out: IO[str]) -> None:
    if isinstance(value, np.ndarray):
        out.write(_array_json(value, level))
    elif isinstance(value, dict):
        if not value:
            out.write("{}")
            return
        inner = "\n" + " " * (level + 1)
        out.write("{")
        first = True
        for key, item in value.items():
            out.write(("" if first else ",") + inner + json.dumps(key) + ": ")
            first = False
            _write_value(item, level + 1, out)
        out.write("\n" + " " * level + "}")
    elif isinstance(value, (list, tuple)) and value and all(type(v) is float for v in value):
        out.write(_array_json(np.array(value, dtype=np.float64), level))
    elif isinstance(value, (list, tuple)):
        if not value:
            out.write("[]")
            return
        inner = "\n" + " " * (level + 1)
        out.write("[")
        for i, item in enumerate(value):
            out.write(("," if i else "") + inner)
            _write_value(item, level + 1, out)
        out.write("\n" + " " * level + "]")
    else:
        out.write(json.dumps(value, allow_nan=False))


def _array_json(array: np.ndarray, level: int) -> str:
    """A float array as ``json.dumps(array.tolist(), indent=1)`` writes it at nesting ``level``."""
    a = np.asarray(array, dtype=np.float64)
    if a.ndim == 0:
        return json.dumps(float(a), allow_nan=False)
    if not np.all(np.isfinite(a)):
        raise ValueError("Out of range float values are not JSON compliant")
    # repr of a list of floats is float.__repr__ of each (what json writes), joined by ", ".
    parts = repr(a.ravel().tolist())[1:-1].split(", ") if a.size else []
    outer = 1
    for axis in range(a.ndim - 1, -1, -1):
        dim = a.shape[axis]
        outer = int(np.prod(a.shape[:axis], dtype=np.int64))
        if dim == 0:
            parts = ["[]"] * outer
            continue
        pad = " " * (level + axis + 1)
        sep, head, tail = ",\n" + pad, "[\n" + pad, "\n" + " " * (level + axis) + "]"
        if dim == 1:
            parts = [head + p + tail for p in parts]
        else:
            parts = [head + sep.join(parts[i:i + dim]) + tail for i in range(0, len(parts), dim)]
    return parts[0]


def write_csv(report: dict, out: IO[str]) -> None:
    """One row per time: ``time_s``, each channel, then (with objects) ``<id>.location[0]`` ... columns."""
    columns: list[tuple[str, list]] = [(name, values) for name, values in report["channels"].items()]
    for oid, entry in report.get("objects", {}).items():
        owners = [(oid, entry)] + [(f"{oid}/bones[{name}]", b) for name, b in entry.get("bones", {}).items()]
        for owner, values in owners:
            for field in ("location", "rotation_quaternion", "scale"):
                rows = values[field]
                for i in range(len(rows[0]) if rows else 0):
                    columns.append((f"{owner}.{field}[{i}]", [r[i] for r in rows]))
    for oid, per_time in report.get("vertices", {}).items():
        for v in range(len(per_time[0]) if per_time else 0):
            for i, axis in enumerate("xyz"):
                columns.append((f"{oid}.vertices[{v}].{axis}", [frame[v][i] for frame in per_time]))
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["time_s"] + [name for name, _ in columns])
    for j, t in enumerate(report["times"]):
        writer.writerow([repr(t)] + [repr(values[j]) for _, values in columns])


def _as_lists(value):
    """The report with its arrays as lists (what :func:`write_csv` reads)."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, dict):
        return {k: _as_lists(v) for k, v in value.items()}
    return value


def add_subparsers(sub) -> None:
    """Add ``check`` and ``sample`` to the ``animeditor`` parser's subparsers."""
    check = sub.add_parser("check", help="validate a project and print every problem with its JSON path")
    check.add_argument("project")
    check.set_defaults(handler=cmd_check)
    sample = sub.add_parser("sample", help="print evaluated channel values at given times or frames",
                            epilog="examples: animeditor sample ball.animproj --times -0.5,0,1 --objects; "
                                   "animeditor sample ball.animproj --frames -10:48:2 --format csv "
                                   "(negative times and frames are before the scene's first frame)")
    sample.add_argument("project")
    when = sample.add_mutually_exclusive_group(required=True)
    when.add_argument("--times", help="seconds, comma-separated: 0,0.5,1 or -0.5,0,1")
    when.add_argument("--frames", help="START:END[:STEP] whole frames, END included: 0:48:2 or -10:10")
    sample.add_argument("--target", action="append", help="only this channel (repeatable), e.g. ball/location[0]")
    sample.add_argument("--objects", action="store_true",
                        help="also print each object's location, rotation_quaternion (w,x,y,z), scale and world_matrix")
    sample.add_argument("--action", metavar="NAME",
                        help="sample this action alone (by name or id), as if it were the project's only animation "
                             "(without it, the clip layers and active actions play as in the editor)")
    sample.add_argument("--vertices", action="append", metavar="OBJ_ID",
                        help="also print this mesh object's vertex positions in scene space after morphing and "
                             "skinning (repeatable)")
    sample.add_argument("--format", choices=("json", "csv"), default="json")
    sample.set_defaults(handler=cmd_sample)


def _parse_times(text: str) -> np.ndarray:
    try:
        values = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise UsageError(f"--times expects seconds separated by commas like 0,0.5,1; got {text!r}") from None
    if not values or not np.all(np.isfinite(values)):
        raise UsageError(f"--times expects finite seconds separated by commas; got {text!r}")
    return np.array(values)


def _parse_frames(text: str) -> np.ndarray:
    parts = text.split(":")
    try:
        if len(parts) not in (2, 3):
            raise ValueError
        start, end = int(parts[0]), int(parts[1])
        step = int(parts[2]) if len(parts) == 3 else 1
    except ValueError:
        raise UsageError(f"--frames expects START:END[:STEP] in whole frames like 0:48:2; got {text!r}") from None
    if step <= 0 or end < start:
        raise UsageError(f"--frames expects END ≥ START and STEP > 0; got {text!r}")
    return np.arange(start, end + 1, step, dtype=np.float64)


def cmd_check(args) -> int:
    from animeditor.io.project.errors import ProjectError
    from animeditor.io.project.load import load_project
    from animeditor.render.build import check_assets

    warnings: list = []
    try:
        doc = load_project(args.project, warnings=warnings)
    except ProjectError as exc:   # what check_project_report gives: the problems, no warnings
        problems, warnings = list(exc.problems), []
    else:
        # Every mesh and image the project uses, read as the renderer reads them.
        problems, asset_warnings = (list(x) for x in check_assets(doc))
        warnings = list(warnings) + asset_warnings
    for p in problems:
        print(f"{args.project}: {p}")
    for w in warnings:
        print(f"{args.project}: warning: {w}")
    if problems:
        print(f"{len(problems)} problem{'s' if len(problems) != 1 else ''}", file=sys.stderr)
        return 1
    print(f"{args.project}: ok")
    return 0


def cmd_sample(args) -> int:
    doc = load_or_fail(args.project)
    if args.times is not None:
        times = _parse_times(args.times)
    else:
        times = _parse_frames(args.frames) / doc.fps
    if args.action is not None:
        from animeditor.core.actions.action import action_by_name
        from animeditor.core.actions.solo import solo_document

        aid = action_by_name(doc, args.action)
        if aid is None:
            names = ", ".join(repr(a.name) for a in doc.actions.values()) or "none"
            raise InputError(f"--action {args.action!r}: no such action; the project has: {names}")
        doc = solo_document(doc, aid)
    known = {c.target for c in doc.curves.values()}
    for t in args.target or ():
        if t not in known:
            raise InputError(f"no curve targets {t!r}; the project animates: {', '.join(sorted(known)) or 'nothing'}")
    vertices = tuple(dict.fromkeys(args.vertices or ()))
    for oid in vertices:
        if oid not in doc.objects:
            raise InputError(f"--vertices {oid!r}: no such object; the project has: {', '.join(sorted(doc.objects)) or 'none'}")
    try:
        report = sample_report(doc, times, targets=args.target, objects=args.objects, vertices=vertices,
                               as_arrays=True)
    except (ValueError, KeyError) as exc:  # AssetError and MorphTopologyError are ValueErrors
        raise InputError(str(exc)) from None
    if args.format == "csv":
        write_csv(_as_lists(report), sys.stdout)
    else:
        write_json(report, sys.stdout)
    return 0
