"""What every ``animeditor`` subcommand shares: its two error kinds, the parser class, loading a project.

Errors go to stderr as one line, without a traceback: :class:`InputError` is exit code 1 (bad input:
a broken project, an unknown target), :class:`UsageError` exit code 2 (bad usage).
"""

from __future__ import annotations

import argparse
import sys


class UsageError(Exception):
    """Bad usage of the command line (exit code 2)."""


class InputError(Exception):
    """Bad input: a project that does not load, a target that does not exist (exit code 1)."""


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, as the CLI promises
        raise UsageError(f"{self.prog}: {message} (see '{self.prog} --help')")


def load_or_fail(path: str):
    from animeditor.io.project.errors import ProjectError
    from animeditor.io.project.load import load_project

    warnings: list = []
    try:
        document = load_project(path, warnings=warnings)
    except ProjectError as exc:
        first = exc.problems[0]
        more = f" (and {len(exc.problems) - 1} more problems; run 'animeditor check')" if len(exc.problems) > 1 else ""
        raise InputError(f"{path}: {first}{more}") from None
    for w in warnings:
        print(f"animeditor: warning: {path}: {w}", file=sys.stderr)
    return document


