"""Channel toggles as editor commands: mute, lock and hide, each change one undo step.

The channel lists of the dope sheet and the curve editor (their icons) call :func:`toggle_channel_flag`
with the channels of a row: one channel's key (``("curves", id)``), a target path or an owner (an
object group: all its channels, see ``core.channel_flags.resolve_channels``). A toggle turns the flag
on for all of them unless all have it on already, then off, as Blender's group toggles do.
:func:`visible_curve_ids` is what the curve editor draws (hidden curves left out).

May import: ``core``, ``gui.commands``, ``gui.context``. Imported by the key editors and the menus.
"""

from __future__ import annotations

from typing import Iterable

from animeditor.core.channel_flags import FLAG_LABELS, FLAGS, channel_name, channel_value, owner_name, \
    resolve_channels, set_channel_flags
from animeditor.core.document import Document
from animeditor.core.target import parse_target
from animeditor.gui.commands import push_patch
from animeditor.gui.context import EditorContext

_OFF_LABELS = {"mute": "Unmute", "lock": "Unlock", "hide": "Show"}


def flag_state(document: Document, targets: Iterable, flag: str) -> bool | None:
    """True when every channel ``targets`` names has ``flag`` on, False when none has, None when mixed
    (or there is no channel)."""
    _check(flag)
    states = {bool(getattr(channel_value(document, k), flag)) for k in resolve_channels(document, targets)}
    return states.pop() if len(states) == 1 else None


def _check(flag: str) -> None:
    if flag not in FLAGS:
        raise ValueError(f"a channel flag is one of {', '.join(FLAGS)}; got {flag!r}")


def _what(document: Document, keys: list) -> str:
    if len(keys) == 1:
        return channel_name(document, keys[0])
    owners = set()
    for k in keys:
        try:
            owners.add(parse_target(channel_value(document, k).target).owner)
        except ValueError:
            owners.add(None)
    if len(owners) == 1 and None not in owners:
        return f"{owner_name(document, owners.pop())} ({len(keys)} channels)"
    return f"{len(keys)} channels"


def set_channel_flag(ctx: EditorContext, targets: Iterable, flag: str, on: bool) -> bool:
    """Set ``flag`` of the channels ``targets`` names to ``on`` in one undo step ("Mute Ball · Location Z").
    Returns whether anything changed."""
    _check(flag)
    document = ctx.document
    keys = resolve_channels(document, list(targets))
    patch = set_channel_flags(document, keys, **{flag: bool(on)})
    if not patch:
        return False
    verb = FLAG_LABELS[flag] if on else _OFF_LABELS[flag]
    push_patch(ctx.undo_stack, document, patch, f"{verb} {_what(document, list(patch))}")
    return True


def toggle_channel_flag(ctx: EditorContext, targets: Iterable, flag: str) -> bool:
    """Toggle ``flag`` of the channels ``targets`` names (on unless all are on) in one undo step with a
    readable label. Returns the new state."""
    targets = list(targets)
    on = flag_state(ctx.document, targets, flag) is not True
    set_channel_flag(ctx, targets, flag, on)
    return on


def visible_curve_ids(document: Document, curve_ids: Iterable[str]) -> list[str]:
    """``curve_ids`` without the hidden curves (what the curve editor draws)."""
    return [cid for cid in curve_ids if cid in document.curves and not document.curves[cid].hide]


__all__ = ["flag_state", "set_channel_flag", "toggle_channel_flag", "visible_curve_ids"]
