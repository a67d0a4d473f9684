"""Blend shapes: base + Σ w_k·(target_k − base), checked against float64 numpy written out longhand,
against the targets themselves at w = 1, and against Mesh.with_smooth_normals for recomputed normals."""

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.morph import (MorphTopologyError, blend, blend_mesh, blend_normals, blend_positions,
                                   build_morph_targets, normalize_rows)
from animeditor.core.mesh.morph_objects import (TargetSpec, clamped_weights, morph_mesh_object, morph_mesh_spec,
                                           morph_problems, weight_curve)
from animeditor.core.mesh.morph_shapes import coincident_groups, make_morph_shape, welded_normals
from animeditor.core.mesh.primitives import cube, icosphere

NAMES = ("smile", "blink", "puff")


@pytest.fixture(scope="module")
def face():
    base = make_morph_shape("face")
    targets = [(n, make_morph_shape(f"face_{n}")) for n in NAMES]
    return base, targets, build_morph_targets(base, targets)


def longhand(base: Mesh, targets, weights) -> np.ndarray:
    out = base.positions.copy()
    for (_, mesh), w in zip(targets, weights):
        out += w * (mesh.positions - base.positions)
    return out


def test_weight_one_gives_exactly_that_target_and_zero_gives_the_base(face):
    base, targets, mt = face
    for i, (_, target) in enumerate(targets):
        weights = np.zeros(len(targets))
        weights[i] = 1.0
        positions, normals = blend(mt, weights)
        # float32 storage: the target to within one rounding of its coordinates
        np.testing.assert_allclose(positions, target.positions, rtol=0, atol=4e-7)
        np.testing.assert_allclose(normals, target.normals, rtol=0, atol=1e-6)
    positions, normals = blend(mt, np.zeros(3))
    assert np.array_equal(positions, base.positions.astype(np.float32))
    np.testing.assert_allclose(normals, base.normals, atol=1e-6)


@pytest.mark.parametrize("weights", [(0.3, -0.5, 0.9), (2.0, 0.0, -1.5), (1e-3, 1e-3, 1e-3)])
def test_the_blend_is_the_weighted_sum_of_differences(face, weights):
    base, targets, mt = face
    np.testing.assert_allclose(blend_positions(mt, weights), longhand(base, targets, weights), atol=2e-6)
    normals = base.normals.copy()
    for (_, mesh), w in zip(targets, weights):
        normals += w * (mesh.normals - base.normals)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    np.testing.assert_allclose(blend_normals(mt, weights), normals, atol=2e-6)


def test_deltas_are_laid_out_as_k_rows_of_n_times_3_for_one_gemv(face):
    base, targets, mt = face
    assert mt.deltas.shape == (3, base.vertex_count * 3) and mt.deltas.dtype == np.float32
    assert mt.basis.shape == (4, base.vertex_count * 3) and not mt.basis.flags.writeable
    np.testing.assert_allclose(mt.deltas[1].reshape(-1, 3), targets[1][1].positions - base.positions, atol=1e-7)


def test_recomputed_normals_match_smooth_normals_on_a_mesh_without_seams():
    base = icosphere(1.0, 2)
    squashed = Mesh(base.positions * (1.0, 0.4, 1.0), base.normals, None, base.faces, "squashed")
    mt = build_morph_targets(base, [("squash", squashed)])
    half = Mesh.from_triangles(base.positions * (1.0, 0.7, 1.0), base.faces)
    np.testing.assert_allclose(blend_normals(mt, [0.5], mode="recompute"), half.normals, atol=1e-5)
    assert blend_mesh(mt, [0.5], "recompute").vertex_count == base.vertex_count


def test_welded_normals_are_smooth_normals_of_the_mesh_with_its_seam_closed():
    sphere = make_morph_shape("star", segments=24, rings=12)
    normals = welded_normals(sphere.positions, sphere.faces)
    # oracle: merge coincident vertices into one, take Mesh.with_smooth_normals, map back
    unique, inverse = np.unique(sphere.positions, axis=0, return_inverse=True)
    closed = Mesh(unique, np.zeros_like(unique), None, inverse.reshape(-1)[sphere.faces]).with_smooth_normals()
    np.testing.assert_allclose(normals, closed.normals[inverse.reshape(-1)], atol=1e-12)
    # vertices at one position (the seam column, the poles) share one normal; one-sided ones would not
    inverse = inverse.reshape(-1)
    shared = np.flatnonzero(np.bincount(inverse)[inverse] > 1)
    assert len(shared) > 20
    for group in np.unique(inverse[shared]):
        members = np.flatnonzero(inverse == group)
        np.testing.assert_allclose(normals[members], normals[members[:1]].repeat(len(members), 0), atol=1e-12)
    one_sided = Mesh(sphere.positions, sphere.normals, None, sphere.faces).with_smooth_normals().normals
    spread = max(np.abs(one_sided[inverse == g] - one_sided[inverse == g][0]).max() for g in np.unique(inverse[shared]))
    assert spread > 0.05


