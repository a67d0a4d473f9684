"""Pose modifiers: per-kind steps that derive properties from other evaluated properties.

Evaluation first writes every curve into its property; then each modifier may rewrite an object's
values (a follow-path binding turns ``path_progress`` into ``location`` and a rotation). Modifiers
see and change ``values[object_id][property]`` (writable arrays).

This module assembles the list the evaluator runs, explicitly: the built-in modifiers, named here
(:data:`BUILTIN_POSE_MODIFIERS`: follow-path), then any added with :func:`register_pose_modifier`
(extensions, tests), in registration order. ``core.evaluate`` imports this module, so a document
evaluated anywhere gets the built-in modifiers without its caller importing anything; the modifiers'
modules import neither this module nor the evaluator.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from animeditor.core.paths.follow_path import apply_follow_paths

PoseModifier = Callable[[object, float, dict[str, dict[str, np.ndarray]]], None]

BUILTIN_POSE_MODIFIERS: tuple[PoseModifier, ...] = (apply_follow_paths,)
_REGISTERED: list[PoseModifier] = []


def register_pose_modifier(modifier: PoseModifier) -> PoseModifier:
    """Add a modifier ``f(document, time_s, values)``, run after the built-in ones (usable as a
    decorator; registering one twice, or a built-in one, changes nothing)."""
    if modifier not in BUILTIN_POSE_MODIFIERS and modifier not in _REGISTERED:
        _REGISTERED.append(modifier)
    return modifier


def registered_may_act(document) -> bool:
    """Whether a registered (not built-in) modifier may change anything in ``document``: a modifier
    says so by a ``may_act(document) -> bool`` attribute (the editor's pending values: only while a
    value is pending); one without it always may."""
    return any(getattr(m, "may_act", None) is None or m.may_act(document) for m in _REGISTERED)


def pose_modifiers() -> tuple[PoseModifier, ...]:
    """The modifiers evaluation runs, in order: the built-in ones, then the registered ones."""
    return BUILTIN_POSE_MODIFIERS + tuple(_REGISTERED)


def apply_pose_modifiers(document, time_s: float, values: dict[str, dict[str, np.ndarray]]) -> None:
    """Run every modifier in order."""
    for modifier in pose_modifiers():
        modifier(document, time_s, values)
