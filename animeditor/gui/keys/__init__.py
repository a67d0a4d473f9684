"""Key editing shared by the dope sheet and the curve editor (neither imports the other).

``actions`` (key actions: the pure core edits wrapped as undo commands), ``clipboard`` (the key
copy buffer), ``menus`` (the Key menu's interpolation, easing, handle and extrapolation entries),
``diamonds`` / ``legend`` / ``theme`` (drawing keys, their colours), ``time_ruler`` (frames ↔ pixels),
``euler_filter_command`` (Key ▸ Euler Filter), ``channel_rows`` (the object and channel rows both
editors list), ``transform`` (the one key-transform engine behind both editors' drags, G and S),
``units`` (Euler rotations shown in degrees: the curve editor and the properties panel),
``channel_flags`` (mute / lock / hide toggles of channels and object groups as undo steps),
``mocap_commands`` / ``mocap_dialogs`` (Key ▸ Reduce…, Smooth…, Bake…, Clean Keys…, Clean Channels…).

May import: ``gui``'s top-level modules (commands, selection), core. Imported by: ``gui.dope_sheet``,
``gui.curve_editor``, ``gui.app``.
"""
