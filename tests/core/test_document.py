import math

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Asset, Document, objects_in_parent_order
from animeditor.core.evaluate import evaluate
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject


def _linear(target, *points):
    return Curve.from_keys(target, [Key(f"k{i}", t, v, interp="linear") for i, (t, v) in enumerate(points)])


def test_patch_returns_inverse_and_emits_past_tense_signals():
    doc = Document()
    seen = []
    doc.objects_changed.connect(lambda: seen.append("objects"))
    doc.curve_changed.connect(lambda cid: seen.append(("curve", cid)))
    doc.curves_changed.connect(lambda: seen.append("curves"))
    doc.changed.connect(lambda: seen.append("changed"))
    inverse = doc.apply_patch({("objects", "a"): SceneObject("A"),
                               ("curves", "c"): _linear("a/location[0]", (0, 0), (1, 1))})
    assert inverse == {("objects", "a"): None, ("curves", "c"): None, ("order", "objects"): (), ("order", "curves"): ()}
    assert "objects" in seen and ("curve", "c") in seen and "curves" in seen and seen[-1] == "changed"
    rev = doc.revision
    doc.apply_patch(inverse)
    assert doc.objects == {} and doc.curves == {} and doc.revision > rev


def test_bad_patch_changes_nothing():
    doc = Document()
    with pytest.raises(KeyError):
        doc.apply_patch({("objects", "a"): SceneObject("A"), ("nonsense", "x"): 1})
    assert doc.objects == {}
    with pytest.raises(ValueError, match="fps"):
        doc.apply_patch({("settings", "fps"): -3})
    assert doc.fps == 24.0


def test_time_is_not_an_undoable_change():
    doc = Document(fps=30)
    times = []
    doc.time_changed.connect(times.append)
    rev = doc.revision
    doc.set_frame(15)
    assert times == [0.5] and doc.frame == pytest.approx(15) and doc.revision == rev


def test_problems_name_json_paths():
    doc = Document()
    doc.apply_patch({("objects", "a"): SceneObject("A", parent="ghost"),
                     ("curves", "c1"): _linear("nobody/location[0]", (0, 0)),
                     ("curves", "c2"): _linear("a/location[7]", (0, 0)),
                     ("curves", "c3"): _linear("a/wobble", (0, 0))})
    paths = [p[0] for p in doc.problems()]
    assert paths == ["curves.c1.target", "curves.c2.target", "curves.c3.target", "objects.a.parent"]


def test_parent_order_and_world_matrix_compose_parent_first():
    doc = Document()
    doc.apply_patch({("objects", "child"): SceneObject("C", parent="root", properties={"location": (1, 0, 0)}),
                     ("objects", "root"): SceneObject("R", properties={"location": (0, 2, 0),
                                                                         "scale": (2, 2, 2)})})
    assert objects_in_parent_order(doc.objects) == ["root", "child"]
    pose = evaluate(doc, 0.0)
    world = pose.objects["child"].world_matrix
    np.testing.assert_allclose(world @ [0, 0, 0, 1], [2, 2, 0, 1])


