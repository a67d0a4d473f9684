"""Follow-path binding: an object placed on a path object by its animatable ``path_progress``.

An object with ``data["follow_path"] = {"path": "<path object id>", ...}`` (see :class:`FollowPath`)
is moved by the pose modifier :func:`apply_follow_paths` to the point of the path at its
``path_progress`` ∈ [0, 1] (clamped; wrapped for closed paths), in world space (the path object's
evaluated world transform applies), replacing its own location. With ``orient_to_path`` its rotation
is replaced too: the object's ``forward_axis`` points along the path tangent and its ``up_axis``
along a stable up vector, then the object rolls about the tangent by the bank angle.

Up vector (``up_mode``):
- ``"world"`` (default): world +Y made perpendicular to the tangent. It is undefined where the
  tangent is vertical; within 5° of vertical the reference turns smoothly into the minimum-twist
  normal, so a path through the vertical turns the object over there instead of flipping it
  between two frames.
- ``"minimum_twist"``: a rotation-minimising frame (parallel transport, by the double reflection of
  Wang, Jüttler, Zheng & Liu 2008) started from the path object's local +Y at the start of the
  path; on a closed path the twist left over after one loop is spread evenly over its length so the
  frame joins up at the seam. It never flips, even through the vertical (loops, corkscrews).
Neither flips along a helix.

Banking: roll angle = ``bank`` + ``bank_per_curvature`` × κ, radians, about the direction of travel,
positive rolling the up axis towards the object's right (forward × up), where κ is the curvature
(1 / length units) of the path in world space towards the right: an airplane with
``bank_per_curvature > 0`` leans into its turns.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.euler import quat_to_euler
from animeditor.core.properties import property_spec
from animeditor.core.scene_object import local_transform
from animeditor.core.paths.spline_path import SplinePath, path_from_object

PATH_PROGRESS = property_spec("path_progress")  # registered with the other properties

AXES: dict[str, tuple[float, float, float]] = {
    "x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0),
    "-x": (-1.0, 0.0, 0.0), "-y": (0.0, -1.0, 0.0), "-z": (0.0, 0.0, -1.0),
}
UP_MODES: tuple[str, ...] = ("world", "minimum_twist")
_WORLD_UP = np.array([0.0, 1.0, 0.0])
_VERTICAL_BLEND = math.sin(math.radians(5.0))


@dataclass(frozen=True, slots=True)
class FollowPath:
    """The settings of ``data["follow_path"]``; see the module docstring for their meaning."""

    path: str
    constant_speed: bool = True
    orient_to_path: bool = True
    forward_axis: str = "-z"
    up_axis: str = "y"
    bank: float = 0.0                 # radians
    bank_per_curvature: float = 0.0   # radians per unit of curvature (1 / length)
    up_mode: str = "world"

    def __post_init__(self) -> None:
        if not isinstance(self.path, str) or not self.path:
            raise ValueError(f"'path' must be the id of a path object; got {self.path!r}")
        for name in ("constant_speed", "orient_to_path"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name!r} must be true or false; got {getattr(self, name)!r}")
        for name in ("forward_axis", "up_axis"):
            if not isinstance(getattr(self, name), str) or getattr(self, name) not in AXES:
                raise ValueError(f"{name!r} must be one of {', '.join(AXES)}; got {getattr(self, name)!r}")
        if self.forward_axis.strip("-") == self.up_axis.strip("-"):
            raise ValueError(f"'up_axis' must be perpendicular to 'forward_axis'; got {self.up_axis!r} "
                             f"and {self.forward_axis!r}")
        for name in ("bank", "bank_per_curvature"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"{name!r} must be a finite number (radians); got {value!r}")
            object.__setattr__(self, name, float(value))
        if not isinstance(self.up_mode, str) or self.up_mode not in UP_MODES:
            raise ValueError(f"'up_mode' must be one of {', '.join(UP_MODES)}; got {self.up_mode!r}")

    @staticmethod
    def from_data(spec: Any) -> "FollowPath":
        """Parse ``data["follow_path"]`` (ValueError saying which setting is wrong)."""
        if not isinstance(spec, Mapping):
            raise ValueError(f"expected a mapping {{'path': <path object id>, ...}}; got {spec!r}")
        allowed = FollowPath.__dataclass_fields__
        unknown = [k for k in spec if k not in allowed]
        if unknown:
            raise ValueError(f"unknown setting {unknown[0]!r}; expected some of {', '.join(allowed)}")
        if "path" not in spec:
            raise ValueError("missing 'path' (the id of the path object to follow)")
        return FollowPath(**dict(spec))


# ---------------------------------------------------------------------- frames along a path
@dataclass(frozen=True, slots=True, eq=False)
class _TwistTable:
    """Rotation-minimising normals at the arc-length table's breakpoints, in the path's local space."""

    u: np.ndarray        # (K,)
    points: np.ndarray   # (K, 3)
    tangents: np.ndarray  # (K, 3)
    normals: np.ndarray  # (K, 3) transported, without the closing correction
    twist: np.ndarray    # (K,) closing correction (radians about the tangent), 0 for open paths


def _reflect_step(r, x0, t0, x1, t1):
    """Double reflection: transport normals r from (x0, t0) to (x1, t1); all (..., 3)."""
    v1 = x1 - x0
    c1 = np.sum(v1 * v1, axis=-1, keepdims=True)
    f1 = np.divide(2.0, c1, out=np.zeros_like(c1), where=c1 > 0.0)
    r_l = r - f1 * np.sum(v1 * r, axis=-1, keepdims=True) * v1
    t_l = t0 - f1 * np.sum(v1 * t0, axis=-1, keepdims=True) * v1
    v2 = t1 - t_l
    c2 = np.sum(v2 * v2, axis=-1, keepdims=True)
    f2 = np.divide(2.0, c2, out=np.zeros_like(c2), where=c2 > 1e-30)
    out = r_l - f2 * np.sum(v2 * r_l, axis=-1, keepdims=True) * v2
    return _perpendicular_unit(out, t1)


def _cross(a, b):
    """a × b for (..., 3) arrays (np.cross costs more than the arithmetic for a few vectors)."""
    a1, a2, a3 = a[..., 0], a[..., 1], a[..., 2]
    b1, b2, b3 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1], axis=-1)


def _perpendicular_unit(v, t):
    """v made perpendicular to the unit vectors t and normalised; (..., 3). Zero where v ∥ t."""
    v = v - np.sum(v * t, axis=-1, keepdims=True) * t
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, n, out=np.zeros_like(v), where=n > 1e-12)


def _any_perpendicular(t):
    """A unit vector perpendicular to the unit vector t (3,)."""
    for axis in (np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])):
        v = _perpendicular_unit(axis, t)
        if np.linalg.norm(v) > 0.5:
            return v
    raise AssertionError("unreachable: some axis is not parallel to a unit vector")


@functools.lru_cache(maxsize=256)
def _twist_table(path: SplinePath) -> _TwistTable:
    table = path.arc_length_table()
    u = table.u
    x, t = path.point(u), path.tangent(u)
    r = np.empty_like(x)
    r[0] = _any_perpendicular(t[0])
    for i in range(len(u) - 1):  # sequential by nature: each frame is transported from the last
        r[i + 1] = _reflect_step(r[i], x[i], t[i], x[i + 1], t[i + 1])
        if not np.any(r[i + 1]):
            r[i + 1] = _any_perpendicular(t[i + 1])
    twist = np.zeros(len(u))
    if path.closed:
        # Transport the last frame across the seam onto the first tangent; what is left over is the
        # loop's holonomy, taken out linearly in arc length.
        back = _reflect_step(r[-1], x[-1], t[-1], x[0], t[0])
        leftover = math.atan2(float(np.dot(_cross(r[0], back), t[0])), float(np.dot(r[0], back)))
        twist = -leftover * table.distance / table.total
    for a in (u, x, t, r, twist):
        a.setflags(write=False)
    return _TwistTable(u, x, t, r, twist)


def _rotate_about(v, axis, angle):
    """Rotate vectors v ⊥ unit axis by angle (radians); (..., 3), (..., 3), (...) -> (..., 3)."""
    angle = np.asarray(angle)[..., None]
    return v * np.cos(angle) + _cross(axis, v) * np.sin(angle)


def minimum_twist_normals(path: SplinePath, u) -> np.ndarray:
    """Rotation-minimising unit normals (..., 3) of ``path`` at parameters ``u`` (...), in its local space."""
    table = _twist_table(path)
    u = np.asarray(u, dtype=np.float64)
    u = np.mod(u, 1.0) if path.closed else np.clip(u, 0.0, 1.0)
    k = np.clip(np.searchsorted(table.u, u, side="right") - 1, 0, len(table.u) - 2)
    x, t = path.point(u), path.tangent(u)
    r = _reflect_step(table.normals[k], table.points[k], table.tangents[k], x, t)
    span = table.u[k + 1] - table.u[k]
    w = (u - table.u[k]) / span
    return _rotate_about(r, t, table.twist[k] + w * (table.twist[k + 1] - table.twist[k]))


def path_frames(path: SplinePath, path_world, u, up_mode: str = "world") -> tuple[np.ndarray, np.ndarray]:
    """World-space unit tangents and up vectors ((..., 3), (..., 3), perpendicular) at parameters ``u``.

    ``path_world`` (4, 4) is the path object's world matrix; ``up_mode`` as in the module docstring.
    """
    if up_mode not in UP_MODES:
        raise ValueError(f"up_mode must be one of {', '.join(UP_MODES)}; got {up_mode!r}")
    linear = np.asarray(path_world, dtype=np.float64)[:3, :3]
    # A maps the direction of P' to the direction of A P', and path.tangent is defined where P' = 0.
    tangent = path.tangent(u) @ linear.T
    tangent = tangent / np.linalg.norm(tangent, axis=-1, keepdims=True)
    if up_mode == "minimum_twist":
        return tangent, _perpendicular_unit(minimum_twist_normals(path, u) @ linear.T, tangent)
    world = _WORLD_UP - np.sum(_WORLD_UP * tangent, axis=-1, keepdims=True) * tangent
    sin = np.linalg.norm(world, axis=-1)
    x = np.clip(sin / _VERTICAL_BLEND, 0.0, 1.0)
    if np.all(x == 1.0):  # nowhere near the vertical: the world up alone
        return tangent, world / sin[..., None]
    twist = _perpendicular_unit(minimum_twist_normals(path, u) @ linear.T, tangent)
    world = np.divide(world, sin[..., None], out=np.array(twist), where=sin[..., None] > 0.0)
    # Near the vertical, turn about the tangent from the world up towards the minimum-twist normal.
    angle = np.arctan2(np.sum(_cross(twist, world) * tangent, axis=-1), np.sum(twist * world, axis=-1))
    w = x * x * (3.0 - 2.0 * x)  # smoothstep: flat at the vertical, where the world up spins fastest
    up = np.where((w < 1.0)[..., None], _rotate_about(twist, tangent, w * angle), world)
    return tangent, up


def place_on_path(path: SplinePath, path_world, progress, binding: FollowPath) -> tuple[np.ndarray, np.ndarray]:
    """World positions (..., 3) and orientations (..., 4) (w, x, y, z) at ``progress`` (...).

    The orientation maps the binding's forward axis onto the path tangent and its up axis onto the
    up vector, rolled by the bank angle (it is computed even when ``orient_to_path`` is off).
    """
    m = np.asarray(path_world, dtype=np.float64)
    u = path.u_at_progress(progress, binding.constant_speed)
    position = path.point(u) @ m[:3, :3].T + m[:3, 3]
    tangent, up = path_frames(path, m, u, binding.up_mode)
    right = _cross(tangent, up)
    roll = np.full(np.shape(u), binding.bank)
    if binding.bank_per_curvature != 0.0:
        d1 = path.derivative(u) @ m[:3, :3].T
        d2 = path.second_derivative(u) @ m[:3, :3].T
        speed2 = np.sum(d1 * d1, axis=-1)
        bend = d2 - np.sum(d2 * tangent, axis=-1, keepdims=True) * tangent  # dT/ds · |P'|²
        lateral = np.divide(np.sum(bend * right, axis=-1), speed2, out=np.zeros_like(speed2), where=speed2 > 0.0)
        roll = roll + binding.bank_per_curvature * lateral
    f = np.array(AXES[binding.forward_axis])
    g = np.array(AXES[binding.up_axis])
    local = np.stack([f, g, _cross(f, g)], axis=-1)        # columns: forward, up, right (object space)
    world = np.stack([tangent, up, right], axis=-1)          # the same axes in world space
    q = quat.from_matrix(world @ local.T)
    if np.any(roll != 0.0):
        q = quat.multiply(quat.from_axis_angle(tangent, roll), q)
    return position, q


# ---------------------------------------------------------------------- the pose modifier
def world_matrix_from_values(document, values: Mapping[str, Mapping[str, np.ndarray]], object_id: str) -> np.ndarray:
    """World matrix (4, 4) of ``object_id`` assembled from evaluated ``values`` and its parents'."""
    matrix = np.eye(4)
    seen: set[str] = set()
    oid: str | None = object_id
    while oid is not None and oid in document.objects and oid not in seen:  # a parent cycle ends the chain
        seen.add(oid)
        obj = document.objects[oid]
        matrix = local_transform(obj, values[oid])[1] @ matrix
        oid = obj.parent
    return matrix


