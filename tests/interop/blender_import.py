"""Run inside Blender 3.4 (``blender -b --factory-startup --python-exit-code 1 --python blender_import.py
-- OUT.json FILE.glb ...``): import each glTF file into an empty scene with Blender's own importer and
record, for every object that came from an animeditor node, its world translation at every frame
of the imported animation (converted back from Blender's Z-up to glTF's Y-up). Any exception exits
with code 1."""

import json
import sys

import numpy

# Debian's Blender 3.4 glTF importer still uses np.bool, which numpy 1.24 removed.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

import bpy  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:]
out_path, files = args[0], args[1:]
results = {}
for path in files:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = 24
    outcome = bpy.ops.import_scene.gltf(filepath=path)
    first, last = scene.frame_start, scene.frame_end
    actions = [a for a in bpy.data.actions]
    if actions:
        first = min(int(a.frame_range[0]) for a in actions)
        last = max(int(a.frame_range[1]) for a in actions)
    objects = {}
    for obj in bpy.data.objects:
        info = obj.get("animeditor")
        if info is None:
            continue
        objects[str(info["id"])] = {"name": obj.name, "type": obj.type, "shape_keys": (
            [k.name for k in obj.data.shape_keys.key_blocks] if getattr(obj.data, "shape_keys", None) else [])}
    frames = list(range(first, last + 1))
    for frame in frames:
        scene.frame_set(frame)
        for obj in bpy.data.objects:
            info = obj.get("animeditor")
            if info is None:
                continue
            x, y, z = obj.matrix_world.translation
            objects[str(info["id"])].setdefault("world_translation", []).append([x, z, -y])
    results[path] = {"result": sorted(outcome), "frames": frames, "objects": objects,
                     "actions": len(actions)}
with open(out_path, "w") as f:
    json.dump(results, f)