def test_evaluate_writes_curves_into_properties_and_builds_the_transform():
    doc = Document()
    doc.apply_patch({("objects", "a"): SceneObject("A", rotation_mode="xyz"),
                     ("curves", "x"): _linear("a/location[0]", (0, 0), (2, 4)),
                     ("curves", "rz"): _linear("a/rotation_euler[2]", (0, 0), (1, math.pi / 2))})
    pose = evaluate(doc, 1.0)
    a = pose.objects["a"]
    assert pose.channels["a/location[0]"] == pytest.approx(2.0)
    np.testing.assert_allclose(a.location, [2, 0, 0])
    # 90° about Z maps +X to +Y (right-handed, column vectors)
    np.testing.assert_allclose(a.world_matrix[:3, :3] @ [1, 0, 0], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(a.world_matrix[:3, 3], [2, 0, 0])


def test_quaternion_mode_uses_the_rotation_track():
    doc = Document()
    s = math.sqrt(0.5)
    doc.apply_patch({("objects", "p"): SceneObject("P", rotation_mode="quaternion"),
                     ("rotation_tracks", "r"): RotationTrack.from_keys(
                         "p/rotation_quaternion", [("a", 0.0, (1, 0, 0, 0), "slerp"), ("b", 1.0, (s, 0, s, 0), "slerp")])})
    q = evaluate(doc, 0.5).objects["p"].rotation_quaternion
    np.testing.assert_allclose(q, [math.cos(math.pi / 8), 0, math.sin(math.pi / 8), 0], atol=1e-12)


def test_undoing_a_removal_restores_the_order_of_the_collection():
    doc = Document()
    doc.apply_patch({("objects", k): SceneObject(k.upper()) for k in "abcd"})
    inverse = doc.apply_patch({("objects", "b"): None, ("objects", "e"): SceneObject("E")})
    assert list(doc.objects) == ["a", "c", "d", "e"]
    doc.apply_patch(inverse)
    assert list(doc.objects) == ["a", "b", "c", "d"]
    changed = doc.apply_patch({("objects", "c"): SceneObject("C2")})  # a plain change keeps the place
    assert list(doc.objects) == ["a", "b", "c", "d"] and ("order", "objects") not in changed


def test_a_curve_without_keys_leaves_the_rest_value():
    doc = Document()
    doc.apply_patch({("objects", "a"): SceneObject("A", properties={"location": (5, 6, 7)}),
                     ("curves", "c"): Curve.from_keys("a/location[1]", [])})
    np.testing.assert_array_equal(evaluate(doc, 0.3).objects["a"].location, [5, 6, 7])


def test_the_collections_are_read_only():
    doc = Document()
    doc.set_curve("c", _linear("a/location[0]", (0, 0), (1, 1)))
    revision = doc.revision
    for name, value in (("objects", SceneObject("A")), ("curves", _linear("a/location[1]", (0, 0), (1, 1))),
                        ("rotation_tracks", RotationTrack.from_keys("a/rotation_quaternion", [])),
                        ("assets", Asset("mesh", "m.obj"))):
        collection = getattr(doc, name)
        with pytest.raises(TypeError):
            collection["x"] = value
        with pytest.raises(TypeError):
            del collection["c"]
        with pytest.raises(AttributeError):
            setattr(doc, name, {})
        assert not hasattr(collection, "pop") and not hasattr(collection, "clear")
    assert list(doc.curves) == ["c"] and doc.revision == revision
    # reading still works as with a dict, and the views follow the patches
    doc.set_object("a", SceneObject("A"))
    assert doc.objects == {"a": SceneObject("A")} and dict(doc.curves).keys() == {"c"}


def test_from_parts_builds_a_document_in_one_go():
    a, b = SceneObject("A"), SceneObject("B", parent="a")
    curve = _linear("b/location[0]", (0, 0), (1, 2))
    track = RotationTrack.from_keys("a/rotation_quaternion", [("k", 0.0, (1.0, 0.0, 0.0, 0.0), "slerp")])
    doc = Document.from_parts(fps=30, frame_range=(10, 40), objects={"b": b, "a": a}, curves={"c": curve},
                              rotation_tracks={"r": track}, assets={"m": Asset("mesh", "m.obj")},
                              preview_range=(12, 20), view={"camera": {"distance": 3.0}}, time_s=0.5)
    assert list(doc.objects) == ["b", "a"] and doc.curves["c"] is curve and doc.rotation_tracks["r"] is track
    assert doc.assets["m"].path == "m.obj" and doc.view == {"camera": {"distance": 3.0}}
    assert (doc.fps, doc.frame_start, doc.frame_end, doc.preview_range, doc.time_s) == (30.0, 10, 40, (12, 20), 0.5)
    assert doc.revision == 0 and doc.problems() == []
    assert Document.from_parts(fps=25, frame_range=(5, 9)).time_s == 5 / 25
    np.testing.assert_allclose(evaluate(doc, 1.0).objects["b"].location, [2.0, 0.0, 0.0])
