"""Kill a saving process at random moments, many times: the project is always the old or a new file.

    python scripts/kill_during_save.py [TRIES] [SEED]      (default 120 tries, seed 0)

A child saves a ~2.4 MB project over and over; it is SIGKILLed after a random delay, the file is
loaded (it must load whole: the old content or one of the child's), and at the end one more save
must leave no temporary file behind. The suite runs the same check with a few tries
(tests/io/test_atomic_write.py). Prints the counts; exits 1 on any failure.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from animeditor.io.project.load import load_project  # noqa: E402
from animeditor.io.project.save import save_project  # noqa: E402
from tests.io.test_atomic_write import SAVER, _big_document_json  # noqa: E402


def main(argv: list[str]) -> int:
    tries = int(argv[0]) if argv else 120
    rng = random.Random(int(argv[1]) if len(argv) > 1 else 0)
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    failures = 0
    left_behind = 0
    with tempfile.TemporaryDirectory() as folder:
        target = Path(folder) / "big.animproj"
        save_project(_big_document_json(0), target)
        for attempt in range(1, tries + 1):
            child = subprocess.Popen([sys.executable, "-c", SAVER, str(target), str(attempt)], stdout=subprocess.PIPE,
                                     env=env, text=True)
            child.stdout.readline()
            time.sleep(rng.uniform(0.0, 0.3))
            child.send_signal(signal.SIGKILL)
            child.wait()
            child.stdout.close()
            left_behind += sum(1 for p in Path(folder).iterdir() if p.name.endswith(".tmp"))
            try:
                x = load_project(target).objects["o"].properties["location"][0]
                if x not in range(0, attempt + 1):
                    raise ValueError(f"unexpected content {x}")
            except Exception as exc:  # noqa: BLE001
                failures += 1
                print(f"try {attempt}: the project does not load whole: {exc}")
        save_project(_big_document_json(-1), target)
        remaining = [p.name for p in Path(folder).iterdir() if p.name != "big.animproj"]
    print(f"{tries} kills: {failures} partial files; killed saves left a temporary file {left_behind} times; "
          f"after the next save, {len(remaining)} temporary files remain")
    return 1 if failures or remaining else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
