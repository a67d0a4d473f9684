"""BVH import and export: the hierarchy as bones, the motion as one action, options, errors, round trips."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from animeditor.core.evaluate import evaluate
from animeditor.core.rotation.euler import matrix_from_euler
from animeditor.core.skeleton.armature import armature_of
from animeditor.io.bvh.importer import bvh_document, euler_order, fps_of, import_bvh
from animeditor.io.bvh.reader import BvhFormatError, parse_bvh, read_bvh
from animeditor.io.bvh.writer import TAIT_BRYAN, best_euler_order, channel_order, export_bvh
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project

DATA = Path(__file__).resolve().parent.parent / "data" / "bvh"

SMALL = """HIERARCHY
ROOT Hips
{
\tOFFSET 1 2 3
\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
\tJOINT Left Leg
\t{
\t\tOFFSET 2 -1 0
\t\tCHANNELS 6 Xposition Yposition Zposition Yrotation Zrotation Xrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 -6 0
\t\t}
\t}
\tJOINT Chest
\t{
\t\tOFFSET 0 5 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 5 0
\t\t}
\t}
}
MOTION
Frames: 3
Frame Time: 0.0083333
0 10 0 10 20 30 2 -1 0.5 40 50 60 1 2 3
1 10 0 15 25 35 3 -1 0.5 40 50 60 1 2 3
2 10 0 20 30 40 2 -2 0.5 40 50 70 1 2 -93
"""


def _rot(deg, order):
    return matrix_from_euler(np.deg2rad(np.asarray(deg, dtype=float)), order)


def _world(doc, frame):
    aid = next(oid for oid, o in doc.objects.items() if o.kind == "armature")
    ap = evaluate(doc, frame / doc.fps).armatures[aid]
    return {name: ap.world_matrix[ap.index[name]] for name in ap.names}


def test_the_hierarchy_becomes_bones_and_the_motion_one_action():
    doc, report = bvh_document(parse_bvh(SMALL, "small.bvh"), "small")
    assert doc.fps == 120.0 and (doc.frame_start, doc.frame_end) == (0, 2)
    arm = doc.objects["small"]
    assert arm.kind == "armature" and arm.data["animation"]["action"] == "small"
    assert [a.name for a in doc.actions.values()] == ["small"]
    bones = armature_of(arm)
    assert bones.names == ("Hips", "Left_Leg", "Chest")       # spaces joined by '_', as Blender does
    assert bones.bone("Left_Leg").parent == "Hips" and bones.bone("Left_Leg").rest_location == (2.0, -1.0, 0.0)
    assert bones.bone("Left_Leg").length == pytest.approx(6.0)   # the end site
    assert bones.bone("Hips").length == pytest.approx(np.linalg.norm([1.0, 2.0, 0.0]))   # mean of the children
    assert [bones.bone(n).rotation_mode for n in bones.names] == ["ZXY", "YZX", "ZXY"]
    assert report.curve_count == 15 and report.frame_count == 3
    # Euler curves hold the channels key for key, in radians, in the joint's own channel order
    chest = {c.target: c for c in doc.curves.values() if "Chest" in c.target}
    assert np.allclose(chest["small/bones[Chest]/rotation_euler[2]"].values, np.deg2rad([3, 3, -93]))
    assert all(len(c) == 3 for c in doc.curves.values())
    for frame, row in enumerate(np.loadtxt(SMALL.splitlines()[-3:])):
        world = _world(doc, frame)
        hips = np.eye(4)
        hips[:3, :3], hips[:3, 3] = _rot(row[3:6], "ZXY"), row[0:3]       # positions replace the OFFSET
        leg = np.eye(4)
        leg[:3, :3], leg[:3, 3] = _rot(row[9:12], "YZX"), row[6:9]
        chest_m = np.eye(4)
        chest_m[:3, :3], chest_m[:3, 3] = _rot(row[12:15], "ZXY"), (0, 5, 0)
        np.testing.assert_allclose(world["Hips"], hips, atol=1e-12)
        np.testing.assert_allclose(world["Left_Leg"], hips @ leg, atol=1e-12)
        np.testing.assert_allclose(world["Chest"], hips @ chest_m, atol=1e-12)


@pytest.mark.parametrize("order", TAIT_BRYAN)
def test_every_channel_order_is_the_intrinsic_rotation_in_that_order(order):
    channels = " ".join(f"{a}rotation" for a in order)
    text = SMALL.replace("Zrotation Xrotation Yrotation\n\t\tEnd", f"{channels}\n\t\tEnd")
    doc, _ = bvh_document(parse_bvh(text), "o")
    assert armature_of(doc.objects["o"]).bone("Chest").rotation_mode == order
    world = _world(doc, 2)
    parent = world["Hips"]
    local = np.linalg.inv(parent) @ world["Chest"]
    np.testing.assert_allclose(local[:3, :3], _rot([1, 2, -93], order), atol=1e-12)


def test_quaternion_rotations_are_the_same_poses_on_one_hemisphere():
    bvh = read_bvh(DATA / "all_orders.bvh")
    euler, _ = bvh_document(bvh, "e")
    quat_doc, report = bvh_document(bvh, "q", rotations="quaternion")
    assert report.rotation_track_count == 8 and all(b.rotation_mode == "quaternion"
                                                    for b in armature_of(quat_doc.objects["q"]).bones)
    for track in quat_doc.rotation_tracks.values():
        q = np.asarray(track.values)
        assert np.all(np.sum(q[1:] * q[:-1], axis=1) >= 0.0)
    for frame in (0, 17, 89):
        a, b = _world(euler, frame), _world(quat_doc, frame)
        for name in a:
            np.testing.assert_allclose(a[name], b[name], atol=1e-9)


def test_scale_and_up_axis():
    bvh = read_bvh(DATA / "cmu_01_01.bvh")
    plain, _ = bvh_document(bvh, "p")
    metres, _ = bvh_document(bvh, "m", scale=0.01, up="z")
    turn = np.eye(4)
    turn[:3, :3] = _rot([-90, 0, 0], "XYZ")
    for frame in (0, 100):
        a, b = _world(plain, frame), _world(metres, frame)
        for name in a:
            want = turn @ a[name]
            np.testing.assert_allclose(b[name][:3, :3], want[:3, :3], atol=1e-12)
            np.testing.assert_allclose(b[name][:3, 3], 0.01 * want[:3, 3], atol=1e-12)


def test_partial_channels_and_named_end_sites():
    doc, _ = import_bvh(DATA / "partial_channels.bvh")
    bones = armature_of(doc.objects["partial_channels"])
    assert [bones.bone(n).rotation_mode for n in bones.names] == ["YXZ", "ZXY", "XYZ", "XZY"]
    assert doc.fps == 25.0
    assert len([c for c in doc.curves.values() if "Fixed" in c.target]) == 0
    assert euler_order(("Xposition", "Zrotation")) == "ZXY"


def test_frame_rates():
    assert fps_of(0.0083333) == 120.0 and fps_of(1 / 30) == 30.0 and fps_of(0.04) == 25.0
    assert fps_of(0.007) == pytest.approx(1 / 0.007)


BAD = {
    "not a bvh": ("hello\n", 1, "starts with HIERARCHY"),
    "no root": ("HIERARCHY\nJOINT a\n", 2, "expects a ROOT"),
    "offset short": (SMALL.replace("OFFSET 2 -1 0", "OFFSET 2 -1"), 8, "OFFSET expects 3 numbers on its line; found 2"),
    "offset word": (SMALL.replace("OFFSET 0 5 0", "OFFSET 0 five 0", 1), 17, "'five'"),
    "unknown channel": (SMALL.replace("Yrotation Zrotation", "Wrotation Zrotation"), 9, "unknown channel 'Wrotation'"),
    "count": (SMALL.replace("CHANNELS 3", "CHANNELS 4"), 18, "CHANNELS 4 names 3"),
    "twice": (SMALL.replace("Zrotation Xrotation Yrotation\n\t\tEnd", "Zrotation Zrotation Yrotation\n\t\tEnd"), 18,
              "listed twice"),
    "missing brace": (SMALL.replace("\t\t}\n\t}\n\tJOINT Chest", "\t\t}\n\tJOINT Chest"), 23, "joint 'Hips' (line 2) has no closing"),
    "unclosed": (SMALL.replace("}\nMOTION", "MOTION"), 23, "no closing"),
    "no motion": (SMALL[:SMALL.index("MOTION")], 24, "no MOTION"),
    "frames word": (SMALL.replace("Frames: 3", "Frames: three"), 26, "whole number"),
    "frame time": (SMALL.replace("Frame Time: 0.0083333", "Frame Time: -1"), 27, "positive number"),
    "truncated": (SMALL.rsplit("\n", 2)[0] + "\n", 29, "ends after 2 of the 3 frames"),
    "extra line": (SMALL + "1 " * 15 + "\n", 31, "more lines"),
    "short line": (SMALL.replace("1 10 0 15 25 35", "1 10 0 15 25"), 29, "holds 14 values"),
    "not a number": (SMALL.replace("2 -2 0.5", "2 -2 x.5"), 30, "motion value 9 is 'x.5'"),
    "nan": (SMALL.replace("2 -2 0.5", "2 -2 nan"), 30, "motion value 9 is 'nan'"),
}


@pytest.mark.parametrize("label", sorted(BAD))
def test_malformed_files_are_errors_with_line_numbers(label):
    text, line, words = BAD[label]
    with pytest.raises(BvhFormatError) as info:
        parse_bvh(text, "bad.bvh")
    message = str(info.value)
    assert message.startswith(f"bad.bvh:{line}: "), message
    assert words in message, message


def test_cli_import_export_and_errors(tmp_path):
    bad = tmp_path / "bad.bvh"
    bad.write_text(BAD["short line"][0])

    def run(*args):
        return subprocess.run([sys.executable, "-m", "animeditor", *args], capture_output=True, text=True, timeout=120)

    result = run("import", str(bad), "-o", str(tmp_path / "p.animproj"))
    assert result.returncode == 1 and f"{bad}:29: a motion line holds 14 values" in result.stderr
    assert "Traceback" not in result.stderr and not (tmp_path / "p.animproj").exists()
    result = run("import", str(DATA / "all_orders.bvh"), "-o", str(tmp_path / "p.animproj"), "--scale", "x")
    assert result.returncode == 2 and "--scale expects a positive number" in result.stderr
    result = run("import", str(DATA / "all_orders.bvh"), "-o", str(tmp_path / "p.animproj"), "--rotations", "quaternion",
                 "--scale", "0.01")
    assert result.returncode == 0, result.stderr
    assert "8 bones, 90 frames at 30 fps" in result.stdout
    doc = load_project(tmp_path / "p.animproj")
    assert len(doc.rotation_tracks) == 8
    result = run("export", str(tmp_path / "p.animproj"), "-o", str(tmp_path / "out.bvh"), "--action", "all_orders")
    assert result.returncode == 0, result.stderr
    assert "Euler order farthest from gimbal lock" in result.stdout
    result = run("export", str(tmp_path / "p.animproj"), "-o", str(tmp_path / "out.bvh"), "--armature", "nope")
    assert result.returncode == 1 and "--armature 'nope': no such armature" in result.stderr
    result = run("export", str(tmp_path / "p.animproj"), "-o", str(tmp_path / "out.glb"), "--action", "x")
    assert result.returncode == 2
    result = run("import", str(tmp_path / "out.bvh"), "-o", str(tmp_path / "q.animproj"))
    assert result.returncode == 0, result.stderr
    a, b = load_project(tmp_path / "p.animproj"), load_project(tmp_path / "q.animproj")
    for frame in (0, 45, 89):
        wa, wb = _world(a, frame), _world(b, frame)
        for name in wa:
            np.testing.assert_allclose(wa[name], wb[name], atol=1e-6)


@pytest.mark.parametrize("name", ["all_orders", "cmu_01_03", "partial_channels"])
def test_export_then_import_gives_the_same_pose_at_every_frame(name, tmp_path):
    doc, _ = import_bvh(DATA / f"{name}.bvh")
    report = export_bvh(doc, tmp_path / "out.bvh")
    assert report.frame_count == doc.frame_end - doc.frame_start + 1
    again, _ = import_bvh(tmp_path / "out.bvh")
    modes = {b.name: b.rotation_mode for b in armature_of(doc.objects[name]).bones}
    assert {b.name: b.rotation_mode for b in armature_of(again.objects["out"]).bones} == modes
    size = 10.0 if name != "cmu_01_03" else 50.0
    for frame in range(doc.frame_start, doc.frame_end + 1, 7):
        wa, wb = _world(doc, frame), _world(again, frame)
        for bone in wa:
            np.testing.assert_allclose(wa[bone][:3, :3], wb[bone][:3, :3], atol=1e-7)
            np.testing.assert_allclose(wa[bone][:3, 3], wb[bone][:3, 3], atol=1e-7 * size)


EXAMPLES = Path(__file__).resolve().parent.parent.parent / "examples"


@pytest.mark.parametrize("example", ["skinning_demo", "showcase"])
def test_export_of_armatures_with_rest_rotations_ik_and_object_transforms(example, tmp_path):
    """Bones with rest rotations, IK, armature objects moved in the scene: the BVH joints are the bones'
    own frames in scene space, so a re-import has every bone's world matrix (scale aside) at every frame."""
    doc = load_project(EXAMPLES / f"{example}.animproj")
    arms = [oid for oid, o in doc.objects.items() if o.kind == "armature"]
    assert arms
    for aid in arms:
        out = tmp_path / f"{aid}.bvh"
        report = export_bvh(doc, out, armature=aid)
        again, _ = import_bvh(out)
        names = dict(zip(armature_of(doc.objects[aid]).names, armature_of(again.objects[aid]).names))
        for frame in range(doc.frame_start, doc.frame_end + 1, 11):
            ap = evaluate(doc, frame / doc.fps).armatures[aid]
            wb = _world(again, frame - doc.frame_start)
            for bone, renamed in names.items():
                m = ap.world_matrix[ap.index[bone]]
                rot = m[:3, :3] / np.linalg.norm(m[:3, :3], axis=0)
                np.testing.assert_allclose(wb[renamed][:3, :3], rot, atol=1e-6, err_msg=f"{aid} {bone} {frame}")
                if not report.warnings:
                    np.testing.assert_allclose(wb[renamed][:3, 3], m[:3, 3], atol=1e-6, err_msg=f"{aid} {bone}")


