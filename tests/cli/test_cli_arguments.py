"""Command-line arguments as a user types them: negative times and frames, and output folders."""

import json
import math

import pytest

from animeditor.cli import main
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.save import save_project


@pytest.fixture
def project(tmp_path):
    doc = Document(fps=10)
    doc.apply_patch({
        ("objects", "ball"): SceneObject("Ball"),
        ("curves", "x"): Curve.from_keys("ball/location[0]", [Key("a", 0.0, 0.0, interp="linear"),
                                                              Key("b", 1.0, 2.0, interp="linear")],
                                         extrapolation_before="linear"),
    })
    path = tmp_path / "p.animproj"
    save_project(doc, path)
    return path


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("spelling", [("--times", "-0.5,0,1"), ("--times=-0.5,0,1",)])
def test_negative_times_in_both_spellings(project, capsys, spelling):
    code, out, err = run(capsys, "sample", project, *spelling)
    assert code == 0, err
    data = json.loads(out)
    assert data["times"] == [-0.5, 0.0, 1.0]
    assert data["channels"]["ball/location[0]"] == pytest.approx([-1.0, 0.0, 2.0])  # linear before the keys


@pytest.mark.parametrize("spelling", [("--frames", "-10:10:10"), ("--frames=-10:10:10",), ("--frames", "-.5e1:0")])
def test_negative_frames_in_both_spellings(project, capsys, spelling):
    code, out, err = run(capsys, "sample", project, *spelling)
    if spelling[-1] == "-.5e1:0":  # not whole frames: a usage error naming the option, not argparse's confusion
        assert code == 2 and "--frames expects" in err and err.count("\n") == 1
        return
    assert code == 0, err
    assert json.loads(out)["times"] == [-1.0, 0.0, 1.0]


def test_a_value_that_is_an_option_is_not_swallowed(project, capsys):
    code, _, err = run(capsys, "sample", project, "--times", "--objects")
    assert code == 2 and "--times" in err and err.count("\n") == 1


def test_help_shows_a_negative_time(capsys):
    with pytest.raises(SystemExit):
        main(["sample", "--help"])
    out = capsys.readouterr().out
    assert "--times -0.5,0,1" in out


@pytest.mark.parametrize("command", ["export", "import", "render"])
def test_every_output_needs_its_folder_to_exist(project, tmp_path, capsys, command):
    missing = tmp_path / "no" / "such"
    source = project
    if command == "import":
        assert run(capsys, "export", project, "-o", tmp_path / "p.glb")[0] == 0
        source = tmp_path / "p.glb"
    output = {"export": missing / "x.glb", "import": missing / "x.animproj", "render": missing / "frames"}[command]
    code, _, err = run(capsys, command, source, "-o", output)
    assert code == 1 and err.count("\n") == 1
    assert f"cannot write {output}: the folder {missing} does not exist" in err
    assert not (tmp_path / "no").exists()


def test_the_help_of_every_output_says_the_rule(capsys):
    for command in ("export", "import", "render"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        assert "folder" in capsys.readouterr().out
