"""A tiny builder of glTF files for tests: numpy arrays as accessors in one external buffer."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

_TYPES = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4", 16: "MAT4"}


class GltfFile:
    def __init__(self) -> None:
        self.gltf: dict = {"asset": {"version": "2.0", "generator": "test"}, "scene": 0, "scenes": [{"nodes": []}],
                           "nodes": [], "accessors": [], "bufferViews": []}
        self.data = bytearray()

    def accessor(self, values, indices: bool = False, bounds: bool = False) -> int:
        a = np.asarray(values)
        if indices:
            a = a.astype(np.uint32).reshape(-1)
            ctype = 5125
        else:
            a = a.astype(np.float32)
            ctype = 5126
        width = 1 if a.ndim == 1 else a.shape[1]
        while len(self.data) % 4:
            self.data.append(0)
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": a.nbytes}
        if indices:
            view["target"] = 34963
        self.data += a.tobytes()
        self.gltf["bufferViews"].append(view)
        acc = {"bufferView": len(self.gltf["bufferViews"]) - 1, "componentType": ctype,
               "count": int(a.shape[0]), "type": _TYPES[width]}
        if bounds:
            flat = a.reshape(a.shape[0], -1)
            acc["min"] = [float(x) for x in flat.min(axis=0)]
            acc["max"] = [float(x) for x in flat.max(axis=0)]
        self.gltf["accessors"].append(acc)
        return len(self.gltf["accessors"]) - 1

    def node(self, root: bool = True, **fields) -> int:
        self.gltf["nodes"].append(fields)
        index = len(self.gltf["nodes"]) - 1
        if root:
            self.gltf["scenes"][0]["nodes"].append(index)
        return index

    def add(self, kind: str, entry: dict) -> int:
        self.gltf.setdefault(kind, []).append(entry)
        return len(self.gltf[kind]) - 1

    def sampler(self, animation: dict, times, values, interpolation: str = "LINEAR") -> int:
        animation.setdefault("samplers", []).append(
            {"input": self.accessor(np.asarray(times), bounds=True), "output": self.accessor(values),
             "interpolation": interpolation})
        return len(animation["samplers"]) - 1

    def write(self, path: Path) -> Path:
        path = Path(path)
        gltf = dict(self.gltf)
        gltf["buffers"] = [{"byteLength": len(self.data), "uri": path.stem + ".bin"}]
        if not gltf.get("animations"):
            gltf.pop("animations", None)
        (path.parent / (path.stem + ".bin")).write_bytes(bytes(self.data))
        path.write_text(json.dumps(gltf))
        return path


def pointer_target(pointer: str) -> dict:
    return {"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": pointer}}}


def quad_primitive(f: GltfFile, x0: float, material: int | None = None, targets: int = 0) -> dict:
    """A unit quad at x0..x0+1 in the XY plane (normals +Z, uvs) as a primitive."""
    positions = np.array([[x0, 0, 0], [x0 + 1, 0, 0], [x0 + 1, 1, 0], [x0, 1, 0]], dtype=np.float64)
    primitive: dict = {"attributes": {"POSITION": f.accessor(positions, bounds=True),
                                      "NORMAL": f.accessor(np.tile([0.0, 0.0, 1.0], (4, 1))),
                                      "TEXCOORD_0": f.accessor(np.array([[0, 1], [1, 1], [1, 0], [0, 0]]))},
                       "indices": f.accessor(np.array([0, 1, 2, 0, 2, 3]), indices=True), "mode": 4}
    if material is not None:
        primitive["material"] = material
    if targets:
        primitive["targets"] = [{"POSITION": f.accessor(np.tile([0.0, 0.0, float(t + 1)], (4, 1)), bounds=True)}
                                for t in range(targets)]
    return primitive
