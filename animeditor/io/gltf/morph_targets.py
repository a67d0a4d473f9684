"""Reading a glTF 2.0 mesh with its morph targets (.gltf with embedded or external buffers, .glb).

trimesh's glTF loader drops morph targets, so this reads the file itself, through
:mod:`animeditor.io.gltf.buffer` (the JSON checked before anything is read, buffers from data URIs,
files inside the .gltf's folder or the GLB's BIN chunk, accessors of any component type, normalised
integers, byte strides, sparse accessors). The mesh read
is the first one, in node order, with morph targets; all its triangle primitives are joined. A
target's POSITION and NORMAL accessors are displacements (glTF's definition); a target without
NORMAL leaves the normals as they are. Target names come from ``mesh.extras.targetNames`` (what
Blender and three.js write; made valid and unique as ``gltf_mesh_assets.target_names`` does), else
``target0``, ``target1``... The node's world transform is applied,
as :func:`io.media.meshes.load_mesh` applies it.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from animeditor.core.mesh.mesh import Mesh
from animeditor.io.gltf.read import GltfFormatError, read_attribute, read_gltf
from animeditor.io.gltf.mesh_assets import target_names
from animeditor.io.media.meshes import AssetError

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
    doc, buffers = read_gltf(path)
    meshes = doc.get("meshes", [])
    placed = _mesh_nodes(doc) or [(i, np.eye(4)) for i in range(len(meshes))]
    found = next(((m, world) for m, world in placed
                  if any(p.get("targets") for p in meshes[m].get("primitives", []))), None)
    if found is None:
        raise ValueError("no mesh in it has morph targets")
    mesh_index, world = found
    spec = meshes[mesh_index]
    prims = [(f"/meshes/{mesh_index}/primitives/{j}", p) for j, p in enumerate(spec["primitives"])
             if p.get("mode", _TRIANGLES) == _TRIANGLES]
    counts = {len(p.get("targets", [])) for _, p in prims}
    if len(counts) != 1:
        raise ValueError(f"mesh {mesh_index}'s primitives have different numbers of morph targets: {sorted(counts)}")
    k = counts.pop()
    positions, normals, uvs, faces, deltas, ndeltas = [], [], [], [], [[] for _ in range(k)], [[] for _ in range(k)]
    offset = 0
    for where, p in prims:
        attrs = p.get("attributes", {})
        if "POSITION" not in attrs:
            raise GltfFormatError(f"{where}/attributes: has no POSITION")
        pos = read_attribute(doc, buffers, attrs["POSITION"], 3, None, f"{where}/attributes/POSITION")
        n = len(pos)
        index_list = (read_attribute(doc, buffers, p["indices"], 1, None, f"{where}/indices")[:, 0].astype(np.int64)
                      if "indices" in p else np.arange(n))
        if index_list.size % 3 or (index_list.size and int(index_list.max()) >= n):
            raise GltfFormatError(f"{where}/indices: expected whole triangles of the {n} vertices")
        tri = index_list.reshape(-1, 3)
        nor = (read_attribute(doc, buffers, attrs["NORMAL"], 3, n, f"{where}/attributes/NORMAL") if "NORMAL" in attrs
               else Mesh.from_triangles(pos, tri).normals)
        positions.append(pos)
        normals.append(nor)
        uvs.append(read_attribute(doc, buffers, attrs["TEXCOORD_0"], 2, n, f"{where}/attributes/TEXCOORD_0")
                   if "TEXCOORD_0" in attrs else None)
        faces.append(tri + offset)
        for j, target in enumerate(p["targets"]):
            tw = f"{where}/targets/{j}"
            deltas[j].append(read_attribute(doc, buffers, target["POSITION"], 3, n, f"{tw}/POSITION")
                             if "POSITION" in target else np.zeros((n, 3)))
            ndeltas[j].append(read_attribute(doc, buffers, target["NORMAL"], 3, n, f"{tw}/NORMAL")
                              if "NORMAL" in target else np.zeros((n, 3)))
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
