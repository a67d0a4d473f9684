"""Several curve windows laid end to end in time, so one core call serves them all.

A drag step edits and re-samples a few keys on each of several curves; every ``edits.move_keys``
and ``Curve.sample`` call has a fixed cost (~1 ms of numpy set-up) whatever the number of keys.
Laying the windows one after another (each shifted in time to start a gap after the previous one
ends) gives one curve on which a single call does the work of all of them. A window's keys only
meet another window's at the junction, and the callers use neither the junction segments nor the
end keys of a window (their handles see the wrong neighbour): they pick each window's inner part
back out with :meth:`Concatenation.part`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animeditor.core.curves.curve import Curve

PER_KEY = ("times", "values", "handle_left", "handle_right", "handle_left_type", "handle_right_type",
           "interp", "easing", "back", "amplitude", "period_s")


def window(curve: Curve, first: int, last: int) -> Curve:
    """Keys ``first..last`` of ``curve`` as a curve, handles copied as they are (not re-derived)."""
    return Curve(target=curve.target, key_ids=curve.key_ids[first:last + 1],
                 extrapolation_before=curve.extrapolation_before, extrapolation_after=curve.extrapolation_after,
                 auto_smoothing=curve.auto_smoothing, **{name: getattr(curve, name)[first:last + 1] for name in PER_KEY})


@dataclass(frozen=True, slots=True)
class Concatenation:
    """``curve`` holds the windows one after another; window ``k`` is keys ``starts[k]:starts[k+1]``
    shifted by ``shifts[k]`` seconds, its key ids prefixed ``"<k>:"``."""

    curve: Curve
    shifts: tuple[float, ...]
    starts: tuple[int, ...]

    def key_id(self, k: int, key_id: str) -> str:
        return f"{k}:{key_id}"

    def part(self, k: int, curve: Curve | None = None) -> dict[str, np.ndarray]:
        """Window ``k``'s columns taken back out of ``curve`` (default: the concatenation itself),
        unshifted."""
        source = self.curve if curve is None else curve
        a, b = self.starts[k], self.starts[k + 1]
        shift = self.shifts[k]
        out = {name: np.array(getattr(source, name)[a:b]) for name in PER_KEY}
        out["times"] -= shift
        out["handle_left"][:, 0] -= shift
        out["handle_right"][:, 0] -= shift
        return out


def concatenate(windows: list[Curve], gap_s: float = 1.0) -> Concatenation:
    """Lay ``windows`` (each with keys) end to end, ``gap_s`` apart."""
    shifts, starts, columns = [], [0], {name: [] for name in PER_KEY}
    ids: list[str] = []
    end = None
    for k, w in enumerate(windows):
        shift = 0.0 if end is None else end + gap_s - float(w.times[0])
        shifts.append(shift)
        for name in PER_KEY:
            column = np.array(getattr(w, name))
            if name == "times":
                column += shift
            elif name in ("handle_left", "handle_right"):
                column[:, 0] += shift
            columns[name].append(column)
        ids += [f"{k}:{kid}" for kid in w.key_ids]
        starts.append(starts[-1] + len(w))
        end = float(w.times[-1]) + shift
    first = windows[0]
    curve = Curve(target=first.target, key_ids=tuple(ids), extrapolation_before="constant",
                  extrapolation_after="constant", auto_smoothing=first.auto_smoothing,
                  **{name: np.concatenate(parts) for name, parts in columns.items()})
    return Concatenation(curve, tuple(shifts), tuple(starts))
