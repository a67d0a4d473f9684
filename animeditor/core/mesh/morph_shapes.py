"""Procedural morph shapes: meshes that share one topology, so any two of them can be morphed.

Every shape is the latitude/longitude sphere of :func:`animeditor.core.mesh.primitives.uv_sphere` with
``segments`` x ``rings`` (minus the pole copies no face uses; same vertex count, same faces,
vertex i of one shape corresponds to vertex i of every other), its vertices moved: a sphere, a cube
(the sphere projected radially onto the cube's surface), a five-pointed star (radius modulated around Z, flattened along Z), and a face-like
blob with three expressions (smile, blink, puff) for blend-shape demos. Nothing is stored but the
spec: a project names a shape as ``{"shape": "star", "segments": 32, "rings": 16, ...}`` and the
mesh is rebuilt from it, so projects hold no large vertex arrays.

Normals of deformed shapes are the area-weighted face normals around each vertex with coincident
vertices (the sphere's seam column and its poles) treated as one, so the seam does not show.
"""

from __future__ import annotations

import functools
import inspect
import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.primitives import uv_sphere

SEGMENTS, RINGS = 32, 16

# Where the face's features sit, as unit directions from the centre (the face looks along +Z).
_MOUTH = np.array([0.0, -0.42, 0.9])
_EYES = (np.array([-0.36, 0.3, 0.88]), np.array([0.36, 0.3, 0.88]))
_CHEEKS = (np.array([-0.8, -0.2, 0.56]), np.array([0.8, -0.2, 0.56]))
_FACE_AXES = np.array([0.92, 1.08, 0.95])   # the blob is a slightly tall ellipsoid


def coincident_groups(positions: np.ndarray) -> np.ndarray:
    """Returns (n,) group ids: vertices at exactly the same position share an id (seams, poles).

    The ids are ``np.unique(positions, axis=0, return_inverse=True)``'s (ranks of the distinct
    positions in lexicographic order), found by one ``lexsort`` of the columns, which is several
    times faster than ``unique`` on rows."""
    p = np.asarray(positions)
    n = p.shape[0]
    if n == 0:
        return np.zeros(0, dtype=np.intp)
    order = np.lexsort(p.T[::-1])
    s = p[order]
    new = np.empty(n, dtype=bool)
    new[0] = True
    new[1:] = np.any(s[1:] != s[:-1], axis=1)
    groups = np.empty(n, dtype=np.intp)
    groups[order] = np.cumsum(new) - 1
    return groups


def welded_normals(positions: np.ndarray, faces: np.ndarray, groups: np.ndarray | None = None) -> np.ndarray:
    """Returns (n, 3) unit vertex normals: the sum of the (area-weighted) normals of the faces
    around each vertex, summed over its coincidence group; +Y where that sum is zero.

    positions (n, 3) (float32 or float64; the result has the same dtype); faces (m, 3) indices;
    groups (n,) ids from :func:`coincident_groups` (default: computed from ``positions``).
    """
    positions = np.asarray(positions)
    n = len(positions)
    tri = positions[faces]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])   # 2 x area x face normal
    corners = np.asarray(faces).reshape(-1)
    accum = np.empty((n, 3), dtype=np.float64)
    for axis in range(3):
        # bincount is an order of magnitude faster than np.add.at for this scatter.
        accum[:, axis] = np.bincount(corners, np.repeat(cross[:, axis], 3), minlength=n)
    if groups is None:
        groups = coincident_groups(positions)
    if groups.max(initial=-1) + 1 < n:   # some vertices coincide: give each the sum of its group
        group_sum = np.stack([np.bincount(groups, accum[:, a]) for a in range(3)], axis=1)
        accum = group_sum[groups]
    length = np.linalg.norm(accum, axis=1, keepdims=True)
    normals = np.divide(accum, length, out=np.zeros_like(accum), where=length > 0)
    normals[length[:, 0] == 0] = (0.0, 1.0, 0.0)
    return normals.astype(positions.dtype, copy=False)


