"""The writing side of glTF's binary: one buffer of aligned buffer views and typed accessors, and the containers.

    GLB: [header: magic 'glTF' | version 2 | total length]  (uint32 little-endian each)
         [chunk: length | 'JSON' | UTF-8 JSON padded with spaces to 4 bytes]
         [chunk: length | 'BIN\\0' | the buffer padded with zeros to 4 bytes]

A ``.gltf`` file embeds the same buffer as a base64 ``data:`` URI, so either form is one
self-contained, deterministic file. Reading files back (checked before anything is allocated) is
``io.gltf.read``'s.
"""


from __future__ import annotations

import base64
import json
import struct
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


__all__ = ["ARRAY_BUFFER", "DATA_URI_PREFIX", "ELEMENT_ARRAY_BUFFER", "FLOAT", "UNSIGNED_BYTE", "UNSIGNED_INT",
           "UNSIGNED_SHORT", "BufferBuilder", "dumps_json", "glb_bytes", "gltf_text"]
