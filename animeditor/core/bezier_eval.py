"""Evaluation of Bezier F-curve segments: Blender's handle correction, then y(s) where x(s) = t.

Each segment from key i to key i+1 is the 2-D cubic with control points (key i, its right handle,
key i+1's left handle, key i+1). ``BKE_fcurve_correct_bezpart`` first shortens a handle reaching past
the other key (keeping its direction), which makes x(s) monotone on [0, 1] (each handle's x-size is
at most the segment's duration, so the Bernstein coefficients of x' satisfy b1 >= -sqrt(b0 b2)).

Two vectorised solvers give s:

* :func:`solve_s`, a bracketed Newton iteration with a bisection safeguard, for any samples;
* :class:`BezierTable`, for many samples: per segment, nodes uniform in s with exact x(s) and
  ds/dx = 1/x'(s); a cubic Hermite interpolant of s(x) per node interval, refined per segment until
  its error is below 1e-11 in s. ``np.interp`` on the node times then finds the interval and the
  local coordinate in one pass, and evaluation is two Horner schemes. Segments where x'(s) nearly
  vanishes (handles of zero time length, or both handles clipped) keep :func:`solve_s`.
"""

from __future__ import annotations

import numpy as np

_FLT_EPSILON = 1.1920928955078125e-07
_S_TOL = 1e-11  # wanted accuracy in s (the requirement is 1e-9)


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
    with np.errstate(divide="ignore", invalid="ignore"):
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


def solve_s(cx: np.ndarray, t: np.ndarray, max_iter: int = 100) -> np.ndarray:
    """Parameters s in [0, 1] with x(s) = t, for (4, m) x-coefficients of monotone cubics.

    Needs x(0) <= t <= x(1). Converges to |error| < ~1e-11 wherever x' does not vanish at the root.
    """
    c0 = cx[0] - t
    c1, c2, c3 = cx[1], cx[2], cx[3]
    width = c1 + c2 + c3  # x(1) - x(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.clip(np.where(width > 0, -c0 / width, 0.5), 0.0, 1.0)
    lo = np.zeros_like(s)
    hi = np.ones_like(s)
    todo = np.arange(s.shape[0])
    for it in range(max_iter):
        ss, a0, a1, a2, a3 = s[todo], c0[todo], c1[todo], c2[todo], c3[todo]
        f = ((a3 * ss + a2) * ss + a1) * ss + a0
        l = np.where(f <= 0.0, ss, lo[todo])
        h = np.where(f >= 0.0, ss, hi[todo])
        fp = (3.0 * a3 * ss + 2.0 * a2) * ss + a1
        with np.errstate(divide="ignore", invalid="ignore"):
            step = f / fp
        new = ss - step
        newton = (new > l) & (new < h)
        new = np.where(newton, new, 0.5 * (l + h))
        s[todo], lo[todo], hi[todo] = new, l, h
        # f == 0 collapses the bracket onto ss, so exact roots stay exact.
        done = (newton & (np.abs(step) <= _S_TOL)) | (h - l <= _S_TOL)
        if it >= 3 or done.all():
            todo = todo[~done]
            if todo.size == 0:
                break
    s[np.isnan(t)] = np.nan
    return s


