"""Derived Bezier handles of F-curve keys, computed exactly as Blender 3.4 does after ``fcurve.update()``.

Blender's pipeline (``sort_time_fcurve`` then ``BKE_fcurve_handles_recalc``) is followed step by step:

1. handles that crossed to the wrong side of their key are swapped, then clamped in time;
2. ``calchandleNurb_intern`` per key (local, so vectorised here over all keys): ``vector`` handles a
   third of the way to the neighbour, ``auto``/``auto_clamped`` along the neighbours' mean slope
   (``auto_clamped`` flat at extremes and never past the neighbours' values), ``aligned`` kept collinear;
3. first/last key auto handles flattened where the extrapolation is constant;
4. with ``auto_smoothing == "continuous_acceleration"``, ``BKE_nurb_handle_smooth_fcurve`` solves a
   tridiagonal system for continuous acceleration over each run of free auto keys
   (:mod:`animeditor.core.curves.bezier_smoothing`).

A curve whose extrapolation is a cycle (``cycle``/``cycle_offset``) on both sides is cyclic the way
Blender's ``BKE_fcurve_is_cyclic`` treats a curve with a first Cycles modifier: the neighbours of the
end keys are the keys one period away.

Our core has no per-key selection; Blender's ``aligned`` rule is taken with all handles selected
(as ``keyframe_points.add`` leaves them): the right handle follows the left one.
"""

from __future__ import annotations

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.bezier_smoothing import smooth_auto_handles

# Blender's empirical auto-handle length factor (``calchandleNurb_intern``).
_AUTO_LENGTH = 2.5614
_CYCLES = ("cycle", "cycle_offset")
_CYCLE_MODES = ("cycle", "cycle_offset", "ping_pong")


def is_auto(types: np.ndarray) -> np.ndarray:
    """(n,) bool: the handle type codes are ``auto`` or ``auto_clamped``."""
    return (types == V.H_AUTO) | (types == V.H_AUTO_CLAMPED)


def is_cyclic(extrapolation_before: str, extrapolation_after: str) -> bool:
    """Whether Blender would call the curve cyclic (``BKE_fcurve_is_cyclic``): cycles on both sides."""
    return extrapolation_before in _CYCLES and extrapolation_after in _CYCLES


def end_extends_constant(extrapolation_before: str, extrapolation_after: str) -> tuple[bool, bool]:
    """(first, last): whether Blender's ``fcu->extend`` would be CONSTANT at each end.

    Blender has one ``extend`` setting for both ends (cycle modes are a Cycles modifier on top of it).
    A side with its own constant/linear mode uses it; a cycle-mode side takes the other side's mode,
    or constant (Blender's default) when both are cycle modes. This reproduces every combination
    Blender can represent and decides the two it cannot (constant on one side, linear on the other)
    per side.
    """
    def own(mode: str, other: str) -> bool:
        if mode in _CYCLE_MODES:
            mode = other if other not in _CYCLE_MODES else "constant"
        return mode == "constant"

    return own(extrapolation_before, extrapolation_after), own(extrapolation_after, extrapolation_before)


def recalc_handles(times, values, handle_left, handle_right, handle_left_type, handle_right_type,
                   extrapolation_before: str = "constant", extrapolation_after: str = "constant",
                   auto_smoothing: str = "none", *, missing_handles: np.ndarray | None = None,
                   fps: float = 24.0) -> tuple[np.ndarray, np.ndarray]:
    """The handles Blender computes for keys given as columns: returns new (n, 2) left and right.

    The columns are a curve's (``times``/``values`` (n,), ``handle_left``/``handle_right`` (n, 2)
    absolute points, handle type codes (n,)), with its extrapolation and auto-smoothing settings;
    :meth:`animeditor.core.curves.curve.Curve.from_arrays` runs this on every curve it builds.
    ``missing_handles`` (n,) bool marks keys whose free/aligned handles were not given: they get the
    handles ``auto_clamped`` would give. ``fps`` only matters for ``aligned`` handles: Blender keeps
    the following handle's length measured in (frame, value) units, so the result depends on how
    many frames a second has.
    """
    times = np.asarray(times, dtype=np.float64)
    n = times.shape[0]
    hl = np.array(handle_left, dtype=np.float64).reshape(n, 2)
    hr = np.array(handle_right, dtype=np.float64).reshape(n, 2)
    tl = np.asarray(handle_left_type)
    tr = np.asarray(handle_right_type)
    if missing_handles is None:
        missing = np.zeros(n, dtype=bool)
    else:
        missing = np.asarray(missing_handles, dtype=bool).reshape(-1)
        if missing.shape[0] != n:
            raise ValueError(f"missing_handles has {missing.shape[0]} entries for {n} keys")
    if n == 0:
        return hl, hr
    values = np.asarray(values, dtype=np.float64)
    _sort_time_handles(times, hl, hr)
    if n == 1:
        # Blender leaves a lone key's handles alone; derived ones start flat one frame away, as
        # Blender's key insertion places them.
        derived_l = np.isin(tl, V.DERIVED_HANDLE_CODES) | missing
        derived_r = np.isin(tr, V.DERIVED_HANDLE_CODES) | missing
        if derived_l[0]:
            hl[0] = (times[0] - 1.0 / fps, values[0])
        if derived_r[0]:
            hr[0] = (times[0] + 1.0 / fps, values[0])
        return hl, hr

    settings = (extrapolation_before, extrapolation_after, auto_smoothing, fps)
    given_l = (tl == V.H_FREE) | (tl == V.H_ALIGNED)
    given_r = (tr == V.H_FREE) | (tr == V.H_ALIGNED)
    seed_l, seed_r = missing & given_l, missing & given_r
    if seed_l.any() or seed_r.any():
        seeded = missing & (given_l | given_r)
        ac = np.int8(V.H_AUTO_CLAMPED)
        sl, sr = _compute(times, values, hl, hr, np.where(seeded, ac, tl), np.where(seeded, ac, tr), *settings)
        hl[seed_l] = sl[seed_l]
        hr[seed_r] = sr[seed_r]
    return _compute(times, values, hl, hr, tl, tr, *settings)


