"""A bone's display tail: BVH joints (no rest rotation) are drawn towards their child or End Site,
saved and loaded as "tail", and an absent tail still means ``length`` along +Y."""

import numpy as np

from animeditor.core.evaluate import evaluate
from animeditor.core.skeleton.armature import Bone, armature_of, bone_from_json
from animeditor.render.bone_draw import bone_segments, octahedra


def test_absent_tail_is_length_along_y_and_a_given_one_round_trips():
    b = Bone("a", length=2.0)
    assert b.tail_offset() == (0.0, 2.0, 0.0) and "tail" not in b.to_json()
    c = bone_from_json({**b.to_json(), "tail": [1, 0, 0]})
    assert c.tail == (1.0, 0.0, 0.0) and c.to_json()["tail"] == [1.0, 0.0, 0.0]


def test_octahedra_run_from_head_to_tail_with_a_square_waist():
    m = np.eye(4)[None].copy()
    tail = np.array([[3.0, 0.0, 4.0]])
    corners = octahedra(m, np.array([1.0]), tail)[0]
    assert np.allclose(corners[0], 0) and np.allclose(corners[1], tail[0])
    along = tail[0] / 5.0
    waist = corners[2:] - 0.1 * tail[0]
    assert np.allclose(waist @ along, 0.0, atol=1e-12)                 # square to the bone
    assert np.allclose(np.linalg.norm(waist, axis=1), 0.5)             # 0.1 of its length


def test_bvh_bones_point_at_their_children(tmp_path):
    from pathlib import Path

    from animeditor.io.bvh.importer import import_bvh

    src = Path(__file__).resolve().parents[2] / "data" / "bvh"
    path = src / "cmu_01_01.bvh"   # no position channels below the root: children sit at their OFFSETs
    doc, _ = import_bvh(path)
    pose = evaluate(doc, 0.5)
    segments = {(a, n): (h, t) for a, n, h, t in bone_segments(doc, pose)}
    checked = 0
    for (aid, name), (head, tail) in segments.items():
        arm = armature_of(doc.objects[aid])
        kids = [b.name for b in arm.bones if b.parent == name]
        if len(kids) == 1:
            assert np.allclose(tail, segments[(aid, kids[0])][0], atol=1e-9)
            checked += 1
    assert checked > 5
