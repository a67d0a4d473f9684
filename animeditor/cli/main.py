"""The ``animeditor`` command: the editor by default, subcommands for headless work.

    animeditor [PROJECT]                 open the editor (on PROJECT)
    animeditor check PROJECT             validate; print every problem with its JSON path
    animeditor sample PROJECT ...        print evaluated channel values (and object transforms)
    animeditor export PROJECT -o OUT.glb / import IN.glb -o PROJECT.animproj / render PROJECT -o OUT
                                         glTF out and in, frames to PNGs, GIF or MP4 (cli/export.py)
    animeditor reduce PROJECT --error E -o OUT.animproj
                                         dense keys to the fewest Bezier keys within E (cli/reduce.py)

Errors go to stderr as one line, without a traceback: exit code 1 for bad input (a broken project,
an unknown target), 2 for bad usage (unknown options, malformed --frames).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from animeditor.cli.common import InputError, Parser, UsageError

SUBCOMMANDS = ("check", "sample", "export", "import", "render", "reduce")


def _build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="animeditor", description="Keyframe-animation editor. Without a subcommand, opens the editor.")
    sub = parser.add_subparsers(dest="command", parser_class=Parser)
    from animeditor.cli.sample import add_subparsers as add_inspection  # check / sample
    add_inspection(sub)
    from animeditor.cli.export import add_subparsers  # export / import / render (glTF, frames)

    add_subparsers(sub)
    from animeditor.cli.reduce import add_subparsers as add_reduce  # reduce (keyframe reduction)

    add_reduce(sub)
    return parser


def _gui_main(argv: list[str]) -> int:
    parser = Parser(prog="animeditor", description="Open the editor (subcommands: " + ", ".join(SUBCOMMANDS) + ").")
    parser.add_argument("project", nargs="?", help="an .animproj file to open")
    args = parser.parse_args(argv)
    if args.project is not None and not Path(args.project).exists():
        raise InputError(f"{args.project}: no such file")
    try:
        from animeditor.gui.app.launch import run_editor
    except ImportError as exc:
        raise InputError(f"the editor cannot start: {exc}") from None
    return run_editor(args.project)


# Options whose values may start with a minus sign (negative times and frames): argparse takes
# "-0.5,0,1" for an option of its own, so such a value is joined to its option ("--times=-0.5,0,1").
_SIGNED_VALUE_OPTIONS = ("--times", "--frames")
_SIGNED_VALUE = re.compile(r"-[\d.]")


def _join_signed_values(argv: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        if token == "--":
            out.extend(argv[i:])
            break
        if token in _SIGNED_VALUE_OPTIONS and i + 1 < len(argv) and _SIGNED_VALUE.match(argv[i + 1]):
            out.append(f"{token}={argv[i + 1]}")
            i += 2
            continue
        out.append(token)
        i += 1
    return out


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    from animeditor.cli.allocator import tune_allocator

    tune_allocator()
    argv = _join_signed_values(list(sys.argv[1:] if argv is None else argv))
    try:
        if argv and argv[0] in SUBCOMMANDS or argv in (["-h"], ["--help"]):
            args = _build_parser().parse_args(argv)
            handler = args.handler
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
    except Exception as exc:  # noqa: BLE001 - never a traceback for the user; the message says it is ours
        print(f"animeditor: error: unexpected {type(exc).__name__}: {exc} (a bug in animeditor: please report it "
              "with the file that caused it)", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
