"""Skinning: move mesh vertices with the joints of a skeleton, by linear blending or dual quaternions.

``skin_vertices`` takes joint matrices that are already ``bone_world @ inverse_bind`` (scene space)
and per-vertex (n, k) joint indices and weights, as glTF stores them.

- ``"linear"``: linear blend skinning as glTF and three.js define it, ``v' = (Σ w_i M_i) v``. Normals
  go through the inverse-transpose of the blended 3×3 (computed as its cofactor matrix times the sign
  of its determinant, then renormalised). three.js uses the blended 3×3 itself; both agree wherever the
  blend is a rotation times a uniform scale, and the inverse-transpose stays right under non-uniform scale.
- ``"dual_quaternion"``: Kavan et al. 2007. Each joint's dual quaternion is sign-aligned with the one of
  the vertex's heaviest influence (the pivot), the weighted sum is normalised and applied. Joint matrices
  with scale or shear are split (``split_rigid``) as Blender's "Preserve Volume" does: M = Rigid · Scale,
  the per-vertex linear blend of the Scale parts (divided by the weight sum, rigid joints counting as the
  identity) is applied first, then the dual quaternion blend of the Rigid parts.

Weights are used as given (call ``normalize_weights`` first); a vertex whose weights are all zero goes to
the origin under linear blending (the formula) and stays where it is under dual quaternions. All
arithmetic is float64, in blocks of vertices laid out component-major so the temporaries stay in cache
and no (n, k, 4, 4) array is ever made.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.skeleton import dual_quaternion as dq

METHODS = ("linear", "dual_quaternion")
_BLOCK = 4096        # vertices per block: 12 rows x 4096 float64 = 384 KiB, an L2's worth with the temporaries
_RIGID_TOL = 1e-9    # |AᵀA − I| below this (and det > 0) is a rigid joint


def _cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product of (3, m) component-major arrays."""
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _blend(table: np.ndarray, joints: np.ndarray, weights: np.ndarray, acc: np.ndarray, tmp: np.ndarray) -> None:
    """acc (c, m) = Σ_i table[:, joints[i]] * weights[i]; table (c, j), joints/weights (k, m)."""
    np.take(table, joints[0], axis=1, out=acc, mode="clip")
    acc *= weights[0]
    for i in range(1, len(joints)):
        np.take(table, joints[i], axis=1, out=tmp, mode="clip")
        tmp *= weights[i]
        acc += tmp


def _apply_affine(a: np.ndarray, p: np.ndarray, n: np.ndarray | None) -> tuple[np.ndarray, np.ndarray | None]:
    """Apply blended 3×4 matrices a (12, m) to points p (3, m); normals by the cofactor (inverse-transpose)."""
    a = a.reshape(3, 4, -1)
    out = a[:, 0] * p[0]
    out += a[:, 1] * p[1]
    out += a[:, 2] * p[2]
    out += a[:, 3]
    if n is None:
        return out, None
    c0, c1, c2 = a[:, 0], a[:, 1], a[:, 2]          # columns of the 3×3 block
    x12, x20, x01 = _cross_rows(c1, c2), _cross_rows(c2, c0), _cross_rows(c0, c1)
    sign = np.where(np.einsum("im,im->m", c0, x12) < 0.0, -1.0, 1.0)
    nn = x12 * (n[0] * sign)
    nn += x20 * (n[1] * sign)
    nn += x01 * (n[2] * sign)
    return out, _unit_rows(nn)


def _unit_rows(v: np.ndarray) -> np.ndarray:
    length = np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    np.divide(1.0, length, out=length, where=length > 0.0)
    return v * length


