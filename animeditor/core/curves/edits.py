"""Pure edits of curves: each takes a Curve and returns a new one; ids survive every edit.

The editor's undo is ``(before, after)``: a command computes ``after`` with one of these functions and
installs it with ``Document.apply_patch``. Keys stay sorted; inserting a key at an existing key's time
replaces that key's value and settings but keeps its id; moving keys onto other keys' times removes
the keys that were overwritten (the moved keys win, as in Blender).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Iterable

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import KEY_COLUMNS, Curve, Key

# Keys closer in time than this are "at the same time" (a millionth of a frame at 1000 fps).
TIME_EPSILON_S = 1e-9



def _columns(curve: Curve) -> dict:
    """Writable copies of the curve's key columns (and its ids), for an edit to change in place."""
    cols = {name: np.array(getattr(curve, name)) for name in KEY_COLUMNS}
    cols["key_ids"] = list(curve.key_ids)
    return cols


def _rows(cols: dict, order) -> dict:
    """The columns of the keys at positions ``order`` (in that order)."""
    return {k: ([v[i] for i in order] if k == "key_ids" else v[order]) for k, v in cols.items()}


def _mask(curve: Curve, key_ids: Iterable[str]) -> np.ndarray:
    mask = np.zeros(len(curve), dtype=bool)
    for kid in key_ids:
        mask[curve.index_of(kid)] = True
    return mask


def new_key_id(curve: Curve, stem: str = "k") -> str:
    """A key id unused in ``curve``."""
    taken = set(curve.key_ids)
    i = len(taken)
    while f"{stem}{i}" in taken:
        i += 1
    return f"{stem}{i}"


def insert_key(curve: Curve, key: Key) -> Curve:
    """Add ``key``; a key already at the same time (within TIME_EPSILON_S) is replaced, keeping its id."""
    rows = curve.keys()
    for i, row in enumerate(rows):
        if abs(row.time_s - key.time_s) <= TIME_EPSILON_S:
            rows[i] = replace(key, id=row.id, time_s=row.time_s)
            break
    else:
        if key.id in curve.key_ids:
            raise ValueError(f"curve {curve.target!r} already has a key with id {key.id!r}")
        rows.append(key)
    return Curve.from_keys(curve.target, rows, **curve.settings())


def insert_value(curve: Curve, time_s: float, value: float, *, key_id: str | None = None,
                 interp: str = "bezier", handle_type: str = "auto_clamped") -> Curve:
    """Insert (or replace) a key with default settings at ``time_s``, as pressing I does."""
    return insert_key(curve, Key(id=key_id or new_key_id(curve), time_s=float(time_s), value=float(value),
                                 interp=interp, handle_left_type=handle_type, handle_right_type=handle_type))


def delete_keys(curve: Curve, key_ids: Iterable[str]) -> Curve:
    """Remove the keys with these ids."""
    keep = np.flatnonzero(~_mask(curve, key_ids))
    return curve.replace(**_rows(_columns(curve), keep))


def move_keys(curve: Curve, key_ids: Iterable[str], dt_s: float = 0.0, dvalue: float = 0.0) -> Curve:
    """Move keys (and their handles) by ``dt_s`` in time and ``dvalue`` in value.

    Keys re-sort when they pass others; an unmoved key left at the same time as a moved key is removed.
    """
    mask = _mask(curve, key_ids)
    cols = _columns(curve)
    cols["times"][mask] += dt_s
    cols["values"][mask] += dvalue
    for side in ("handle_left", "handle_right"):
        cols[side][mask, 0] += dt_s
        cols[side][mask, 1] += dvalue
    return _resolve_collisions(curve, cols, mask)


def scale_keys(curve: Curve, key_ids: Iterable[str], pivot_s: float, factor: float) -> Curve:
    """Scale the selected keys' times (and handle times) about ``pivot_s`` by ``factor`` (> 0)."""
    if not factor > 0:
        raise ValueError(f"time scale factor must be > 0; got {factor!r}")
    mask = _mask(curve, key_ids)
    cols = _columns(curve)
    cols["times"][mask] = pivot_s + (cols["times"][mask] - pivot_s) * factor
    for side in ("handle_left", "handle_right"):
        cols[side][mask, 0] = pivot_s + (cols[side][mask, 0] - pivot_s) * factor
    return _resolve_collisions(curve, cols, mask)


def _resolve_collisions(curve: Curve, cols: dict, moved: np.ndarray) -> Curve:
    times = cols["times"]
    # Sort moved keys after unmoved ones at equal times, then keep the last of each equal-time run.
    order = np.lexsort((moved.astype(np.int8), times))
    t_sorted = times[order]
    if len(order) > 1:
        same_as_next = np.abs(np.diff(t_sorted)) <= TIME_EPSILON_S
        keep = np.ones(len(order), dtype=bool)
        keep[:-1] = ~same_as_next
        order = order[keep]
    return curve.replace(**_rows(cols, order))


