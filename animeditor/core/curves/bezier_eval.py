"""Evaluation of Bezier F-curve segments: Blender's handle correction, then y(s) where x(s) = t.

Each segment from key i to key i+1 is the 2-D cubic with control points (key i, its right handle,
key i+1's left handle, key i+1). ``BKE_fcurve_correct_bezpart`` first shortens a handle reaching past
the other key (keeping its direction), which makes x(s) monotone on [0, 1] (each handle's x-size is
at most the segment's duration, so the Bernstein coefficients of x' satisfy b1 >= -sqrt(b0 b2)).

Two vectorised evaluators:

* :func:`solve_s`, a bracketed Newton iteration with a bisection safeguard giving s, then y(s);
* :class:`BezierTable`, for many samples: a quintic Hermite table of y(x) built from exact node
  values and derivatives, checked to be as accurate as y(s) with s good to 1e-10. ``np.interp``
  on the node times finds the interval and the local coordinate in one pass, and evaluation is one
  Horner scheme (the cost of evaluating a piecewise polynomial). Segments where x'(s) nearly
  vanishes (handles of zero time length, or both handles clipped) keep :func:`solve_s`.

These kernels evaluate the segment at the time given; Blender's edges (a time within 1e-4 frames of
a key is the key's value; exact cycle seams) are applied around them by ``curve_eval`` and
``packed_curves``, so every path, these tables included, gives the same values there.

Two tables solve the Bezier inverse, each where it pays: :class:`BezierTable` here for dense
sampling of one curve (``curve_eval``), :class:`animeditor.core.curves.bezier_inverse.BezierInverse`
for one time over many curves (``packed_curves``). Measured (``benchmarks/bench_curves.py``'s Bezier
row, 1,000 keys x 1,000,000 sorted times, 2 shared cores): the table 11 ms warm, 16 ms built cold;
:func:`solve_s` per sample instead 329 ms; ``BezierInverse.solve`` per sample 203 ms warm (+16 ms to
build). A third table (a 17-point x(s) table for ``solve_s``'s initial guesses while fitting
``BezierInverse``) was removed: the chord guess fits the bench document's 3,047 segments in 81-91 ms
against 103-119 ms with it, and 3,000 free-handle segments in 149 ms against 195 ms.
"""

from __future__ import annotations

import math

import numpy as np

_FLT_EPSILON = 1.1920928955078125e-07
_S_TOL = 1e-10  # accuracy in s the table must match (the requirement is 1e-9)
_SOLVE_TOL = 1e-12  # convergence of the iterative solver in s
_SCALAR_FINISH = 8  # at most this many unconverged roots: finish them on Python floats
_SCALAR_START = 32  # at most this many roots in all: solve them on Python floats from the start
_BLOCK = 32768  # samples per block in BezierTable.evaluate


def segment_polynomials(times, values, hl, hr, seg=None) -> tuple[np.ndarray, np.ndarray]:
    """Power-basis coefficients of the corrected segments (all n-1, or those starting at keys ``seg``).

    Returns (cx, cy), each (4, k): x(s) = cx0 + cx1 s + cx2 s^2 + cx3 s^3 and likewise y(s).
    Segments Blender treats as flat (all four heights within FLT_EPSILON) get constant y.
    """
    start = np.arange(times.shape[0] - 1) if seg is None else np.asarray(seg)
    x0, y0 = times[start], values[start]
    x3, y3 = times[start + 1], values[start + 1]
    x1, y1 = hr[start, 0], hr[start, 1]
    x2, y2 = hl[start + 1, 0], hl[start + 1, 1]
    flat = (np.abs(y0 - y3) < _FLT_EPSILON) & (np.abs(y1 - y2) < _FLT_EPSILON) & (np.abs(y2 - y3) < _FLT_EPSILON)
    # BKE_fcurve_correct_bezpart: no handle may reach past the neighbouring key in time.
    length = x3 - x0
    len1 = np.abs(x0 - x1)
    len2 = np.abs(x3 - x2)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        fac1 = np.where(len1 > length, length / len1, 1.0)
        fac2 = np.where(len2 > length, length / len2, 1.0)
    fix1 = len1 > length
    fix2 = len2 > length
    x1[fix1] = (x0 - fac1 * (x0 - x1))[fix1]
    y1[fix1] = (y0 - fac1 * (y0 - y1))[fix1]
    x2[fix2] = (x3 - fac2 * (x3 - x2))[fix2]
    y2[fix2] = (y3 - fac2 * (y3 - y2))[fix2]

    def power(q0, q1, q2, q3):
        return np.stack([q0, 3.0 * (q1 - q0), 3.0 * (q0 - 2.0 * q1 + q2), q3 - q0 + 3.0 * (q1 - q2)])

    cx = power(x0, x1, x2, x3)
    cy = power(y0, y1, y2, y3)
    cy[:, flat] = 0.0
    cy[0, flat] = y0[flat]
    return cx, cy


