"""The ``animeditor`` command: the editor by default, subcommands for headless work.

    animeditor [PROJECT]                 open the editor (on PROJECT)
    animeditor check PROJECT             validate; print every problem with its JSON path
    animeditor sample PROJECT ...        print evaluated channel values (and object transforms)
    animeditor export PROJECT -o OUT.glb / import IN.glb -o PROJECT.animproj / render PROJECT -o OUT
                                         glTF out and in, frames to PNGs, GIF or MP4 (cli_export.py)

Errors go to stderr as one line, without a traceback: exit code 1 for bad input (a broken project,
an unknown target), 2 for bad usage (unknown options, malformed --frames).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

SUBCOMMANDS = ("check", "sample", "export", "import", "render")


class UsageError(Exception):
    """Bad usage of the command line (exit code 2)."""


class InputError(Exception):
    """Bad input: a project that does not load, a target that does not exist (exit code 1)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, as the CLI promises
        raise UsageError(f"{self.prog}: {message} (see '{self.prog} --help')")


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


def _load(path: str):
    from animeditor.io.project_error import ProjectError
    from animeditor.io.project_load import load_project

    try:
        return load_project(path)
    except ProjectError as exc:
        first = exc.problems[0]
        more = f" (and {len(exc.problems) - 1} more problems; run 'animeditor check')" if len(exc.problems) > 1 else ""
        raise InputError(f"{path}: {first}{more}") from None


def _cmd_check(args) -> int:
    from animeditor.io.project_load import check_project

    problems = check_project(args.project)
    for p in problems:
        print(f"{args.project}: {p}")
    if problems:
        print(f"{len(problems)} problem{'s' if len(problems) != 1 else ''}", file=sys.stderr)
        return 1
    print(f"{args.project}: ok")
    return 0


def _cmd_sample(args) -> int:
    from animeditor.cli_sample import sample_report, write_csv, write_json

    doc = _load(args.project)
    if args.times is not None:
        times = _parse_times(args.times)
    else:
        times = _parse_frames(args.frames) / doc.fps
    known = {c.target for c in doc.curves.values()}
    for t in args.target or ():
        if t not in known:
            raise InputError(f"no curve targets {t!r}; the project animates: {', '.join(sorted(known)) or 'nothing'}")
    try:
        report = sample_report(doc, times, targets=args.target, objects=args.objects)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    if args.format == "csv":
        write_csv(report, sys.stdout)
    else:
        write_json(report, sys.stdout)
    return 0


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="animeditor", description="Keyframe-animation editor. Without a subcommand, opens the editor.")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)
    check = sub.add_parser("check", help="validate a project and print every problem with its JSON path")
    check.add_argument("project")
    sample = sub.add_parser("sample", help="print evaluated channel values at given times or frames")
    sample.add_argument("project")
    when = sample.add_mutually_exclusive_group(required=True)
    when.add_argument("--times", help="seconds, comma-separated: 0,0.5,1")
    when.add_argument("--frames", help="START:END[:STEP] whole frames, END included: 0:48:2")
    sample.add_argument("--target", action="append", help="only this channel (repeatable), e.g. ball/location[0]")
    sample.add_argument("--objects", action="store_true",
                        help="also print each object's location, rotation_quaternion (w,x,y,z), scale and world_matrix")
    sample.add_argument("--format", choices=("json", "csv"), default="json")
    from animeditor.cli_export import add_subparsers  # export / import / render (glTF, frames)

    add_subparsers(sub)
    return parser


def _gui_main(argv: list[str]) -> int:
    parser = _Parser(prog="animeditor", description="Open the editor (subcommands: " + ", ".join(SUBCOMMANDS) + ").")
    parser.add_argument("project", nargs="?", help="an .animproj file to open")
    args = parser.parse_args(argv)
    if args.project is not None and not Path(args.project).exists():
        raise InputError(f"{args.project}: no such file")
    try:
        from animeditor.gui.app import run_editor
    except ImportError as exc:
        raise InputError(f"the editor cannot start: {exc}") from None
    return run_editor(args.project)


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        if argv and argv[0] in SUBCOMMANDS or argv in (["-h"], ["--help"]):
            args = _build_parser().parse_args(argv)
            handler = getattr(args, "handler", None) or {"check": _cmd_check, "sample": _cmd_sample}[args.command]
            return handler(args)
        return _gui_main(argv)
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except InputError as exc:
        print(f"animeditor: error: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:
        return 1
    except KeyboardInterrupt:
        print("animeditor: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
