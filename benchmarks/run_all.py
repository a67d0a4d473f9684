"""Run every benchmark: ``python benchmarks/run_all.py [NAME ...]`` (names: document, curves, rotation,
render, editors, startup, ...). Each prints its own table of ratios against baselines measured in the
same run. GUI benchmarks start their own Xvfb when there is no display."""

from __future__ import annotations

import importlib
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main(argv: list[str]) -> int:
    sys.path.insert(0, str(HERE))
    names = argv or sorted(p.stem.removeprefix("bench_") for p in HERE.glob("bench_*.py"))
    failed = []
    for name in names:
        print(f"\n=== {name} " + "=" * (70 - len(name)), flush=True)
        start = time.perf_counter()
        try:
            code = importlib.import_module(f"bench_{name}").main()
        except Exception as exc:  # report and go on: one broken benchmark must not hide the others
            print(f"benchmark {name} failed: {type(exc).__name__}: {exc}")
            code = 1
        print(f"({time.perf_counter() - start:.1f} s)")
        if isinstance(code, int) and not isinstance(code, bool) and code:
            failed.append(name)
    if failed:
        print(f"\nfailed: {', '.join(failed)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
