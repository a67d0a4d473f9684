"""Procedural meshes: the shapes a scene can use without any asset file.

Every primitive is centred on the origin (the plane lies in XZ), uses counter-clockwise winding seen
from outside, and has unit normals. ``make_primitive(name, **params)`` builds one from the name stored
in a project file.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Sequence

import numpy as np

from animeditor.core.mesh.mesh import Mesh, concatenate


MIN_SIZE, MAX_SIZE = 1e-6, 1e9  # lengths a primitive may have: smaller divide to nothing, larger overflow


def _positive(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{name} must be a number; got {value!r}")
    try:
        value = float(value)
    except OverflowError:
        raise ValueError(f"{name} must be at most {MAX_SIZE:g}; got an integer of {len(str(abs(value)))} digits") from None
    if not (value > 0 and math.isfinite(value)):
        raise ValueError(f"{name} must be a positive finite number; got {value!r}")
    if not (MIN_SIZE <= value <= MAX_SIZE):
        raise ValueError(f"{name} must be from {MIN_SIZE:g} to {MAX_SIZE:g}; got {value!r}")
    return value


def _count(name: str, value: int, minimum: int, maximum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not minimum <= value <= maximum:
        raise ValueError(f"{name} must be an integer in [{minimum}, {maximum}]; got {value!r}")
    return int(value)


def _orient_along(positions: np.ndarray, faces: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """Returns (m, 3) faces, each reversed where its winding normal points against ``directions[i]``."""
    tri = positions[faces]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    wrong = np.einsum("ij,ij->i", cross, directions) < 0
    faces = faces.copy()
    faces[wrong] = faces[wrong][:, ::-1]
    return faces


def _orient_to_normals(positions: np.ndarray, normals: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Returns faces reordered so each winding agrees with the mean of its vertex normals."""
    return _orient_along(positions, faces, normals[faces].sum(axis=1))


def _drop_degenerate(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    tri = positions[faces]
    area2 = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    return faces[area2 > 1e-12 * max(1.0, float(np.abs(positions).max()) ** 2)]


def cube(size: float = 1.0) -> Mesh:
    """An axis-aligned cube of edge ``size``: 24 vertices (4 per face, flat normals), 12 triangles, UVs 0..1 per face."""
    h = _positive("cube size", size) / 2.0
    # (u, v) spans each face so that u x v is the outward normal; the quad then winds CCW from outside.
    spans = [
        ((0, 0, -1), (0, 1, 0)), ((0, 0, 1), (0, 1, 0)),   # +X, -X
        ((1, 0, 0), (0, 0, -1)), ((1, 0, 0), (0, 0, 1)),   # +Y, -Y
        ((1, 0, 0), (0, 1, 0)), ((-1, 0, 0), (0, 1, 0)),   # +Z, -Z
    ]
    corners = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], dtype=np.float64)
    positions, normals, uvs, faces = [], [], [], []
    for k, (u, v) in enumerate(spans):
        u, v = np.array(u, float), np.array(v, float)
        n = np.cross(u, v)
        positions.append(h * (n + corners[:, :1] * u + corners[:, 1:] * v))
        normals.append(np.tile(n, (4, 1)))
        uvs.append((corners + 1) / 2)
        faces.append(np.array([[0, 1, 2], [0, 2, 3]]) + 4 * k)
    return Mesh(np.concatenate(positions), np.concatenate(normals), np.concatenate(uvs), np.concatenate(faces), "cube")