def test_normalize_rows_gives_unit_rows_and_up_for_zero_rows():
    rows = np.array([[3.0, 0.0, 4.0], [0.0, 0.0, 0.0], [0.0, -2.0, 0.0]], dtype=np.float32)
    out = normalize_rows(rows)
    np.testing.assert_allclose(out, [[0.6, 0.0, 0.8], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0]], atol=1e-7)


def test_a_target_with_another_vertex_count_is_rejected_naming_both_meshes_and_counts():
    base = make_morph_shape("sphere")
    wrong = cube(1.0)
    with pytest.raises(MorphTopologyError) as info:
        build_morph_targets(base, [("box", wrong)], base_name="ball")
    assert str(info.value) == f"morph target 'box' has {wrong.vertex_count} vertices; base mesh 'ball' has {base.vertex_count}"


def test_a_target_with_the_same_count_but_other_faces_is_rejected():
    base = make_morph_shape("sphere")
    faces = base.faces.copy()
    faces[[0, 5]] = faces[[0, 5], ::-1]
    with pytest.raises(MorphTopologyError, match=r"'flipped' lists other vertices than base mesh 'sphere' in 2 of"):
        build_morph_targets(base, [("flipped", Mesh(base.positions, base.normals, None, faces))])
    with pytest.raises(ValueError, match="unique"):
        build_morph_targets(base, [("a", base), ("a", base)])
    with pytest.raises(ValueError, match="expected 1 morph weights"):
        blend_positions(build_morph_targets(base, [("a", base)]), [1.0, 2.0])


def _face_document(**object_kwargs) -> Document:
    doc = Document(fps=24)
    shape = {"segments": 16, "rings": 8}
    obj = morph_mesh_object("Face", {"shape": "face", **shape},
                            [TargetSpec(n, {"shape": f"face_{n}", **shape}, *object_kwargs.get(n, (0.0, 1.0))) for n in NAMES])
    doc.apply_patch({("objects", "face"): obj,
                     ("curves", "smile"): weight_curve("face", "smile", [(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)]),
                     ("curves", "puff"): weight_curve("face", "puff", [(0.0, -3.0), (2.0, 3.0)], interp="linear")})
    return doc


def test_weights_are_ordinary_channels_named_by_target_and_clamped_to_their_ranges():
    doc = _face_document(puff=(-0.5, 2.0))
    obj = doc.objects["face"]
    assert "morph_weight" in obj.animatable()
    assert obj.component_index("morph_weight", "puff") == 2
    assert doc.problems() == [] and morph_problems(doc) == []
    spec = morph_mesh_spec(obj)
    for t, expected in ((0.0, (0.0, 0.0, -0.5)), (1.0, (1.0, 0.0, 0.0)), (1.5, (None, 0.0, 1.5)), (2.0, (0.0, 0.0, 2.0))):
        raw = evaluate(doc, t).objects["face"].value("morph_weight")
        w = clamped_weights(spec, raw)
        # linear puff: -3 + 3 t, clamped to [-0.5, 2]; smile keyed 0 → 1 → 0 (Bezier: exact at keys)
        assert w[2] == pytest.approx(min(max(-3.0 + 3.0 * t, -0.5), 2.0))
        if expected[0] is not None:
            assert w[0] == pytest.approx(expected[0])
        assert w[1] == 0.0


