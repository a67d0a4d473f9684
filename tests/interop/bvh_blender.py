"""Run inside Blender 3.4 (``blender -b --factory-startup --python-exit-code 1 --python bvh_blender.py
-- OUT.json FILE.bvh ...``): import each BVH file into an empty scene with Blender's own importer
(``bpy.ops.import_anim.bvh``, native rotation order, its default Y-up conversion) and record every
pose bone's BVH joint frame at every frame of the motion, in the file's own Y-up axes: Blender's
evaluated ``pose_bone.matrix`` with its axis conversion C and the bone's rest rotation undone,
``C⁻¹ · pose_bone.matrix · rest_rotation⁻¹ · C`` (the importer makes each bone's pose
rest⁻¹·R·rest and then rotates the armature's rest by C). BVH frame i is Blender frame 1 + i.

Debian's Blender 3.4 opens BVH files with mode 'rU', which its Python 3.11 refuses: the importer's
``open`` is wrapped to drop the 'U'. Any exception exits with code 1."""

import builtins
import json
import sys

import bpy  # noqa: E402
from bpy_extras.io_utils import axis_conversion  # noqa: E402
import io_anim_bvh.import_bvh as import_bvh  # noqa: E402


def _open(path, mode="r", *args, **kwargs):
    return builtins.open(path, mode.replace("U", ""), *args, **kwargs)


import_bvh.open = _open

args = sys.argv[sys.argv.index("--") + 1:]
out_path, files = args[0], args[1:]
results = {}
conversion = axis_conversion(from_forward="-Z", from_up="Y").to_4x4()
undo = conversion.inverted()
for path in files:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    outcome = bpy.ops.import_anim.bvh(filepath=path, rotate_mode="NATIVE")
    assert outcome == {"FINISHED"}, outcome
    arm = next(o for o in bpy.data.objects if o.type == "ARMATURE")
    action = arm.animation_data.action
    first, last = (int(round(v)) for v in action.frame_range)
    bones = {}
    for frame in range(first, last + 1):
        scene.frame_set(frame)
        for pb in arm.pose.bones:
            rest = pb.bone.matrix_local.to_3x3().to_4x4()
            m = undo @ arm.matrix_world @ pb.matrix @ rest.inverted() @ conversion
            bones.setdefault(pb.name, []).append([m[r][c] for r in range(4) for c in range(4)])
    results[path] = {"first_frame": first, "frames": last - first + 1, "bones": bones,
                     "rotation_modes": {pb.name: pb.rotation_mode for pb in arm.pose.bones}}
with open(out_path, "w") as f:
    json.dump(results, f)
