"""Spline paths: polylines, Catmull-Rom (uniform and centripetal) and cubic Bezier curves in 3-D.

A :class:`SplinePath` is an immutable value. Every kind is converted once into one cubic polynomial
per segment, so evaluation is the same vectorised Horner scheme for all of them:

- ``polyline``: straight segments at uniform speed;
- ``catmull_rom``: uniform Catmull-Rom, through every point, tangent (P[i+1] − P[i−1]) / 2;
- ``centripetal``: Catmull-Rom with knot intervals |ΔP|^0.5 (Barry–Goldman), which has no cusps
  or self-intersections within a segment; written in Hermite form with the tangents of Yuksel,
  Schaefer & Keyser (2011), equal to the Barry–Goldman pyramid;
- ``bezier``: points P0 H H P1 H H P2 ..., i.e. 3k + 1 points for k open segments (3k when closed:
  the last segment runs P[3k−3] H H back to P0).

Open Catmull-Rom paths end with phantom points reflected through the end points (P[−1] = 2P0 − P1),
so they start and end heading towards their neighbours. A closed path wraps: its parameter and
progress are taken modulo 1. The plain parameter u ∈ [0, 1] is uniform per segment, not per
length; :class:`ArcLengthTable` maps distance along the path to u for constant-speed motion.
"""

from __future__ import annotations

import math

import functools
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

PATH_KINDS: tuple[str, ...] = ("polyline", "catmull_rom", "centripetal", "bezier")



def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """n-point Gauss-Legendre nodes and weights on [0, 1] (Golub-Welsch: the eigenvalues of the
    Legendre recurrence's Jacobi matrix, weights from the eigenvectors' first components; what
    ``numpy.polynomial.legendre.leggauss`` computes, without importing numpy.polynomial)."""
    k = np.arange(1, n)
    off = k / np.sqrt(4.0 * k * k - 1.0)
    nodes, vectors = np.linalg.eigh(np.diag(off, 1) + np.diag(off, -1))
    return (nodes + 1.0) / 2.0, vectors[0] ** 2  # weights 2 v0^2 on [-1, 1], halved on [0, 1]


_GL_NODES, _GL_WEIGHTS = _gauss_legendre(8)
_CENTRIPETAL_ALPHA = 0.5