def test_quaternion_bones_export_in_the_order_farthest_from_lock():
    from animeditor.core.rotation.euler import quat_from_euler

    # rotations near Y = 90° in XYZ are far from lock in an order whose middle axis is not Y
    q = quat_from_euler(np.deg2rad([[10, 85, 5], [20, 89, -5], [0, 80, 30]]), "XYZ")
    order = best_euler_order(q)
    assert order[1] != "Y"
    assert channel_order("quaternion", q) == (order, True)
    assert channel_order("xyz", q) == ("ZYX", False) and channel_order("YZX", q) == ("YZX", False)


def test_saved_import_loads_and_round_trips(tmp_path):
    doc, _ = import_bvh(DATA / "cmu_01_01.bvh")
    save_project(doc, tmp_path / "a.animproj")
    again = load_project(tmp_path / "a.animproj")
    assert len(again.curves) == 96 and again.fps == 120.0
    for name, m in _world(doc, 150).items():
        np.testing.assert_allclose(_world(again, 150)[name], m, atol=1e-12)


@pytest.mark.parametrize("n", [1, 2, 3, 50])
def test_curves_built_at_once_are_the_curves_from_arrays_builds(n):
    from animeditor.core.curves.curve import KEY_COLUMNS, SETTINGS, Curve
    from animeditor.io.bvh.importer import _linear_curve, linear_curves

    rng = np.random.default_rng(n)
    times = np.cumsum(rng.uniform(0.01, 0.1, n))
    values = rng.normal(size=(n, 4)) * 10
    ids = tuple(f"f{i}" for i in range(n))
    targets = [f"a/bones[b]/location[{i}]" for i in range(3)] + ["a/bones[c]/rotation_euler[0]"]
    for i, curve in enumerate(linear_curves(targets, times, values, ids)):
        want = _linear_curve(targets[i], times, values[:, i], ids)
        assert isinstance(curve, Curve) and curve.target == want.target and curve.key_ids == want.key_ids
        for name in KEY_COLUMNS:
            got, exp = getattr(curve, name), getattr(want, name)
            assert got.dtype == exp.dtype and not got.flags.writeable, name
            np.testing.assert_allclose(got, exp, rtol=0, atol=1e-12, err_msg=name)
        assert all(getattr(curve, s) == getattr(want, s) for s in SETTINGS if s != "target")
        np.testing.assert_allclose(curve.sample(times[:-1] + 0.003), want.sample(times[:-1] + 0.003), atol=1e-12)
