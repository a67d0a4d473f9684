"""The rotation inspector and the interpolation lab: one orientation three ways, six ways between two.

``rotation_inspector`` (Euler, matrix and quaternion pages of the active object, with the gimbal),
``rotation_pages``, ``rotation_fields``, ``rotation_view_state``, ``gimbal_view`` (the Euler rings),
``interpolation_lab`` and its ``scheme_panel``, ``quaternion_calculator``, ``rotation_comparison``
(quaternions versus matrices, measured), ``bindings`` (the inspector's key-binding table: I keys the
shown rotation).

May import: ``gui``'s top-level modules, render (pure-numpy views), core. Imported by: ``gui.app``.
"""
