"""Hostile glTF files: ``animeditor import`` refuses each with exit 1 and one line naming the JSON
pointer (or uri) at fault, no traceback, nothing written outside the output folder, nothing read
outside the glTF file's folder (an audit hook records every file opened; a sentinel file with
unique bytes beside the folder never shows up in anything written). Valid files still import, and
an image is written decoded and encoded again (the same pixels)."""

from __future__ import annotations

import base64
import copy
import io
import json
import os
import struct
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from animeditor.cli import main
from animeditor.io.gltf.read import GltfFormatError, read_gltf, validate_gltf
from animeditor.io.gltf.importer import import_gltf
from animeditor.io.gltf.morph_targets import load_gltf_morph
from animeditor.io.media.meshes import AssetError
from animeditor.io.media.textures import TextureError, reencode_image
from animeditor.io.project.load import load_project

SENTINEL = b"SENTINEL-7f3a9c1e-do-not-copy-" + os.urandom(8).hex().encode()
_OPENED: list[str] | None = None


def _audit(event: str, args: tuple) -> None:
    if event == "open" and _OPENED is not None and isinstance(args[0], (str, bytes, os.PathLike)):
        _OPENED.append(os.path.abspath(os.fsdecode(args[0])))


sys.addaudithook(_audit)   # records files opened while _OPENED is a list (that is, inside _import)


def _png(pixels: np.ndarray) -> bytes:
    out = io.BytesIO()
    Image.fromarray(pixels).save(out, format="PNG")
    return out.getvalue()


PIXELS = (np.arange(4 * 3 * 4).reshape(4, 3, 4) * 5 % 256).astype(np.uint8)
PNG = _png(PIXELS)


def _data(mime: str, data: bytes) -> str:
    return f"data:{mime};base64," + base64.b64encode(data).decode("ascii")


def _blob() -> bytes:
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32).tobytes()   # 0..36
    uvs = np.array([[0, 0], [1, 0], [0, 1]], np.float32).tobytes()                  # 36..60
    indices = np.array([0, 1, 2], np.uint16).tobytes() + b"\0\0"                    # 60..68
    times = np.array([0.0, 1.0], np.float32).tobytes()                               # 68..76
    moves = np.array([[0, 0, 0], [1, 2, 3]], np.float32).tobytes()                   # 76..100
    return positions + uvs + indices + times + moves


BLOB = _blob()


