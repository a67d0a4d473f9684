"""Clip layers: an object's strips (``data["animation"]["strips"]``), bottom to top.

Each strip plays an action from ``start_s`` (scene seconds), at ``scale`` times its speed,
``repeat`` times over, optionally only the frames ``action_range`` [f0, f1] of the action (default:
the action's frame range); it ramps in over ``blend_in_s`` and out over ``blend_out_s``; its
``mode`` is ``"replace"`` (blended with what is below by its weight) or ``"add"`` (the action's
difference from its first frame added on top, as three.js's additive clips); its influence (0…1)
is the object's keyable property ``strip_influence[<strip name>]``. Outside [start, end] a strip
does nothing. The project file::

    "animation": {"action": "walk", "strips": [
        {"name": "walk", "action": "walk", "start_s": 0.0, "scale": 1.0, "repeat": 2.0,
         "blend_in_s": 0.0, "blend_out_s": 0.5, "mode": "replace"},
        {"name": "run", "action": "run", "start_s": 1.5, "blend_in_s": 0.5, "mode": "replace"}]}
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

STRIP_MODES: tuple[str, ...] = ("replace", "add")


@dataclass(frozen=True, slots=True)
class Strip:
    """One clip layer."""

    name: str
    action: str
    start_s: float = 0.0
    scale: float = 1.0
    repeat: float = 1.0
    action_range: tuple[float, float] | None = None   # frames of the action; None: its frame range
    blend_in_s: float = 0.0
    blend_out_s: float = 0.0
    mode: str = "replace"

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name or any(c in self.name for c in "/[]"):
            raise ValueError(f"strip name {self.name!r} must be a non-empty string without '/', '[' or ']'")
        for field_name in ("start_s", "scale", "repeat", "blend_in_s", "blend_out_s"):
            v = float(getattr(self, field_name))
            if not math.isfinite(v):
                raise ValueError(f"strip {self.name!r}: {field_name} must be finite")
            object.__setattr__(self, field_name, v)
        if self.scale <= 0.0:
            raise ValueError(f"strip {self.name!r}: scale must be > 0; got {self.scale!r}")
        if self.repeat <= 0.0:
            raise ValueError(f"strip {self.name!r}: repeat must be > 0; got {self.repeat!r}")
        if self.blend_in_s < 0.0 or self.blend_out_s < 0.0:
            raise ValueError(f"strip {self.name!r}: blend times must be ≥ 0")
        if self.mode not in STRIP_MODES:
            raise ValueError(f"strip {self.name!r}: mode {self.mode!r} is not one of {', '.join(STRIP_MODES)}")
        if self.action_range is not None:
            f0, f1 = (float(v) for v in self.action_range)
            if not (math.isfinite(f0) and math.isfinite(f1)) or f1 <= f0:
                raise ValueError(f"strip {self.name!r}: action_range [{f0}, {f1}] must have end > start")
            object.__setattr__(self, "action_range", (f0, f1))

    def to_json(self) -> dict:
        out: dict[str, Any] = {"name": self.name, "action": self.action, "start_s": self.start_s}
        for key, default in (("scale", 1.0), ("repeat", 1.0), ("blend_in_s", 0.0), ("blend_out_s", 0.0)):
            if getattr(self, key) != default:
                out[key] = getattr(self, key)
        if self.action_range is not None:
            out["action_range"] = list(self.action_range)
        out["mode"] = self.mode
        return out


def strip_from_json(raw: Mapping) -> Strip:
    rng = raw.get("action_range")
    return Strip(name=raw["name"], action=raw["action"], start_s=raw.get("start_s", 0.0), scale=raw.get("scale", 1.0),
                 repeat=raw.get("repeat", 1.0), action_range=None if rng is None else tuple(rng),
                 blend_in_s=raw.get("blend_in_s", 0.0), blend_out_s=raw.get("blend_out_s", 0.0),
                 mode=raw.get("mode", "replace"))


def strips_of(obj: Any) -> tuple[Strip, ...]:
    """An object's strips, bottom first (ValueError for ones that do not parse)."""
    anim = obj.data.get("animation")
    if not anim:
        return ()
    strips = tuple(strip_from_json(s) for s in anim.get("strips", ()))
    names = [s.name for s in strips]
    if len(set(names)) != len(names):
        raise ValueError("two strips share a name")
    return strips


@dataclass(frozen=True, slots=True)
class StripTiming:
    """Where a strip is in scene time and which part of its action it plays (seconds)."""

    start_s: float
    end_s: float
    action_start_s: float
    cycle_s: float
    scale: float
    blend_in_s: float
    blend_out_s: float

    def action_time(self, t: float) -> float:
        """The action time the strip plays at scene time ``t`` (held at the ends outside)."""
        local = min(max(t, self.start_s), self.end_s) - self.start_s
        played = local * self.scale
        if self.cycle_s <= 0.0:
            return self.action_start_s
        cycles = played / self.cycle_s
        if played > 0.0 and abs(cycles - round(cycles)) < 1e-9 and t >= self.end_s - 1e-12:
            return self.action_start_s + self.cycle_s   # the very end plays the last frame, not the first
        return self.action_start_s + math.fmod(played, self.cycle_s)

    def ramp(self, t: float) -> float:
        """0 outside the strip, else the blend-in / blend-out factor (linear ramps)."""
        if t < self.start_s - 1e-12 or t > self.end_s + 1e-12:
            return 0.0
        w = 1.0
        if self.blend_in_s > 0.0:
            w = min(w, (t - self.start_s) / self.blend_in_s)
        if self.blend_out_s > 0.0:
            w = min(w, (self.end_s - t) / self.blend_out_s)
        return min(max(w, 0.0), 1.0)


def strip_timing(strip: Strip, action_frame_range: tuple[int, int], fps: float) -> StripTiming:
    f0, f1 = strip.action_range if strip.action_range is not None else action_frame_range
    cycle = (f1 - f0) / fps
    length = cycle * strip.repeat / strip.scale
    return StripTiming(strip.start_s, strip.start_s + length, f0 / fps, cycle, strip.scale,
                       strip.blend_in_s, strip.blend_out_s)
