"""The inverse s(x) of Bezier segments' time polynomials, tabulated once for single-time evaluation.

Evaluating a Bezier F-curve segment at time t solves x(s) = t, then returns y(s). For one sample
per segment (a document frame: every curve at one time) the iterative solve dominates. Where x(s)
is well conditioned (x' no smaller than a twentieth of the segment's mean slope), s(x) is smooth:
a degree-8 Chebyshev interpolant on each quarter of the segment's time span, checked at build time
to 2e-3, lands close enough that four Newton steps (quadratic convergence; the slope bound keeps
the constant below ~120) reach the root to float64 resolution, with no convergence test and no
bracket. Segments that fail the checks are left to :func:`animeditor.core.bezier_eval.solve_s`.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.bezier_eval import solve_s

_DEGREE = 8
_NODES = _DEGREE + 1
_PIECES = 4               # Chebyshev pieces per segment, equal in time
_FIT_TOL = 2e-3           # fit error in s allowed at the check points
_NEWTON_STEPS = 4         # from 2e-3: ~5e-4, ~3e-5, ~1e-7, ~2e-12 at worst (C <= 120), ~1e-16 typically
_MIN_SLOPE = 0.05         # x'(s) >= this fraction of x(1) - x(0) everywhere on the segment

_U = np.cos(np.pi * (np.arange(_NODES) + 0.5) / _NODES)                       # Chebyshev nodes in [-1, 1]
_FIT = (2.0 / _NODES) * np.cos(np.outer(np.arange(_NODES), np.arccos(_U)))     # T_j(u_k) scaled, (j, k)
_FIT[0] *= 0.5                                                                # coeffs = s_k @ _FIT.T
_CHECK_U = np.cos(np.pi * np.arange(1, _NODES) / _NODES)                      # between the nodes


def _clenshaw(coeffs: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Chebyshev series (m, D+1) at (m,) points u."""
    b1 = np.zeros_like(u)
    b2 = np.zeros_like(u)
    two_u = 2.0 * u
    for j in range(coeffs.shape[1] - 1, 0, -1):
        b1, b2 = two_u * b1 - b2 + coeffs[:, j], b1
    return u * b1 - b2 + coeffs[:, 0]


def _piece_points(x0: np.ndarray, w: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Times (r, P, len(u)) at Chebyshev points u of every piece of r segments."""
    piece = np.arange(_PIECES)[None, :, None]
    return x0[:, None, None] + w[:, None, None] * (piece + 0.5 * (u[None, None, :] + 1.0)) / _PIECES


class BezierInverse:
    """s(x) for (4, k) power-basis x-polynomials ``cx`` of segments (those with ``use`` True).

    ``fast`` (k,) bool marks the segments :meth:`solve` handles.
    """

    def __init__(self, cx: np.ndarray, use: np.ndarray) -> None:
        k = cx.shape[1]
        self.cx = cx
        self.x0 = cx[0]
        with np.errstate(all="ignore"):
            self.width = cx[1] + cx[2] + cx[3]
            vertex = np.clip(np.where(cx[3] != 0, -cx[2] / (3.0 * cx[3]), 0.0), 0.0, 1.0)
            slopes = [cx[1] + 2.0 * cx[2] * s + 3.0 * cx[3] * s * s for s in (0.0, 1.0, vertex)]
            fast = use & (self.width > 0) & (np.minimum.reduce(slopes) >= _MIN_SLOPE * self.width)
        self.coeffs = np.zeros((k * _PIECES, _NODES))   # row = segment * P + piece
        rows = np.flatnonzero(fast)
        if rows.size:
            c = cx[:, rows]
            x0, w = self.x0[rows], self.width[rows]

            def exact(points):  # solve_s at (r, P, q) times of the r segments
                q = points.shape[2]
                return solve_s(np.repeat(c, _PIECES * q, axis=1), points.reshape(-1)).reshape(points.shape)

            coeffs = exact(_piece_points(x0, w, _U)) @ _FIT.T                      # (r, P, N)
            check = exact(_piece_points(x0, w, _CHECK_U))                          # (r, P, q)
            q = _CHECK_U.size
            fitted = _clenshaw(np.repeat(coeffs.reshape(-1, _NODES), q, axis=0),
                               np.tile(_CHECK_U, rows.size * _PIECES)).reshape(check.shape)
            ok = np.max(np.abs(fitted - check), axis=(1, 2)) <= _FIT_TOL
            fast[rows[~ok]] = False
            target = (rows[:, None] * _PIECES + np.arange(_PIECES)[None, :]).reshape(-1)
            self.coeffs[target] = coeffs.reshape(-1, _NODES)
        self.fast = fast

    def solve(self, segments: np.ndarray, t: np.ndarray) -> np.ndarray:
        """s in [0, 1] with x(s) = t on fast ``segments`` (m,), for times t (m,) inside them."""
        where = (t - self.x0[segments]) * (_PIECES / self.width[segments])
        piece = np.clip(where.astype(np.intp), 0, _PIECES - 1)
        s = _clenshaw(self.coeffs[segments * _PIECES + piece], 2.0 * (where - piece) - 1.0)
        c = self.cx[:, segments]
        for _ in range(_NEWTON_STEPS):
            f = ((c[3] * s + c[2]) * s + c[1]) * s + c[0] - t
            s = s - f / ((3.0 * c[3] * s + 2.0 * c[2]) * s + c[1])
        return np.clip(s, 0.0, 1.0)
