"""``animeditor reduce``: the report, the written project, the --error / --target rules and errors."""

import json

import numpy as np
import pytest

from animeditor.cli import main
from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project

FPS = 30.0


@pytest.fixture
def dense(tmp_path):
    n = 300
    t = np.arange(n) / FPS
    rng = np.random.default_rng(0)
    doc = Document(fps=FPS, frame_start=0, frame_end=n - 1)
    patch = {("objects", "ball"): SceneObject("Ball"),
             ("objects", "top"): SceneObject("Top", rotation_mode="quaternion")}
    ids = [f"k{i}" for i in range(n)]
    for axis in range(3):
        v = np.sin(t * (1 + axis)) + 0.001 * rng.normal(size=n)
        patch[("curves", f"loc{axis}")] = Curve.from_arrays(f"ball/location[{axis}]", key_ids=ids, times=t, values=v)
    patch[("curves", "rz")] = Curve.from_arrays("ball/rotation_euler[2]", key_ids=ids, times=t, values=np.sin(t))
    angle = np.sin(t)
    q = np.stack([np.cos(angle / 2), 0 * t, np.sin(angle / 2), 0 * t], axis=1)
    patch[("rotation_tracks", "spin")] = RotationTrack.from_arrays("top/rotation_quaternion", ids, t, q,
                                                                   np.ones(n, dtype=np.int8))
    doc.apply_patch(patch)
    path = tmp_path / "dense.animproj"
    save_project(doc, path)
    return path


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_reduce_writes_a_project_within_the_error_and_reports(dense, tmp_path, capsys):
    out_path = tmp_path / "out.animproj"
    code, out, err = run(capsys, "reduce", dense, "--error", "0.01", "--angle", "0.5", "-o", out_path)
    assert code == 0, err
    assert "4 curves: 1200 keys ->" in out and "1 rotation track: 300 keys ->" in out and "largest error" in out
    before, after = load_project(dense), load_project(out_path)
    grid = np.arange(2 * 299 + 1) / (2 * FPS)
    for cid, curve in before.curves.items():
        new = after.curves[cid]
        assert len(new) < len(curve) / 3
        limit = np.radians(0.01) if "rotation_euler" in curve.target else 0.01
        assert np.abs(new.sample(grid, FPS) - curve.sample(grid, FPS)).max() <= limit * (1 + 1e-9)
    assert len(after.rotation_tracks["spin"]) < 100


def test_percent_errors_and_targets(dense, tmp_path, capsys):
    out_path = tmp_path / "out.animproj"
    code, out, err = run(capsys, "reduce", dense, "--error", "0.1%", "--target", "ball/location[0]",
                         "--target", "top", "--angle", "0.2", "-o", out_path)
    assert code == 0, err
    before, after = load_project(dense), load_project(out_path)
    assert len(after.curves["loc0"]) < 300 and len(after.curves["loc1"]) == 300
    assert len(after.rotation_tracks["spin"]) < 300
    assert "1 curve:" in out and "angle 0.2°" in out


@pytest.mark.parametrize("argv, code, message", [
    (["--error", "abc"], 2, "--error expects a number"),
    (["--error", "-1"], 2, "--error must be a finite number"),
    (["--error", "0.1", "--angle", "x"], 2, "--angle expects degrees"),
    (["--error", "0.1", "--target", "nobody/location[0]"], 1, "--target 'nobody/location[0]': no channel"),
    (["--error", "0.1", "-o", "out.txt"], 2, "-o expects an .animproj file"),
    (["--error", "0.1", "-o", "/no/such/folder/out.animproj"], 1, "does not exist"),
])
def test_bad_arguments_are_one_line_errors(dense, tmp_path, capsys, argv, code, message, monkeypatch):
    monkeypatch.chdir(tmp_path)
    if "-o" not in argv:
        argv = argv + ["-o", str(tmp_path / "o.animproj")]
    got, out, err = run(capsys, "reduce", dense, *argv)
    assert got == code and message in err and len(err.strip().splitlines()) == 1, err


def test_a_broken_project_is_an_input_error(tmp_path, capsys):
    bad = tmp_path / "bad.animproj"
    bad.write_text(json.dumps({"format": "animeditor"}))
    code, out, err = run(capsys, "reduce", bad, "--error", "0.1", "-o", tmp_path / "o.animproj")
    assert code == 1 and str(bad) in err
