"""Inverse kinematics on world-space joint positions: analytic two-bone IK, FABRIK and bone swings.

Points are ``(3,)`` float64 world-space positions; a chain is ``(n+1, 3)`` joints, bone i runs from
joint i to joint i+1. Every solver keeps the root where it is and the bone lengths exactly (up to
rounding), and returns new arrays.

- ``two_bone_ik`` places the middle joint by the law of cosines in a bend plane chosen, in order, by
  a pole point (rotated by ``pole_angle`` about root→target, right-handed), a ``bend_direction``, the
  current bend plane (the plane containing root→target whose normal is nearest the current
  hinge axis), the current middle joint's side, and a fixed perpendicular.
  An unreachable target gives the straight chain pointing at it; a target nearer than |l1 − l2|
  gives the chain folded as far as it goes, pointing at it.
- ``fabrik`` is Aristidou & Lasenby's FABRIK (2011), started from the given (FK) points so the answer
  is deterministic and varies smoothly with the target. Per iteration: the forward pass (end on the
  target), the pole step (each inner joint rotated about the line through its neighbours, which keeps
  both its bone lengths, into the half-plane towards the pole), then the backward pass (root back in
  place) which also clamps each bone into its cone: within ``max_angles[i]`` of its parent bone's
  direction, bone 0 of its initial direction.
- ``swing_rotations`` gives, per bone, the minimal-arc quaternion (w, x, y, z) taking its old direction
  to its new one; compose it on the left of the bone's old world rotation.
"""

from __future__ import annotations

import numpy as np

_EPS = 1e-12          # relative size below which a vector counts as zero
_SIN_EPS = 1e-9       # sine of the angle below which two directions count as parallel


def _point(p, name: str) -> np.ndarray:
    p = np.array(p, dtype=np.float64)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"{name} must be a finite (3,) point, got shape {p.shape}")
    return p


