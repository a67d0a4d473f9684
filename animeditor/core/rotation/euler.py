"""Euler angles in every one of scipy's 24 sequences, to and from quaternions and matrices.

Order strings are exactly those of ``scipy.spatial.transform.Rotation.from_euler``: three axis letters,
uppercase for intrinsic (rotations about the moving body axes: "XYZ" means R = Rx(a) Ry(b) Rz(c)),
lowercase for extrinsic (about the fixed world axes, applied in the given order: "xyz" means
R = Rz(c) Ry(b) Rx(a)). The angles ``(..., 3)`` are in radians and in the order the letters are
written. Tait-Bryan sequences use three different axes ("XYZ"), proper Euler sequences repeat the
first axis ("ZXZ"). There is no default order anywhere: every function takes one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.matrix import axis_rotation_matrix

_TAIT_BRYAN = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx")
_PROPER = ("xyx", "xzx", "yxy", "yzy", "zxz", "zyz")
EULER_ORDERS: tuple[str, ...] = tuple(s.upper() for s in _TAIT_BRYAN + _PROPER) + _TAIT_BRYAN + _PROPER

# Rows per block in quat_from_euler: small enough for the temporaries to stay in cache.
_BLOCK = 16384

# scipy's tolerance (radians) on the middle angle's distance from its singular value.
DEFAULT_LOCK_TOL_RAD = 1e-7


@dataclass(frozen=True, slots=True)
class EulerOrder:
    """A parsed order string: ``axes`` are 0/1/2 for x/y/z in the order the angles are given."""

    text: str
    axes: tuple[int, int, int]
    intrinsic: bool

    @property
    def proper(self) -> bool:
        """True for proper Euler sequences (first axis repeated, e.g. "ZXZ")."""
        return self.axes[0] == self.axes[2]

    def axis_name(self, k: int) -> str:
        """Letter of the k-th rotation axis, in the case of the order string ("X" or "x")."""
        return self.text[k]


def parse_euler_order(order: str) -> EulerOrder:
    """Validate a scipy-style order string and return its :class:`EulerOrder`."""
    if not isinstance(order, str) or order not in EULER_ORDERS:
        raise ValueError(
            f"Euler order must be three axis letters, all uppercase (intrinsic) or all lowercase "
            f"(extrinsic), no two consecutive alike, one of {', '.join(EULER_ORDERS)}; got {order!r}"
        )
    return EulerOrder(order, tuple("xyz".index(c) for c in order.lower()), order.isupper())


def _as_angles(angles) -> np.ndarray:
    a = np.asarray(angles, dtype=np.float64)
    if a.ndim == 0 or a.shape[-1] != 3:
        raise ValueError(f"Euler angles must have shape (..., 3) in radians; got shape {a.shape}")
    return a


def _levi_civita(i: int, j: int, k: int) -> float:
    return float((i - j) * (j - k) * (k - i) // 2)


def quat_from_euler(angles, order: str) -> np.ndarray:
    """Unit quaternions (w, x, y, z) of Euler angles; angles (..., 3) radians -> (..., 4).

    The product of three axis quaternions e_n(θ) = (cos θ/2, sin θ/2 ê_n): intrinsic "ABC" is
    e_A(a) e_B(b) e_C(c), extrinsic "abc" is e_c(c) e_b(b) e_a(a). It is written out in closed form
    (16 multiplies) and evaluated on blocks of rows in a transposed layout, so every ufunc runs over
    contiguous, cache-resident rows.
    """
    spec = parse_euler_order(order)
    a = _as_angles(angles)
    flat = a.reshape(-1, 3)
    n_rows = flat.shape[0]
    out = np.empty((n_rows, 4))
    # Left-to-right factors of the product, as angle columns, and their axes.
    cols = (0, 1, 2) if spec.intrinsic else (2, 1, 0)
    i, j, m = (spec.axes[c] for c in cols)
    k = 3 - i - j
    eps_ijk = _levi_civita(i, j, k)
    block = min(_BLOCK, max(n_rows, 1))
    half = np.empty((3, block))
    cos = np.empty((3, block))
    sin = np.empty((3, block))
    first = np.empty((4, block))
    result = np.empty((4, block))
    tmp = np.empty(block)
    for start in range(0, n_rows, _BLOCK):
        stop = min(start + _BLOCK, n_rows)
        b = stop - start
        h, c, s, f, r, x = half[:, :b], cos[:, :b], sin[:, :b], first[:, :b], result[:, :b], tmp[:b]
        np.multiply(flat[start:stop, cols].T, 0.5, out=h)
        np.cos(h, out=c)
        np.sin(h, out=s)
        c1, c2, c3 = c
        s1, s2, s3 = s
        # First product e_i e_j = (c1c2, s1c2 ê_i + c1s2 ê_j + ε_ijk s1s2 ê_k).
        np.multiply(c1, c2, out=f[0])
        np.multiply(s1, c2, out=f[1 + i])
        np.multiply(c1, s2, out=f[1 + j])
        np.multiply(s1, s2, out=f[1 + k])
        f[1 + k] *= eps_ijk
        # Then (w, v) e_m(γ) = (w c3 − v_m s3, c3 v + s3 w ê_m + s3 v × ê_m), (v × ê_m)_n = ε_nlm v_l.
        np.multiply(f[0], c3, out=r[0])
        np.multiply(f[1 + m], s3, out=x)
        r[0] -= x
        for n in range(3):
            np.multiply(f[1 + n], c3, out=r[1 + n])
            if n == m:
                np.multiply(f[0], s3, out=x)
            else:
                l = 3 - n - m
                np.multiply(f[1 + l], s3, out=x)
                x *= _levi_civita(n, l, m)
            r[1 + n] += x
        out[start:stop] = r.T
    return out.reshape(a.shape[:-1] + (4,))


def matrix_from_euler(angles, order: str) -> np.ndarray:
    """Rotation matrices of Euler angles; angles (..., 3) radians -> (..., 3, 3).

    The product of three axis matrices: intrinsic "ABC" is R_A(a) R_B(b) R_C(c), extrinsic "abc"
    is R_c(c) R_b(b) R_a(a).
    """
    spec = parse_euler_order(order)
    a = _as_angles(angles)
    r = [axis_rotation_matrix(spec.axes[n], a[..., n]) for n in range(3)]
    return r[0] @ r[1] @ r[2] if spec.intrinsic else r[2] @ r[1] @ r[0]


def quat_to_euler_and_lock(q, order: str, lock_tol_rad: float = DEFAULT_LOCK_TOL_RAD
                           ) -> tuple[np.ndarray, np.ndarray]:
    """Euler angles of quaternions, and where the sequence is gimbal-locked.

    q (..., 4) of any non-zero norm. Returns (angles (..., 3) radians, locked (...) bool). Angles are
    wrapped to [−π, π); the middle one is in [−π/2, π/2] for Tait-Bryan and [0, π] for proper
    Euler sequences, so they equal scipy's ``as_euler`` away from the lock.

    Bernardes & Viollet (2022), "Quaternion to Euler angles conversion: a direct, general and
    computationally efficient method", as scipy implements it: the quaternion is permuted so that
    every sequence becomes a proper Euler one about (i, j, i); the middle angle is
    2 atan2(|(c, d)|, |(a, b)|) and the outer ones are the half sum and half difference
    atan2(b, a) ± atan2(d, c). Locked means the middle angle is within ``lock_tol_rad`` of 0 or π in
    that frame (Tait-Bryan: ±π/2). Then only the sum (or difference) of the outer angles is defined;
    like scipy, the *third* angle (last in the order string, for intrinsic and extrinsic alike) is
    set to 0 and the first carries the whole rotation, which then still reproduces q exactly when
    the middle angle is exactly singular (to within about lock_tol_rad otherwise).
    """
    spec = parse_euler_order(order)
    q = quat.as_quaternions(q)
    extrinsic = not spec.intrinsic
    i, j, k = spec.axes if extrinsic else spec.axes[::-1]
    symmetric = i == k
    if symmetric:
        k = 3 - i - j
    sign = _levi_civita(i, j, k)
    qw, qi, qj, qk = q[..., 0], q[..., 1 + i], q[..., 1 + j], q[..., 1 + k] * sign
    if symmetric:
        a, b, c, d = qw, qi, qj, qk
    else:
        a, b, c, d = qw - qj, qi + qk, qj + qw, qk - qi

    half_sum = np.arctan2(b, a)
    half_diff = np.arctan2(d, c)
    middle = 2.0 * np.arctan2(np.hypot(c, d), np.hypot(a, b))
    near_zero = np.abs(middle) <= lock_tol_rad
    near_pi = np.abs(middle - np.pi) <= lock_tol_rad
    locked = near_zero | near_pi

    first, third = (0, 2) if extrinsic else (2, 0)
    angles = np.empty(q.shape[:-1] + (3,))
    angles[..., first] = half_sum - half_diff
    angles[..., third] = half_sum + half_diff
    # Locked: the combined outer angle goes into index 0 and index 2 becomes 0 (see docstring).
    combined = np.where(near_zero, 2.0 * half_sum, 2.0 * half_diff * (-1.0 if extrinsic else 1.0))
    angles[..., 0] = np.where(locked, combined, angles[..., 0])
    angles[..., 2] = np.where(locked, 0.0, angles[..., 2])
    angles[..., 1] = middle
    if not symmetric:
        angles[..., third] *= sign
        angles[..., 1] -= np.pi / 2.0
    angles += np.pi
    np.mod(angles, 2.0 * np.pi, out=angles)
    angles -= np.pi
    return angles, locked


def quat_to_euler(q, order: str, lock_tol_rad: float = DEFAULT_LOCK_TOL_RAD) -> np.ndarray:
    """Euler angles (..., 3) radians of quaternions (..., 4); see :func:`quat_to_euler_and_lock`."""
    return quat_to_euler_and_lock(q, order, lock_tol_rad)[0]


def euler_from_matrix(matrix, order: str, lock_tol_rad: float = DEFAULT_LOCK_TOL_RAD
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Euler angles of rotation matrices, and where the sequence is gimbal-locked.

    matrix (..., 3, 3) -> (angles (..., 3) radians, locked (...) bool). As scipy does, the matrix is
    converted to a quaternion (Shepperd's method) and then to angles, with the lock convention of
    :func:`quat_to_euler_and_lock` (third angle 0 when locked).
    """
    return quat_to_euler_and_lock(quat.from_matrix(matrix), order, lock_tol_rad)
