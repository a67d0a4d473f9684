"""Blender's continuous-acceleration auto handles (``BKE_nurb_handle_smooth_fcurve``).

For each run of free auto keys (auto/auto_clamped on both sides and not locked at an extreme) the
handle heights ``h[i]`` (right handle y offset of key i; handle x sizes are a third of the interval)
satisfy a tridiagonal system expressing continuity of the second derivative at every key, with
zero-acceleration or fixed-handle boundary conditions at the ends of the run and, on a fully cyclic
curve, a cyclic system. ``auto_clamped`` adds bounds on ``h`` (no reversal, no overshoot), enforced by
Blender's lock/unlock iteration around the solver. This is a line-by-line port: the per-key work is
sequential by nature (Thomas algorithm) and runs on Python floats, which handles 10,000 keys in well
under a second.
"""

from __future__ import annotations

import math

import numpy as np

from animeditor.core import vocabulary as V

_FLT_MAX = 3.4028234663852886e38
_SOLVED_TYPES = (V.H_AUTO, V.H_AUTO_CLAMPED, V.H_VECTOR)


def smooth_auto_handles(times, values, hl, hr, tl, tr, locked, cycle: bool, fps: float) -> None:
    """Second pass of Blender's handle recalculation, in place on (n, 2) ``hl``/``hr``.

    ``locked`` (n,) bool marks keys the first pass locked (Blender's ``HD_AUTOTYPE_LOCKED_FINAL``);
    ``cycle`` is the cyclic flag of the first pass. ``fps`` converts time to frames where Blender
    measures lengths (aligned neighbours).
    """
    pts = _Points(times, values, hl, hr, tl, tr, locked, fps)
    total = pts.n
    free = [pts.free_auto(i) for i in range(total)]
    cyclic = cycle and free[0] and free[total - 1]
    search_base = 0
    if cyclic:
        for i in range(1, total - 1):
            if not free[i]:
                search_base = i
                break
        if search_base == 0:
            _smooth_run(pts, 0, total, True)
            pts.store(hl, hr)
            return
    start, count = search_base, 1
    j = start + 1
    for _ in range(1, total):
        if j == total - 1 and cyclic:
            j = 0
        if not free[j]:
            _smooth_run(pts, start, count + 1, cyclic)
            start, count = j, 1
        else:
            count += 1
        j += 1
    if count > 1:
        _smooth_run(pts, start, count, cyclic)
    pts.store(hl, hr)


class _Points:
    """Key data as Python lists (fast scalar access in the sequential solver)."""

    __slots__ = ("n", "x", "y", "hl", "hr", "tl", "tr", "locked", "fps")

    def __init__(self, times, values, hl, hr, tl, tr, locked, fps):
        self.n = len(times)
        self.x = [float(v) for v in times]
        self.y = [float(v) for v in values]
        self.hl = [list(map(float, p)) for p in hl]
        self.hr = [list(map(float, p)) for p in hr]
        self.tl = [int(v) for v in tl]
        self.tr = [int(v) for v in tr]
        self.locked = [bool(v) for v in locked]
        self.fps = float(fps)

    def store(self, hl, hr) -> None:
        hl[:] = np.array(self.hl, dtype=np.float64).reshape(-1, 2)
        hr[:] = np.array(self.hr, dtype=np.float64).reshape(-1, 2)

    def auto(self, htype: int) -> bool:
        return htype == V.H_AUTO or htype == V.H_AUTO_CLAMPED

    def free_auto(self, i: int) -> bool:
        """Blender's ``is_free_auto_point``: auto on both sides and not locked."""
        return self.auto(self.tl[i]) and self.auto(self.tr[i]) and not self.locked[i]

    def clamped(self, i: int) -> bool:
        return V.H_AUTO_CLAMPED in (self.tl[i], self.tr[i])

    def output(self, i: int, right: bool, dy: float, endpoint: bool) -> None:
        """``bezier_output_handle``: set one handle's height; fix up its aligned/mirrored partner."""
        own_type, other_type = (self.tr[i], self.tl[i]) if right else (self.tl[i], self.tr[i])
        if own_type not in _SOLVED_TYPES:
            return
        own, other = (self.hr[i], self.hl[i]) if right else (self.hl[i], self.hr[i])
        own[1] = self.y[i] + dy
        kx, ky = self.x[i], self.y[i]
        if other_type == V.H_ALIGNED:
            f = self.fps
            other_len = math.hypot((kx - other[0]) * f, ky - other[1])
            own_len = math.hypot((kx - own[0]) * f, ky - own[1])
            k = other_len / own_len
            other[0] = kx + (kx - own[0]) * k
            other[1] = ky + (ky - own[1]) * k
        elif endpoint and other_type in _SOLVED_TYPES:
            other[0] = 2.0 * kx - own[0]
            other[1] = 2.0 * ky - own[1]


