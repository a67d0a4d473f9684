"""Number fields as Blender's, shared by every panel that edits numbers.

- ``number_field``: :class:`NumberField` (drag to scrub, click or Enter to type an expression,
  Ctrl+wheel, the keyframe context menu, colours by animation state, tooltips naming the property);
- ``bindings``: the ``"properties"`` key-binding table (``I`` over a field keys that property...);
- ``pending``: values edited with auto-key off, shown (fields, viewport) until the frame changes;
- ``state``: a property's field state (keyed, animated, changed, locked).

May import ``gui``'s top level (``context``, ``keymap``, ``object_commands``), ``gui.keys`` and the
model; imported by the panels, the inspector, the viewport (for pending values) and ``gui.app``.
The expression parser itself is pure: ``core.expressions``.
"""

from animeditor.gui.fields.number_field import NumberField, new_merge_id

__all__ = ["NumberField", "new_merge_id"]
