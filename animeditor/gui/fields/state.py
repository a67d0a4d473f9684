"""What colour a property's field has: its animation state at the playhead, as Blender's."""

from __future__ import annotations

import numpy as np

from animeditor.core.curves.edits import TIME_EPSILON_S
from animeditor.gui.context import EditorContext
from animeditor.gui.fields.pending import pending_of


def field_state(ctx: EditorContext, target: str) -> str:
    """``"changed"`` (a pending value: changed, not keyed), ``"locked"`` (a locked channel),
    ``"keyed"`` (a key on this frame), ``"animated"`` (keys elsewhere) or ``""`` (not animated)."""
    document = ctx.document
    if pending_of(ctx).get(document, target) is not None:
        return "changed"
    found = document.curve_for(target)
    if found is None:
        return ""
    curve = found[1]
    if getattr(curve, "lock", False):
        return "locked"
    if not len(curve):
        return ""
    if float(np.min(np.abs(curve.times - document.time_s))) <= TIME_EPSILON_S:
        return "keyed"
    return "animated"


__all__ = ["field_state"]
