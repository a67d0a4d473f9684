"""Hostile asset files: every mesh or image a project cannot use is a clear error, never silence.

Each case is a real file (OBJ text, PNG bytes crafted chunk by chunk with valid CRCs) in a project
saved with the core API. ``animeditor check`` exits 1 with one line per problem naming the object's
reference and the asset's file; ``render`` and ``export`` refuse with one line; ``build_frame`` over
the whole frame range never raises (a placeholder is drawn and the problem listed).
"""

from __future__ import annotations

import math
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest

from animeditor.cli import main
from animeditor.core.document import Asset, Document
from animeditor.core.mesh.morph_objects import TargetSpec, morph_mesh_object, morph_sequence_object
from animeditor.core.scene_object import SceneObject
from animeditor.io.media import textures
from animeditor.io.media.meshes import AssetError, load_mesh
from animeditor.io.media.textures import TextureError, load_texture_image, write_png
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project
from animeditor.render import texture_build
from animeditor.render.build import check_assets
from animeditor.render.build import build_frame
from animeditor.render.camera import Camera

TRIANGLE = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
QUAD = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"
CUBE_VERTICES = "".join(f"v {x} {y} {z}\n" for x in (0, 1) for y in (0, 1) for z in (0, 1))


# ------------------------------------------------------------------------------------------ files
def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png_bytes(width: int, height: int, *, depth: int = 8, color_type: int = 6, idat: bytes | None = None) -> bytes:
    """A PNG from its chunks: IHDR claiming ``width`` × ``height`` (valid CRC), the IDAT given (none
    by default: a header that promises pixels it does not have), IEND."""
    header = _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, color_type, 0, 0, 0))
    body = b"" if idat is None else _chunk(b"IDAT", idat)
    return b"\x89PNG\r\n\x1a\n" + header + body + _chunk(b"IEND", b"")


