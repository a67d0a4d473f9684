"""Reading glTF files: the whole JSON checked before anything is read, then buffers, accessors and images.

Every index, count and uri is validated against its array, buffer view and buffer before any
allocation (``validate_gltf``); external uris must be relative references resolving to regular
files inside the glTF file's folder, size-capped; the GLB container's chunk lengths are checked.
Every problem is a :class:`GltfFormatError` naming the JSON pointer of the offending field.
"""

from __future__ import annotations

import base64
import json
import os
import re
import stat
import struct
from pathlib import Path
from typing import Any
from urllib.parse import unquote, unquote_to_bytes

import numpy as np

from animeditor.io.gltf.buffer import (_BIN_CHUNK, _DTYPES, _JSON_CHUNK, _WIDTH, UNSIGNED_BYTE, UNSIGNED_INT,
                                       UNSIGNED_SHORT)


class GltfFormatError(ValueError):
    """A glTF/GLB file this reader cannot use; the message says what was expected and found."""


# ---------------------------------------------------------------------------- reading
# A file from the internet is read safely by construction: read_gltf checks the whole JSON
# (validate_gltf: every index against its array, every accessor's count × element size against
# its bufferView and every bufferView against its buffer, the node hierarchy, every uri) before
# it reads any buffer or allocates any array, and external files are read only from inside the
# glTF file's folder (read_uri_file). Every problem is a GltfFormatError naming the JSON pointer.
MAX_FILE_BYTES = 2 << 30          # the glTF file, and all its buffers together
MAX_IMAGE_FILE_BYTES = 256 << 20  # one image file
MAX_ACCESSOR_VALUES = 1 << 27     # count × components of one accessor (1 GiB as float64)
_COMPONENTS = {**_DTYPES, 5120: np.dtype("i1"), 5122: np.dtype("<i2")}
_ACCESSOR_WIDTH = {**_WIDTH, "MAT2": 4, "MAT3": 9}
_ARRAYS = ("accessors", "animations", "buffers", "bufferViews", "cameras", "images", "materials", "meshes",
           "nodes", "samplers", "scenes", "skins", "textures")
_FLOAT32_MAX = float(np.finfo(np.float32).max)
_SCHEME = re.compile(r"[A-Za-z][A-Za-z0-9+.\-]*:")
_TEXTURE_INFOS = ("baseColorTexture", "metallicRoughnessTexture")
_MATERIAL_TEXTURES = ("normalTexture", "occlusionTexture", "emissiveTexture")


class GltfMissingFileError(GltfFormatError):
    """A relative uri naming a file that is not in the glTF file's folder."""


def _show(value: Any) -> str:
    """A JSON value as a short, one-line text for a message."""
    try:
        text = json.dumps(value)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _escape(key: Any) -> str:
    """A JSON pointer's reference token (control characters shown as escapes: a message is one line)."""
    token = str(key).replace("~", "~0").replace("/", "~1")
    return re.sub(r"[\x00-\x1f\x7f]", lambda m: f"\\x{ord(m.group()):02x}", token)


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _finite(x: Any) -> bool:
    """A JSON number a float32 can hold (glTF's numbers are float32; larger ones overflow the math)."""
    return isinstance(x, (int, float)) and not isinstance(x, bool) and abs(x) <= _FLOAT32_MAX


def _whole(value: Any, pointer: str, minimum: int = 0, maximum: int | None = None) -> int:
    if not _is_int(value) or value < minimum or (maximum is not None and value > maximum):
        span = f"from {minimum} to {maximum}" if maximum is not None else f"≥ {minimum}"
        raise GltfFormatError(f"{pointer}: expected a whole number {span}; found {_show(value)}")
    return value


def _index(value: Any, pointer: str, of: str, count: int) -> int:
    if not _is_int(value) or not 0 <= value < count:
        span = f"0..{count - 1}" if count else "there are none"
        raise GltfFormatError(f"{pointer}: {_show(value)} is not an index of {of} ({span})")
    return value


def _array(gltf: dict, name: str) -> list:
    value = gltf.get(name, [])
    return value if isinstance(value, list) else []


def _element_size(acc: dict) -> int:
    return _COMPONENTS[acc["componentType"]].itemsize * _ACCESSOR_WIDTH[acc["type"]]