def _check(positions, joint_matrices, vertex_joints, vertex_weights, normals):
    p = np.asarray(positions, dtype=np.float64)
    m = np.asarray(joint_matrices, dtype=np.float64)
    j = np.asarray(vertex_joints)
    w = np.asarray(vertex_weights, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"positions must have shape (n, 3); got {p.shape}")
    if m.ndim != 3 or m.shape[1:] != (4, 4) or len(m) == 0:
        raise ValueError(f"joint_matrices must have shape (j, 4, 4) with j >= 1; got {m.shape}")
    if j.shape != w.shape or j.ndim != 2 or len(j) != len(p) or j.shape[1] == 0:
        raise ValueError(f"vertex_joints {j.shape} and vertex_weights {w.shape} must both be (n, k), k >= 1, n = {len(p)}")
    if not np.issubdtype(j.dtype, np.integer):
        raise ValueError(f"vertex_joints must be integers; got {j.dtype}")
    if j.size and (j.min() < 0 or j.max() >= len(m)):
        raise ValueError(f"vertex_joints must index the {len(m)} joint matrices; found {j.min()}..{j.max()}")
    if normals is not None:
        normals = np.asarray(normals, dtype=np.float64)
        if normals.shape != p.shape:
            raise ValueError(f"normals must have the shape of positions {p.shape}; got {normals.shape}")
    return p, m, j, w, normals


def split_rigid(joint_matrices, scale_pivots=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split affine joint matrices M = Rigid @ Scale; (j, 4, 4) -> (rigid (j, 4, 4), scale (j, 4, 4), scaled (j,) bool).

    The rotation is the polar factor of M's 3×3 block A (nearest rotation, from the SVD; a mirroring A
    keeps its reflection in Scale). Scale = [S | c − S c] is A's remaining scale/shear S = Rᵀ A taken
    about the pivot c (``scale_pivots`` (j, 3); the mesh origin when None: pass the rest heads,
    ``inv(IBM)[:, :3, 3]``, to scale about each bone as Blender does). Rigid joints (|AᵀA − I| <= 1e-9,
    det > 0) are returned unchanged with Scale = identity and scaled False.
    """
    m = np.asarray(joint_matrices, dtype=np.float64)
    a, t = m[:, :3, :3], m[:, :3, 3]
    pivots = np.zeros((len(m), 3)) if scale_pivots is None else np.asarray(scale_pivots, dtype=np.float64)
    if pivots.shape != (len(m), 3):
        raise ValueError(f"scale_pivots must have shape ({len(m)}, 3); got {pivots.shape}")
    gram = np.swapaxes(a, 1, 2) @ a
    scaled = (np.abs(gram - np.eye(3)).max(axis=(1, 2)) > _RIGID_TOL) | (np.linalg.det(a) <= 0.0)
    rigid = np.array(m)
    rigid[:, 3] = (0.0, 0.0, 0.0, 1.0)
    scale = np.tile(np.eye(4), (len(m), 1, 1))
    if scaled.any():
        u, _, vt = np.linalg.svd(a[scaled])
        flip = np.linalg.det(u @ vt) < 0.0
        u[flip, :, 2] *= -1.0
        r = u @ vt
        s = np.swapaxes(r, 1, 2) @ a[scaled]
        c = pivots[scaled]
        rigid[scaled, :3, :3] = r
        rigid[scaled, :3, 3] = t[scaled] + np.einsum("jab,jb->ja", a[scaled] - r, c)
        scale[scaled, :3, :3] = s
        scale[scaled, :3, 3] = c - np.einsum("jab,jb->ja", s, c)
    return rigid, scale, scaled


def skin_vertices(positions, joint_matrices, vertex_joints, vertex_weights, *, method: str = "linear",
                  normals=None, scale_pivots=None) -> tuple[np.ndarray, np.ndarray | None]:
    """Skinned (positions (n, 3), normals (n, 3) or None) of rest ``positions`` (n, 3).

    joint_matrices (j, 4, 4): bone_world @ inverse_bind per joint; vertex_joints (n, k) ints into them;
    vertex_weights (n, k); method "linear" or "dual_quaternion" (see the module docstring);
    scale_pivots: see ``split_rigid`` (dual quaternion only).
    """
    if method not in METHODS:
        raise ValueError(f"unknown skinning method {method!r}; expected one of {', '.join(METHODS)}")
    p, m, j, w, normals = _check(positions, joint_matrices, vertex_joints, vertex_weights, normals)
    if method == "linear":
        return _skin_linear(p, m, j, w, normals)
    rigid, scale, scaled = split_rigid(m, scale_pivots)
    return skin_dual_quaternions(p, dq.from_matrices(rigid), j, w, normals=normals,
                                 scale_matrices=scale if scaled.any() else None)


def _columns(j: np.ndarray, w: np.ndarray, start: int, stop: int) -> tuple[np.ndarray, np.ndarray]:
    """One block's joints and weights, component-major (k, m) and contiguous (transposed in cache)."""
    return np.ascontiguousarray(j[start:stop].T, dtype=np.intp), np.ascontiguousarray(w[start:stop].T)


