"""Reading a glTF 2.0 mesh with its morph targets (.gltf with embedded or external buffers, .glb).

trimesh's glTF loader drops morph targets, so this reads the file itself: the JSON (or the GLB's
JSON chunk), the buffers (data URIs, files beside the .gltf, or the GLB's BIN chunk), and the
accessors (any component type, normalised integers, byte strides, sparse accessors). The mesh read
is the first one, in node order, with morph targets; all its triangle primitives are joined. A
target's POSITION and NORMAL accessors are displacements (glTF's definition); a target without
NORMAL leaves the normals as they are. Target names come from ``mesh.extras.targetNames`` (what
Blender and three.js write; made valid and unique as ``gltf_mesh_assets.target_names`` does), else
``target0``, ``target1``... The node's world transform is applied,
as :func:`io.media.meshes.load_mesh` applies it.
"""

from __future__ import annotations

import base64
import json
import struct
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import unquote

import numpy as np

from animeditor.core.mesh.mesh import Mesh
from animeditor.io.gltf.mesh_assets import target_names
from animeditor.io.media.meshes import AssetError

_COMPONENTS = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
_GLB_MAGIC, _JSON_CHUNK, _BIN_CHUNK = 0x46546C67, 0x4E4F534A, 0x004E4942
_TRIANGLES = 4


