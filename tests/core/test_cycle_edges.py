"""Time at the edges, against Blender 3.4: cycle seams and the 1e-4-frame key snap.

Blender maps a time beyond a cycling side in float32 frames (``fcm_cycles_time``): a time a whole
number of periods from the cycling end has ``cyct == 0`` and lands on that end key (``ping_pong``:
after an odd number of periods on the other end). Then ``fcurve_eval_keyframes_interpolate`` gives
a key's own value for a time inside the key range within 1e-4 frames of it
(``BKE_fcurve_bezt_binarysearch_index_ex(..., 0.0001, &exact)``). These cases put times on the
seams (whole frames at and around them: 15, 25, 30, 40, 70, -5, -10, -15, ...), on the keys'
images in every cycle, 2^-14 frames (inside the band) and 1.5e-4 frames (outside) either side of
them, and 2^-17 frames off a seam (not on it), for every cycling mode on each side and the
interpolations constant, linear, Bezier and two easings. Every evaluation path (the reference,
one time, sorted and shuffled batches, dense/tabulated batches, the packed frame, ``evaluate``)
is compared with Blender's answers at 24, 23.976 and 30 fps (Blender's answers are in frames, so
the same for any fps; ours take seconds and the fps).

Blender's answers are committed in ``data/blender_cycle_edges.json`` and checked without Blender;
regenerate them with Blender installed (the same variable as ``test_blender_fcurves``)::

    ANIMEDITOR_REGEN_BLENDER=1 python -m pytest tests/core/test_cycle_edges.py -m blender
"""

from __future__ import annotations

import json
import os
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from animeditor.core.curves import reference
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.curves.curve_eval import DEFAULT_FPS
from animeditor.core.curves.packed_curves import PackedCurves
from tests.core import test_blender_fcurves as oracle

FIXTURE = Path(__file__).parent / "data" / "blender_cycle_edges.json"
FPS_VALUES = (24.0, 23.976, 30.0)
TOLERANCE = 1e-6  # Blender's float32, relative to max(1, the curve's scale, |value|)
CYCLING = ("cycle", "cycle_offset", "ping_pong")
SIDES = [(m, m) for m in CYCLING] + [("cycle", "ping_pong"), ("ping_pong", "cycle_offset"),
                                      ("cycle_offset", "cycle"), ("constant", "cycle"), ("ping_pong", "constant"),
                                      ("cycle_offset", "linear"), ("linear", "ping_pong")]
INTERPS = [("constant", "auto"), ("linear", "auto"), ("bezier", "auto"), ("sine", "ease_in_out"), ("quad", "ease_out")]
IN_BAND, OUT_OF_BAND, OFF_SEAM = 2.0 ** -14, 1.5e-4, 2.0 ** -17


def f32(x: float) -> float:
    """Rounded onto a grid float32 holds exactly for |x| < 128 (Blender's frames are float32)."""
    return float(np.round(x * 2.0 ** 17) / 2.0 ** 17)


def edge_frames(key_frames) -> list[float]:
    """Whole frames across seven periods on each side; every key's image in each cycle with its
    in-band and out-of-band neighbours; seams 2^-17 frames off."""
    first, last = key_frames[0], key_frames[-1]
    period = last - first
    out = {float(f) for f in range(int(np.floor(first - 4 * period)), int(np.ceil(last + 6 * period)) + 1)}
    for k in range(-4, 7):
        for x in key_frames:
            image = x + k * period
            for d in (0.0, IN_BAND, -IN_BAND, OUT_OF_BAND, -OUT_OF_BAND):
                out.add(f32(image + d))
        seam = last + k * period
        out.update((f32(seam + OFF_SEAM), f32(seam - OFF_SEAM)))
    return sorted(out)


def all_cases() -> list[dict]:
    key_sets = {
        "0-5-10": ([0.0, 5.0, 10.0], [0.0, 5.0, 10.0]),        # the issue's keys (period 10, rise 10)
        "uneven": ([3.0, 8.0, 10.5, 16.0], [1.0, -2.0, 4.0, 3.0]),  # period 13, a first key off 0
    }
    out = []
    for set_name, (frames, values) in key_sets.items():
        for interp, easing in INTERPS:
            keys = [oracle.key(f, v, interp, easing) for f, v in zip(frames, values)]
            for before, after in SIDES:
                out.append(dict(name=f"{set_name}-{interp}-{before}-{after}", keys=keys, before=before, after=after,
                                smoothing="none", frames=edge_frames(frames)))
    return out


