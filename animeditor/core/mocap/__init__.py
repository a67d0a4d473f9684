"""Motion-capture clean-up on a document: reduce, smooth, bake and clean channels, each one patch.

``tracks`` (quaternion rotation tracks reduced to fewer slerp keys within an angle, and smoothed on
the sign-aligned quaternion), ``edits`` (the document-level patches the editor and the CLI share:
:func:`~animeditor.core.mocap.edits.reduce_patch`, :func:`~animeditor.core.mocap.edits.smooth_patch`,
which channels a selection means, locked channels left alone), ``clean`` (keys that change
nothing, constant channels), ``bake`` (what pose modifiers and clip layers do to an object's
channels, keyed every N frames, optionally reduced). The per-curve kernels are
``core.curves.reduce`` and ``core.curves.smooth``.

May import: numpy and the rest of ``core`` (curves, rotation, skeleton, actions, document, evaluate).
Imported by: ``gui.keys.mocap_commands`` and ``cli.reduce``.
"""