@dataclass(frozen=True, slots=True, eq=False)
class GltfMorph:
    """A glTF mesh with targets: ``base`` Mesh, ``targets`` ((name, Mesh) per target, the full
    shapes base + displacement), and ``weights`` (k,) the mesh's default weights (zeros if absent)."""

    base: Mesh
    targets: tuple[tuple[str, Mesh], ...]
    weights: tuple[float, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(name for name, _ in self.targets)

    def target(self, name: str) -> Mesh:
        for n, mesh in self.targets:
            if n == name:
                return mesh
        raise KeyError(f"the glTF mesh {self.base.name!r} has no morph target {name!r}; it has {', '.join(self.names)}")


class _File:
    def __init__(self, path: Path) -> None:
        self.path = path
        data = path.read_bytes()
        self.bin: bytes | None = None
        if len(data) >= 12 and struct.unpack_from("<I", data, 0)[0] == _GLB_MAGIC:
            self.doc = self._glb(data)
        else:
            self.doc = json.loads(data.decode("utf-8"))
        self._buffers: dict[int, bytes] = {}

    def _glb(self, data: bytes) -> dict:
        _, version, length = struct.unpack_from("<III", data, 0)
        if version != 2:
            raise ValueError(f"GLB version {version}; expected 2")
        offset, doc = 12, None
        while offset + 8 <= min(length, len(data)):
            size, kind = struct.unpack_from("<II", data, offset)
            chunk = data[offset + 8: offset + 8 + size]
            if kind == _JSON_CHUNK:
                doc = json.loads(chunk.decode("utf-8"))
            elif kind == _BIN_CHUNK and self.bin is None:
                self.bin = chunk
            offset += 8 + size + (-size % 4)
        if doc is None:
            raise ValueError("the GLB has no JSON chunk")
        return doc

    def buffer(self, index: int) -> bytes:
        if index not in self._buffers:
            spec = self.doc["buffers"][index]
            uri = spec.get("uri")
            if uri is None:
                if self.bin is None:
                    raise ValueError(f"buffer {index} has no uri and the file has no GLB BIN chunk")
                data = self.bin
            elif uri.startswith("data:"):
                data = base64.b64decode(uri.split(",", 1)[1])
            else:
                data = (self.path.parent / unquote(uri)).read_bytes()
            if len(data) < spec.get("byteLength", 0):
                raise ValueError(f"buffer {index} holds {len(data)} bytes; its byteLength says {spec['byteLength']}")
            self._buffers[index] = data
        return self._buffers[index]

    def _view(self, index: int, offset: int, count: int, dtype: np.dtype, width: int) -> np.ndarray:
        view = self.doc["bufferViews"][index]
        data = self.buffer(view["buffer"])
        start = view.get("byteOffset", 0) + offset
        item = np.dtype(dtype).itemsize * width
        stride = view.get("byteStride") or item
        if count and start + stride * (count - 1) + item > view.get("byteOffset", 0) + view["byteLength"]:
            raise ValueError(f"an accessor reads past the end of bufferView {index}")
        raw = np.frombuffer(data, dtype=np.uint8, count=stride * (count - 1) + item if count else 0, offset=start)
        if stride == item:
            return raw.view(dtype).reshape(count, width).copy()
        rows = np.lib.stride_tricks.as_strided(raw, shape=(count, item), strides=(stride, 1))
        return np.ascontiguousarray(rows).view(dtype).reshape(count, width)

    def accessor(self, index: int) -> np.ndarray:
        """Returns the accessor as a (count, width) float64 array (normalised integers scaled to ±1)."""
        acc = self.doc["accessors"][index]
        dtype = _COMPONENTS[acc["componentType"]]
        width, count = _WIDTH[acc["type"]], acc["count"]
        if "bufferView" in acc:
            out = self._view(acc["bufferView"], acc.get("byteOffset", 0), count, dtype, width).astype(np.float64)
        else:
            out = np.zeros((count, width))
        sparse = acc.get("sparse")
        if sparse:
            n = sparse["count"]
            idx = sparse["indices"]
            where = self._view(idx["bufferView"], idx.get("byteOffset", 0), n, _COMPONENTS[idx["componentType"]], 1)
            val = sparse["values"]
            values = self._view(val["bufferView"], val.get("byteOffset", 0), n, dtype, width).astype(np.float64)
            out[where[:, 0].astype(np.intp)] = values
        if acc.get("normalized") and dtype != np.float32:
            info = np.iinfo(dtype)
            out = np.maximum(out / info.max, -1.0)
        return out


def _node_matrix(node: dict) -> np.ndarray:
    if "matrix" in node:
        return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T   # glTF stores column-major
    from animeditor.core.rotation.matrix import compose_trs

    x, y, z, w = node.get("rotation", (0.0, 0.0, 0.0, 1.0))   # glTF quaternions are (x, y, z, w)
    return compose_trs(node.get("translation", (0.0, 0.0, 0.0)), np.array([w, x, y, z]),
                       node.get("scale", (1.0, 1.0, 1.0)))


def _mesh_nodes(doc: dict) -> list[tuple[int, np.ndarray]]:
    """(mesh index, world matrix) of every node with a mesh, depth first from the scene's roots."""
    nodes = doc.get("nodes", [])
    scenes = doc.get("scenes", [])
    roots = scenes[doc.get("scene", 0)].get("nodes", []) if scenes else range(len(nodes))
    out: list[tuple[int, np.ndarray]] = []

    def visit(i: int, parent: np.ndarray, depth: int) -> None:
        if depth > 64:
            raise ValueError("the node hierarchy is deeper than 64 levels (a cycle?)")
        world = parent @ _node_matrix(nodes[i])
        if "mesh" in nodes[i]:
            out.append((nodes[i]["mesh"], world))
        for child in nodes[i].get("children", []):
            visit(child, world, depth + 1)

    for root in roots:
        visit(root, np.eye(4), 0)
    return out


def _read(path: Path) -> GltfMorph:
    f = _File(path)
    doc = f.doc
    meshes = doc.get("meshes", [])
    placed = _mesh_nodes(doc) or [(i, np.eye(4)) for i in range(len(meshes))]
    found = next(((m, world) for m, world in placed
                  if any(p.get("targets") for p in meshes[m].get("primitives", []))), None)
    if found is None:
        raise ValueError("no mesh in it has morph targets")
    mesh_index, world = found
    spec = meshes[mesh_index]
    prims = [p for p in spec["primitives"] if p.get("mode", _TRIANGLES) == _TRIANGLES]
    counts = {len(p.get("targets", [])) for p in prims}
    if len(counts) != 1:
        raise ValueError(f"mesh {mesh_index}'s primitives have different numbers of morph targets: {sorted(counts)}")
    k = counts.pop()
    positions, normals, uvs, faces, deltas, ndeltas = [], [], [], [], [[] for _ in range(k)], [[] for _ in range(k)]
    offset = 0
    for p in prims:
        attrs = p["attributes"]
        pos = f.accessor(attrs["POSITION"])
        n = len(pos)
        if "indices" in p:
            tri = f.accessor(p["indices"]).reshape(-1, 3).astype(np.int64)
        else:
            tri = np.arange(n).reshape(-1, 3)
        nor = f.accessor(attrs["NORMAL"]) if "NORMAL" in attrs else Mesh.from_triangles(pos, tri).normals
        positions.append(pos)
        normals.append(nor)
        uvs.append(f.accessor(attrs["TEXCOORD_0"]) if "TEXCOORD_0" in attrs else None)
        faces.append(tri + offset)
        for j, target in enumerate(p["targets"]):
            deltas[j].append(f.accessor(target["POSITION"]) if "POSITION" in target else np.zeros((n, 3)))
            ndeltas[j].append(f.accessor(target["NORMAL"]) if "NORMAL" in target else np.zeros((n, 3)))
        offset += n
    name = spec.get("name") or path.stem
    pos, nor = np.concatenate(positions), np.concatenate(normals)
    uv = None
    if all(u is not None for u in uvs):
        uv = np.concatenate(uvs)
        uv[:, 1] = 1.0 - uv[:, 1]   # glTF's v runs down the image; ours runs up (OpenGL)
    tri = np.concatenate(faces)
    base = Mesh(pos, nor, uv, tri, name)
    names = target_names(spec, k)   # as the glTF scene importer names them, so its asset refs resolve here
    targets = []
    for j in range(k):
        tn = nor + np.concatenate(ndeltas[j])
        length = np.linalg.norm(tn, axis=1, keepdims=True)
        tn = np.divide(tn, length, out=np.tile([0.0, 1.0, 0.0], (len(tn), 1)), where=length > 0)
        targets.append((names[j], Mesh(pos + np.concatenate(deltas[j]), tn, uv, tri, names[j])))
    if not np.allclose(world, np.eye(4)):
        base = base.transformed(world)
        targets = [(n, m.transformed(world)) for n, m in targets]
    weights = [float(w) for w in (spec.get("weights") or [])][:k]
    weights += [0.0] * (k - len(weights))
    return GltfMorph(base, tuple(targets), tuple(weights))


def load_gltf_morph(path: str | Path) -> GltfMorph:
    """The first glTF mesh with morph targets in ``path``; AssetError naming the file and the problem."""
    path = Path(path)
    if path.suffix.lower() not in (".gltf", ".glb"):
        raise AssetError(f"morph targets file {str(path)!r}: expected a .gltf or .glb file; got {path.suffix!r}")
    if not path.is_file():
        raise AssetError(f"morph targets file {str(path)!r} does not exist")
    try:
        return _read(path)
    except AssetError:
        raise
    except (ValueError, KeyError, IndexError, TypeError, OSError, struct.error) as error:
        raise AssetError(f"glTF file {str(path)!r} has no usable morph targets: "
                         f"{type(error).__name__}: {error}") from None


__all__ = ["GltfMorph", "load_gltf_morph"]