def base_doc() -> dict:
    """A valid file: a textured triangle (the image a data: URI) moved by one animation channel."""
    return {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "tri", "mesh": 0, "children": [1]}, {"name": "kid"}],
        "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2,
                                                    "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0, "sampler": 0}], "samplers": [{"magFilter": 9728}],
        "images": [{"name": "tex", "uri": _data("image/png", PNG)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"},
                      {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"},
                      {"bufferView": 3, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                      {"bufferView": 4, "componentType": 5126, "count": 2, "type": "VEC3"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 24},
                        {"buffer": 0, "byteOffset": 60, "byteLength": 6},
                        {"buffer": 0, "byteOffset": 68, "byteLength": 8},
                        {"buffer": 0, "byteOffset": 76, "byteLength": 24}],
        "buffers": [{"byteLength": len(BLOB), "uri": _data("application/octet-stream", BLOB)}],
        "animations": [{"samplers": [{"input": 3, "output": 4}],
                        "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}]}],
    }


def glb(doc: dict, binary: bytes) -> bytes:
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


@pytest.fixture
def place(tmp_path):
    """tmp_path/model (the glTF's folder), tmp_path/out (the project's) and, beside them, the sentinel
    files secret.txt and secret.png (a real image)."""
    (tmp_path / "model").mkdir()
    (tmp_path / "out").mkdir()
    (tmp_path / "secret.txt").write_bytes(SENTINEL)
    (tmp_path / "secret.png").write_bytes(_png(np.full((2, 2, 4), 77, np.uint8)))
    return tmp_path


def _files(root: Path) -> dict[Path, int]:
    return {p: p.stat().st_mtime_ns for p in root.rglob("*") if p.is_file() and not p.is_symlink()}


def _import(capsys, place: Path, source: Path):
    """Run ``animeditor import``; returns (exit code, stdout, stderr, files written, files opened)."""
    global _OPENED
    before = _files(place)
    _OPENED = []
    try:
        code = main(["import", str(source), "-o", str(place / "out" / "p.animproj")])
    finally:
        opened, _OPENED = _OPENED, None
    out, err = capsys.readouterr()
    written = [p for p, t in _files(place).items() if before.get(p) != t]
    return code, out, err, written, opened


def _assert_contained(place: Path, written: list[Path], opened: list[str]) -> None:
    out = (place / "out").resolve()
    model = (place / "model").resolve()
    for path in written:
        assert path.resolve().is_relative_to(out), f"wrote {path} outside the output folder"
        assert SENTINEL not in path.read_bytes(), f"{path} holds the sentinel's bytes"
    root = place.resolve()
    for name in opened:
        real = Path(os.path.realpath(name))
        assert real not in (root / "secret.txt", root / "secret.png", Path("/etc/passwd"), Path("/dev/zero")), name
        if real.is_relative_to(root):
            assert real.is_relative_to(model) or real.is_relative_to(out), f"opened {real} outside the glTF's folder"


def write(place: Path, doc: dict, name: str = "m.gltf") -> Path:
    path = place / "model" / name
    path.write_text(json.dumps(doc), encoding="utf-8")
    return path


def refused(capsys, place: Path, source: Path, *needles: str) -> str:
    code, out, err, written, opened = _import(capsys, place, source)
    assert code == 1, (out, err)
    assert err.count("\n") == 1 and err.startswith("animeditor: error: ") and "cannot import (" in err, err
    assert "Traceback" not in err and "unexpected" not in err, err
    for needle in needles:
        assert needle in err, err
    _assert_contained(place, written, opened)
    return err


# ---------------------------------------------------------------------------- hostile uris
def _buffer_uri(uri):
    def edit(doc, place):
        doc["buffers"][0]["uri"] = uri(place) if callable(uri) else uri
    return edit


def _image_uri(uri):
    def edit(doc, place):
        doc["images"][0]["uri"] = uri(place) if callable(uri) else uri
    return edit


def _link(name, target, uri_of):
    def edit(doc, place):
        (place / "model" / name).symlink_to(target(place))
        uri_of(doc, name)
    return edit


def _set_buffer(doc, uri):
    doc["buffers"][0]["uri"] = uri


def _set_image(doc, uri):
    doc["images"][0]["uri"] = uri


def _fifo(doc, place):
    os.mkfifo(place / "model" / "pipe.bin")
    doc["buffers"][0]["uri"] = "pipe.bin"


def _folder(doc, place):
    (place / "model" / "sub.png").mkdir()
    doc["images"][0]["uri"] = "sub.png"


URI_CASES = {
    "image ../secret.txt": (_image_uri("../secret.txt"), ["/images/0/uri", "'../secret.txt'", "outside"]),
    "image ../../secret.txt": (_image_uri("../../secret.txt"), ["/images/0/uri", "outside"]),
    "image absolute": (_image_uri(lambda p: str(p / "secret.png")), ["/images/0/uri", "absolute path"]),
    "image %2e%2e": (_image_uri("%2e%2e/secret.png"), ["/images/0/uri", "'%2e%2e/secret.png'", "outside"]),
    "image a/..%2F..%2F": (_image_uri("a/..%2F..%2Fsecret.png"), ["/images/0/uri", "outside"]),
    "image file://": (_image_uri(lambda p: (p / "secret.png").as_uri()), ["/images/0/uri", "absolute URI"]),
    "image link outside": (_link("tex.png", lambda p: p / "secret.png", _set_image),
                           ["/images/0/uri", "'tex.png'", "link leading outside"]),
    "image folder": (_folder, ["/images/0/uri", "not a regular file"]),
    "buffer /etc/passwd": (_buffer_uri("/etc/passwd"), ["/buffers/0/uri", "'/etc/passwd'", "absolute path"]),
    "buffer ../../x": (_buffer_uri("../../x"), ["/buffers/0/uri", "outside"]),
    "buffer /dev/zero": (_buffer_uri("/dev/zero"), ["/buffers/0/uri", "'/dev/zero'"]),
    "buffer %2Fdev%2Fzero": (_buffer_uri("%2Fdev%2Fzero"), ["/buffers/0/uri", "absolute path"]),
    "buffer http": (_buffer_uri("http://example.com/a.bin"), ["/buffers/0/uri", "absolute URI"]),
    "buffer backslash": (_buffer_uri("..\\secret.txt"), ["/buffers/0/uri", "backslash"]),
    "buffer link outside": (_link("b.bin", lambda p: p / "secret.txt", _set_buffer),
                            ["/buffers/0/uri", "link leading outside"]),
    "buffer link to /dev/zero": (_link("z.bin", lambda p: Path("/dev/zero"), _set_buffer),
                                 ["/buffers/0/uri", "link leading outside"]),
    "buffer fifo": (_fifo, ["/buffers/0/uri", "'pipe.bin'", "not a regular file"]),
    "buffer missing": (_buffer_uri("nothere.bin"), ["/buffers/0/uri", "no such file"]),
    "buffer too short": (_buffer_uri("short.bin"), ["/buffers/0/uri", "byteLength says 100"]),
}


@pytest.mark.parametrize("case", sorted(URI_CASES))
def test_uris_outside_the_folder_or_not_files_are_refused(capsys, place, case):
    edit, needles = URI_CASES[case]
    (place / "model" / "short.bin").write_bytes(BLOB[:50])
    doc = base_doc()
    edit(doc, place)
    refused(capsys, place, write(place, doc), *needles)


# ---------------------------------------------------------------------------- images
def _bomb_png(side: int) -> bytes:
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", side, side, 1, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(b"\0" * 64))
            + chunk(b"IEND", b""))


@pytest.mark.parametrize("payload, needle", [
    (SENTINEL, "is not a PNG or JPEG image"),
    (b"GIF89a" + SENTINEL, "is not a PNG or JPEG image"),
    (_png((np.random.default_rng(1).random((64, 64, 4)) * 255).astype(np.uint8))[:8000], "is a damaged PNG"),
    (_bomb_png(100_000), "decompression bomb"),
    (_bomb_png(9_500), "decompression bomb"),   # between Pillow's warning and error limits: still refused
], ids=["text", "gif-magic", "truncated", "bomb", "bomb-warning"])
def test_an_image_that_does_not_decode_is_refused(capsys, place, payload, needle):
    doc = base_doc()
    doc["images"][0]["uri"] = _data("image/png", payload)
    refused(capsys, place, write(place, doc), "/images/0/uri", needle)


def test_an_image_in_a_buffer_view_that_does_not_decode_is_refused(capsys, place):
    doc = base_doc()
    doc["bufferViews"].append({"buffer": 1, "byteLength": len(SENTINEL)})
    doc["buffers"].append({"byteLength": len(SENTINEL), "uri": _data("application/octet-stream", SENTINEL)})
    doc["images"][0] = {"bufferView": 5, "mimeType": "image/png"}
    refused(capsys, place, write(place, doc), "/images/0/bufferView", "not a PNG or JPEG")


def test_a_real_png_beside_the_file_is_written_decoded_and_encoded_again(capsys, place):
    (place / "model" / "tex dir").mkdir()
    (place / "model" / "tex dir" / "tex.png").write_bytes(PNG + b"trailing junk after IEND" + SENTINEL)
    (place / "model" / "tri.bin").write_bytes(BLOB)
    doc = base_doc()
    doc["images"][0]["uri"] = "tex%20dir/./../tex%20dir/tex.png"
    doc["buffers"][0]["uri"] = "tri.bin"
    code, out, err, written, opened = _import(capsys, place, write(place, doc))
    assert code == 0, err
    _assert_contained(place, written, opened)
    images = [p for p in written if p.suffix == ".png"]
    assert len(images) == 1 and images[0].read_bytes() != (place / "model" / "tex dir" / "tex.png").read_bytes()
    with Image.open(images[0]) as image:
        np.testing.assert_array_equal(np.array(image), PIXELS)
    project = load_project(place / "out" / "p.animproj")
    assert project.assets[project.objects["tri"].data["texture"]["asset"]].settings == {"filter": "nearest"}


def test_a_jpeg_stays_a_jpeg(capsys, place):
    out = io.BytesIO()
    Image.fromarray(np.full((8, 8, 3), 200, np.uint8)).save(out, format="JPEG")
    doc = base_doc()
    doc["images"][0]["uri"] = _data("image/jpeg", out.getvalue() + SENTINEL)
    code, _, err, written, opened = _import(capsys, place, write(place, doc))
    assert code == 0, err
    _assert_contained(place, written, opened)
    [jpeg] = [p for p in written if p.suffix == ".jpg"]
    with Image.open(jpeg) as image:
        assert image.format == "JPEG"
        assert np.abs(np.array(image).astype(int) - 200).max() <= 2


def test_reencode_image_keeps_png_pixels_and_refuses_the_rest():
    data, suffix = reencode_image(PNG, "t")
    assert suffix == ".png"
    np.testing.assert_array_equal(np.array(Image.open(io.BytesIO(data))), PIXELS)
    with pytest.raises(TextureError, match="'t' would decode to more than"):
        reencode_image(_bomb_png(100_000), "t")
    with pytest.raises(TextureError, match="'t' is not a PNG or JPEG"):
        reencode_image(SENTINEL, "t")


def test_the_bomb_limit_is_pillows(monkeypatch):
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 11)
    with pytest.raises(TextureError, match="more than 11 pixels"):
        reencode_image(PNG, "t")


def test_a_missing_texture_file_is_a_warning_not_an_error(capsys, place):
    doc = base_doc()
    doc["images"][0]["uri"] = "gone.png"
    code, out, err, written, opened = _import(capsys, place, write(place, doc))
    assert code == 0 and "warning:" in out and "gone.png" in out, (out, err)
    _assert_contained(place, written, opened)


# ---------------------------------------------------------------------------- indices and counts
def _set(pointer: str, value):
    def edit(doc, place):
        *parts, last = [int(p) if p.isdigit() else p for p in pointer.strip("/").split("/")]
        target = doc
        for part in parts:
            target = target[part]
        target[last] = value
    return edit


def _weights(weights):
    def edit(doc, place):
        doc["meshes"][0]["primitives"][0]["targets"] = [{"POSITION": 0}]
        doc["meshes"][0]["weights"] = weights
    return edit


def _cycle(doc, place):
    doc["nodes"][1]["children"] = [0]


def _two_parents(doc, place):
    doc["nodes"].append({"children": [1]})


def _sparse(**sparse):
    def edit(doc, place):
        acc = doc["accessors"][0]
        acc["sparse"] = {"count": 1, "indices": {"bufferView": 2, "componentType": 5123},
                         "values": {"bufferView": 0}}
        acc["sparse"].update(sparse)
    return edit


def _sparse_index_past_count(doc, place):
    # indices view 2 holds 0, 1, 2; an accessor of 2 elements with 3 sparse entries...
    doc["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": 2, "componentType": 5123, "byteOffset": 4},
                                     "values": {"bufferView": 0}}
    doc["accessors"][0]["count"] = 2   # sparse index 2 is past an accessor of 2 elements
    doc["accessors"][1]["count"] = 2


INDEX_CASES = {
    "node mesh -1": (_set("/nodes/0/mesh", -1), ["/nodes/0/mesh: -1 is not an index of meshes (0..0)"]),
    "node mesh 1": (_set("/nodes/0/mesh", 1), ["/nodes/0/mesh: 1 is not an index of meshes (0..0)"]),
    "node mesh 0.0": (_set("/nodes/0/mesh", 0.0), ["/nodes/0/mesh: 0.0 is not an index of meshes"]),
    "node mesh true": (_set("/nodes/0/mesh", True), ["/nodes/0/mesh: true is not an index of meshes"]),
    "node mesh string": (_set("/nodes/0/mesh", "0"), ['/nodes/0/mesh: "0" is not an index of meshes']),
    "node camera": (_set("/nodes/0/camera", 0), ["/nodes/0/camera: 0 is not an index of cameras (there are none)"]),
    "node skin": (_set("/nodes/1/skin", 0), ["/nodes/1/skin: 0 is not an index of skins"]),
    "scene nodes -1": (_set("/scenes/0/nodes", [-1]), ["/scenes/0/nodes/0: -1 is not an index of nodes (0..1)"]),
    "scene -1": (_set("/scene", -1), ["/scene: -1 is not an index of scenes (0..0)"]),
    "child -1": (_set("/nodes/0/children", [-1]), ["/nodes/0/children/0: -1 is not an index of nodes"]),
    "own child": (_set("/nodes/1/children", [1]), ["/nodes/1/children/0: node 1 is its own child"]),
    "cycle": (_cycle, ["/nodes/", "cycle"]),
    "two parents": (_two_parents, ["/nodes/2/children/0: node 1 is already a child of node 0"]),
    "bufferView -1": (_set("/accessors/0/bufferView", -1), ["/accessors/0/bufferView: -1 is not an index of bufferViews (0..4)"]),
    "buffer -1": (_set("/bufferViews/0/buffer", -1), ["/bufferViews/0/buffer: -1 is not an index of buffers (0..0)"]),
    "attribute accessor": (_set("/meshes/0/primitives/0/attributes/POSITION", 9),
                           ["/meshes/0/primitives/0/attributes/POSITION: 9 is not an index of accessors (0..4)"]),
    "indices accessor": (_set("/meshes/0/primitives/0/indices", -2), ["/meshes/0/primitives/0/indices: -2"]),
    "material -1": (_set("/meshes/0/primitives/0/material", -1), ["/meshes/0/primitives/0/material: -1"]),
    "texture index": (_set("/materials/0/pbrMetallicRoughness/baseColorTexture/index", 3),
                      ["/materials/0/pbrMetallicRoughness/baseColorTexture/index: 3 is not an index of textures"]),
    "texture source": (_set("/textures/0/source", -1), ["/textures/0/source: -1 is not an index of images (0..0)"]),
    "texture sampler": (_set("/textures/0/sampler", 1), ["/textures/0/sampler: 1 is not an index of samplers"]),
    "animation sampler": (_set("/animations/0/channels/0/sampler", -1),
                          ["/animations/0/channels/0/sampler: -1 is not an index of /animations/0/samplers (0..0)"]),
    "animation node": (_set("/animations/0/channels/0/target/node", -1),
                       ["/animations/0/channels/0/target/node: -1 is not an index of nodes"]),
    "animation input": (_set("/animations/0/samplers/0/input", 5), ["/animations/0/samplers/0/input: 5"]),
    "skin joint": (_set("/skins", [{"joints": [7]}]), ["/skins/0/joints/0: 7 is not an index of nodes"]),
    "count 1e9": (_set("/accessors/0/count", 10 ** 9), ["/accessors/0/count"]),
    "count 2^40": (_set("/accessors/0/count", 2 ** 40), ["/accessors/0/count", "at most"]),
    "count 1e9 no view": (_set("/accessors/0", {"componentType": 5126, "count": 10 ** 9, "type": "VEC3"}),
                          ["/accessors/0/count"]),
    "count -1": (_set("/accessors/0/count", -1), ["/accessors/0/count: expected a whole number"]),
    "count 4": (_set("/accessors/0/count", 4), ["/accessors/0/count", "bufferView 0, which has 36"]),
    "byteOffset": (_set("/accessors/0/byteOffset", 4), ["/accessors/0/count", "bytes 4..40"]),
    "byteStride too small": (_set("/bufferViews/0/byteStride", 8), ["/accessors/0", "byteStride is 8"]),
    "byteStride odd": (_set("/bufferViews/0/byteStride", 13), ["/bufferViews/0/byteStride"]),
    "view past buffer": (_set("/bufferViews/4/byteLength", 10 ** 12), ["/bufferViews/4", "past the end of buffer 0"]),
    "buffer 3 GiB": (_set("/buffers/0/byteLength", 3 << 30), ["/buffers", "at most"]),
    "componentType": (_set("/accessors/0/componentType", 5124), ["/accessors/0/componentType"]),
    "type": (_set("/accessors/0/type", "VEC9"), ["/accessors/0/type"]),
    "sparse count": (_sparse(count=4), ["/accessors/0/sparse/count"]),
    "sparse indices view": (_sparse(indices={"bufferView": 11, "componentType": 5123}),
                            ["/accessors/0/sparse/indices/bufferView: 11 is not an index of bufferViews"]),
    "sparse indices past view": (_sparse(count=3, indices={"bufferView": 2, "componentType": 5125}),
                                 ["/accessors/0/sparse/indices", "bufferView 2"]),
    "sparse index type": (_sparse(indices={"bufferView": 2, "componentType": 5126}),
                          ["/accessors/0/sparse/indices/componentType"]),
    "sparse index past count": (_sparse_index_past_count, ["/accessors/0/sparse/indices: index 2"]),
    "nodes not an array": (_set("/nodes", {"0": {}}), ["/nodes: expected an array"]),
    "node not an object": (_set("/nodes/1", 5), ["/nodes/1: expected an object"]),
    "translation": (_set("/nodes/0/translation", [0, "x", 0]), ["/nodes/0/translation"]),
    "matrix": (_set("/nodes/0/matrix", [1, 0, 0]), ["/nodes/0/matrix"]),
    "camera": (_set("/cameras", [{"type": "perspective", "perspective": {"znear": 0.1}}]), ["/cameras/0"]),
    "fps": (_set("/asset/extras", {"animeditor": {"fps": 0}}), ["/asset/extras/animeditor/fps"]),
    "primitives": (_set("/meshes/0/primitives", 3), ["/meshes/0/primitives: expected an array"]),
    "image without source": (_set("/images/0", {"name": "x"}), ["/images/0: has neither a uri nor a bufferView"]),
    "mesh name": (_set("/meshes/0/name", 5), ["/meshes/0/name: expected a string"]),
    "newline in a key": (_set("/meshes/0/primitives/0/attributes", {"A\nB": 9}),
                         ["/meshes/0/primitives/0/attributes/A\\x0aB: 9"]),
    "componentType list": (_set("/accessors/0/componentType", [5126]), ["/accessors/0/componentType"]),
    "huge number": (_set("/nodes/0/translation", [1e308, 0, 0]), ["/nodes/0/translation", "float32"]),
    "mesh weights": (_weights([0.5, 0.5]),
                     ["/meshes/0/weights: 2 weights for primitives with 1 morph targets"]),
}


@pytest.mark.parametrize("case", sorted(INDEX_CASES))
def test_bad_indices_and_counts_name_the_json_pointer(capsys, place, case):
    edit, needles = INDEX_CASES[case]
    doc = base_doc()
    edit(doc, place)
    refused(capsys, place, write(place, doc), *needles)


@pytest.mark.parametrize("case", sorted(set(INDEX_CASES) - {"sparse index past count"}))
def test_the_validation_pass_alone_finds_them_before_anything_is_read(case):
    # (a sparse index past the count is a value in the buffer: found when the accessor is read)
    edit, needles = INDEX_CASES[case]
    doc = base_doc()
    edit(doc, None)
    with pytest.raises(GltfFormatError) as info:
        validate_gltf(doc)
    assert needles[0] in str(info.value)


@pytest.mark.parametrize("edit, needle", [
    (_set("/accessors/0/type", "VEC2"), "/meshes/0/primitives/0/attributes/POSITION: expected elements of 3 values"),
    (_set("/accessors/2/count", 2), "/meshes/0/primitives/0"),
    (_set("/accessors/1/count", 2), "/meshes/0/primitives/0/attributes/TEXCOORD_0: expected 3 elements"),
    (_set("/accessors/4", {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC2"}),
     "/animations/0/channels/0: expected 3 values per key"),
    (_set("/animations/0/channels/0/target/path", "rotation"), "/animations/0/channels/0: expected 4 values per key"),
    (_set("/accessors/4/count", 0), "/animations/0/channels/0: 0 output values for 2 LINEAR keys"),
    (_set("/nodes/1/matrix", [0] * 16), "/nodes/1/matrix: cannot decompose"),
], ids=["position-vec2", "index-past-vertices", "uv-count", "translation-vec2", "rotation-vec3", "no-outputs",
        "zero-matrix"])
def test_accessors_of_the_wrong_shape_are_refused(capsys, place, edit, needle):
    doc = base_doc()
    edit(doc, place)
    if needle.endswith("/primitives/0"):   # two indices left: no whole triangle; make one reach past the vertices
        doc["accessors"][2] = {"bufferView": 0, "componentType": 5125, "count": 3, "type": "SCALAR", "byteOffset": 12}
    refused(capsys, place, write(place, doc), needle)


def test_nan_in_a_float_accessor_is_refused(capsys, place):
    blob = bytearray(BLOB)
    blob[0:4] = struct.pack("<f", float("nan"))
    doc = base_doc()
    doc["buffers"][0]["uri"] = _data("application/octet-stream", bytes(blob))
    refused(capsys, place, write(place, doc), "/accessors/0: holds NaN or infinite values")


def test_deeply_nested_json_is_refused(capsys, place):
    path = place / "model" / "deep.gltf"
    path.write_text('{"asset": {"version": "2.0"}, "extras": ' + "[" * 200_000 + "]" * 200_000 + "}")
    refused(capsys, place, path, "nested too deeply")


# ---------------------------------------------------------------------------- GLB containers
def _glb_file(place: Path) -> tuple[Path, bytes]:
    doc = base_doc()
    del doc["buffers"][0]["uri"]
    data = glb(doc, BLOB)
    return place / "model" / "m.glb", data


def test_a_valid_glb_imports(capsys, place):
    path, data = _glb_file(place)
    path.write_bytes(data)
    code, _, err, written, opened = _import(capsys, place, path)
    assert code == 0, err
    _assert_contained(place, written, opened)


@pytest.mark.parametrize("mangle, needle", [
    (lambda d: d[: len(d) // 2], "the GLB header says"),
    (lambda d: d[:12] + struct.pack("<I", 1 << 31) + d[16:], "GLB chunk 0 at byte 12 says it holds 2147483648 bytes"),
    (lambda d: d[:8] + struct.pack("<I", 14) + d[12:], "ends inside the header of chunk 0"),
    (lambda d: d + b"\0" * 8, "bytes"),
    (lambda d: d[:12] + d[12:16] + struct.pack("<I", 0x004E4942) + d[20:], "the first GLB chunk must be JSON"),
], ids=["truncated", "json-chunk-past-end", "header-inside-chunk", "bin-chunk-past-end", "bin-first"])
def test_broken_glb_containers_are_refused(capsys, place, mangle, needle):
    path, data = _glb_file(place)
    text_length = struct.unpack_from("<I", data, 12)[0]
    if needle == "bytes":   # the BIN chunk's length says more than the file holds (header length fixed up)
        at = 12 + 8 + text_length
        data = data[:at] + struct.pack("<I", 10 ** 6) + data[at + 4:]
        needle = "GLB chunk 1"
    else:
        data = mangle(data)
    path.write_bytes(data)
    refused(capsys, place, path, needle)


def test_a_glb_whose_bin_chunk_is_shorter_than_its_buffer_is_refused(capsys, place):
    doc = base_doc()
    del doc["buffers"][0]["uri"]
    path = place / "model" / "m.glb"
    path.write_bytes(glb(doc, BLOB[:40]))
    refused(capsys, place, path, "/buffers/0: holds 40 bytes; its byteLength says 100")


# ---------------------------------------------------------------------------- valid files still work
def test_the_valid_file_imports_with_its_mesh_texture_and_animation(capsys, place):
    code, out, err, written, opened = _import(capsys, place, write(place, base_doc()))
    assert code == 0 and err == "", err
    _assert_contained(place, written, opened)
    project = load_project(place / "out" / "p.animproj")
    assert project.objects["kid"].parent == "tri" and project.objects["tri"].kind == "mesh"
    assert project.curve_for("kid/location[1]")[1].sample([1.0])[0] == pytest.approx(2.0)


def test_relative_uris_that_stay_inside_the_folder_and_links_inside_it_are_read(capsys, place):
    (place / "model" / "data").mkdir()
    (place / "model" / "data" / "my tri.bin").write_bytes(BLOB)
    (place / "model" / "link.bin").symlink_to(place / "model" / "data" / "my tri.bin")
    doc = base_doc()
    doc["buffers"][0]["uri"] = "data/../data/my%20tri.bin"
    code, _, err, written, opened = _import(capsys, place, write(place, doc))
    assert code == 0, err
    doc["buffers"][0]["uri"] = "./link.bin"
    doc, _ = import_gltf(write(place, doc, "n.gltf"), place / "out" / "n.animproj")
    assert "tri" in doc.objects


def test_morph_target_files_are_read_as_safely(place):
    doc = base_doc()
    doc["meshes"][0]["primitives"][0]["targets"] = [{"POSITION": 0}]
    doc["buffers"][0]["uri"] = "../secret.txt"
    with pytest.raises(AssetError, match="/buffers/0/uri: '../secret.txt' leads outside"):
        load_gltf_morph(write(place, doc))
    doc = base_doc()
    doc["meshes"][0]["primitives"][0]["targets"] = [{"POSITION": 0}]
    doc["nodes"][1]["children"] = [0]
    with pytest.raises(AssetError, match="cycle"):
        load_gltf_morph(write(place, doc))
    doc["nodes"][1]["children"] = []
    assert load_gltf_morph(write(place, doc)).names == ("target0",)


def _paths(node, prefix=()):
    if prefix:
        yield prefix
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        if key != "uri":
            yield from _paths(value, prefix + (key,))


def test_any_field_set_to_nonsense_is_a_format_error_or_imports(place):
    """Every field of the valid file in turn removed or set to -1, 2^40, 1.5, "x", null or []:
    import_gltf either works or raises GltfFormatError (never another exception)."""
    source = place / "model" / "f.gltf"
    for path in list(_paths(base_doc())):
        for value in ("DELETE", -1, 2 ** 40, 1.5, "x", None, []):
            doc = base_doc()
            target = doc
            for key in path[:-1]:
                target = target[key]
            if value == "DELETE":
                del target[path[-1]]
            else:
                target[path[-1]] = value
            source.write_text(json.dumps(doc))
            try:
                import_gltf(source, place / "out" / "p.animproj")
            except GltfFormatError:
                pass
            except Exception as exc:   # noqa: BLE001 - the point of the test
                pytest.fail(f"{'/'.join(map(str, path))} = {value!r}: {type(exc).__name__}: {exc}")


def test_each_case_leaves_the_base_file_valid():
    # the cases edit copies; the base itself passes validation
    doc = base_doc()
    validate_gltf(copy.deepcopy(doc))
    assert doc == base_doc()
