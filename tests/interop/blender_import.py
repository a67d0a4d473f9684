"""Run inside Blender 3.4 (``blender -b --factory-startup --python-exit-code 1 --python blender_import.py
-- OUT.json FILE.glb ...``): import each glTF file into an empty scene with Blender's own importer and
record, for every object that came from an animeditor node, its world translation at every frame
of the imported animation (converted back from Blender's Z-up to glTF's Y-up). For every armature
object: its bone count and, at every frame, each posed bone's head in world space
(``arm.matrix_world @ pose_bone.head``, keyed by the bone's animeditor extras name); for every mesh
deformed by an armature modifier, at three frames (``SKIN_FRAMES`` of the frame range), its
depsgraph-evaluated vertices in world space. All positions are converted the same way. Any
exception exits with code 1."""

import json
import sys

import numpy

# Debian's Blender 3.4 glTF importer still uses np.bool, which numpy 1.24 removed.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

import bpy  # noqa: E402

SKIN_PARTS = 8
SKIN_FRAMES = (0, 3, 6)     # eighths of the frame range where skinned vertices are recorded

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
    armatures, skinned = {}, {}
    for obj in bpy.data.objects:
        key = str(obj.get("animeditor", {}).get("id", obj.name)) if obj.get("animeditor") else obj.name
        if obj.type == "ARMATURE":
            armatures[key] = {"name": obj.name, "bone_count": len(obj.data.bones), "heads": {}}
        elif obj.type == "MESH" and any(m.type == "ARMATURE" and m.object is not None for m in obj.modifiers):
            skinned[key] = {"name": obj.name, "frames": [], "vertices": []}
    skin_frames = sorted({first + (last - first) * k // SKIN_PARTS for k in SKIN_FRAMES})
    for frame in frames:
        scene.frame_set(frame)
        for obj in bpy.data.objects:
            info = obj.get("animeditor")
            if info is None:
                continue
            x, y, z = obj.matrix_world.translation
            objects[str(info["id"])].setdefault("world_translation", []).append([x, z, -y])
        for entry in armatures.values():
            arm = bpy.data.objects[entry["name"]]
            for pose_bone in arm.pose.bones:
                extras = pose_bone.get("animeditor")
                bone = str(extras["bone"]) if extras is not None and "bone" in extras else pose_bone.name
                x, y, z = arm.matrix_world @ pose_bone.head
                entry["heads"].setdefault(bone, []).append([x, z, -y])
        if frame in skin_frames:
            depsgraph = bpy.context.evaluated_depsgraph_get()
            for entry in skinned.values():
                evaluated = bpy.data.objects[entry["name"]].evaluated_get(depsgraph)
                mesh = evaluated.to_mesh()
                world = evaluated.matrix_world
                points = []
                for v in mesh.vertices:
                    x, y, z = world @ v.co
                    points.append([x, z, -y])
                evaluated.to_mesh_clear()
                entry["frames"].append(frame)
                entry["vertices"].append(points)
    results[path] = {"result": sorted(outcome), "frames": frames, "objects": objects,
                     "actions": len(actions), "armatures": armatures, "skinned": skinned}
with open(out_path, "w") as f:
    json.dump(results, f)