def set_key(curve: Curve, key_id: str, *, time_s: float | None = None, value: float | None = None) -> Curve:
    """Set one key's time and/or value numerically (handles follow)."""
    i = curve.index_of(key_id)
    dt = 0.0 if time_s is None else float(time_s) - float(curve.times[i])
    dv = 0.0 if value is None else float(value) - float(curve.values[i])
    return move_keys(curve, [key_id], dt, dv)


def set_interpolation(curve: Curve, key_ids: Iterable[str], interp: str) -> Curve:
    """Set the interpolation of the segments starting at these keys."""
    code = V.INTERP_CODE[V.check_name("interpolation", interp, V.INTERPOLATIONS)]
    cols = _columns(curve)
    cols["interp"][_mask(curve, key_ids)] = code
    return curve.replace(**cols)


def set_easing(curve: Curve, key_ids: Iterable[str], easing: str, *, back: float | None = None,
               amplitude: float | None = None, period_s: float | None = None) -> Curve:
    """Set the easing (and optionally the back/amplitude/period parameters) of these keys."""
    code = V.EASING_CODE[V.check_name("easing", easing, V.EASINGS)]
    mask = _mask(curve, key_ids)
    cols = _columns(curve)
    cols["easing"][mask] = code
    for name, value in (("back", back), ("amplitude", amplitude), ("period_s", period_s)):
        if value is not None:
            cols[name][mask] = float(value)
    return curve.replace(**cols)


def set_handle_types(curve: Curve, key_ids: Iterable[str], handle_type: str, side: str = "both") -> Curve:
    """Set the handle type of these keys on ``side`` = ``left`` | ``right`` | ``both``."""
    code = V.HANDLE_CODE[V.check_name("handle type", handle_type, V.HANDLE_TYPES)]
    if side not in ("left", "right", "both"):
        raise ValueError(f"side must be left, right or both; got {side!r}")
    mask = _mask(curve, key_ids)
    cols = _columns(curve)
    if side in ("left", "both"):
        cols["handle_left_type"][mask] = code
    if side in ("right", "both"):
        cols["handle_right_type"][mask] = code
    return curve.replace(**cols)


def set_handles(curve: Curve, key_id: str, *, left: tuple[float, float] | None = None,
                right: tuple[float, float] | None = None) -> Curve:
    """Place a key's handle(s) at absolute ``(time_s, value)`` points, as dragging a handle does.

    As in Blender: moving a handle of an ``auto``/``auto_clamped`` key turns both of its handles
    ``aligned``; moving a ``vector`` handle turns that handle ``free``; an ``aligned`` partner keeps
    its length and turns to stay collinear (handled by the handle recalculation).
    """
    i = curve.index_of(key_id)
    cols = _columns(curve)
    for side, point, other in (("left", left, "right"), ("right", right, "left")):
        if point is None:
            continue
        cols[f"handle_{side}"][i] = point
        own = cols[f"handle_{side}_type"]
        partner = cols[f"handle_{other}_type"]
        if own[i] in (V.H_AUTO, V.H_AUTO_CLAMPED):
            own[i] = V.H_ALIGNED
            if partner[i] in (V.H_AUTO, V.H_AUTO_CLAMPED):
                partner[i] = V.H_ALIGNED
        elif own[i] == V.H_VECTOR:
            own[i] = V.H_FREE
        if own[i] == V.H_ALIGNED and partner[i] == V.H_ALIGNED:
            _align_partner(cols, i, side, other)
    return curve.replace(**cols)


def _align_partner(cols: dict, i: int, side: str, other: str) -> None:
    key = np.array([cols["times"][i], cols["values"][i]])
    moved = cols[f"handle_{side}"][i] - key
    partner = cols[f"handle_{other}"][i] - key
    length = float(np.hypot(*partner))
    norm = float(np.hypot(*moved))
    if norm > 0.0:
        cols[f"handle_{other}"][i] = key - moved / norm * length


def set_extrapolation(curve: Curve, before: str | None = None, after: str | None = None) -> Curve:
    """Set the extrapolation before the first and/or after the last key."""
    settings = {}
    if before is not None:
        settings["extrapolation_before"] = V.check_name("extrapolation", before, V.EXTRAPOLATIONS)
    if after is not None:
        settings["extrapolation_after"] = V.check_name("extrapolation", after, V.EXTRAPOLATIONS)
    return curve.replace(**settings)


def set_auto_smoothing(curve: Curve, auto_smoothing: str) -> Curve:
    """Set the curve's auto-handle smoothing (``none`` or ``continuous_acceleration``)."""
    return curve.replace(auto_smoothing=V.check_name("auto_smoothing", auto_smoothing, V.AUTO_SMOOTHINGS))


def set_values(curve: Curve, key_ids: Iterable[str], values: Iterable[float]) -> Curve:
    """Set the values of several keys at once (handles move with their keys)."""
    cols = _columns(curve)
    for kid, value in zip(key_ids, values):
        i = curve.index_of(kid)
        dv = float(value) - cols["values"][i]
        cols["values"][i] += dv
        cols["handle_left"][i, 1] += dv
        cols["handle_right"][i, 1] += dv
    return curve.replace(**cols)


def empty_curve(target: str) -> Curve:
    """A curve with no keys."""
    return Curve.from_keys(target, [])