def _deformed(unit: Mesh, positions: np.ndarray, name: str) -> Mesh:
    # Every shape moves a vertex as a function of its unit-sphere position, so the sphere's own
    # coincident vertices (its seam column and poles) are the shape's: their groups are the unit's.
    return Mesh(positions, welded_normals(positions, unit.faces, _unit_groups(unit)), unit.uvs, unit.faces, name)


@functools.lru_cache(maxsize=8)
def _unit_groups(unit: Mesh) -> np.ndarray:
    """The coincidence groups of a (cached) unit sphere (meshes hash by identity)."""
    groups = coincident_groups(unit.positions)
    groups.setflags(write=False)
    return groups


@functools.lru_cache(maxsize=8)
def _unit(segments: int, rings: int) -> Mesh:
    """The unit uv sphere without the pole copies no face uses (so files written from a shape
    read back with the same vertices: loaders drop unreferenced vertices). Kept for the last few
    resolutions (a Mesh is frozen): the shapes of one morph object share it."""
    sphere_mesh = uv_sphere(1.0, segments, rings)
    used = np.zeros(sphere_mesh.vertex_count, dtype=bool)
    used[sphere_mesh.faces.reshape(-1)] = True
    new_index = np.cumsum(used) - 1
    uvs = None if sphere_mesh.uvs is None else sphere_mesh.uvs[used]
    return Mesh(sphere_mesh.positions[used], sphere_mesh.normals[used], uvs, new_index[sphere_mesh.faces],
                "sphere")


def _positive(what: str, value: float) -> float:
    value = float(value)
    if not (value > 0 and math.isfinite(value)):
        raise ValueError(f"{what} must be a positive finite number; got {value!r}")
    return value


def sphere(radius: float = 1.0, segments: int = SEGMENTS, rings: int = RINGS) -> Mesh:
    """The unit sphere scaled to ``radius`` (analytic normals): the shape the others are made from."""
    unit = _unit(segments, rings)
    r = _positive("sphere radius", radius)
    return Mesh(unit.positions * r, unit.normals, unit.uvs, unit.faces, "sphere")


def cube(size: float = 1.6, segments: int = SEGMENTS, rings: int = RINGS) -> Mesh:
    """A cube of edge ``size``: each sphere vertex u pushed out along itself to the cube's surface
    (u / max|u_i| x size / 2). Edges and corners are rounded by the sphere's resolution."""
    unit = _unit(segments, rings)
    half = _positive("cube size", size) / 2.0
    u = unit.positions
    return _deformed(unit, u / np.abs(u).max(axis=1, keepdims=True) * half, "cube")


def star(points: int = 5, outer: float = 1.3, inner: float = 0.55, thickness: float = 0.35,
         segments: int = SEGMENTS, rings: int = RINGS) -> Mesh:
    """A ``points``-pointed star facing +Z, one tip up: a sphere vertex at angle α about Z moves to
    radius inner + (outer − inner)·((1 + cos(points·(α − 90°))) / 2)² in XY; z is scaled by ``thickness``."""
    if isinstance(points, bool) or not float(points).is_integer() or not 2 <= points <= 64:
        raise ValueError(f"star points must be an integer in [2, 64]; got {points!r}")
    outer, inner = _positive("star outer", outer), _positive("star inner", inner)
    unit = _unit(segments, rings)
    u = unit.positions
    alpha = np.arctan2(u[:, 1], u[:, 0])
    spike = ((1.0 + np.cos(int(points) * (alpha - math.pi / 2))) / 2.0) ** 2
    radius = inner + (outer - inner) * spike
    positions = np.stack([u[:, 0] * radius, u[:, 1] * radius, u[:, 2] * _positive("star thickness", thickness)], 1)
    return _deformed(unit, positions, "star")


