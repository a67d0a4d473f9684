"""Keyed mesh states: morph_state x → (prev, next, s) and (1 − s)·prev + s·next, with the key's
interpolation shaping s; the procedural shapes share one topology by construction."""

import math

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.mesh.morph import MorphTopologyError
from animeditor.core.mesh.morph_objects import morph_problems, morph_sequence_object, morph_sequence_spec
from animeditor.core.mesh.morph_sequence import StateBlend, blend_states, build_morph_states, state_blend, state_keys
from animeditor.core.mesh.morph_shapes import MORPH_SHAPES, make_morph_shape, morph_shape_parameters

STATES = ("sphere", "cube", "star")


@pytest.fixture(scope="module")
def states():
    return build_morph_states([(n, make_morph_shape(n)) for n in STATES])


@pytest.mark.parametrize("x, expected", [
    (0.0, StateBlend(0, 1, 0.0)), (0.25, StateBlend(0, 1, 0.25)), (1.0, StateBlend(1, 2, 0.0)),
    (1.75, StateBlend(1, 2, 0.75)), (2.0, StateBlend(1, 2, 1.0)), (7.0, StateBlend(1, 2, 1.0)),
    (-0.3, StateBlend(0, 1, 0.0)), (math.nan, StateBlend(0, 1, 0.0)),
])
def test_state_value_splits_into_neighbouring_states_and_a_fraction(x, expected):
    assert state_blend(x, 3) == expected
    assert state_blend(5.0, 1) == StateBlend(0, 0, 0.0)


def test_blend_at_a_quarter_is_three_quarters_prev_plus_a_quarter_next(states):
    positions, normals = blend_states(states, state_blend(0.25, 3))
    sphere, cube = states.meshes[0], states.meshes[1]
    np.testing.assert_allclose(positions, 0.75 * sphere.positions + 0.25 * cube.positions, atol=3e-7)
    mixed = 0.75 * sphere.normals + 0.25 * cube.normals
    np.testing.assert_allclose(normals, mixed / np.linalg.norm(mixed, axis=1, keepdims=True), atol=1e-6)


def _sequence_document(interp: str, easing: str = "auto") -> Document:
    doc = Document(fps=24)
    doc.apply_patch({("objects", "m"): morph_sequence_object("M", [(n, {"shape": n}) for n in STATES]),
                     ("curves", "state"): state_keys("m", [0.0, 1.0, 2.0], interp=interp, easing=easing)})
    return doc


def test_linear_state_keys_give_s_linear_in_time_through_evaluate(states):
    doc = _sequence_document("linear")
    assert morph_problems(doc) == [] and doc.problems() == []
    for t, expected in ((0.25, StateBlend(0, 1, 0.25)), (1.5, StateBlend(1, 2, 0.5)), (2.5, StateBlend(1, 2, 1.0))):
        x = float(evaluate(doc, t).objects["m"].value("morph_state")[0])
        got = state_blend(x, 3)
        assert (got.prev, got.next) == (expected.prev, expected.next) and got.s == pytest.approx(expected.s)
    positions, _ = blend_states(states, state_blend(float(evaluate(doc, 0.25).objects["m"].value("morph_state")[0]), 3))
    np.testing.assert_allclose(positions, 0.75 * states.meshes[0].positions + 0.25 * states.meshes[1].positions,
                               atol=3e-7)


def test_constant_keys_jump_from_state_to_state():
    doc = _sequence_document("constant")
    for t, state in ((0.0, 0), (0.99, 0), (1.0, 1), (1.5, 1), (2.0, 2)):
        got = state_blend(float(evaluate(doc, t).objects["m"].value("morph_state")[0]), 3)
        assert got.s in (0.0, 1.0) and (got.prev + got.s) == state


def test_eased_keys_shape_s_as_the_easing_does():
    doc = _sequence_document("sine", "ease_in_out")
    for t in (0.1, 0.25, 0.5, 0.8):
        s = state_blend(float(evaluate(doc, t).objects["m"].value("morph_state")[0]), 3).s
        # closed form of sine ease-in-out over [0, 1]: (1 − cos(π t)) / 2
        assert s == pytest.approx((1 - math.cos(math.pi * t)) / 2, abs=1e-9)


def test_a_bezier_key_overshooting_the_last_state_is_clamped():
    doc = Document(fps=24)
    doc.apply_patch({("objects", "m"): morph_sequence_object("M", [(n, {"shape": n}) for n in STATES]),
                     ("curves", "c"): Curve.from_keys("m/morph_state", [
                         Key("a", 0.0, 0.0, interp="back", easing="ease_out"), Key("b", 1.0, 2.0)])})
    values = [float(evaluate(doc, t).objects["m"].value("morph_state")[0]) for t in np.linspace(0, 1, 41)]
    assert max(values) > 2.0   # back easing overshoots ...
    assert all(state_blend(v, 3).s <= 1.0 and state_blend(v, 3).prev == (0 if v < 1 else 1) for v in values)


def test_every_shape_has_the_same_vertices_and_faces_and_the_described_geometry():
    meshes = {name: make_morph_shape(name) for name in MORPH_SHAPES}
    first = meshes["sphere"]
    for mesh in meshes.values():
        assert mesh.vertex_count == first.vertex_count
        assert np.array_equal(mesh.faces, first.faces)
    cube = make_morph_shape("cube", size=2.0)
    # every vertex on the cube's surface: its largest coordinate is the half edge
    np.testing.assert_allclose(np.abs(cube.positions).max(axis=1), 1.0, atol=1e-12)
    star = make_morph_shape("star", points=5, outer=1.3, inner=0.5)
    radius_xy = np.linalg.norm(star.positions[:, :2], axis=1)
    assert radius_xy.max() == pytest.approx(1.3, abs=0.02)
    tip = star.positions[np.argmax(radius_xy)]
    angle = (math.degrees(math.atan2(tip[1], tip[0])) - 90.0) % 72.0
    assert min(angle, 72.0 - angle) < 6.0   # tips every 72°, one straight up at 90°
    puff, face = meshes["face_puff"], meshes["face"]
    assert np.abs(puff.positions[:, 0]).max() > np.abs(face.positions[:, 0]).max() + 0.1
    assert "segments" in morph_shape_parameters("star")
    with pytest.raises(ValueError, match="unknown morph shape 'blob'"):
        make_morph_shape("blob")
    with pytest.raises(ValueError, match="takes parameters"):
        make_morph_shape("cube", radius=2)


def test_a_state_with_another_vertex_count_is_rejected_with_both_names_and_counts():
    sphere = make_morph_shape("sphere")
    star = make_morph_shape("star", segments=40)
    with pytest.raises(MorphTopologyError) as info:
        build_morph_states([("sphere", sphere), ("star", star)])
    assert str(info.value) == (f"morph state 'star' has {star.vertex_count} vertices; "
                               f"the first state 'sphere' has {sphere.vertex_count}")
    doc = Document()
    doc.apply_patch({("objects", "m"): morph_sequence_object("M", [("sphere", {"shape": "sphere"}),
                                                                   ("star", {"shape": "star", "segments": 40})])})
    [(path, _, found)] = morph_problems(doc)
    assert path == "objects.m.data.morph_sequence.states[1].mesh" and found == str(info.value)
    assert morph_sequence_spec(doc.objects["m"]).names == ("sphere", "star")
