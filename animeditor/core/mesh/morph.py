"""Morph targets (blend shapes): a base mesh plus named targets blended by animatable weights.

At import the differences delta_k = target_k − base are computed once, for positions and normals;
at a time t the mesh is ``base + Σ_k w_k(t)·delta_k``. The weights are the components of the
object's animatable ``morph_weight`` property (``"face/morph_weight[smile]"``, one per target, named
by ``component_names["morph_weight"]``), so they are keyed and edited like any other channel.

Layout, so that a frame's blend is one BLAS gemv with no temporaries::

    basis (k + 1, n * 3) float32   row 0: base positions x0 y0 z0 x1 y1 z1 ...
                                   row 1 + j: delta of target j, same order
    [1, w_0, ..., w_{k-1}] @ basis = base + Σ_j w_j·delta_j

Normals use a second basis of the same shape. Rows 1.. are exactly what the GPU path uploads to its
texture buffer (texel j·n + v is target j's delta at vertex v), so both paths read one array.

Normals are either blended the same way and renormalised (``"blend"``) or recomputed from the
blended positions (``"recompute"``: area-weighted face normals around each vertex, vertices at
the same base position counted as one, see :func:`morph_shapes.welded_normals`).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.morph_shapes import coincident_groups, welded_normals

NORMAL_MODES: tuple[str, ...] = ("blend", "recompute")
_UIDS = itertools.count(1)


class MorphTopologyError(ValueError):
    """Two meshes that should morph into each other do not have the same vertices and faces."""


def check_same_topology(what: str, name: str, mesh: Mesh, reference: str, first: Mesh, *, source: str = "") -> None:
    """Raise MorphTopologyError unless ``mesh`` has ``first``'s vertex count and face list.

    ``what`` names the mesh's role (``"morph target"``, ``"morph state"``); ``reference`` the
    first one's (``"base mesh 'face'"``, ``"the first state 'sphere'"``); ``source``, if given, follows
    the name (``" (mesh asset 'quad', meshes/quad.obj)"``).
    """
    n, m = mesh.vertex_count, first.vertex_count
    label = f"{what} {name!r}{source}"
    if n != m:
        raise MorphTopologyError(f"{label} has {n} vertices; {reference} has {m}")
    if mesh.face_count != first.face_count:
        raise MorphTopologyError(f"{label} has {mesh.face_count} faces; {reference} has {first.face_count}")
    if mesh.faces is not first.faces and not np.array_equal(mesh.faces, first.faces):
        differ = int(np.count_nonzero(np.any(mesh.faces != first.faces, axis=1)))
        raise MorphTopologyError(f"{label} lists other vertices than {reference} in {differ} of its "
                                 f"{mesh.face_count} faces; the face lists must be the same")


def _readonly(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, slots=True, eq=False)
class MorphTargets:
    """A base mesh and k named targets as difference vectors (see the module docstring's layout).

    base: the base Mesh (its uvs and faces are the morph's). names: k target names.
    basis, normal_basis: (k + 1, n * 3) float32, read-only. groups: (n,) coincidence ids of the
    base's vertices (for recomputed normals). ``uid`` keys GPU caches (never reused).
    """

    base: Mesh
    names: tuple[str, ...]
    basis: np.ndarray
    normal_basis: np.ndarray
    groups: np.ndarray
    uid: int = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "uid", next(_UIDS))

    @property
    def target_count(self) -> int:
        return len(self.names)

    @property
    def vertex_count(self) -> int:
        return self.base.vertex_count

    @property
    def deltas(self) -> np.ndarray:
        """(k, n * 3) float32 position deltas (a view of ``basis``)."""
        return self.basis[1:]

    @property
    def normal_deltas(self) -> np.ndarray:
        """(k, n * 3) float32 normal deltas (a view of ``normal_basis``)."""
        return self.normal_basis[1:]


def build_morph_targets(base: Mesh, targets: Sequence[tuple[str, Mesh]], base_name: str | None = None) -> MorphTargets:
    """Difference vectors of each (name, mesh) target against ``base``, computed once.

    Raises MorphTopologyError naming the target, the base and both counts when a target's vertex
    count or face list differs, and ValueError for empty or repeated names.
    """
    base_name = base_name or base.name or "base"
    names = [name for name, _ in targets]
    for name in names:
        if not isinstance(name, str) or not name or any(c in name for c in "[]/"):
            raise ValueError(f"morph target names must be non-empty and without '/', '[' or ']'; got {name!r}")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"morph target names must be unique; {', '.join(map(repr, repeated))} repeated")
    for name, mesh in targets:
        check_same_topology("morph target", name, mesh, f"base mesh {base_name!r}", base)
    n3 = base.vertex_count * 3
    basis = np.empty((len(targets) + 1, n3), dtype=np.float32)
    normal_basis = np.empty_like(basis)
    basis[0] = base.positions.reshape(-1)
    normal_basis[0] = base.normals.reshape(-1)
    for row, (_, mesh) in enumerate(targets, start=1):
        # Differences in float64, then rounded once: base + 1·delta reproduces the target to float32 precision.
        basis[row] = (mesh.positions - base.positions).reshape(-1)
        normal_basis[row] = (mesh.normals - base.normals).reshape(-1)
    return MorphTargets(base, tuple(names), _readonly(basis), _readonly(normal_basis),
                        _readonly(coincident_groups(base.positions)))


def extended_weights(weights: Sequence[float] | np.ndarray, count: int) -> np.ndarray:
    """Returns (count + 1,) float32 [1, w_0, ..., w_{count-1}] (ValueError for the wrong length)."""
    w = np.asarray(weights, dtype=np.float32).reshape(-1)
    if w.shape[0] != count:
        raise ValueError(f"expected {count} morph weights (one per target); got {w.shape[0]}")
    out = np.empty(count + 1, dtype=np.float32)
    out[0] = 1.0
    out[1:] = w
    return out


def gemv(weights: np.ndarray, basis: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Returns ``weights @ basis`` ((r,) @ (r, c) float32 -> (c,)) as one BLAS sgemv.

    One call over all columns: BLAS threads it and streams the rows at memory speed (splitting it
    into column blocks was measured slower: every block pays the threads' start-up).
    """
    if out is None:
        out = np.empty(basis.shape[1], dtype=np.float32)
    return np.matmul(weights, basis, out=out)


def blend_positions(targets: MorphTargets, weights, out: np.ndarray | None = None) -> np.ndarray:
    """Returns (n, 3) float32 ``base + Σ w_k·delta_k`` (weights: (k,)). ``out``: (n * 3,) float32 to reuse."""
    flat = gemv(extended_weights(weights, targets.target_count), targets.basis, out)
    return flat.reshape(-1, 3)


def normalize_rows(vectors: np.ndarray) -> np.ndarray:
    """Normalise (n, 3) float rows in place (+Y where a row is zero or not finite); returns them.

    In place and without (n, 3)-shaped temporaries: this runs on every CPU-path frame.
    """
    squared = np.einsum("ij,ij->i", vectors, vectors)
    bad = ~(squared > 0)
    any_bad = bool(bad.any())
    if any_bad:
        squared[bad] = 1.0
    np.sqrt(squared, out=squared)
    np.reciprocal(squared, out=squared)
    np.multiply(vectors, squared[:, None], out=vectors)
    if any_bad:
        vectors[bad] = (0.0, 1.0, 0.0)
    return vectors


def blend_normals(targets: MorphTargets, weights, positions: np.ndarray | None = None,
                  mode: str = "blend") -> np.ndarray:
    """Returns (n, 3) float32 unit normals of the blended mesh.

    ``"blend"``: normalise(base normal + Σ w_k·normal delta_k) (+Y where that is zero);
    ``"recompute"``: :func:`welded_normals` of ``positions`` (the blended positions; computed here if None).
    """
    if mode == "blend":
        flat = gemv(extended_weights(weights, targets.target_count), targets.normal_basis)
        return normalize_rows(flat.reshape(-1, 3))
    if mode == "recompute":
        if positions is None:
            positions = blend_positions(targets, weights)
        return welded_normals(np.asarray(positions, dtype=np.float32), targets.base.faces, targets.groups)
    raise ValueError(f"morph normals must be one of {', '.join(NORMAL_MODES)}; got {mode!r}")


def blend(targets: MorphTargets, weights, mode: str = "blend") -> tuple[np.ndarray, np.ndarray]:
    """Returns ((n, 3), (n, 3)) float32 blended positions and unit normals (the CPU path)."""
    positions = blend_positions(targets, weights)
    return positions, blend_normals(targets, weights, positions, mode)


def blend_mesh(targets: MorphTargets, weights, mode: str = "blend") -> Mesh:
    """The blended mesh as a Mesh (float64 copies: for exports, picking and tests, not per frame)."""
    positions, normals = blend(targets, weights, mode)
    base = targets.base
    return Mesh(positions.astype(np.float64), normals.astype(np.float64), base.uvs, base.faces, base.name)


__all__ = ["MorphTargets", "MorphTopologyError", "NORMAL_MODES", "blend", "blend_mesh", "blend_normals",
           "blend_positions", "build_morph_targets", "check_same_topology", "extended_weights", "gemv",
           "normalize_rows"]
