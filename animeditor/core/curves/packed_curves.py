"""Packed evaluation of many curves at one time: the per-frame path of ``evaluate``.

Every curve becomes a run of *rows*, one per interval between its keys plus one before its first
key and one after its last (n keys: n + 1 rows; no keys: one row). Each row holds the polynomials
of its interval in one uniform form: x(s) and y(s) cubics in s, and a tabulated inverse s(x)
(:mod:`animeditor.core.curves.bezier_inverse`). A constant interval is y = value, a linear one x and y
linear in s, a Bezier one its two cubics; the rows outside the keys are constants (the curves'
constant extrapolation). A frame then costs:

* finding each curve's row, which is the number of its keys at or before t: a table over a uniform
  grid of times gives that count at each grid line, and the keys between two lines, sorted by time,
  add theirs (one ``bincount``);
* one pass of the same arithmetic over all curves at once: the inverse's initial guess, three
  Newton steps on x(s) = t, y(s).

Bezier rows are tabulated the first time a frame lands in them, so a project with millions of
keys pays only for the intervals it shows; a row cut into pieces equal in s finds its piece by one
search over all such rows. What the pass does not cover runs the single-curve code, so its values
are the same to the bit: Bezier segments whose x'(s) nearly vanishes (``solve_s``), easing presets
(:func:`animeditor.core.curves.curve_eval.evaluate_segments`), and curves beyond their ends with cyclic or
linear extrapolation (``Curve.sample``). The pack is cached per document revision, and a new pack
takes over the rows (and tabulated inverses) of every curve the edit left unchanged.

Edges as in Blender (and ``curve_eval``): a time inside a curve's key range within 1e-4 frames of
one of its keys gives that key's value (the pack's ``fps``, the document's, converts; the nearer of
the row's two keys), and cycling curves map seams exactly (through ``Curve.sample``).
"""

from __future__ import annotations

import math
import threading
import weakref

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.bezier_eval import horner, segment_polynomials, solve_s
from animeditor.core.curves.bezier_inverse import NODES, BezierInverse, horner_u, newton
from animeditor.core.curves.curve import KEY_COLUMNS
from animeditor.core.curves.curve_eval import DEFAULT_FPS, evaluate_segments, snap_seconds

_CODES = {"constant": 0, "linear": 1, "cycle": 2, "cycle_offset": 3, "ping_pong": 4}

# float row fields: interval start, piece scale (pieces / width), x(s) = c0 + c1 s + c2 s^2 + c3 s^3
# with d1 = 2 c2, d2 = 3 c3 (for x'), y(s) = y0 + y1 s + y2 s^2 + y3 s^3
X0, SCALE, C0, C1, C2, C3, D1, D2, Y0, Y1, Y2, Y3 = range(12)
_FLOATS = 12
BASE, LAST_PIECE = range(2)  # int row fields: first piece row in the store, pieces - 1
# row states: READY (the uniform pass; pieces equal in time, or none), UNTABULATED (Bezier, its
# pieces made on first use), EASED (an easing preset: evaluate_segments), SOLVED (Bezier the pieces
# cannot cover: solve_s), SEARCHED (the uniform pass, its piece found by search)
READY, UNTABULATED, EASED, SOLVED, SEARCHED = 0, 1, 2, 3, 4
STATE_NAMES = ("ready", "untabulated", "eased", "solved", "searched")  # by state code
_ZERO_PIECE, _LINEAR_PIECE = 0, 1  # store rows: s = 0 and s = (u + 1) / 2
_GRID_CELLS_PER_KEY = 4
_TABULATE_LOCK = threading.Lock()
_GRID_MAX_CELLS = 4096
_GRID_MAX_ENTRIES = 2_000_000
_PAIR_BLOCK = 65_536  # (time, curve) pairs per pass of sample_many (temporaries near cache size)
_GROUP_MIN_CURVES = 2  # linear curves sharing their key times that sample_many takes together


def _starts(counts: np.ndarray) -> np.ndarray:
    """Where each of consecutive runs of ``counts`` items begins."""
    return (np.cumsum(counts) - counts).astype(np.intp)


