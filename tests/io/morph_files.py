"""Writers of the morph files the io tests read: OBJ, and glTF/GLB with morph targets.

Written here from the glTF 2.0 specification (not by the code under test), so reading them back is
a real check: positions as VEC3 float accessors, targets as displacement accessors (optionally
sparse, optionally only POSITION), names in ``mesh.extras.targetNames``, default ``mesh.weights``.
"""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path

import numpy as np

from animeditor.core.mesh.mesh import Mesh


def write_obj(path: Path, mesh: Mesh) -> Path:
    """Positions, normals and triangles (1-based ``f a//a b//b c//c``)."""
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in mesh.positions]
    lines += [f"vn {x:.9g} {y:.9g} {z:.9g}" for x, y, z in mesh.normals]
    lines += [f"f {a}//{a} {b}//{b} {c}//{c}" for a, b, c in mesh.faces + 1]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


class _Builder:
    def __init__(self) -> None:
        self.blob = bytearray()
        self.views: list[dict] = []
        self.accessors: list[dict] = []

    def _view(self, data: bytes) -> int:
        while len(self.blob) % 4:
            self.blob.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)})
        self.blob += data
        return len(self.views) - 1

    def accessor(self, array: np.ndarray, kind: str, component: int = 5126) -> int:
        dtype = {5126: np.float32, 5125: np.uint32}[component]
        array = np.ascontiguousarray(array, dtype=dtype)
        acc = {"bufferView": self._view(array.tobytes()), "componentType": component, "count": len(array), "type": kind}
        if kind == "VEC3" and component == 5126:
            acc["min"], acc["max"] = array.min(axis=0).tolist(), array.max(axis=0).tolist()
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def sparse(self, array: np.ndarray) -> int:
        """A VEC3 accessor with no bufferView: zeros except the rows that are not, given sparsely."""
        rows = np.flatnonzero(np.any(array != 0, axis=1)).astype(np.uint32)
        acc = {"componentType": 5126, "count": len(array), "type": "VEC3",
               "sparse": {"count": int(len(rows)),
                          "indices": {"bufferView": self._view(rows.tobytes()), "componentType": 5125},
                          "values": {"bufferView": self._view(np.ascontiguousarray(array[rows], np.float32).tobytes())}}}
        self.accessors.append(acc)
        return len(self.accessors) - 1


def write_gltf(path: Path, base: Mesh, targets: list[tuple[str, Mesh]], *, weights=None, glb: bool = False,
               sparse: bool = False, normals: bool = True, translation=None, names: bool = True) -> Path:
    """A one-mesh glTF (``.gltf`` with an embedded data-URI buffer, or ``.glb``) with morph targets."""
    b = _Builder()
    attributes = {"POSITION": b.accessor(base.positions, "VEC3"), "NORMAL": b.accessor(base.normals, "VEC3")}
    if base.uvs is not None:
        uv = base.uvs.copy()
        uv[:, 1] = 1.0 - uv[:, 1]   # glTF's v points down the image
        attributes["TEXCOORD_0"] = b.accessor(uv, "VEC2")
    gltf_targets = []
    for _, mesh in targets:
        delta = mesh.positions - base.positions
        target = {"POSITION": b.sparse(delta) if sparse else b.accessor(delta, "VEC3")}
        if normals:
            target["NORMAL"] = b.accessor(mesh.normals - base.normals, "VEC3")
        gltf_targets.append(target)
    indices = b.accessor(base.faces.reshape(-1), "SCALAR", 5125)
    mesh_spec: dict = {"name": base.name or "mesh",
                       "primitives": [{"attributes": attributes, "indices": indices, "targets": gltf_targets}]}
    if names:
        mesh_spec["extras"] = {"targetNames": [name for name, _ in targets]}
    if weights is not None:
        mesh_spec["weights"] = list(weights)
    node: dict = {"mesh": 0}
    if translation is not None:
        node["translation"] = list(translation)
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [node],
           "meshes": [mesh_spec], "accessors": b.accessors, "bufferViews": b.views,
           "buffers": [{"byteLength": len(b.blob)}]}
    if not glb:
        doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(bytes(b.blob)).decode()
        path.write_text(json.dumps(doc), encoding="utf-8")
        return path
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    blob = bytes(b.blob) + b"\0" * (-len(b.blob) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    path.write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)
    return path
