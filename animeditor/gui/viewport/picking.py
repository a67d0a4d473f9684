"""Click-to-select: which object's bounds a viewport ray hits first, and which bone's segment a
click lands near on the screen (:func:`pick_segment`).

Each candidate is an object's local axis-aligned bounding box with its (4, 4) world matrix, so the
box is oriented (and scaled) as the object is. The ray comes from ``Camera.ray_from_pixel`` in
world space; the hit distance is measured in world units along it, so the nearest object wins even
when the objects are scaled differently.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np


@dataclass(frozen=True, slots=True, eq=False)
class PickTarget:
    """``bmin``/``bmax`` (3,) local box corners; ``world_matrix`` (4, 4) object-to-world."""

    object_id: str
    bmin: np.ndarray
    bmax: np.ndarray
    world_matrix: np.ndarray


def ray_box_distance(origin: np.ndarray, direction: np.ndarray, target: PickTarget) -> float | None:
    """World distance along the unit ray (origin, direction) to the box, or None if it misses.

    The ray is taken into the box's local space (slab test there), then the local hit point goes
    back to world space to measure the distance; a ray starting inside the box hits at 0.
    """
    try:
        inverse = np.linalg.inv(target.world_matrix)
    except np.linalg.LinAlgError:
        return None  # a zero scale: the object has no extent to click
    o = inverse[:3, :3] @ origin + inverse[:3, 3]
    d = inverse[:3, :3] @ direction
    lo, hi = np.asarray(target.bmin, float), np.asarray(target.bmax, float)
    t_near, t_far = -np.inf, np.inf
    for axis in range(3):
        if abs(d[axis]) < 1e-15:
            if o[axis] < lo[axis] or o[axis] > hi[axis]:
                return None
            continue
        t1, t2 = (lo[axis] - o[axis]) / d[axis], (hi[axis] - o[axis]) / d[axis]
        t_near, t_far = max(t_near, min(t1, t2)), min(t_far, max(t1, t2))
    if t_near > t_far or t_far < 0:
        return None
    t_local = max(t_near, 0.0)
    hit_world = target.world_matrix[:3, :3] @ (o + t_local * d) + target.world_matrix[:3, 3]
    return float(np.linalg.norm(hit_world - origin))


def pick(origin: np.ndarray, direction: np.ndarray, targets: Iterable[PickTarget]) -> str | None:
    """The id of the nearest object whose box the ray hits, or None."""
    best: tuple[float, str] | None = None
    for target in targets:
        distance = ray_box_distance(origin, direction, target)
        if distance is not None and (best is None or distance < best[0]):
            best = (distance, target.object_id)
    return None if best is None else best[1]


def world_bounds(targets: Iterable[PickTarget]) -> tuple[np.ndarray, np.ndarray] | None:
    """(bmin, bmax) (3,) world-space box around every target's transformed box, or None if none."""
    corners = []
    for target in targets:
        lo, hi = np.asarray(target.bmin, float), np.asarray(target.bmax, float)
        box = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
        corners.append(box @ target.world_matrix[:3, :3].T + target.world_matrix[:3, 3])
    if not corners:
        return None
    points = np.concatenate(corners)
    return points.min(axis=0), points.max(axis=0)


def project_points(points, view_projection: np.ndarray, w_px: float, h_px: float) -> tuple[np.ndarray, np.ndarray]:
    """Widget pixels (n, 2) (from the top-left) and clip-space w (n,) of world points (n, 3)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    clip = np.c_[p, np.ones(len(p))] @ view_projection.T
    w = clip[:, 3]
    safe = np.where(np.abs(w) > 1e-12, w, 1e-12)
    ndc = clip[:, :2] / safe[:, None]
    return np.stack([(ndc[:, 0] + 1.0) / 2.0 * w_px, (1.0 - ndc[:, 1]) / 2.0 * h_px], axis=1), w


def pick_segment(x_px: float, y_px: float, heads_px: np.ndarray, tails_px: np.ndarray, depth: np.ndarray,
                 radius_px: float) -> int | None:
    """Index of the screen segment head..tail nearest (x, y) within ``radius_px`` (the nearer to the
    camera, by ``depth``, among segments equally near), or None. Segments behind the camera
    (``depth`` ≤ 0) are skipped."""
    if len(heads_px) == 0:
        return None
    p = np.array([x_px, y_px], dtype=np.float64)
    a, b = np.asarray(heads_px, float), np.asarray(tails_px, float)
    ab = b - a
    len2 = np.sum(ab * ab, axis=1)
    t = np.clip(np.divide(np.sum((p - a) * ab, axis=1), len2, out=np.zeros_like(len2), where=len2 > 0), 0.0, 1.0)
    d = np.linalg.norm(a + t[:, None] * ab - p, axis=1)
    d = np.where(np.asarray(depth) > 0, d, np.inf)
    best = int(np.lexsort((np.asarray(depth), np.round(d, 1)))[0])
    return best if d[best] <= radius_px else None