def to_curve(spec, fps: float) -> Curve:
    keys = [Key(id=f"k{i}", time_s=k["frame"] / fps, value=k["value"], interp=k["interp"], easing=k["easing"],
                handle_left_type=k["types"][0], handle_right_type=k["types"][1], back=k["back"],
                amplitude=k["amplitude"], period_s=k["period"] / fps)
            for i, k in enumerate(spec["keys"])]
    return Curve.from_keys(spec["name"], keys, extrapolation_before=spec["before"],
                           extrapolation_after=spec["after"], auto_smoothing=spec["smoothing"])


def allowed(spec, curve: Curve, blender: np.ndarray) -> np.ndarray:
    """TOLERANCE of the curve's scale, plus (far out on a linear side) the drift of Blender's float32
    slope, as ``test_blender_fcurves.compare`` allows (measured in frames: the same at any fps)."""
    heights = np.concatenate([curve.values, curve.handle_left[:, 1], curve.handle_right[:, 1]])
    at_24 = to_curve(spec, oracle.FPS)
    drift = oracle._float32_slope_drift(at_24, np.array(spec["frames"]) / oracle.FPS)
    return TOLERANCE * (np.maximum(max(1.0, float(np.abs(heights).max())), np.abs(blender)) + drift)


def paths(curve: Curve, t: np.ndarray, fps: float) -> dict[str, np.ndarray]:
    """Our values at times ``t`` (seconds, sorted) by every path but the packed frame."""
    reps = 256 * len(curve) // len(t) + 1
    shuffle = np.random.default_rng(len(t)).permutation(len(t))
    shuffled = np.empty(len(t))
    shuffled[shuffle] = curve.sample(t[shuffle], fps=fps)
    return {
        "reference": np.array(reference.sample_many(curve, t, fps)),
        "single": np.array([float(curve.sample(x, fps=fps)) for x in t.tolist()]),
        "sorted batch": curve.sample(t, fps=fps),
        "shuffled batch": shuffled,
        "dense": curve.sample(np.repeat(t, reps), fps=fps)[::reps],
    }


def check(specs, answers) -> int:
    """Every path at every fps against Blender's answers; returns the number of values compared."""
    compared = 0
    for fps in FPS_VALUES:
        curves = [to_curve(s, fps) for s in specs]
        packed = PackedCurves(curves, fps=fps)
        frames = sorted({f for s in specs for f in s["frames"]})
        packed_at = {f: packed.sample_at(f / fps) for f in frames}
        for i, (spec, curve, answer) in enumerate(zip(specs, curves, answers)):
            blender = np.array(answer["values"])
            t = np.array(spec["frames"]) / fps
            got = paths(curve, t, fps)
            got["packed"] = np.array([packed_at[f][i] for f in spec["frames"]])
            limit = allowed(spec, curve, blender)
            for path, values in got.items():
                bad = np.flatnonzero(~(np.abs(values - blender) <= limit))
                assert not bad.size, (f"{spec['name']} at {fps} fps, {path}: frames "
                                      f"{[spec['frames'][j] for j in bad[:8]]} give {values[bad[:8]].tolist()}, "
                                      f"Blender {blender[bad[:8]].tolist()}")
                compared += values.size
    return compared


# ----------------------------------------------------------------------------- tests
@pytest.mark.blender
@pytest.mark.skipif(shutil.which("blender") is None, reason="blender is not installed (apt-get install blender)")
def test_cycle_edges_match_blender(tmp_path):
    """Blender 3.4 run now gives the committed answers, value for value (so every path, checked
    against them by the fixture test, agrees with Blender itself); regenerating checks every path
    against the new answers first."""
    specs = all_cases()
    answers = oracle.run_blender(specs, tmp_path)
    if os.environ.get("ANIMEDITOR_REGEN_BLENDER") != "1":
        committed = _fixture_answers(specs)
        assert len(answers) == len(committed)
        for spec, live, kept in zip(specs, answers, committed):
            live_values = [float(np.float32(v)) for v in live["values"]]
            assert live_values == kept["values"], spec["name"]
        return
    compared = check(specs, answers)
    print(f"{len(specs)} curves, {compared} values vs Blender at cycle seams and key bands", file=sys.stderr)
    if os.environ.get("ANIMEDITOR_REGEN_BLENDER") == "1":
        FIXTURE.write_text(json.dumps({"blender": "3.4", "cases_sha256": oracle.cases_digest(specs),
                                       "answers": [{"values": oracle._float32_text(a["values"])} for a in answers]},
                                      separators=(",", ":")) + "\n")


