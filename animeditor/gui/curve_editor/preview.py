"""Fast drag previews of moved keys: ``edits.move_keys`` recomputed only around the moved keys.

A drag step in the curve editor moves a few keys of long curves, and ``edits.move_keys`` rebuilds
and re-derives the handles of every key (~2 ms for 1,000 keys). With Blender's classic handle
rules (``auto_smoothing == "none"``, no cyclic extrapolation) a key's derived handles depend only
on its two neighbours, so the keys more than one key away from a moved key keep their handles.
:func:`preview_move` therefore runs ``move_keys`` on a window of the curve (two keys beyond the
moved ones each side) and copies back the keys whose handles it got right (all but the window's
artificial ends). Whenever that reasoning does not hold (continuous-acceleration smoothing, cycles,
keys passing or landing on other keys) it simply calls ``edits.move_keys``. The release of a drag
always commits ``edits.move_keys`` itself; the preview only has to look the same.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.curves import edits
from animeditor.core.curves.bezier_handles import is_cyclic
from animeditor.core.curves.curve import Curve
from animeditor.gui.curve_editor.concat import PER_KEY, concatenate, window

_MARGIN = 2  # keys beyond the moved ones: their neighbours' handles change, theirs do not


def preview_move(curve: Curve, key_ids, dt_s: float, dvalue: float) -> Curve:
    """The curve ``edits.move_keys(curve, key_ids, dt_s, dvalue)`` returns (to rounding)."""
    return preview_moves([(curve, key_ids, dt_s, dvalue)])[0]


def preview_moves(moves) -> list[Curve]:
    """:func:`preview_move` for several ``(curve, key_ids, dt_s, dvalue)`` at once: the windows of
    the moves with the same ``(dt_s, dvalue)`` go through ONE ``edits.move_keys`` call, laid end
    to end (:mod:`curve_concat`)."""
    out: list[Curve | None] = [None] * len(moves)
    groups: dict[tuple[float, float], list[tuple[int, int, int]]] = {}
    for i, (curve, key_ids, dt_s, dvalue) in enumerate(moves):
        span = _window_span(curve, list(key_ids), dt_s)
        if span is None:
            out[i] = edits.move_keys(curve, list(key_ids), dt_s, dvalue)
        elif span[0] == 0 or span[1] == len(curve) - 1:
            # a window holding a real end key needs the curve's own extrapolation: on its own
            moved = edits.move_keys(window(curve, *span), list(key_ids), dt_s, dvalue)
            out[i] = _stitch(curve, *span, {name: getattr(moved, name) for name in PER_KEY})
        else:
            groups.setdefault((dt_s, dvalue), []).append((i, *span))
    for (dt_s, dvalue), members in groups.items():
        joined = concatenate([window(moves[i][0], a, b) for i, a, b in members], gap_s=1.0 + 2.0 * abs(dt_s))
        ids = [joined.key_id(k, kid) for k, (i, _, _) in enumerate(members) for kid in moves[i][1]]
        moved = edits.move_keys(joined.curve, ids, dt_s, dvalue)
        for k, (i, a, b) in enumerate(members):
            out[i] = _stitch(moves[i][0], a, b, joined.part(k, moved))
    return out


def _window_span(curve: Curve, key_ids: list[str], dt_s: float) -> tuple[int, int] | None:
    """Keys ``(a, b)`` of the window that makes the move exact, or None when only the full edit is."""
    n = len(curve)
    if (curve.auto_smoothing != "none" or is_cyclic(curve.extrapolation_before, curve.extrapolation_after)
            or n < 4 * _MARGIN or not key_ids):
        return None
    idx = np.sort(np.fromiter((curve.index_of(k) for k in key_ids), dtype=np.intp, count=len(key_ids)))
    if dt_s != 0.0:
        times = np.array(curve.times)
        times[idx] += dt_s
        if not np.all(np.diff(times) > edits.TIME_EPSILON_S):
            return None  # keys re-sort or overwrite others
    a = max(int(idx[0]) - _MARGIN, 0)
    b = min(int(idx[-1]) + _MARGIN, n - 1)
    if b - a + 1 > n // 2:
        return None  # no window worth the bookkeeping
    return a, b


def _stitch(curve: Curve, a: int, b: int, moved: dict[str, np.ndarray]) -> Curve:
    # The window's first and last keys are ends only inside the window; keep the real ones' data.
    n = len(curve)
    lo = a if a == 0 else a + 1
    hi = b if b == n - 1 else b - 1
    columns = {}
    for name in PER_KEY:
        column = np.array(getattr(curve, name))
        column[lo:hi + 1] = moved[name][lo - a:hi - a + 1]
        columns[name] = column
    return Curve(target=curve.target, key_ids=curve.key_ids, extrapolation_before=curve.extrapolation_before,
                 extrapolation_after=curve.extrapolation_after, auto_smoothing=curve.auto_smoothing, **columns)
