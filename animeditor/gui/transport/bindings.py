"""The transport bar's key-binding table (``gui.keymap``): keys that work while the mouse is over the bar.

The playback keys that work everywhere (Space, Shift+Ctrl+Space, Left/Right, Up/Down,
Shift+Left/Right) are the window's (``gui.app.bindings``). Over the bar: Esc stops playback and puts
the playhead back where it started (Blender's Esc during playback), Shift+R toggles the record button
and Shift+L the loop. ``TransportBar.run_command`` runs these.
Imports only ``gui.keymap``.
"""

from __future__ import annotations

from animeditor.gui.keymap import Binding, KeyTable, register

TABLE = register(KeyTable("timeline", "Timeline (transport bar)", [
    Binding("stop", ("Escape",), "Stop playback and go back to the frame it started from"),
    Binding("toggle_auto_key", ("Shift+R",), "Auto keying on / off (the record button)"),
    Binding("toggle_loop", ("Shift+L",), "Loop playback on / off"),
]))
