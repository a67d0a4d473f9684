"""Playback and the transport bar (Blender's Timeline header): buttons, frame fields, the record toggle.

``playback`` (:class:`Playback`: wall-clock playback forwards and backwards, loop, stop, steps and
jumps), ``transport_bar`` (:class:`TransportBar`: jump to start/end, previous/next key, play reverse, play,
stop, the current-frame, start and end fields, fps, loop and the auto-key record toggle),
``glyphs`` (the buttons' painted icons), ``range_edits`` (the undoable frame-range and fps edits the
fields push).

May import: ``gui.keys``, ``gui.fields`` (the frame fields are its number fields), ``gui``'s top-level
modules, core. Imported by: ``gui.app`` (the main window
owns the Playback and puts the bar along its bottom).
"""