class _PieceStore:
    """Append-only pieces of s(x), shared by successive packs of one document: power-basis
    coefficients ((D+1, size) in ``array``), each piece's start time and 2 / its duration
    (``start``, ``scale``: u = (t - start) * scale - 1, used for pieces found by search). Columns 0
    and 1 are the constant and linear rows' pieces."""

    def __init__(self, capacity: int = 4096) -> None:
        capacity = max(capacity, 2)
        self.array = np.zeros((NODES, capacity))
        self.start = np.zeros(capacity)
        self.scale = np.zeros(capacity)
        self.array[0, _LINEAR_PIECE] = self.array[1, _LINEAR_PIECE] = 0.5
        self.size = 2

    def append(self, coeffs: np.ndarray, start: np.ndarray, scale: np.ndarray) -> int:
        """Store k pieces ((D+1, k) coefficients, (k,) starts and scales); returns the first's column."""
        k = coeffs.shape[1]
        if self.size + k > self.array.shape[1]:
            capacity = max(2 * self.array.shape[1], self.size + k)
            for name in ("array", "start", "scale"):
                old = getattr(self, name)
                grown = np.zeros(old.shape[:-1] + (capacity,))
                grown[..., :self.size] = old[..., :self.size]
                setattr(self, name, grown)
        first = self.size
        self.array[:, first:first + k] = coeffs
        self.start[first:first + k] = start
        self.scale[first:first + k] = scale
        self.size += k
        return first


class _Keys:
    """Duck-typed Curve columns (what :func:`evaluate_segments` reads): all curves' keys in a row."""

    __slots__ = KEY_COLUMNS


