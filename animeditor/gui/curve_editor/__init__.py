"""The curve editor (Blender's Graph Editor) on a pyqtgraph plot.

``curve_editor`` (the widget), ``tool`` (select, drag keys and handles, box select, G and S: key drags, G and S through
``gui.keys.transform``), ``keys`` (its
keyboard), ``plot`` (pyqtgraph pieces forwarding events), ``layers`` (curve paths, keys and handles
as graphics items), ``display`` (display units and densely sampled paths), ``preview`` / ``concat``
(fast drag previews), ``framing`` (Home / F), ``channels`` (the channel list).

May import: ``gui.keys``, ``gui``'s top-level modules, core. Imported by: ``gui.app``.
"""