class BezierTable:
    """Piecewise cubic-Hermite inverse s(x) of a curve's corrected Bezier segments (see module doc)."""

    def __init__(self, times, values, cx, cy, first_nodes: int = 16, max_nodes: int = 1024):
        nseg = cx.shape[1]
        length = times[1:] - times[:-1]
        k = np.full(nseg, first_nodes, dtype=np.intp)
        hard = np.zeros(nseg, dtype=bool)
        while True:
            nodes = self._build(times, cx, k, length)
            err, degenerate = nodes.pop("err"), nodes.pop("degenerate")
            hard |= degenerate
            bad = (err > _S_TOL) & ~hard
            grow = bad & (k < max_nodes)
            hard |= bad & ~grow
            if not grow.any():
                break
            # Hermite error falls like k^-4: jump straight to the size the estimate asks for.
            factor = np.ceil(np.log2(np.maximum((err[grow] / _S_TOL) ** 0.25, 2.0)))
            k[grow] = np.minimum(k[grow] << factor.astype(np.intp), max_nodes)
        seg = nodes["seg"]
        n_int = seg.shape[0]
        self.x = np.append(nodes["x"], times[-1])  # node times, (N,)
        self.index = np.arange(n_int + 1, dtype=np.float64)
        q = np.zeros((4, n_int + 1))
        q[:, :n_int] = nodes["q"]
        p = np.zeros((4, n_int + 1))
        p[:, :n_int] = cy[:, seg]
        p[0, n_int] = values[-1]  # past the last key: constant, like Blender's constant extrapolation
        self.q = q
        self.p = p
        self.seg = np.append(seg, nseg - 1)
        self.hard = np.append(hard[seg], False)
        self.any_hard = bool(self.hard.any())
        self.cx = cx

    @staticmethod
    def _build(times, cx, k, length) -> dict:
        nseg = k.shape[0]
        start = np.concatenate([[0], np.cumsum(k)[:-1]])
        seg = np.repeat(np.arange(nseg), k)
        kk = k[seg]
        local = np.arange(seg.shape[0]) - start[seg]
        s_a = local / kk
        s_b = (local + 1) / kk
        c = cx[:, seg]
        x_a = horner(c, s_a)
        x_a[local == 0] = times[:-1][seg[local == 0]]  # exact key times at segment starts
        x_b = np.append(x_a[1:], times[-1])
        deriv = np.array([c[1], 2.0 * c[2], 3.0 * c[3]])
        d_a = (deriv[2] * s_a + deriv[1]) * s_a + deriv[0]
        d_b = (deriv[2] * s_b + deriv[1]) * s_b + deriv[0]
        h = x_b - x_a
        # x' tiny against the segment's mean slope (1 in these units after dividing by length):
        # s(x) is not smooth there, so leave those segments to the iterative solver.
        rel = np.minimum(d_a, d_b) / length[seg]
        degenerate_node = ~(rel > 1e-3) | ~(h > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            m_a = np.where(degenerate_node, 0.0, h / d_a)
            m_b = np.where(degenerate_node, 0.0, h / d_b)
        ds = s_b - s_a
        q = np.array([s_a, m_a, 3.0 * ds - 2.0 * m_a - m_b, -2.0 * ds + m_a + m_b])
        q[:, degenerate_node] = np.array([s_a, ds, 0.0 * ds, 0.0 * ds])[:, degenerate_node]
        err = np.zeros(seg.shape[0])
        for w in (0.25, 0.5, 0.75):
            s_w = s_a + w * ds
            with np.errstate(divide="ignore", invalid="ignore"):
                u = (horner(c, s_w) - x_a) / h
            err = np.maximum(err, np.abs(horner(q, np.nan_to_num(u)) - s_w))
        seg_err = np.zeros(nseg)
        np.maximum.at(seg_err, seg, np.where(degenerate_node, 0.0, err))
        degenerate = np.zeros(nseg, dtype=bool)
        degenerate[seg[degenerate_node]] = True
        return dict(x=x_a, seg=seg, q=q, err=seg_err, degenerate=degenerate)

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        """Curve values at (m,) times, constant outside the key range. Returns (m,) float64."""
        fi = np.interp(t, self.x, self.index)
        j = fi.astype(np.intp)
        u = np.subtract(fi, j, out=fi)
        q, p = self.q, self.p
        buf = np.empty_like(u)
        s = np.take(q[3], j, mode="clip")
        s *= u
        s += np.take(q[2], j, out=buf, mode="clip")
        s *= u
        s += np.take(q[1], j, out=buf, mode="clip")
        s *= u
        s += np.take(q[0], j, out=buf, mode="clip")
        if self.any_hard:
            sel = np.flatnonzero(np.take(self.hard, j, mode="clip"))
            if sel.size:
                seg = np.take(self.seg, j[sel], mode="clip")
                s[sel] = solve_s(self.cx[:, seg], t[sel])
        y = np.take(p[3], j, mode="clip")
        y *= s
        y += np.take(p[2], j, out=buf, mode="clip")
        y *= s
        y += np.take(p[1], j, out=buf, mode="clip")
        y *= s
        y += np.take(p[0], j, out=buf, mode="clip")
        return y


__all__ = ["BezierTable", "horner", "segment_polynomials", "solve_s"]