def _readonly(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, slots=True, eq=False)
class SplinePath:
    """A path through ``points`` (n, 3) float64 (read-only) of ``kind`` (one of PATH_KINDS).

    Equal paths (same points, kind, closedness) compare and hash equal. The arc-length table is
    built on first use and kept on the path.
    """

    points: np.ndarray
    kind: str = "catmull_rom"
    closed: bool = False
    _coefficients: np.ndarray = field(init=False, repr=False)  # (m, 4, 3): P(s) = c0 + c1 s + c2 s² + c3 s³
    _fallback: np.ndarray = field(init=False, repr=False)      # (m, 3) unit direction where P' and P'' vanish
    _hash: int = field(init=False, repr=False)
    _tiny: float = field(init=False, repr=False)                # lengths below this count as zero
    _table: "ArcLengthTable | None" = field(init=False, repr=False, default=None)

    def __post_init__(self) -> None:
        if self.kind not in PATH_KINDS:
            raise ValueError(f"path kind must be one of {', '.join(PATH_KINDS)}; got {self.kind!r}")
        points = np.array(self.points, dtype=np.float64) + 0.0  # -0.0 -> 0.0, so equal paths hash equal
        if points.ndim != 2 or points.shape[1] != 3:
            raise ValueError(f"path points must have shape (n, 3); got shape {points.shape}")
        n = points.shape[0]
        if n < 2:
            raise ValueError(f"a path needs at least 2 points; got {n}")
        if not np.all(np.isfinite(points)):
            raise ValueError("path points must be finite numbers; got NaN or infinity")
        if self.kind == "bezier":
            _check_bezier_count(n, bool(self.closed))
        if not np.any(points != points[0]):
            raise ValueError(f"all {n} path points coincide at {points[0].tolist()}; a path needs length")
        object.__setattr__(self, "points", _readonly(points))
        object.__setattr__(self, "closed", bool(self.closed))
        bezier = _bezier_segments(points, self.kind, self.closed)
        b0, b1, b2, b3 = bezier[:, 0], bezier[:, 1], bezier[:, 2], bezier[:, 3]
        coefficients = np.stack([b0, 3.0 * (b1 - b0), 3.0 * (b2 - 2.0 * b1 + b0),
                                 b3 - 3.0 * b2 + 3.0 * b1 - b0], axis=1)
        object.__setattr__(self, "_coefficients", _readonly(coefficients))
        object.__setattr__(self, "_fallback", _readonly(_fallback_directions(bezier)))
        object.__setattr__(self, "_hash", hash((points.tobytes(), self.kind, self.closed)))
        object.__setattr__(self, "_tiny", 1e-12 * float(np.max(np.ptp(points, axis=0))))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SplinePath):
            return NotImplemented
        return (self.kind == other.kind and self.closed == other.closed
                and np.array_equal(self.points, other.points))

    def __hash__(self) -> int:
        return self._hash

    @property
    def segment_count(self) -> int:
        return self._coefficients.shape[0]

    # ------------------------------------------------------------------ the plain parameter u
    def _locate(self, u) -> tuple[np.ndarray, np.ndarray]:
        """Segment index and local parameter s ∈ [0, 1] of u (any shape)."""
        u = np.asarray(u, dtype=np.float64)
        u = np.mod(u, 1.0) if self.closed else np.clip(u, 0.0, 1.0)
        m = self.segment_count
        x = u * m
        index = np.minimum(np.floor(x).astype(np.intp), m - 1)
        return index, x - index

    def point(self, u) -> np.ndarray:
        """Points at parameters ``u`` (...) -> (..., 3)."""
        i, s = self._locate(u)
        c = self._coefficients[i]
        s = s[..., None]
        return ((c[..., 3, :] * s + c[..., 2, :]) * s + c[..., 1, :]) * s + c[..., 0, :]

    def derivative(self, u) -> np.ndarray:
        """dP/du at ``u`` (...) -> (..., 3) (per unit of the whole path's parameter)."""
        i, s = self._locate(u)
        c = self._coefficients[i]
        s = s[..., None]
        return ((3.0 * c[..., 3, :] * s + 2.0 * c[..., 2, :]) * s + c[..., 1, :]) * self.segment_count

    def second_derivative(self, u) -> np.ndarray:
        """d²P/du² at ``u`` (...) -> (..., 3)."""
        i, s = self._locate(u)
        c = self._coefficients[i]
        return (6.0 * c[..., 3, :] * s[..., None] + 2.0 * c[..., 2, :]) * self.segment_count ** 2

    def tangent(self, u) -> np.ndarray:
        """Unit tangents at ``u`` (...) -> (..., 3).

        Where dP/du vanishes (coincident handles or points) the direction is its one-sided limit,
        ±d²P/du², and on a segment that is a single point, the direction of its neighbours.
        """
        d = self.derivative(u)
        i, s = self._locate(u)
        tiny = self._tiny
        length = np.linalg.norm(d, axis=-1)
        bad = length <= tiny
        if np.any(bad):
            # P'(s) ≈ P''(s0)(s − s0) near a zero at a segment end, so the limit from inside is ±P''.
            dd = self.second_derivative(u) * np.where(s < 0.5, 1.0, -1.0)[..., None]
            dd_length = np.linalg.norm(dd, axis=-1)
            use_dd = bad & (dd_length > tiny)
            d = np.where(use_dd[..., None], dd, d)
            length = np.where(use_dd, dd_length, length)
            rest = bad & ~use_dd
            d = np.where(rest[..., None], self._fallback[i], d)
            length = np.where(rest, 1.0, length)
        return d / length[..., None]

    def curvature(self, u) -> np.ndarray:
        """Curvature |P' × P''| / |P'|³ (1 / length units) at ``u`` (...) -> (...); 0 where P' = 0."""
        d = self.derivative(u)
        dd = self.second_derivative(u)
        speed = np.linalg.norm(d, axis=-1)
        cross = np.linalg.norm(np.cross(d, dd), axis=-1)
        return np.divide(cross, speed ** 3, out=np.zeros_like(speed), where=speed > self._tiny)

    # ------------------------------------------------------------------ arc length
    def arc_length_table(self) -> "ArcLengthTable":
        """The (cached) table mapping parameter to distance and back."""
        table = self._table
        if table is None:
            table = ArcLengthTable.build(self)
            object.__setattr__(self, "_table", table)
        return table

    def length(self) -> float:
        """Total arc length."""
        return self.arc_length_table().total

    def u_at_distance(self, distance) -> np.ndarray:
        """Parameters u (...) at arc-length ``distance`` (...) from the start (clamped; wrapped if closed)."""
        return self.arc_length_table().u_at_distance(distance)

    def distance_at_u(self, u) -> np.ndarray:
        """Arc length (...) from the start to parameter ``u`` (...)."""
        return self.arc_length_table().distance_at_u(u)

    def u_at_progress(self, progress, constant_speed: bool = True) -> np.ndarray:
        """Parameter u (...) at ``progress`` (...) ∈ [0, 1] (clamped, or wrapped for closed paths).

        With ``constant_speed`` equal progress steps cover equal distances; without, progress is u.
        """
        p = np.asarray(progress, dtype=np.float64)
        p = np.mod(p, 1.0) if self.closed else np.clip(p, 0.0, 1.0)
        if not constant_speed:
            return p
        return self.u_at_distance(p * self.length())

    def point_at_progress(self, progress, constant_speed: bool = True) -> np.ndarray:
        """Points (..., 3) at ``progress`` (...); see :meth:`u_at_progress`."""
        return self.point(self.u_at_progress(progress, constant_speed))