def _sort_time_handles(times: np.ndarray, hl: np.ndarray, hr: np.ndarray) -> None:
    """``sort_time_fcurve``: swap handles that both crossed their key, else clamp them to their side."""
    crossed = (hl[:, 0] > times) & (hr[:, 0] < times)
    if crossed.any():
        hl[crossed], hr[crossed] = hr[crossed].copy(), hl[crossed].copy()
    np.minimum(hl[:, 0], times, out=hl[:, 0])
    np.maximum(hr[:, 0], times, out=hr[:, 0])


def _compute(times, values, hl, hr, tl, tr, before: str, after: str, smoothing: str, fps: float):
    """Blender's ``BKE_fcurve_handles_recalc_ex`` on n >= 2 keys. Returns new (n, 2) hl, hr."""
    n = times.shape[0]
    hl, hr = hl.copy(), hr.copy()
    autoh = is_auto(tl) & is_auto(tr)
    cycle = is_cyclic(before, after) and bool(autoh[0] and autoh[-1])
    smooth = smoothing != "none"
    locked = _local_handles(times, values, hl, hr, tl, tr, cycle, smooth, fps)

    if not cycle:
        flat_first, flat_last = end_extends_constant(before, after)
        for i, flat in ((0, flat_first), (n - 1, flat_last)):
            if flat and autoh[i]:
                hl[i, 1] = hr[i, 1] = values[i]
                locked[i] = True
    elif locked[0] or locked[-1]:
        # Blender keeps a clamped cycle symmetric: both ends flat.
        for i in (0, n - 1):
            hl[i, 1] = hr[i, 1] = values[i]
            locked[i] = True

    if smooth:
        smooth_auto_handles(times, values, hl, hr, tl, tr, locked, cycle, fps)
    return hl, hr