def test_problems_name_mismatched_names_ranges_assets_and_procedural_topology():
    doc = _face_document()
    good = doc.objects["face"]
    data = dict(good.data["morph"])
    targets = [dict(t) for t in data["targets"]]
    targets[0]["mesh"] = {"shape": "face_smile", "segments": 20, "rings": 8}
    targets[1]["min"], targets[1]["max"] = 0.0, 11.0
    targets[2]["mesh"] = {"asset": "nowhere", "morph_target": "puff"}
    from dataclasses import replace
    bad = replace(good, data={"morph": {**data, "targets": targets}}, component_names={"morph_weight": ("smile", "blink")},
                  properties={})
    doc.apply_patch({("objects", "face"): bad, ("curves", "puff"): None})
    problems = {path: (expected, found) for path, expected, found in morph_problems(doc)}
    n_target = make_morph_shape("face_smile", segments=20, rings=8).vertex_count
    n_base = make_morph_shape("face", segments=16, rings=8).vertex_count
    assert problems["objects.face.data.morph.targets[0].mesh"][1] == \
        f"morph target 'smile' has {n_target} vertices; the base mesh has {n_base}"
    assert problems["objects.face.data.morph.targets[1]"][1] == "[0.0, 11.0]"
    assert "no such asset" in problems["objects.face.data.morph.targets[2].mesh.asset"][1]
    assert problems["objects.face.component_names.morph_weight"][1] == "['smile', 'blink']"


def test_a_curve_keyed_on_morph_weight_drives_the_blend_through_evaluate(face):
    base, targets, mt = face
    doc = Document(fps=24)
    doc.apply_patch({("objects", "f"): morph_mesh_object("F", {"shape": "face"},
                                                         [TargetSpec(n, {"shape": f"face_{n}"}) for n in NAMES]),
                     ("curves", "c"): Curve.from_keys("f/morph_weight[blink]", [Key("a", 0.0, 0.0, interp="linear"),
                                                                                 Key("b", 1.0, 1.0)])})
    w = clamped_weights(morph_mesh_spec(doc.objects["f"]), evaluate(doc, 0.25).objects["f"].value("morph_weight"))
    np.testing.assert_allclose(w, (0.0, 0.25, 0.0))
    np.testing.assert_allclose(blend_positions(mt, w), longhand(base, targets, (0.0, 0.25, 0.0)), atol=2e-6)


def test_at_each_key_time_the_evaluated_mesh_is_exactly_the_keyed_target(face):
    base, targets, mt = face
    doc = Document(fps=24)
    doc.apply_patch({("objects", "f"): morph_mesh_object("F", {"shape": "face"},
                                                         [TargetSpec(n, {"shape": f"face_{n}"}) for n in NAMES])})
    # smile peaks at 1 s, blink at 2 s, puff at 3 s: each Bezier curve is 0 at its neighbours' peaks
    for i, name in enumerate(NAMES):
        doc.apply_patch({("curves", name): weight_curve("f", name, [(float(i), 0.0), (1.0 + i, 1.0), (2.0 + i, 0.0)])})
    spec = morph_mesh_spec(doc.objects["f"])
    for i, (_, target) in enumerate(targets):
        w = clamped_weights(spec, evaluate(doc, 1.0 + i).objects["f"].value("morph_weight"))
        assert w.tolist() == [1.0 if j == i else 0.0 for j in range(3)]
        np.testing.assert_allclose(blend_positions(mt, w), target.positions, rtol=0, atol=4e-7)
    w0 = clamped_weights(spec, evaluate(doc, 0.0).objects["f"].value("morph_weight"))
    assert not w0.any() and np.array_equal(blend_positions(mt, w0), base.positions.astype(np.float32))
    halfway = clamped_weights(spec, evaluate(doc, 1.5).objects["f"].value("morph_weight"))
    assert 0 < halfway[0] < 1 and 0 < halfway[1] < 1
    np.testing.assert_allclose(blend_positions(mt, halfway), longhand(base, targets, halfway), atol=2e-6)


def test_coincident_groups_are_the_ids_of_unique_rows():
    rng = np.random.default_rng(3)
    p = rng.integers(-2, 3, (5000, 3)).astype(np.float64)
    p[rng.random(5000) < 0.2, 1] = -0.0       # -0.0 and 0.0 are one position
    _, inverse = np.unique(p, axis=0, return_inverse=True)
    np.testing.assert_array_equal(coincident_groups(p), inverse.reshape(-1))
    assert coincident_groups(np.zeros((0, 3))).shape == (0,)


def test_every_face_expression_has_the_normals_of_its_own_seam_and_poles_welded():
    for name in ("face", "face_smile", "face_blink", "face_puff", "cube", "star"):
        for params in ({}, {"segments": 48, "rings": 20}):
            mesh = make_morph_shape(name, **params)
            np.testing.assert_array_equal(mesh.normals, welded_normals(mesh.positions, mesh.faces))
