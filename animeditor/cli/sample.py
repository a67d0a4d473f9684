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


def _bones_entry(doc: Document) -> dict[str, dict[str, dict[str, list]]]:
    from animeditor.core.skeleton.armature import armature_of

    out = {}
    for oid, obj in doc.objects.items():
        if obj.kind == "armature":
            out[oid] = {b.name: {"location": [], "rotation_quaternion": [], "scale": [], "world_matrix": []}
                        for b in armature_of(obj).bones}
    return out


def sample_report(doc: Document, times_s: np.ndarray, *, targets=None, objects: bool = False,
                  vertices: tuple[str, ...] = ()) -> dict:
    """The report as a JSON-ready dict."""
    channels = sample_channels(doc, times_s, targets=set(targets) if targets else None)
    report: dict = {"fps": doc.fps, "times": [float(t) for t in times_s],
                    "channels": {k: v.tolist() for k, v in sorted(channels.items())}}
    if objects:
        per_object: dict[str, dict[str, list]] = {
            oid: {"location": [], "rotation_quaternion": [], "scale": [], "world_matrix": []} for oid in doc.objects}
        bones = _bones_entry(doc)
        for oid, entry in bones.items():
            per_object[oid]["bones"] = entry
    per_vertices: dict[str, list] = {oid: [] for oid in vertices}
    if objects or vertices:
        from animeditor.render.skin_build import evaluated_vertices

        for t in times_s:
            pose = evaluate(doc, float(t))
            if objects:
                for oid, op in pose.objects.items():
                    entry = per_object[oid]
                    entry["location"].append(op.location.tolist())
                    entry["rotation_quaternion"].append(op.rotation_quaternion.tolist())
                    entry["scale"].append(op.scale.tolist())
                    entry["world_matrix"].append(op.world_matrix.tolist())
                for oid, ap in pose.armatures.items():
                    entry = per_object[oid]["bones"]
                    loc, rot, scale, world = (ap.local_location.tolist(), ap.local_rotation.tolist(),
                                              ap.local_scale.tolist(), ap.world_matrix.tolist())
                    for i, name in enumerate(ap.names):
                        b = entry[name]
                        b["location"].append(loc[i])
                        b["rotation_quaternion"].append(rot[i])
                        b["scale"].append(scale[i])
                        b["world_matrix"].append(world[i])
            for oid in vertices:
                per_vertices[oid].append(evaluated_vertices(doc, pose, oid).tolist())
    if objects:
        report["objects"] = per_object
    if vertices:
        report["vertices"] = per_vertices
    return report


def write_json(report: dict, out: IO[str]) -> None:
    json.dump(report, out, indent=1, allow_nan=False)
    out.write("\n")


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
        report = sample_report(doc, times, targets=args.target, objects=args.objects, vertices=vertices)
    except (ValueError, KeyError) as exc:  # AssetError and MorphTopologyError are ValueErrors
        raise InputError(str(exc)) from None
    if args.format == "csv":
        write_csv(report, sys.stdout)
    else:
        write_json(report, sys.stdout)
    return 0
