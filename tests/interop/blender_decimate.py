"""Run inside Blender 3.4: ``blender -b --factory-startup --python blender_decimate.py -- IN.json OUT.json``.

IN.json: ``{"jobs": [{"frame0": F, "values": [v per frame], "error": E}, ...]}``: each job is one
F-curve keyed on every frame from F (Bezier, auto-clamped handles, as an imported mocap clip is),
decimated by the Graph Editor's ``bpy.ops.graph.decimate(mode='ERROR', remove_error_margin=E)``.
OUT.json: per job, the keys left (frame, value, handles) and the decimated curve evaluated at every
frame and half-frame from F (``fcurve.evaluate``), and the seconds the operator took.
"""

import json
import sys
import time

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
source, destination = args
jobs = json.load(open(source))["jobs"]
scene = bpy.context.scene
window = bpy.context.window_manager.windows[0]
area = window.screen.areas[0]
area.type = "GRAPH_EDITOR"
region = [r for r in area.regions if r.type == "WINDOW"][0]
results = []
for job in jobs:
    obj = bpy.data.objects.new("decimated", None)
    scene.collection.objects.link(obj)
    action = bpy.data.actions.new("decimated")
    obj.animation_data_create()
    obj.animation_data.action = action
    fcurve = action.fcurves.new("location", index=0)
    values = job["values"]
    frame0 = job["frame0"]
    fcurve.keyframe_points.add(len(values))
    for i, v in enumerate(values):
        key = fcurve.keyframe_points[i]
        key.co = (frame0 + i, v)
        key.interpolation = "BEZIER"
        key.handle_left_type = key.handle_right_type = "AUTO_CLAMPED"
        key.select_control_point = True
    fcurve.update()
    for o in scene.objects:
        o.select_set(o == obj)
    bpy.context.view_layer.objects.active = obj
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.graph.select_all(action="SELECT")
        start = time.perf_counter()
        bpy.ops.graph.decimate(mode="ERROR", remove_error_margin=job["error"])
        seconds = time.perf_counter() - start
    keys = [[k.co[0], k.co[1], k.handle_left[0], k.handle_left[1], k.handle_right[0], k.handle_right[1]]
            for k in fcurve.keyframe_points]
    samples = [fcurve.evaluate(frame0 + 0.5 * j) for j in range(2 * (len(values) - 1) + 1)]
    results.append({"keys": keys, "samples": samples, "seconds": seconds})
    bpy.data.objects.remove(obj)
    bpy.data.actions.remove(action)
json.dump(results, open(destination, "w"))
