"""Input/output: project files, mesh and image loading, glTF, image/video export (the only trimesh/Pillow imports)."""
