"""Triangle meshes as immutable values.

A ``Mesh`` is what the renderer draws and what every importer produces: vertex positions, vertex
normals, optional texture coordinates and triangle faces. Its arrays are read-only, so a mesh can be
shared between objects, frames and caches without defensive copies; change it by making a new one.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

# A process-wide counter instead of ``id(mesh)``: ids are reused once an object is garbage
# collected, and a GPU cache keyed by a recycled id would draw a dead mesh's buffers.
_UIDS = itertools.count(1)

# Vertices that belong to no face (or only to degenerate ones) have no defined normal; +Y is
# as good as any and keeps the normal array unit-length everywhere.
_FALLBACK_NORMAL = np.array([0.0, 1.0, 0.0])


def _check_shape(mesh: str, what: str, array: np.ndarray, width: int) -> None:
    if array.ndim != 2 or array.shape[1] != width:
        raise ValueError(f"mesh {mesh!r}: {what} must have shape (n, {width}); got {array.shape}")


@dataclass(frozen=True, slots=True, eq=False)
class Mesh:
    """An indexed triangle mesh.

    positions: (n, 3) float64 vertex positions.
    normals: (n, 3) float64 unit vertex normals.
    uvs: (n, 2) float64 texture coordinates (u right, v up, as in OpenGL), or None.
    faces: (m, 3) int32 vertex indices, counter-clockwise seen from the side the normals face.
    name: shown in error messages and the UI.

    Meshes compare and hash by identity; ``uid`` is unique within the process and never reused,
    so it can key GPU caches.
    """

    positions: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray | None
    faces: np.ndarray
    name: str = ""
    uid: int = field(init=False, repr=False)

    def __post_init__(self) -> None:
        positions = np.asarray(self.positions, dtype=np.float64)
        normals = np.asarray(self.normals, dtype=np.float64)
        faces = np.asarray(self.faces)
        _check_shape(self.name, "positions", positions, 3)
        _check_shape(self.name, "normals", normals, 3)
        if faces.size == 0:
            faces = faces.reshape(0, 3)
        _check_shape(self.name, "faces", faces, 3)
        n = len(positions)
        if len(normals) != n:
            raise ValueError(
                f"mesh {self.name!r}: {len(normals)} normals given for {n} vertices; expected one per vertex"
            )
        if not np.all(np.isfinite(positions)):
            raise ValueError(f"mesh {self.name!r}: positions contain NaN or infinite values")
        if not np.all(np.isfinite(normals)):
            raise ValueError(f"mesh {self.name!r}: normals contain NaN or infinite values")
        if faces.size and not np.issubdtype(faces.dtype, np.integer):
            raise ValueError(f"mesh {self.name!r}: faces must be integer indices; got dtype {faces.dtype}")
        if faces.size:
            bad = np.flatnonzero((faces < 0) | (faces >= n))
            if bad.size:
                i = int(faces.reshape(-1)[bad[0]])
                raise ValueError(f"mesh {self.name!r}: face index {i} out of range for {n} vertices")
        uvs = None
        if self.uvs is not None:
            uvs = np.asarray(self.uvs, dtype=np.float64)
            _check_shape(self.name, "uvs", uvs, 2)
            if len(uvs) != n:
                raise ValueError(
                    f"mesh {self.name!r}: {len(uvs)} uvs given for {n} vertices; expected one per vertex"
                )
            if not np.all(np.isfinite(uvs)):
                raise ValueError(f"mesh {self.name!r}: uvs contain NaN or infinite values")
            uvs = _frozen_copy(uvs)
        object.__setattr__(self, "positions", _frozen_copy(positions))
        object.__setattr__(self, "normals", _frozen_copy(normals))
        object.__setattr__(self, "uvs", uvs)
        object.__setattr__(self, "faces", _frozen_copy(faces.astype(np.int32, copy=False)))
        object.__setattr__(self, "uid", next(_UIDS))

    @classmethod
    def from_triangles(
        cls, positions: np.ndarray, faces: np.ndarray, *, uvs: np.ndarray | None = None, name: str = ""
    ) -> Mesh:
        """A mesh whose normals are computed as area-weighted vertex normals.

        positions: (n, 3); faces: (m, 3) indices; uvs: (n, 2) or None.
        """
        positions = np.asarray(positions, dtype=np.float64)
        return cls(positions, np.zeros_like(positions), uvs, faces, name).with_smooth_normals()

    @property
    def vertex_count(self) -> int:
        return len(self.positions)

    @property
    def face_count(self) -> int:
        return len(self.faces)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Returns the axis-aligned box as ((3,) min, (3,) max); an empty mesh gives zeros."""
        if len(self.positions) == 0:
            return np.zeros(3), np.zeros(3)
        return self.positions.min(axis=0), self.positions.max(axis=0)

    def face_normals(self) -> np.ndarray:
        """Returns (m, 3) unit normals of the faces by their winding (zero for degenerate faces)."""
        tri = self.positions[self.faces]
        cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        length = np.linalg.norm(cross, axis=1, keepdims=True)
        return np.divide(cross, length, out=np.zeros_like(cross), where=length > 0)

    def with_flat_normals(self) -> Mesh:
        """A copy with every face given its own three vertices and its face normal.

        The vertex count becomes 3 * face_count; faces become (0, 1, 2), (3, 4, 5), ...
        """
        flat = self.faces.reshape(-1)
        normals = np.repeat(self.face_normals(), 3, axis=0)
        degenerate = ~np.any(normals, axis=1)
        normals[degenerate] = _FALLBACK_NORMAL
        uvs = None if self.uvs is None else self.uvs[flat]
        faces = np.arange(len(flat), dtype=np.int32).reshape(-1, 3)
        return Mesh(self.positions[flat], normals, uvs, faces, self.name)

    def with_smooth_normals(self) -> Mesh:
        """A copy whose vertex normals are the area-weighted mean of the adjacent face normals.

        Only faces sharing a vertex *index* are averaged: a mesh whose vertices are split per face
        (like ``with_flat_normals`` output) stays faceted.
        """
        tri = self.positions[self.faces]
        # The unnormalised cross product is twice the face area times its normal: area weighting for free.
        cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        accum = np.zeros_like(self.positions)
        for corner in range(3):
            np.add.at(accum, self.faces[:, corner], cross)
        length = np.linalg.norm(accum, axis=1, keepdims=True)
        normals = np.divide(accum, length, out=np.zeros_like(accum), where=length > 0)
        normals[length[:, 0] == 0] = _FALLBACK_NORMAL
        return Mesh(self.positions, normals, self.uvs, self.faces, self.name)

    def transformed(self, matrix: np.ndarray) -> Mesh:
        """A copy with positions mapped by the (4, 4) affine ``matrix`` and normals by its inverse transpose.

        A mirroring matrix (negative determinant) also flips the face winding so the faces keep
        facing the way their normals do.
        """
        matrix = np.asarray(matrix, dtype=np.float64)
        if matrix.shape != (4, 4):
            raise ValueError(f"mesh {self.name!r}: transform must be a (4, 4) matrix; got {matrix.shape}")
        linear = matrix[:3, :3]
        positions = self.positions @ linear.T + matrix[:3, 3]
        try:
            normal_matrix = np.linalg.inv(linear).T
        except np.linalg.LinAlgError:
            raise ValueError(f"mesh {self.name!r}: transform is singular; cannot transform normals") from None
        normals = self.normals @ normal_matrix.T
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        normals = np.divide(normals, length, out=np.tile(_FALLBACK_NORMAL, (len(normals), 1)), where=length > 0)
        faces = self.faces[:, ::-1] if np.linalg.det(linear) < 0 else self.faces
        return Mesh(positions, normals, self.uvs, faces, self.name)


