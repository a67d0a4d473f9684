"""Blender-side half of the F-curve oracle: build F-curves from a JSON description, report Blender's answers.

Run inside Blender 3.4 (one process for all curves):

    blender -b --factory-startup --python-exit-code 1 --python fcurve_oracle.py -- IN.json OUT.json

IN.json: {"cases": [{"keys": [{"co": [frame, value], "handle_left": [f, v], "handle_right": [f, v],
"handle_left_type": "AUTO_CLAMPED", "handle_right_type": ..., "interpolation": "BEZIER",
"easing": "AUTO", "back": .., "amplitude": .., "period": ..}, ...], "extrapolation": "CONSTANT",
"auto_smoothing": "NONE", "seed_keys": null | [keys with AUTO_CLAMPED types first], "cycles": null | {"mode_before": "REPEAT", "mode_after": "NONE"},
"frames": [...]}, ...]}
OUT.json: {"blender_version": "3.4.1", "results": [{"handle_left": [[f, v], ...],
"handle_right": [...], "values": [...]}, ...]} after ``fcurve.update()``, values by
``fcurve.evaluate(frame)``.
"""

import json
import sys

import bpy


def set_keys(fcurve, keys):
    for point, key in zip(fcurve.keyframe_points, keys):
        point.co = key["co"]
        point.interpolation = key["interpolation"]
        point.easing = key["easing"]
        point.back = key["back"]
        point.amplitude = key["amplitude"]
        point.period = key["period"]
        point.handle_left_type = key["handle_left_type"]
        point.handle_right_type = key["handle_right_type"]
        point.handle_left = key["handle_left"]
        point.handle_right = key["handle_right"]
        # keyframe_points.add selects everything; keep it so (it decides how aligned handles follow).
        point.select_control_point = point.select_left_handle = point.select_right_handle = True


def build(action, index, case):
    fcurve = action.fcurves.new(data_path='["oracle_%d"]' % index, index=0)
    fcurve.keyframe_points.add(len(case["keys"]))
    set_keys(fcurve, case["seed_keys"] or case["keys"])
    fcurve.extrapolation = case["extrapolation"]
    fcurve.auto_smoothing = case["auto_smoothing"]
    if case["cycles"]:
        modifier = fcurve.modifiers.new("CYCLES")
        modifier.mode_before = case["cycles"]["mode_before"]
        modifier.mode_after = case["cycles"]["mode_after"]
        modifier.cycles_before = modifier.cycles_after = 0
    fcurve.update()
    if case["seed_keys"]:
        # Keys given without handles: take what auto-clamped computes, then switch to the real types.
        for point, key in zip(fcurve.keyframe_points, case["keys"]):
            point.handle_left_type = key["handle_left_type"]
            point.handle_right_type = key["handle_right_type"]
        fcurve.update()
    return {
        "handle_left": [list(p.handle_left) for p in fcurve.keyframe_points],
        "handle_right": [list(p.handle_right) for p in fcurve.keyframe_points],
        "values": [fcurve.evaluate(frame) for frame in case["frames"]],
    }


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    if len(argv) != 2:
        raise SystemExit("usage: blender -b --python fcurve_oracle.py -- IN.json OUT.json; got %r" % (argv,))
    with open(argv[0]) as f:
        cases = json.load(f)["cases"]
    action = bpy.data.actions.new("oracle")
    results = [build(action, i, case) for i, case in enumerate(cases)]
    with open(argv[1], "w") as f:
        json.dump({"blender_version": bpy.app.version_string, "results": results}, f)


main()
