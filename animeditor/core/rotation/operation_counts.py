"""Counting the arithmetic of rotation operations, to compare quaternions and matrices with numbers.

The core's rotation functions are vectorised numpy; to count what one rotation costs, the same
formulas are written here for single scalars and run with :class:`Counted` numbers, which tally
every multiplication, addition (subtractions count as additions), division and square root they take
part in. Tests check each scalar version against the vectorised core function it mirrors, and the
counts against the known closed forms (16 multiplies / 12 additions for a quaternion product, 27/18
for a 3×3 matrix product). Negation is free (a sign flip), as in every published count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

# A scalar is a float, a numpy float (np.float32 runs the same formulas in single precision) or a Counted.
Quat = tuple[Any, Any, Any, Any]
Vec3 = tuple[Any, Any, Any]
Mat = tuple[tuple[Any, ...], ...]


@dataclass(frozen=True, slots=True)
class OpCount:
    """How many arithmetic operations a computation took."""

    mul: int = 0
    add: int = 0
    div: int = 0
    sqrt: int = 0

    @property
    def total(self) -> int:
        return self.mul + self.add + self.div + self.sqrt

    def __str__(self) -> str:
        parts = [f"{self.mul} mul", f"{self.add} add"]
        if self.div:
            parts.append(f"{self.div} div")
        if self.sqrt:
            parts.append(f"{self.sqrt} sqrt")
        return ", ".join(parts)


class _Tally:
    __slots__ = ("mul", "add", "div", "sqrt")

    def __init__(self) -> None:
        self.mul = self.add = self.div = self.sqrt = 0


class Counted:
    """A float that counts the operations it takes part in (into a shared tally).

    An operation between a Counted and a plain number counts too (``2.0 * x`` is a multiplication);
    unary minus does not.
    """

    __slots__ = ("value", "_tally")

    def __init__(self, value: float, tally: _Tally) -> None:
        self.value = float(value)
        self._tally = tally

    def _binary(self, other: Any, kind: str, fn: Callable[[float, float], float], swap: bool = False) -> "Counted":
        other_value = other.value if isinstance(other, Counted) else float(other)
        setattr(self._tally, kind, getattr(self._tally, kind) + 1)
        a, b = (other_value, self.value) if swap else (self.value, other_value)
        return Counted(fn(a, b), self._tally)

    def __add__(self, other: Any) -> "Counted":
        return self._binary(other, "add", lambda a, b: a + b)

    def __radd__(self, other: Any) -> "Counted":
        return self._binary(other, "add", lambda a, b: a + b, swap=True)

    def __sub__(self, other: Any) -> "Counted":
        return self._binary(other, "add", lambda a, b: a - b)

    def __rsub__(self, other: Any) -> "Counted":
        return self._binary(other, "add", lambda a, b: a - b, swap=True)

    def __mul__(self, other: Any) -> "Counted":
        return self._binary(other, "mul", lambda a, b: a * b)

    def __rmul__(self, other: Any) -> "Counted":
        return self._binary(other, "mul", lambda a, b: a * b, swap=True)

    def __truediv__(self, other: Any) -> "Counted":
        return self._binary(other, "div", lambda a, b: a / b)

    def __rtruediv__(self, other: Any) -> "Counted":
        return self._binary(other, "div", lambda a, b: a / b, swap=True)

    def __neg__(self) -> "Counted":
        return Counted(-self.value, self._tally)

    def __float__(self) -> float:
        return self.value

    def __repr__(self) -> str:
        return f"Counted({self.value!r})"


def sqrt(x: Any) -> Any:
    """Square root of a float, a numpy float or a Counted (counted as one sqrt)."""
    if isinstance(x, Counted):
        x._tally.sqrt += 1
        return Counted(math.sqrt(x.value), x._tally)
    return type(x)(math.sqrt(x)) if not isinstance(x, (int, float)) else math.sqrt(x)


def _wrap(value: Any, tally: _Tally) -> Any:
    if isinstance(value, (tuple, list)):
        return tuple(_wrap(v, tally) for v in value)
    return Counted(float(value), tally)


def _unwrap(value: Any) -> Any:
    if isinstance(value, (tuple, list)):
        return tuple(_unwrap(v) for v in value)
    return value.value if isinstance(value, Counted) else float(value)


def count_operations(fn: Callable[..., Any], *args: Any) -> tuple[Any, OpCount]:
    """Run ``fn`` on ``args`` (numbers or nested tuples of numbers) made Counted; return (result, counts).

    The result has the same nesting as ``fn``'s, with plain floats.
    """
    tally = _Tally()
    result = fn(*(_wrap(a, tally) for a in args))
    return _unwrap(result), OpCount(tally.mul, tally.add, tally.div, tally.sqrt)


# ----------------------------------------------------------------------------- scalar formulas
def quat_multiply(p: Quat, q: Quat) -> Quat:
    """Hamilton product p q, term for term as ``quaternion.multiply``."""
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return (pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy + py * qw + pz * qx - px * qz,
            pw * qz + pz * qw + px * qy - py * qx)


def quat_conjugate(q: Quat) -> Quat:
    """q* = (w, −x, −y, −z): sign flips only."""
    return (q[0], -q[1], -q[2], -q[3])


def cross(a: Vec3, b: Vec3) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def quat_rotate_sandwich(q: Quat, v: Vec3) -> Vec3:
    """q p q* with p = (0, v), for unit q, as two general Hamilton products (``rotate_vectors_sandwich``)."""
    zero = v[0] * 0.0 if not isinstance(v[0], Counted) else Counted(0.0, v[0]._tally)
    out = quat_multiply(quat_multiply(q, (zero, v[0], v[1], v[2])), quat_conjugate(q))
    return (out[1], out[2], out[3])


def quat_rotate_vector(q: Quat, v: Vec3) -> Vec3:
    """v' = v + w t + u × t with t = 2 (u × v), for unit q = (w, u): the cheapest known form.

    ``quaternion.rotate_vectors`` computes the same expansion (for any norm, scaled by 2/|q|²); here
    the doubling is an addition (c + c), which gives the published 15 multiplies and 15 additions.
    """
    w, u = q[0], (q[1], q[2], q[3])
    c = cross(u, v)
    t = (c[0] + c[0], c[1] + c[1], c[2] + c[2])
    ut = cross(u, t)
    return tuple(v[i] + w * t[i] + ut[i] for i in range(3))  # type: ignore[return-value]


def matrix_multiply(a: Mat, b: Mat) -> Mat:
    """Square matrix product a @ b (any size): n³ multiplies, n²(n − 1) additions."""
    n = len(a)
    out = []
    for i in range(n):
        row = []
        for j in range(n):
            acc = a[i][0] * b[0][j]
            for k in range(1, n):
                acc = acc + a[i][k] * b[k][j]
            row.append(acc)
        out.append(tuple(row))
    return tuple(out)


def matrix_vector(m: Mat, v: tuple) -> tuple:
    """m @ v for a column vector: n² multiplies, n(n − 1) additions."""
    out = []
    for row in m:
        acc = row[0] * v[0]
        for k in range(1, len(v)):
            acc = acc + row[k] * v[k]
        out.append(acc)
    return tuple(out)


def quat_to_matrix(q: Quat) -> Mat:
    """3×3 rotation matrix of a unit quaternion (what goes to the GPU; ``quaternion.to_matrix`` for |q| = 1)."""
    w, x, y, z = q
    x2, y2, z2 = x + x, y + y, z + z
    xx, xy, xz = x * x2, x * y2, x * z2
    yy, yz, zz = y * y2, y * z2, z * z2
    wx, wy, wz = w * x2, w * y2, w * z2
    return ((1.0 - (yy + zz), xy - wz, xz + wy),
            (xy + wz, 1.0 - (xx + zz), yz - wx),
            (xz - wy, yz + wx, 1.0 - (xx + yy)))


def quat_normalize(q: Quat) -> Quat:
    """q / |q|: one square root, one division, then four multiplies by the reciprocal."""
    inv = 1.0 / sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return (q[0] * inv, q[1] * inv, q[2] * inv, q[3] * inv)


def _dot3(a: Vec3, b: Vec3) -> Any:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _unit3(a: Vec3) -> Vec3:
    inv = 1.0 / sqrt(_dot3(a, a))
    return (a[0] * inv, a[1] * inv, a[2] * inv)


def matrix_gram_schmidt(m: Mat) -> Mat:
    """Re-orthonormalise a drifted 3×3 rotation by Gram–Schmidt on its columns (c0, then c1, c2 = c0 × c1).

    The cheap everyday repair. ``rotation_matrix.orthonormalize`` finds the *nearest* rotation by an
    SVD instead, which costs far more; for a matrix that has only drifted by rounding the two agree
    to that rounding.
    """
    c0 = (m[0][0], m[1][0], m[2][0])
    c1 = (m[0][1], m[1][1], m[2][1])
    e0 = _unit3(c0)
    d = _dot3(e0, c1)
    e1 = _unit3((c1[0] - d * e0[0], c1[1] - d * e0[1], c1[2] - d * e0[2]))
    e2 = cross(e0, e1)
    return tuple((e0[i], e1[i], e2[i]) for i in range(3))


__all__ = [
    "Counted", "OpCount", "count_operations", "cross", "matrix_gram_schmidt", "matrix_multiply",
    "matrix_vector", "quat_conjugate", "quat_multiply", "quat_normalize", "quat_rotate_sandwich",
    "quat_rotate_vector", "quat_to_matrix", "sqrt",
]
