"""Long fuzz run of the project loader: seeded random mutations of the bundled examples.

    python scripts/fuzz_projects.py [COUNT] [SEED]      (default 20000 mutations, seed 0)

Each mutated file must either be refused with a ProjectError or load into a document that
evaluates, samples (with --objects) and builds frames over its whole range without raising (the
rule of tests/hostile/mutations.py, which the suite runs on a bounded number of cases). Prints the
counts and every crash with its mutation; exits 1 if anything crashed.
"""

from __future__ import annotations

import collections
import random
import sys
import time
import traceback
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.hostile.mutations import example_projects, outcome, random_mutation  # noqa: E402


def main(argv: list[str]) -> int:
    count = int(argv[0]) if argv else 20000
    seed = int(argv[1]) if len(argv) > 1 else 0
    projects = example_projects()
    names = sorted(projects)
    rng = random.Random(seed)
    kinds: collections.Counter = collections.Counter()
    crashes = []
    start = time.perf_counter()
    for i in range(count):
        name = names[i % len(names)]
        label, text = random_mutation(projects[name], rng)
        try:
            kinds[outcome(text).kind] += 1
        except Exception as exc:  # noqa: BLE001 - counting crashes is the point
            kinds["crash"] += 1
            where = traceback.extract_tb(exc.__traceback__)[-1]
            crashes.append(f"{name}: {label}: {type(exc).__name__}: {str(exc)[:160]} ({where.filename}:{where.lineno})")
        if (i + 1) % 1000 == 0:
            print(f"{i + 1} files: {dict(kinds)} ({time.perf_counter() - start:.0f} s)", file=sys.stderr, flush=True)
    print(f"{count} mutated files (seed {seed}): {kinds['error']} refused with a ProjectError, "
          f"{kinds['loaded']} loaded and evaluated, {kinds['crash']} crashes, {time.perf_counter() - start:.0f} s")
    for line in crashes[:200]:
        print("  " + line)
    return 1 if crashes else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