@dataclass(frozen=True, slots=True, eq=False)
class ArcLengthTable:
    """Cumulative arc length at breakpoints: ``u`` (K,) increasing from 0 to 1, ``distance`` (K,) from 0.

    Built by adaptive Gauss–Legendre quadrature of |dP/du| (8 nodes per interval; an interval is
    halved until the halves agree with the whole to ``tolerance`` × the chord length); inverted by
    searchsorted on the table, then safeguarded Newton steps on the exact integral.
    """

    path: SplinePath
    u: np.ndarray
    distance: np.ndarray

    @property
    def total(self) -> float:
        return float(self.distance[-1])

    @staticmethod
    def build(path: SplinePath, tolerance: float = 1e-12, initial_per_segment: int = 16,
              max_rounds: int = 30) -> "ArcLengthTable":
        m = path.segment_count
        edges = np.linspace(0.0, 1.0, m * initial_per_segment + 1)
        lo, hi = edges[:-1], edges[1:]
        chord = float(np.sum(np.linalg.norm(np.diff(path.points, axis=0), axis=1))) or 1.0
        abs_tol = tolerance * chord
        done_lo, done_hi, done_len = [], [], []
        for _ in range(max_rounds):
            mid = 0.5 * (lo + hi)
            whole = _integrate_speed(path, lo, hi)
            halves = _integrate_speed(path, lo, mid) + _integrate_speed(path, mid, hi)
            ok = np.abs(whole - halves) <= abs_tol * (hi - lo)
            done_lo.append(lo[ok])
            done_hi.append(hi[ok])
            done_len.append(halves[ok])
            if np.all(ok):
                break
            lo, hi = np.concatenate([lo[~ok], mid[~ok]]), np.concatenate([mid[~ok], hi[~ok]])
        else:  # the depth limit: keep what is left (a kink in |P'| converges slowly but surely)
            done_lo.append(lo)
            done_hi.append(hi)
            done_len.append(_integrate_speed(path, lo, hi))
        starts = np.concatenate(done_lo)
        order = np.argsort(starts)
        lengths = np.concatenate(done_len)[order]
        u = np.concatenate([starts[order], [1.0]])
        distance = np.concatenate([[0.0], np.cumsum(lengths)])
        return ArcLengthTable(path, _readonly(u), _readonly(distance))

    def distance_at_u(self, u) -> np.ndarray:
        """Arc length (...) from the start to ``u`` (...)."""
        u = np.asarray(u, dtype=np.float64)
        u = np.mod(u, 1.0) if self.path.closed else np.clip(u, 0.0, 1.0)
        k = np.clip(np.searchsorted(self.u, u, side="right") - 1, 0, self.u.shape[0] - 2)
        return self.distance[k] + _integrate_speed(self.path, self.u[k], u)

    def u_at_distance(self, distance, iterations: int = 8) -> np.ndarray:
        """Parameters u (...) at arc length ``distance`` (...) (clamped to [0, total], wrapped if closed)."""
        total = self.total
        s = np.asarray(distance, dtype=np.float64)
        s = np.mod(s, total) if self.path.closed else np.clip(s, 0.0, total)
        shape = s.shape
        s = s.reshape(-1)
        k = np.clip(np.searchsorted(self.distance, s, side="right") - 1, 0, self.u.shape[0] - 2)
        lo, hi = self.u[k].copy(), self.u[k + 1].copy()
        d_lo, d_hi = self.distance[k], self.distance[k + 1]
        span = d_hi - d_lo
        frac = np.divide(s - d_lo, span, out=np.zeros_like(s), where=span > 0.0)
        u = lo + frac * (hi - lo)
        base, target = lo.copy(), s - d_lo
        tol = 1e-13 * max(total, 1.0)
        for _ in range(iterations):
            # One evaluation of P' gives both the integral (at the Gauss nodes) and the speed at u.
            width = u - base
            nodes = np.concatenate([base[:, None] + width[:, None] * _GL_NODES, u[:, None]], axis=1)
            speeds = np.linalg.norm(self.path.derivative(nodes), axis=-1)
            error = (speeds[:, :-1] @ _GL_WEIGHTS) * width - target
            converged = np.abs(error) <= tol
            if np.all(converged):
                break
            hi = np.where(error > 0.0, u, hi)
            lo = np.where(error < 0.0, u, lo)
            speed = speeds[:, -1]
            step = np.divide(error, speed, out=np.full_like(u, np.inf), where=speed > 0.0)
            newton = u - step
            # Newton inside the bracket, bisection where it would leave it (zero speed at a cusp).
            stepped = np.where((newton >= lo) & (newton <= hi), newton, 0.5 * (lo + hi))
            u = np.where(converged, u, stepped)
        return u.reshape(shape)


