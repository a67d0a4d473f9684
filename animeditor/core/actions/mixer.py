"""Blending clips the way three.js's ``AnimationMixer`` does (its ``PropertyMixer``), vectorised.

Per property, the clips that animate it are accumulated bottom to top: the first one's value is
taken, each next one mixed in by ``weight / cumulative weight`` (a lerp for numbers, three.js's
``Quaternion.slerpFlat`` for rotations: the shorter arc, lerp and renormalise for nearly equal
ones). If the cumulative weight stays below 1, the property's own (rest) value fills the rest:
``mix(accumulated, rest, 1 − cumulative)``. Additive clips accumulate separately from the identity
(numbers: ``add += weight · delta``; rotations: ``add = slerp(add, add · delta, weight)``, delta
being the clip's value relative to its first frame, as ``AnimationUtils.makeClipAdditive`` makes
it) and are applied last (``value + add``, ``value · add``). So two clips at weights w and 1 − w
give w·a + (1 − w)·b, and the editor's strip stack equals a three.js mixer playing the same clips.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.rotation import quaternion as quat

_EPSILON = 2.220446049250313e-16   # JavaScript's Number.EPSILON, three.js's threshold


def slerp_flat(q0: np.ndarray, q1: np.ndarray, t) -> np.ndarray:
    """three.js's ``Quaternion.slerpFlat`` on (..., 4) (w, x, y, z) arrays, ``t`` broadcast."""
    q0 = np.asarray(q0, dtype=np.float64)
    q1 = np.asarray(q1, dtype=np.float64)
    t = np.broadcast_to(np.asarray(t, dtype=np.float64), q0.shape[:-1]).copy()
    cos = np.sum(q0 * q1, axis=-1)
    direction = np.where(cos >= 0.0, 1.0, -1.0)
    sqr_sin = 1.0 - cos * cos
    s = 1.0 - t
    tt = t.copy()
    curved = sqr_sin > _EPSILON
    if np.any(curved):
        sin = np.sqrt(np.where(curved, sqr_sin, 1.0))
        length = np.arctan2(sin, cos * direction)
        s = np.where(curved, np.sin(s * length) / sin, s)
        tt = np.where(curved, np.sin(tt * length) / sin, tt)
    out = q0 * s[..., None] + q1 * (tt * direction)[..., None]
    flat = ~curved
    if np.any(flat):   # a lerp: renormalise, as three.js does
        norms = np.linalg.norm(out[flat], axis=-1, keepdims=True)
        out[flat] = out[flat] / np.where(norms > 0.0, norms, 1.0)
    same = np.all(q0 == q1, axis=-1)
    out[same] = q0[same]
    out[t == 0.0] = q0[t == 0.0]
    out[t == 1.0] = q1[t == 1.0]
    return out


class Accumulator:
    """Accumulates weighted values of ``n_scalars`` numbers and ``n_quats`` rotations."""

    def __init__(self, n_scalars: int, n_quats: int) -> None:
        self.scalar = np.zeros(n_scalars)
        self.scalar_weight = np.zeros(n_scalars)
        self.scalar_add = np.zeros(n_scalars)
        self.quat = np.zeros((n_quats, 4))
        self.quat_weight = np.zeros(n_quats)
        self.quat_add = np.tile([1.0, 0.0, 0.0, 0.0], (n_quats, 1))
        self.touched_scalar = np.zeros(n_scalars, dtype=bool)
        self.touched_quat = np.zeros(n_quats, dtype=bool)

    def accumulate(self, scalar_idx, scalar_values, quat_idx, quat_values, weight: float) -> None:
        """Mix in one normal clip's values for the units it animates."""
        if scalar_idx.size:
            cum = self.scalar_weight[scalar_idx]
            first = cum == 0.0
            new_cum = cum + weight
            mix = np.where(first, 1.0, weight / np.where(new_cum > 0.0, new_cum, 1.0))
            acc = self.scalar[scalar_idx]
            self.scalar[scalar_idx] = acc * (1.0 - mix) + scalar_values * mix
            self.scalar[scalar_idx[first]] = scalar_values[first]
            self.scalar_weight[scalar_idx] = new_cum
            self.touched_scalar[scalar_idx] = True
        if quat_idx.size:
            cum = self.quat_weight[quat_idx]
            first = cum == 0.0
            new_cum = cum + weight
            mix = np.where(first, 1.0, weight / np.where(new_cum > 0.0, new_cum, 1.0))
            mixed = slerp_flat(self.quat[quat_idx], quat_values, mix)
            mixed[first] = quat_values[first]
            self.quat[quat_idx] = mixed
            self.quat_weight[quat_idx] = new_cum
            self.touched_quat[quat_idx] = True

    def accumulate_additive(self, scalar_idx, scalar_deltas, quat_idx, quat_deltas, weight: float) -> None:
        """Add one additive clip's deltas (value minus / relative to its first frame)."""
        if scalar_idx.size:
            self.scalar_add[scalar_idx] += scalar_deltas * weight
            self.touched_scalar[scalar_idx] = True
        if quat_idx.size:
            add = self.quat_add[quat_idx]
            self.quat_add[quat_idx] = slerp_flat(add, quat.multiply(add, quat_deltas), weight)
            self.touched_quat[quat_idx] = True

    def result(self, scalar_rest: np.ndarray, quat_rest: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The blended values of every unit (untouched ones: their rest)."""
        w = self.scalar_weight
        low = w < 1.0
        scalar = self.scalar.copy()
        scalar[low] = scalar[low] * w[low] + scalar_rest[low] * (1.0 - w[low])   # lerp(accu, rest, 1 − w)
        scalar += self.scalar_add
        qw = self.quat_weight
        q = self.quat.copy()
        q[qw == 0.0] = quat_rest[qw == 0.0]
        partial = (qw < 1.0) & (qw > 0.0)
        if np.any(partial):
            q[partial] = slerp_flat(q[partial], quat_rest[partial], 1.0 - qw[partial])
        added = np.any(self.quat_add != np.array([1.0, 0.0, 0.0, 0.0]), axis=1)
        if np.any(added):
            q[added] = quat.multiply(q[added], self.quat_add[added])   # slerp(q, q·add, 1)
        return scalar, q
