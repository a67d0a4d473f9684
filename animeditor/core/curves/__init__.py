"""F-curves: keys, their Bezier handles, evaluation and pure edits.

``curve`` (the immutable :class:`Curve` and :class:`Key`), ``curve_eval`` (vectorised sampling with
Blender 3.4's semantics, at the edges too: exact cycle seams, a key's value within 1e-4 frames of it,
so sampling takes the document's fps), ``bezier_eval`` / ``bezier_inverse`` (segments, x(s) = t solved and
tabulated), ``bezier_handles`` / ``bezier_smoothing`` (Blender's derived handles), ``easing``
(Penner's equations as Blender evaluates them), ``packed_curves`` (many curves at one time: the
per-frame path of ``core.evaluate``), ``edits`` (pure edits: new curves from old, ids kept),
``reference`` (a plain scalar evaluator, the semantics to read; the fast paths are tested against it),
``reduce`` (keyframe reduction: the fewest Bezier keys within an error, Schneider's fit), ``smooth``
(zero-phase Butterworth and Gaussian smoothing of keys).

May import: numpy and the core's top-level modules (``vocabulary``, ``target``, ``signals``).
Imported by: the rest of ``core`` (document, evaluation, rotation, mesh) and every layer above.
"""
