"""BVH motion capture in and out: a file's skeleton as an armature, its motion as one action, and back.

Modules: ``reader`` (the whole file checked and parsed: joints, channels, the motion block as one
(frames, channels) array, parsed vectorised; ``BvhFormatError`` names file and line), ``importer``
(a read file as a ``Document``: bones from the joints, Euler curves in each joint's own channel
order or quaternion tracks, root/position curves, the action named after the file), ``writer`` (an
armature's action baked to the BVH frame grid, channel order per joint from its rotation mode).

May import: ``core``, ``io.project`` (saving) and ``io``'s top-level modules. Imported by: the cli
and the gui.
"""
