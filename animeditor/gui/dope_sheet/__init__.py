"""The dope sheet (Blender's Dope Sheet / timeline): every animated channel as a row of keys.

``dope_sheet`` (the widget), ``canvas`` (the key area's mouse and keyboard tools), ``paint`` (its
painting), ``channels`` (the channel list), ``rows`` (the row index and key caches; the rows come from ``gui.keys.channel_rows``), ``view`` (view state:
time axis, scrolling).

May import: ``gui.keys``, ``gui``'s top-level modules, core. Imported by: ``gui.app``.
"""
