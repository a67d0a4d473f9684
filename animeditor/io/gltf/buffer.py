"""The binary side of glTF: one buffer of aligned buffer views and typed accessors, the GLB
container, and reading both back.

    GLB: [header: magic 'glTF' | version 2 | total length]  (uint32 little-endian each)
         [chunk: length | 'JSON' | UTF-8 JSON padded with spaces to 4 bytes]
         [chunk: length | 'BIN\\0' | the buffer padded with zeros to 4 bytes]

A ``.gltf`` file embeds the same buffer as a base64 ``data:`` URI, so either form is one
self-contained, deterministic file.
"""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path
from typing import Any

import numpy as np

FLOAT, UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT = 5126, 5121, 5123, 5125
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
_DTYPES = {FLOAT: np.dtype("<f4"), UNSIGNED_BYTE: np.dtype("u1"), UNSIGNED_SHORT: np.dtype("<u2"),
           UNSIGNED_INT: np.dtype("<u4")}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
_TYPE_OF_WIDTH = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}
_GLB_MAGIC, _JSON_CHUNK, _BIN_CHUNK = 0x46546C67, 0x4E4F534A, 0x004E4942
DATA_URI_PREFIX = "data:application/octet-stream;base64,"


class GltfFormatError(ValueError):
    """A glTF/GLB file this reader cannot use; the message says what was expected and found."""


class BufferBuilder:
    """Collects buffer views and accessors into one little-endian buffer (views 4-byte aligned)."""

    def __init__(self) -> None:
        self._parts: list[bytes] = []
        self._length = 0
        self.buffer_views: list[dict[str, Any]] = []
        self.accessors: list[dict[str, Any]] = []

    @property
    def byte_length(self) -> int:
        return self._length

    def add_view(self, data: bytes, target: int | None = None) -> int:
        """Append raw bytes as a buffer view; returns its index."""
        pad = (-self._length) % 4
        if pad:
            self._parts.append(b"\0" * pad)
            self._length += pad
        view: dict[str, Any] = {"buffer": 0, "byteOffset": self._length, "byteLength": len(data)}
        if target is not None:
            view["target"] = target
        self._parts.append(bytes(data))
        self._length += len(data)
        self.buffer_views.append(view)
        return len(self.buffer_views) - 1

    def add_accessor(self, array: np.ndarray, component_type: int = FLOAT, *, target: int | None = None,
                     bounds: bool = False, type_name: str | None = None) -> int:
        """Append an (n,) or (n, w) array as an accessor (converted to ``component_type``); with
        ``bounds`` it gets the min/max glTF requires for positions and animation inputs."""
        a = np.asarray(array)
        if a.ndim == 1:
            a = a[:, None]
        if a.ndim != 2 or a.shape[1] not in _TYPE_OF_WIDTH:
            raise ValueError(f"an accessor holds (n,) or (n, 1..4) arrays; got shape {a.shape}")
        data = np.ascontiguousarray(a.astype(_DTYPES[component_type]))
        view = self.add_view(data.tobytes(), target)
        accessor: dict[str, Any] = {"bufferView": view, "componentType": component_type, "count": int(a.shape[0]),
                                    "type": type_name or _TYPE_OF_WIDTH[a.shape[1]]}
        if bounds and a.shape[0]:
            cast = float if component_type == FLOAT else int
            accessor["min"] = [cast(x) for x in data.min(axis=0)]
            accessor["max"] = [cast(x) for x in data.max(axis=0)]
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def data(self) -> bytes:
        """The buffer's bytes (without the GLB padding)."""
        return b"".join(self._parts)


def dumps_json(gltf: dict) -> str:
    """Compact, deterministic JSON (the dict's insertion order; floats as Python's shortest repr)."""
    return json.dumps(gltf, ensure_ascii=False, allow_nan=False, separators=(",", ":"))


