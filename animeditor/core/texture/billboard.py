"""Billboards: textured quads that turn to face the camera.

A ``"billboard"`` object draws its texture (``data["texture"]``, often a flipbook atlas) on a quad
of ``size`` (width, height) world units, times the object's world scale along its x and y axes, centred
on the object's world position; its rotation does not turn the quad (the camera does), and its
``color`` tints it and sets its opacity. ``data["billboard"]`` (:class:`BillboardSettings`) picks how it turns:

- ``"spherical"``: the quad lies in the view plane — its normal is the reverse view direction and
  its up is the camera's up, so it looks the same from every side (smoke, fire, explosions);
- ``"cylindrical"``: it turns only about the world up axis (+Y), so it stays upright (trees, people)
  and is seen edge-on from straight above.

Both are aligned with the view *plane*, not with the line to the eye, so every billboard in a frame
shares the same axes: the GPU gets them once per frame, not once per billboard. That is also why a
billboard looks flat when the camera orbits: it has no sides to show, and (unlit by default, as the
animation in its frames already carries its lighting) nothing on it changes with the view.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

BILLBOARD_MODES: tuple[str, ...] = ("spherical", "cylindrical")
BILLBOARD_SETTING_NAMES: tuple[str, ...] = ("mode", "size")
WORLD_UP = np.array([0.0, 1.0, 0.0])
WORLD_UP.setflags(write=False)


@dataclass(frozen=True, slots=True)
class BillboardSettings:
    """``data["billboard"]``: ``mode`` (spherical | cylindrical) and ``size`` (width, height) in world units."""

    mode: str = "spherical"
    size: tuple[float, float] = (1.0, 1.0)

    def __post_init__(self) -> None:
        if self.mode not in BILLBOARD_MODES:
            raise ValueError(f"billboard: 'mode' must be one of {', '.join(BILLBOARD_MODES)}; got {self.mode!r}")
        try:
            size = tuple(float(s) for s in self.size)
        except (TypeError, ValueError):
            size = ()
        if len(size) != 2 or not all(math.isfinite(s) and s > 0 for s in size):
            raise ValueError(f"billboard: 'size' must be [width, height], two numbers > 0; got {self.size!r}")
        object.__setattr__(self, "size", size)

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any] | None, owner: str = "billboard") -> BillboardSettings:
        data = {} if data is None else data
        if not isinstance(data, Mapping):
            raise ValueError(f"{owner}: expected an object with 'mode' and 'size'; got {data!r}")
        extra = [k for k in data if k not in BILLBOARD_SETTING_NAMES]
        if extra:
            raise ValueError(f"{owner}: unknown setting {extra[0]!r}; expected some of mode, size")
        try:
            return cls(data.get("mode", "spherical"), data.get("size", (1.0, 1.0)))
        except ValueError as exc:
            raise ValueError(f"{owner}: {str(exc).removeprefix('billboard: ')}") from None

    def to_mapping(self) -> dict[str, Any]:
        return {"mode": self.mode, "size": list(self.size)}


def _unit(v: tuple[float, float, float]) -> tuple[float, float, float]:
    length = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return (v[0] / length, v[1] / length, v[2] / length)


def _cross(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, float, float]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def billboard_axes(view_forward, view_up, mode: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The world-space (right, up, normal) unit vectors, each (3,), of every billboard of ``mode``
    seen by a camera looking along ``view_forward`` (3,) with up ``view_up`` (3,).

    right × up = normal, and the normal points back towards the viewer.
    """
    # Plain floats: this runs once per batch per frame, where numpy's per-call overhead on
    # 3-vectors would cost more than the whole batch's arithmetic.
    forward = _unit(tuple(float(c) for c in view_forward))
    camera_up = _unit(tuple(float(c) for c in view_up))
    if mode == "spherical":
        normal = (-forward[0], -forward[1], -forward[2])
        d = _dot(camera_up, normal)
        up = _unit((camera_up[0] - d * normal[0], camera_up[1] - d * normal[1], camera_up[2] - d * normal[2]))
    elif mode == "cylindrical":
        up = (0.0, 1.0, 0.0)
        towards_viewer = (-forward[0], 0.0, -forward[2])
        if math.hypot(towards_viewer[0], towards_viewer[2]) < 1e-9:
            # Looking straight down (or up): the limit of the view direction tilting away is the
            # reverse of the camera's up (its up when looking up), flattened.
            sign = -1.0 if forward[1] < 0 else 1.0
            towards_viewer = (sign * camera_up[0], 0.0, sign * camera_up[2])
        normal = _unit(towards_viewer)
    else:
        raise ValueError(f"billboard mode must be one of {', '.join(BILLBOARD_MODES)}; got {mode!r}")
    right = _cross(up, normal)
    return np.array(right), np.array(up), np.array(normal)


def billboard_corners(centers, sizes, right, up) -> np.ndarray:
    """Returns the (n, 4, 3) world corners (bottom-left, bottom-right, top-left, top-right) of quads
    centred on ``centers`` (n, 3) with ``sizes`` (n, 2) (width, height) along ``right`` and ``up`` (3,)."""
    centers = np.asarray(centers, dtype=np.float64).reshape(-1, 3)
    sizes = np.asarray(sizes, dtype=np.float64).reshape(-1, 2)
    signs = np.array([[-0.5, -0.5], [0.5, -0.5], [-0.5, 0.5], [0.5, 0.5]])
    along_right = (signs[None, :, 0] * sizes[:, None, 0])[..., None] * np.asarray(right, dtype=np.float64)
    along_up = (signs[None, :, 1] * sizes[:, None, 1])[..., None] * np.asarray(up, dtype=np.float64)
    return centers[:, None, :] + along_right + along_up


__all__ = ["BILLBOARD_MODES", "BillboardSettings", "WORLD_UP", "billboard_axes", "billboard_corners"]