def _ancestors(document, object_id: str) -> list[str]:
    out, seen, oid = [], set(), object_id
    while oid is not None and oid in document.objects and oid not in seen:
        seen.add(oid)
        out.append(oid)
        oid = document.objects[oid].parent
    return out


def _binding_of(document, object_id: str) -> tuple[FollowPath, SplinePath]:
    """The binding and path of a following object (ValueError saying what is wrong)."""
    obj = document.objects[object_id]
    binding = FollowPath.from_data(obj.data["follow_path"])
    target = document.objects.get(binding.path)
    if target is None:
        raise ValueError(f"'path' names no object: {binding.path!r}")
    if binding.path in _ancestors(document, object_id):
        raise ValueError(f"'path' {binding.path!r} is the object itself or one of its parents")
    if object_id in _ancestors(document, binding.path):
        raise ValueError(f"'path' {binding.path!r} is a child of the object, which would move its own path")
    return binding, path_from_object(target)


def apply_follow_paths(document, time_s: float, values: dict[str, dict[str, np.ndarray]]) -> None:
    """Place every object that has ``data["follow_path"]`` on its path (a pose modifier, one of
    ``core.pose_modifiers.BUILTIN_POSE_MODIFIERS``).

    Paths and parents that follow paths themselves are placed first. Invalid bindings are skipped
    here (evaluation never fails on them); :func:`follow_path_problems` reports them.
    """
    bindings = {}
    for oid, obj in document.objects.items():
        if "follow_path" in obj.data and oid in values:
            try:
                bindings[oid] = _binding_of(document, oid)
            except ValueError:
                continue
    done: set[str] = set()

    def place(oid: str) -> None:
        done.add(oid)  # before the dependencies: a cycle then uses the values as they stand
        binding, path = bindings[oid]
        for dep in _ancestors(document, binding.path) + _ancestors(document, oid)[1:]:
            if dep in bindings and dep not in done:
                place(dep)
        _place_object(document, values, oid, binding, path)

    for oid in bindings:
        if oid not in done:
            place(oid)