def _local_handles(times, values, hl, hr, tl, tr, cycle: bool, smooth: bool, fps: float) -> np.ndarray:
    """``calchandleNurb_intern`` for every key at once, in place. Returns (n,) bool 'locked' flags.

    'Locked' is Blender's ``HD_AUTOTYPE_LOCKED_FINAL``: an auto_clamped key at a local extreme,
    which the continuous-acceleration pass must leave alone.
    """
    n = times.shape[0]
    p2 = np.stack([times, values], axis=1)
    p1 = np.empty_like(p2)
    p3 = np.empty_like(p2)
    p1[1:] = p2[:-1]
    p3[:-1] = p2[1:]
    inner = np.ones(n, dtype=bool)  # Blender's ``next && prev``: a real (or cyclic) neighbour each side
    if cycle:
        # cycle_offset_triple: the neighbour across the cycle boundary, shifted by one period.
        p1[0] = p2[n - 2] + (p2[0] - p2[n - 1])
        p3[n - 1] = p2[1] + (p2[n - 1] - p2[0])
    else:
        inner[0] = inner[n - 1] = False
        p1[0] = 2.0 * p2[0] - p3[0]
        p3[n - 1] = 2.0 * p2[n - 1] - p1[n - 1]
    dva = p2 - p1
    dvb = p3 - p2
    len_a = np.where(dva[:, 0] == 0.0, 1.0, dva[:, 0])
    len_b = np.where(dvb[:, 0] == 0.0, 1.0, dvb[:, 0])
    locked = np.zeros(n, dtype=bool)

    auto_l, auto_r = is_auto(tl), is_auto(tr)
    if (auto_l | auto_r).any():
        tvec = dvb / len_b[:, None] + dva / len_a[:, None]
        # Continuous acceleration forces the handle x size to a third of the interval
        # (Blender: len = 6 / 2.5614, then len *= 2.5614).
        length = np.full(n, 6.0) if smooth else tvec[:, 0] * _AUTO_LENGTH
        ok = (auto_l | auto_r) & (length != 0.0)
        if smooth:
            la, lb = len_a, len_b
        else:
            la = np.minimum(len_a, 5.0 * len_b)
            lb = np.minimum(len_b, 5.0 * la)
        safe = np.where(ok, length, 1.0)
        left, right = ok & auto_l, ok & auto_r
        hl[left] = (p2 - tvec * (la / safe)[:, None])[left]
        hr[right] = (p2 + tvec * (lb / safe)[:, None])[right]

        ydiff1 = p1[:, 1] - p2[:, 1]
        ydiff2 = p3[:, 1] - p2[:, 1]
        extreme = ((ydiff1 <= 0) & (ydiff2 <= 0)) | ((ydiff1 >= 0) & (ydiff2 >= 0))
        rising = ydiff1 <= 0
        clamp_l = left & (tl == V.H_AUTO_CLAMPED) & inner
        clamp_r = right & (tr == V.H_AUTO_CLAMPED) & inner
        flat_l, flat_r = clamp_l & extreme, clamp_r & extreme
        hl[flat_l, 1] = values[flat_l]
        hr[flat_r, 1] = values[flat_r]
        locked |= flat_l | flat_r
        left_violate = clamp_l & ~extreme & np.where(rising, p1[:, 1] > hl[:, 1], p1[:, 1] < hl[:, 1])
        hl[left_violate, 1] = p1[left_violate, 1]
        right_violate = clamp_r & ~extreme & np.where(rising, p3[:, 1] < hr[:, 1], p3[:, 1] > hr[:, 1])
        hr[right_violate, 1] = p3[right_violate, 1]
        # A clamped handle drags its partner onto the same line (whatever the partner's type).
        h1_x = hl[:, 0] - p2[:, 0]
        h2_x = p2[:, 0] - hr[:, 0]
        fix_r = left_violate
        fix_l = right_violate & ~left_violate
        # (h1_x, h2_x are non-zero on these rows: the clamped handle is an auto one.)
        hr[fix_r, 1] = values[fix_r] + (values[fix_r] - hl[fix_r, 1]) / h1_x[fix_r] * h2_x[fix_r]
        hl[fix_l, 1] = values[fix_l] + (values[fix_l] - hr[fix_l, 1]) / h2_x[fix_l] * h1_x[fix_l]

    vec_l, vec_r = tl == V.H_VECTOR, tr == V.H_VECTOR
    hl[vec_l] = (p2 - dva / 3.0)[vec_l]
    hr[vec_r] = (p2 + dvb / 3.0)[vec_r]

    al_l, al_r = tl == V.H_ALIGNED, tr == V.H_ALIGNED
    align = (al_l | al_r) & (tl != V.H_FREE) & (tr != V.H_FREE)
    if align.any():
        scale = np.array([fps, 1.0])  # lengths in Blender's (frame, value) units
        la = np.hypot(*((p2 - hl) * scale).T)
        lb = np.hypot(*((p2 - hr) * scale).T)
        la_safe = np.where(la == 0.0, 1.0, la)
        lb_safe = np.where(lb == 0.0, 1.0, lb)
        with np.errstate(over="ignore", under="ignore"):  # vanishing partners collapse onto the key
            ratio = la_safe / lb_safe
            follow_r = align & al_r & (la_safe > 1e-5)
            _settle(hr, follow_r, p2[follow_r] + (p2 - hl)[follow_r] / ratio[follow_r, None], p2)
            follow_l = align & al_l & (lb_safe > 1e-5)
            _settle(hl, follow_l, p2[follow_l] + (p2 - hr)[follow_l] * ratio[follow_l, None], p2)
    return locked


def _settle(handles: np.ndarray, rows: np.ndarray, aligned: np.ndarray, keys: np.ndarray) -> None:
    """Move ``handles[rows]`` to their ``aligned`` places, except those already there up to rounding
    (a few ulps of the numbers involved): so aligning aligned handles changes no bit, and a curve
    loaded and saved again gives the same bytes however often it goes round."""
    current = handles[rows]
    slack = 1e-12 * (np.abs(keys[rows]) + np.abs(current - keys[rows]) + np.abs(aligned))
    moved = ~np.all(np.abs(aligned - current) <= slack, axis=1)
    index = np.flatnonzero(rows)[moved]
    handles[index] = aligned[moved]


__all__ = ["end_extends_constant", "is_auto", "is_cyclic", "recalc_handles"]
