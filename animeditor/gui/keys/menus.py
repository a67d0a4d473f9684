"""Menus for the selected keys (interpolation, easing, handle type, extrapolation), as in Blender's
Key menu; the dope sheet and the curve editor use them for their context menus and toolbars."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from PySide6.QtWidgets import QMenu, QWidget

from animeditor.core import vocabulary as V
from animeditor.gui.context import EditorContext
from animeditor.gui.keys import actions as key_actions

INTERPOLATION_TITLES = {
    "constant": "Constant", "linear": "Linear", "bezier": "Bezier", "sine": "Sinusoidal",
    "quad": "Quadratic", "cubic": "Cubic", "quart": "Quartic", "quint": "Quintic", "expo": "Exponential",
    "circ": "Circular", "back": "Back", "bounce": "Bounce", "elastic": "Elastic",
}
EASING_TITLES = {"auto": "Automatic Easing", "ease_in": "Ease In", "ease_out": "Ease Out", "ease_in_out": "Ease In and Out"}
HANDLE_TITLES = {"free": "Free", "aligned": "Aligned", "vector": "Vector", "auto": "Automatic",
                 "auto_clamped": "Auto Clamped"}
EXTRAPOLATION_TITLES = {"constant": "Constant", "linear": "Linear", "cycle": "Cycle",
                        "cycle_offset": "Cycle with Offset", "ping_pong": "Ping Pong"}


def interpolation_menu(parent: QWidget, ctx: EditorContext) -> QMenu:
    menu = QMenu("Interpolation", parent)
    for name in ("constant", "linear", "bezier"):
        menu.addAction(INTERPOLATION_TITLES[name],
                       lambda n=name: key_actions.set_interpolation(ctx, n))
    menu.addSection("Easing")
    for name in V.EASING_INTERPOLATIONS:
        menu.addAction(INTERPOLATION_TITLES[name],
                       lambda n=name: key_actions.set_interpolation(ctx, n))
    return menu


def easing_menu(parent: QWidget, ctx: EditorContext) -> QMenu:
    menu = QMenu("Easing", parent)
    for name in V.EASINGS:
        menu.addAction(EASING_TITLES[name], lambda n=name: key_actions.set_easing(ctx, n))
    return menu


def handle_type_menu(parent: QWidget, ctx: EditorContext) -> QMenu:
    menu = QMenu("Handle Type", parent)
    for name in ("free", "aligned", "vector", "auto", "auto_clamped"):
        menu.addAction(HANDLE_TITLES[name],
                       lambda n=name: key_actions.set_handle_type(ctx, n))
    return menu


def extrapolation_menu(parent: QWidget, ctx: EditorContext) -> QMenu:
    menu = QMenu("Extrapolation", parent)
    for name in V.EXTRAPOLATIONS:
        menu.addAction(EXTRAPOLATION_TITLES[name],
                       lambda n=name: key_actions.set_extrapolation(ctx, n, n))
    for side, title in (("before", "Before First Key"), ("after", "After Last Key")):
        sub = menu.addMenu(title)
        for name in V.EXTRAPOLATIONS:
            before, after = (name, None) if side == "before" else (None, name)
            sub.addAction(EXTRAPOLATION_TITLES[name],
                          lambda b=before, a=after: key_actions.set_extrapolation(ctx, b, a))
    return menu


@dataclass(frozen=True)
class KeyMenuActions:
    """What a key editor's Copy / Paste / Delete / Select All do, each ``f(ctx)``; ``selected(ctx)``:
    whether there are selected keys for Copy and Delete, ``pasteable(ctx)``: whether the clipboard
    holds any.
    The defaults are the curve keys' (``gui.keys.actions``); the dope sheet's also take rotation
    tracks' keys (``gui.dope_sheet.track_keys``)."""

    copy: Callable = key_actions.copy_selected_keys
    paste: Callable = key_actions.paste_keys
    delete: Callable = key_actions.delete_selected_keys
    selected: Callable = lambda ctx: bool(key_actions.selected_keys_by_curve(ctx.document, ctx.selection))  # noqa: E731
    pasteable: Callable = lambda ctx: bool(ctx.clipboard)  # noqa: E731
    select_all: Callable = key_actions.select_all_keys


def key_context_menu(parent: QWidget, ctx: EditorContext,
                     actions: KeyMenuActions = KeyMenuActions()) -> QMenu:
    """The right-click menu of a key editor: settings of the selected keys, clipboard, delete."""
    menu = QMenu(parent)
    has_keys = bool(key_actions.selected_keys_by_curve(ctx.document, ctx.selection))
    for build in (interpolation_menu, easing_menu, handle_type_menu):
        sub = build(menu, ctx)
        sub.setEnabled(has_keys)
        menu.addMenu(sub)
    menu.addMenu(extrapolation_menu(menu, ctx))
    menu.addSeparator()
    any_keys = actions.selected(ctx)
    copy = menu.addAction("Copy Keys", lambda: actions.copy(ctx))
    copy.setEnabled(any_keys)
    paste = menu.addAction("Paste Keys at Playhead", lambda: actions.paste(ctx))
    paste.setEnabled(actions.pasteable(ctx))
    delete = menu.addAction("Delete Keys", lambda: actions.delete(ctx))
    delete.setEnabled(any_keys)
    menu.addSeparator()
    menu.addAction("Select All Keys", lambda: actions.select_all(ctx))
    return menu
