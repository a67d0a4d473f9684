"""Saving as a user meets it: a failed save says which file and why; a killed save leaves nothing behind."""

import errno
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from animeditor.io import atomic_write
from animeditor.io.atomic_write import WriteError, remove_stale_temporaries, write_atomic
from animeditor.io.project.load import load_project

ROOT = Path(__file__).resolve().parents[2]


def test_a_missing_folder_is_named_in_a_sentence(tmp_path):
    target = tmp_path / "gone" / "y.animproj"
    with pytest.raises(WriteError) as info:
        write_atomic(target, b"{}", verb="save")
    assert str(info.value) == f"cannot save {target}: the folder {target.parent} does not exist"
    assert isinstance(info.value, OSError) and ".tmp" not in str(info.value)


@pytest.mark.parametrize("code, words", [(errno.EACCES, "permission denied"), (errno.EROFS, "read-only"),
                                         (errno.ENOSPC, "no space is left on the disk")])
def test_each_failure_says_why_and_leaves_no_temporary(tmp_path, monkeypatch, code, words):
    target = tmp_path / "a.animproj"
    target.write_bytes(b"old")

    def fail(fd):
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(atomic_write.os, "fsync", fail)
    with pytest.raises(WriteError) as info:
        write_atomic(target, b"new", verb="save")
    assert str(info.value).startswith(f"cannot save {target}: ") and words in str(info.value)
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.animproj"]


def test_a_folder_as_the_destination_is_refused(tmp_path):
    with pytest.raises(WriteError, match="it is a folder"):
        write_atomic(tmp_path, b"x")


def test_the_next_save_removes_temporaries_of_dead_writers_only(tmp_path):
    target = tmp_path / "a.animproj"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    dead_pid = int(dead.stdout)
    stale_new = tmp_path / f".a.animproj.{dead_pid}.k2j3h4.tmp"
    stale_old = tmp_path / ".a.animproj.x8sd9f0a.tmp"  # an older version's name: no pid
    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        live = tmp_path / f".a.animproj.{sleeper.pid}.abcdef.tmp"
        other = tmp_path / f".b.animproj.{dead_pid}.abcdef.tmp"  # another file's: not ours to remove
        for p in (stale_new, stale_old, live, other):
            p.write_bytes(b"partial")
        write_atomic(target, b"new")
        assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["a.animproj", live.name, other.name])
    finally:
        sleeper.kill()
        sleeper.wait()
    assert remove_stale_temporaries(target) == [live]


SAVER = r"""
import sys
from animeditor.io.project.save import save_project
from tests.io.test_atomic_write import _big_document_json

path, n = sys.argv[1], int(sys.argv[2])
doc = _big_document_json(n)
print("ready", flush=True)
while True:
    save_project(doc, path)
"""


def _big_document_json(n):
    """Three curves of 3,000 keys (about 1.5 MB saved), tagged by ``n`` in the object's x."""
    from animeditor.core.curves.curve import Curve, Key
    from animeditor.core.document import Document
    from animeditor.core.scene_object import SceneObject
    doc = Document(fps=24)
    doc.apply_patch({("objects", "o"): SceneObject("O", properties={"location": (float(n), 0.0, 0.0)}),
                     **{("curves", f"c{c}"): Curve.from_keys(f"o/location[{c}]", [Key(f"k{i}", i / 24, float(n + i),
                                                                                          interp="linear")
                                                                                      for i in range(3000)])
                        for c in range(3)}})
    return doc


@pytest.mark.slow
def test_kill_during_save_leaves_the_old_or_the_new_file_and_the_next_save_cleans_up(tmp_path):
    from animeditor.io.project.save import save_project

    target = tmp_path / "big.animproj"
    save_project(_big_document_json(0), target)
    rng = random.Random(7)
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    for attempt in range(6):
        child = subprocess.Popen([sys.executable, "-c", SAVER, str(target), str(attempt + 1)], stdout=subprocess.PIPE,
                                 env=env, text=True)
        assert child.stdout.readline().strip() == "ready"
        time.sleep(rng.uniform(0.0, 0.3))
        child.send_signal(signal.SIGKILL)
        child.wait()
        child.stdout.close()
        doc = load_project(target)  # whole: the old or a new file, never a partial one
        assert doc.objects["o"].properties["location"][0] in (0.0, *range(1, attempt + 2))
    save_project(_big_document_json(99), target)
    assert [p.name for p in tmp_path.iterdir()] == ["big.animproj"]
    assert json.loads(target.read_text())["objects"]["o"]["properties"]["location"][0] == 99
