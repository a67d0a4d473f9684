"""The animation model and its math: stdlib + numpy only (no Qt, OpenGL, trimesh, Pillow).

Top level: ``document`` (the one mutable root), ``evaluate`` (the document's values at a time),
``evaluate_range`` (object and bone transforms at many times in one pass),
``target`` (target paths), ``scene_object``, ``properties`` (what an object can animate),
``pose_modifiers`` (derived properties), ``vocabulary`` (enumerations and their codes), ``signals``
(the model's signals; replaces psygnal, whose import cost start-up time). Subpackages, one per
concept: ``curves``, ``rotation``, ``mesh``, ``texture``, ``paths``.

May import: the standard library and numpy, nothing else of animeditor. Imported by every layer.
"""
