"""``animeditor reduce``: a project's dense keys thinned to the fewest Bezier keys within an error.

    animeditor reduce PROJECT --error E [--angle DEG] [--target T ...] -o OUT.animproj

``--error`` is in each curve's units (degrees for Euler rotation curves), or ``P%`` of each curve's
range of values; ``--angle`` is the angle in degrees quaternion rotation tracks may stray (default:
``--error`` when that is absolute; with a ``P%`` error tracks are reduced only when ``--angle`` is
given). ``--target`` (repeatable) picks channels: a target path (``ball/location[0]``,
``rig/bones[arm]/rotation_quaternion``), or what owns them (``ball``, ``rig/bones[arm]``: all its
channels); without it every channel is reduced. The report (keys before and after, the largest
error measured on the result) goes to stdout; errors are one line on stderr (exit 1 bad input,
2 bad usage).
"""

from __future__ import annotations

import math
from pathlib import Path

from animeditor.cli.common import InputError, UsageError, load_or_fail


def add_subparsers(sub) -> None:
    """Add ``reduce`` to the ``animeditor`` parser's subparsers."""
    reduce = sub.add_parser("reduce", help="reduce dense keys (motion capture) to the fewest Bezier keys within an error",
                            epilog="examples: animeditor reduce walk.animproj --error 0.1% -o walk_reduced.animproj; "
                                   "animeditor reduce walk.animproj --error 0.5 --target rig/bones[arm] -o out.animproj")
    reduce.add_argument("project")
    reduce.add_argument("--error", required=True,
                        help="largest error allowed at every frame and half-frame: value units (degrees for Euler "
                             "rotations), or P%% of each curve's range (e.g. 0.1%%)")
    reduce.add_argument("--angle", help="degrees quaternion rotation tracks may stray (default: --error when absolute)")
    reduce.add_argument("--target", action="append",
                        help="only this channel (a target path) or this owner's channels (an object id or "
                             "OBJ/bones[BONE]); repeatable")
    reduce.add_argument("-o", "--output", required=True, help="the reduced project, OUT.animproj (in a folder that exists)")
    reduce.set_defaults(handler=cmd_reduce)


def parse_error(text: str) -> tuple[float, bool]:
    """(value, relative) from ``--error``: ``0.01`` or ``0.1%``."""
    raw = text.strip()
    relative = raw.endswith("%")
    try:
        value = float(raw[:-1] if relative else raw)
    except ValueError:
        raise UsageError(f"--error expects a number like 0.01 or a percentage like 0.1%; got {text!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise UsageError(f"--error must be a finite number >= 0; got {text!r}")
    return (value / 100.0, True) if relative else (value, False)


def _parse_angle(text: str | None) -> float | None:
    if text is None:
        return None
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"--angle expects degrees like 0.5; got {text!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise UsageError(f"--angle must be a finite number of degrees >= 0; got {text!r}")
    return value


def select_channels(doc, targets) -> tuple[list[str] | None, list[str] | None]:
    """Curve and track ids the ``--target`` options pick (None, None: every channel)."""
    if not targets:
        return None, None
    from animeditor.core.target import parse_target

    def owner(path: str) -> str | None:
        try:
            return parse_target(path).owner
        except ValueError:
            return None

    curves, tracks = [], []
    for t in targets:
        found_c = [cid for cid, c in doc.curves.items() if c.target == t or owner(c.target) == t]
        found_t = [tid for tid, tr in doc.rotation_tracks.items() if tr.target == t or owner(tr.target) == t]
        if not found_c and not found_t:
            known = sorted({c.target for c in doc.curves.values()} | {tr.target for tr in doc.rotation_tracks.values()})
            shown = ", ".join(known[:12]) + (f" (and {len(known) - 12} more)" if len(known) > 12 else "")
            raise InputError(f"--target {t!r}: no channel targets it or belongs to it; the project animates: "
                             f"{shown or 'nothing'}")
        curves += found_c
        tracks += found_t
    return list(dict.fromkeys(curves)), list(dict.fromkeys(tracks))


def cmd_reduce(args) -> int:
    from animeditor.core.mocap.edits import reduce_patch
    from animeditor.io.project.save import save_project

    error, relative = parse_error(args.error)
    angle = _parse_angle(args.angle)
    if Path(args.output).suffix.lower() != ".animproj":
        raise UsageError(f"animeditor reduce: -o expects an .animproj file; got {args.output!r}")
    folder = Path(args.output).expanduser().absolute().parent
    if not folder.is_dir():
        raise InputError(f"cannot write {args.output}: the folder {folder} does not exist")
    doc = load_or_fail(args.project)
    curve_ids, track_ids = select_channels(doc, args.target)
    try:
        patch, report = reduce_patch(doc, error, angle_deg=angle, relative=relative,
                                     curve_ids=curve_ids, track_ids=track_ids)
    except (ValueError, KeyError) as exc:
        raise InputError(f"{args.project}: {exc}") from None
    doc.apply_patch(patch)
    try:
        save_project(doc, args.output)
    except OSError as exc:
        raise InputError(f"{args.output}: cannot write ({exc.strerror or exc})") from None
    unit = f"{error:.6g} of each curve's range" if relative else f"{error:g}"
    print(f"reduced at error {unit}{f', angle {angle:g}°' if angle is not None else ''}: {report.describe()}")
    print(f"wrote {args.output}")
    return 0
