"""Automatic skin weights from bone segments: inverse-distance falloff, strongest influences kept.

Each vertex's raw weight for bone b is ``1 / max(d_b, eps)**falloff`` where d_b is the distance from
the vertex to the bone's segment head..tail (scene units) and eps = 1e-6 × the bones' extent, so a
vertex on a bone is bound to it and never divides by zero. The ``max_influences`` largest are kept,
heaviest first, and each row is normalised to sum 1. A vertex equidistant from two bones (the ring
around the joint of a straight limb) is shared 50/50, as Blender's envelope and heat weights do.
Not heat diffusion: a vertex may be bound to a bone it cannot "see" through the mesh.
"""

from __future__ import annotations

import numpy as np

_CHUNK = 1 << 20      # vertex x bone distances computed at a time (8 MiB of float64)


def segment_distances(points, heads, tails) -> np.ndarray:
    """Distances from each point to each segment head..tail; (n, 3), (b, 3), (b, 3) -> (n, b).

    A zero-length bone is its head point.
    """
    p = np.asarray(points, dtype=np.float64)
    h = np.asarray(heads, dtype=np.float64)
    axis = np.asarray(tails, dtype=np.float64) - h
    length2 = np.sum(axis * axis, axis=1)
    inv = np.divide(1.0, length2, out=np.zeros_like(length2), where=length2 > 0.0)
    rel = p[:, None, :] - h[None, :, :]                                   # (n, b, 3)
    t = np.clip(np.einsum("nbc,bc->nb", rel, axis) * inv, 0.0, 1.0)
    rel -= t[:, :, None] * axis[None, :, :]
    return np.sqrt(np.einsum("nbc,nbc->nb", rel, rel))


def automatic_weights(positions, heads, tails, *, falloff: float = 2.0,
                      max_influences: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """(vertex_joints (n, max_influences) int64, vertex_weights (n, max_influences)) for bones head..tail.

    positions (n, 3) and heads/tails (b, 3) in the same space (the mesh's rest space); joint j is bone j.
    falloff p > 0: weight ∝ 1 / d**p (larger is a sharper transition between bones). With fewer bones
    than max_influences the remaining columns are joint 0 at weight 0. Rows are sorted heaviest first.
    """
    p = np.asarray(positions, dtype=np.float64)
    h = np.asarray(heads, dtype=np.float64)
    t = np.asarray(tails, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"positions must have shape (n, 3); got {p.shape}")
    if h.ndim != 2 or h.shape[1] != 3 or h.shape != t.shape or len(h) == 0:
        raise ValueError(f"heads and tails must both have shape (b, 3), b >= 1; got {h.shape} and {t.shape}")
    if not (isinstance(falloff, (int, float)) and not isinstance(falloff, bool) and 0.0 < falloff < np.inf):
        raise ValueError(f"falloff must be a positive finite number; got {falloff!r}")
    if isinstance(max_influences, bool) or not isinstance(max_influences, (int, np.integer)) or max_influences < 1:
        raise ValueError(f"max_influences must be a positive integer; got {max_influences!r}")
    n, b = len(p), len(h)
    k = min(int(max_influences), b)
    extent = float(np.ptp(np.concatenate([h, t]), axis=0).max()) if b else 0.0
    eps = 1e-6 * (extent if extent > 0.0 else 1.0)
    joints = np.zeros((n, int(max_influences)), dtype=np.int64)
    weights = np.zeros((n, int(max_influences)))
    step = max(1, _CHUNK // b)
    for start in range(0, n, step):
        stop = min(start + step, n)
        d = np.maximum(segment_distances(p[start:stop], h, t), eps)
        # Work with d / d_min so the powers stay in range whatever the units: the nearest bone gets 1.
        raw = (d.min(axis=1, keepdims=True) / d) ** falloff
        if k < b:
            top = np.argpartition(-raw, k - 1, axis=1)[:, :k]
        else:
            top = np.broadcast_to(np.arange(b), (stop - start, b))
        w = np.take_along_axis(raw, top, axis=1)
        order = np.argsort(-w, axis=1, kind="stable")
        top, w = np.take_along_axis(top, order, axis=1), np.take_along_axis(w, order, axis=1)
        joints[start:stop, :k] = top
        weights[start:stop, :k] = w / w.sum(axis=1, keepdims=True)
    return joints, weights
