"""Rules the code keeps but no other test guarded (each found by breaking it on purpose)."""

import json
import math

import numpy as np
import pytest

from animeditor.core import vocabulary as V
from animeditor.core.curves import easing
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.rotation.interpolation import slerp_frame
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.errors import ProjectError
from animeditor.io.project.load import load_project, loads_project
from animeditor.io.project.save import save_project


def _minimal(**over):
    raw = {"format": "animeditor-project", "format_version": 1, "fps": 24, "frame_range": [0, 48],
           "objects": {}, "curves": {}}
    raw.update(over)
    return json.dumps(raw)


def test_a_frame_range_ending_before_it_starts_is_a_problem_at_frame_range():
    with pytest.raises(ProjectError) as info:
        loads_project(_minimal(frame_range=[10, 5]))
    assert [p.path for p in info.value.problems] == ["frame_range"]
    assert "end ≥ start" in str(info.value)


def test_an_elastic_keys_period_survives_save_and_load(tmp_path):
    doc = Document(fps=24)
    doc.apply_patch({
        ("objects", "o"): SceneObject("O"),
        ("curves", "c"): Curve.from_keys("o/location[0]", [
            Key("a", 0.0, 0.0, interp="elastic", easing="ease_out", amplitude=0.5, period_s=0.3125),
            Key("b", 1.0, 1.0, interp="linear")]),
    })
    save_project(doc, tmp_path / "e.animproj")
    curve = load_project(tmp_path / "e.animproj").curves["c"]
    assert curve.period_s[0] == 0.3125 and curve.amplitude[0] == 0.5
    np.testing.assert_array_equal(curve.sample(np.linspace(0, 1, 25)), doc.curves["c"].sample(np.linspace(0, 1, 25)))


@pytest.mark.parametrize("shortest", [True, False])
def test_slerp_frames_are_unit_length(shortest):
    rng = np.random.default_rng(3)
    q0 = rng.normal(size=(500, 4)) * rng.uniform(0.01, 100, size=(500, 1))
    q1 = rng.normal(size=(500, 4)) * rng.uniform(0.01, 100, size=(500, 1))
    q1[:10] = -q0[:10] * 3.0  # opposite hemispheres: the long way round when not shortest
    q1[10:20] = q0[10:20]     # equal: Ω = 0
    a, tangent, omega, b = slerp_frame(q0, q1, shortest)
    for q in (a, b):
        np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-12)
    moving = omega > 0  # for q1 = q0 there is no direction to go: the tangent is zero and unused
    np.testing.assert_allclose(np.linalg.norm(tangent[moving], axis=-1), 1.0, atol=1e-12)
    t = rng.uniform(0, 1, size=500)
    arc = np.cos(t * omega)[:, None] * a + np.sin(t * omega)[:, None] * tangent
    np.testing.assert_allclose(np.linalg.norm(arc, axis=-1), 1.0, atol=1e-12)


def _blender_elastic_in_out(t01, begin, change, amplitude, period):
    """BLI_easing_elastic_ease_in_out with duration 1, written out by hand from Blender's source."""
    time = t01 * 2.0 - 1.0
    if period == 0.0:
        period = 0.3 * 1.5
    f = 1.0
    if amplitude == 0.0 or amplitude < abs(change):
        s = period / 4.0
        f = amplitude / abs(change) if amplitude else 0.0
        if abs(time) < abs(s):
            lam = abs(time) / abs(s)
            f = f * lam + (1.0 - lam)
        amplitude = change
    else:
        s = period / (2.0 * math.pi) * math.asin(change / amplitude)
    if time < 0.0:
        return -0.5 * f * amplitude * 2.0 ** (10.0 * time) * math.sin((time - s) * 2.0 * math.pi / period) + begin
    return 0.5 * f * amplitude * 2.0 ** (-10.0 * time) * math.sin((time - s) * 2.0 * math.pi / period) + change + begin


def test_elastic_ease_in_out_with_the_default_period_equals_blenders_closed_form():
    value = float(easing.ease(V.ELASTIC, V.EASE_IN_OUT, 0.45, 0.0, 1.0, amplitude=0.8, period=0.0))
    assert value == pytest.approx(_blender_elastic_in_out(0.45, 0.0, 1.0, 0.8, 0.0), abs=1e-12)
    assert value == pytest.approx(0.035694, abs=5e-7)
    # and through a curve: a key whose period is 0 takes Blender's default, 0.45 of the segment
    curve = Curve.from_keys("o/location[0]", [Key("a", 0.0, 0.0, interp="elastic", easing="ease_in_out",
                                                  amplitude=0.8, period_s=0.0),
                                              Key("b", 2.0, 1.0, interp="linear")])
    assert float(curve.sample(np.array([0.9]))[0]) == pytest.approx(value, abs=1e-12)
    for t in (0.1, 0.3, 0.5, 0.62, 0.9):
        assert float(easing.ease(V.ELASTIC, V.EASE_IN_OUT, t, 0.0, 1.0, amplitude=0.8, period=0.0)) == \
            pytest.approx(_blender_elastic_in_out(t, 0.0, 1.0, 0.8, 0.0), abs=1e-12)
