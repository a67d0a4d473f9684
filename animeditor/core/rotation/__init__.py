"""Rotation: quaternions, Euler angles, matrices, their conversions and interpolation.

``quaternion`` (algebra on (..., 4) (w, x, y, z) arrays), ``euler`` (all 24 scipy sequences),
``matrix`` (3×3/4×4 rotations), ``gimbal`` (how near an Euler rotation is to gimbal lock),
``interpolation`` (slerp, nlerp, squad and the naive schemes), ``quaternion_keys`` / ``track``
(keyed quaternion tracks; a track keeps its checked segment table), ``packed_tracks`` (every track
of a document sampled at a time, or at many times, at once), ``conversion`` (an object's rotation animation to another mode),
``edits`` (reading and setting an orientation at a time; key edits of a track: delete, retime, merge), ``euler_filter`` (continuous keyed
Euler angles), ``interpolation_compare`` (the lab's six schemes), ``operation_counts`` / ``costs``
(quaternions versus matrices, counted and measured).

May import: numpy, ``core.curves``, the core's top-level modules and (``conversion``, ``edits``: a
bone's rotation) ``core.skeleton``. Imported by: ``core.paths``,
``core.evaluate``, io (glTF), render and the gui's inspector and key actions.
"""