def _smooth_run(pts: _Points, start: int, count: int, cycle: bool) -> None:
    """``bezier_handle_calc_smooth_fcurve`` for ``count`` keys from ``start`` (wrapping if cyclic)."""
    total = pts.n
    if count < 2:
        return
    full_cycle = start == 0 and count == total and cycle
    # Key indices of the run; on a cycle the last key stands for the first one.
    idx = [start]
    j = start + 1
    for _ in range(1, count):
        idx.append(j)
        if cycle and j == total - 1:
            j = 0
        j += 1
    first = start
    last = start + count - total if start + count > total else start + count - 1

    solve_first = _check_end(pts, first, pts.tr[first], start == 0)
    solve_last = _check_end(pts, last, pts.tl[last], start + count == total)
    if count == 2 and not full_cycle and solve_first == solve_last:
        return

    x, y = pts.x, pts.y
    dx = [math.nan] * count
    dy = [math.nan] * count
    for i in range(1, count):
        k = idx[i]
        dx[i] = x[k] - x[k - 1]
        dy[i] = y[k] - y[k - 1]
    ll = [1.0] * count
    if full_cycle:
        dx[0], dy[0] = dx[count - 1], dy[count - 1]
        ll[0] = ll[count - 1] = dx[1] / dx[0]
    for i in range(1, count - 1):
        ll[i] = dx[i + 1] / dx[i]

    hmax = [_FLT_MAX] * count
    hmin = [-_FLT_MAX] * count
    clamped_cur = pts.clamped(first)
    for i in range(1, count):
        k = idx[i]
        clamped_prev = clamped_cur
        clamped_cur = pts.clamped(k)
        if cycle and k == total - 1:
            clamped_cur = clamped_cur or pts.clamped(0)
        _clamp(hmax, hmin, i - 1, dy[i], clamped_prev)
        _clamp(hmax, hmin, i, dy[i] * ll[i], clamped_cur)

    a = [0.0] * count
    b = [0.0] * count
    c = [0.0] * count
    d = [0.0] * count
    first_adj = last_adj = 0.0
    solve_count = count
    if full_cycle:
        solve_count = count - 1
        hmin[0] = max(hmin[0], hmin[solve_count])
        hmax[0] = min(hmax[0], hmax[solve_count])
        solve_first = solve_last = True
        _eq_continuous(a, b, c, d, dy, ll, 0)
    else:
        if not solve_first:
            size = [pts.hr[first][0] - x[first], pts.hr[first][1] - y[first]]
            first_adj = _handle_adj(size, dx[1])
            a[0], b[0], c[0], d[0] = 0.0, 1.0, 0.0, size[1]
        else:
            a[0], b[0], c[0], d[0] = 0.0, 2.0, 1.0 / ll[1], dy[1]
        if not solve_last:
            size = [x[last] - pts.hl[last][0], y[last] - pts.hl[last][1]]
            last_adj = _handle_adj(size, dx[count - 1])
            e = count - 1
            a[e], b[e], c[e], d[e] = 0.0, 1.0, 0.0, size[1]
        else:
            e = count - 1
            a[e], b[e], c[e], d[e] = ll[e] * ll[e], 2.0 * ll[e], 0.0, dy[e] * ll[e] * ll[e]
    for i in range(1, count - 1):
        _eq_continuous(a, b, c, d, dy, ll, i)
    if not full_cycle:
        # Correction for user handles whose x size is not a third of the interval.
        if count > 2 or solve_last:
            b[1] += ll[1] * first_adj
        if count > 2 or solve_first:
            b[count - 2] += last_adj

    h = _solve_with_limits(a[:solve_count], b[:solve_count], c[:solve_count], d[:solve_count],
                           hmin[:solve_count], hmax[:solve_count])
    if h is None:
        return
    if full_cycle:
        h.append(h[0])
    for i in range(1, count - 1):
        k = idx[i]
        end = k == total - 1
        pts.output(k, False, -h[i] / ll[i], end)
        pts.output(0 if end else k, True, h[i], end)
    if solve_first:
        pts.output(first, True, h[0], start == 0)
    if solve_last:
        pts.output(last, False, -h[count - 1] / ll[count - 1], start + count == total)


def _check_end(pts: _Points, i: int, htype: int, end: bool) -> bool:
    """``bezier_check_solve_end_handle``: whether the run's end handle is an unknown."""
    return htype == V.H_VECTOR or (end and pts.auto(htype) and not pts.locked[i])


