"""Euler filter: make a keyed Euler rotation continuous without changing any key's rotation.

Like Blender's graph-editor "Discontinuity (Euler) Filter": a key whose angle jumps by more than π
from the previous key is moved by whole turns (±2π) towards it, together with its handles, and each
key triple may be replaced by its equivalent "flipped" triple when that is nearer the previous key:

    Tait-Bryan ("XYZ", …):  (a, b, c) ≡ (a + π, π − b, c + π)
    proper Euler ("ZXZ", …): (a, b, c) ≡ (a + π, −b, c + π)

Both follow from conjugating the middle axis rotation by half turns about the outer axes, for
intrinsic and extrinsic sequences alike. Nearest is measured as Blender does, by the sum of the
absolute angle differences to the previous (already filtered) key; ties keep the unflipped triple.
Blender runs the whole-turn pass per channel, then the flip choice per key (``compatible_eul``); here
both happen in one pass per key, which gives the same result for keys that lie on all three channels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from animeditor.core.rotation.euler import parse_euler_order

_TWO_PI = 2.0 * math.pi


def _readonly(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, slots=True)
class FilteredEuler:
    """Result of :func:`filter_euler`; arrays are read-only.

    angles (n, 3) radians; handles_left/handles_right (n, 3, 2) absolute (time_s, value) handle points
    per key and channel, or None when none were given; flipped (n,) bool, True at keys replaced by
    their flipped equivalent triple.
    """

    angles: np.ndarray
    handles_left: np.ndarray | None
    handles_right: np.ndarray | None
    flipped: np.ndarray


def _check_handles(handles, n: int, name: str) -> np.ndarray | None:
    if handles is None:
        return None
    h = np.array(handles, dtype=np.float64, copy=True)
    if h.shape != (n, 3, 2):
        raise ValueError(f"{name} must have shape ({n}, 3, 2) holding (time_s, value) per key and channel; "
                         f"got shape {h.shape}")
    return h


def _nearest_turn(value: float, reference: float) -> float:
    """value + 2πk for the integer k that brings it within π of reference."""
    return value + _TWO_PI * round((reference - value) / _TWO_PI)


def filter_euler(angles, order: str, handles_left=None, handles_right=None) -> FilteredEuler:
    """Filter keyed Euler angles (n, 3) in ``order`` so consecutive keys are as close as possible.

    The first key is kept. Every later key becomes whichever of its triple and its flipped equivalent
    (see the module docstring), each moved channel by channel by whole turns to within π of the
    previous filtered key, is nearer that key. Every key keeps its rotation exactly (up to rounding).

    Handles (n, 3, 2) are absolute (time_s, value) points, as in the F-curves; their times never
    change. A handle's value moves with its key: by the same offset on channels whose key value was
    shifted (by whole turns, or by π in the first and third channel of a flip); on the middle channel
    of a flipped key, where b becomes π − b (or −b) and the curve runs mirrored, the handle's offset from
    its key is negated, so the tangent keeps pointing along the mirrored curve.
    """
    spec = parse_euler_order(order)
    a = np.asarray(angles, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"angles must have shape (n, 3) in radians; got shape {a.shape}")
    n = a.shape[0]
    left = _check_handles(handles_left, n, "handles_left")
    right = _check_handles(handles_right, n, "handles_right")
    middle_flip = 0.0 if spec.proper else math.pi

    out = a.copy()
    flipped = np.zeros(n, dtype=bool)
    for i in range(1, n):
        prev = out[i - 1].tolist()
        x, y, z = a[i].tolist()
        plain = [_nearest_turn(v, p) for v, p in zip((x, y, z), prev)]
        flip = [_nearest_turn(v, p) for v, p in zip((x + math.pi, middle_flip - y, z + math.pi), prev)]
        d_plain = sum(abs(v - p) for v, p in zip(plain, prev))
        d_flip = sum(abs(v - p) for v, p in zip(flip, prev))
        flipped[i] = d_flip < d_plain
        out[i] = flip if flipped[i] else plain

    offset = out - a
    for h in (left, right):
        if h is None:
            continue
        mirrored = flipped[:, None] & (np.arange(3) == 1)[None, :]
        # new handle = new key − (old handle − old key) there, old handle + offset elsewhere.
        h[..., 1] = np.where(mirrored, out + a - h[..., 1], h[..., 1] + offset)
    return FilteredEuler(_readonly(out), None if left is None else _readonly(left),
                         None if right is None else _readonly(right), _readonly(flipped))
