"""Changing an object's or a bone's rotation mode as an editor command: the animation is converted.

Every place that changes a rotation mode (the properties panel, the bone panel, the rotation
inspector) calls :func:`convert_rotation`: it converts the keys with
``core.rotation.conversion.convert_rotation_mode`` (the existing key times, keys added only where the
orientation would otherwise drift by more than 0.1°; or, with the "bake every frame" preference, a
key on every frame), pushes one undo step and tells :data:`status_listeners` (the main window's
status bar) "Converted Airplane to Quaternion: 65 keys (62 added), largest error 0.03°".
:data:`preferences` holds the bake option (the inspector's "Bake every frame" check box).

May import: ``core``, ``gui.commands``, ``gui.context``. Imported by ``gui.panels``, ``gui.inspector``, ``gui.app``.
"""

from __future__ import annotations

import math
from typing import Callable

from animeditor.core.channel_flags import owner_name
from animeditor.core.rotation.conversion import ConversionReport, convert_rotation_mode
from animeditor.core.skeleton.edits import owner_value
from animeditor.gui.commands import push_patch
from animeditor.gui.context import EditorContext


class RotationModePreferences:
    """``bake_every_frame``: key every frame when converting (off: keep the keys, add only where needed)."""

    bake_every_frame: bool = False


preferences = RotationModePreferences()
status_listeners: list[Callable[[str], None]] = []


def mode_label(mode: str) -> str:
    """"Quaternion", "Euler XYZ (intrinsic)", "Euler xyz (extrinsic)"."""
    if mode == "quaternion":
        return "Quaternion"
    return f"Euler {mode} ({'intrinsic' if mode.isupper() else 'extrinsic'})"


def report_message(document, owner: str, report: ConversionReport) -> str:
    """The status-bar sentence for a conversion."""
    how = "every frame baked" if report.baked else f"{report.added} added"
    return (f"Converted {owner_name(document, owner)} to {mode_label(report.to_mode)}: "
            f"{report.keys} key{'s' * (report.keys != 1)} ({how}), "
            f"largest error {math.degrees(report.max_error_rad):.2g}°")


def _tell(message: str) -> None:
    for listener in list(status_listeners):
        try:
            listener(message)
        except RuntimeError:  # its window was closed
            status_listeners.remove(listener)


def convert_rotation(ctx: EditorContext, owner: str, mode: str, *, bake: bool | None = None) -> ConversionReport | None:
    """Convert ``owner``'s rotation (an object id or ``"<armature>/bones[<bone>]"``) to ``mode`` in one
    undo step, keeping its animation (``bake`` None: the preference). Returns the report (None when the
    mode is already ``mode``, or the conversion is refused: a locked rotation channel, said to the
    listeners)."""
    document = ctx.document
    if owner_value(document, owner).rotation_mode == mode:
        return None
    bake = preferences.bake_every_frame if bake is None else bool(bake)
    try:
        patch, report = convert_rotation_mode(document, owner, mode, bake=bake)
    except ValueError as exc:
        _tell(str(exc)[0].upper() + str(exc)[1:])
        return None
    push_patch(ctx.undo_stack, document, patch,
               f"Convert rotation of {owner_name(document, owner)} to {mode_label(mode)}")
    _tell(report_message(document, owner, report))
    return report


__all__ = ["RotationModePreferences", "convert_rotation", "mode_label", "preferences", "report_message",
           "status_listeners"]
