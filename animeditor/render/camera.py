"""The viewport camera: an orbit camera around a target point, as in Blender and most DCC tools.

Pure numpy. Matrices act on column vectors and follow OpenGL's clip conventions (the camera looks
down its -Z axis; NDC x, y, z all in [-1, 1]).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

# Short of ±90°: at the pole the view direction is parallel to +Y, the look-at basis degenerates and
# yaw stops meaning anything.
PITCH_LIMIT_RAD = math.radians(89.5)
_MIN_DISTANCE = 1e-4
_WORLD_UP = np.array([0.0, 1.0, 0.0])


def _vec3(name: str, value: object) -> np.ndarray:
    array = np.array(value, dtype=np.float64)
    if array.shape != (3,) or not np.all(np.isfinite(array)):
        raise ValueError(f"camera {name} must be 3 finite numbers; got {value!r}")
    array.flags.writeable = False
    return array


@dataclass(frozen=True, slots=True, eq=False)
class Camera:
    """An orbit camera.

    The eye sits ``distance`` from ``target`` in the direction given by ``yaw_rad`` (about +Y;
    0 puts the eye on +Z, looking toward -Z) and ``pitch_rad`` (elevation; positive looks down from
    above; clamped to ±PITCH_LIMIT_RAD). ``ortho`` switches to an orthographic view ``ortho_height``
    world units tall.
    """

    target: np.ndarray = (0.0, 0.0, 0.0)  # type: ignore[assignment]
    distance: float = 10.0
    yaw_rad: float = 0.0
    pitch_rad: float = 0.0
    fov_y_rad: float = math.radians(45.0)
    ortho: bool = False
    ortho_height: float = 10.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "target", _vec3("target", self.target))
        for name in ("distance", "yaw_rad", "pitch_rad", "fov_y_rad", "ortho_height"):
            value = float(getattr(self, name))
            if not math.isfinite(value):
                raise ValueError(f"camera {name} must be finite; got {value!r}")
            object.__setattr__(self, name, value)
        if self.distance <= 0:
            raise ValueError(f"camera distance must be > 0; got {self.distance!r}")
        if not 0 < self.fov_y_rad < math.pi:
            raise ValueError(f"camera fov_y_rad must be in (0, pi); got {self.fov_y_rad!r}")
        if self.ortho_height <= 0:
            raise ValueError(f"camera ortho_height must be > 0; got {self.ortho_height!r}")
        object.__setattr__(self, "pitch_rad", min(max(self.pitch_rad, -PITCH_LIMIT_RAD), PITCH_LIMIT_RAD))
        object.__setattr__(self, "ortho", bool(self.ortho))

    def _key(self) -> tuple:
        return (tuple(self.target.tolist()), self.distance, self.yaw_rad, self.pitch_rad,
                self.fov_y_rad, self.ortho, self.ortho_height)

    # Written out because the generated __eq__ would compare the target arrays element-wise.
    def __eq__(self, other: object) -> bool:
        return isinstance(other, Camera) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    @classmethod
    def from_look_at(cls, eye: object, target: object, fov_y_rad: float = math.radians(45.0)) -> Camera:
        """A perspective camera at ``eye`` looking at ``target`` (pitch clamped short of straight up/down)."""
        eye, target = _vec3("eye", eye), _vec3("target", target)
        offset = eye - target
        distance = float(np.linalg.norm(offset))
        if distance < _MIN_DISTANCE:
            raise ValueError(f"camera eye and target must differ; both are {eye.tolist()}")
        pitch = math.asin(max(-1.0, min(1.0, offset[1] / distance)))
        yaw = math.atan2(offset[0], offset[2])
        return cls(target, distance, yaw, pitch, fov_y_rad)

    # -- derived quantities ------------------------------------------------------------------

    @property
    def near(self) -> float:
        """Near clip distance: a fixed fraction of the orbit distance keeps depth precision constant when zooming."""
        return self.distance / 100.0

    @property
    def far(self) -> float:
        """Far clip distance: far enough for a ground grid a hundred orbit distances wide."""
        return self.distance * 100.0

    def forward(self) -> np.ndarray:
        """Returns the (3,) unit view direction, from the eye toward the target."""
        cp = math.cos(self.pitch_rad)
        return -np.array([cp * math.sin(self.yaw_rad), math.sin(self.pitch_rad), cp * math.cos(self.yaw_rad)])

    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Returns the camera's (right, up, forward) unit (3,) vectors in world space."""
        forward = self.forward()
        right = np.cross(forward, _WORLD_UP)
        right /= np.linalg.norm(right)
        return right, np.cross(right, forward), forward

    def eye(self) -> np.ndarray:
        """Returns the (3,) eye position."""
        return self.target - self.distance * self.forward()

    def view_matrix(self) -> np.ndarray:
        """Returns the (4, 4) world-to-camera matrix (camera looks down its -Z, +Y up)."""
        right, up, forward = self.basis()
        eye = self.eye()
        view = np.eye(4)
        view[0, :3], view[1, :3], view[2, :3] = right, up, -forward
        view[:3, 3] = -view[:3, :3] @ eye
        return view

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """Returns the (4, 4) camera-to-clip matrix for a viewport ``aspect`` = width / height."""
        if not aspect > 0:
            raise ValueError(f"aspect must be > 0; got {aspect!r}")
        n, f = self.near, self.far
        proj = np.zeros((4, 4))
        if self.ortho:
            half_h = self.ortho_height / 2.0
            proj[0, 0] = 1.0 / (half_h * aspect)
            proj[1, 1] = 1.0 / half_h
            proj[2, 2] = -2.0 / (f - n)
            proj[2, 3] = -(f + n) / (f - n)
            proj[3, 3] = 1.0
        else:
            t = 1.0 / math.tan(self.fov_y_rad / 2.0)
            proj[0, 0] = t / aspect
            proj[1, 1] = t
            proj[2, 2] = -(f + n) / (f - n)
            proj[2, 3] = -2.0 * f * n / (f - n)
            proj[3, 2] = -1.0
        return proj

    def world_units_per_pixel(self, viewport_h_px: float) -> float:
        """How far one pixel spans at the target's depth."""
        height = self.ortho_height if self.ortho else 2.0 * self.distance * math.tan(self.fov_y_rad / 2.0)
        return height / viewport_h_px

    # -- navigation ----------------------------------------------------------------------------

    def orbit(self, dyaw_rad: float, dpitch_rad: float) -> Camera:
        """Turn the eye around the target; pitch stops short of straight up or down."""
        return replace(self, yaw_rad=self.yaw_rad + dyaw_rad, pitch_rad=self.pitch_rad + dpitch_rad)

    def pan(self, dx_px: float, dy_px: float, viewport_h_px: float) -> Camera:
        """Slide target and eye so the point under the cursor follows a drag of (dx, dy) screen pixels (y down)."""
        if not viewport_h_px > 0:
            raise ValueError(f"viewport_h_px must be > 0; got {viewport_h_px!r}")
        right, up, _ = self.basis()
        step = self.world_units_per_pixel(viewport_h_px)
        return replace(self, target=self.target - right * dx_px * step + up * dy_px * step)

    def dolly(self, factor: float) -> Camera:
        """Scale the distance to the target (and an orthographic view's height) by ``factor``; < 1 moves closer."""
        if not factor > 0:
            raise ValueError(f"dolly factor must be > 0; got {factor!r}")
        return replace(
            self,
            distance=max(self.distance * factor, _MIN_DISTANCE),
            ortho_height=max(self.ortho_height * factor, _MIN_DISTANCE),
        )

    def frame_bounds(self, bmin: object, bmax: object, aspect: float, margin: float = 1.1) -> Camera:
        """Keep the view direction; aim at the box centre and back off until the whole box is in view.

        bmin, bmax: (3,) corners of an axis-aligned box. The box's bounding sphere is fitted inside
        the narrower of the two fields of view, with ``margin`` to spare.
        """
        bmin, bmax = _vec3("bmin", bmin), _vec3("bmax", bmax)
        if np.any(bmin > bmax):
            raise ValueError(f"frame_bounds: expected bmin <= bmax; got {bmin.tolist()} and {bmax.tolist()}")
        if not aspect > 0:
            raise ValueError(f"aspect must be > 0; got {aspect!r}")
        centre = (bmin + bmax) / 2.0
        # A point (or a tiny box) still gets a usable view rather than a camera at zero distance.
        radius = max(float(np.linalg.norm(bmax - bmin)) / 2.0, 1e-3) * margin
        half_fov_x = math.atan(aspect * math.tan(self.fov_y_rad / 2.0))
        half_fov = min(self.fov_y_rad / 2.0, half_fov_x)
        distance = radius / math.sin(half_fov)
        ortho_height = 2.0 * radius * max(1.0, 1.0 / aspect)
        return replace(self, target=centre, distance=distance, ortho_height=ortho_height)

    def ray_from_pixel(self, x_px: float, y_px: float, w_px: float, h_px: float) -> tuple[np.ndarray, np.ndarray]:
        """The picking ray through window position (x, y), measured from the top-left corner in pixels.

        Returns ((3,) origin, (3,) unit direction). Perspective rays start at the eye; orthographic
        rays start on the plane through the eye and run parallel to the view direction.
        """
        if not (w_px > 0 and h_px > 0):
            raise ValueError(f"viewport size must be positive; got {w_px!r} x {h_px!r}")
        ndc_x = 2.0 * x_px / w_px - 1.0
        ndc_y = 1.0 - 2.0 * y_px / h_px
        right, up, forward = self.basis()
        aspect = w_px / h_px
        if self.ortho:
            half_h = self.ortho_height / 2.0
            origin = self.eye() + right * ndc_x * half_h * aspect + up * ndc_y * half_h
            return origin, forward.copy()
        tan_half = math.tan(self.fov_y_rad / 2.0)
        direction = forward + right * ndc_x * tan_half * aspect + up * ndc_y * tan_half
        return self.eye(), direction / np.linalg.norm(direction)
