"""The dope sheet (Blender's Dope Sheet / timeline): every animated channel as a row of keys.

``dope_sheet`` (the widget), ``canvas`` (the key area's mouse and keyboard tools), ``paint`` (its
painting), ``channels`` (the channel list), ``rows`` (the rows: ``gui.keys.channel_rows``' curve rows
plus one per rotation track; the row index and key caches), ``view`` (view state: time axis,
scrolling), ``track_keys`` (rotation-track keys in the key tools: transforms, delete, select all,
copy and paste), ``bindings`` (its key table).

May import: ``gui.keys``, ``gui``'s top-level modules, core. Imported by: ``gui.app``.
"""
