"""Actions and clip layers: several animations per project, layered and cross-faded.

Modules: ``action`` (``Action``: a named clip of curves and rotation tracks with its frame range;
which of its channels are live in the document, which stored), ``strips`` (an object's clip layers,
``data["animation"]``: its active action and its strips, with their time mapping and blend ramps),
``mixer`` (blending strips the way three.js's ``AnimationMixer`` accumulates clips: weighted linear
for numbers, weighted slerp for quaternions, additive on top), ``layers`` (the strip layer the
evaluator runs before the live curves), ``edits`` (pure patches: create, duplicate, rename, delete,
assign and switch actions, push down, strips, cross-fade), ``solo`` (a document playing one action
alone, for ``sample --action``).

May import: numpy, the standard library, ``core.curves``, ``core.rotation``, ``core.skeleton``,
the core's top-level modules. Imported by ``core.evaluate``, io, gui, cli.
"""
