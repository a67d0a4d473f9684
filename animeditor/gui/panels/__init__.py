"""Side panels: the outliner, the properties panel and its bone, morph and texture panels.

``outliner`` (objects as a tree, an armature's bones under it), ``properties_panel`` (the active
object's properties and the selected keys, edited numerically), ``bone_panel`` (the active bone's
pose, parent, IK and its armature's display), ``morph_panel`` (morph weights or state), ``flipbook_panel``
(texture, atlas and flipbook settings), ``flipbook_import`` (GIF/APNG or image sequences to atlases).

May import: ``gui``'s top-level modules, render, io (media), core. Imported by: ``gui.app``.
"""
