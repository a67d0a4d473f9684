"""Path animation: spline paths, following a path, and motion paths.

``spline_path`` (polylines, Catmull-Rom and cubic Bezier in 3-D, arc length), ``follow_path``
(an object placed on a path object by its animatable ``path_progress``, a property of
``core.properties``; its pose modifier is listed by ``core.pose_modifiers``), ``motion_path`` (an
object's world-space trajectory over a frame range, through ``core.evaluate``).

May import: numpy, ``core.rotation`` and the core's top-level modules (``follow_path`` neither
``core.evaluate`` nor ``core.pose_modifiers``, which import it). Imported by:
``core.pose_modifiers``, io (project files, glTF), render.
"""
