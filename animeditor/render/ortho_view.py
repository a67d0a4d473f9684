"""A small orthographic view for 2-D painted diagrams (the inspector's gimbal, the lab's ghosts).

Pure numpy: the widgets paint what these functions return and hold no projection math. The view is
that of a :class:`~animeditor.render.camera.Camera` with the same yaw and pitch, looking at the
origin, without perspective: a world point p lands at ``centre + scale · (right·p, −up·p)`` on the
screen (pixels, y down), and ``depth = −forward·p`` grows towards the viewer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animeditor.render.camera import Camera


@dataclass(frozen=True, slots=True)
class OrthoView:
    """World → screen for one widget: ``rotation`` (3, 3) rows (right, up, toward viewer); pixels."""

    rotation: np.ndarray
    scale_px: float
    center_px: tuple[float, float]

    @staticmethod
    def looking(yaw_rad: float, pitch_rad: float, scale_px: float, center_px: tuple[float, float]) -> "OrthoView":
        """The view of a camera at ``yaw_rad``/``pitch_rad`` (as the viewport's camera) around the origin."""
        rotation = np.array(Camera(yaw_rad=yaw_rad, pitch_rad=pitch_rad).view_matrix()[:3, :3])
        rotation.setflags(write=False)
        return OrthoView(rotation, float(scale_px), (float(center_px[0]), float(center_px[1])))

    def project(self, points) -> tuple[np.ndarray, np.ndarray]:
        """Screen positions (..., 2) in pixels (y down) and depths (...) of world points (..., 3)."""
        p = np.asarray(points, dtype=np.float64)
        cam = p @ self.rotation.T
        xy = np.empty(p.shape[:-1] + (2,))
        xy[..., 0] = self.center_px[0] + self.scale_px * cam[..., 0]
        xy[..., 1] = self.center_px[1] - self.scale_px * cam[..., 1]
        return xy, cam[..., 2]

    def unproject_onto_plane(self, x_px: float, y_px: float, plane_point, plane_normal,
                             min_cos: float = 0.05) -> np.ndarray | None:
        """The world point (3,) under screen pixel (x, y) on the plane through ``plane_point`` with
        ``plane_normal``; None when the plane is seen edge-on (|cos| below ``min_cos``)."""
        right, up, toward = self.rotation
        n = np.asarray(plane_normal, dtype=np.float64)
        n = n / np.linalg.norm(n)
        c = np.asarray(plane_point, dtype=np.float64)
        # The pixel's line of sight: base + s·toward, with base in the screen plane through the origin.
        base = right * (x_px - self.center_px[0]) / self.scale_px - up * (y_px - self.center_px[1]) / self.scale_px
        denom = float(toward @ n)
        if abs(denom) < min_cos:
            return None
        s = float((c - base) @ n) / denom
        return base + s * toward

    def drag_angle(self, axis, center, start_px: tuple[float, float], end_px: tuple[float, float]) -> float:
        """Signed angle (radians, right-handed about ``axis``) that a drag from start to end sweeps
        around ``center`` in the plane perpendicular to ``axis``.

        When that plane is seen nearly edge-on the drag is read along the screen instead: moving
        across the projected axis by the ring's apparent radius turns by one radian.
        """
        axis = np.asarray(axis, dtype=np.float64)
        axis = axis / np.linalg.norm(axis)
        center = np.asarray(center, dtype=np.float64)
        a = self.unproject_onto_plane(*start_px, center, axis)
        b = self.unproject_onto_plane(*end_px, center, axis)
        if a is not None and b is not None:
            u, v = a - center, b - center
            if np.linalg.norm(u) > 1e-9 and np.linalg.norm(v) > 1e-9:
                return float(np.arctan2(axis @ np.cross(u, v), u @ v))
        # Edge-on: the ring is a line on the screen; drag perpendicular to the projected axis.
        axis_xy = np.array([self.rotation[0] @ axis, -(self.rotation[1] @ axis)])
        across = np.array([-axis_xy[1], axis_xy[0]])
        norm = np.linalg.norm(across)
        if norm < 1e-9:
            return 0.0
        delta = np.subtract(end_px, start_px)
        sign = 1.0 if float(self.rotation[2] @ axis) >= 0.0 else -1.0
        return float(sign * (delta @ across) / norm / self.scale_px)


def split_by_depth(xy, depth, threshold: float) -> list[tuple[bool, np.ndarray]]:
    """Cut a projected polyline (xy (n, 2), depth (n,)) into runs lying in front of / behind ``threshold``.

    Returns [(in_front, xy_run (k, 2)), ...] in order along the line; consecutive runs share their
    joining point, so drawn one after the other they leave no gap. A painter draws the runs behind
    something, then the thing, then the runs in front, with a handful of polylines instead of one
    call per segment.
    """
    xy = np.asarray(xy, dtype=np.float64)
    depth = np.asarray(depth, dtype=np.float64)
    if len(xy) < 2:
        return []
    front = (depth[:-1] + depth[1:]) * 0.5 >= threshold   # per segment
    cuts = np.flatnonzero(front[1:] != front[:-1]) + 1
    starts = np.concatenate([[0], cuts])
    stops = np.concatenate([cuts, [len(front)]])
    return [(bool(front[a]), xy[a:b + 1]) for a, b in zip(starts, stops)]


@dataclass(frozen=True, slots=True)
class ShadedPolygons:
    """Triangles ready to paint back to front: ``xy`` (f, 3, 2) pixels, ``shade`` (f,) in [0, 1]."""

    xy: np.ndarray
    shade: np.ndarray


def shade_triangles(positions, faces, matrix, view: OrthoView, light=(0.4, 0.8, 0.6),
                    ambient: float = 0.25, cull_back_faces: bool = False) -> ShadedPolygons:
    """Project a mesh transformed by ``matrix`` (3, 3) (any linear map: a sheared ghost is fine),
    sorted back to front, with Lambert shading (two-sided) from the view-space ``light`` direction.

    positions (v, 3), faces (f, 3) vertex indices, wound counter-clockwise seen from outside.
    ``cull_back_faces`` drops the faces turned away from the viewer (for closed meshes: half the
    painting for the same picture); a mirroring ``matrix`` (det < 0) flips the winding, which is
    accounted for.
    """
    m = np.asarray(matrix, dtype=np.float64)
    p = np.asarray(positions, dtype=np.float64) @ m.T
    f = np.asarray(faces, dtype=np.intp)
    xy, depth = view.project(p)
    tri = p[f]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    if cull_back_faces:
        facing = (normals @ view.rotation[2]) * np.sign(np.linalg.det(m)) > 0.0
        f, tri, normals = f[facing], tri[facing], normals[facing]
    length = np.linalg.norm(normals, axis=-1)
    normals = np.divide(normals, length[:, None], out=np.zeros_like(normals), where=(length > 0)[:, None])
    light_world = np.asarray(light, dtype=np.float64) @ view.rotation
    light_world = light_world / np.linalg.norm(light_world)
    shade = ambient + (1.0 - ambient) * np.abs(normals @ light_world)
    order = np.argsort(depth[f].mean(axis=1), kind="stable")
    return ShadedPolygons(xy[f][order], shade[order])


__all__ = ["OrthoView", "ShadedPolygons", "shade_triangles", "split_by_depth"]
