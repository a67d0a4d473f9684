"""Run inside Blender 3.4: ``blender -b --factory-startup --python blender_actions.py -- OUT.glb OUT.json``.

Builds the scene the issue describes (a parent cube and a child cube, each with its own action; a
shape-keyed plane beside them with a key action; a quaternion-rotated cube), exports it with the glTF
exporter's default settings (Blender writes one glTF animation per action), and records every
object's world location at a few frames (Y-up, as glTF) for comparison with animeditor's import.
"""

import json
import sys

import bpy
from mathutils import Vector

out_glb, out_json = sys.argv[sys.argv.index("--") + 1:][:2]
scene = bpy.context.scene
for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj, do_unlink=True)
scene.frame_start, scene.frame_end = 1, 48


def cube(name, location):
    bpy.ops.mesh.primitive_cube_add(size=0.5, location=location)
    obj = bpy.context.active_object
    obj.name = name
    return obj


parent = cube("Parent", (0.0, 0.0, 0.0))
child = cube("Child", (2.0, 0.0, 0.0))
child.parent = parent
turner = cube("Turner", (-2.0, 0.0, 0.0))
turner.rotation_mode = "QUATERNION"
for obj, path, keys in ((parent, "location", [(1, (0, 0, 0)), (48, (0, 3, 0))]),
                        (child, "location", [(1, (2, 0, 0)), (24, (2, 0, 2)), (48, (2, 0, 0))]),
                        (turner, "rotation_quaternion", [(1, (1, 0, 0, 0)), (48, (0.7071068, 0, 0, 0.7071068))])):
    obj.animation_data_create()
    obj.animation_data.action = bpy.data.actions.new(f"{obj.name}Action")
    for frame, value in keys:
        setattr(obj, path, value)
        obj.keyframe_insert(path, frame=frame)
    for fc in obj.animation_data.action.fcurves:
        for kp in fc.keyframe_points:
            kp.interpolation = "LINEAR"
bpy.ops.mesh.primitive_plane_add(size=1.0, location=(0.0, 3.0, 0.0))
plane = bpy.context.active_object
plane.name = "Shaped"
plane.shape_key_add(name="Basis")
key = plane.shape_key_add(name="Lift")
for v in key.data:
    v.co.z += 1.0
key.value = 0.0
key.keyframe_insert("value", frame=1)
key.value = 1.0
key.keyframe_insert("value", frame=48)
for fc in plane.data.shape_keys.animation_data.action.fcurves:
    for kp in fc.keyframe_points:
        kp.interpolation = "LINEAR"

bpy.ops.export_scene.gltf(filepath=out_glb)   # the exporter's defaults
record = {"fps": scene.render.fps, "frame_start": scene.frame_start, "frames": {}}
for frame in (1, 12, 24, 36, 48):
    scene.frame_set(frame)
    entry = {}
    for obj in (parent, child, turner):
        x, y, z = obj.matrix_world.translation
        entry[obj.name] = {"location": [x, z, -y],       # Z-up to glTF's Y-up
                           "rotation": list(obj.matrix_world.to_quaternion())}
    entry["Shaped"] = {"weight": plane.data.shape_keys.key_blocks["Lift"].value}
    record["frames"][str(frame)] = entry
with open(out_json, "w") as f:
    json.dump(record, f)