def _curve_rows(curves) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows of curves packed for the first time: floats (F, R), ints (2, R), states (R,)."""
    sizes = np.array([len(c) for c in curves], dtype=np.intp)
    rows_per = sizes + 1
    first_row = _starts(rows_per)
    n_rows = int(rows_per.sum())
    floats = np.zeros((_FLOATS, n_rows))
    ints = np.zeros((2, n_rows), dtype=np.intp)
    states = np.full(n_rows, READY, dtype=np.int8)
    floats[C1] = 1.0  # constant rows: x(s) = x0 + s, y = y0
    with_keys = [c for c in curves if len(c)]
    if not with_keys:
        return floats, ints, states
    times = np.concatenate([c.times for c in with_keys])
    values = np.concatenate([c.values for c in with_keys])
    n = sizes[sizes > 0]
    key_start = _starts(n)
    rows0 = first_row[sizes > 0]
    # the constants before the first key and after the last
    for row, key in ((rows0, key_start), (rows0 + n, key_start + n - 1)):
        floats[X0, row] = floats[C0, row] = times[key]
        floats[Y0, row] = values[key]
    # the intervals: key j of a curve starts row (its curve's first row) + 1 + j
    owner = np.repeat(np.arange(len(with_keys)), n)
    local = np.arange(times.shape[0]) - key_start[owner]
    inner = np.flatnonzero(local < n[owner] - 1)
    if not inner.size:
        return floats, ints, states
    row = rows0[owner[inner]] + 1 + local[inner]
    interp = np.concatenate([c.interp for c in with_keys])[inner]
    t0, t1 = times[inner], times[inner + 1]
    v0, v1 = values[inner], values[inner + 1]
    floats[X0, row] = floats[C0, row] = t0
    floats[Y0, row] = v0
    linear = interp == V.LINEAR
    r = row[linear]
    floats[SCALE, r] = 1.0 / (t1 - t0)[linear]
    floats[C1, r] = (t1 - t0)[linear]
    floats[Y1, r] = (v1 - v0)[linear]
    ints[BASE, r] = _LINEAR_PIECE
    bezier = np.flatnonzero(interp == V.BEZIER)
    if bezier.size:
        hl = np.concatenate([c.handle_left for c in with_keys])
        hr = np.concatenate([c.handle_right for c in with_keys])
        cx, cy = segment_polynomials(times, values, hl, hr, seg=inner[bezier])
        r = row[bezier]
        floats[C0:C3 + 1, r] = cx
        floats[D1, r] = 2.0 * cx[2]
        floats[D2, r] = 3.0 * cx[3]
        floats[Y0:Y3 + 1, r] = cy
        # a flat segment (Blender's test: constant y) is a constant row
        curved = np.any(cy[1:] != 0.0, axis=0)
        flat = r[~curved]
        floats[C0, flat], floats[C1, flat] = floats[X0, flat], 1.0
        floats[C2:D2 + 1, flat] = 0.0
        states[r[curved]] = UNTABULATED
    states[row[interp > V.BEZIER]] = EASED  # easing presets
    return floats, ints, states


class PackedCurves:
    """Curves packed for evaluation at a single time.

    ``targets`` (c,) target paths in pack order and ``key_counts`` (c,) their keys;
    ``sample_at(t)`` returns (c,) float64 values equal to ``curve.sample([t])`` of each curve.
    ``previous``, an earlier pack of the same document, lends the rows of curves it also holds.
    ``fps`` (the document's; :data:`~animeditor.core.curves.curve_eval.DEFAULT_FPS` if not given)
    sets Blender's 1e-4-frame key snap.
    :meth:`segment_states` and :meth:`stats` show which path each row takes (for tests and tuning).
    """

    def __init__(self, curves, previous: "PackedCurves | None" = None, fps: float = DEFAULT_FPS) -> None:
        curves = list(curves)
        self.fps = float(fps)
        self._snap = snap_seconds(self.fps)
        self.targets = tuple(c.target for c in curves)
        self._curves = curves
        sizes = np.array([len(c) for c in curves], dtype=np.intp)
        self.key_counts = sizes
        rows_per = sizes + 1
        self._first_row = _starts(rows_per)
        n_rows = int(rows_per.sum())
        self._store = previous._store if previous is not None else _PieceStore()
        self._floats = np.empty((_FLOATS, n_rows))
        self._ints = np.empty((2, n_rows), dtype=np.intp)
        self._states = np.empty(n_rows, dtype=np.int8)
        self._solver = {}  # row -> (x(s) coefficients (4,), end time) of Bezier rows left to solve_s
        old_index = {id(c): i for i, c in enumerate(previous._curves)} if previous is not None else {}
        reused = [i for i, c in enumerate(curves) if id(c) in old_index]
        fresh = [i for i, c in enumerate(curves) if id(c) not in old_index]
        if reused:
            old = [old_index[id(curves[i])] for i in reused]
            src = np.concatenate([previous._first_row[j] + np.arange(rows_per[i]) for i, j in zip(reused, old)])
            dst = np.concatenate([self._first_row[i] + np.arange(rows_per[i]) for i in reused])
            self._floats[:, dst] = previous._floats[:, src]
            self._ints[:, dst] = previous._ints[:, src]
            self._states[dst] = previous._states[src]
            if previous._solver:
                moved = np.full(previous._states.shape[0], -1, dtype=np.intp)
                moved[src] = dst
                self._solver = {int(moved[r]): v for r, v in previous._solver.items() if moved[r] >= 0}
        if fresh:
            floats, ints, states = _curve_rows([curves[i] for i in fresh])
            dst = np.concatenate([self._first_row[i] + np.arange(rows_per[i]) for i in fresh])
            self._floats[:, dst], self._ints[:, dst], self._states[dst] = floats, ints, states
        self._compact_store()
        self._has_solver_rows = bool(np.any((self._states == EASED) | (self._states == SOLVED)))
        self._has_searched_rows = bool(np.any(self._states == SEARCHED))
        self._search = None  # (keys, columns) of the pieces of SEARCHED rows, built on first need
        self._groups: "list[_LinearGroup] | None" = None   # sample_many's linear groups, built on first need
        self._general = np.ones(len(curves), dtype=bool)
        self._keys: _Keys | None = None
        key_start = _starts(sizes)
        self._key_of_row = np.repeat(key_start - self._first_row - 1, rows_per) + np.arange(n_rows)
        self._grid(curves, sizes)
        self._snap_rows(sizes, rows_per)
        # curves that extrapolate other than by holding their end values, and where that starts
        with_keys = np.flatnonzero(sizes > 0)
        self._first_time = np.array([curves[i].times[0] for i in with_keys])
        self._last_time = np.array([curves[i].times[-1] for i in with_keys])
        before = np.array([_CODES[curves[i].extrapolation_before] != 0 for i in with_keys], dtype=bool)
        after = np.array([_CODES[curves[i].extrapolation_after] != 0 for i in with_keys], dtype=bool)
        self._with_keys, self._before, self._after = with_keys, before, after
        self._before_until = float(self._first_time[before].max()) if before.any() else -math.inf
        self._after_from = float(self._last_time[after].min()) if after.any() else math.inf

    # ------------------------------------------------------------------ inspection
    def segment_states(self) -> list[tuple[str, ...]]:
        """For each curve (pack order), the state (a :data:`STATE_NAMES` name) of each interval
        between its keys, as of now (Bezier intervals leave ``untabulated`` on first use)."""
        return [tuple(STATE_NAMES[s] for s in self._states[first + 1:first + n].tolist())
                for first, n in zip(self._first_row.tolist(), self.key_counts.tolist())]

    def stats(self) -> dict[str, int]:
        """Counts: ``rows`` (all, the constants outside the keys included), rows in each state (by
        :data:`STATE_NAMES`), and ``stored_pieces``: pieces of s(x) in the piece store this pack
        uses (shared with the packs it took rows from, until it is compacted)."""
        counts = np.bincount(self._states, minlength=len(STATE_NAMES))
        return {"rows": int(self._states.shape[0]), **{name: int(c) for name, c in zip(STATE_NAMES, counts)},
                "stored_pieces": int(self._store.size)}

    # ------------------------------------------------------------------ building
    def _compact_store(self) -> None:
        """Copy the pieces this pack's rows use into a fresh store once most of the shared one is
        garbage (pieces of curves edits have replaced)."""
        tabulated = np.flatnonzero(((self._states == READY) & (self._ints[BASE] > _LINEAR_PIECE))
                                   | (self._states == SEARCHED))
        live = int((self._ints[LAST_PIECE, tabulated] + 1).sum())
        if self._store.size <= 2 * live + 65536:
            return
        store = _PieceStore(live + 2)
        if tabulated.size:
            counts = self._ints[LAST_PIECE, tabulated] + 1
            starts = _starts(counts)
            gather = np.repeat(self._ints[BASE, tabulated] - starts, counts) + np.arange(live)
            first = store.append(self._store.array[:, gather], self._store.start[gather], self._store.scale[gather])
            self._ints[BASE, tabulated] = first + starts
        self._store = store

    def _snap_rows(self, sizes, rows_per) -> None:
        """Per row, the times of the keys that start and end its interval (-inf / +inf for the rows
        outside the keys: no snap there) and the end key's value: Blender's key snap in one pass."""
        n_rows = self._states.shape[0]
        start = np.full(n_rows, -np.inf)
        end = np.full(n_rows, np.inf)
        end_value = np.zeros(n_rows)
        inner = np.ones(n_rows, dtype=bool)
        inner[self._first_row] = False
        inner[self._first_row + rows_per - 1] = False
        rows = np.flatnonzero(inner)
        start[rows] = self._floats[X0, rows]
        end[rows] = self._floats[X0, rows + 1]  # the next row starts at the next key
        end_value[rows] = self._floats[Y0, rows + 1]
        self._row_start, self._row_end, self._row_end_value = start, end, end_value
        self._has_inner_rows = bool(rows.size)

    def _grid(self, curves, sizes) -> None:
        """The row-finding table: for grid line g and curve c, ``_rows_at[g, c]`` is c's row for a
        time on the line (its first row plus its keys at or before the line); the keys strictly
        between lines g and g + 1, sorted by time, are ``_event_time/_event_curve[_event_start[g+1]:
        _event_start[g+2]]``."""
        c = len(curves)
        self._n_curves = c
        if not sizes.sum():
            self._lines = np.zeros(0)
            return
        times = np.concatenate([curves[i].times for i in np.flatnonzero(sizes)])
        owner = np.repeat(np.arange(c), sizes)
        lo, hi = float(times.min()), float(times.max())
        cells = int(np.clip(_GRID_CELLS_PER_KEY * times.shape[0] // max(c, 1), 1, _GRID_MAX_CELLS))
        cells = max(1, min(cells, _GRID_MAX_ENTRIES // max(c, 1) - 1))
        self._lines = np.linspace(lo, hi, cells + 1) if hi > lo else np.array([lo])
        g = len(self._lines) - 1
        line_of_key = np.searchsorted(self._lines, times, side="left")  # first line at or after the key
        counts = np.zeros((g + 1, c), dtype=np.intp)
        np.add.at(counts, (line_of_key, owner), 1)
        self._rows_at = np.cumsum(counts, axis=0) + self._first_row[None, :]
        order = np.lexsort((times, line_of_key))
        self._event_time = times[order]
        self._event_curve = owner[order]
        self._event_start = np.searchsorted(line_of_key[order], np.arange(g + 2), side="left")

    # ------------------------------------------------------------------ evaluating
    def _locate(self, t: float) -> np.ndarray:
        """Each curve's row at time t: (c,) row indices."""
        lines = self._lines
        g = int(np.searchsorted(lines, t, side="right")) - 1
        if g < 0:
            return self._first_row  # before every key: each curve's leading row
        if g >= len(lines) - 1:
            return self._rows_at[-1]
        lo, hi = self._event_start[g + 1], self._event_start[g + 2]
        n = int(np.searchsorted(self._event_time[lo:hi], t, side="right"))
        if not n:
            return self._rows_at[g]
        return self._rows_at[g] + np.bincount(self._event_curve[lo:lo + n], minlength=self._n_curves)

    def _tabulate(self, rows: np.ndarray) -> None:
        """Tabulate the inverse of Bezier rows ``rows`` (first use); those it cannot cover go to the solver.

        Under a lock: a render thread and the editor may sample the same pack, and the piece store
        is shared."""
        with _TABULATE_LOCK:
            rows = rows[self._states[rows] == UNTABULATED]
            if rows.size:
                self._tabulate_locked(rows)

    def _tabulate_locked(self, rows: np.ndarray) -> None:
        f = self._floats
        inverse = BezierInverse(f[C0:C3 + 1, rows], np.ones(rows.shape[0], dtype=bool))
        fast = inverse.fast
        if fast.any():
            first = self._store.append(inverse.coeffs, inverse.piece_start, inverse.piece_scale)
            r = rows[fast]
            self._ints[BASE, r] = first + inverse.base[fast]
            self._ints[LAST_PIECE, r] = inverse.pieces[fast] - 1
            equal_times = ~inverse.by_parameter[fast]
            f[SCALE, r[equal_times]] = (inverse.pieces / inverse.width)[fast][equal_times]
            self._states[r[equal_times]] = READY
            self._states[r[~equal_times]] = SEARCHED  # SCALE stays 0: the pass starts at the first piece
            if not equal_times.all():
                self._search = None
                self._has_searched_rows = True
        if not fast.all():
            r = rows[~fast]
            self._states[r] = SOLVED
            for j, row in zip(np.flatnonzero(~fast).tolist(), r.tolist()):
                # the interval ends where the next row starts (the next key's time)
                self._solver[row] = (inverse.cx[:, j].copy(), float(f[X0, row + 1]))
            f[C0, r], f[C1, r] = f[X0, r], 1.0  # the frame's arithmetic sees a constant row there
            f[C2:D2 + 1, r] = 0.0
            self._has_solver_rows = True

    def _key_columns(self) -> _Keys:
        if self._keys is None:
            keys = _Keys()
            for name in KEY_COLUMNS:
                parts = [getattr(c, name) for c in self._curves]
                setattr(keys, name, np.concatenate(parts) if parts else np.zeros(0))
            self._keys = keys
        return self._keys

    def sample_at(self, time_s: float) -> np.ndarray:
        """Every curve's value at ``time_s``. Returns (c,) float64 in ``targets`` order."""
        t = float(time_s)
        if not self._n_curves:
            return np.zeros(0)
        if not math.isfinite(t):
            return np.array([c.sample(np.array([t]), self.fps)[0] if len(c) else 0.0 for c in self._curves])
        values = self._rows_at_times(t, self._locate(t))
        if t < self._before_until or t > self._after_from:
            self._extrapolate(t, values)
        return values

    def sample_many(self, times_s) -> np.ndarray:
        """Every curve's value at each of ``times_s`` ((k,) seconds) in one pass: (k, c) float64,
        row j equal to the bit to ``sample_at(times_s[j])`` (the same arithmetic on every (time,
        curve) pair at once; each pair's row found by one search over all keys)."""
        times = np.asarray(times_s, dtype=np.float64).reshape(-1)
        k, c = times.shape[0], self._n_curves
        if not c or not k:
            return np.zeros((k, c))
        if not np.all(np.isfinite(times)):
            return np.stack([self.sample_at(float(t)) for t in times])
        out = np.empty((k, c))
        rest = np.arange(c)
        groups = self._linear_groups()
        if groups:
            for group in groups:
                out[:, group.columns] = group.sample(times, self._snap)
            rest = np.flatnonzero(self._general)
        if rest.size:
            out[:, rest] = self._sample_many_general(times, rest)
        return out

    def _linear_groups(self) -> "list[_LinearGroup]":
        """Curves whose every interval is linear, held constant beyond their keys, grouped by their
        key times (dense and baked clips: every channel keyed on the same frames). Built on first
        use; curves not in a group are marked in ``_general``."""
        if self._groups is None:
            by_times: dict[bytes, list[int]] = {}
            for i, curve in enumerate(self._curves):
                n = len(curve)
                if (n >= 2 and curve.extrapolation_before == "constant" and curve.extrapolation_after == "constant"
                        and bool(np.all(self._ints[BASE, self._first_row[i] + 1:self._first_row[i] + n]
                                        == _LINEAR_PIECE))):
                    by_times.setdefault(np.asarray(curve.times, np.float64).tobytes(), []).append(i)
            self._general = np.ones(self._n_curves, dtype=bool)
            self._groups = []
            for columns in by_times.values():
                if len(columns) >= _GROUP_MIN_CURVES:
                    self._groups.append(_LinearGroup(self, np.array(columns, dtype=np.intp)))
                    self._general[columns] = False
        return self._groups

    def _sample_many_general(self, times: np.ndarray, columns: np.ndarray) -> np.ndarray:
        """``sample_many`` of the curves ``columns`` by the per-row pass over (time, curve) pairs."""
        k, c = times.shape[0], columns.shape[0]
        out = np.empty((k, c))
        block = max(1, _PAIR_BLOCK // c)
        for start in range(0, k, block):
            tb = times[start:start + block]
            t = np.repeat(tb, c)
            curve = np.tile(columns, tb.shape[0])
            row = self._locate_pairs(curve, t, columns)
            self._tabulate_in_time_order(row.reshape(tb.shape[0], c))
            values = self._rows_at_times(t, row)
            self._extrapolate_pairs(t, curve, values)
            out[start:start + tb.shape[0]] = values.reshape(tb.shape[0], c)
        return out

    def _tabulate_in_time_order(self, rows: np.ndarray) -> None:
        """Tabulate the Bezier rows first met at each time of ``rows`` ((k, c): each time's rows),
        time after time, as ``sample_at`` at those times would: a batch's inverse pieces round
        differently from another batch's, and this keeps ``sample_many`` equal to the bit to
        ``sample_at`` called at each time in order on the same pack."""
        pending = self._states.take(rows) == UNTABULATED
        if not pending.any():
            return
        for j in np.flatnonzero(pending.any(axis=1)).tolist():
            self._tabulate(rows[j][pending[j]])

    def _locate_pairs(self, curve: np.ndarray, t: np.ndarray, columns: np.ndarray) -> np.ndarray:
        """The row of each (curve, time) pair: the curve's first row plus its keys at or before t.
        ``curve`` is ``tile(columns, k)`` and ``t`` the k times each repeated ``len(columns)``
        times: one ``searchsorted`` of the k times per curve with keys."""
        c = columns.shape[0]
        times = t[::c]
        rows = np.repeat(self._first_row[columns][None, :], times.shape[0], axis=0)
        for j, i in enumerate(columns.tolist()):
            if self.key_counts[i]:
                rows[:, j] += np.searchsorted(self._curves[i].times, times, side="right")
        return rows.reshape(-1)

    def _rows_at_times(self, t, row: np.ndarray) -> np.ndarray:
        """Values of rows ``row`` at ``t`` (a number, or an array of row's shape): the frame's pass."""
        states = self._states.take(row)
        if states.any():
            untabulated = row[states == UNTABULATED]
            if untabulated.size:
                self._tabulate(np.unique(untabulated))
                states = self._states.take(row)
        f = self._floats[:, row]   # (indexing, not take(axis=1): numpy gathers columns far faster so)
        ints = self._ints[:, row]
        where = (t - f[X0]) * f[SCALE]
        piece = np.minimum(where.astype(np.intp), ints[LAST_PIECE])
        column = ints[BASE] + piece
        u = 2.0 * (where - piece) - 1.0
        if self._has_searched_rows:
            self._search_pieces(t, row, states, column, u)
        s = horner_u(self._store.array[:, column], u)
        s = newton(f[C0] - t, f[C1], f[C2], f[C3], f[D1], f[D2], s)
        values = ((f[Y3] * s + f[Y2]) * s + f[Y1]) * s + f[Y0]
        linear = ints[BASE] == _LINEAR_PIECE   # a linear row: y0 + (y1 - y0) (t - x0) / (x1 - x0)
        values = np.where(linear, f[Y0] + f[Y1] * where, values)
        values = np.where(f[X0] == t, f[Y0], values)  # exactly the key's value on a key
        if self._has_solver_rows:
            self._solve(t, row, states, f, values)
        if self._has_inner_rows:
            self._snap_to_keys(t, row, values)
        values += 0.0   # one zero: -0.0 becomes 0.0 whichever way a value was reached
        return values

    def _search_pieces(self, t, row, states, column, u) -> None:
        # Rows cut into pieces equal in s: the piece is the last one starting at or before t, found
        # by one search over all such rows' piece starts (complex numbers row + 1j * start).
        searched = np.flatnonzero(states == SEARCHED)
        if not searched.size:
            return
        if self._search is None:
            rows = np.flatnonzero(self._states == SEARCHED)
            counts = self._ints[LAST_PIECE, rows] + 1
            starts = _starts(counts)
            columns = np.repeat(self._ints[BASE, rows] - starts, counts) + np.arange(int(counts.sum()))
            self._search = (np.repeat(rows, counts) + 1j * self._store.start[columns], columns)
        keys, columns = self._search
        ts = t if np.ndim(t) == 0 else t[searched]
        found = columns[np.searchsorted(keys, row[searched] + 1j * ts, side="right") - 1]
        column[searched] = found
        u[searched] = (ts - self._store.start[found]) * self._store.scale[found] - 1.0

    def _solve(self, t, row, states, f, values) -> None:
        # Rows the uniform pass does not cover, with the single-curve path's own code (so the values
        # are the same to the bit): Bezier segments whose x'(s) nearly vanishes, and easing presets.
        solved = np.flatnonzero(states == SOLVED)
        if solved.size:
            entries = [self._solver[r] for r in row[solved].tolist()]
            cx = np.stack([e[0] for e in entries], axis=1)
            end = np.array([e[1] for e in entries])
            ts = np.full(solved.size, t) if np.ndim(t) == 0 else t[solved]
            local = np.minimum(np.maximum(ts, cx[0]), end)
            values[solved] = horner(f[Y0:Y3 + 1, solved], solve_s(cx, local, end))
        eased = np.flatnonzero(states == EASED)
        if eased.size:
            ts = np.full(eased.size, t) if np.ndim(t) == 0 else t[eased]
            values[eased] = evaluate_segments(self._key_columns(), ts, self._key_of_row[row[eased]])

    def _snap_to_keys(self, t: float, row, values) -> None:
        # Blender's key snap: within 1e-4 frames of the interval's start or end key, that key's value.
        since = t - self._row_start.take(row)
        until = self._row_end.take(row) - t
        near = np.minimum(since, until) <= self._snap
        if near.any():
            at = np.flatnonzero(near)
            r = row[at]
            values[at] = np.where(since[at] <= until[at], self._floats[Y0].take(r), self._row_end_value.take(r))

    def _extrapolate_pairs(self, t: np.ndarray, curve: np.ndarray, values: np.ndarray) -> None:
        # As _extrapolate, for (time, curve) pairs: each such curve sampled once at all its times.
        if not (self._before.any() or self._after.any()):
            return
        first = np.full(self._n_curves, -np.inf)   # extrapolated before this time (never, by default)
        last = np.full(self._n_curves, np.inf)     # and after this one
        first[self._with_keys[self._before]] = self._first_time[self._before]
        last[self._with_keys[self._after]] = self._last_time[self._after]
        special = np.flatnonzero((t < first[curve]) | (t > last[curve]))
        if not special.size:
            return
        by_curve = curve[special]
        for i in np.unique(by_curve).tolist():
            pairs = special[by_curve == i]
            values[pairs] = [self._curves[i].sample(np.array([x]), self.fps)[0] for x in t[pairs].tolist()]

    def _extrapolate(self, t: float, values: np.ndarray) -> None:
        # The few curves that cycle or extrapolate linearly beyond their keys, one by one.
        special = ((self._before & (t < self._first_time)) | (self._after & (t > self._last_time)))
        for i in self._with_keys[special]:
            values[i] = self._curves[i].sample(np.array([t]), self.fps)[0]


class _LinearGroup:
    """Linear curves with the same key times, sampled together: at each time one row (the same for
    every curve of the group), so finding it, the fraction into it and the key snap are per time,
    and only ``y0 + (y1 - y0) w`` is per (time, curve). The arithmetic is the per-row pass's for a
    linear row, so the values equal ``sample_at``'s to the bit."""

    def __init__(self, pack: "PackedCurves", columns: np.ndarray) -> None:
        self.columns = columns
        n = int(pack.key_counts[columns[0]])
        rows = pack._first_row[columns][None, :] + np.arange(n + 1)[:, None]   # (n + 1, g): every row
        self.times = np.asarray(pack._curves[int(columns[0])].times, np.float64)
        lead = rows[:, 0]
        self.x0 = pack._floats[X0, lead]
        self.scale = pack._floats[SCALE, lead]
        self.scale[[0, n]] = 0.0                     # the constant rows outside the keys
        self.y0 = pack._floats[Y0][rows]             # (n + 1, g)
        self.y1 = pack._floats[Y1][rows]
        self.y1[[0, n]] = 0.0
        self.row_start, self.row_end = pack._row_start[lead], pack._row_end[lead]

    def sample(self, times: np.ndarray, snap: float) -> np.ndarray:
        at = np.searchsorted(self.times, times, side="right")   # (k,) the row: keys at or before t
        where = (times - self.x0[at]) * self.scale[at]
        values = self.y0[at] + self.y1[at] * where[:, None]
        since, until = times - self.row_start[at], self.row_end[at] - times
        near = np.flatnonzero(np.minimum(since, until) <= snap)   # Blender's key snap
        if near.size:
            r = at[near]
            values[near] = np.where((since[near] <= until[near])[:, None], self.y0[r], self.y0[r + 1])
        on = np.flatnonzero(self.x0[at] == times)   # exactly the key's value on a key
        if on.size:
            values[on] = self.y0[at[on]]
        values += 0.0
        return values


_CACHE: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def packed_curves_for(document) -> PackedCurves:
    """The document's curves packed for evaluation at its ``fps``, rebuilt only when the document
    (or its fps) changed, and then reusing the rows of the curves that did not."""
    entry = _CACHE.get(document)
    fps = float(getattr(document, "fps", DEFAULT_FPS))
    if entry is not None and entry[0] == (document.revision, fps):
        return entry[1]
    packed = PackedCurves(document.curves.values(), previous=entry[1] if entry is not None else None, fps=fps)
    _CACHE[document] = ((document.revision, fps), packed)
    return packed