def uv_sphere(radius: float = 1.0, segments: int = 32, rings: int = 16) -> Mesh:
    """A latitude/longitude sphere with poles on ±Y.

    (rings + 1) * (segments + 1) vertices: the seam column is duplicated so u runs 0..1 around the
    equator (east = counter-clockwise seen from +Y) and v runs 1 (north pole) .. 0 (south pole).
    Normals are analytic.
    """
    r = _positive("uv_sphere radius", radius)
    segments = _count("uv_sphere segments", segments, 3, 4096)
    rings = _count("uv_sphere rings", rings, 2, 4096)
    theta = np.linspace(0.0, math.pi, rings + 1)[:, None]          # polar angle from +Y
    phi = np.linspace(0.0, 2.0 * math.pi, segments + 1)[None, :]   # azimuth about +Y
    unit = np.stack(
        [np.sin(theta) * np.cos(phi), np.cos(theta) + 0 * phi, -np.sin(theta) * np.sin(phi)], axis=-1
    ).reshape(-1, 3)
    uv = np.stack(np.broadcast_arrays(phi / (2 * math.pi), 1.0 - theta / math.pi), axis=-1).reshape(-1, 2)
    i, j = np.meshgrid(np.arange(rings), np.arange(segments), indexing="ij")
    a = i * (segments + 1) + j
    b, c, d = a + segments + 1, a + segments + 2, a + 1
    # Row 0's (a, c, d) and the last row's (a, b, c) collapse onto a pole; _drop_degenerate removes them.
    faces = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    faces = _drop_degenerate(unit, faces)
    return Mesh(unit * r, unit, uv, _orient_to_normals(unit, unit, faces), "uv_sphere")


