"""Blender 3.4 as the oracle for handles and evaluation of F-curves.

One Blender process builds every generated curve (random and hand-picked: all handle types,
interpolations and easings, back/amplitude/period, both auto-smoothing modes, all extrapolations
including Cycles modifiers, handles reaching past their neighbours), runs ``fcurve.update()`` and
reports the handles and ``fcurve.evaluate(frame)``; we compare ``recalc_handles`` and ``sample_curve``
(and the plain reference evaluator, ``core.curves.reference``).

The same answers are committed in ``data/blender_fcurves.json`` and checked without Blender.
Regenerate the fixture with Blender installed::

    ANIMEDITOR_REGEN_BLENDER=1 python -m pytest tests/core/test_blender_fcurves.py -m blender

Blender computes in float32, so inputs are float32-exact numbers and answers agree to float32
rounding: within TOLERANCE (1e-6) in seconds and value units for curves within +-1, and
relatively for larger; errors are measured relative to ``max(1, magnitude)`` (see ``compare``).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from animeditor.core import vocabulary as V
from animeditor.core.curves import reference
from animeditor.core.curves.curve import Curve, Key

FPS = 24.0
TOLERANCE = 1e-6
HERE = Path(__file__).parent
SCRIPT = HERE / "blender_scripts" / "fcurve_oracle.py"
FIXTURE = HERE / "data" / "blender_fcurves.json"
CYCLES_MODE = {"constant": "NONE", "linear": "NONE", "cycle": "REPEAT", "cycle_offset": "REPEAT_OFFSET",
               "ping_pong": "MIRROR"}
EXTRAPOLATIONS = [(b, a) for b in V.EXTRAPOLATIONS for a in V.EXTRAPOLATIONS
                  if {b, a} != {"constant", "linear"}]  # Blender cannot mix those two


def q(x, step):
    """Round to a multiple of a power-of-two step: exact in float32 for our ranges."""
    return float(np.round(np.asarray(x) / step) * step)


# ----------------------------------------------------------------------------- case generation
def key(frame, value, interp="bezier", easing="auto", types=("auto_clamped", "auto_clamped"),
        hl=None, hr=None, back=V.DEFAULT_BACK, amplitude=V.DEFAULT_AMPLITUDE, period=V.DEFAULT_PERIOD_FRAMES,
        missing=False):
    """A key in Blender units: frames, values; handles (frame, value) or None."""
    return dict(frame=frame, value=value, interp=interp, easing=easing, types=list(types), hl=hl, hr=hr,
                back=back, amplitude=amplitude, period=period, missing=missing)


def case(name, keys, before="constant", after="constant", smoothing="none", frames=None, rng=None):
    first, last = keys[0]["frame"], keys[-1]["frame"]
    if frames is None:
        span = max(last - first, 1.0)
        rng = rng or np.random.default_rng(len(keys))
        grid = rng.uniform(first - 1.6 * span, last + 1.6 * span, 32)
        frames = sorted({q(f, 1 / 256) for f in grid} | {k["frame"] for k in keys})
    key_frames = np.array([k["frame"] for k in keys])
    # Blender snaps times within 1e-4 frames of a key onto it; stay clear of that band.
    frames = [f for f in frames if np.min(np.abs(key_frames - f)) == 0 or np.min(np.abs(key_frames - f)) > 2e-3]
    return dict(name=name, keys=keys, before=before, after=after, smoothing=smoothing, frames=frames)


def random_case(rng, index):
    n = int(rng.integers(2, 9))
    gaps = [q(g, 1 / 8) for g in rng.uniform(0.5, 12.0, n - 1)]
    frames = np.cumsum([q(rng.uniform(-10, 10), 1 / 8)] + gaps)
    same_types = rng.random() < 0.6
    keys = []
    for i, frame in enumerate(frames):
        interp = str(rng.choice(V.INTERPOLATIONS, p=_INTERP_WEIGHTS))
        t_l = str(rng.choice(V.HANDLE_TYPES))
        t_r = t_l if same_types else str(rng.choice(V.HANDLE_TYPES))
        gap = gaps[min(i, n - 2)]
        hl = [q(frame - rng.uniform(0, 1.6) * gap, 1 / 64), q(rng.uniform(-3, 3), 1 / 64)]
        hr = [q(frame + rng.uniform(0, 1.6) * gap, 1 / 64), q(rng.uniform(-3, 3), 1 / 64)]
        keys.append(key(float(frame), q(rng.uniform(-2, 2), 1 / 1024), interp, str(rng.choice(V.EASINGS)),
                        (t_l, t_r), hl, hr, back=q(rng.uniform(0, 3), 1 / 64),
                        amplitude=q(rng.choice([0.0, rng.uniform(0, 3)]), 1 / 64),
                        period=q(rng.choice([0.0, rng.uniform(0.5, 10)]), 1 / 64)))
    before, after = EXTRAPOLATIONS[int(rng.integers(len(EXTRAPOLATIONS)))]
    return case(f"random-{index}", keys, before, after, str(rng.choice(V.AUTO_SMOOTHINGS)), rng=rng)


_INTERP_WEIGHTS = np.array([1, 1, 8] + [1] * 10, dtype=float) / 20


def hand_picked_cases():
    rng = np.random.default_rng(7)
    out = [case("peak-0-10-0", [key(0, 0), key(12, 10), key(24, 0)], frames=[f / 4 for f in range(-8, 105)])]
    past = ("free", "free")
    out.append(case("handles-past-neighbours", [
        key(0, 0, types=past, hl=[-5, 0], hr=[30, 2]), key(10, 1, types=past, hl=[-20, -1], hr=[14, 3]),
        key(20, -1, types=("aligned", "aligned"), hl=[3, 0.5], hr=[22, -1.5]), key(26, 0.5, types=past, hl=[25, 0], hr=[27, 0])],
        frames=[q(f, 1 / 64) for f in np.linspace(-3, 29, 160)]))
    for end_interp in ("bezier", "linear", "constant", "sine"):
        ks = [key(0, 1, end_interp, types=("aligned", "free"), hl=[-4, 0.25], hr=[3, 1.5]), key(10, -1),
              key(18, 0.5, end_interp, types=("free", "vector"), hl=[15, 1.25], hr=[21, 0])]
        out.append(case(f"linear-extrapolation-{end_interp}", ks, "linear", "linear"))
    for kind in V.EASING_INTERPOLATIONS:
        ks = [key(6 * i, [0, 1, -0.5, 2, 1.5][i], kind, V.EASINGS[i % 4], back=[1.70158, 0.5, 2.5, 0][i % 4],
                  amplitude=[0.8, 0.25, 3.0, 0.0, 1.0][i], period=[4.1, 0.0, 1.5, 8.0, 2.0][i]) for i in range(5)]
        out.append(case(f"easing-{kind}", ks, frames=[q(f, 1 / 32) for f in np.linspace(-1, 25, 300)]))
    # First key an extreme across the cycle boundary: Blender flattens both ends symmetrically.
    peak_loop = [key(0, 1), key(7, 0), key(15, 0.5), key(24, 1)]
    for smoothing in V.AUTO_SMOOTHINGS:
        out.append(case(f"cyclic-extreme-end-{smoothing}", peak_loop, "cycle", "cycle", smoothing, rng=rng))
    # Every key free to move: the fully cyclic tridiagonal system (auto; auto-clamped on a rising cycle).
    auto_loop = [key(0, 0, types=("auto", "auto")), key(5, 1, types=("auto", "auto")),
                 key(13, -0.75, types=("auto", "auto")), key(24, 0, types=("auto", "auto"))]
    rising = [key(0, 0), key(6, 0.5), key(10, 1.75), key(20, 2.0)]
    for name, ks, mode in (("auto", auto_loop, "cycle"), ("rising", rising, "cycle_offset")):
        for smoothing in V.AUTO_SMOOTHINGS:
            out.append(case(f"full-cycle-{name}-{smoothing}", ks, mode, mode, smoothing, rng=rng))
    # Auto-clamped bounds that lock a handle and later release it (Blender's unlock step), a plateau
    # (zero rise: both bounds zero) and a two-key full cycle (a 1x1 cyclic system).
    frames = [3.125, 12.125, 20.375, 29.25, 39.375, 47.625, 56.25, 56.875]
    heights = [0.27734375, -1.9130859375, -1.4453125, 0.244140625, -0.396484375, -0.6728515625, -0.8427734375,
               -1.87890625]
    out.append(case("cont-accel-unlock", [key(f, v) for f, v in zip(frames, heights)], "linear", "linear",
                    "continuous_acceleration"))
    out.append(case("cont-accel-plateau", [key(0, 1), key(6, 1), key(9, 2), key(15, 1.5), key(20, 1.5)],
                    "linear", "linear", "continuous_acceleration"))
    for smoothing in V.AUTO_SMOOTHINGS:
        out.append(case(f"two-key-cycle-{smoothing}", [key(0, 0, types=("auto", "auto")), key(10, 1, types=("auto", "auto"))],
                        "cycle", "cycle", smoothing))
    loop = [key(0, 0), key(8, 1.5), key(14, -0.5), key(24, 0.25)]
    for before, after in [("cycle", "cycle"), ("cycle_offset", "cycle_offset"), ("ping_pong", "ping_pong"),
                          ("cycle", "constant"), ("ping_pong", "linear"), ("cycle_offset", "cycle"),
                          ("linear", "cycle_offset")]:
        for smoothing in V.AUTO_SMOOTHINGS:
            out.append(case(f"extrapolation-{before}-{after}-{smoothing}", loop, before, after, smoothing, rng=rng))
    for smoothing in V.AUTO_SMOOTHINGS:
        for cyc in (False, True):
            n = 16
            types = [("vector", "vector") if i == 6 else ("auto", "auto") if i % 5 == 3 else ("auto_clamped",) * 2
                     for i in range(n)]
            ks = [key(q(i * 3.5 + rng.uniform(-1, 1), 1 / 8), q(rng.uniform(-2, 2), 1 / 1024), types=types[i],
                      hl=[i * 3.5 - 1, 0], hr=[i * 3.5 + 1, 0]) for i in range(n)]
            ks[10]["types"], ks[10]["hl"], ks[10]["hr"] = ["aligned", "auto"], [ks[10]["frame"] - 1, 0.5], [ks[10]["frame"] + 1, 0]
            ext = "cycle" if cyc else "constant"
            out.append(case(f"long-{smoothing}-{'cyclic' if cyc else 'open'}", ks, ext, ext, smoothing, rng=rng))
    for pair in [("aligned", "aligned"), ("aligned", "auto"), ("vector", "aligned"), ("aligned", "free"),
                 ("auto", "vector"), ("auto_clamped", "free")]:
        ks = [key(0, 0), key(9, 1, types=pair, hl=[4, 1.5], hr=[11, 2.25]), key(15, -1), key(30, 0.5)]
        out.append(case(f"types-{pair[0]}-{pair[1]}", ks))
    out.append(case("one-key", [key(5, 1.25, types=("free", "free"), hl=[4, 1.25], hr=[6, 1.25])], "linear", "linear",
                    frames=[-3.0, 5.0, 9.5]))
    seeded = [key(0, 0), key(6, 2, types=("free", "free"), missing=True), key(12, 1, types=("aligned", "aligned"), missing=True),
              key(20, 3)]
    for smoothing in V.AUTO_SMOOTHINGS:
        out.append(case(f"missing-handles-{smoothing}", seeded, smoothing=smoothing))
    return out


def all_cases():
    rng = np.random.default_rng(20240)
    return hand_picked_cases() + [random_case(rng, i) for i in range(60)]


# ----------------------------------------------------------------------------- conversions
def to_curve(spec) -> Curve:
    keys = []
    for i, k in enumerate(spec["keys"]):
        given = not k["missing"] and k["hl"] is not None
        hl = (k["hl"][0] / FPS, k["hl"][1]) if given else None
        hr = (k["hr"][0] / FPS, k["hr"][1]) if given else None
        keys.append(Key(id=f"k{i}", time_s=k["frame"] / FPS, value=k["value"], interp=k["interp"], easing=k["easing"],
                        handle_left=hl, handle_right=hr, handle_left_type=k["types"][0],
                        handle_right_type=k["types"][1], back=k["back"], amplitude=k["amplitude"],
                        period_s=k["period"] / FPS))
    return Curve.from_keys(spec["name"], keys, extrapolation_before=spec["before"],
                           extrapolation_after=spec["after"], auto_smoothing=spec["smoothing"])


def to_blender(spec) -> dict:
    def bkey(k, seed=False):
        types = ["AUTO_CLAMPED"] * 2 if seed else [t.upper() for t in k["types"]]
        hl = k["hl"] or [k["frame"] - 1, k["value"]]
        hr = k["hr"] or [k["frame"] + 1, k["value"]]
        return dict(co=[k["frame"], k["value"]], handle_left=hl, handle_right=hr, handle_left_type=types[0],
                    handle_right_type=types[1], interpolation=k["interp"].upper(), easing=k["easing"].upper(),
                    back=k["back"], amplitude=k["amplitude"], period=k["period"])

    modes = (spec["before"], spec["after"])
    cyclic = any(m in ("cycle", "cycle_offset", "ping_pong") for m in modes)
    return dict(keys=[bkey(k, False) for k in spec["keys"]],
                seed_keys=[bkey(k, k["missing"]) for k in spec["keys"]] if any(k["missing"] for k in spec["keys"]) else None,
                extrapolation="LINEAR" if "linear" in modes else "CONSTANT",
                auto_smoothing={"none": "NONE", "continuous_acceleration": "CONT_ACCEL"}[spec["smoothing"]],
                cycles=dict(mode_before=CYCLES_MODE[modes[0]], mode_after=CYCLES_MODE[modes[1]]) if cyclic else None,
                frames=spec["frames"])


def run_blender(specs, tmp_path) -> list[dict]:
    src, dst = tmp_path / "cases.json", tmp_path / "answers.json"
    src.write_text(json.dumps({"cases": [to_blender(s) for s in specs]}))
    proc = subprocess.run(["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python", str(SCRIPT),
                           "--", str(src), str(dst)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"blender failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    answers = json.loads(dst.read_text())
    assert answers["blender_version"].startswith("3.4"), answers["blender_version"]
    return answers["results"]


# ----------------------------------------------------------------------------- comparison
def compare(spec, answer) -> dict:
    """Errors of our handles and values against Blender's, absolute and relative to the curve's scale.

    Blender stores and computes in float32 (6e-8 relative) and evaluates Bezier polynomials in the
    power basis, losing a few more bits to cancellation; so errors are measured against
    ``max(1, magnitude)``: absolute for curves within +-1, relative beyond (plus, far out on a linear
    extrapolation, the drift of Blender's float32 slope).
    """
    curve = to_curve(spec)
    got_hl = np.array(answer["handle_left"]) / [FPS, 1.0]
    got_hr = np.array(answer["handle_right"]) / [FPS, 1.0]
    blender = np.array(answer["values"])
    t_s = np.array(spec["frames"]) / FPS
    ours = curve.sample(t_s)
    # Sample densely too, so that all-Bezier curves also go through the tabulated fast path.
    reps = 256 * len(curve) // max(len(t_s), 1) + 1
    dense = curve.sample(np.repeat(t_s, reps))[::reps]
    ours = np.where(np.abs(dense - blender) > np.abs(ours - blender), dense, ours)
    handles = np.concatenate([curve.handle_left, curve.handle_right])
    y_scale = max(1.0, np.abs(curve.values).max(), np.abs(handles[:, 1]).max())
    x_scale = max(1.0, np.abs(handles[:, 0]).max())
    err_v = np.abs(ours - blender)
    allowed = np.maximum(y_scale, np.abs(blender)) + _float32_slope_drift(curve, np.array(spec["frames"]) / FPS)
    row = dict(name=spec["name"], value_error=float(err_v.max()), value_scaled=float((err_v / allowed).max()),
               values_over_tolerance=int((err_v > TOLERANCE).sum()), samples=int(err_v.size))
    if len(curve) > 1:  # Blender leaves a lone key's handles alone
        err_h = np.abs(handles - np.concatenate([got_hl, got_hr]))
        row.update(handle_error=float(err_h.max()),
                   handle_scaled=float(max(err_h[:, 0].max() / x_scale, err_h[:, 1].max() / y_scale)),
                   handles_over_tolerance=int((err_h > TOLERANCE).sum()), coordinates=int(err_h.size))
    return row


def _float32_slope_drift(curve: Curve, t_s: np.ndarray) -> np.ndarray:
    """Linear extrapolation multiplies the float32 rounding of the end key's slope (Blender stores
    handle times in frames as float32: ~4e-6 frames at frame 60) by the distance from the key. Returns
    that drift, in units of TOLERANCE, for samples on a linear side (0 elsewhere)."""
    drift = np.zeros(t_s.shape)
    if len(curve) < 2:
        return drift
    for side, mode in ((0, curve.extrapolation_before), (1, curve.extrapolation_after)):
        if mode != "linear":
            continue
        k = 0 if side == 0 else len(curve) - 1
        x, y = curve.times[k] * FPS, curve.values[k]
        other = curve.times[k + (1 if side == 0 else -1)] * FPS, curve.values[k + (1 if side == 0 else -1)]
        if curve.interp[k] not in (V.CONSTANT, V.LINEAR):
            other = (curve.handle_left if side == 0 else curve.handle_right)[k] * [FPS, 1.0]
        dx, dy = x - other[0], y - other[1]
        if dx == 0:
            continue
        ulp = 2.0 ** -23
        slope_error = (abs(dy / dx) * ulp * (abs(x) + abs(other[0])) + ulp * (abs(y) + abs(other[1]))) / abs(dx)
        outside = t_s < curve.times[0] if side == 0 else t_s > curve.times[-1]
        drift[outside] = 2.0 * slope_error * np.abs(t_s[outside] - curve.times[k]) * FPS / TOLERANCE
    return drift


def check_all(specs, answers) -> dict:
    rows = [compare(s, a) for s, a in zip(specs, answers)]
    bad = [r for r in rows if r["value_scaled"] > TOLERANCE or r.get("handle_scaled", 0.0) > TOLERANCE]
    assert not bad, f"{len(bad)} of {len(rows)} curves differ from Blender:\n" + "\n".join(map(str, bad[:10]))
    summary = {}
    for field in ("value_error", "value_scaled", "handle_error", "handle_scaled"):
        summary[field] = max(r.get(field, 0.0) for r in rows)
    for field in ("values_over_tolerance", "samples", "handles_over_tolerance", "coordinates"):
        summary[field] = sum(r.get(field, 0) for r in rows)
    return summary


# ----------------------------------------------------------------------------- fixture
def cases_digest(specs) -> str:
    return hashlib.sha256(json.dumps(specs, sort_keys=True).encode()).hexdigest()


def _float32_text(x):
    """Blender's float32 answers in their shortest decimal form (read back exactly by ``_exact``)."""
    if isinstance(x, dict):
        return {k: _float32_text(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_float32_text(v) for v in x]
    return float(np.format_float_positional(np.float32(x), unique=True, trim="-"))


def _exact(x):
    if isinstance(x, dict):
        return {k: _exact(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_exact(v) for v in x]
    return float(np.float32(x))


def write_fixture(specs, answers) -> None:
    FIXTURE.write_text(json.dumps({"blender": "3.4", "fps": FPS, "cases_sha256": cases_digest(specs),
                                   "answers": _float32_text(answers)}, separators=(",", ":")) + "\n")


# ----------------------------------------------------------------------------- tests
@pytest.mark.blender
@pytest.mark.skipif(shutil.which("blender") is None, reason="blender is not installed (apt-get install blender)")
def test_matches_blender(tmp_path):
    specs = all_cases()
    answers = run_blender(specs, tmp_path)
    summary = check_all(specs, answers)
    print(f"{len(specs)} curves vs Blender: {summary}", file=sys.stderr)
    if os.environ.get("ANIMEDITOR_REGEN_BLENDER") == "1":
        write_fixture(specs, answers)


def test_matches_blender_fixture():
    specs = all_cases()
    data = json.loads(FIXTURE.read_text())
    assert data["cases_sha256"] == cases_digest(specs), \
        "the case generator changed; regenerate the fixture (see module docstring)"
    summary = check_all(specs, _exact(data["answers"]))
    assert summary["samples"] > 3000 and summary["coordinates"] > 1000


def test_reference_evaluator_matches_blender_fixture():
    """The plain reference evaluator (``core.curves.reference``) agrees with Blender's answers as
    closely as the fast paths do (same measure as ``compare``)."""
    specs = all_cases()
    answers = _exact(json.loads(FIXTURE.read_text())["answers"])
    worst = 0.0
    for spec, answer in zip(specs, answers):
        curve = to_curve(spec)
        t_s = np.array(spec["frames"]) / FPS
        ours = np.array(reference.sample_many(curve, t_s))
        blender = np.array(answer["values"])
        handles = np.concatenate([curve.handle_left, curve.handle_right])
        y_scale = max(1.0, np.abs(curve.values).max(), np.abs(handles[:, 1]).max())
        allowed = np.maximum(y_scale, np.abs(blender)) + _float32_slope_drift(curve, t_s)
        scaled = float((np.abs(ours - blender) / allowed).max())
        assert scaled <= TOLERANCE, (spec["name"], scaled)
        worst = max(worst, scaled)
    assert worst > 0.0  # (Blender's float32 answers are never all exact)


def test_cases_cover_the_vocabulary():
    """The oracle must exercise what it claims to: every interpolation, easing, handle type, mode."""
    specs = all_cases()
    assert {k["interp"] for c in specs for k in c["keys"]} == set(V.INTERPOLATIONS)
    assert {k["easing"] for c in specs for k in c["keys"]} == set(V.EASINGS)
    assert {t for c in specs for k in c["keys"] for t in k["types"]} == set(V.HANDLE_TYPES)
    assert {c["before"] for c in specs} == {c["after"] for c in specs} == set(V.EXTRAPOLATIONS)
    assert {c["smoothing"] for c in specs} == set(V.AUTO_SMOOTHINGS)
    assert any(k["missing"] for c in specs for k in c["keys"])
