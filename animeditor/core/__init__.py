"""The animation model and its math: stdlib + numpy only (signals: ``core.signals``) (no Qt, OpenGL, trimesh, Pillow)."""
