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
