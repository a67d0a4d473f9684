"""The animation model and its math: stdlib + numpy + psygnal only (no Qt, OpenGL, trimesh, Pillow)."""