def horner(c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Evaluate (4, m) power-basis coefficients at (m,) parameters."""
    return ((c[3] * s + c[2]) * s + c[1]) * s + c[0]


def solve_s(cx: np.ndarray, t: np.ndarray, x_end: np.ndarray | None = None, max_iter: int = 100) -> np.ndarray:
    """Parameters s in [0, 1] with x(s) = t, for (4, m) x-coefficients of monotone cubics.

    Needs x(0) <= t <= x(1). Starts from the chord's guess; converges to |error| < ~1e-12 wherever
    x' does not vanish at the root.
    Where it vanishes at s = 1 (a zero-length handle on the segment's end key), s is a square or cube
    root of x(1) - t; given the exact end times ``x_end`` (m,), such roots are solved again in the
    reflected variable r = 1 - s, whose constant term x_end - t is exact, so they keep full precision
    (at s = 0 the power basis is already exact: its constant is x(0)). Only a stationary point inside
    the segment (both handles clipped to the full length) stays limited by float64: there t itself
    fixes s to about (2^-52 / 4)^(1/3).
    """
    width = cx[1] + cx[2] + cx[3]  # x(1) - x(0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        guess = np.clip(np.where(width > 0, (t - cx[0]) / width, 0.5), 0.0, 1.0)
    s = _monotone_root(cx[0] - t, cx[1], cx[2], cx[3], guess, max_iter)
    if x_end is not None:
        end_slope = cx[1] + 2.0 * cx[2] + 3.0 * cx[3]
        flat_end = np.flatnonzero((s > 0.5) & ~(end_slope > 1e-2 * width))
        if flat_end.size:
            # t - x(1 - r) as a cubic in r, increasing from t - x_end <= 0 at r = 0.
            c = cx[:, flat_end]
            e0 = t[flat_end] - x_end[flat_end]
            r = _monotone_root(e0, c[1] + 2.0 * c[2] + 3.0 * c[3], -(c[2] + 3.0 * c[3]), c[3],
                               1.0 - s[flat_end], max_iter)
            s[flat_end] = 1.0 - r
        s[t >= x_end] = 1.0
    # Exactly at the segment's start s is exact.
    s[cx[0] >= t] = 0.0
    s[np.isnan(t)] = np.nan
    return s


def _monotone_root(c0, c1, c2, c3, s, max_iter: int) -> np.ndarray:
    """Root in [0, 1] of the non-decreasing cubic c0 + c1 s + c2 s^2 + c3 s^3 (c0 <= 0 <= its value
    at 1): Newton steps kept inside a shrinking bracket, bisection when a step would leave it."""
    s = s.copy()
    lo = np.zeros_like(s)
    hi = np.ones_like(s)
    if s.shape[0] <= _SCALAR_START:  # a few dozen roots: closed form on floats beats numpy rounds
        for j in range(s.shape[0]):
            s[j] = _scalar_root(float(c0[j]), float(c1[j]), float(c2[j]), float(c3[j]),
                                float(s[j]), 0.0, 1.0, max_iter)[0]
        return s
    todo = np.arange(s.shape[0])
    for it in range(max_iter):
        ss, a0, a1, a2, a3 = s[todo], c0[todo], c1[todo], c2[todo], c3[todo]
        f = ((a3 * ss + a2) * ss + a1) * ss + a0
        l = np.where(f <= 0.0, ss, lo[todo])
        h = np.where(f >= 0.0, ss, hi[todo])
        fp = (3.0 * a3 * ss + 2.0 * a2) * ss + a1
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            step = f / fp
        new = ss - step
        # A converged step is taken even when rounding puts it a hair outside the bracket (kept
        # inside): bisecting there instead would throw away the converged root.
        small = np.abs(step) <= _SOLVE_TOL
        newton = ((new > l) & (new < h)) | small
        new = np.where(newton, np.minimum(np.maximum(new, l), h), 0.5 * (l + h))
        s[todo], lo[todo], hi[todo] = new, l, h
        # f == 0 collapses the bracket onto ss, so exact roots stay exact.
        done = small | (h - l <= _SOLVE_TOL)
        if it >= 1 or done.all():  # from the second step on, iterate only what is left
            todo = todo[~done]
            if todo.size == 0:
                break
            if todo.size <= _SCALAR_FINISH:
                # A few stragglers (near-stationary x', where the bracket halves per step) cost a
                # numpy round per iteration each; the same iteration on Python floats is ~50x cheaper.
                for j in todo.tolist():
                    s[j], lo[j], hi[j] = _scalar_root(float(c0[j]), float(c1[j]), float(c2[j]), float(c3[j]),
                                                      float(s[j]), float(lo[j]), float(hi[j]), max_iter - it)
                break
    return s


def _cubic_root_in(a0: float, a1: float, a2: float, a3: float, lo: float, hi: float) -> float | None:
    """A real root of a0 + a1 s + a2 s^2 + a3 s^3 in [lo, hi] in closed form (Cardano's formula, or
    the trigonometric one when there are three real roots); None if it is not a cubic or no root
    lies there."""
    if a3 == 0.0:
        return None
    b, c, d = a2 / a3, a1 / a3, a0 / a3
    p = c - b * b / 3.0                     # depressed: u^3 + p u + q = 0 with s = u - b/3
    q = 2.0 * b ** 3 / 27.0 - b * c / 3.0 + d
    disc = q * q / 4.0 + p ** 3 / 27.0
    if not math.isfinite(disc):
        return None  # NaN times and overflowing coefficients: the iteration decides
    if disc >= 0.0:
        r = math.sqrt(disc)
        u = math.copysign(abs(-q / 2.0 + r) ** (1.0 / 3.0), -q / 2.0 + r)
        v = math.copysign(abs(-q / 2.0 - r) ** (1.0 / 3.0), -q / 2.0 - r)
        candidates = [u + v - b / 3.0]
    else:
        m = 2.0 * math.sqrt(-p / 3.0)
        phi = math.acos(max(-1.0, min(1.0, 3.0 * q / (p * m))))
        candidates = [m * math.cos((phi - 2.0 * math.pi * k) / 3.0) - b / 3.0 for k in range(3)]
    inside = [x for x in candidates if lo <= x <= hi]
    return inside[0] if inside else None


def _scalar_root(a0: float, a1: float, a2: float, a3: float, ss: float, lo: float, hi: float,
                 iterations: int) -> tuple[float, float, float]:
    """:func:`_monotone_root`'s iteration for one root, on floats.

    The roots left over are near a stationary point of x(s), where Newton crawls and the bracket
    only halves; Cardano's formula (a monotone cubic has one real root) lands next to them, and the
    iteration stops once x(s) - t is at float64 resolution: s cannot be pinned better there.
    """
    start = _cubic_root_in(a0, a1, a2, a3, lo, hi)
    if start is not None:
        ss = start
    scale = 4.0 * 2.0 ** -52 * (abs(a0) + abs(a1) + abs(a2) + abs(a3))
    for _ in range(iterations):
        f = ((a3 * ss + a2) * ss + a1) * ss + a0
        if abs(f) <= scale:
            return ss, ss, ss
        lo = ss if f <= 0.0 else lo
        hi = ss if f >= 0.0 else hi
        fp = (3.0 * a3 * ss + 2.0 * a2) * ss + a1
        step = f / fp if fp != 0.0 else (math.copysign(math.inf, f) if f != 0.0 else math.nan)
        new = ss - step
        small = abs(step) <= _SOLVE_TOL
        newton = lo < new < hi or small
        ss = min(max(new, lo), hi) if newton else 0.5 * (lo + hi)
        if small or hi - lo <= _SOLVE_TOL:
            break
    return ss, lo, hi


class TableTooLarge(Exception):
    """A :class:`BezierTable` would need more nodes than allowed."""


class BezierTable:
    """Piecewise quintic-Hermite table of a curve's corrected Bezier segments as functions of time.

    Per segment, nodes uniform in s carry exact x(s), y(s) and the first two derivatives of y with
    respect to x (chain rule through x(s)); each node interval holds the quintic Hermite polynomial
    of y in the interval's local coordinate u. A segment gets as many nodes as its error check asks
    for: at test points, the table must agree with y(s) to 1e-10 times the segment's largest |dy/ds|,
    i.e. better than the value an error of 1e-10 in s could make. Segments where x' nearly vanishes
    are marked hard and evaluated through :func:`solve_s` instead.
    """

    def __init__(self, times, values, cx, cy, first_nodes: int = 4, max_nodes: int = 512,
                 node_budget: int | None = None):
        """Build the table; raises :class:`TableTooLarge` if it would need more than
        ``node_budget`` nodes (the caller then solves per sample instead)."""
        nseg = cx.shape[1]
        k = np.full(nseg, first_nodes, dtype=np.intp)
        nodes = self._build(times, cx, cy, k)
        # The Hermite error falls like k^-6: size every segment from the first estimate, then
        # double where the check still fails.
        hard = nodes["degenerate"]
        want = first_nodes * (np.maximum(nodes["err"], 1e-300) ** (1.0 / 6.0)) * 1.25
        k = np.where(hard, 1, np.clip(np.ceil(want), 2, max_nodes)).astype(np.intp)
        if node_budget is not None and int(k.sum()) > node_budget:
            raise TableTooLarge(f"a Bezier table for {nseg} segments needs {int(k.sum())} nodes; "
                                f"budget {node_budget}")
        while True:
            nodes = self._build(times, cx, cy, k)
            hard |= nodes["degenerate"]
            bad = (nodes["err"] > 1.0) & ~hard
            hard |= bad & (k >= max_nodes)
            bad &= ~hard
            if not bad.any():
                break
            k[bad] = np.minimum(2 * k[bad], max_nodes)
        seg = nodes["seg"]
        n_int = seg.shape[0]
        self.x = np.append(nodes["x"], times[-1])  # node times, (N,)
        self.index = np.arange(n_int + 1, dtype=np.float64)
        q = np.zeros((6, n_int + 1))
        q[:, :n_int] = nodes["q"]
        q[0, n_int] = values[-1]  # past the last key: constant, like Blender's constant extrapolation
        self.q = q
        self.seg = np.append(seg, nseg - 1)
        self.hard = np.append(hard[seg], False)
        self.any_hard = bool(self.hard.any())
        self.cx, self.cy = cx, cy
        self.x_end = times[1:]

    @staticmethod
    def _build(times, cx, cy, k) -> dict:
        """Nodes for ``k`` intervals per segment; 'err' is the checked error over its tolerance."""
        nseg = k.shape[0]
        # k + 1 points per segment (s = 0, 1/k, ..., 1). Every point but the last starts an interval
        # to the next point; those starting at a segment's end point are computed and dropped.
        first_point = np.concatenate([[0], np.cumsum(k + 1)[:-1]])
        pseg = np.repeat(np.arange(nseg), k + 1)
        plocal = np.arange(pseg.shape[0]) - first_point[pseg]
        pk = k[pseg]
        ps = plocal / pk
        c, cc = cx[:, pseg], cy[:, pseg]
        px = horner(c, ps)
        px[first_point] = times[:-1]  # exact key times at segment ends
        px[first_point + k] = times[1:]
        pdx, pddx = _d1(c, ps), _d2(c, ps)
        py, pdy, pddy = horner(cc, ps), _d1(cc, ps), _d2(cc, ps)
        keep = (plocal < pk)[:-1]
        h = px[1:] - px[:-1]
        # x' tiny against the segment's mean slope: y(x) is not smooth there.
        length = (times[1:] - times[:-1])[pseg[:-1]]
        degenerate_node = ~(np.minimum(pdx[:-1], pdx[1:]) > 1e-3 * length) | ~(h > 0)
        degenerate_node &= keep
        hh = np.where(keep & ~degenerate_node, h, 1.0)
        # Degenerate intervals give infinities here; they are zeroed and solved per sample instead.
        with np.errstate(all="ignore"):
            # dY/du and d2Y/du2 with u = (x - x_a) / h, from y(s) and x(s).
            m = pdy / pdx
            kk = (pddy * pdx - pdy * pddx) / pdx ** 3
            m_a, m_b = hh * m[:-1], hh * m[1:]
            k_a, k_b = hh * hh * kk[:-1], hh * hh * kk[1:]
            y_a = py[:-1]
            dy = py[1:] - y_a
            q = np.array([y_a, m_a, 0.5 * k_a,
                          10.0 * dy - 6.0 * m_a - 4.0 * m_b - 0.5 * (3.0 * k_a - k_b),
                          -15.0 * dy + 8.0 * m_a + 7.0 * m_b + 0.5 * (3.0 * k_a - 2.0 * k_b),
                          6.0 * dy - 3.0 * m_a - 3.0 * m_b - 0.5 * (k_a - k_b)])
            bad_q = degenerate_node | ~keep
            q[:, bad_q] = 0.0
            err = np.zeros(h.shape[0])
            ca, cca = c[:, :-1], cc[:, :-1]
            for w in (0.25, 0.5):
                s_w = ps[:-1] + w / pk[:-1]
                u = (horner(ca, s_w) - px[:-1]) / hh
                err = np.maximum(err, np.abs(_horner6(q, u) - horner(cca, s_w)))
        err[bad_q] = 0.0
        # Tolerance: what an error of _S_TOL in s can do to y, floored at float64 resolution.
        slope = np.maximum.reduceat(np.abs(pdy), first_point)
        size = np.maximum.reduceat(np.abs(py), first_point)
        tol = np.maximum(_S_TOL * slope, 1e-15 * size) + 1e-300
        err = np.append(err, 0.0)
        seg_err = np.maximum.reduceat(err, first_point)
        degenerate = np.logical_or.reduceat(np.append(degenerate_node, False), first_point)
        return dict(x=px[:-1][keep], seg=pseg[:-1][keep], q=q[:, keep], err=seg_err / tol, degenerate=degenerate)

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        """Curve values at (m,) times, constant outside the key range. Returns (m,) float64."""
        out = np.empty(t.shape[0])
        # Blocks small enough for the dozen passes below to stay in cache.
        block = min(_BLOCK, t.shape[0])
        fi_buf = np.empty(block)
        j_buf = np.empty(block, dtype=np.intp)
        tmp_buf = np.empty(block)
        q = self.q
        for start in range(0, t.shape[0], block):
            tb = t[start:start + block]
            n = tb.shape[0]
            u, j, tmp, y = fi_buf[:n], j_buf[:n], tmp_buf[:n], out[start:start + n]
            u[:] = np.interp(tb, self.x, self.index)
            np.copyto(j, u, casting="unsafe")  # truncation: the interval
            np.subtract(u, j, out=u)  # its local coordinate
            np.take(q[5], j, out=y, mode="clip")
            for row in (4, 3, 2, 1, 0):
                y *= u
                y += np.take(q[row], j, out=tmp, mode="clip")
            if self.any_hard:
                sel = np.flatnonzero(np.take(self.hard, j, mode="clip"))
                if sel.size:
                    seg = np.take(self.seg, j[sel], mode="clip")
                    s_sel = solve_s(self.cx[:, seg], tb[sel], self.x_end[seg])
                    y[sel] = horner(self.cy[:, seg], s_sel)
        return out


def _d1(c, s):
    return (3.0 * c[3] * s + 2.0 * c[2]) * s + c[1]


def _d2(c, s):
    return 6.0 * c[3] * s + 2.0 * c[2]


def _horner6(q, u):
    return ((((q[5] * u + q[4]) * u + q[3]) * u + q[2]) * u + q[1]) * u + q[0]


__all__ = ["BezierTable", "TableTooLarge", "horner", "segment_polynomials", "solve_s"]