def _integrate_speed(path: SplinePath, a, b) -> np.ndarray:
    """∫ |dP/du| du from a to b, element-wise, by 8-point Gauss–Legendre; a, b (n,) -> (n,)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    width = b - a
    nodes = a[..., None] + width[..., None] * _GL_NODES
    speed = np.linalg.norm(path.derivative(nodes), axis=-1)
    return (speed @ _GL_WEIGHTS) * width


def _check_bezier_count(n: int, closed: bool) -> None:
    if closed and (n % 3 != 0 or n < 3):
        raise ValueError(f"a closed Bezier path needs 3k points (P0 H H P1 H H ..., the last two handles "
                         f"leading back to P0), k ≥ 1; got {n}")
    if not closed and (n % 3 != 1 or n < 4):
        raise ValueError(f"an open Bezier path needs 3k + 1 points (P0 H H P1 H H P2 ...), k ≥ 1; got {n}")


def _bezier_segments(points: np.ndarray, kind: str, closed: bool) -> np.ndarray:
    """Per-segment cubic Bezier control points (m, 4, 3)."""
    n = points.shape[0]
    if kind == "bezier":
        looped = np.concatenate([points, points[:1]]) if closed else points
        k = (looped.shape[0] - 1) // 3
        starts = 3 * np.arange(k)
        return looped[starts[:, None] + np.arange(4)]
    if closed:
        idx = np.arange(n)
        p0, p1, p2, p3 = (points[(idx + o) % n] for o in (-1, 0, 1, 2))
    else:
        padded = np.concatenate([2.0 * points[:1] - points[1:2], points, 2.0 * points[-1:] - points[-2:-1]])
        p0, p1, p2, p3 = (padded[o:o + n - 1] for o in range(4))
    if kind == "polyline":
        return np.stack([p1, (2.0 * p1 + p2) / 3.0, (p1 + 2.0 * p2) / 3.0, p2], axis=1)
    if kind == "catmull_rom":
        return np.stack([p1, p1 + (p2 - p0) / 6.0, p2 - (p3 - p1) / 6.0, p2], axis=1)
    return _centripetal_segments(p0, p1, p2, p3, 1e-12 * float(np.max(np.ptp(points, axis=0))))


def _centripetal_segments(p0, p1, p2, p3, tiny: float) -> np.ndarray:
    """Bezier control points (m, 4, 3) of centripetal Catmull-Rom segments p1 → p2.

    A coincident neighbour (zero knot interval) would make the tangent 0/0; it is replaced by the
    phantom point an open end would get, and a zero-length segment stays a single point.
    """
    d1 = np.linalg.norm(p2 - p1, axis=1)
    p0 = np.where((np.linalg.norm(p1 - p0, axis=1) <= tiny)[:, None], 2.0 * p1 - p2, p0)
    p3 = np.where((np.linalg.norm(p3 - p2, axis=1) <= tiny)[:, None], 2.0 * p2 - p1, p3)
    k0, k1, k2 = (np.linalg.norm(b - a, axis=1) ** _CENTRIPETAL_ALPHA for a, b in ((p0, p1), (p1, p2), (p2, p3)))
    degenerate = d1 <= tiny
    one = np.ones_like(k1)
    k0, k1, k2 = (np.where(degenerate | (k <= 0.0), one, k) for k in (k0, k1, k2))
    m1 = (p1 - p0) / k0[:, None] - (p2 - p0) / (k0 + k1)[:, None] + (p2 - p1) / k1[:, None]
    m2 = (p2 - p1) / k1[:, None] - (p3 - p1) / (k1 + k2)[:, None] + (p3 - p2) / k2[:, None]
    b1 = p1 + m1 * (k1 / 3.0)[:, None]
    b2 = p2 - m2 * (k1 / 3.0)[:, None]
    b1 = np.where(degenerate[:, None], p1, b1)
    b2 = np.where(degenerate[:, None], p2, b2)
    return np.stack([p1, b1, b2, p2], axis=1)


def _fallback_directions(bezier: np.ndarray) -> np.ndarray:
    """A unit direction per segment for where the curve stands still: its first non-zero control-point
    step, else that of the nearest segment that moves. (m, 4, 3) -> (m, 3)."""
    steps = bezier[:, 1:] - bezier[:, :1]                       # (m, 3, 3)
    lengths = np.linalg.norm(steps, axis=-1)
    tiny = 1e-12 * max(float(np.max(np.ptp(bezier.reshape(-1, 3), axis=0))), 1e-300)
    moving = lengths > tiny
    first = np.argmax(moving, axis=1)
    m = bezier.shape[0]
    out = steps[np.arange(m), first] / np.maximum(lengths[np.arange(m), first], tiny)[:, None]
    has = moving.any(axis=1)
    movers = np.flatnonzero(has)
    if movers.size < m:
        nearest = movers[np.argmin(np.abs(np.arange(m)[:, None] - movers[None, :]), axis=1)]
        out = out[nearest]
    return out


# ---------------------------------------------------------------------- paths in the document
def _path_key(obj: Any) -> tuple:
    name = getattr(obj, "name", "?")
    if getattr(obj, "kind", None) != "path":
        raise ValueError(f"object {name!r} is a {getattr(obj, 'kind', '?')!r} object; expected a 'path' object")
    spec = obj.data.get("path")
    if not isinstance(spec, Mapping):
        raise ValueError(f"path object {name!r} needs data['path'] = {{'points': [[x, y, z], ...], "
                         f"'kind': ..., 'closed': ...}}; got {spec!r}")
    kind = spec.get("kind", "catmull_rom")
    if kind not in PATH_KINDS:
        raise ValueError(f"path object {name!r}: kind must be one of {', '.join(PATH_KINDS)}; got {_short(kind)}")
    closed = spec.get("closed", False)
    if not isinstance(closed, bool):
        raise ValueError(f"path object {name!r}: 'closed' must be true or false; got {_short(closed)}")
    try:
        points = tuple(tuple(float(c) for c in p) for p in spec.get("points", ()))
    except (TypeError, ValueError):
        raise ValueError(f"path object {name!r}: 'points' must be a list of [x, y, z] numbers; "
                         f"got {_short(spec.get('points'))}") from None
    if not all(math.isfinite(c) and abs(c) <= MAX_COORDINATE for p in points for c in p):
        raise ValueError(f"path object {name!r}: every coordinate must be a finite number of magnitude at most "
                         f"{MAX_COORDINATE:g}")
    return points, kind, closed


MAX_COORDINATE = 1e12  # beyond it arc lengths lose all precision (and squares overflow)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


@functools.lru_cache(maxsize=256)
def _cached_path(points: tuple, kind: str, closed: bool) -> SplinePath:
    return SplinePath(np.array(points, dtype=np.float64).reshape(-1, 3) if points else np.zeros((0, 3)),
                      kind, closed)


def path_from_object(obj: Any) -> SplinePath:
    """The SplinePath of a ``"path"`` scene object (in its local space), cached by its data.

    The same ``data["path"]`` gives the same SplinePath instance, so its arc-length table is built
    once, not per frame. Raises ValueError naming the object when the data is not a valid path.
    """
    points, kind, closed = _path_key(obj)
    if any(len(p) != 3 for p in points):
        raise ValueError(f"path object {obj.name!r}: every point must be [x, y, z]; got {list(points)!r}")
    try:
        return _cached_path(points, kind, closed)
    except ValueError as exc:
        raise ValueError(f"path object {obj.name!r}: {exc}") from None


__all__ = ["PATH_KINDS", "ArcLengthTable", "SplinePath", "path_from_object"]