def glb_bytes(gltf: dict, binary: bytes) -> bytes:
    """A GLB container holding ``gltf`` (whose buffer 0 must have no uri) and the buffer."""
    text = dumps_json(gltf).encode("utf-8")
    text += b" " * ((-len(text)) % 4)
    chunks = struct.pack("<II", len(text), _JSON_CHUNK) + text
    if binary:
        padded = binary + b"\0" * ((-len(binary)) % 4)
        chunks += struct.pack("<II", len(padded), _BIN_CHUNK) + padded
    return struct.pack("<III", _GLB_MAGIC, 2, 12 + len(chunks)) + chunks


def gltf_text(gltf: dict, binary: bytes) -> bytes:
    """A ``.gltf`` file: the JSON with buffer 0 embedded as a base64 data URI."""
    doc = dict(gltf)
    if binary:
        buffers = [dict(b) for b in doc.get("buffers", [])]
        buffers[0]["uri"] = DATA_URI_PREFIX + base64.b64encode(binary).decode("ascii")
        doc["buffers"] = buffers
    return (json.dumps(doc, ensure_ascii=False, allow_nan=False, indent=1) + "\n").encode("utf-8")


# ---------------------------------------------------------------------------- reading
def read_gltf(path: str | Path) -> tuple[dict, list[bytes]]:
    """The JSON and the bytes of every buffer of a ``.glb`` or ``.gltf`` file."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise GltfFormatError(f"{path}: cannot read ({exc.strerror or exc})") from None
    if data[:4] == b"glTF":
        gltf, bin_chunk = _parse_glb(path, data)
    else:
        try:
            gltf = json.loads(data.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise GltfFormatError(f"{path}: expected a GLB container or glTF JSON; found neither ({exc})") from None
        bin_chunk = None
    if not isinstance(gltf, dict) or not isinstance(gltf.get("asset"), dict):
        raise GltfFormatError(f"{path}: expected a glTF object with an 'asset' entry")
    version = str(gltf["asset"].get("version", ""))
    if not version.startswith("2."):
        raise GltfFormatError(f"{path}: expected glTF version 2.x; found {version or 'no version'!r}")
    buffers = []
    for i, buf in enumerate(gltf.get("buffers", [])):
        uri = buf.get("uri")
        if uri is None:
            if i != 0 or bin_chunk is None:
                raise GltfFormatError(f"{path}: buffers[{i}] has no uri and there is no GLB binary chunk for it")
            buffers.append(bin_chunk)
        elif uri.startswith("data:"):
            try:
                buffers.append(base64.b64decode(uri.split(",", 1)[1]))
            except (IndexError, ValueError) as exc:
                raise GltfFormatError(f"{path}: buffers[{i}].uri is not a valid base64 data URI ({exc})") from None
        else:
            from urllib.parse import unquote

            try:
                buffers.append((path.parent / unquote(uri)).read_bytes())
            except OSError as exc:
                raise GltfFormatError(f"{path}: buffers[{i}].uri {uri!r} cannot be read "
                                      f"({exc.strerror or exc})") from None
        if len(buffers[-1]) < int(buf.get("byteLength", 0)):
            raise GltfFormatError(f"{path}: buffers[{i}] has {len(buffers[-1])} bytes; "
                                  f"byteLength says {buf['byteLength']}")
    return gltf, buffers


def _parse_glb(path: Path, data: bytes) -> tuple[dict, bytes | None]:
    if len(data) < 20:
        raise GltfFormatError(f"{path}: a GLB file needs at least 20 bytes; found {len(data)}")
    magic, version, length = struct.unpack_from("<III", data, 0)
    if version != 2:
        raise GltfFormatError(f"{path}: expected GLB version 2; found {version}")
    if length > len(data):
        raise GltfFormatError(f"{path}: the GLB header says {length} bytes; the file has {len(data)}")
    offset, gltf, binary = 12, None, None
    while offset + 8 <= length:
        size, kind = struct.unpack_from("<II", data, offset)
        body = data[offset + 8: offset + 8 + size]
        if kind == _JSON_CHUNK and gltf is None:
            try:
                gltf = json.loads(body.decode("utf-8"))
            except (UnicodeDecodeError, json.JSONDecodeError) as exc:
                raise GltfFormatError(f"{path}: the GLB JSON chunk is not valid JSON ({exc})") from None
        elif kind == _BIN_CHUNK and binary is None:
            binary = body
        offset += 8 + size
    if gltf is None:
        raise GltfFormatError(f"{path}: the GLB file has no JSON chunk")
    return gltf, binary


def read_accessor(gltf: dict, buffers: list[bytes], index: int) -> np.ndarray:
    """Accessor ``index`` as an (count, width) float64 array (normalised integers mapped to [0, 1];
    sparse accessors applied)."""
    try:
        acc = gltf["accessors"][index]
    except (KeyError, IndexError, TypeError):
        raise GltfFormatError(f"accessor {index} does not exist") from None
    dtype = _DTYPES.get(acc.get("componentType"))
    if dtype is None and acc.get("componentType") in (5120, 5122):
        dtype = np.dtype("i1") if acc["componentType"] == 5120 else np.dtype("<i2")
    width = _WIDTH.get(acc.get("type"))
    if dtype is None or width is None:
        raise GltfFormatError(f"accessors[{index}]: unsupported componentType {acc.get('componentType')!r} "
                              f"or type {acc.get('type')!r}")
    count = int(acc["count"])
    out = np.zeros((count, width), dtype=np.float64)
    if "bufferView" in acc:
        view = gltf["bufferViews"][acc["bufferView"]]
        raw = buffers[view["buffer"]]
        start = int(view.get("byteOffset", 0)) + int(acc.get("byteOffset", 0))
        stride = int(view.get("byteStride", 0)) or dtype.itemsize * width
        element = dtype.itemsize * width
        needed = start + (count - 1) * stride + element if count else start
        if needed > len(raw):
            raise GltfFormatError(f"accessors[{index}] reaches byte {needed} of a {len(raw)}-byte buffer")
        if count:
            rows = np.lib.stride_tricks.as_strided(np.frombuffer(raw, dtype=np.uint8, count=needed - start,
                                                                 offset=start),
                                                   shape=(count, element), strides=(stride, 1))
            out[:] = np.ascontiguousarray(rows).view(dtype).reshape(count, width)
    sparse = acc.get("sparse")
    if sparse:
        n = int(sparse["count"])
        idx_info, val_info = sparse["indices"], sparse["values"]
        idx_view = gltf["bufferViews"][idx_info["bufferView"]]
        idx = np.frombuffer(buffers[idx_view["buffer"]], dtype=_DTYPES[idx_info["componentType"]], count=n,
                            offset=int(idx_view.get("byteOffset", 0)) + int(idx_info.get("byteOffset", 0)))
        val_view = gltf["bufferViews"][val_info["bufferView"]]
        vals = np.frombuffer(buffers[val_view["buffer"]], dtype=dtype, count=n * width,
                             offset=int(val_view.get("byteOffset", 0)) + int(val_info.get("byteOffset", 0)))
        out[idx.astype(np.intp)] = vals.reshape(n, width)
    if acc.get("normalized") and dtype.kind in "iu":
        out /= float(np.iinfo(dtype).max)
        out = np.maximum(out, -1.0)
    return out


def read_image_bytes(gltf: dict, buffers: list[bytes], image_index: int, base_dir: Path | None) -> bytes:
    """The encoded bytes (PNG/JPEG) of image ``image_index``."""
    image = gltf["images"][image_index]
    if "bufferView" in image:
        view = gltf["bufferViews"][image["bufferView"]]
        start = int(view.get("byteOffset", 0))
        return buffers[view["buffer"]][start: start + int(view["byteLength"])]
    uri = image.get("uri", "")
    if uri.startswith("data:"):
        return base64.b64decode(uri.split(",", 1)[1])
    if base_dir is None:
        raise GltfFormatError(f"images[{image_index}] refers to {uri!r}, but there is no folder to read it from")
    from urllib.parse import unquote

    return (base_dir / unquote(uri)).read_bytes()


__all__ = ["ARRAY_BUFFER", "ELEMENT_ARRAY_BUFFER", "FLOAT", "UNSIGNED_BYTE", "UNSIGNED_INT", "UNSIGNED_SHORT",
           "BufferBuilder", "GltfFormatError", "dumps_json", "glb_bytes", "gltf_text", "read_accessor",
           "read_gltf", "read_image_bytes"]
