"""core.curves.smooth (against scipy), core.mocap: quaternion-track reduction and smoothing, the
document patches (reduce, smooth, clean, bake) on the bundled examples."""

import math
from pathlib import Path

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve
from animeditor.core.curves.smooth import butterworth, filtfilt, gaussian, smooth_curves
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.mocap.bake import bake_patch
from animeditor.core.mocap.clean import clean_curve, clean_patch
from animeditor.core.mocap.edits import reduce_patch, smooth_patch
from animeditor.core.mocap.tracks import reduce_tracks, rotation_angle, smooth_tracks
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.load import load_project

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
FPS = 30.0


@pytest.mark.parametrize("order", [1, 2, 4])
def test_butterworth_and_filtfilt_equal_scipy(order):
    signal = pytest.importorskip("scipy.signal")
    b, a = butterworth(order, 4.0, 60.0)
    b2, a2 = signal.butter(order, 4.0, fs=60.0)
    np.testing.assert_allclose(b, b2, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(a, a2, rtol=1e-12, atol=1e-15)
    x = np.random.default_rng(order).normal(size=(300, 3)).cumsum(axis=0)
    np.testing.assert_allclose(filtfilt(b, a, x), signal.filtfilt(b, a, x, axis=0), rtol=1e-9, atol=1e-9)


def test_gaussian_is_zero_phase_and_keeps_lines():
    t = np.arange(200.0)
    np.testing.assert_allclose(gaussian(3 * t + 1, 4.0), 3 * t + 1, atol=1e-9)  # reflection keeps a line
    bump = np.exp(-0.5 * ((t - 100) / 5) ** 2)
    out = gaussian(bump, 3.0)
    assert int(np.argmax(out)) == 100 and out.max() < 1.0


def test_bad_filter_settings_are_clear_errors():
    with pytest.raises(ValueError, match="cut-off must be between 0 and 15"):
        butterworth(2, 20.0, 30.0)
    with pytest.raises(ValueError, match="order must be 1..8"):
        butterworth(0, 2.0, 30.0)
    with pytest.raises(ValueError, match="width must be > 0"):
        gaussian(np.zeros(10), 0.0)


def _noisy_curve(n=240, target="o/location[0]"):
    rng = np.random.default_rng(7)
    t = np.arange(n) / FPS
    clean = np.sin(2 * np.pi * 0.5 * t)
    return Curve.from_arrays(target, key_ids=[f"k{i}" for i in range(n)], times=t,
                             values=clean + 0.05 * rng.normal(size=n)), clean


def test_smoothing_a_curve_removes_jitter_without_lag():
    curve, clean = _noisy_curve()
    new = smooth_curves({"c": curve}, "butterworth", fps=FPS, cutoff_hz=2.0, order=2)["c"]
    assert new.key_ids == curve.key_ids and np.array_equal(new.times, curve.times)
    inner = slice(20, -20)
    assert np.abs(new.values - clean)[inner].std() < 0.4 * np.abs(curve.values - clean)[inner].std()
    # No delay: the smoothed curve correlates best with the clean one at zero shift.
    shifts = range(-5, 6)
    corr = [np.dot(np.roll(new.values, s)[inner], clean[inner]) for s in shifts]
    assert list(shifts)[int(np.argmax(corr))] == 0
    g = smooth_curves({"c": curve}, "gaussian", fps=FPS, sigma_frames=1.5)["c"]
    assert np.abs(g.values - clean)[inner].std() < 0.6 * np.abs(curve.values - clean)[inner].std()


def _track(n=300, noise=0.0):
    t = np.arange(n) / FPS
    rng = np.random.default_rng(3)
    axis = np.stack([np.sin(t * 0.7), np.cos(t * 0.3), np.sin(t * 1.1 + 1)], axis=1)
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    angle = 1.5 * np.sin(t * 0.9) + noise * rng.normal(size=n)
    q = np.concatenate([np.cos(angle / 2)[:, None], np.sin(angle / 2)[:, None] * axis], axis=1)
    q[::7] *= -1  # stored signs need not be continuous
    return RotationTrack.from_arrays("o/rotation_quaternion", [f"k{i}" for i in range(n)], t, q,
                                     np.ones(n, dtype=np.int8))


def test_quaternion_tracks_reduce_to_slerp_keys_within_the_angle():
    track = _track()
    new, stats = reduce_tracks({"t": track}, 0.25, fps=FPS)
    new = new["t"]
    grid = np.arange(2 * 299 + 1) / (2 * FPS)
    miss = np.degrees(rotation_angle(new.sample(grid), track.sample(grid)))
    assert miss.max() <= 0.25 * (1 + 1e-9) and stats.max_error == pytest.approx(miss.max())
    assert len(new) < 150 and stats.keys_before == 300
    assert new.key_ids[0] == "k0" and new.key_ids[-1] == "k299"


def test_quaternion_smoothing_is_sign_blind():
    track = _track(noise=0.05)
    clean = _track()
    new = smooth_tracks({"t": track}, "gaussian", fps=FPS, sigma_frames=2.0)["t"]
    before = np.degrees(rotation_angle(track.values, clean.values))[10:-10]
    after = np.degrees(rotation_angle(new.values, clean.values))[10:-10]
    assert after.mean() < 0.5 * before.mean() and after.max() < 5.0


def _document(curves=None, tracks=None, lock=()):
    doc = Document(fps=FPS, frame_start=0, frame_end=240)
    doc.apply_patch({("objects", "o"): SceneObject(name="O", kind="empty"),
                     ("objects", "q"): SceneObject(name="Q", kind="empty", rotation_mode="quaternion")})
    patch = {}
    for cid, c in (curves or {}).items():
        patch[("curves", cid)] = c.replace(lock=cid in lock)
    for tid, t in (tracks or {}).items():
        patch[("rotation_tracks", tid)] = t
    doc.apply_patch(patch)
    return doc


def test_reduce_patch_reports_and_leaves_locked_channels_alone():
    a, _ = _noisy_curve(target="o/location[0]")
    b, _ = _noisy_curve(target="o/location[1]")
    track = _track()
    track = RotationTrack.from_arrays("q/rotation_quaternion", list(track.key_ids), track.times, track.values, track.interp)
    doc = _document({"a": a, "b": b}, {"t": track}, lock={"b"})
    patch, report = reduce_patch(doc, 0.1)
    assert ("curves", "b") not in patch and report.locked == 1
    assert set(patch) == {("curves", "a"), ("rotation_tracks", "t")}
    assert report.curves.keys_before == 240 and report.curves.keys_after == len(patch[("curves", "a")])
    assert report.tracks.keys_after == len(patch[("rotation_tracks", "t")])
    assert "240 keys ->" in report.describe() and "locked" in report.describe()
    # Relative errors: a fraction of each curve's range; tracks only with an angle then.
    rel, rel_report = reduce_patch(doc, 0.01, relative=True)
    assert ("rotation_tracks", "t") not in rel
    assert rel_report.curves.max_error <= 0.01 * np.ptp(a.values) * (1 + 1e-9)
    # Selected keys: only their span.
    sel, _ = reduce_patch(doc, 0.1, curve_ids=["a"], track_ids=[], key_ids={"a": ["k10", "k100"]})
    new = sel[("curves", "a")]
    assert new.key_ids[:10] == a.key_ids[:10] and new.key_ids[-139:] == a.key_ids[-139:]


def test_smooth_patch_euler_filters_first():
    t = np.arange(120) / FPS
    z = np.unwrap(np.angle(np.exp(1j * (2.0 * t * 2 * np.pi))))  # a steady spin...
    wrapped = (z + np.pi) % (2 * np.pi) - np.pi  # ...stored wrapped to (-π, π]
    curves = {f"r{i}": Curve.from_arrays(f"o/rotation_euler[{i}]", key_ids=[f"k{j}" for j in range(120)],
                                         times=t, values=wrapped if i == 2 else np.zeros(120)) for i in range(3)}
    doc = _document(curves)
    patch, locked = smooth_patch(doc, "butterworth", cutoff_hz=3.0)
    assert locked == 0
    smoothed = patch[("curves", "r2")].values
    # A spin, not jumps smeared into wobbles: consecutive keys differ by the spin's step.
    np.testing.assert_allclose(np.diff(smoothed)[10:-10], 2 * 2 * np.pi / FPS, rtol=2e-3)


def test_clean_removes_keys_that_change_nothing_and_constant_channels():
    t = np.arange(50) / FPS
    values = np.where(t < 0.8, 0.0, np.minimum((t - 0.8) * 2, 1.0))
    flat_run = Curve.from_arrays("o/location[0]", key_ids=[f"k{i}" for i in range(50)], times=t, values=values)
    cleaned = clean_curve(flat_run, 1e-9, FPS)
    assert len(cleaned) < 30
    grid = np.arange(99) / (2 * FPS)
    assert np.abs(cleaned.sample(grid, FPS) - flat_run.sample(grid, FPS)).max() <= 1e-9
    constant = Curve.from_arrays("o/location[2]", key_ids=[f"k{i}" for i in range(50)], times=t,
                                 values=np.full(50, 0.75))
    doc = _document({"run": flat_run, "const": constant})
    patch, report = clean_patch(doc, 1e-9)
    assert patch[("curves", "const")] is None and report.channels_removed == 1
    assert patch[("objects", "o")].value("location")[2] == 0.75
    assert report.keys_removed == len(flat_run) - len(cleaned)
    before = [evaluate(doc, f / FPS).objects["o"].location.copy() for f in range(50)]
    doc.apply_patch(patch)
    after = [evaluate(doc, f / FPS).objects["o"].location for f in range(50)]
    np.testing.assert_allclose(after, before, atol=1e-12)


def test_bake_keys_follow_path_ik_and_clip_layers_and_switches_them_off():
    doc = load_project(EXAMPLES / "showcase.animproj")
    layered = [oid for oid, o in doc.objects.items() if (o.data.get("animation") or {}).get("strips")]
    assert "glider" in doc.objects and layered
    owners = ["glider", "skin_leg_rig", *layered]
    frames = range(0, 97, 5)
    before = {f: evaluate(doc, f / doc.fps) for f in frames}
    patch, stats = bake_patch(doc, owners, 0, 96, step=5)
    doc.apply_patch(patch)
    assert doc.problems() == []
    assert "follow_path" not in doc.objects["glider"].data
    assert not (doc.objects[layered[0]].data.get("animation") or {}).get("strips")
    for f in frames:
        pose = evaluate(doc, f / doc.fps)
        for oid in owners:
            np.testing.assert_allclose(pose.objects[oid].world_matrix, before[f].objects[oid].world_matrix, atol=1e-9)
            if oid in pose.armatures:
                np.testing.assert_allclose(pose.armatures[oid].world_matrix, before[f].armatures[oid].world_matrix,
                                           atol=1e-9)
    glider_curves = [c for c in doc.curves.values() if c.target.startswith("glider/location")]
    assert len(glider_curves) == 3 and all(len(c) == 21 for c in glider_curves)  # 0, 5, ..., 95 and 96


def test_bake_then_reduce():
    doc = load_project(EXAMPLES / "showcase.animproj")
    patch, stats = bake_patch(doc, ["glider"], 0, 96, step=1, reduce_error=0.01)
    assert stats.keys_after < stats.keys_before and stats.max_error <= 0.01 * (1 + 1e-9)
    with pytest.raises(ValueError, match="end comes before the start"):
        bake_patch(doc, ["glider"], 10, 5)
    with pytest.raises(ValueError, match="step"):
        bake_patch(doc, ["glider"], 0, 5, step=0)


def test_curves_smoothed_together_equal_each_alone():
    a, _ = _noisy_curve(target="o/location[0]")
    b = a.replace(target="o/location[1]", values=a.values[::-1].copy())
    short = Curve.from_arrays("o/location[2]", key_ids=["x", "y", "z", "w"], times=[0.0, 0.1, 0.2, 0.3],
                              values=[0.0, 1.0, 0.0, 1.0])
    together = smooth_curves({"a": a, "b": b, "s": short}, "gaussian", fps=FPS, sigma_frames=2.0)
    for cid, c in (("a", a), ("b", b), ("s", short)):
        alone = smooth_curves({cid: c}, "gaussian", fps=FPS, sigma_frames=2.0)[cid]
        np.testing.assert_allclose(together[cid].values, alone.values, rtol=0, atol=1e-12)
