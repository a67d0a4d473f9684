"""``animeditor export``, ``import`` and ``render``: outputs, exit codes (1 bad input, 2 bad usage),
one-line errors, and Ctrl-C during a render keeping the frames written so far."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from animeditor.cli import main
from animeditor.io.gltf.read import read_gltf
from animeditor.io.project.load import load_project

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
DEMO = EXAMPLES / "gltf_demo.animproj"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_export_writes_glb_and_gltf_and_prints_the_report(capsys, tmp_path):
    code, out, err = run(capsys, "export", DEMO, "-o", tmp_path / "demo.glb")
    assert code == 0 and err == ""
    assert out.startswith(f"{tmp_path / 'demo.glb'}: ") and "approximation: " in out
    gltf, _ = read_gltf(tmp_path / "demo.glb")
    assert len(gltf["nodes"]) == len(load_project(DEMO).objects)
    code, out, _ = run(capsys, "export", DEMO, "-o", tmp_path / "demo.gltf")
    assert code == 0 and (tmp_path / "demo.gltf").read_text().startswith("{")


def test_export_errors(capsys, tmp_path):
    code, out, err = run(capsys, "export", DEMO, "-o", tmp_path / "demo.fbx")
    assert code == 2 and out == "" and err.count("\n") == 1 and "expects a .glb or .gltf file" in err
    broken = tmp_path / "broken.animproj"
    broken.write_text("{")
    code, _, err = run(capsys, "export", broken, "-o", tmp_path / "x.glb")
    assert code == 1 and err.count("\n") == 1 and err.startswith("animeditor: error: ")
    code, _, err = run(capsys, "export", DEMO)
    assert code == 2 and "-o" in err


def test_import_makes_a_project_that_checks_clean(capsys, tmp_path):
    run(capsys, "export", DEMO, "-o", tmp_path / "demo.glb")
    (tmp_path / "p").mkdir()
    code, out, err = run(capsys, "import", tmp_path / "demo.glb", "-o", tmp_path / "p" / "demo.animproj")
    assert code == 0, err
    assert "objects" in out
    code, out, _ = run(capsys, "check", tmp_path / "p" / "demo.animproj")
    assert code == 0 and out.strip().endswith(": ok")


def test_import_errors(capsys, tmp_path):
    code, _, err = run(capsys, "import", tmp_path / "missing.glb", "-o", tmp_path / "x.animproj")
    assert code == 1 and "no such file" in err and err.count("\n") == 1
    junk = tmp_path / "junk.glb"
    junk.write_bytes(b"glTF" + b"\x07\x00\x00\x00" + b"\x00" * 12)
    code, _, err = run(capsys, "import", junk, "-o", tmp_path / "x.animproj")
    assert code == 1 and "expected GLB version 2" in err and err.count("\n") == 1
    code, _, err = run(capsys, "import", junk, "-o", tmp_path / "x.json")
    assert code == 2 and "expects a .animproj" in err


def test_render_usage_errors(capsys, tmp_path):
    for args, message in ((["--size", "wide"], "--size expects WIDTHxHEIGHT"),
                          (["--frames", "9:3"], "--frames expects FIRST:LAST"),
                          (["--frames", "a:b"], "--frames expects FIRST:LAST")):
        code, _, err = run(capsys, "render", DEMO, "-o", tmp_path / "f", *args)
        assert code == 2 and message in err and err.count("\n") == 1
    code, _, err = run(capsys, "render", DEMO, "-o", tmp_path / "clip.avi")
    assert code == 2 and "expected a folder" in err


@pytest.mark.gl
def test_render_through_a_scene_camera(capsys, tmp_path):
    code, out, err = run(capsys, "render", DEMO, "-o", tmp_path / "f", "--frames", "3:5", "--size", "40x30",
                         "--camera", "Camera")
    assert code == 0, err
    assert sorted(p.name for p in (tmp_path / "f").iterdir()) == ["frame_0003.png", "frame_0004.png", "frame_0005.png"]
    assert "3 frames, 40x30" in out
    code, _, err = run(capsys, "render", DEMO, "-o", tmp_path / "g", "--camera", "nobody")
    assert code == 1 and "no camera object 'nobody'" in err


@pytest.mark.gl
def test_ctrl_c_stops_the_render_and_keeps_the_frames_written(tmp_path):
    out = tmp_path / "frames"
    env = {**os.environ, "PYTHONPATH": str(EXAMPLES.parent)}
    proc = subprocess.Popen([sys.executable, "-m", "animeditor", "render", str(DEMO), "-o", str(out),
                             "--frames", "0:2000", "--size", "64x48"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(list(out.glob("*.png"))) < 3:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert "interrupted;" in err and "frames written to" in err
    written = sorted(out.glob("*.png"))
    assert 3 <= len(written) < 2001
    from PIL import Image

    for path in written:   # every frame on disk is a whole image
        with Image.open(path) as image:
            image.load()