def bomb_png(width: int, height: int) -> bytes:
    """A 1-bit greyscale PNG of zeros: a few kB on disk, ``width`` × ``height`` pixels decoded."""
    row = b"\x00" * (1 + (width + 7) // 8)
    packer = zlib.compressobj(9)
    data = b"".join(packer.compress(row) for _ in range(height)) + packer.flush()
    return png_bytes(width, height, depth=1, color_type=0, idat=data)


def truncated_png(path: Path) -> None:
    pixels = np.random.default_rng(3).integers(0, 256, (48, 48, 4), dtype=np.uint8)
    write_png(pixels, path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


# --------------------------------------------------------------------------------------- projects
def mesh_project(folder: Path, obj_text: str, name: str = "ball.obj") -> Path:
    (folder / "meshes").mkdir(exist_ok=True)
    (folder / "meshes" / name).write_text(obj_text)
    doc = Document(fps=24, frame_start=0, frame_end=3)
    doc.apply_patch({
        ("assets", "ball"): Asset("mesh", f"meshes/{name}"),
        ("objects", "ball"): SceneObject("Ball", kind="mesh", data={"mesh": {"asset": "ball"}}),
    })
    path = folder / "p.animproj"
    save_project(doc, path)
    return path


def image_project(folder: Path, write, name: str = "skin.png", settings=None) -> Path:
    write(folder / name)
    doc = Document(fps=24, frame_start=0, frame_end=3)
    doc.apply_patch({
        ("assets", "skin"): Asset("image", name, settings),
        ("objects", "card"): SceneObject("Card", kind="mesh", data={"mesh": {"primitive": "plane"},
                                                                    "texture": {"asset": "skin"}}),
    })
    path = folder / "p.animproj"
    save_project(doc, path)
    return path


def sequence_project(folder: Path) -> Path:
    (folder / "tri.obj").write_text(TRIANGLE)
    (folder / "quad.obj").write_text(QUAD)
    doc = Document(fps=24, frame_start=0, frame_end=3)
    doc.apply_patch({
        ("assets", "tri"): Asset("mesh", "tri.obj"),
        ("assets", "quad"): Asset("mesh", "quad.obj"),
        ("objects", "blob"): morph_sequence_object("Blob", [("tri", {"asset": "tri"}), ("quad", {"asset": "quad"})]),
    })
    path = folder / "p.animproj"
    save_project(doc, path)
    return path


def targets_project(folder: Path) -> Path:
    (folder / "tri.obj").write_text(TRIANGLE)
    (folder / "quad.obj").write_text(QUAD)
    doc = Document(fps=24, frame_start=0, frame_end=3)
    doc.apply_patch({
        ("assets", "tri"): Asset("mesh", "tri.obj"),
        ("assets", "quad"): Asset("mesh", "quad.obj"),
        ("objects", "face"): morph_mesh_object("Face", {"asset": "tri"}, [TargetSpec("smile", {"asset": "quad"})]),
    })
    path = folder / "p.animproj"
    save_project(doc, path)
    return path


NAN_OBJ = "v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n"
PAST_OBJ = CUBE_VERTICES + "f 1 2 3\n" * 6 + "f 1 2 12\n"

CASES = {
    # name: (make project, the JSON path of the problem, the file it names, what the line says)
    "nan vertex": (lambda d: mesh_project(d, NAN_OBJ), "objects.ball.data.mesh.asset", "meshes/ball.obj",
                   "vertex 3 (line 3) has a NaN coordinate"),
    "face index past the count": (lambda d: mesh_project(d, PAST_OBJ), "objects.ball.data.mesh.asset",
                                  "meshes/ball.obj", "face 7 (line 15) refers to vertex 12; the file has 8 vertices"),
    "empty obj": (lambda d: mesh_project(d, "# exported by nothing\n"), "objects.ball.data.mesh.asset",
                  "meshes/ball.obj", "contains no triangles"),
    "morph states of different counts": (
        sequence_project, "objects.blob.data.morph_sequence.states[1].mesh.asset", "quad.obj",
        "morph state 'quad' (mesh asset 'quad', quad.obj) has 4 vertices; the first state 'tri' "
        "(mesh asset 'tri', tri.obj) has 3"),
    "morph targets of different counts": (
        targets_project, "objects.face.data.morph.targets[0].mesh.asset", "quad.obj",
        "morph target 'smile' (mesh asset 'quad', quad.obj) has 4 vertices; base mesh 'tri' "
        "(mesh asset 'tri', tri.obj) has 3"),
    "truncated png": (lambda d: image_project(d, truncated_png), "objects.card.data.texture.asset", "skin.png",
                      "is damaged or truncated"),
    "png header claiming 20000 x 20000": (
        lambda d: image_project(d, lambda p: p.write_bytes(png_bytes(20000, 20000))),
        "objects.card.data.texture.asset", "skin.png", "(400000000 px); refused as a possible decompression bomb"),
    "decompression bomb": (
        # 15000 x 15000 is over twice MAX_IMAGE_PIXELS, where Pillow itself refuses (a few kB on disk)
        lambda d: image_project(d, lambda p: p.write_bytes(bomb_png(15000, 15000))),
        "objects.card.data.texture.asset", "skin.png", "(225000000 px); refused as a possible decompression bomb"),
}


@pytest.fixture(params=sorted(CASES))
def case(request, tmp_path):
    make, where, file, says = CASES[request.param]
    return make(tmp_path), where, file, says


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_check_exits_1_with_one_line_naming_the_reference_and_the_file(case, capsys):
    project, where, file, says = case
    code, out, err = run(capsys, "check", project)
    assert code == 1
    lines = out.splitlines()
    assert len(lines) == 1, out
    assert lines[0].startswith(f"{project}: {where}: ") and file in lines[0] and says in lines[0]
    assert "Traceback" not in out + err
    assert err.strip() == "1 problem"


@pytest.mark.parametrize("command", ["render", "export"])
def test_render_and_export_refuse_with_one_line(case, command, tmp_path, capsys):
    project, where, file, says = case
    output = tmp_path / ("frames" if command == "render" else "out.glb")
    code, out, err = run(capsys, command, project, "-o", output)
    assert code == 1 and out == ""
    (line,) = err.splitlines()
    assert line.startswith(f"animeditor: error: {project}: {where}: ") and says in line
    assert "Traceback" not in err
    assert not output.exists()


def test_build_frame_never_raises_over_the_range(case):
    project, where, _file, says = case
    doc = load_project(project)
    problems, _warnings = check_assets(doc)
    assert [p.path for p in problems] == [where]
    camera = Camera(pitch_rad=math.radians(20.0))
    for frame in range(doc.frame_start, doc.frame_end + 1):
        picture = build_frame(doc, frame / doc.fps, camera)
        assert len(picture.problems) == 1 and says.split(";")[0].split(" (")[0] in picture.problems[0]


def test_several_problems_are_one_line_each_and_render_names_the_first(tmp_path, capsys):
    (tmp_path / "nan.obj").write_text(NAN_OBJ)
    (tmp_path / "past.obj").write_text(PAST_OBJ)
    truncated_png(tmp_path / "skin.png")
    doc = Document(fps=24, frame_start=0, frame_end=3)
    doc.apply_patch({
        ("assets", "nan"): Asset("mesh", "nan.obj"),
        ("assets", "past"): Asset("mesh", "past.obj"),
        ("assets", "skin"): Asset("image", "skin.png"),
        ("objects", "a"): SceneObject("A", kind="mesh", data={"mesh": {"asset": "nan"}}),
        ("objects", "b"): SceneObject("B", kind="mesh", data={"mesh": {"asset": "past"}, "texture": {"asset": "skin"}}),
    })
    project = tmp_path / "p.animproj"
    save_project(doc, project)
    code, out, err = run(capsys, "check", project)
    assert code == 1 and err.strip() == "3 problems"
    assert [line.split(": ")[1] for line in out.splitlines()] == [
        "objects.a.data.mesh.asset", "objects.b.data.mesh.asset", "objects.b.data.texture.asset"]
    code, out, err = run(capsys, "render", project, "-o", tmp_path / "frames")
    (line,) = err.splitlines()
    assert code == 1 and "objects.a.data.mesh.asset" in line and line.endswith("(and 2 more; run 'animeditor check')")


# --------------------------------------------------------------------------------- the loaders
def test_load_mesh_names_the_file_and_the_problem(tmp_path):
    path = tmp_path / "ball.obj"
    for text, says in [
        (NAN_OBJ, "vertex 3 (line 3) has a NaN coordinate"),
        ("v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n", "vertex 2 (line 2) has an infinite coordinate"),
        ("v 0 0 0\nv 1 0 1e999\nv 0 1 0\nf 1 2 3\n", "vertex 2 (line 2) has an infinite coordinate"),
        ("v 0 0 0\nv 1 0 x\nv 0 1 0\nf 1 2 3\n", "vertex 2 (line 2): 'x' is not a number"),
        ("v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "vertex 1 (line 1) has 2 coordinates; expected 3"),
        (PAST_OBJ, "face 7 (line 15) refers to vertex 12; the file has 8 vertices"),
        (TRIANGLE + "f 1 2 0\n", "face 2 (line 5) refers to vertex 0; OBJ vertices count from 1"),
        (TRIANGLE + "f 1 2 -4\n", "face 2 (line 5) refers to vertex -4, counting back past the first"),
        (TRIANGLE + "f 1 2\n", "face 2 (line 5) has 2 corners; expected at least 3"),
        ("v 0 0 0\nv 1 0 0\n", "contains no triangles; the file has 2 vertices and no faces"),
    ]:
        path.write_text(text)
        with pytest.raises(AssetError) as info:
            load_mesh(path)
        assert str(info.value) .startswith(f"mesh file {str(path)!r}") and says in str(info.value), text
        assert says in info.value.reason


def test_valid_obj_forms_still_load(tmp_path):
    path = tmp_path / "ok.obj"
    # negative (relative) indices, texture and normal indices, a w coordinate
    path.write_text("v 0 0 0 1\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf -3/1/1 -2/1/1 -1/1/1\n")
    mesh = load_mesh(path)
    assert mesh.vertex_count == 3 and mesh.face_count == 1


def test_ply_with_a_nan_vertex_and_a_face_past_the_count_is_refused(tmp_path):
    header = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
              "element face 1\nproperty list uchar int vertex_indices\nend_header\n")
    path = tmp_path / "bad.ply"
    path.write_text(header + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n")
    with pytest.raises(AssetError, match=r"vertex 1 \(counting from 0\) has a NaN coordinate"):
        load_mesh(path)
    path.write_text(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
    with pytest.raises(AssetError, match=r"face 0 \(counting from 0\) refers to vertex 7; the file has 3 vertices"):
        load_mesh(path)


def test_an_obj_material_library_outside_the_folder_is_not_opened(tmp_path, monkeypatch):
    import builtins

    secret = tmp_path / "secret.mtl"
    secret.write_text("newmtl x\nmap_Kd secret.png\n")
    (tmp_path / "sub").mkdir()
    path = tmp_path / "sub" / "ok.obj"
    path.write_text("mtllib ../secret.mtl\nusemtl x\n" + TRIANGLE)
    opened = []
    real_open = builtins.open
    monkeypatch.setattr(builtins, "open", lambda f, *a, **k: opened.append(str(f)) or real_open(f, *a, **k))
    assert load_mesh(path).face_count == 1
    assert not any("secret" in name for name in opened)


def test_image_errors_name_the_file(tmp_path):
    claim, bomb, cut = tmp_path / "claim.png", tmp_path / "bomb.png", tmp_path / "cut.png"
    claim.write_bytes(png_bytes(20000, 20000))
    bomb.write_bytes(bomb_png(20000, 20000))
    truncated_png(cut)
    assert bomb.stat().st_size < 100_000
    for path, says in [(claim, "would decode to more than"), (bomb, "refused as a possible decompression bomb"),
                       (cut, "is damaged or truncated")]:
        with pytest.raises(TextureError) as info:
            load_texture_image(path)
        assert str(info.value).startswith(f"image file {str(path)!r} ") and says in str(info.value)


def test_an_animated_file_counts_all_its_frames_against_the_pixel_limit(tmp_path, monkeypatch):
    from PIL import Image

    frames = [Image.new("RGBA", (10, 10), (i * 40, 0, 0, 255)) for i in range(5)]
    path = tmp_path / "anim.gif"
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=100)
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 200)   # refused past 400 px: one frame (100 px) fits, five do not
    with pytest.raises(TextureError, match=r"\(5 frames of 10 × 10 px\); refused as a possible decompression bomb"):
        load_texture_image(path)


# ------------------------------------------------------------------------------- the size cap
def _big_texture_project(tmp_path: Path) -> Path:
    pixels = np.zeros((100, 200, 4), dtype=np.uint8)
    pixels[..., 0], pixels[..., 3] = 200, 255
    return image_project(tmp_path, lambda p: write_png(pixels, p))


def test_a_texture_over_the_cap_is_shrunk_once_with_a_warning(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv(textures.MAX_TEXTURE_ENV, "64")
    project = _big_texture_project(tmp_path)
    loads = []
    real = texture_build.load_texture_image
    monkeypatch.setattr(texture_build, "load_texture_image",
                        lambda *a, **k: loads.append(k.get("max_size_px")) or real(*a, **k))
    doc = load_project(project)
    problems, warnings = check_assets(doc)
    assert problems == [] and len(warnings) == 1
    assert str(warnings[0]).startswith("objects.card.data.texture.asset: image asset 'skin' (skin.png): ")
    assert "200 × 100 px" in str(warnings[0]) and "64 px" in str(warnings[0])
    camera = Camera(pitch_rad=math.radians(20.0))
    for frame in range(doc.frame_start, doc.frame_end + 1):
        picture = build_frame(doc, frame / doc.fps, camera)
        (draw,) = picture.meshes
        assert draw.texture.image.pixels.shape[:2] == (32, 64)
    assert loads == [64]   # decoded and shrunk once, by check_assets; every frame hit the cache

    code, out, err = run(capsys, "check", project)
    assert code == 0
    assert out.splitlines() == [f"{project}: warning: {warnings[0]}", f"{project}: ok"]


def test_the_cap_setting_is_checked(tmp_path, monkeypatch, capsys):
    project = _big_texture_project(tmp_path)
    monkeypatch.setenv(textures.MAX_TEXTURE_ENV, "lots")
    code, out, err = run(capsys, "check", project)
    assert code == 1 and "ANIMEDITOR_MAX_TEXTURE_PX must be a whole number of pixels from 16 to 65536; got 'lots'" in out
    monkeypatch.delenv(textures.MAX_TEXTURE_ENV)
    assert textures.texture_size_cap_px() == textures.DEFAULT_MAX_TEXTURE_SIZE_PX
    assert run(capsys, "check", project)[:2] == (0, f"{project}: ok\n")


def test_a_broken_file_is_read_once_not_every_frame(tmp_path, monkeypatch):
    from animeditor.render import mesh_cache

    project = mesh_project(tmp_path, NAN_OBJ)
    loads = []
    real = mesh_cache.load_mesh
    monkeypatch.setattr(mesh_cache, "load_mesh", lambda p: loads.append(p) or real(p))
    doc = load_project(project)
    camera = Camera(pitch_rad=math.radians(20.0))
    for frame in range(4):
        assert "NaN" in build_frame(doc, frame / doc.fps, camera).problems[0]
    assert len(loads) == 1


def test_a_gltf_mesh_whose_buffer_lies_outside_its_folder_is_refused_before_trimesh_opens_it(tmp_path, monkeypatch):
    import json

    import trimesh

    (tmp_path / "secret.bin").write_bytes(np.zeros(36, dtype=np.float32).tobytes())
    (tmp_path / "sub").mkdir()
    gltf = {"asset": {"version": "2.0"}, "buffers": [{"uri": "../secret.bin", "byteLength": 36}],
            "bufferViews": [{"buffer": 0, "byteLength": 36}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                           "min": [0, 0, 0], "max": [0, 0, 0]}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "nodes": [{"mesh": 0}],
            "scenes": [{"nodes": [0]}], "scene": 0}
    path = tmp_path / "sub" / "leak.gltf"
    path.write_text(json.dumps(gltf))
    called = []
    monkeypatch.setattr(trimesh, "load_scene", lambda *a, **k: called.append(a))
    with pytest.raises(AssetError, match=r"leak\.gltf' could not be read as \.gltf \(.*/buffers/0/uri"):
        load_mesh(path)
    assert called == []


def test_render_prints_a_shrunk_texture_warning_once(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv(textures.MAX_TEXTURE_ENV, "64")
    project = _big_texture_project(tmp_path)
    code, out, err = run(capsys, "render", project, "-o", tmp_path / "frames", "--frames", "0:2", "--size", "32x24")
    if code == 1 and "cannot render" in err:
        pytest.skip(f"no headless OpenGL: {err.strip()}")
    assert code == 0, err
    warnings = [line for line in err.splitlines() if "warning" in line]
    assert len(warnings) == 1 and "objects.card.data.texture.asset" in warnings[0] and "64 px" in warnings[0]
    assert len(list((tmp_path / "frames").glob("*.png"))) == 3


def test_render_frames_reports_each_problem_once(tmp_path, monkeypatch):
    from animeditor.render.gl.context import GLUnavailableError
    from animeditor.render.offline import render_frames

    monkeypatch.setenv(textures.MAX_TEXTURE_ENV, "64")
    doc = load_project(_big_texture_project(tmp_path))
    problems = []
    try:
        images = list(render_frames(doc, [0, 1, 2], 32, 24, on_problem=problems.append))
    except GLUnavailableError as error:
        pytest.skip(f"no headless OpenGL: {error}")
    assert len(images) == 3
    assert len(problems) == 1 and "shrunk to 64 × 32 px" in problems[0]


def test_a_big_texture_between_once_and_twice_pillows_limit_is_shrunk_with_a_warning(tmp_path, monkeypatch):
    # The same rule as a 12000 x 12000 texture under Pillow's default limit, at a size a test can afford:
    # Pillow warns (not refuses) between MAX_IMAGE_PIXELS and twice it; the texture loads, shrunk to the cap.
    from PIL import Image

    path = tmp_path / "big.png"
    pixels = np.random.default_rng(5).integers(0, 256, (120, 120, 4), dtype=np.uint8)
    Image.fromarray(pixels, "RGBA").save(path)
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 10_000)   # 14,400 px: over the limit, under twice it
    texture = load_texture_image(path, max_size_px=64)
    assert max(texture.pixels.shape[:2]) <= 64
    assert texture.warnings and "64" in " ".join(texture.warnings)
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 7_000)    # over twice the limit: refused
    with pytest.raises(TextureError, match="refused as a possible decompression bomb"):
        load_texture_image(path, max_size_px=64)
