"""Path animation: spline paths, following a path, and motion paths.

``spline_path`` (polylines, Catmull-Rom and cubic Bezier in 3-D, arc length), ``follow_path``
(an object placed on a path object by its animatable ``path_progress``; registers its property
and pose modifier), ``motion_path`` (an object's world-space trajectory over a frame range).

May import: numpy, ``core.rotation`` and the core's top-level modules. Imported by:
``core.evaluate``, io (project files, glTF), render.
"""