def _view_span(gltf: dict, index: Any, pointer: str) -> tuple[int, int, int, int]:
    """(buffer, first byte, byte length, byte stride or 0) of bufferView ``index``, checked."""
    views = _array(gltf, "bufferViews")
    index = _index(index, pointer, "bufferViews", len(views))
    view, where = views[index], f"/bufferViews/{index}"
    if not isinstance(view, dict):
        raise GltfFormatError(f"{where}: expected an object; found {_show(view)}")
    buffers = _array(gltf, "buffers")
    buffer = _index(view.get("buffer"), f"{where}/buffer", "buffers", len(buffers))
    offset = _whole(view.get("byteOffset", 0), f"{where}/byteOffset")
    length = _whole(view.get("byteLength"), f"{where}/byteLength")
    stride = _whole(view.get("byteStride", 0), f"{where}/byteStride", 0, 252) if "byteStride" in view else 0
    if "byteStride" in view and (stride < 4 or stride % 4):
        raise GltfFormatError(f"{where}/byteStride: expected a multiple of 4 from 4 to 252; found {stride}")
    declared = buffers[buffer].get("byteLength") if isinstance(buffers[buffer], dict) else None
    declared = _whole(declared, f"/buffers/{buffer}/byteLength")
    if offset + length > declared:
        raise GltfFormatError(f"{where}: bytes {offset}..{offset + length} lie past the end of buffer {buffer} "
                              f"({declared} bytes)")
    return buffer, offset, length, stride


def _fits(pointer: str, what: str, start: int, needed: int, view: int, length: int) -> None:
    if start + needed > length:
        raise GltfFormatError(f"{pointer}: {what} need bytes {start}..{start + needed} of bufferView {view}, "
                              f"which has {length}")


def _accessor_layout(gltf: dict, index: Any) -> dict:
    """Accessor ``index`` checked against its bufferView (and its sparse part against theirs):
    dtype, width, count and, with a bufferView, the buffer, first byte, stride and element size."""
    accessors = _array(gltf, "accessors")
    index = _index(index, "accessor", "accessors", len(accessors))
    acc, where = accessors[index], f"/accessors/{index}"
    if not isinstance(acc, dict):
        raise GltfFormatError(f"{where}: expected an object; found {_show(acc)}")
    if not _is_int(acc.get("componentType")) or acc["componentType"] not in _COMPONENTS:
        raise GltfFormatError(f"{where}/componentType: expected one of {', '.join(map(str, sorted(_COMPONENTS)))}; "
                              f"found {_show(acc.get('componentType'))}")
    if not isinstance(acc.get("type"), str) or acc["type"] not in _ACCESSOR_WIDTH:
        raise GltfFormatError(f"{where}/type: expected one of {', '.join(_ACCESSOR_WIDTH)}; found {_show(acc.get('type'))}")
    dtype, width = _COMPONENTS[acc["componentType"]], _ACCESSOR_WIDTH[acc["type"]]
    count = _whole(acc.get("count"), f"{where}/count")
    if count * width > MAX_ACCESSOR_VALUES:
        raise GltfFormatError(f"{where}/count: {count} {acc['type']} elements are {count * width} values; "
                              f"at most {MAX_ACCESSOR_VALUES} are read")
    element = dtype.itemsize * width
    out = {"dtype": dtype, "width": width, "count": count, "element": element, "buffer": None}
    offset = _whole(acc.get("byteOffset", 0), f"{where}/byteOffset")
    if "bufferView" in acc:
        buffer, start, length, stride = _view_span(gltf, acc["bufferView"], f"{where}/bufferView")
        if stride and stride < element:
            raise GltfFormatError(f"{where}: its {element}-byte elements overlap: /bufferViews/{acc['bufferView']}"
                                  f"/byteStride is {stride}")
        stride = stride or element
        needed = (count - 1) * stride + element if count else 0
        _fits(f"{where}/count", f"{count} elements of {element} bytes {stride} bytes apart", offset, needed,
              acc["bufferView"], length)
        out.update(buffer=buffer, start=start + offset, stride=stride)
    if "sparse" in acc:
        sparse, sw = acc["sparse"], f"{where}/sparse"
        if not isinstance(sparse, dict):
            raise GltfFormatError(f"{sw}: expected an object; found {_show(sparse)}")
        n = _whole(sparse.get("count"), f"{sw}/count", 1, count)
        parts = {}
        for key in ("indices", "values"):
            part = sparse.get(key)
            if not isinstance(part, dict):
                raise GltfFormatError(f"{sw}/{key}: expected an object; found {_show(part)}")
            if key == "indices":
                if not _is_int(part.get("componentType")) \
                        or part["componentType"] not in (UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT):
                    raise GltfFormatError(f"{sw}/indices/componentType: expected 5121, 5123 or 5125; "
                                          f"found {_show(part.get('componentType'))}")
                part_dtype, part_width = _DTYPES[part["componentType"]], 1
            else:
                part_dtype, part_width = dtype, width
            buffer, start, length, _ = _view_span(gltf, part.get("bufferView"), f"{sw}/{key}/bufferView")
            part_offset = _whole(part.get("byteOffset", 0), f"{sw}/{key}/byteOffset")
            _fits(f"{sw}/{key}", f"{n} {key}", part_offset, n * part_dtype.itemsize * part_width,
                  part["bufferView"], length)
            parts[key] = (buffer, start + part_offset, part_dtype)
        out["sparse"] = (n, parts["indices"], parts["values"])
    return out


