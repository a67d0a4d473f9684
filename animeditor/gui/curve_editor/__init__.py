"""The curve editor (Blender's Graph Editor) on a pyqtgraph plot.

``curve_editor`` (the widget: follows the selected objects / bones and frames them), ``tool``
(select, drag keys and handles, box select; key drags, G, S and R through ``gui.keys.transform``,
with X / Y constraints, typed amounts and the live readout), ``rotate`` (R's edit: handles turned on
screen), ``bindings`` (its key-binding table), ``keys`` (its commands and keyboard), ``plot``
(pyqtgraph pieces forwarding events), ``layers`` (curve paths, keys and handles as graphics items),
``display`` (display units and densely sampled paths), ``preview`` / ``concat`` (fast drag
previews), ``framing`` (Home / F / a selection change), ``channels`` (the channel list with its
mute / lock / hide / solo toggles), ``tracks`` (quaternion rotation tracks drawn as their W X Y Z
components, read-only).

May import: ``gui.keys``, ``gui``'s top-level modules, core. Imported by: ``gui.app``.
"""