def _clamp(hmax: list, hmin: list, i: int, dy: float, clamped: bool) -> None:
    """``bezier_clamp``: auto_clamped neither reverses its own direction nor overshoots the neighbour."""
    if not clamped:
        return
    if dy > 0:
        hmax[i] = min(hmax[i], dy)
        hmin[i] = 0.0
    elif dy < 0:
        hmax[i] = 0.0
        hmin[i] = max(hmin[i], dy)
    else:
        hmax[i] = hmin[i] = 0.0


def _eq_continuous(a, b, c, d, dy, ll, i) -> None:
    a[i] = ll[i] * ll[i]
    b[i] = 2.0 * (ll[i] + 1.0)
    c[i] = 1.0 / ll[i + 1]
    d[i] = dy[i] * ll[i] * ll[i] + dy[i + 1]


def _handle_adj(size: list, dx: float) -> float:
    """``bezier_calc_handle_adj``: scale a fixed handle to fit; its x-size deviation from a third."""
    fac = dx / (size[0] + dx / 3.0)
    if fac < 1.0:
        size[0] *= fac
        size[1] *= fac
    return 1.0 - 3.0 * size[0] / dx


def _solve_with_limits(a, b, c, d, hmin, hmax):
    """``tridiagonal_solve_with_limits``: solve, lock unknowns outside their bounds, retry, unlock.

    Returns the solution list, or None where Blender's solver reports failure.
    """
    n = len(a)
    a0, b0, c0, d0 = a[:], b[:], c[:], d[:]
    locked = [False] * n
    unlocks = [0] * n
    while True:
        h = _tridiagonal_cyclic(a, b, c, d)
        if h is None:
            return None
        overshoot = unlocked = did_lock = False
        all_targets = False
        while True:
            for i in range(n):
                if hmin[i] <= h[i] <= hmax[i]:
                    continue
                overshoot = True
                target = hmax[i] if h[i] > hmax[i] else hmin[i]
                # Prefer locking handles pushed towards a non-zero bound; lock any when none is.
                if target != 0.0 or all_targets:
                    locked[i] = True
                    a[i], b[i], c[i], d[i] = 0.0, 1.0, 0.0, target
                    did_lock = True
            all_targets = True
            if not (overshoot and not did_lock):
                break
        if not did_lock:
            for i in range(n):
                if not locked[i] or unlocks[i] >= 2:
                    continue
                state = a0[i] * h[(i + n - 1) % n] + b0[i] * h[i] + c0[i] * h[(i + 1) % n] - d0[i]
                relax = -state * b0[i]
                if (relax > 0 and h[i] < hmax[i]) or (relax < 0 and h[i] > hmin[i]):
                    a[i], b[i], c[i], d[i] = a0[i], b0[i], c0[i], d0[i]
                    locked[i] = False
                    unlocks[i] += 1
                    unlocked = True
        if not (overshoot or unlocked):
            return h


def _tridiagonal(a, b, c, d):
    """``BLI_tridiagonal_solve`` (Thomas algorithm). Returns the solution, or None if not finite."""
    n = len(a)
    c1 = [0.0] * n
    d1 = [0.0] * n
    try:
        c_prev = c1[0] = c[0] / b[0]
        d_prev = d1[0] = d[0] / b[0]
        for i in range(1, n):
            denum = b[i] - a[i] * c_prev
            c_prev = c1[i] = c[i] / denum
            d_prev = d1[i] = (d[i] - a[i] * d_prev) / denum
    except ZeroDivisionError:
        return None
    x = [0.0] * n
    x_prev = x[n - 1] = d_prev
    for i in range(n - 2, -1, -1):
        x_prev = x[i] = d1[i] - c1[i] * x_prev
    return x if math.isfinite(x_prev) else None


def _tridiagonal_cyclic(a, b, c, d):
    """``BLI_tridiagonal_solve_cyclic``: corners a[0], c[n-1] couple the ends (Sherman-Morrison)."""
    n = len(a)
    if n == 1:
        den = a[0] + b[0] + c[0]
        if den == 0.0:
            return None
        x = d[0] / den
        return [x] if math.isfinite(x) else None
    if n == 2:
        return _tridiagonal([0.0, a[1] + c[1]], b, [a[0] + c[0], 0.0], d)
    a0, cn = a[0], c[n - 1]
    if a0 == 0.0 and cn == 0.0:
        return _tridiagonal(a, b, c, d)
    b2 = b[:]
    b2[0] -= a0
    b2[n - 1] -= cn
    tmp = [0.0] * n
    tmp[0], tmp[n - 1] = a0, cn
    u = _tridiagonal(a, b2, c, tmp)
    x = _tridiagonal(a, b2, c, d) if u is not None else None
    if x is None:
        return None
    coeff = (x[0] + x[n - 1]) / (1.0 + u[0] + u[n - 1])
    return [xi - coeff * ui for xi, ui in zip(x, u)]
