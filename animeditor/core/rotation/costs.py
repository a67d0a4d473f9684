"""Quaternions versus matrices, measured: storage, operation counts and drift under repeated composition.

Everything here is computed when asked, from the core's own functions (sizes of what they return)
and from the counted scalar formulas of :mod:`animeditor.core.rotation.operation_counts`; nothing is a
typed-in claim. :func:`composition_drift` composes many small rotations both ways and reports how far
the matrix product is from orthonormal and the quaternion product from unit length.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animeditor.core.rotation import operation_counts as ops
from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.matrix import orthonormality_error

# A fixed, typical test rotation: the counts do not depend on the values, the numerical checks do.
_Q = tuple(float(c) for c in quat.from_axis_angle([1.0, 2.0, 3.0], 0.7))
_Q2 = tuple(float(c) for c in quat.from_axis_angle([-2.0, 0.5, 1.0], 1.3))
_V = (0.3, -1.2, 2.0)


@dataclass(frozen=True, slots=True)
class Storage:
    """Floats needed to store one rotation in each representation, read off the core's outputs."""

    quaternion: int
    matrix3: int
    matrix4: int


@dataclass(frozen=True, slots=True)
class OperationCosts:
    """Counted arithmetic of the everyday rotation operations."""

    quat_compose: ops.OpCount          # q1 q2 (Hamilton product)
    matrix3_compose: ops.OpCount       # R1 @ R2
    matrix4_compose: ops.OpCount       # M1 @ M2 (homogeneous)
    quat_rotate: ops.OpCount           # v + w t + u × t, t = 2 u × v
    quat_rotate_sandwich: ops.OpCount  # q p q* as two Hamilton products
    matrix3_rotate: ops.OpCount        # R @ v
    quat_normalize: ops.OpCount        # q / |q|
    matrix3_gram_schmidt: ops.OpCount  # re-orthonormalise R
    quat_to_matrix3: ops.OpCount       # what evaluation pays to hand a quaternion to OpenGL


@dataclass(frozen=True, slots=True)
class DriftReport:
    """After ``steps`` compositions of small rotations in ``dtype``: how far each product has drifted.

    ``matrix_orthonormality_error`` = ‖RᵀR − I‖_F of the matrix product; ``quaternion_norm_error`` =
    ||q| − 1| of the quaternion product; ``disagreement_rad``: the angle between the two results
    (both were fed the same rotations). The ``*_after_repair`` errors are measured again after one
    Gram–Schmidt pass / one normalisation in the same dtype (their costs: :func:`operation_costs`).
    """

    steps: int
    step_angle_rad: float
    dtype: str
    matrix_orthonormality_error: float
    quaternion_norm_error: float
    disagreement_rad: float
    matrix_error_after_repair: float
    quaternion_error_after_repair: float


def storage() -> Storage:
    """Floats per rotation: the sizes of the identity in each form, as the core returns them."""
    q = quat.identity()
    return Storage(int(q.size), int(quat.to_matrix(q).size), int(quat.to_matrix4(q).size))


def _mat(q: tuple) -> tuple:
    return tuple(tuple(float(x) for x in row) for row in quat.to_matrix(np.array(q)))


def _mat4(q: tuple) -> tuple:
    return tuple(tuple(float(x) for x in row) for row in quat.to_matrix4(np.array(q)))


def operation_costs() -> OperationCosts:
    """Count every operation by running the scalar formulas with counting numbers."""
    r1, r2 = _mat(_Q), _mat(_Q2)
    return OperationCosts(
        quat_compose=ops.count_operations(ops.quat_multiply, _Q, _Q2)[1],
        matrix3_compose=ops.count_operations(ops.matrix_multiply, r1, r2)[1],
        matrix4_compose=ops.count_operations(ops.matrix_multiply, _mat4(_Q), _mat4(_Q2))[1],
        quat_rotate=ops.count_operations(ops.quat_rotate_vector, _Q, _V)[1],
        quat_rotate_sandwich=ops.count_operations(ops.quat_rotate_sandwich, _Q, _V)[1],
        matrix3_rotate=ops.count_operations(ops.matrix_vector, r1, _V)[1],
        quat_normalize=ops.count_operations(ops.quat_normalize, _Q)[1],
        matrix3_gram_schmidt=ops.count_operations(ops.matrix_gram_schmidt, r1)[1],
        quat_to_matrix3=ops.count_operations(ops.quat_to_matrix, _Q)[1],
    )


def small_rotations(steps: int, step_angle_rad: float, seed: int) -> np.ndarray:
    """(steps, 4) unit quaternions: turns about random axes by angles uniform in [0.5, 1.5] × step_angle_rad.

    The angles vary because one angle repeated would round its cosine the same way at every step and
    make the float32 quaternion drift a bias of that one rounding, not a property of the product.
    """
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(steps, 3))
    return quat.from_axis_angle(axes, float(step_angle_rad) * rng.uniform(0.5, 1.5, steps))


def composition_drift(steps: int = 10_000, step_angle_rad: float = 0.01, dtype=np.float64,
                      seed: int = 0) -> DriftReport:
    """Compose ``steps`` small rotations as matrices (R ← R dR) and as quaternions (q ← q dq) in ``dtype``.

    float64 uses the core's own ``quaternion.multiply`` and numpy's matrix product; other dtypes
    (np.float32: what a GPU-side accumulation would see) run the scalar formulas of
    ``operation_counts`` on numpy scalars of that type, since the core computes in float64 only.
    """
    dtype = np.dtype(dtype)
    dq = small_rotations(steps, step_angle_rad, seed)
    d_r = quat.to_matrix(dq)
    if dtype == np.float64:
        r = np.eye(3)
        q = quat.identity()
        for k in range(steps):
            r = r @ d_r[k]
            q = quat.multiply(q, dq[k])
        r64, q64 = r, q
    else:
        d_r = d_r.astype(dtype)
        r = np.eye(3, dtype=dtype)
        for k in range(steps):
            r = r @ d_r[k]
        qs = tuple(dtype.type(c) for c in (1.0, 0.0, 0.0, 0.0))
        dq_typed = dq.astype(dtype)
        for k in range(steps):
            qs = ops.quat_multiply(qs, tuple(dq_typed[k]))
        r64, q64 = r.astype(np.float64), np.array([float(c) for c in qs])
    norm_error = abs(float(quat.norm(q64)) - 1.0)
    from animeditor.core.rotation.matrix import angle_between, orthonormalize

    disagreement = float(angle_between(orthonormalize(r64), quat.to_matrix(q64)))
    typed = tuple(tuple(dtype.type(x) for x in row) for row in r)
    repaired_r = np.array(ops.matrix_gram_schmidt(typed), dtype=np.float64)
    repaired_q = np.array(ops.quat_normalize(tuple(dtype.type(c) for c in q64)), dtype=np.float64)
    return DriftReport(steps, float(step_angle_rad), dtype.name, float(orthonormality_error(r64)),
                       norm_error, disagreement, float(orthonormality_error(repaired_r)),
                       abs(float(quat.norm(repaired_q)) - 1.0))


__all__ = ["DriftReport", "OperationCosts", "Storage", "composition_drift", "operation_costs",
           "small_rotations", "storage"]
