"""Meshes and mesh animation: triangle meshes, procedural primitives, morph targets and keyed states.

``mesh`` (the immutable :class:`Mesh` every importer produces), ``primitives`` (shapes without an
asset file), ``morph`` (blend shapes: base + Σ wₖ·Δₖ), ``morph_sequence`` (keyed mesh states),
``morph_objects`` (morph objects in a document: settings, weights, checks), ``morph_shapes``
(procedural shapes of one topology).

May import: numpy, ``core.curves`` and the core's top-level modules. Imported by: io (mesh files,
glTF), render and the gui's panels.
"""