def _fixture_answers(specs):
    data = json.loads(FIXTURE.read_text())
    assert data["cases_sha256"] == oracle.cases_digest(specs), \
        "the case generator changed; regenerate the fixture (see module docstring)"
    return oracle._exact(data["answers"])


def test_cycle_edges_match_blender_fixture():
    specs = all_cases()
    assert check(specs, _fixture_answers(specs)) > 100_000


def test_the_issue_values():
    """Constant keys 0/5/10 at frames 0/5/10, ``cycle`` both sides: Blender gives 5, 5, 10, 10, 10 at
    frames 15, 25, 30, 40, 70, and 10 at 10 - 2^-14 (the key's value within 1e-4 frames)."""
    specs = all_cases()
    answers = _fixture_answers(specs)
    (i, spec), = [(i, s) for i, s in enumerate(specs) if s["name"] == "0-5-10-constant-cycle-cycle"]
    blender = dict(zip(spec["frames"], answers[i]["values"]))
    frames = [15.0, 25.0, 30.0, 40.0, 70.0, -5.0, -10.0, -15.0, 10.0 - 2.0 ** -14, 10.0 - f32(1.5e-4)]
    expect = [5.0, 5.0, 10.0, 10.0, 10.0, 5.0, 0.0, 5.0, 10.0, 5.0]
    assert [blender[f] for f in frames] == expect
    for fps in FPS_VALUES:
        curve = to_curve(spec, fps)
        t = np.array(frames) / fps
        assert curve.sample(t, fps=fps).tolist() == expect
        assert [float(curve.sample(x, fps=fps)) for x in t.tolist()] == expect
        assert reference.sample_many(curve, t, fps) == expect
        packed = PackedCurves([curve], fps=fps)
        assert [float(packed.sample_at(x)[0]) for x in t.tolist()] == expect


def test_cases_cover_every_mode_and_interpolation():
    specs = all_cases()
    for side in ("before", "after"):
        assert {s[side] for s in specs} >= set(CYCLING)
    assert {k["interp"] for s in specs for k in s["keys"]} == {i for i, _ in INTERPS}
    frames = set(all_cases()[0]["frames"])
    assert {15.0, 25.0, 30.0, 40.0, 70.0, -5.0, -10.0, -15.0, 10.0 - IN_BAND, f32(10.0 + OUT_OF_BAND)} <= frames


def test_document_evaluation_uses_the_documents_fps():
    """``evaluate`` and ``sample_channels`` snap in the document's frames: 1.5e-4 frames at 24 fps is
    0.75e-4 frames at 12 fps (snapped) and 1.875e-4 at 30 (not)."""
    from animeditor.core.document import Document
    from animeditor.core.evaluate import evaluate, sample_channels
    from animeditor.core.scene_object import SceneObject

    t = 0.5 - 1.5e-4 / 24  # just before a key at 0.5 s
    for fps, expect in ((24.0, 0.0), (12.0, 2.0), (30.0, 0.0), (DEFAULT_FPS, 0.0)):
        doc = Document(fps=fps)
        curve = Curve.from_arrays("a/location[0]", key_ids=["a", "b", "c"], times=[0.0, 0.5, 1.0],
                                  values=[0.0, 2.0, 4.0], interp=[0, 0, 0])
        doc.apply_patch({("objects", "a"): SceneObject("A"), ("curves", "x"): curve})
        assert evaluate(doc, t).channels["a/location[0]"] == expect, fps
        assert sample_channels(doc, [t])["a/location[0]"].tolist() == [expect], fps