def _skin_linear(p, m, j, w, normals):
    n = len(p)
    table = np.ascontiguousarray(m[:, :3, :].reshape(-1, 12).T)      # (12, j)
    out_p = np.empty((n, 3))
    out_n = None if normals is None else np.empty((n, 3))
    block = min(_BLOCK, max(n, 1))
    acc, tmp = np.empty((12, block)), np.empty((12, block))
    for start in range(0, n, block):
        stop = min(start + block, n)
        size = stop - start
        a = acc[:, :size]
        _blend(table, *_columns(j, w, start, stop), a, tmp[:, :size])
        nb = None if normals is None else normals[start:stop].T
        pos, nor = _apply_affine(a, p[start:stop].T, nb)
        out_p[start:stop] = pos.T
        if out_n is not None:
            out_n[start:stop] = nor.T
    return out_p, out_n


def skin_dual_quaternions(positions, joint_dqs, vertex_joints, vertex_weights, *, normals=None,
                          scale_matrices=None) -> tuple[np.ndarray, np.ndarray | None]:
    """Dual quaternion skinning with per-joint dual quaternions ``joint_dqs`` (j, 8) (any sign, any norm).

    scale_matrices (j, 4, 4) or None: affine parts applied (blended linearly, divided by the weight sum)
    before the rigid blend, as ``skin_vertices`` passes them from ``split_rigid``.
    """
    table = dq.as_dual_quaternions(joint_dqs, "joint_dqs")
    if table.ndim != 2:
        raise ValueError(f"joint_dqs must have shape (j, 8); got {table.shape}")
    eye = np.tile(np.eye(4), (len(table), 1, 1))
    p, _, j, w, normals = _check(positions, eye if scale_matrices is None else scale_matrices,
                                 vertex_joints, vertex_weights, normals)
    n, k, count = len(p), j.shape[1], len(table)
    # Sign of each joint relative to each possible pivot: q and −q are one rotation, the blend must not mix them.
    real = table[:, :4]
    signs = np.where(real @ real.T < 0.0, -1.0, 1.0).ravel()
    dq_t = np.ascontiguousarray(table.T)                                  # (8, j)
    scale_t = None if scale_matrices is None else np.ascontiguousarray(scale_matrices[:, :3, :].reshape(-1, 12).T)
    out_p = np.empty((n, 3))
    out_n = None if normals is None else np.empty((n, 3))
    block = min(_BLOCK, max(n, 1))
    acc, tmp = np.empty((12, block)), np.empty((12, block))
    signed = np.empty((k, block))
    heaviest, pivot, mask = np.empty(block), np.empty(block, dtype=np.intp), np.empty(block, dtype=bool)
    for start in range(0, n, block):
        stop = min(start + block, n)
        size = stop - start
        jb, wb = _columns(j, w, start, stop)
        pb = p[start:stop].T
        nb = None if normals is None else normals[start:stop].T
        if scale_t is not None:
            a = acc[:, :size]
            _blend(scale_t, jb, wb, a, tmp[:, :size])
            total = wb.sum(axis=0)
            np.divide(1.0, total, out=total, where=total != 0.0)
            a *= total
            pb, nb = _apply_affine(a, pb, nb)
        # The pivot is the heaviest influence (the first of equals); row index pivot * count into signs.
        hb, pv, mk = heaviest[:size], pivot[:size], mask[:size]
        hb[:], pv[:] = wb[0], jb[0]
        for i in range(1, k):
            np.greater(wb[i], hb, out=mk)
            np.copyto(hb, wb[i], where=mk)
            np.copyto(pv, jb[i], where=mk)
        pv *= count
        sw = signed[:, :size]
        np.take(signs, jb + pv, out=sw, mode="clip")
        sw *= wb
        q = acc[:8, :size]
        _blend(dq_t, jb, sw, q, tmp[:8, :size])
        w0, u, we, ue = q[0], q[1:4], q[4], q[5:8]
        s = w0 * w0 + u[0] * u[0] + u[1] * u[1] + u[2] * u[2]
        np.divide(2.0, s, out=s, where=s > 0.0)         # zero real part (all weights zero): no movement
        uxp = _cross_rows(u, pb)
        moved = _cross_rows(u, uxp + ue)
        moved += uxp * w0
        moved += ue * w0
        moved -= u * we
        moved *= s
        moved += pb
        out_p[start:stop] = moved.T
        if out_n is not None:
            uxn = _cross_rows(u, nb)
            turned = _cross_rows(u, uxn)
            turned += uxn * w0
            turned *= s
            turned += nb
            out_n[start:stop] = _unit_rows(turned).T
    return out_p, out_n


