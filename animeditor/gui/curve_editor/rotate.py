"""R in the curve editor: rotate the Bezier handles of the selected keys about their keys.

:class:`RotateHandles` is an edit in the shape of ``core.curves.retime``'s (``is_identity``,
``map_times``, ``apply``), so ``gui.keys.transform.KeyTransform`` previews and commits it like a
move or a scale. The angle is on screen (counter-clockwise positive, as Blender's): a handle
vector ``(dt, dv)`` in seconds and value units is rotated in pixels, ``x = dt·kx``, ``y = dv·ky``,
which needs only each curve's ``aspect = kx / ky`` (pixels per second over pixels per value unit,
its display scale included). So a handle turned by 90° looks turned by 90° whatever the zoom.

Handle types follow Blender's rules for a moved handle: ``auto`` / ``auto_clamped`` keys become
``aligned`` (both sides), a ``vector`` handle becomes ``free``; ``aligned`` pairs stay collinear
since both turn by the same angle. Keys are not moved. Pure numpy, no Qt.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.curves.curve import Curve


@dataclass(frozen=True)
class RotateHandles:
    """Turn the handles of keys by ``angle_rad`` on screen; ``aspect`` per curve id (default 1)."""

    angle_rad: float = 0.0
    aspect: Mapping[str, float] = field(default_factory=dict)

    @property
    def is_identity(self) -> bool:
        return self.angle_rad == 0.0

    def map_times(self, times_s: np.ndarray) -> np.ndarray:
        """Keys stay where they are."""
        return np.asarray(times_s)

    def describe(self) -> str:
        return f"Rotate handles: {math.degrees(self.angle_rad):+.1f}°"

    def apply(self, curve: Curve, key_ids: list[str], curve_id: str = "") -> Curve:
        idx = np.array([curve.index_of(k) for k in key_ids if k in curve.key_ids], dtype=np.intp)
        if not idx.size or self.angle_rad == 0.0:
            return curve
        a = float(self.aspect.get(curve_id, 1.0)) if isinstance(self.aspect, Mapping) else float(self.aspect)
        c, s = math.cos(self.angle_rad), math.sin(self.angle_rad)
        keys = np.stack([np.asarray(curve.times)[idx], np.asarray(curve.values)[idx]], axis=1)
        changes = {}
        for side in ("left", "right"):
            handles = np.array(getattr(curve, f"handle_{side}"), dtype=np.float64)
            d = handles[idx] - keys
            handles[idx, 0] = keys[:, 0] + c * d[:, 0] - s * d[:, 1] / a
            handles[idx, 1] = keys[:, 1] + a * s * d[:, 0] + c * d[:, 1]
            changes[f"handle_{side}"] = handles
        left_t = np.array(curve.handle_left_type)
        right_t = np.array(curve.handle_right_type)
        auto = np.isin(left_t[idx], (V.H_AUTO, V.H_AUTO_CLAMPED)) | np.isin(right_t[idx], (V.H_AUTO, V.H_AUTO_CLAMPED))
        for types in (left_t, right_t):
            sel = types[idx]
            sel[auto] = V.H_ALIGNED
            sel[sel == V.H_VECTOR] = V.H_FREE
            types[idx] = sel
        changes["handle_left_type"] = left_t
        changes["handle_right_type"] = right_t
        return curve.replace(**changes)


__all__ = ["RotateHandles"]
