"""``sample --objects`` evaluates whole columns (core.evaluate_range) and writes JSON its own fast way:
the bytes must be what the per-frame path (``evaluate`` at each time, ``json.dump(indent=1)``) wrote."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest

from animeditor.cli.sample import _array_json, sample_report, write_json
from animeditor.core.actions.solo import solo_document
from animeditor.core.evaluate import evaluate, sample_channels
from animeditor.core.evaluate_range import evaluate_range
from animeditor.core.skeleton.armature import armature_of
from animeditor.io.project.load import load_project

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.animproj"))


def per_frame_report(doc, times) -> dict:
    """The report as the per-frame sampler built it before range evaluation (the reference)."""
    channels = sample_channels(doc, times)
    report = {"fps": doc.fps, "times": [float(t) for t in times],
              "channels": {k: v.tolist() for k, v in sorted(channels.items())}}
    objects = {oid: {"location": [], "rotation_quaternion": [], "scale": [], "world_matrix": []} for oid in doc.objects}
    for oid, obj in doc.objects.items():
        if obj.kind == "armature":
            objects[oid]["bones"] = {b.name: {"location": [], "rotation_quaternion": [], "scale": [], "world_matrix": []}
                                     for b in armature_of(obj).bones}
    for t in times:
        pose = evaluate(doc, float(t))
        for oid, op in pose.objects.items():
            e = objects[oid]
            e["location"].append(op.location.tolist())
            e["rotation_quaternion"].append(op.rotation_quaternion.tolist())
            e["scale"].append(op.scale.tolist())
            e["world_matrix"].append(op.world_matrix.tolist())
        for oid, ap in pose.armatures.items():
            for i, name in enumerate(ap.names):
                b = objects[oid]["bones"][name]
                b["location"].append(ap.local_location[i].tolist())
                b["rotation_quaternion"].append(ap.local_rotation[i].tolist())
                b["scale"].append(ap.local_scale[i].tolist())
                b["world_matrix"].append(ap.world_matrix[i].tolist())
    report["objects"] = objects
    return report


def _json(report) -> str:
    out = io.StringIO()
    json.dump(report, out, indent=1, allow_nan=False)
    out.write("\n")
    return out.getvalue()


def _fast(report) -> str:
    out = io.StringIO()
    write_json(report, out)
    return out.getvalue()


def _times(doc) -> np.ndarray:
    start, end = doc.frame_start, doc.frame_end
    frames = np.arange(start - 6, end + 7, dtype=np.float64)
    extra = np.array([start + 0.37, (start + end) / 2 + 0.5, end - 0.01])
    return np.concatenate([frames, extra]) / doc.fps


def _documents():
    """(name, document) of every example and of each of its actions alone, each made afresh (no
    evaluation caches: the packed curves tabulate as they go, so a CLI run starts from none)."""
    for path in EXAMPLES:
        yield path.stem, lambda path=path: load_project(path)
        for aid, action in sorted(load_project(path).actions.items()):
            yield f"{path.stem} --action {action.name}", lambda path=path, aid=aid: solo_document(load_project(path), aid)


@pytest.mark.parametrize("name,make", list(_documents()), ids=lambda x: x if isinstance(x, str) else "")
def test_range_sampling_writes_the_bytes_the_per_frame_path_wrote(name, make):
    doc = make()
    times = _times(doc)
    expected = _json(per_frame_report(make(), times))
    got = _fast(sample_report(doc, times, objects=True, as_arrays=True))
    assert got == expected
    assert _fast(sample_report(make(), times, objects=True)) == expected   # the list form writes the same


def test_examples_cover_what_needs_care():
    kinds = {name: make() for name, make in _documents() if " " not in name}
    objects = [o for d in kinds.values() for o in d.objects.values()]
    assert any(o.kind == "armature" for o in objects)
    assert any("follow_path" in o.data for o in objects)
    assert any(b.ik is not None for o in objects if o.kind == "armature" for b in armature_of(o).bones)
    assert any("animation" in o.data and o.data["animation"].get("strips") for o in objects)
    assert any(d.rotation_tracks for d in kinds.values())


def test_range_pose_equals_evaluate_at_each_time():
    doc = load_project(EXAMPLES[[p.stem for p in EXAMPLES].index("showcase")])
    times = _times(doc)
    poses = evaluate_range(doc, times)
    for j in range(0, times.size, 7):
        pose = evaluate(doc, float(times[j]))
        for i, oid in enumerate(poses.object_ids):
            assert np.array_equal(poses.world_matrix[j, i], pose.objects[oid].world_matrix)
            assert np.array_equal(poses.rotation_quaternion[j, i], pose.objects[oid].rotation_quaternion)
        for oid, arm in poses.armatures.items():
            assert np.array_equal(arm.world_matrix[j], pose.armatures[oid].world_matrix)
            assert np.array_equal(arm.local_rotation[j], pose.armatures[oid].local_rotation)


@pytest.mark.parametrize("value", [
    {}, [], {"a": []}, {"a": {}}, [[]], [[], []], {"x": [1, 2.5, -0.0, 1e-7, 1e22, "s\u00e9", None, True]},
    {"n": [[0.1, 0.2], [0.3, 5e-324]], "e": [[[]]], "u": "\u2603"}])
def test_writer_equals_json_dump(value):
    assert _fast(value) == _json(value)


def test_array_writer_equals_json_dump_for_every_shape():
    rng = np.random.default_rng(0)
    for shape in [(0,), (1,), (5,), (3, 1), (2, 3), (0, 3), (3, 0), (2, 4, 4), (1, 1, 1), (4, 0, 2)]:
        a = rng.normal(size=shape) * 10.0 ** rng.integers(-20, 20, shape)
        for level in (0, 1, 3):
            text = json.dumps({"k": a.tolist()}, indent=1)
            assert json.dumps({"k": []}, indent=1) != text or a.size == 0
            assert _fast({"k": a}) == text + "\n"
        assert _array_json(a, 0) == json.dumps(a.tolist(), indent=1)
    with pytest.raises(ValueError):
        _array_json(np.array([1.0, np.nan]), 0)
