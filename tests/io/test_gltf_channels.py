"""glTF samplers from curves: the interpolation mapping, exact tangents, sampling error and jumps,
checked against closed forms and scipy (not against the exporter's own evaluator alone)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.rotation.track import RotationTrack
from animeditor.io.gltf.channels import (
    CUBICSPLINE, JUMP_WIDTH_S, LINEAR, SAMPLE_TOLERANCE, STEP, as_stored, build_sampler, evaluate_keys,
)
from animeditor.io.gltf.motion import euler_rotation_pieces, track_pieces
from animeditor.io.gltf.pieces import curve_pieces, stack_pieces

FPS = 24.0


def _free(i, t, v, left, right):
    return Key(f"k{i}", t, v, handle_left=left, handle_right=right, handle_left_type="free", handle_right_type="free")


def _sampler(curve, t0=0.0, t1=2.0, rest=0.0):
    return build_sampler(stack_pieces([curve_pieces(curve, rest, t0, t1)]), fps=FPS)


def test_constant_keys_become_step_keys_holding_each_value():
    curve = Curve.from_keys("a/location[0]", [Key("a", 0.0, 1.0, interp="constant"), Key("b", 0.5, 3.0, interp="constant"),
                                              Key("c", 1.5, -2.0, interp="constant")])
    keys, fit = _sampler(curve)
    assert keys.interpolation == STEP and fit.method == "exact"
    assert keys.times.tolist() == [0.0, 0.5, 1.5, 2.0]
    assert keys.values[:, 0].tolist() == [1.0, 3.0, -2.0, -2.0]


def test_linear_keys_become_linear_keys():
    curve = Curve.from_keys("a/location[0]", [Key("a", 0.25, 1.0, interp="linear"), Key("b", 1.0, 4.0, interp="linear")])
    keys, fit = _sampler(curve)
    assert keys.interpolation == LINEAR and fit.method == "exact"
    assert keys.times.tolist() == [0.0, 0.25, 1.0, 2.0]   # the frame range's ends hold the end values
    np.testing.assert_allclose(keys.values[:, 0], [1.0, 1.0, 4.0, 4.0], atol=1e-12)


def test_uniform_bezier_becomes_cubicspline_with_the_handle_tangents():
    # Handles at exactly 1/3 and 2/3 of each segment in time: y is a cubic in t, with end slopes
    # 3 (handle - key) / duration.
    curve = Curve.from_keys("a/location[0]", [
        _free(0, 0.0, 0.0, (-0.2, 0.0), (0.2, 0.6)),      # slope 3 · 0.6 / 0.6 = 3
        _free(1, 0.6, 1.0, (0.4, 1.4), (1.0, 0.2)),       # left slope 3 · (1 − 1.4) / 0.6 = −2; right 3 · (−0.8) / 1.2
        _free(2, 1.8, 0.5, (1.4, 0.5), (2.0, 0.5)),
    ])
    keys, fit = _sampler(curve, 0.0, 1.8)
    assert keys.interpolation == CUBICSPLINE and fit.method == "exact"
    np.testing.assert_allclose(keys.times, [0.0, 0.6, 1.8])
    np.testing.assert_allclose(keys.out_tangents[:, 0][:2], [3.0, -2.0], atol=1e-9)
    np.testing.assert_allclose(keys.in_tangents[:, 0][1:], [-2.0, 0.0], atol=1e-9)
    t = np.linspace(0.0, 1.8, 1001)
    np.testing.assert_allclose(evaluate_keys(keys, t)[:, 0], curve.sample(t), atol=1e-12)


def test_quad_easing_is_exactly_cubic_including_its_in_out_middle():
    # quad ease-in-out from 0 to 1 over [0, 1]: 2t² then 1 − 2(1 − t)², slope 2 at the middle.
    curve = Curve.from_keys("a/location[0]", [Key("a", 0.0, 0.0, interp="quad", easing="ease_in_out"),
                                              Key("b", 1.0, 1.0, interp="linear")])
    keys, fit = _sampler(curve, 0.0, 1.0)
    assert keys.interpolation == CUBICSPLINE and fit.method == "exact"
    np.testing.assert_allclose(keys.times, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(keys.in_tangents[1:, 0], [2.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(keys.out_tangents[:2, 0], [0.0, 2.0], atol=1e-9)
    t = np.linspace(0.0, 1.0, 501)
    np.testing.assert_allclose(evaluate_keys(keys, t)[:, 0], np.where(t < 0.5, 2 * t * t, 1 - 2 * (1 - t) ** 2),
                               atol=1e-12)


def test_non_uniform_bezier_and_other_easings_are_sampled_within_the_tolerance():
    curve = Curve.from_keys("a/location[0]", [
        Key("a", 0.0, 0.0, interp="bezier"), Key("b", 0.7, 2.0, interp="elastic", easing="ease_out"),
        Key("c", 1.4, -1.0, interp="sine"), Key("d", 2.0, 0.0)])
    keys, fit = _sampler(curve)
    assert keys.interpolation == LINEAR and fit.method == "sampled"
    t = np.linspace(0.0, 2.0, 20001)
    error = np.abs(evaluate_keys(as_stored(keys), t)[:, 0] - curve.sample(t))
    assert error.max() < 1e-4
    assert fit.max_error <= SAMPLE_TOLERANCE * 1.5
    # Sampling starts on the frame grid: every frame is a key.
    frames = np.arange(0, 49) / FPS
    assert np.all(np.isin(np.round(frames, 12), np.round(keys.times, 12)))


def test_cycle_extrapolation_is_unrolled_exactly_with_its_seam_as_a_narrow_jump():
    curve = Curve.from_keys("a/location[0]", [Key("a", 0.0, 0.0, interp="linear"), Key("b", 0.5, 1.0, interp="linear")],
                            extrapolation_after="cycle")
    keys, fit = _sampler(curve, 0.0, 1.5)
    assert keys.interpolation == LINEAR and fit.method == "exact" and fit.jumps == 2
    t = np.linspace(0.0, 1.5, 3001)
    t = t[np.min(np.abs(t[:, None] - np.array([0.5, 1.0, 1.5])[None, :]), axis=1) > 2e-5]   # off the seams
    np.testing.assert_allclose(evaluate_keys(keys, t)[:, 0], (t % 0.5) / 0.5, atol=1e-9)
    # At a seam Blender's cycle gives the end of the cycle before it; the key there says so too.
    np.testing.assert_allclose(evaluate_keys(keys, [0.5, 1.0, 1.5])[:, 0], [1.0, 1.0, 1.0], atol=1e-12)


def test_a_constant_key_among_moving_components_is_a_jump_of_two_close_keys():
    x = Curve.from_keys("a/location[0]", [Key("a", 0.0, 0.0, interp="constant"), Key("b", 1.0, 5.0)])
    y = Curve.from_keys("a/location[1]", [Key("a", 0.0, 0.0, interp="linear"), Key("b", 2.0, 2.0)])
    keys, fit = build_sampler(stack_pieces([curve_pieces(x, 0.0, 0.0, 2.0), curve_pieces(y, 0.0, 0.0, 2.0)]), fps=FPS)
    assert keys.interpolation == LINEAR and fit.jumps == 1
    before, at = np.flatnonzero(np.isclose(keys.times, 1.0, atol=2e-5))
    assert keys.times[at] == 1.0 and 0 < 1.0 - keys.times[before] <= 1e-5
    np.testing.assert_allclose(keys.values[[before, at]], [[0.0, keys.times[before]], [5.0, 1.0]], atol=1e-12)


def test_euler_curves_are_sampled_into_slerp_keys_scipy_agrees_within_1e4():
    rx = Curve.from_keys("a/rotation_euler[0]", [Key("a", 0.0, 0.0), Key("b", 1.0, 2.5), Key("c", 2.0, -0.5)])
    rz = Curve.from_keys("a/rotation_euler[2]", [Key("a", 0.0, 0.0, interp="linear"), Key("b", 2.0, 4 * math.pi)])
    pieces = euler_rotation_pieces({0: rx, 2: rz}, (0.0, 0.3, 0.0), "ZXY", 0.0, 2.0)
    keys, fit = build_sampler(pieces, fps=FPS, allowed=(STEP,), rotation=True)
    assert keys.interpolation == LINEAR and keys.rotation and fit.method == "sampled"
    stored = as_stored(keys)
    # Oracle: scipy's Euler angles (angles in the order of the letters, uppercase = intrinsic, as
    # ours) and scipy's Slerp of the file's keys.
    t = np.linspace(0.0, 2.0, 4001)
    angles = np.stack([rx.sample(t), np.full_like(t, 0.3), rz.sample(t)], axis=1)
    want = Rotation.from_euler("ZXY", angles)
    got = Slerp(stored.times, Rotation.from_quat(stored.values[:, [1, 2, 3, 0]]))(t)
    assert (want.inv() * got).magnitude().max() < 1e-4
    dots = np.sum(keys.values[1:] * keys.values[:-1], axis=1)
    assert np.all(dots >= 0.0), "rotation keys must be hemisphere-continuous"


def test_slerp_track_is_exact_and_a_long_arc_is_split_into_short_ones():
    half = math.sqrt(0.5)
    track = RotationTrack.from_keys("a/rotation_quaternion", [
        ("a", 0.0, (1, 0, 0, 0), "slerp"), ("b", 1.0, (half, half, 0, 0), "constant"),
        ("c", 1.5, (0.0, 0.0, 1.0, 0.0), "slerp"), ("d", 2.0, (0.5, -0.5, -0.5, -0.5), "slerp")], shortest_arc=False)
    keys, fit = build_sampler(track_pieces(track, 0.0, 2.0), fps=FPS, allowed=(STEP, LINEAR), rotation=True)
    assert keys.interpolation == LINEAR and fit.method == "exact" and fit.jumps == 1
    t = np.linspace(0.0, 2.0, 2001)
    t = t[np.abs(t - 1.5) > 2e-5]
    want = Rotation.from_quat(track.sample(t)[:, [1, 2, 3, 0]])
    got = Slerp(keys.times, Rotation.from_quat(keys.values[:, [1, 2, 3, 0]]))(t)   # scipy takes short arcs
    assert (want.inv() * got).magnitude().max() < 1e-9
    # The last segment (dot −0.5 with the key before: 240° the long way) needed two extra keys.
    assert np.sum((keys.times > 1.5) & (keys.times < 2.0)) == 2


@pytest.mark.parametrize("interp", ["nlerp", "squad"])
def test_nlerp_and_squad_tracks_are_sampled(interp):
    track = RotationTrack.from_keys("a/rotation_quaternion", [
        ("a", 0.0, (1, 0, 0, 0), interp), ("b", 1.0, (0.5, 0.5, 0.5, 0.5), interp), ("c", 2.0, (0, 1, 0, 0), interp)])
    keys, fit = build_sampler(track_pieces(track, 0.0, 2.0), fps=FPS, allowed=(STEP, LINEAR), rotation=True)
    assert fit.method == "sampled"
    t = np.linspace(0.0, 2.0, 4001)
    got = Slerp(keys.times, Rotation.from_quat(as_stored(keys).values[:, [1, 2, 3, 0]]))(t)
    want = Rotation.from_quat(track.sample(t)[:, [1, 2, 3, 0]])
    assert (want.inv() * got).magnitude().max() < 1e-4



def _exact_and_sampled_pieces():
    """Channels whose keys need no jump pair: STEP with a left-continuous seam (a cycle's), exact
    LINEAR and CUBICSPLINE, and sampled Euler rotations."""
    step = Curve.from_keys("a/scale[0]", [Key("a", 0.0, 1.0, interp="constant"), Key("b", 0.4, 2.0, interp="constant"),
                                          Key("c", 0.9, 2.0, interp="constant")],  # seams: left-continuous
                           extrapolation_before="cycle", extrapolation_after="cycle")
    linear = Curve.from_keys("a/location[0]", [Key(f"k{i}", 0.1 * i, math.sin(i), interp="linear") for i in range(12)])
    cubic = Curve.from_keys("a/location[1]", [
        _free(0, 0.0, 0.0, (-0.2, 0.0), (0.2, 0.6)), _free(1, 0.6, 1.0, (0.4, 1.4), (1.0, 0.2)),
        _free(2, 1.8, 0.5, (1.4, 0.5), (2.0, 0.5))])
    euler = {i: Curve.from_keys(f"a/rotation_euler[{i}]", [Key(f"k{j}", 0.25 * j, 0.7 * math.sin(j + i) * (i + 1))
                                                           for j in range(9)]) for i in range(3)}
    return [
        (stack_pieces([curve_pieces(step, 0.0, -1.0, 3.0)]), {}),
        (stack_pieces([curve_pieces(linear, 0.0, 0.0, 1.5)]), {}),
        (stack_pieces([curve_pieces(cubic, 0.0, 0.0, 1.8)]), {}),
        (euler_rotation_pieces(euler, (0.0, 0.0, 0.0), "XYZ", 0.0, 2.0, FPS), {"allowed": (STEP,), "rotation": True}),
    ]


@pytest.mark.parametrize("case", range(4))
def test_keys_assembled_at_once_are_the_key_by_key_loops(case):
    pieces, kw = _exact_and_sampled_pieces()[case]
    fast, fast_fit = build_sampler(pieces, fps=FPS, **kw)
    loop, loop_fit = build_sampler(pieces, fps=FPS, assemble_at_once=False, **kw)
    assert fast.interpolation == loop.interpolation
    np.testing.assert_array_equal(fast.times, loop.times)
    np.testing.assert_array_equal(fast.values, loop.values)
    if fast.interpolation == CUBICSPLINE:
        np.testing.assert_array_equal(fast.in_tangents, loop.in_tangents)
        np.testing.assert_array_equal(fast.out_tangents, loop.out_tangents)
    assert fast_fit == loop_fit
    if case == 0:   # the cycle's seams: the key after each left-continuous seam sits just past it
        assert fast.interpolation == STEP
        np.testing.assert_allclose(fast.times[[5, 7, 9]], np.array([0.9, 1.8, 2.7]) + JUMP_WIDTH_S, rtol=0, atol=1e-12)


def test_euler_rotations_sampled_together_are_each_sampled_alone():
    # The exporter samples every object's Euler rotation in one refinement pass (in batches of
    # channels); each channel must get exactly the keys and the fit it gets sampled alone, whatever
    # its order, its keys, or the batch it lands in.
    from animeditor.io.gltf.motion import sample_rotations

    rng = np.random.default_rng(11)
    pieces = {}
    for k, order in enumerate(["XYZ", "ZXY", "XYZ", "YZX", "XYZ", "ZYX"]):
        n = 6 + 3 * k
        times = np.cumsum(rng.uniform(0.05, 0.3, n))
        curves = {i: Curve.from_keys(f"o{k}/rotation_euler[{i}]",
                                     [Key(f"k{j}", float(t), float(v)) for j, (t, v)
                                      in enumerate(zip(times, np.cumsum(rng.normal(0, 0.6, n))))])
                  for i in range(3) if i != k % 3}   # one angle at rest (no curve)
        pieces[f"o{k}"] = euler_rotation_pieces(curves, (0.0, 0.3, -0.2), order, 0.0, float(times[-1]) + 0.2, FPS)
    for rows, workers in ((2_000, 1), (40, 1), (40, 3)):   # one batch; a batch per channel or two, on threads
        together = sample_rotations(pieces, FPS, rows_per_batch=rows, workers=workers)
        assert set(together) == set(pieces)
        for owner, p in pieces.items():
            alone, alone_fit = build_sampler(p, fps=FPS, allowed=(STEP,), rotation=True)
            batched, batched_fit = together[owner]
            np.testing.assert_array_equal(batched.times, alone.times)
            np.testing.assert_array_equal(batched.values, alone.values)
            assert batched_fit == alone_fit and alone_fit.method == "sampled" and not alone_fit.unmet


def test_a_step_that_raises_stops_the_threaded_sampling():
    # A cancelled export: the progress callback raises in the caller's thread, and the exception
    # comes out of sample_rotations at once (progress is reported in batch order, up to 1).
    from animeditor.io.gltf import motion

    curves = {i: Curve.from_keys(f"o/rotation_euler[{i}]", [Key(f"k{j}", 0.2 * j, math.sin(j + i)) for j in range(8)])
              for i in range(3)}
    pieces = {f"o{k}": euler_rotation_pieces(curves, (0.0, 0.0, 0.0), "XYZ", 0.0, 1.4, FPS) for k in range(12)}
    calls = []

    class Stop(Exception):
        pass

    def step(fraction):
        calls.append(fraction)
        raise Stop

    with pytest.raises(Stop):
        motion.sample_rotations(pieces, FPS, rows_per_batch=1, workers=2, step=step)
    assert len(calls) == 1
    done = motion.sample_rotations(pieces, FPS, rows_per_batch=1, workers=2, step=calls.append)
    assert len(done) == 12 and calls[-1] == 1.0 and calls[1:] == sorted(calls[1:])
