"""examples/make_gimbal_lock.py: the two airplanes agree on every key, part between them as the
closed forms say, and the pair can be added to the showcase."""

import importlib
import sys
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from animeditor.core.rotation import quaternion as Q
from animeditor.core.rotation.gimbal import is_locked
from animeditor.core.rotation.edits import euler_angles_at, orientation_at
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _module(name):
    if str(EXAMPLES) not in sys.path:
        sys.path.insert(0, str(EXAMPLES))
    return importlib.import_module(name)


def test_the_twins_agree_on_keys_and_the_euler_one_detours_between_them():
    demo = _module("make_gimbal_lock")
    doc = demo.build_gimbal_lock()
    assert not doc.problems()
    fps = doc.fps
    keyed = [np.radians(deg) for _, deg in demo.KEYS_DEG]
    frames = [0, 48, 96]
    for frame, angles in zip(frames, keyed):
        a = orientation_at(doc, "euler_plane", frame / fps)
        b = orientation_at(doc, "quaternion_plane", frame / fps)
        assert Q.angle_between(a, b) < 1e-12
        assert Q.angle_between(a, Rotation.from_euler("XYZ", angles).as_quat(scalar_first=True)) < 1e-12
    assert is_locked(euler_angles_at(doc, "euler_plane", 2.0), "XYZ")
    # Between keys: per-angle lerp (Euler curves) against slerp (the quaternion track), from scipy.
    keys = Rotation.from_euler("XYZ", np.stack(keyed))
    slerp = Slerp([0.0, 2.0, 4.0], keys)
    for frame in (6, 24, 30, 72):
        t = frame / fps
        seg = 0 if t < 2.0 else 1
        u = (t - 2.0 * seg) / 2.0
        lerped = Rotation.from_euler("XYZ", keyed[seg] + u * (keyed[seg + 1] - keyed[seg]))
        euler = orientation_at(doc, "euler_plane", t)
        quat = orientation_at(doc, "quaternion_plane", t)
        assert Q.angle_between(euler, lerped.as_quat(scalar_first=True)) < 1e-9
        assert Q.angle_between(quat, slerp([t]).as_quat(scalar_first=True)[0]) < 1e-9
        assert np.isclose(Q.angle_between(euler, quat), (lerped.inv() * slerp([t])).magnitude()[0])
    assert np.degrees(Q.angle_between(orientation_at(doc, "euler_plane", 1.0),
                                      orientation_at(doc, "quaternion_plane", 1.0))) > 30.0


def test_the_pair_joins_another_document(tmp_path):
    from animeditor.core.document import Document
    from animeditor.core.scene_object import SceneObject

    doc = Document(fps=30.0, frame_start=10, frame_end=70)
    doc.apply_patch({("objects", "gimbal_euler"): SceneObject("Already here")})  # ids are not overwritten
    _module("make_gimbal_lock").add_gimbal_to_showcase(doc)
    assert set(doc.objects) == {"gimbal_euler", "gimbal_euler.001", "gimbal_quaternion"}
    assert doc.objects["gimbal_euler"].name == "Already here"
    assert len(doc.curves) == 3 and len(doc.rotation_tracks) == 1 and not doc.problems()
    # Keyed over this document's range: first, middle and last frame.
    assert sorted({float(t) for c in doc.curves.values() for t in c.times}) == [10 / 30, 40 / 30, 70 / 30]
    save_project(doc, tmp_path / "s.animproj")
    again = load_project(tmp_path / "s.animproj")
    for frame in (10, 40, 70):
        a = orientation_at(again, "gimbal_euler.001", frame / 30)
        b = orientation_at(again, "gimbal_quaternion", frame / 30)
        assert Q.angle_between(a, b) < 1e-12
