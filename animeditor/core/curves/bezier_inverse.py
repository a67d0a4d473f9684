"""The inverse s(x) of Bezier segments' time polynomials, tabulated for single-time evaluation.

Evaluating a Bezier F-curve segment at time t solves x(s) = t, then returns y(s). For one sample
per segment (a document frame: every curve at one time) the iterative solve dominates. Where x(s)
is monotone with x' bounded away from zero, s(x) is analytic: a degree-8 polynomial on each of P
pieces of the segment lands close enough that three Newton steps reach the root to float64
resolution, with no convergence test and no bracket.

"Close enough" is checked per piece: after a step Newton's error is at most K e^2 with
K = max|x''| / (2 min x') over the piece's range of s, so three steps leave K^7 e^8; the fit's
error e is measured at the extrema of the node polynomial (and the piece ends) and taken twice
over, and the bound must come out below 1e-16.

Pieces are equal in time (P = 4, 8, ..., 64: the piece is floor((t - x0) P / width)) where that
suffices. Where x'(s) gets small, s(x) turns steep over a short time, and equal times would need
thousands of pieces; those segments (and any with min x' down to 1e-5 of the mean slope) are cut
into pieces equal in s instead (P = 16, ..., 512), whose piece for a time is found by a search
over their start times. What neither covers is left to :func:`animeditor.core.curves.bezier_eval.solve_s`.

The pieces are stored in the power basis of the local coordinate u in [-1, 1] (Chebyshev
interpolation at the nodes, converted once), so evaluation is one Horner scheme. The fit's exact
values come from :func:`~animeditor.core.curves.bezier_eval.solve_s` started from the chord.

It pays for itself: one frame of ``benchmarks/bench_document.py``'s 1,000 curves takes 0.09 ms
with it and 0.60-0.72 ms with every Bezier row left to ``solve_s``; for dense sampling of one curve
:class:`~animeditor.core.curves.bezier_eval.BezierTable` is ~18x faster (see ``bezier_eval``).
"""

from __future__ import annotations

import numpy as np

from animeditor.core.curves.bezier_eval import horner, solve_s

DEGREE = 8
NODES = DEGREE + 1
NEWTON_STEPS = 3
_FIRST_PIECES = 4
_MAX_PIECES = 64
_FIRST_PIECES_BY_PARAMETER = 16
_MAX_PIECES_BY_PARAMETER = 512
_MIN_SLOPE = 1e-3         # x'(s) >= this fraction of x(1) - x(0) everywhere on the segment
_MIN_SLOPE_BY_PARAMETER = 1e-5
_FINAL_ERROR = 1e-16      # error in s aimed for after the Newton steps
_MARGIN = 2.0             # the fit's largest error, as a multiple of the largest seen at the check points


def _chebyshev_to_power() -> np.ndarray:
    """(D+1, D+1) M with T_j(u) = sum_k M[j, k] u^k."""
    m = np.zeros((NODES, NODES))
    m[0, 0] = 1.0
    m[1, 1] = 1.0
    for j in range(2, NODES):
        m[j, 1:] = 2.0 * m[j - 1, :-1]
        m[j] -= m[j - 2]
    return m


_U = np.cos(np.pi * (np.arange(NODES) + 0.5) / NODES)                        # Chebyshev nodes in [-1, 1]
_FIT = (2.0 / NODES) * np.cos(np.outer(np.arange(NODES), np.arccos(_U)))      # T_j(u_k) scaled, (j, k)
_FIT[0] *= 0.5                                                               # cheb coeffs = s_k @ _FIT.T
_NODES_TO_POWER = _FIT.T @ _chebyshev_to_power()                             # power coeffs = s_k @ this
_CHECK_U = np.cos(np.pi * np.arange(NODES + 1) / NODES)                       # between the nodes, and the ends
_CHECK_POWERS = _CHECK_U[None, :] ** np.arange(NODES)[:, None]               # (D+1, q): u^k


