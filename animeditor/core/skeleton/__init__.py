"""Skeletons: armatures of bones, their poses, skinning and inverse kinematics.

Modules: ``armature`` (``Bone``, ``Armature`` and ``IKSettings`` values read from an armature
object's ``data["armature"]``), ``pose`` (bone local/world matrices at a time, vectorised over the
bones, run by ``core.evaluate``), ``ik`` (two-bone and FABRIK solvers on points), ``ik_pose`` (IK
modifiers applied to a posed armature), ``dual_quaternion``, ``skinning`` (linear blend and
dual-quaternion skinning, weight normalisation), ``skin`` (a mesh object's ``data["skin"]`` as a
value), ``auto_weights`` (weights from bone segments), ``twist`` (the twisted-arm comparison the lab
shows), ``edits`` (pure patches: add/parent/rename/delete bones, add armatures, bind with automatic
weights; it also reads ``core.document``, ``core.target`` and ``core.evaluate``).

May import: numpy, the standard library, ``core.properties``, ``core.scene_object``,
``core.rotation``, ``core.mesh``. Imported by ``core.evaluate``, ``core.document``, io, render, gui.
"""