def _chain(points, name: str = "points") -> np.ndarray:
    p = np.array(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 2 or not np.all(np.isfinite(p)):
        raise ValueError(f"{name} must be a finite (n+1, 3) array with n >= 1, got shape {p.shape}")
    return p


def _unit(v: np.ndarray, scale: float = 1.0) -> np.ndarray | None:
    """v / |v|, or None when |v| is negligible against ``scale``."""
    n = float(np.linalg.norm(v))
    return v / n if n > _EPS * max(scale, 1e-300) and n > 0.0 else None


def any_perpendicular(u: np.ndarray) -> np.ndarray:
    """A fixed unit vector perpendicular to the unit u: the world axis least aligned with u, made ⟂ u."""
    axis = np.zeros(3)
    axis[int(np.argmin(np.abs(u)))] = 1.0
    v = axis - np.dot(axis, u) * u
    return v / np.linalg.norm(v)


def _perpendicular_part(v, u: np.ndarray) -> np.ndarray | None:
    """Unit part of v perpendicular to the unit u, or None when v is (nearly) parallel to u or zero."""
    if v is None:
        return None
    v = np.asarray(v, dtype=np.float64)
    length = float(np.linalg.norm(v))
    if length == 0.0:
        return None
    w = v - np.dot(v, u) * u
    n = float(np.linalg.norm(w))
    return w / n if n > _SIN_EPS * length else None


def _rotate_about(v: np.ndarray, axis: np.ndarray, angle_rad: float) -> np.ndarray:
    """Rodrigues: v rotated by angle_rad about the unit axis, right-handed."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return v * c + np.cross(axis, v) * s + axis * np.dot(axis, v) * (1.0 - c)


def two_bone_ik(root, mid, end, target, *, pole=None, pole_angle: float = 0.0, bend_direction=None):
    """Analytic two-bone IK -> (new_mid, new_end); see the module docstring for the bend plane.

    root, mid, end: the current joints; target: where the end should go; pole: a world point the
    middle joint bends towards; pole_angle (radians) turns the pole's plane about root→target;
    bend_direction: a world direction the middle joint bends towards when there is no pole.
    A pole on the root→target line (or a bend_direction along it) falls back to the next rule.
    """
    root, mid, end, target = (_point(p, n) for p, n in ((root, "root"), (mid, "mid"), (end, "end"),
                                                          (target, "target")))
    l1, l2 = float(np.linalg.norm(mid - root)), float(np.linalg.norm(end - mid))
    scale = max(l1 + l2, 1e-300)
    to_target = target - root
    dist = float(np.linalg.norm(to_target))
    u = _unit(to_target, scale)
    if u is None:  # target on the root: keep pointing where the chain points now
        u = _unit(end - root, scale)
        if u is None:
            u = _unit(mid - root, scale)
        if u is None:
            u = np.array([0.0, 1.0, 0.0])
    candidates = []
    if pole is not None:
        v = _perpendicular_part(_point(pole, "pole") - root, u)
        candidates.append(None if v is None else _rotate_about(v, u, float(pole_angle)))
    if bend_direction is not None:
        candidates.append(_perpendicular_part(_point(bend_direction, "bend_direction"), u))
    hinge = np.cross(mid - root, end - mid)
    if np.linalg.norm(hinge) > _SIN_EPS * max(l1 * l2, 1e-300):  # the current chain is bent
        in_plane = np.cross(u, hinge)
        n = float(np.linalg.norm(in_plane))
        candidates.append(in_plane / n if n > _SIN_EPS * float(np.linalg.norm(hinge)) else None)
    candidates.append(_perpendicular_part(mid - root, u))
    v = next((c for c in candidates if c is not None), None)
    if v is None:
        v = any_perpendicular(u)
    if l1 == 0.0 or l2 == 0.0:  # a single bone in effect: point it at the target
        new_mid = root + l1 * u
        return new_mid, new_mid + l2 * u
    reach = min(max(dist, abs(l1 - l2)), l1 + l2)
    if reach == l1 + l2:  # straight
        cos_a, sin_a = 1.0, 0.0
    elif reach == 0.0:  # l1 == l2 folded onto the root: the middle joint straight out along v
        cos_a, sin_a = 0.0, 1.0
    elif reach == abs(l1 - l2):  # folded as far as it goes
        cos_a, sin_a = float(np.sign(l1 - l2)), 0.0
    else:  # the angle at the root; its sine from the triangle's area (Kahan's stable Heron formula)
        a, b, c = sorted((l1, l2, reach), reverse=True)
        area = 0.25 * np.sqrt(max(0.0, (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c))))
        cos_a = min(1.0, max(-1.0, (l1 * l1 + reach * reach - l2 * l2) / (2.0 * l1 * reach)))
        sin_a = min(1.0, 2.0 * area / (reach * l1))
    new_mid = root + l1 * (cos_a * u + sin_a * v)
    goal = target if dist == reach else root + reach * u
    to_goal = _unit(goal - new_mid, scale)
    new_end = new_mid + l2 * (to_goal if to_goal is not None else u)
    return new_mid, new_end


def _clamp_cone(d: np.ndarray, axis: np.ndarray, max_angle: float) -> np.ndarray:
    """The unit direction d moved into the cone of half-angle max_angle about the unit axis."""
    if np.arctan2(np.linalg.norm(np.cross(d, axis)), np.dot(d, axis)) <= max_angle:
        return d
    side = _perpendicular_part(d, axis)
    if side is None:  # d opposite the axis: leave the cone on a fixed side
        side = any_perpendicular(axis)
    return np.cos(max_angle) * axis + np.sin(max_angle) * side


def _pole_step(p: np.ndarray, pole: np.ndarray, scale: float) -> None:
    """Turn each inner joint about the line through its neighbours into the half-plane of the pole."""
    for j in range(1, len(p) - 1):
        a = _unit(p[j + 1] - p[j - 1], scale)
        if a is None:
            continue
        centre = p[j - 1] + np.dot(p[j] - p[j - 1], a) * a
        radius = float(np.linalg.norm(p[j] - centre))
        side = _perpendicular_part(pole - p[j - 1], a)
        if side is not None and radius > 0.0:
            p[j] = centre + radius * side


def fabrik(points, target, *, iterations: int = 32, tolerance: float = 1e-9, pole=None,
           max_angles=None) -> np.ndarray:
    """FABRIK for the (n+1, 3) chain ``points`` (root fixed) -> new (n+1, 3) points.

    Runs at least one iteration (so a pole is applied), then stops after ``iterations`` or once the
    end is within ``tolerance`` (world units) of the target. Without limits an unreachable target gives the straight chain pointing at it
    directly; with ``max_angles`` (n,) radians (None entries or inf = unlimited) it iterates, so the
    chain reaches towards the target as far as the cones let it.
    """
    p = _chain(points)
    target = _point(target, "target")
    pole = None if pole is None else _point(pole, "pole")
    n = len(p) - 1
    limits = None
    if max_angles is not None:
        limits = np.array([np.inf if a is None else a for a in max_angles], dtype=np.float64)
        if limits.shape != (n,) or np.any(np.isnan(limits)) or np.any(limits < 0.0):
            raise ValueError(f"max_angles must be (n,) = ({n},) non-negative angles, got {max_angles!r}")
    old_dirs = np.diff(p, axis=0)
    lengths = np.linalg.norm(old_dirs, axis=1)
    total = float(lengths.sum())
    scale = max(total, 1e-300)
    for i in range(n):  # a fallback direction per bone: its own, else the one before, else +Y
        d = _unit(old_dirs[i], scale)
        old_dirs[i] = d if d is not None else (old_dirs[i - 1] if i else np.array([0.0, 1.0, 0.0]))
    root = p[0].copy()
    if limits is None and float(np.linalg.norm(target - root)) >= total:
        u = _unit(target - root, scale)
        u = u if u is not None else old_dirs[0]
        return root + np.concatenate([[0.0], np.cumsum(lengths)])[:, None] * u
    for _ in range(max(0, int(iterations))):
        p[-1] = target  # forward reaching: the end on the target, back towards the root
        for i in range(n - 1, -1, -1):
            d = _unit(p[i] - p[i + 1], scale)
            p[i] = p[i + 1] + lengths[i] * (d if d is not None else -old_dirs[i])
        if pole is not None:
            _pole_step(p, pole, scale)
        p[0] = root  # backward reaching: the root back in place, out towards the end
        parent = old_dirs[0]
        for i in range(n):
            d = _unit(p[i + 1] - p[i], scale)
            d = d if d is not None else parent
            if limits is not None and np.isfinite(limits[i]):
                d = _clamp_cone(d, parent, float(limits[i]))
            p[i + 1] = p[i] + lengths[i] * d
            parent = d
        if float(np.linalg.norm(p[-1] - target)) <= tolerance:
            break
    return p


def swing_rotations(old_points, new_points) -> np.ndarray:
    """Per bone, the minimal-arc unit quaternion (w, x, y, z) taking its old direction to its new one.

    old_points, new_points: (n+1, 3) -> (n, 4). A zero-length bone (old or new) gets the identity;
    opposite directions get the half turn about ``any_perpendicular(old direction)``.
    """
    old, new = _chain(old_points, "old_points"), _chain(new_points, "new_points")
    if old.shape != new.shape:
        raise ValueError(f"old_points {old.shape} and new_points {new.shape} differ in shape")
    out = np.zeros((len(old) - 1, 4))
    out[:, 0] = 1.0
    for i, (a, b) in enumerate(zip(np.diff(old, axis=0), np.diff(new, axis=0))):
        a, b = _unit(a, 0.0), _unit(b, 0.0)
        if a is None or b is None:
            continue
        half = a + b
        if np.linalg.norm(half) < 1e-9:  # opposite: the rotation axis is undefined, take a fixed one
            out[i] = (0.0, *any_perpendicular(a))
        else:
            half /= np.linalg.norm(half)  # q = (cos θ/2, n sin θ/2) = (a·h, a × h), h the half-way unit
            out[i] = (np.dot(a, half), *np.cross(a, half))
            out[i] /= np.linalg.norm(out[i])
    return out
