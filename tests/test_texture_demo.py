"""The texture demo: its images are byte-for-byte what the script makes, the project holds what its
docstring promises, and ``add_texture_to_showcase`` adds a working flipbook billboard."""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from animeditor.core.document import Document
from animeditor.core.texture.texture import AtlasGrid
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project
from animeditor.render.build import build_frame
from animeditor.render.camera import Camera
from animeditor.render.texture_build import asset_texture

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SCRIPT = EXAMPLES / "make_texture_demo.py"
IMAGES = ("explosion.png", "face.png", "sea.png", "sky.png")


def _demo_module():
    spec = importlib.util.spec_from_file_location("make_texture_demo", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_rerunning_the_script_gives_the_committed_images(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(EXAMPLES.parent) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    result = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path / "texture_demo.animproj")],
                            capture_output=True, text=True, timeout=120, env=env)
    assert result.returncode == 0, result.stderr
    for name in IMAGES:
        made, committed = tmp_path / "textures" / name, EXAMPLES / "textures" / name
        assert committed.exists(), f"run `python examples/{SCRIPT.name}` and commit examples/textures/{name}"
        assert made.read_bytes() == committed.read_bytes(), f"examples/textures/{name} is stale"


def test_the_demo_has_its_flipbooks_scrolling_textures_and_a_lit_cube():
    doc = load_project(EXAMPLES / "texture_demo.animproj")
    explosion = asset_texture(doc, "explosion")
    assert explosion.grid == AtlasGrid(4, 4, 16) and explosion.frame_size_px == (64, 64)
    assert asset_texture(doc, "face").grid == AtlasGrid(1, 2, 2)
    # The fireball swells: more of frame 8 is covered than of frame 0.
    assert (explosion.frame_pixels(8)[..., 3] > 128).sum() > 2 * (explosion.frame_pixels(0)[..., 3] > 128).sum()
    assert doc.objects["fireball"].kind == "billboard" and doc.objects["cube"].kind == "mesh"
    blink = doc.curve_for("face/flipbook_frame")[1]
    assert set(blink.interp.tolist()) == {0} and set(blink.values.tolist()) == {0.0, 1.0}   # constant keys
    frame = build_frame(doc, 30.5 / doc.fps, Camera((0, 1, 0), 10.0))
    assert not frame.problems
    face = next(d for d in frame.meshes if d.object_id == "face")
    assert face.texture.frame_a == 1                                     # eyes shut at frame 30
    sea = next(d for d in frame.meshes if d.object_id == "sea")
    assert sea.texture.uv_matrix[0, 2] != pytest.approx(0.5 - 20 * 0.5)   # scrolled off its rest offset
    assert {b.object_ids for b in frame.billboards} == {("fireball",), ("fireball_pixel",)}


def test_add_texture_to_showcase_adds_a_flipbook_billboard(tmp_path):
    doc = Document()
    _demo_module().add_texture_to_showcase(doc, tmp_path / "textures")
    save_project(doc, tmp_path / "show.animproj")
    loaded = load_project(tmp_path / "show.animproj")
    assert loaded.assets["explosion"].path == "textures/explosion.png"
    batches = build_frame(loaded, 0.5, Camera((0, 1, 0), 10.0)).billboards
    assert len(batches) == 1 and batches[0].object_ids == ("texture_fireball",)
    assert batches[0].frames[0, 0] == 6                                   # 12 fps, 0.5 s in
    assert np.array_equal(asset_texture(loaded, "explosion").pixels, _demo_module().explosion_atlas())