_T = (1.0 + math.sqrt(5.0)) / 2.0
_ICOSAHEDRON_VERTICES = np.array(
    [(-1, _T, 0), (1, _T, 0), (-1, -_T, 0), (1, -_T, 0), (0, -1, _T), (0, 1, _T),
     (0, -1, -_T), (0, 1, -_T), (_T, 0, -1), (_T, 0, 1), (-_T, 0, -1), (-_T, 0, 1)]
)
_ICOSAHEDRON_FACES = np.array(
    [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
     (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
     (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
)


def icosphere(radius: float = 1.0, subdivisions: int = 2) -> Mesh:
    """A geodesic sphere: an icosahedron whose triangles are split in four ``subdivisions`` times.

    10 * 4**s + 2 vertices shared between faces (smooth analytic normals); no UVs, since any
    mapping would need a seam this mesh does not have.
    """
    r = _positive("icosphere radius", radius)
    subdivisions = _count("icosphere subdivisions", subdivisions, 0, 7)
    vertices = _ICOSAHEDRON_VERTICES / np.linalg.norm(_ICOSAHEDRON_VERTICES, axis=1, keepdims=True)
    faces = _ICOSAHEDRON_FACES
    for _ in range(subdivisions):
        # Each undirected edge gets one midpoint, shared by the two faces beside it.
        edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
        edges.sort(axis=1)
        unique, inverse = np.unique(edges, axis=0, return_inverse=True)
        mids = vertices[unique[:, 0]] + vertices[unique[:, 1]]
        mids /= np.linalg.norm(mids, axis=1, keepdims=True)
        mid_index = (inverse.reshape(3, -1) + len(vertices)).T     # (m, 3): midpoints of edges 01, 12, 20
        v0, v1, v2 = faces.T
        m01, m12, m20 = mid_index.T
        faces = np.concatenate([
            np.stack([v0, m01, m20], 1), np.stack([v1, m12, m01], 1),
            np.stack([v2, m20, m12], 1), np.stack([m01, m12, m20], 1),
        ])
        vertices = np.concatenate([vertices, mids])
    return Mesh(vertices * r, vertices, None, _orient_to_normals(vertices, vertices, faces), "icosphere")


def plane(size: float = 1.0, subdivisions: int = 0) -> Mesh:
    """A ``size`` x ``size`` square in the XZ plane facing +Y, cut ``subdivisions`` times along each side.

    UVs: u = 0..1 from -X to +X, v = 0..1 from +Z to -Z (so an image reads upright seen from above
    with -Z at the top).
    """
    size = _positive("plane size", size)
    k = _count("plane subdivisions", subdivisions, 0, 4096) + 1
    t = np.linspace(0.0, 1.0, k + 1)
    u, w = np.meshgrid(t, t, indexing="xy")          # w runs from +Z to -Z
    positions = np.stack([(u - 0.5) * size, 0 * u, (0.5 - w) * size], axis=-1).reshape(-1, 3)
    uvs = np.stack([u, w], axis=-1).reshape(-1, 2)
    normals = np.tile([0.0, 1.0, 0.0], (len(positions), 1))
    i, j = np.meshgrid(np.arange(k), np.arange(k), indexing="ij")
    a = i * (k + 1) + j
    b, c, d = a + 1, a + k + 2, a + k + 1
    faces = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return Mesh(positions, normals, uvs, _orient_to_normals(positions, normals, faces), "plane")


def _revolve(profile: Sequence[tuple[float, float]], sides: int) -> Mesh:
    """A solid of revolution about the Z axis from a (radius, z) profile that starts and ends on the axis.

    Each profile segment gets its own vertex rings, so the corners between segments stay sharp while
    the surface is smooth around the axis. Normals are analytic: the segment direction (dr, dz)
    turned by 90 degrees, (-dz, dr), which points outward for a profile walked as given.
    """
    angle = np.linspace(0.0, 2.0 * math.pi, sides, endpoint=False)
    ring = np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    pieces = []
    for (r0, z0), (r1, z1) in zip(profile[:-1], profile[1:]):
        n_r, n_z = -(z1 - z0), (r1 - r0)
        length = math.hypot(n_r, n_z)
        n_r, n_z = n_r / length, n_z / length
        positions = np.concatenate([
            np.column_stack([r0 * ring, np.full(sides, z0)]),
            np.column_stack([r1 * ring, np.full(sides, z1)]),
        ])
        normals = np.tile(np.column_stack([n_r * ring, np.full(sides, n_z)]), (2, 1))
        j = np.arange(sides)
        jn = (j + 1) % sides
        faces = np.concatenate([np.stack([j, jn, jn + sides], 1), np.stack([j, jn + sides, j + sides], 1)])
        faces = _drop_degenerate(positions, faces)
        pieces.append(Mesh(positions, normals, None, _orient_to_normals(positions, normals, faces)))
    return concatenate(pieces)


def arrow(length: float = 1.0) -> Mesh:
    """An arrow from the origin to (0, 0, -length): the object's forward axis (-Z).

    A shaft of radius 0.04 * length over three quarters of the length, then a cone of radius 0.1 * length.
    """
    L = _positive("arrow length", length)
    rs, rh, zh = 0.04 * L, 0.1 * L, -0.75 * L
    mesh = _revolve([(0.0, 0.0), (rs, 0.0), (rs, zh), (rh, zh), (0.0, -L)], sides=24)
    return Mesh(mesh.positions, mesh.normals, None, mesh.faces, "arrow")


def _loft(sections: Sequence[np.ndarray]) -> Mesh:
    """A closed convex solid through the (k, 3) polygon ``sections`` in order, capped at both ends."""
    k = len(sections[0])
    rings = np.concatenate(sections)
    caps = np.array([sections[0].mean(axis=0), sections[-1].mean(axis=0)])
    positions = np.concatenate([rings, caps])
    j = np.arange(k)
    jn = (j + 1) % k
    faces = []
    for s in range(len(sections) - 1):
        a, b, c, d = s * k + j, s * k + jn, (s + 1) * k + jn, (s + 1) * k + j
        faces += [np.stack([a, b, c], 1), np.stack([a, c, d], 1)]
    first, last = len(rings), len(rings) + 1
    faces += [np.stack([np.full(k, first), jn, j], 1),
              np.stack([np.full(k, last), (len(sections) - 1) * k + j, (len(sections) - 1) * k + jn], 1)]
    faces = _drop_degenerate(positions, np.concatenate(faces))
    # Each piece is convex, so "outward" is away from its centroid. Normals come later (flat shading).
    outward = positions[faces].mean(axis=1) - positions.mean(axis=0)
    return Mesh(positions, np.zeros_like(positions), None, _orient_along(positions, faces, outward))


def _diamond(centre_x: float, y: float, z_lead: float, z_trail: float, thickness: float) -> np.ndarray:
    """A diamond airfoil section in the plane x = centre_x: leading edge, top, trailing edge, bottom."""
    z_mid = z_lead + 0.35 * (z_trail - z_lead)   # thickest point ahead of mid-chord, as on real wings
    return np.array([(centre_x, y, z_lead), (centre_x, y + thickness / 2, z_mid),
                     (centre_x, y, z_trail), (centre_x, y - thickness / 2, z_mid)])


def airplane(span: float = 2.0) -> Mesh:
    """A low-poly airplane (flat-shaded): nose along -Z (forward), fin up +Y, wings along ±X.

    The wing tips are at x = ±span/2; the fuselage is 0.8 * span long.
    """
    s = _positive("airplane span", span)
    octagon = np.linspace(0.0, 2.0 * math.pi, 8, endpoint=False) + math.pi / 8
    fuselage = [  # (radius, z): a pointed nose, a straight cabin, a tail cone
        (0.0, -0.40), (0.05, -0.36), (0.08, -0.25), (0.08, 0.05), (0.03, 0.38), (0.0, 0.40)]
    body = _loft([np.column_stack([r * s * np.cos(octagon), r * s * np.sin(octagon), np.full(8, z * s)])
                  for r, z in fuselage])
    # Wings and stabiliser sweep back toward the tips; lofted tip -> root -> tip in one convex piece.
    wing = _loft([_diamond(-0.5 * s, -0.02 * s, -0.02 * s, 0.10 * s, 0.015 * s),
                  _diamond(0.0, -0.02 * s, -0.12 * s, 0.13 * s, 0.035 * s),
                  _diamond(0.5 * s, -0.02 * s, -0.02 * s, 0.10 * s, 0.015 * s)])
    stabiliser = _loft([_diamond(-0.18 * s, 0.01 * s, 0.33 * s, 0.40 * s, 0.01 * s),
                        _diamond(0.0, 0.01 * s, 0.27 * s, 0.41 * s, 0.02 * s),
                        _diamond(0.18 * s, 0.01 * s, 0.33 * s, 0.40 * s, 0.01 * s)])
    # The fin: the same airfoil stood upright (x <-> y), from inside the tail cone up to its tip.
    fin_root = _diamond(0.0, 0.0, 0.22 * s, 0.41 * s, 0.02 * s)[:, [1, 0, 2]] + [0.0, 0.02 * s, 0.0]
    fin_tip = _diamond(0.0, 0.0, 0.34 * s, 0.42 * s, 0.01 * s)[:, [1, 0, 2]] + [0.0, 0.20 * s, 0.0]
    fin = _loft([fin_root, fin_tip])
    mesh = concatenate([body, wing, stabiliser, fin]).with_flat_normals()
    return Mesh(mesh.positions, mesh.normals, None, mesh.faces, "airplane")


def cylinder(radius: float = 0.5, depth: float = 2.0, sides: int = 32, rings: int = 16) -> Mesh:
    """A capped cylinder along Y, centred on the origin (y from -depth/2 to depth/2), that can bend.

    The side is cut into ``rings`` bands along its length: rings + 1 loops of sides + 1 vertices (the
    seam duplicated so u runs 0..1 around, east = counter-clockwise seen from +Y as on the uv sphere;
    v runs 0..1 from -Y to +Y) at y = -depth/2 + i * depth/rings, with radial normals. Each cap is a
    fan of its own sides + 1 vertices (centre first, flat ±Y normals, UVs a disc in 0..1), so the rims
    stay sharp. 2 * rings * sides + 2 * sides triangles.
    """
    r = _positive("cylinder radius", radius)
    depth = _positive("cylinder depth", depth)
    sides = _count("cylinder sides", sides, 3, 4096)
    rings = _count("cylinder rings", rings, 1, 4096)
    phi = np.linspace(0.0, 2.0 * math.pi, sides + 1)
    radial = np.stack([np.cos(phi), 0.0 * phi, -np.sin(phi)], axis=-1)            # (sides + 1, 3)
    t = np.linspace(0.0, 1.0, rings + 1)
    side_positions = (radial[None, :, :] * r + np.array([0.0, 1.0, 0.0]) * ((t - 0.5) * depth)[:, None, None]).reshape(-1, 3)
    side_normals = np.tile(radial, (rings + 1, 1))
    side_uvs = np.stack(np.broadcast_arrays(phi[None, :] / (2 * math.pi), t[:, None]), axis=-1).reshape(-1, 2)
    i, j = np.meshgrid(np.arange(rings), np.arange(sides), indexing="ij")
    a = i * (sides + 1) + j
    b, c, d = a + 1, a + sides + 2, a + sides + 1
    side_faces = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    pieces = [Mesh(side_positions, side_normals, side_uvs, _orient_to_normals(side_positions, side_normals, side_faces))]
    disc = np.stack([0.5 + 0.5 * np.cos(phi[:-1]), 0.5 + 0.5 * np.sin(phi[:-1])], axis=-1)
    for sign in (-1.0, 1.0):
        positions = np.concatenate([[(0.0, sign * depth / 2, 0.0)], radial[:-1] * r + (0.0, sign * depth / 2, 0.0)])
        normals = np.tile((0.0, sign, 0.0), (sides + 1, 1))
        k = np.arange(sides)
        faces = np.stack([np.zeros(sides, dtype=int), 1 + k, 1 + (k + 1) % sides], axis=-1)
        uvs = np.concatenate([[(0.5, 0.5)], disc])
        pieces.append(Mesh(positions, normals, uvs, _orient_to_normals(positions, normals, faces)))
    mesh = concatenate(pieces)
    return Mesh(mesh.positions, mesh.normals, mesh.uvs, mesh.faces, "cylinder")


PRIMITIVES: dict[str, Callable[..., Mesh]] = {
    "cube": cube, "uv_sphere": uv_sphere, "icosphere": icosphere,
    "plane": plane, "arrow": arrow, "airplane": airplane, "cylinder": cylinder,
}


_BUILT: dict[tuple, Mesh] = {}
_BUILT_LIMIT = 64


def make_primitive(name: str, **params: float) -> Mesh:
    """The primitive called ``name`` (a key of ``PRIMITIVES``) with keyword ``params``. Meshes are
    immutable, so the same request gives the same Mesh (the last 64 are kept): a project's loader
    check and the renderer build a skinned cylinder once, not twice."""
    try:
        key = (name, tuple(sorted(params.items())))
        hash(key)
    except TypeError:
        key = None
    got = _BUILT.get(key) if key is not None else None
    if got is not None:
        return got
    mesh = _build_primitive(name, **params)
    if key is not None:
        if len(_BUILT) >= _BUILT_LIMIT:
            _BUILT.pop(next(iter(_BUILT)))
        _BUILT[key] = mesh
    return mesh


def _build_primitive(name: str, **params: float) -> Mesh:
    try:
        factory = PRIMITIVES[name]
    except KeyError:
        raise ValueError(f"unknown primitive {name!r}; expected one of {', '.join(PRIMITIVES)}") from None
    signature = inspect.signature(factory)
    try:
        signature.bind(**params)
    except TypeError:
        raise ValueError(
            f"primitive {name!r} takes parameters ({', '.join(signature.parameters)}); "
            f"got ({', '.join(params)})"
        ) from None
    return factory(**params)


def primitive_parameters(name: str) -> tuple[str, ...]:
    """The keyword parameters primitive ``name`` takes (ValueError for an unknown primitive)."""
    if name not in PRIMITIVES:
        raise ValueError(f"unknown primitive {name!r}; expected one of {', '.join(PRIMITIVES)}")
    return tuple(inspect.signature(PRIMITIVES[name]).parameters)