def _place_object(document, values, oid: str, binding: FollowPath, path: SplinePath) -> None:
    from animeditor.core.rotation.matrix import decompose_trs

    obj = document.objects[oid]
    v = values[oid]
    path_world = world_matrix_from_values(document, values, binding.path)
    position, q = place_on_path(path, path_world, float(v["path_progress"][0]), binding)
    if obj.parent is not None and obj.parent in document.objects:
        parent = world_matrix_from_values(document, values, obj.parent)
        try:
            position = np.linalg.solve(parent, np.append(position, 1.0))[:3]
            # The parent's rotation (its scale divided out); exact for uniformly scaled parents.
            q = quat.multiply(quat.conjugate(decompose_trs(parent)[1]), q)
        except (np.linalg.LinAlgError, ValueError):
            return  # a parent scaled to zero has no inverse: nothing to place in its space
    v["location"][:] = position
    if binding.orient_to_path:
        if obj.rotation_mode == "quaternion":
            v["rotation_quaternion"][:] = q
        else:
            v["rotation_euler"][:] = quat_to_euler(q, obj.rotation_mode)


def follow_path_problems(document) -> list[tuple[str, str, str]]:
    """Invalid follow-path bindings as ``(json_path, expected, found)``, like ``Document.problems``."""
    out = []
    broken_paths = set()
    for oid, obj in document.objects.items():  # each path object's own data, at its own JSON path
        if obj.kind == "path":
            try:
                path_from_object(obj)
            except ValueError as exc:
                broken_paths.add(oid)
                out.append((f"objects.{oid}.data.path", "a valid path", str(exc)))
    for oid, obj in document.objects.items():
        if "follow_path" not in obj.data:
            continue
        try:
            binding, _ = _binding_of(document, oid)
        except ValueError as exc:
            target = obj.data["follow_path"].get("path") if isinstance(obj.data["follow_path"], Mapping) else None
            if isinstance(target, str) and target in broken_paths:
                exc = ValueError(f"'path' {target!r} is not a valid path (see objects.{target}.data.path)")
            out.append((f"objects.{oid}.data.follow_path", "a valid follow-path binding", str(exc)))
    return out


__all__ = ["AXES", "PATH_PROGRESS", "UP_MODES", "FollowPath", "apply_follow_paths", "follow_path_problems",
           "minimum_twist_normals", "path_frames", "place_on_path", "world_matrix_from_values"]
