"""Six ways from one orientation to another, sampled side by side for the interpolation lab.

For two orientations q0, q1 (and, for squad, optionally their neighbouring keys) each scheme of
:mod:`animeditor.core.rotation.interpolation` is sampled at the same parameters t in [0, 1]:

- ``euler_lerp``: each Euler angle lerped in ``order`` (detours near gimbal lock, across the ±π wrap);
- ``matrix_lerp``: (1 − t) R0 + t R1 component-wise: not a rotation in between (it shrinks and
  shears; its determinant dips below 1);
- ``matrix_decompose_lerp``: both matrices decomposed to ``order`` Euler angles, lerped, recomposed
  (the same path as ``euler_lerp``: decomposing a matrix into angles inherits their problems);
- ``nlerp``: the slerp arc at a non-constant speed; ``slerp``: constant speed; ``squad``: Shoemake's
  spline through the neighbours (exactly slerp when there are none).

Angular speeds are per unit t (rad per unit parameter). A matrix-lerp sample is not a rotation; its
speed is that of its nearest rotation (``rotation_matrix.orthonormalize``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation import interpolation as interp
from animeditor.core.rotation.euler import matrix_from_euler, parse_euler_order, quat_from_euler
from animeditor.core.rotation.matrix import orthonormality_error, orthonormalize

SCHEMES: tuple[str, ...] = ("euler_lerp", "matrix_lerp", "matrix_decompose_lerp", "nlerp", "slerp", "squad")
SCHEME_LABELS: dict[str, str] = {
    "euler_lerp": "Euler-angle lerp",
    "matrix_lerp": "Matrix lerp (component-wise)",
    "matrix_decompose_lerp": "Matrix decompose → lerp → recompose",
    "nlerp": "nlerp",
    "slerp": "slerp",
    "squad": "squad",
}


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a, dtype=np.float64)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, slots=True)
class SchemePath:
    """One scheme sampled at ``t`` (m,).

    ``matrices`` (m, 3, 3) as the scheme produces them (matrix lerp's are not rotations);
    ``quaternions`` (m, 4) unit, their rotation (nearest rotation for matrix lerp); ``determinant``
    (m,); ``orthonormality_error`` (m,) ‖MᵀM − I‖_F; ``angular_speed`` (m − 1,) rad per unit t,
    one per interval (finite differences).
    """

    name: str
    t: np.ndarray
    matrices: np.ndarray
    quaternions: np.ndarray
    determinant: np.ndarray
    orthonormality_error: np.ndarray
    angular_speed: np.ndarray

    @property
    def label(self) -> str:
        return SCHEME_LABELS[self.name]

    @property
    def speed_spread(self) -> float:
        """(max − min) / mean of the angular speed: 0 for a constant-speed path."""
        mean = float(np.mean(self.angular_speed))
        if mean <= 0.0:
            return 0.0
        return float((np.max(self.angular_speed) - np.min(self.angular_speed)) / mean)

    @property
    def path_angle_rad(self) -> float:
        """Total angle turned along the path (the sum of the per-interval angles)."""
        return float(np.sum(self.angular_speed * np.diff(self.t)))

    def tip_traces(self, axes) -> np.ndarray:
        """Where the object's ``axes`` (k, 3) point along the path: (k, m, 3), ``M @ axis`` per sample.

        On the unit sphere for rotations; matrix lerp's tips dip inside it as the matrix shrinks.
        """
        a = np.asarray(axes, dtype=np.float64).reshape(-1, 3)
        return np.einsum("mij,kj->kmi", self.matrices, a)


@dataclass(frozen=True, slots=True)
class InterpolationComparison:
    """Every scheme between q0 and q1, in the order of SCHEMES; ``geodesic_rad`` is the shortest turn."""

    order: str
    q0: np.ndarray
    q1: np.ndarray
    geodesic_rad: float
    paths: tuple[SchemePath, ...]

    def path(self, name: str) -> SchemePath:
        for p in self.paths:
            if p.name == name:
                return p
        raise KeyError(f"no scheme {name!r}; expected one of {', '.join(SCHEMES)}")


def _path(name: str, t: np.ndarray, matrices: np.ndarray, quaternions: np.ndarray) -> SchemePath:
    return SchemePath(name, _readonly(t), _readonly(matrices), _readonly(quaternions),
                      _readonly(np.linalg.det(matrices)), _readonly(orthonormality_error(matrices)),
                      _readonly(interp.angular_speed(quaternions, t)))


def compare_interpolations(q0, q1, order: str, samples: int = 121, *, q_before=None,
                           q_after=None) -> InterpolationComparison:
    """Sample every scheme from q0 to q1 ((4,) each) at ``samples`` evenly spaced t in [0, 1].

    ``order`` is the Euler order of the two Euler-based schemes. ``q_before``/``q_after`` are the keys
    before q0 and after q1, used only by squad for its control points.
    """
    parse_euler_order(order)
    if int(samples) != samples or samples < 3:
        raise ValueError(f"samples must be an integer >= 3; got {samples!r}")
    q0 = quat.normalize(quat.as_quaternions(q0, "q0"))
    q1 = quat.normalize(quat.as_quaternions(q1, "q1"))
    if q0.shape != (4,) or q1.shape != (4,):
        raise ValueError(f"q0 and q1 must each have shape (4,); got {q0.shape} and {q1.shape}")
    t = np.linspace(0.0, 1.0, int(samples))
    r0, r1 = quat.to_matrix(q0), quat.to_matrix(q1)
    paths = []
    for name in SCHEMES:
        if name == "euler_lerp":
            q = interp.euler_lerp(q0, q1, t, order)
            m = quat.to_matrix(q)
        elif name == "matrix_lerp":
            m = interp.matrix_lerp(r0, r1, t)[0]
            q = quat.from_matrix(orthonormalize(m))
        elif name == "matrix_decompose_lerp":
            m = interp.matrix_decompose_lerp(r0, r1, t, order)
            q = quat.from_matrix(m)
        elif name == "nlerp":
            q = interp.nlerp(q0, q1, t)
            m = quat.to_matrix(q)
        elif name == "slerp":
            q = interp.slerp(q0, q1, t)
            m = quat.to_matrix(q)
        else:
            q = interp.squad_between(q0, _aligned(q1, q0), t, _aligned(q_before, q0), _aligned(q_after, q1))
            m = quat.to_matrix(q)
        paths.append(_path(name, t, m, q))
    return InterpolationComparison(order, _readonly(q0), _readonly(q1), float(quat.angle_between(q0, q1)),
                                   tuple(paths))


def _aligned(q, reference):
    """q with its sign flipped onto the hemisphere of ``reference`` (squad's slerps do not flip signs)."""
    if q is None:
        return None
    q = quat.normalize(quat.as_quaternions(q))
    return -q if float(quat.dot(q, reference)) < 0.0 else q


@dataclass(frozen=True, slots=True)
class InterpolationPreset:
    """A named pair of orientations (Euler angles in degrees, in ``order``) with optional neighbours."""

    name: str
    order: str
    start_deg: tuple[float, float, float]
    end_deg: tuple[float, float, float]
    before_deg: tuple[float, float, float] | None = None
    after_deg: tuple[float, float, float] | None = None
    description: str = ""

    def quaternions(self) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, np.ndarray | None]:
        """(q0, q1, q_before, q_after) unit quaternions; the neighbours are None when not given."""
        def q(deg):
            return None if deg is None else quat_from_euler(np.radians(deg), self.order)

        return q(self.start_deg), q(self.end_deg), q(self.before_deg), q(self.after_deg)

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        return (matrix_from_euler(np.radians(self.start_deg), self.order),
                matrix_from_euler(np.radians(self.end_deg), self.order))


PRESETS: tuple[InterpolationPreset, ...] = (
    InterpolationPreset(
        "Near gimbal lock", "XYZ", (-90.0, 20.0, 90.0), (90.0, 88.0, -90.0),
        before_deg=(-60.0, 0.0, 30.0), after_deg=(60.0, 60.0, -120.0),
        description="The end sits 2° from XYZ's lock (middle angle 90°), where X and Z turn about nearly one "
                    "axis: its X and Z angles are far from the start's though the turn between them is short, "
                    "so the Euler path swings wide and changes speed on the way."),
    InterpolationPreset(
        "Half turn", "XYZ", (0.0, 0.0, 0.0), (0.0, 170.0, 0.0),
        description="A 170° turn about Y. XYZ keeps its middle angle within ±90°, so the end reads "
                    "(180°, 10°, 180°) and the Euler lerp goes the long way round; halfway, the component-wise "
                    "matrix lerp has nearly collapsed (determinant cos²(85°)), while the quaternion schemes "
                    "stay rotations."),
    InterpolationPreset(
        "Gentle turn", "XYZ", (10.0, 20.0, 0.0), (40.0, -10.0, 30.0),
        description="Far from any lock and only ~50°: all six look alike; only the speed plot tells them apart."),
)


__all__ = ["InterpolationComparison", "InterpolationPreset", "PRESETS", "SCHEMES", "SCHEME_LABELS",
           "SchemePath", "compare_interpolations"]
