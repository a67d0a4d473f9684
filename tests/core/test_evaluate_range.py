"""evaluate_range: a column of times in one pass, each time's values those evaluate gives, to the bit."""

import numpy as np
import pytest

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.evaluate_range import evaluate_range
from animeditor.core.rotation.matrix import compose_trs, random_quaternions
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.core.skeleton.pose import compose_each_time


@pytest.mark.parametrize("n", [1, 2, 3, 7, 31, 60, 61, 200])
def test_compose_each_time_has_the_bits_of_one_time_alone(n):
    rng = np.random.default_rng(n)
    k = 40
    loc, q, scale = rng.normal(size=(k, n, 3)), rng.normal(size=(k, n, 4)), rng.uniform(0.2, 3.0, (k, n, 3))
    got = compose_each_time(loc, q, scale)
    assert np.array_equal(got, np.stack([compose_trs(loc[j], q[j], scale[j]) for j in range(k)]))
    assert compose_each_time(np.zeros((0, n, 3)), np.zeros((0, n, 4)), np.zeros((0, n, 3))).shape == (0, n, 4, 4)


def _scene(seed: int) -> Document:
    rng = np.random.default_rng(seed)
    doc = Document(fps=24.0, frame_start=0, frame_end=48)
    patch = {}
    specs = [{"name": f"b{j}", "parent": f"b{j - 1}" if j else None, "rest": {"location": [0, 0.5, 0]},
              "length": 0.5, "rotation_mode": ("quaternion", "xyz", "ZYX")[j % 3]} for j in range(7)]
    patch[("objects", "rig")] = SceneObject("rig", kind="armature", data={"armature": {"bones": specs}})
    for i in range(9):
        oid = f"o{i}"
        mode = ("quaternion", "xyz", "YXZ")[i % 3]
        patch[("objects", oid)] = SceneObject(oid, rotation_mode=mode, parent=f"o{i - 1}" if i % 4 else None)
    owners = [f"o{i}" for i in range(9)] + [f"rig/bones[b{j}]" for j in range(7)]
    for n, owner in enumerate(owners):
        keys = int(rng.integers(1, 30))
        times = np.sort(rng.choice(np.arange(-10, 60), keys, replace=False)) / 24.0
        ids = [f"k{i}" for i in range(keys)]
        patch[("rotation_tracks", f"r{n}")] = RotationTrack.from_arrays(
            f"{owner}/rotation_quaternion", ids, times, random_quaternions(keys, rng), rng.integers(0, 4, keys))
        for axis in range(3):
            patch[("curves", f"c{n}.{axis}")] = Curve.from_arrays(
                f"{owner}/location[{axis}]", key_ids=ids, times=times, values=rng.normal(size=keys),
                interp=rng.choice([V.CONSTANT, V.LINEAR, V.BEZIER], keys))
            patch[("curves", f"e{n}.{axis}")] = Curve.from_arrays(
                f"{owner}/rotation_euler[{axis}]", key_ids=ids, times=times, values=rng.normal(size=keys),
                interp=np.full(keys, V.BEZIER))
    doc.apply_patch(patch)
    return doc


@pytest.mark.parametrize("seed", range(3))
def test_range_equals_evaluate_at_every_time(seed):
    times = np.concatenate([np.arange(-12, 62) / 24.0, [0.013, 1.0 / 3.0, 2.5]])
    ranged = evaluate_range(_scene(seed), times)
    fresh = _scene(seed)     # frame by frame from no caches, as a CLI run samples
    for j, t in enumerate(times):
        pose = evaluate(fresh, float(t))
        for i, oid in enumerate(ranged.object_ids):
            op = pose.objects[oid]
            assert np.array_equal(ranged.world_matrix[j, i], op.world_matrix), (t, oid)
            assert np.array_equal(ranged.location[j, i], op.location)
            assert np.array_equal(ranged.rotation_quaternion[j, i], op.rotation_quaternion)
            assert np.array_equal(ranged.scale[j, i], op.scale)
        arm, ap = ranged.armatures["rig"], pose.armatures["rig"]
        assert arm.names == ap.names
        for name in ("local_location", "local_rotation", "local_scale", "world_matrix"):
            assert np.array_equal(getattr(arm, name)[j], getattr(ap, name)), (t, name)


def test_empty_range_and_empty_document():
    assert evaluate_range(_scene(0), []).world_matrix.shape == (0, 10, 4, 4)   # 9 objects and the armature
    empty = evaluate_range(Document(), [0.0, 1.0])
    assert empty.object_ids == () and empty.world_matrix.shape == (2, 0, 4, 4)


def test_bone_locals_range_equals_evaluate_for_each_armature_of_the_examples(monkeypatch):
    """The glTF export bakes a clip-layered rig's bones from bone_locals_range (their channels,
    clip layers and tracks alone): at every time the bits evaluate gives; an armature with IK needs
    the whole scene and gets None. The editor's pending-values modifier (registered whenever the
    GUI is imported) does not stop it while nothing is pending; a modifier that may act does."""
    from pathlib import Path

    from animeditor.core import pose_modifiers
    from animeditor.core.evaluate_range import bone_locals_range
    from animeditor.gui.fields.pending import apply_pending_values
    from animeditor.io.project.load import load_project

    monkeypatch.setattr(pose_modifiers, "_REGISTERED", [apply_pending_values])   # (no other test's)

    examples = Path(__file__).resolve().parents[2] / "examples"
    seen_ik = seen_layers = False
    for name in ("showcase", "skinning_demo"):
        doc = load_project(examples / f"{name}.animproj")
        times = np.concatenate([np.arange(doc.frame_start - 2, doc.frame_end + 3, 3) / doc.fps, [0.0123, 1.37]])
        for aid, obj in doc.objects.items():
            if obj.kind != "armature":
                continue
            got = bone_locals_range(doc, aid, times)
            if any(b.get("ik") for b in obj.data["armature"]["bones"]):
                assert got is None
                seen_ik = True
                continue
            seen_layers |= bool(obj.data.get("animation", {}).get("strips"))
            for j, t in enumerate(times):
                pose = evaluate(doc, float(t)).armatures[aid]
                assert got.names == pose.names
                assert np.array_equal(got.location[j], pose.local_location), (name, aid, t)
                assert np.array_equal(got.rotation[j], pose.local_rotation), (name, aid, t)
                assert np.array_equal(got.scale[j], pose.local_scale), (name, aid, t)
    assert seen_ik and seen_layers
    monkeypatch.setattr(pose_modifiers, "_REGISTERED", [apply_pending_values, lambda document, t, values: None])
    assert bone_locals_range(doc, "arm_linear_rig", times) is None   # an unknown modifier might write bones