def horner_u(coeffs: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Power-basis polynomials (D+1, m), lowest degree first, at (m,) points u."""
    s = coeffs[DEGREE]
    for j in range(DEGREE - 1, -1, -1):
        s = s * u + coeffs[j]
    return s


def newton(c0t: np.ndarray, c1, c2, c3, d1, d2, s: np.ndarray) -> np.ndarray:
    """:data:`NEWTON_STEPS` Newton steps on c0t + c1 s + c2 s^2 + c3 s^3 = 0 (d1 = 2 c2, d2 = 3 c3)."""
    for _ in range(NEWTON_STEPS):
        s = s - (((c3 * s + c2) * s + c1) * s + c0t) / ((d2 * s + d1) * s + c1)
    return s


def _fit(cx: np.ndarray, pieces: int, by_parameter: bool):
    """Pieces of s(x) for (4, r) segments: power-basis coefficients (r, P, D+1), each piece's start time (r, P) and 2 / its duration
    (r, P), and whether all of a segment's pieces are close enough for the Newton steps (r,) bool.

    The pieces are equal in time, or (``by_parameter``) equal in s: near a point where x'(s) is
    small s(x) changes fast, and pieces equal in s put many short ones there. The fit error is
    measured at the extrema of the node polynomial (where Chebyshev interpolation errs most);
    Newton's constant K = max|x''| / (2 min x') is taken over each piece's own range of s.
    """
    x0 = cx[0]
    width = cx[1] + cx[2] + cx[3]
    j = np.arange(pieces)
    if by_parameter:
        bounds = horner(cx[:, :, None], (np.arange(pieces + 1) / pieces)[None, :])    # (r, P+1)
        bounds[:, 0], bounds[:, -1] = x0, x0 + width
        start, duration = bounds[:, :-1], np.diff(bounds, axis=1)
    else:
        start = x0[:, None] + width[:, None] * j[None, :] / pieces
        duration = np.repeat((width / pieces)[:, None], pieces, axis=1)
    def exact(u):  # solve_s at the times of points u of every piece: (r, P, len(u))
        times = start[:, :, None] + duration[:, :, None] * 0.5 * (u[None, None, :] + 1.0)
        times = np.clip(times, x0[:, None, None], (x0 + width)[:, None, None]).reshape(-1)
        return solve_s(np.repeat(cx, pieces * u.shape[0], axis=1), times).reshape(-1, pieces, u.shape[0])

    coeffs = exact(_U) @ _NODES_TO_POWER
    check = exact(_CHECK_U)                                  # includes both piece ends
    error = np.max(np.abs(coeffs @ _CHECK_POWERS - check), axis=2)          # (r, P)
    lo, hi = check[:, :, -1], check[:, :, 0]                 # s at the piece's start and end
    c1, c2, c3 = (cx[i][:, None] for i in (1, 2, 3))
    vertex = np.clip(np.where(c3 != 0, -c2 / (3.0 * c3), lo), lo, hi)
    min_slope = np.minimum.reduce([c1 + 2.0 * c2 * s + 3.0 * c3 * s * s for s in (lo, hi, vertex)])
    max_curvature = np.maximum(np.abs(2.0 * c2 + 6.0 * c3 * lo), np.abs(2.0 * c2 + 6.0 * c3 * hi))
    k = np.maximum(max_curvature / (2.0 * np.maximum(min_slope, 1e-300)), 1.0)
    steps = 2 ** NEWTON_STEPS
    bound = k ** (steps - 1) * (_MARGIN * error) ** steps    # error in s after the steps
    ok = np.all((bound <= _FINAL_ERROR) & (k * _MARGIN * error <= 0.1) & (min_slope > 0) & (duration > 0), axis=1)
    return coeffs, start, 2.0 / duration, ok


class BezierInverse:
    """s(x) for (4, k) power-basis x-polynomials ``cx`` of segments (those with ``use`` True).

    ``fast`` (k,) bool marks the segments :meth:`solve` handles. Each has ``pieces`` (k,) pieces,
    the first at column ``base`` (k,) of ``coeffs`` ((D+1, columns), power basis in u, lowest degree
    first) with its start time in ``piece_start`` and 2 / its duration in ``piece_scale``
    (u = (t - start) * scale - 1). ``by_parameter`` (k,) marks segments cut into pieces equal in s,
    whose piece for a time must be searched; the others are cut equal in time
    (piece = floor((t - x0) * pieces / width)).
    """

    def __init__(self, cx: np.ndarray, use: np.ndarray) -> None:
        k = cx.shape[1]
        self.cx = cx
        self.x0 = cx[0]
        with np.errstate(all="ignore"):
            self.width = cx[1] + cx[2] + cx[3]
            vertex = np.clip(np.where(cx[3] != 0, -cx[2] / (3.0 * cx[3]), 0.0), 0.0, 1.0)
            min_slope = np.minimum.reduce([cx[1] + 2.0 * cx[2] * s + 3.0 * cx[3] * s * s for s in (0.0, 1.0, vertex)])
            candidate = use & (self.width > 0) & (min_slope >= _MIN_SLOPE_BY_PARAMETER * self.width)
            steep = min_slope >= _MIN_SLOPE * self.width
        self.pieces = np.zeros(k, dtype=np.intp)
        self.base = np.zeros(k, dtype=np.intp)
        self.by_parameter = np.zeros(k, dtype=bool)
        blocks, starts, scales = [], [], []
        columns = 0
        pending = np.flatnonzero(candidate & steep)
        for by_parameter, first, last in ((False, _FIRST_PIECES, _MAX_PIECES),
                                          (True, _FIRST_PIECES_BY_PARAMETER, _MAX_PIECES_BY_PARAMETER)):
            if by_parameter:  # what equal times could not fit, and the segments with a flatter x(s)
                pending = np.sort(np.concatenate([pending, np.flatnonzero(candidate & ~steep)]))  # (disjoint)
            pieces = first
            while pending.size and pieces <= last:
                with np.errstate(all="ignore"):
                    coeffs, start, scale, ok = _fit(cx[:, pending], pieces, by_parameter)
                done = pending[ok]
                self.pieces[done] = pieces
                self.base[done] = columns + pieces * np.arange(done.size)
                self.by_parameter[done] = by_parameter
                columns += pieces * done.size
                blocks.append(coeffs[ok].reshape(-1, NODES))
                starts.append(start[ok].reshape(-1))
                scales.append(scale[ok].reshape(-1))
                pending = pending[~ok]
                pieces *= 2
        self.fast = self.pieces > 0
        self.coeffs = np.ascontiguousarray(np.concatenate(blocks).T) if blocks else np.zeros((NODES, 0))
        self.piece_start = np.concatenate(starts) if starts else np.zeros(0)
        self.piece_scale = np.concatenate(scales) if scales else np.zeros(0)

    def solve(self, segments: np.ndarray, t: np.ndarray) -> np.ndarray:
        """s in [0, 1] with x(s) = t on fast ``segments`` (m,), for times t (m,) inside them."""
        pieces = self.pieces[segments]
        where = (t - self.x0[segments]) * (pieces / self.width[segments])
        column = self.base[segments] + np.minimum(where.astype(np.intp), pieces - 1)
        search = np.flatnonzero(self.by_parameter[segments])
        if search.size:  # the last piece starting at or before t
            ends = self.base[segments[search]] + pieces[search]
            for i, first, end in zip(search.tolist(), self.base[segments[search]].tolist(), ends.tolist()):
                column[i] = first + max(int(np.searchsorted(self.piece_start[first:end], t[i], side="right")) - 1, 0)
        u = (t - self.piece_start[column]) * self.piece_scale[column] - 1.0
        s = horner_u(self.coeffs[:, column], u)
        c = self.cx[:, segments]
        s = newton(c[0] - t, c[1], c[2], c[3], 2.0 * c[2], 3.0 * c[3], s)
        return np.clip(s, 0.0, 1.0)
