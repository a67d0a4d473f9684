"""The headless CLI: a public contract (commands, options, JSON shape, exit codes)."""

import csv
import io
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from animeditor.cli import main
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.save import save_project


@pytest.fixture
def project(tmp_path):
    doc = Document(fps=24)
    doc.apply_patch({
        ("objects", "ball"): SceneObject("Ball", properties={"location": (0, 1, 0)}),
        ("curves", "x"): Curve.from_keys("ball/location[0]", [Key("a", 0.0, 0.0, interp="linear"),
                                                              Key("b", 2.0, 4.0, interp="linear")]),
        ("curves", "rz"): Curve.from_keys("ball/rotation_euler[2]", [Key("a", 0.0, 0.0, interp="linear"),
                                                                     Key("b", 1.0, math.pi, interp="linear")]),
    })
    path = tmp_path / "p.animproj"
    save_project(doc, path)
    return path


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_sample_times_json_shape(project, capsys):
    code, out, err = run(capsys, "sample", str(project), "--times", "0,0.5,1")
    assert code == 0, err
    data = json.loads(out)
    assert data["fps"] == 24 and data["times"] == [0, 0.5, 1]
    assert data["channels"]["ball/location[0]"] == [0.0, 1.0, 2.0]
    assert set(data["channels"]) == {"ball/location[0]", "ball/rotation_euler[2]"}


def test_sample_frames_inclusive_with_step_and_target_filter(project, capsys):
    code, out, _ = run(capsys, "sample", str(project), "--frames", "0:48:12", "--target", "ball/location[0]")
    data = json.loads(out)
    assert data["times"] == [0, 0.5, 1.0, 1.5, 2.0]
    assert list(data["channels"]) == ["ball/location[0]"]


def test_sample_objects_gives_transforms(project, capsys):
    code, out, _ = run(capsys, "sample", str(project), "--times", "1", "--objects")
    ball = json.loads(out)["objects"]["ball"]
    np.testing.assert_allclose(ball["location"][0], [2, 1, 0])
    np.testing.assert_allclose(ball["rotation_quaternion"][0], [0, 0, 0, 1], atol=1e-12)  # 180° about Z
    m = np.array(ball["world_matrix"][0])
    np.testing.assert_allclose(m @ [1, 0, 0, 1], [1, 1, 0, 1], atol=1e-12)


def test_sample_csv(project, capsys):
    code, out, _ = run(capsys, "sample", str(project), "--times", "0,1", "--format", "csv")
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0] == ["time_s", "ball/location[0]", "ball/rotation_euler[2]"]
    assert [float(x) for x in rows[2][:2]] == [1.0, 2.0]


def test_check_ok_and_problems(project, tmp_path, capsys):
    assert run(capsys, "check", str(project))[0] == 0
    bad = tmp_path / "bad.animproj"
    raw = json.loads(project.read_text())
    raw["curves"]["x"]["keys"][1]["t"] = "later"
    raw["curves"]["rz"]["target"] = "nobody/location[0]"
    bad.write_text(json.dumps(raw))
    code, out, err = run(capsys, "check", str(bad))
    assert code == 1
    assert "curves.x.keys[1].t: expected a finite number" in out and "curves.rz.target" in out


@pytest.mark.parametrize("argv, code, message", [
    (["sample", "{p}", "--frames", "a:b"], 2, "START:END"),
    (["sample", "{p}"], 2, "one of the arguments --times --frames is required"),
    (["sample", "{p}", "--times", "0", "--frames", "0:1"], 2, "not allowed with"),
    (["sample", "{p}", "--times", "0", "--target", "ball/scale[9]"], 1, "no curve targets"),
    (["sample", "{p}.missing", "--times", "0"], 1, "readable project file"),
    (["check"], 2, "required"),
    (["bogus-flag-only", "--what"], 2, "unrecognized arguments"),
])
def test_errors_are_one_line_with_the_right_exit_code(project, capsys, argv, code, message):
    got, out, err = run(capsys, *[a.format(p=project) for a in argv])
    assert got == code
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_module_entry_point_runs(project):
    result = subprocess.run([sys.executable, "-m", "animeditor", "sample", str(project), "--times", "0"],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and json.loads(result.stdout)["times"] == [0]
