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

from animeditor.core import edits
from animeditor.core.bezier_handles import is_cyclic
from animeditor.core.curve import Curve

_PER_KEY = ("times", "values", "handle_left", "handle_right", "handle_left_type", "handle_right_type",
            "interp", "easing", "back", "amplitude", "period_s")
_MARGIN = 2  # keys beyond the moved ones: their neighbours' handles change, theirs do not


def preview_move(curve: Curve, key_ids, dt_s: float, dvalue: float) -> Curve:
    """The curve ``edits.move_keys(curve, key_ids, dt_s, dvalue)`` returns (to rounding)."""
    key_ids = list(key_ids)
    n = len(curve)
    if (curve.auto_smoothing != "none" or is_cyclic(curve.extrapolation_before, curve.extrapolation_after)
            or n < 4 * _MARGIN or not key_ids):
        return edits.move_keys(curve, key_ids, dt_s, dvalue)
    idx = np.sort(np.fromiter((curve.index_of(k) for k in key_ids), dtype=np.intp, count=len(key_ids)))
    if dt_s != 0.0:
        times = np.array(curve.times)
        times[idx] += dt_s
        if not np.all(np.diff(times) > edits.TIME_EPSILON_S):
            return edits.move_keys(curve, key_ids, dt_s, dvalue)  # keys re-sort or overwrite others
    a = max(int(idx[0]) - _MARGIN, 0)
    b = min(int(idx[-1]) + _MARGIN, n - 1)
    if b - a + 1 > n // 2:
        return edits.move_keys(curve, key_ids, dt_s, dvalue)  # no window worth the bookkeeping
    # The window's handles are the curve's, already derived: no need to derive them again here.
    window = Curve(target=curve.target, key_ids=curve.key_ids[a:b + 1],
                   extrapolation_before=curve.extrapolation_before, extrapolation_after=curve.extrapolation_after,
                   auto_smoothing=curve.auto_smoothing, **{name: getattr(curve, name)[a:b + 1] for name in _PER_KEY})
    moved = edits.move_keys(window, key_ids, dt_s, dvalue)
    # The window's first and last keys are ends only inside the window; keep the real ones' data.
    lo = a if a == 0 else a + 1
    hi = b if b == n - 1 else b - 1
    columns = {}
    for name in _PER_KEY:
        column = np.array(getattr(curve, name))
        column[lo:hi + 1] = getattr(moved, name)[lo - a:hi - a + 1]
        columns[name] = column
    return Curve(target=curve.target, key_ids=curve.key_ids, extrapolation_before=curve.extrapolation_before,
                 extrapolation_after=curve.extrapolation_after, auto_smoothing=curve.auto_smoothing, **columns)