def _relative_parts(uri: Any, pointer: str) -> list[str]:
    """The path segments of a relative uri that stays inside the glTF file's folder."""
    if not isinstance(uri, str) or not uri:
        raise GltfFormatError(f"{pointer}: expected a uri; found {_show(uri)}")
    if _SCHEME.match(uri):
        raise GltfFormatError(f"{pointer}: {uri[:60]!r} is an absolute URI; only data: URIs and files in the "
                              f"glTF file's folder are read")
    try:
        path = unquote(uri, errors="strict")
    except UnicodeDecodeError:
        raise GltfFormatError(f"{pointer}: {uri[:60]!r} is not percent-encoded UTF-8") from None
    if "\0" in path or "\\" in path:
        raise GltfFormatError(f"{pointer}: {uri[:60]!r} holds a NUL or a backslash; expected a relative path with '/'")
    if path.startswith("/"):
        raise GltfFormatError(f"{pointer}: {uri[:60]!r} is an absolute path; only files in the glTF file's "
                              f"folder are read")
    parts: list[str] = []
    for segment in path.split("/"):
        if segment in ("", "."):
            continue
        if segment == "..":
            if not parts:
                raise GltfFormatError(f"{pointer}: {uri[:60]!r} leads outside the glTF file's folder; only files "
                                      f"in it are read")
            parts.pop()
        else:
            parts.append(segment)
    if not parts:
        raise GltfFormatError(f"{pointer}: {uri[:60]!r} names no file")
    return parts