def _bump(u: np.ndarray, centre: np.ndarray, width: float) -> np.ndarray:
    """Returns (n,) Gaussian weights of unit directions u around ``centre`` (angular width ~ ``width``)."""
    c = centre / np.linalg.norm(centre)
    return np.exp(-np.sum((u - c) ** 2, axis=1) / (width * width))


def _face(expression: str, amount: float, segments: int, rings: int) -> Mesh:
    unit = _unit(segments, rings)
    u = unit.positions
    offset = np.zeros_like(u)
    if expression == "smile":
        # A crease under the mouth line, corners pulled up and out, the middle of the lips pressed in.
        g = _bump(u, _MOUTH, 0.38)
        offset[:, 0] = 0.12 * u[:, 0] * g
        offset[:, 1] = g * (2.2 * u[:, 0] ** 2 - 0.1)
        offset[:, 2] = -0.24 * g
    elif expression == "blink":
        # The eyelids: the skin over each eye slides down and sinks in.
        g = sum(_bump(u, e, 0.2) for e in _EYES)
        offset = g[:, None] * np.array([0.0, -0.09, 0.0]) - 0.1 * g[:, None] * u
    elif expression == "puff":
        # Cheeks blown out along the surface normal.
        g = sum(_bump(u, c, 0.45) for c in _CHEEKS)
        offset = 0.45 * g[:, None] * u
    positions = (u + _positive("face amount", amount) * offset) * _FACE_AXES
    return _deformed(unit, positions, f"face_{expression}" if expression else "face")


def face(segments: int = SEGMENTS, rings: int = RINGS) -> Mesh:
    """A face-like blob: a slightly tall ellipsoid looking along +Z (the base of the expressions)."""
    return _face("", 1.0, segments, rings)


def face_smile(amount: float = 1.0, segments: int = SEGMENTS, rings: int = RINGS) -> Mesh:
    """The face with the mouth corners raised (``amount`` scales the displacement)."""
    return _face("smile", amount, segments, rings)


def face_blink(amount: float = 1.0, segments: int = SEGMENTS, rings: int = RINGS) -> Mesh:
    """The face with both eyelids closed."""
    return _face("blink", amount, segments, rings)


def face_puff(amount: float = 1.0, segments: int = SEGMENTS, rings: int = RINGS) -> Mesh:
    """The face with the cheeks puffed out (they leave the base silhouette at the sides)."""
    return _face("puff", amount, segments, rings)


MORPH_SHAPES: dict[str, Callable[..., Mesh]] = {
    "sphere": sphere, "cube": cube, "star": star,
    "face": face, "face_smile": face_smile, "face_blink": face_blink, "face_puff": face_puff,
}


def morph_shape_parameters(name: str) -> tuple[str, ...]:
    """The keyword parameters of shape ``name`` (ValueError naming the shapes for an unknown one)."""
    if name not in MORPH_SHAPES:
        raise ValueError(f"unknown morph shape {name!r}; expected one of {', '.join(MORPH_SHAPES)}")
    return tuple(inspect.signature(MORPH_SHAPES[name]).parameters)


def make_morph_shape(name: str, **params: Any) -> Mesh:
    """Build shape ``name`` with keyword ``params`` (ValueError for unknown names or parameters)."""
    allowed = morph_shape_parameters(name)
    unknown = [p for p in params if p not in allowed]
    if unknown:
        raise ValueError(f"morph shape {name!r} takes parameters ({', '.join(allowed)}); got ({', '.join(params)})")
    ints = {k: int(v) for k, v in params.items() if k in ("segments", "rings") and float(v).is_integer()}
    return MORPH_SHAPES[name](**{**params, **ints})


def shape_mesh(ref: Mapping[str, Any]) -> Mesh:
    """The mesh of a ``{"shape": name, **params}`` reference."""
    return make_morph_shape(ref["shape"], **{k: v for k, v in ref.items() if k != "shape"})
