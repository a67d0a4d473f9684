"""Pose modifiers: per-kind steps that derive properties from other evaluated properties.

Evaluation first writes every curve into its property; then each modifier may rewrite an object's
values (a follow-path binding turns ``path_progress`` into ``location`` and a rotation). Modifiers
run in registration order and see and change ``values[object_id][property]`` (writable arrays).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

PoseModifier = Callable[[object, float, dict[str, dict[str, np.ndarray]]], None]
_MODIFIERS: list[PoseModifier] = []


def register_pose_modifier(modifier: PoseModifier) -> PoseModifier:
    """Add a modifier ``f(document, time_s, values)`` (usable as a decorator)."""
    if modifier not in _MODIFIERS:
        _MODIFIERS.append(modifier)
    return modifier


def apply_pose_modifiers(document, time_s: float, values: dict[str, dict[str, np.ndarray]]) -> None:
    """Run every registered modifier in order."""
    for modifier in _MODIFIERS:
        modifier(document, time_s, values)
