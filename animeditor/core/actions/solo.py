"""One action alone: the document as if that action were its only animation.

``solo_document(document, action_id)`` keeps the objects (without their clip layers and active
actions) and makes the action's channels (stored and live, ``action.action_channels``) the
document's own, over the action's frame range. ``animeditor sample --action NAME`` samples it; the
glTF export writes one animation per action from it.
"""

from __future__ import annotations

from animeditor.core.actions.action import action_channels
from animeditor.core.document import Document
from animeditor.core.scene_object import with_data


def solo_document(document: Document, action_id: str) -> Document:
    action = document.actions[action_id]
    curves, tracks = action_channels(document, action_id)
    objects = {}
    for oid, obj in document.objects.items():
        if "animation" in obj.data:
            obj = with_data(obj, animation=None)
        objects[oid] = obj
    return Document.from_parts(fps=document.fps, frame_range=action.frame_range, objects=objects, curves=curves,
                               rotation_tracks=tracks, assets=document.assets, view=document.view,
                               path=document.path)
