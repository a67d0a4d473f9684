"""Input/output: project files, media (meshes, images, frames), glTF (the only trimesh/Pillow imports).

Subpackages: ``project`` (``.animproj`` load/save), ``gltf`` (glTF 2.0 export and import),
``media`` (mesh and image files in, rendered frames out), ``bvh`` (BVH motion capture in and out). Top level: ``atomic_write`` (files written
whole or not at all).

May import: ``core``, trimesh, Pillow, imageio. Imported by: render, gui, cli.
"""