def _read_regular(path: Path, limit: int, what: str, *, nofollow: bool, exact: int | None = None) -> bytes:
    """A regular file's bytes (``exact``: only its first ``exact`` bytes, which it must have), refusing
    devices, fifos, directories and files over ``limit`` bytes before reading anything. ``what``
    begins each message ("x.gltf:", "/buffers/0/uri: 'a.bin'")."""
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0)
    if nofollow:
        flags |= getattr(os, "O_NOFOLLOW", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise GltfMissingFileError(f"{what} there is no such file") from None
    except OSError as exc:
        raise GltfFormatError(f"{what} cannot read ({exc.strerror or exc})") from None
    with os.fdopen(fd, "rb") as f:
        size = os.fstat(fd).st_size
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise GltfFormatError(f"{what} is not a regular file")
        wanted = size if exact is None else exact
        if wanted > limit:
            raise GltfFormatError(f"{what} is {wanted} bytes; at most {limit} are read")
        if size < wanted:
            raise GltfFormatError(f"{what} holds {size} bytes; its byteLength says {wanted}")
        try:
            data = f.read(wanted + (exact is None))
        except OSError as exc:
            raise GltfFormatError(f"{what} cannot read ({exc.strerror or exc})") from None
    if len(data) > wanted:
        raise GltfFormatError(f"{what} grew while it was read")
    return data


def read_uri_file(base_dir: str | Path, uri: str, pointer: str, limit: int, exact: int | None = None) -> bytes:
    """The bytes of the file a relative ``uri`` names inside ``base_dir`` (after resolving every link:
    nothing outside the folder is read); a regular file of at most ``limit`` bytes (``exact``: its first
    ``exact`` bytes). GltfMissingFileError when there is no such file."""
    parts = _relative_parts(uri, pointer)
    base = Path(base_dir).resolve()
    where = f"{pointer}: {uri[:60]!r}"
    try:
        real = base.joinpath(*parts).resolve(strict=True)
    except FileNotFoundError:
        raise GltfMissingFileError(f"{where}: no such file in {base}") from None
    except (OSError, RuntimeError) as exc:
        raise GltfFormatError(f"{where} cannot be read ({getattr(exc, 'strerror', None) or exc})") from None
    if not real.is_relative_to(base):
        raise GltfFormatError(f"{where} is a link leading outside the glTF file's folder; only files in it are read")
    if not real.is_file():   # not even opened: a device, fifo or folder (checked again once open)
        raise GltfFormatError(f"{where} is not a regular file")
    return _read_regular(real, limit, where, nofollow=True, exact=exact)


def data_uri_bytes(uri: str, pointer: str) -> bytes:
    """The bytes of a ``data:`` URI (base64 or percent-encoded)."""
    header, comma, payload = uri.partition(",")
    if not comma:
        raise GltfFormatError(f"{pointer}: the data: URI has no ',' before its data")
    if header.lower().endswith(";base64"):
        try:
            return base64.b64decode(payload)
        except ValueError as exc:
            raise GltfFormatError(f"{pointer}: is not a valid base64 data URI ({exc})") from None
    return unquote_to_bytes(payload)


class _Validator:
    """Checks a glTF JSON's structure, indices, counts and uris (not yet its buffers' bytes)."""

    def __init__(self, gltf: dict) -> None:
        self.gltf = gltf
        for name in _ARRAYS:
            value = gltf.get(name, [])
            if not isinstance(value, list):
                raise GltfFormatError(f"/{name}: expected an array; found {_show(value)}")
            for i, item in enumerate(value):
                if not isinstance(item, dict):
                    raise GltfFormatError(f"/{name}/{i}: expected an object; found {_show(item)}")
                if not isinstance(item.get("name", ""), str):
                    raise GltfFormatError(f"/{name}/{i}/name: expected a string; found {_show(item['name'])}")
        self.n = {name: len(gltf.get(name, [])) for name in _ARRAYS}

    def index(self, value: Any, pointer: str, of: str) -> int:
        return _index(value, pointer, of, self.n[of])

    def optional(self, obj: dict, key: str, pointer: str, of: str) -> None:
        if key in obj:
            self.index(obj[key], f"{pointer}/{_escape(key)}", of)

    @staticmethod
    def obj(parent: dict, key: str, pointer: str, required: bool = False) -> dict:
        value = parent.get(key, None if required else {})
        if not isinstance(value, dict):
            raise GltfFormatError(f"{pointer}/{_escape(key)}: expected an object; found {_show(value)}")
        return value

    @staticmethod
    def array(parent: dict, key: str, pointer: str, required: bool = False) -> list:
        value = parent.get(key, None if required else [])
        if not isinstance(value, list):
            raise GltfFormatError(f"{pointer}/{_escape(key)}: expected an array; found {_show(value)}")
        return value

    @staticmethod
    def numbers(parent: dict, key: str, pointer: str, n: int | None = None) -> None:
        if key not in parent:
            return
        value, where = parent[key], f"{pointer}/{_escape(key)}"
        if not isinstance(value, list) or (n is not None and len(value) != n) or not all(map(_finite, value)):
            size = f"{n} " if n is not None else ""
            raise GltfFormatError(f"{where}: expected an array of {size}numbers within float32's range; "
                                  f"found {_show(value)}")

    @staticmethod
    def number(parent: dict, key: str, pointer: str, positive: bool = False) -> None:
        if key not in parent:
            return
        x = parent[key]
        if not _finite(x) or (positive and x <= 0):
            kind = "a positive number" if positive else "a number"
            raise GltfFormatError(f"{pointer}/{_escape(key)}: expected {kind}; found {_show(x)}")

    def run(self) -> None:
        g = self.gltf
        self.asset()
        total = 0
        for i, buf in enumerate(g.get("buffers", [])):
            total += _whole(buf.get("byteLength"), f"/buffers/{i}/byteLength")
            if "uri" in buf:
                self.uri(buf["uri"], f"/buffers/{i}/uri")
        if total > MAX_FILE_BYTES:
            raise GltfFormatError(f"/buffers: their byteLengths add up to {total} bytes; at most {MAX_FILE_BYTES} "
                                  f"are read")
        for i in range(self.n["bufferViews"]):
            _view_span(g, i, f"/bufferViews/{i}")
        for i in range(self.n["accessors"]):
            _accessor_layout(g, i)
        self.meshes()
        self.nodes()
        for i, scene in enumerate(g.get("scenes", [])):
            for k, node in enumerate(self.array(scene, "nodes", f"/scenes/{i}")):
                self.index(node, f"/scenes/{i}/nodes/{k}", "nodes")
        if "scene" in g:
            self.index(g["scene"], "/scene", "scenes")
        for i, camera in enumerate(g.get("cameras", [])):
            if camera.get("type") == "perspective":
                p = self.obj(camera, "perspective", f"/cameras/{i}", required=True)
                for key in ("yfov", "znear", "zfar"):
                    if key in ("yfov", "znear") and key not in p:
                        raise GltfFormatError(f"/cameras/{i}/perspective: has no {key!r}")
                    self.number(p, key, f"/cameras/{i}/perspective", positive=True)
            elif camera.get("type") == "orthographic":
                o = self.obj(camera, "orthographic", f"/cameras/{i}", required=True)
                for key in ("xmag", "ymag", "znear", "zfar"):
                    if key not in o:
                        raise GltfFormatError(f"/cameras/{i}/orthographic: has no {key!r}")
                    self.number(o, key, f"/cameras/{i}/orthographic")
                if not 0 <= o["znear"] < o["zfar"] or o["xmag"] == 0 or o["ymag"] == 0:
                    raise GltfFormatError(f"/cameras/{i}/orthographic: expected 0 <= znear < zfar and non-zero "
                                          f"xmag, ymag; found {_show(o)}")
        for i, image in enumerate(g.get("images", [])):
            if "bufferView" in image:
                self.index(image["bufferView"], f"/images/{i}/bufferView", "bufferViews")
            elif "uri" in image:
                self.uri(image["uri"], f"/images/{i}/uri")
            else:
                raise GltfFormatError(f"/images/{i}: has neither a uri nor a bufferView")
        for i, texture in enumerate(g.get("textures", [])):
            self.optional(texture, "source", f"/textures/{i}", "images")
            self.optional(texture, "sampler", f"/textures/{i}", "samplers")
        for i, sampler in enumerate(g.get("samplers", [])):
            for key in ("magFilter", "minFilter", "wrapS", "wrapT"):
                if key in sampler:
                    _whole(sampler[key], f"/samplers/{i}/{key}")
        self.materials()
        for i, skin in enumerate(g.get("skins", [])):
            for k, joint in enumerate(self.array(skin, "joints", f"/skins/{i}", required=True)):
                self.index(joint, f"/skins/{i}/joints/{k}", "nodes")
            self.optional(skin, "skeleton", f"/skins/{i}", "nodes")
            self.optional(skin, "inverseBindMatrices", f"/skins/{i}", "accessors")
        self.animations()

    def asset(self) -> None:
        asset = self.gltf.get("asset")
        if not isinstance(asset, dict):
            raise GltfFormatError(f"/asset: expected an object; found {_show(asset)}")
        extras = asset.get("extras", {})
        if not isinstance(extras, dict) or "animeditor" not in extras:
            return
        info = self.obj(extras, "animeditor", "/asset/extras")
        self.number(info, "fps", "/asset/extras/animeditor", positive=True)
        self.number(info, "time_shift_s", "/asset/extras/animeditor")
        if isinstance(info.get("frame_range"), list) and len(info["frame_range"]) == 2:
            for k, frame in enumerate(info["frame_range"]):
                _whole(frame, f"/asset/extras/animeditor/frame_range/{k}", -(1 << 31), 1 << 31)

    def uri(self, uri: Any, pointer: str) -> None:
        if isinstance(uri, str) and uri.startswith("data:"):
            if "," not in uri:
                raise GltfFormatError(f"{pointer}: the data: URI has no ',' before its data")
            return
        _relative_parts(uri, pointer)

    def meshes(self) -> None:
        for i, mesh in enumerate(self.gltf.get("meshes", [])):
            where = f"/meshes/{i}"
            for j, primitive in enumerate(self.array(mesh, "primitives", where, required=True)):
                pw = f"{where}/primitives/{j}"
                if not isinstance(primitive, dict):
                    raise GltfFormatError(f"{pw}: expected an object; found {_show(primitive)}")
                for key, accessor in self.obj(primitive, "attributes", pw).items():
                    self.index(accessor, f"{pw}/attributes/{_escape(key)}", "accessors")
                self.optional(primitive, "indices", pw, "accessors")
                self.optional(primitive, "material", pw, "materials")
                if "mode" in primitive:
                    _whole(primitive["mode"], f"{pw}/mode", 0, 6)
                for t, target in enumerate(self.array(primitive, "targets", pw)):
                    if not isinstance(target, dict):
                        raise GltfFormatError(f"{pw}/targets/{t}: expected an object; found {_show(target)}")
                    for key, accessor in target.items():
                        self.index(accessor, f"{pw}/targets/{t}/{_escape(key)}", "accessors")
            self.numbers(mesh, "weights", where)
            self.weights(mesh, where, mesh)

    def weights(self, owner: dict, where: str, mesh: dict) -> None:
        """A mesh's or node's default weights: one per morph target of the mesh's primitives."""
        if "weights" not in owner:
            return
        counts = {len(p.get("targets", [])) for p in mesh.get("primitives", []) if p.get("targets")}
        if counts and counts != {len(owner["weights"])}:
            raise GltfFormatError(f"{where}/weights: {len(owner['weights'])} weights for primitives with "
                                  f"{' or '.join(map(str, sorted(counts)))} morph targets")

    def nodes(self) -> None:
        nodes = self.gltf.get("nodes", [])
        parent: dict[int, tuple[int, int]] = {}   # child: (parent, position in the parent's children)
        for i, node in enumerate(nodes):
            where = f"/nodes/{i}"
            for key, of in (("mesh", "meshes"), ("camera", "cameras"), ("skin", "skins")):
                self.optional(node, key, where, of)
            for key, n in (("matrix", 16), ("translation", 3), ("rotation", 4), ("scale", 3)):
                self.numbers(node, key, where, n)
            self.numbers(node, "weights", where)
            if "mesh" in node:
                self.weights(node, where, self.gltf["meshes"][node["mesh"]])
            if isinstance(node.get("extras"), dict) and "animeditor" in node["extras"]:
                self.obj(node["extras"], "animeditor", f"{where}/extras")
            for k, child in enumerate(self.array(node, "children", where)):
                child = self.index(child, f"{where}/children/{k}", "nodes")
                if child == i:
                    raise GltfFormatError(f"{where}/children/{k}: node {i} is its own child")
                if child in parent:
                    raise GltfFormatError(f"{where}/children/{k}: node {child} is already a child of node "
                                          f"{parent[child][0]}; a node has at most one parent")
                parent[child] = (i, k)
        done: set[int] = set()
        for start in range(len(nodes)):   # with one parent each, a cycle shows walking up from any node of it
            walk: list[int] = []
            node: int | None = start
            while node is not None and node not in done:
                if node in walk:
                    p, k = parent[node]
                    raise GltfFormatError(f"/nodes/{p}/children/{k}: node {node} is an ancestor of node {p}; "
                                          f"the node hierarchy has a cycle")
                walk.append(node)
                node = parent[node][0] if node in parent else None
            done.update(walk)

    def texture_info(self, parent: dict, key: str, pointer: str) -> None:
        if key not in parent:
            return
        info = self.obj(parent, key, pointer)
        where = f"{pointer}/{key}"
        if "index" not in info:
            raise GltfFormatError(f"{where}: has no 'index'")
        self.index(info["index"], f"{where}/index", "textures")
        if "texCoord" in info:
            _whole(info["texCoord"], f"{where}/texCoord")
        extensions = self.obj(info, "extensions", where)
        if "KHR_texture_transform" in extensions:
            transform = self.obj(extensions, "KHR_texture_transform", f"{where}/extensions")
            tw = f"{where}/extensions/KHR_texture_transform"
            self.numbers(transform, "offset", tw, 2)
            self.numbers(transform, "scale", tw, 2)
            self.number(transform, "rotation", tw)

    def materials(self) -> None:
        for i, material in enumerate(self.gltf.get("materials", [])):
            where = f"/materials/{i}"
            pbr = self.obj(material, "pbrMetallicRoughness", where)
            self.numbers(pbr, "baseColorFactor", f"{where}/pbrMetallicRoughness", 4)
            for key in _TEXTURE_INFOS:
                self.texture_info(pbr, key, f"{where}/pbrMetallicRoughness")
            for key in _MATERIAL_TEXTURES:
                self.texture_info(material, key, where)
            self.obj(material, "extensions", where)

    def animations(self) -> None:
        for a, animation in enumerate(self.gltf.get("animations", [])):
            where = f"/animations/{a}"
            samplers = self.array(animation, "samplers", where, required=True)
            for s, sampler in enumerate(samplers):
                sw = f"{where}/samplers/{s}"
                if not isinstance(sampler, dict):
                    raise GltfFormatError(f"{sw}: expected an object; found {_show(sampler)}")
                for key in ("input", "output"):
                    if key not in sampler:
                        raise GltfFormatError(f"{sw}: has no {key!r}")
                    self.index(sampler[key], f"{sw}/{key}", "accessors")
            for c, channel in enumerate(self.array(animation, "channels", where, required=True)):
                cw = f"{where}/channels/{c}"
                if not isinstance(channel, dict):
                    raise GltfFormatError(f"{cw}: expected an object; found {_show(channel)}")
                _index(channel.get("sampler"), f"{cw}/sampler", f"{where}/samplers", len(samplers))
                target = self.obj(channel, "target", cw, required=True)
                self.optional(target, "node", f"{cw}/target", "nodes")
                if not isinstance(target.get("path"), str):
                    raise GltfFormatError(f"{cw}/target/path: expected a string; found {_show(target.get('path'))}")
                extensions = self.obj(target, "extensions", f"{cw}/target")
                if "KHR_animation_pointer" in extensions:
                    pointer = self.obj(extensions, "KHR_animation_pointer", f"{cw}/target/extensions")
                    if not isinstance(pointer.get("pointer", ""), str):
                        raise GltfFormatError(f"{cw}/target/extensions/KHR_animation_pointer/pointer: expected a "
                                              f"string; found {_show(pointer.get('pointer'))}")


def validate_gltf(gltf: dict) -> None:
    """Check a glTF JSON (with an ``asset``) before anything of it is read: every index of another
    array in range (not negative, a whole number), every accessor within its bufferView and every
    bufferView within its buffer, a node hierarchy of trees (one parent each, no cycles), every
    external uri a relative path inside the file's folder. GltfFormatError naming the JSON pointer."""
    _Validator(gltf).run()


def read_gltf(path: str | Path) -> tuple[dict, list[bytes]]:
    """The JSON (validated: :func:`validate_gltf`) and the bytes of every buffer of a ``.glb`` or
    ``.gltf`` file; external buffers are read from inside the file's folder only."""
    path = Path(path)
    data = _read_regular(path, MAX_FILE_BYTES, f"{path}:", nofollow=False)
    if data[:4] == b"glTF":
        gltf, bin_chunk = _parse_glb(path, data)
    else:
        gltf = _json(path, data, "expected a GLB container or glTF JSON; found neither")
        bin_chunk = None
    if not isinstance(gltf, dict) or not isinstance(gltf.get("asset"), dict):
        raise GltfFormatError(f"{path}: expected a glTF object with an 'asset' entry")
    version = str(gltf["asset"].get("version", ""))
    if not version.startswith("2."):
        raise GltfFormatError(f"{path}: expected glTF version 2.x; found {version or 'no version'!r}")
    validate_gltf(gltf)
    buffers = []
    for i, buf in enumerate(gltf.get("buffers", [])):
        uri, length, where = buf.get("uri"), buf["byteLength"], f"/buffers/{i}"
        if uri is None:
            if i != 0 or bin_chunk is None:
                raise GltfFormatError(f"{where}: has no uri and there is no GLB binary chunk for it")
            buffers.append(bin_chunk)
        elif uri.startswith("data:"):
            buffers.append(data_uri_bytes(uri, f"{where}/uri"))
        else:
            buffers.append(read_uri_file(path.absolute().parent, uri, f"{where}/uri", MAX_FILE_BYTES, exact=length))
        if len(buffers[-1]) < length:
            raise GltfFormatError(f"{where}: holds {len(buffers[-1])} bytes; its byteLength says {length}")
    return gltf, buffers


def _json(path: Path, data: bytes, what: str) -> Any:
    try:
        return json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        reason = "nested too deeply" if isinstance(exc, RecursionError) else str(exc)
        raise GltfFormatError(f"{path}: {what} ({reason})") from None


def _parse_glb(path: Path, data: bytes) -> tuple[dict, bytes | None]:
    if len(data) < 20:
        raise GltfFormatError(f"{path}: a GLB file needs at least 20 bytes; found {len(data)}")
    magic, version, length = struct.unpack_from("<III", data, 0)
    if version != 2:
        raise GltfFormatError(f"{path}: expected GLB version 2; found {version}")
    if length > len(data):
        raise GltfFormatError(f"{path}: the GLB header says {length} bytes; the file has {len(data)}")
    offset, gltf, binary, n = 12, None, None, 0
    while offset < length:
        if offset + 8 > length:
            raise GltfFormatError(f"{path}: the GLB file ends inside the header of chunk {n} (byte {offset} of {length})")
        size, kind = struct.unpack_from("<II", data, offset)
        if offset + 8 + size > length:
            raise GltfFormatError(f"{path}: GLB chunk {n} at byte {offset} says it holds {size} bytes; "
                                  f"only {length - offset - 8} follow")
        body = data[offset + 8: offset + 8 + size]
        if n == 0 and kind != _JSON_CHUNK:
            raise GltfFormatError(f"{path}: the first GLB chunk must be JSON; found chunk type {kind:#010x}")
        if kind == _JSON_CHUNK and gltf is None:
            gltf = _json(path, body.rstrip(b"\0"), "the GLB JSON chunk is not valid JSON")
        elif kind == _BIN_CHUNK and binary is None:
            binary = body
        offset += 8 + size
        n += 1
    if gltf is None:
        raise GltfFormatError(f"{path}: the GLB file has no JSON chunk")
    return gltf, binary


def read_accessor(gltf: dict, buffers: list[bytes], index: int) -> np.ndarray:
    """Accessor ``index`` as an (count, width) float64 array (normalised integers mapped to [0, 1];
    sparse accessors applied); checked against its bufferView before anything is allocated."""
    layout = _accessor_layout(gltf, index)
    acc, where = gltf["accessors"][index], f"/accessors/{index}"
    dtype, width, count, element = layout["dtype"], layout["width"], layout["count"], layout["element"]

    def raw(buffer: int, needed: int) -> bytes:
        if buffer >= len(buffers) or needed > len(buffers[buffer]):
            raise GltfFormatError(f"{where} reaches byte {needed} of buffer {buffer}, which holds "
                                  f"{len(buffers[buffer]) if buffer < len(buffers) else 0}")
        return buffers[buffer]

    out = np.zeros((count, width), dtype=np.float64)
    if layout["buffer"] is not None and count:
        start, stride = layout["start"], layout["stride"]
        needed = start + (count - 1) * stride + element
        data = raw(layout["buffer"], needed)
        rows = np.lib.stride_tricks.as_strided(np.frombuffer(data, dtype=np.uint8, count=needed - start,
                                                             offset=start),
                                               shape=(count, element), strides=(stride, 1))
        out[:] = np.ascontiguousarray(rows).view(dtype).reshape(count, width)
    if "sparse" in layout:
        n, (ib, istart, idtype), (vb, vstart, _) = layout["sparse"]
        idx = np.frombuffer(raw(ib, istart + n * idtype.itemsize), dtype=idtype, count=n, offset=istart)
        if idx.size and int(idx.max()) >= count:
            raise GltfFormatError(f"{where}/sparse/indices: index {int(idx.max())} is past the accessor's "
                                  f"{count} elements")
        vals = np.frombuffer(raw(vb, vstart + n * element), dtype=dtype, count=n * width, offset=vstart)
        out[idx.astype(np.intp)] = vals.reshape(n, width)
    if dtype.kind == "f" and not np.all(np.isfinite(out)):
        raise GltfFormatError(f"{where}: holds NaN or infinite values")
    if acc.get("normalized") and dtype.kind in "iu":
        out /= float(np.iinfo(dtype).max)
        out = np.maximum(out, -1.0)
    return out


def read_attribute(gltf: dict, buffers: list[bytes], index: int, width: int, count: int | None,
                   where: str) -> np.ndarray:
    """An accessor that must hold ``count`` (any number: None) elements of ``width`` values each;
    a :class:`GltfFormatError` naming ``where`` (a JSON pointer) otherwise."""
    values = read_accessor(gltf, buffers, index)
    if values.shape[1] != width or (count is not None and values.shape[0] != count):
        wanted = f"{count} elements" if count is not None else "elements"
        raise GltfFormatError(f"{where}: expected {wanted} of {width} values; accessor {index} has "
                              f"{values.shape[0]} of {values.shape[1]}")
    return values


def read_image_bytes(gltf: dict, buffers: list[bytes], image_index: int, base_dir: Path | None) -> bytes:
    """The encoded bytes of image ``image_index`` (still to be decoded): from its bufferView, its
    ``data:`` URI or the file its uri names inside ``base_dir``. GltfMissingFileError for no such file."""
    images = _array(gltf, "images")
    image_index = _index(image_index, "image", "images", len(images))
    image, where = images[image_index], f"/images/{image_index}"
    if "bufferView" in image:
        buffer, start, length, _ = _view_span(gltf, image["bufferView"], f"{where}/bufferView")
        if start + length > len(buffers[buffer]):
            raise GltfFormatError(f"{where}: its bufferView reaches past the end of buffer {buffer}")
        return bytes(buffers[buffer][start: start + length])
    uri = image.get("uri")
    if not isinstance(uri, str):
        raise GltfFormatError(f"{where}: has neither a uri nor a bufferView")
    if uri.startswith("data:"):
        return data_uri_bytes(uri, f"{where}/uri")
    if base_dir is None:
        raise GltfFormatError(f"{where}: refers to {uri[:60]!r}, but there is no folder to read it from")
    return read_uri_file(base_dir, uri, f"{where}/uri", MAX_IMAGE_FILE_BYTES)


__all__ = ["MAX_ACCESSOR_VALUES", "MAX_FILE_BYTES", "MAX_IMAGE_FILE_BYTES", "GltfFormatError", "GltfMissingFileError",
           "data_uri_bytes", "read_accessor", "read_attribute", "read_gltf", "read_image_bytes", "read_uri_file", "validate_gltf"]
