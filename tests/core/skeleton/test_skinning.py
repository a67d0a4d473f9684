"""Skinning against formulas written out per vertex, scipy's Rotation, and the invariances DQS must have."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from animeditor.core.skeleton import dual_quaternion as dq
from animeditor.core.skeleton.skinning import (
    normalize_weights, pad_influences, skin_dual_quaternions, skin_vertices, split_rigid,
)


def rigid(rot: Rotation, t) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = rot.as_matrix()
    m[:3, 3] = t
    return m


def random_setup(n=300, joints=6, k=3, seed=0, affine=False):
    rng = np.random.default_rng(seed)
    mats = np.stack([rigid(Rotation.random(random_state=seed + i), rng.normal(size=3)) for i in range(joints)])
    if affine:
        mats[:, :3, :3] = mats[:, :3, :3] @ (np.eye(3) + 0.4 * rng.normal(size=(joints, 3, 3)))
    p = rng.normal(size=(n, 3))
    nor = rng.normal(size=(n, 3))
    nor /= np.linalg.norm(nor, axis=1, keepdims=True)
    j = rng.integers(0, joints, size=(n, k))
    w = rng.random((n, k))
    w /= w.sum(axis=1, keepdims=True)
    return p, nor, mats, j, w


@pytest.mark.parametrize("affine", [False, True])
def test_linear_matches_the_formula_vertex_by_vertex(affine):
    # n larger than one block, so the block seams are covered too.
    p, nor, mats, j, w = random_setup(n=9000, affine=affine)
    out_p, out_n = skin_vertices(p, mats, j.astype(np.int32), w, normals=nor)
    for v in range(0, len(p), 37):
        m = sum(w[v, i] * mats[j[v, i]] for i in range(j.shape[1]))
        np.testing.assert_allclose(out_p[v], (m @ np.append(p[v], 1.0))[:3], atol=1e-12)
        normal = np.linalg.inv(m[:3, :3]).T @ nor[v]
        np.testing.assert_allclose(out_n[v], normal / np.linalg.norm(normal), atol=1e-9)


def test_linear_without_normals_returns_none_and_is_the_einsum():
    p, _, mats, j, w = random_setup(seed=3)
    out_p, out_n = skin_vertices(p, mats, j, w)
    assert out_n is None
    ref = np.einsum("nk,nkij,nj->ni", w, mats[j], np.c_[p, np.ones(len(p))])[:, :3]
    np.testing.assert_allclose(out_p, ref, atol=1e-12)


def test_dual_quaternion_single_rigid_joint_is_that_transform():
    p, nor, mats, _, _ = random_setup(seed=4)
    j = np.full((len(p), 1), 2)
    out_p, out_n = skin_vertices(p, mats, j, np.ones((len(p), 1)), method="dual_quaternion", normals=nor)
    np.testing.assert_allclose(out_p, p @ mats[2, :3, :3].T + mats[2, :3, 3], atol=1e-12)
    np.testing.assert_allclose(out_n, nor @ mats[2, :3, :3].T, atol=1e-12)


def test_dual_quaternion_two_equal_joints_are_that_joint():
    p, _, mats, _, w = random_setup(seed=5, k=2)
    two = np.stack([mats[1], mats[1]])
    j = np.tile([0, 1], (len(p), 1))
    out_p, _ = skin_vertices(p, two, j, w, method="dual_quaternion")
    np.testing.assert_allclose(out_p, p @ mats[1, :3, :3].T + mats[1, :3, 3], atol=1e-12)


def test_dual_quaternion_does_not_care_about_quaternion_signs():
    p, nor, mats, j, w = random_setup(seed=6, k=4)
    table = dq.from_matrices(mats)
    flipped = table * np.array([1, -1, 1, -1, -1, 1])[:, None]
    a = skin_dual_quaternions(p, table, j, w, normals=nor)
    b = skin_dual_quaternions(p, flipped, j, w, normals=nor)
    np.testing.assert_allclose(b[0], a[0], atol=1e-12)
    np.testing.assert_allclose(b[1], a[1], atol=1e-12)
    # And the matrix path gives the same as the table path.
    np.testing.assert_allclose(skin_vertices(p, mats, j, w, method="dual_quaternion")[0], a[0], atol=1e-12)


def test_dual_quaternion_rotations_about_one_centre_blend_the_quaternions():
    # Rotations about a common centre c: DQS rotates about c by the normalised, sign-aligned quaternion blend.
    rng = np.random.default_rng(7)
    c = np.array([0.5, -1.0, 2.0])
    rots = [Rotation.random(random_state=s) for s in (10, 11, 12)]
    mats = np.stack([rigid(r, c - r.apply(c)) for r in rots])
    p = rng.normal(size=(40, 3))
    w = rng.random((40, 3))
    w /= w.sum(axis=1, keepdims=True)
    j = np.tile([0, 1, 2], (40, 1))
    out_p, _ = skin_vertices(p, mats, j, w, method="dual_quaternion")
    quats = np.stack([r.as_quat() for r in rots])                  # scipy's (x, y, z, w)
    for v in range(len(p)):
        pivot = quats[np.argmax(w[v])]
        aligned = quats * np.where(quats @ pivot < 0, -1.0, 1.0)[:, None]
        blended = Rotation.from_quat(w[v] @ aligned)               # from_quat normalises
        np.testing.assert_allclose(out_p[v], blended.apply(p[v] - c) + c, atol=1e-12)


def test_dual_quaternion_keeps_the_volume_linear_loses_at_a_half_turn():
    # One vertex at radius 1 shared 50/50 by the rest and a 180-degree turn about Y.
    mats = np.stack([np.eye(4), rigid(Rotation.from_rotvec([0, np.pi, 0]), [0, 0, 0])])
    p = np.array([[1.0, 0.3, 0.0]])
    j, w = np.array([[0, 1]]), np.array([[0.5, 0.5]])
    lin, _ = skin_vertices(p, mats, j, w)
    dqs, _ = skin_vertices(p, mats, j, w, method="dual_quaternion")
    np.testing.assert_allclose(lin, [[0.0, 0.3, 0.0]], atol=1e-12)
    assert np.hypot(dqs[0, 0], dqs[0, 2]) == pytest.approx(1.0, abs=1e-12)
    assert dqs[0, 1] == pytest.approx(0.3, abs=1e-12)


@pytest.mark.parametrize("pivots", [None, "random"])
def test_dual_quaternion_with_scaled_joints_is_exact_for_one_joint(pivots):
    p, nor, mats, _, _ = random_setup(seed=8, affine=True)
    piv = None if pivots is None else np.random.default_rng(9).normal(size=(len(mats), 3))
    rigid_part, scale_part, scaled = split_rigid(mats, piv)
    assert scaled.all()
    np.testing.assert_allclose(rigid_part @ scale_part, mats, atol=1e-12)
    np.testing.assert_allclose(rigid_part[:, :3, :3] @ np.swapaxes(rigid_part[:, :3, :3], 1, 2), np.tile(np.eye(3), (6, 1, 1)), atol=1e-12)
    j = np.tile([3, 3], (len(p), 1))
    w = np.tile([0.25, 0.75], (len(p), 1))
    out_p, out_n = skin_vertices(p, mats, j, w, method="dual_quaternion", normals=nor, scale_pivots=piv)
    np.testing.assert_allclose(out_p, p @ mats[3, :3, :3].T + mats[3, :3, 3], atol=1e-10)
    normal = nor @ np.linalg.inv(mats[3, :3, :3])
    np.testing.assert_allclose(out_n, normal / np.linalg.norm(normal, axis=1, keepdims=True), atol=1e-10)


def test_dual_quaternion_uniform_scale_blends_the_scale_linearly():
    # Rest and "scale 3 about the origin": half way the point is scaled by 2 (the scale parts blend linearly).
    mats = np.stack([np.eye(4), np.diag([3.0, 3.0, 3.0, 1.0])])
    out, _ = skin_vertices(np.array([[1.0, 2.0, 0.0]]), mats, np.array([[0, 1]]), np.array([[0.5, 0.5]]),
                           method="dual_quaternion")
    np.testing.assert_allclose(out, [[2.0, 4.0, 0.0]], atol=1e-12)


def test_rigid_joints_are_not_split():
    _, _, mats, _, _ = random_setup(seed=10)
    rigid_part, scale_part, scaled = split_rigid(mats)
    assert not scaled.any()
    np.testing.assert_array_equal(rigid_part, mats)
    np.testing.assert_array_equal(scale_part, np.tile(np.eye(4), (len(mats), 1, 1)))


def test_skin_vertices_rejects_bad_input():
    p, _, mats, j, w = random_setup(n=5)
    with pytest.raises(ValueError, match="unknown skinning method 'spline'"):
        skin_vertices(p, mats, j, w, method="spline")
    with pytest.raises(ValueError, match="must index the 6 joint matrices"):
        skin_vertices(p, mats, j + 6, w)
    with pytest.raises(ValueError, match=r"must both be \(n, k\)"):
        skin_vertices(p, mats, j[:, :2], w)


def test_normalize_weights():
    w = np.array([[0.2, 0.2, 0.0], [0.0, 0.0, 0.0], [-1.0, 0.5, np.nan], [0.5, 0.25, 0.25]])
    out, changed = normalize_weights(w)
    assert changed
    np.testing.assert_allclose(out, [[0.5, 0.5, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.25, 0.25]])
    again, changed = normalize_weights(out)
    assert not changed
    np.testing.assert_array_equal(again, out)


def test_pad_influences_pads_with_zero_and_keeps_the_heaviest():
    j = np.array([[4, 2, 7], [1, 3, 5]])
    w = np.array([[0.2, 0.5, 0.3], [0.6, 0.1, 0.3]])
    pj, pw = pad_influences(j, w, 4)
    np.testing.assert_array_equal(pj, [[4, 2, 7, 0], [1, 3, 5, 0]])
    np.testing.assert_array_equal(pw, [[0.2, 0.5, 0.3, 0.0], [0.6, 0.1, 0.3, 0.0]])
    cj, cw = pad_influences(j, w, 2)
    np.testing.assert_array_equal(cj, [[2, 7], [1, 5]])
    np.testing.assert_allclose(cw, [[0.625, 0.375], [2 / 3, 1 / 3]])
