"""Automatic weights: the nearer bone wins, rows are normalised and sorted, distances are segment distances."""

import numpy as np
import pytest

from animeditor.core.skeleton import auto_weights
from animeditor.core.skeleton.auto_weights import automatic_weights, segment_distances

HEADS = np.array([[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 2.0, 0.0], [1.0, 2.0, 0.0], [-1.0, 2.0, 0.0]])
TAILS = np.array([[0.0, 1.0, 0.0], [0.0, 2.0, 0.0], [0.0, 3.0, 0.0], [2.0, 2.0, 0.0], [-2.0, 2.0, 0.0]])


def plain_distance(p, a, b):
    ab = b - a
    t = 0.0 if not ab.any() else min(1.0, max(0.0, float((p - a) @ ab / (ab @ ab))))
    return float(np.linalg.norm(p - (a + t * ab)))


def test_segment_distances_match_the_closest_point_formula():
    rng = np.random.default_rng(0)
    p = rng.normal(size=(50, 3)) * 2
    heads = np.vstack([HEADS, [[0.5, 0.5, 0.5]]])
    tails = np.vstack([TAILS, [[0.5, 0.5, 0.5]]])            # a zero-length bone is a point
    d = segment_distances(p, heads, tails)
    for i in range(len(p)):
        for b in range(len(heads)):
            assert d[i, b] == pytest.approx(plain_distance(p[i], heads[b], tails[b]), abs=1e-12)


def test_nearer_bone_wins_and_rows_are_normalised_and_sorted():
    rng = np.random.default_rng(1)
    p = rng.uniform(-2, 3, size=(400, 3))
    j, w = automatic_weights(p, HEADS, TAILS, max_influences=4)
    assert j.shape == w.shape == (400, 4)
    np.testing.assert_allclose(w.sum(axis=1), 1.0, atol=1e-12)
    assert np.all(np.diff(w, axis=1) <= 0) and np.all(w >= 0)
    nearest = np.argmin(segment_distances(p, HEADS, TAILS), axis=1)
    np.testing.assert_array_equal(j[:, 0], nearest)
    # Inverse-square falloff, exactly: each weight ∝ 1 / d².
    d = segment_distances(p, HEADS, TAILS)
    raw = 1.0 / d**2
    row = 7
    expected = raw[row, j[row]] / raw[row, j[row]].sum()
    np.testing.assert_allclose(w[row], expected, rtol=1e-12)


def test_point_on_a_bone_belongs_to_it_and_a_joint_is_shared():
    j, w = automatic_weights(np.array([[0.0, 0.5, 0.0], [0.3, 1.0, 0.0]]), HEADS[:2], TAILS[:2])
    assert j[0, 0] == 0 and w[0, 0] == pytest.approx(1.0, abs=1e-9)
    np.testing.assert_allclose(w[1, :2], [0.5, 0.5], atol=1e-12)
    assert sorted(j[1, :2]) == [0, 1]
    np.testing.assert_array_equal(w[:, 2:], 0.0)        # two bones, four columns: the rest are padding


def test_sharper_falloff_favours_the_nearer_bone_more():
    p = np.array([[0.2, 0.8, 0.0]])
    soft = automatic_weights(p, HEADS[:2], TAILS[:2], falloff=1.0)[1][0, 0]
    sharp = automatic_weights(p, HEADS[:2], TAILS[:2], falloff=4.0)[1][0, 0]
    assert 0.5 < soft < sharp < 1.0


def test_chunks_give_the_same_answer(monkeypatch):
    p = np.random.default_rng(2).uniform(-2, 3, size=(301, 3))
    whole = automatic_weights(p, HEADS, TAILS, max_influences=3)
    monkeypatch.setattr(auto_weights, "_CHUNK", 7 * len(HEADS))
    chunked = automatic_weights(p, HEADS, TAILS, max_influences=3)
    np.testing.assert_array_equal(whole[0], chunked[0])
    np.testing.assert_array_equal(whole[1], chunked[1])


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="falloff"):
        automatic_weights(np.zeros((1, 3)), HEADS, TAILS, falloff=0.0)
    with pytest.raises(ValueError, match="heads and tails"):
        automatic_weights(np.zeros((1, 3)), HEADS, TAILS[:2])
    with pytest.raises(ValueError, match="max_influences"):
        automatic_weights(np.zeros((1, 3)), HEADS, TAILS, max_influences=0)