def normalize_weights(vertex_weights) -> tuple[np.ndarray, bool]:
    """Rows of non-negative weights summing to 1, and whether anything had to change (by more than 1e-9).

    Negative and non-finite weights become 0 first; a row with nothing left gets weight 1 on its first
    column (its first listed joint), so every vertex follows some joint rather than collapsing.
    """
    w = np.asarray(vertex_weights, dtype=np.float64)
    if w.ndim != 2 or w.shape[1] == 0:
        raise ValueError(f"vertex_weights must have shape (n, k), k >= 1; got {w.shape}")
    clean = np.where(np.isfinite(w) & (w > 0.0), w, 0.0)
    total = clean.sum(axis=1)
    empty = total <= 0.0
    clean[empty, 0] = 1.0
    total[empty] = 1.0
    out = clean / total[:, None]
    changed = bool(np.any(~np.isfinite(w)) or np.any(np.abs(out - np.nan_to_num(w)) > 1e-9))
    return out, changed


def pad_influences(vertex_joints, vertex_weights, influences: int) -> tuple[np.ndarray, np.ndarray]:
    """Joints and weights with exactly ``influences`` columns: (n, k) -> (n, influences).

    Fewer columns are padded with joint 0 at weight 0. More are cut to the heaviest ``influences``
    (heaviest first) and rescaled so each row keeps its weight sum.
    """
    j = np.asarray(vertex_joints)
    w = np.asarray(vertex_weights, dtype=np.float64)
    if j.shape != w.shape or j.ndim != 2:
        raise ValueError(f"vertex_joints {j.shape} and vertex_weights {w.shape} must both be (n, k)")
    if isinstance(influences, bool) or not isinstance(influences, (int, np.integer)) or influences < 1:
        raise ValueError(f"influences must be a positive integer; got {influences!r}")
    n, k = j.shape
    if k <= influences:
        joints = np.zeros((n, influences), dtype=j.dtype if np.issubdtype(j.dtype, np.integer) else np.int64)
        weights = np.zeros((n, influences))
        joints[:, :k], weights[:, :k] = j, w
        return joints, weights
    order = np.argsort(-w, axis=1, kind="stable")[:, :influences]
    joints, weights = np.take_along_axis(j, order, axis=1), np.take_along_axis(w, order, axis=1)
    kept = weights.sum(axis=1)
    scale = np.divide(w.sum(axis=1), kept, out=np.ones(n), where=kept != 0.0)
    return joints, weights * scale[:, None]