def _frozen_copy(array: np.ndarray) -> np.ndarray:
    """Returns a read-only C-contiguous array nobody else can write to.

    A read-only array that owns its memory (as this function's results do) is reused as is, so
    meshes derived from one another share unchanged arrays and GPU caches see them as unchanged.
    Anything else is copied: the caller may keep, and later mutate, the array it passed in.
    """
    if not array.flags.writeable and array.base is None and array.flags.c_contiguous:
        return array
    out = np.array(array, order="C", copy=True)
    out.flags.writeable = False
    return out


def concatenate(meshes: list[Mesh] | tuple[Mesh, ...], name: str = "") -> Mesh:
    """One mesh holding all of ``meshes``; UVs are kept only if every part has them."""
    if not meshes:
        raise ValueError("concatenate: expected at least one mesh; got none")
    offsets = np.cumsum([0] + [m.vertex_count for m in meshes[:-1]])
    faces = np.concatenate([m.faces + off for m, off in zip(meshes, offsets)])
    uvs = None
    if all(m.uvs is not None for m in meshes):
        uvs = np.concatenate([m.uvs for m in meshes])  # type: ignore[misc]
    return Mesh(
        np.concatenate([m.positions for m in meshes]),
        np.concatenate([m.normals for m in meshes]),
        uvs,
        faces,
        name,
    )
