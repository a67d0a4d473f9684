"""The gimbal rig of an Euler rotation: three nested rings, as geometry (pure numpy) and as draws.

An Euler sequence is a gimbal: the outermost ring turns about a fixed axis of the parent space and
carries the middle ring, which carries the innermost one (``core.rotation.gimbal.gimbal_nesting``). Ring k is
the circle perpendicular to the axis its angle turns about, drawn in the frame of the rings outside
it turned by its own angle, so a spoke across it shows that angle and the rings outside visibly carry
it. Rings are coloured by axis (X red, Y green, Z blue, as the world axes); when two rings become
coplanar (their axes parallel: gimbal lock) both turn the lock colour and the lost axis (the one
direction no ring can turn about any more: perpendicular to the middle axis and to the coinciding
pair) is marked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from animeditor.core.rotation.euler import parse_euler_order
from animeditor.core.rotation.gimbal import gimbal_nesting, lock_closeness, lock_distance_rad
from animeditor.core.rotation.matrix import axis_rotation_matrix
from animeditor.render.frame import AXIS_COLORS, LineDraw, PointDraw

# The inspector and the viewport call the rig locked within this angle of the lock (typing 90° is
# exact; a drag gets there only approximately, and a quarter degree is too small to see anyway).
DISPLAY_LOCK_TOL_RAD = math.radians(0.25)
LOCK_COLOR = (1.0, 0.78, 0.2, 1.0)
LOST_AXIS_COLOR = (1.0, 0.35, 0.85, 1.0)
SPOKE_ALPHA = 0.65
# Ring radii from the outermost to the innermost, as fractions of the rig's radius.
RING_RADII = (1.0, 0.82, 0.64)
RING_SAMPLES = 96


@dataclass(frozen=True, slots=True)
class GimbalRing:
    """One ring: ``angle_index`` into the order string; ``axis`` (3,) world unit axis it turns about;
    ``points`` (RING_SAMPLES + 1, 3) closed circle; ``spoke`` (2, 3) the diameter showing its angle."""

    angle_index: int
    axis_name: str
    axis: np.ndarray
    radius: float
    points: np.ndarray
    spoke: np.ndarray
    color: tuple[float, float, float, float]
    coplanar: bool


@dataclass(frozen=True, slots=True)
class GimbalRig:
    """The rig of ``angles`` (3,) radians in ``order``; ``rings`` outermost first.

    ``closeness``: ``core.rotation.gimbal.lock_closeness`` (1 locked); ``locked`` within DISPLAY_LOCK_TOL_RAD;
    ``lost_axis`` (3,) unit world direction no ring turns about, when locked (else None).
    """

    order: str
    angles: np.ndarray
    center: np.ndarray
    radius: float
    rings: tuple[GimbalRing, ...]
    closeness: float
    locked: bool
    lost_axis: np.ndarray | None

    def ring_for_angle(self, angle_index: int) -> GimbalRing:
        return next(r for r in self.rings if r.angle_index == angle_index)


def _ro(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=np.float64)
    a.setflags(write=False)
    return a


def ring_frames(angles, order: str) -> np.ndarray:
    """(3, 3, 3): for each angle k (order-string order), the frame its ring is drawn in.

    Frame k = (product of the rotations of the rings outside k) @ R_axis_k(angle_k); its column
    ``axes[k]`` is ring k's world axis (``core.rotation.gimbal.rotation_axes_world`` row k).
    """
    spec = parse_euler_order(order)
    a = np.asarray(angles, dtype=np.float64).reshape(3)
    frames = np.empty((3, 3, 3))
    outside = np.eye(3)
    for k in gimbal_nesting(order):
        outside = outside @ axis_rotation_matrix(spec.axes[k], a[k])
        frames[k] = outside
    return frames


def gimbal_rig(angles, order: str, *, center=(0.0, 0.0, 0.0), radius: float = 1.0, basis=None,
               lock_tol_rad: float = DISPLAY_LOCK_TOL_RAD) -> GimbalRig:
    """The rig of Euler ``angles`` (3,) in ``order`` at ``center`` (3,), ``radius`` wide.

    ``basis`` (3, 3): the parent space's rotation in the world (identity by default), so a child
    object's rig turns with its parent.
    """
    spec = parse_euler_order(order)
    a = np.asarray(angles, dtype=np.float64).reshape(3)
    if not radius > 0:
        raise ValueError(f"gimbal radius must be > 0; got {radius!r}")
    b = np.eye(3) if basis is None else np.asarray(basis, dtype=np.float64).reshape(3, 3)
    c = np.asarray(center, dtype=np.float64).reshape(3)
    frames = np.einsum("ij,kjl->kil", b, ring_frames(a, order))
    nesting = gimbal_nesting(order)
    locked = bool(lock_distance_rad(a, order) <= lock_tol_rad)
    outer, middle, inner = nesting
    s = np.linspace(0.0, 2.0 * np.pi, RING_SAMPLES + 1)
    rings = []
    for level, k in enumerate(nesting):
        i = spec.axes[k]
        j, m = (i + 1) % 3, (i + 2) % 3
        frame = frames[k]
        r = radius * RING_RADII[level]
        circle = c + r * (np.cos(s)[:, None] * frame[:, j] + np.sin(s)[:, None] * frame[:, m])
        spoke = np.stack([c - r * frame[:, j], c + r * frame[:, j]])
        coplanar = locked and k in (outer, inner)
        color = LOCK_COLOR if coplanar else AXIS_COLORS[i]
        rings.append(GimbalRing(k, spec.axis_name(k), _ro(frame[:, i]), r, _ro(circle), _ro(spoke), color, coplanar))
    lost = None
    if locked:
        n = np.cross(rings[1].axis, rings[0].axis)
        lost = _ro(n / np.linalg.norm(n))
    return GimbalRig(order, _ro(a), _ro(c), float(radius), tuple(rings), float(lock_closeness(a, order)),
                     locked, lost)


def rig_draws(rig: GimbalRig, width_px: float = 2.5) -> tuple[list[LineDraw], list[PointDraw]]:
    """Viewport draws of a rig: rings (line strips) and spokes drawn on top of the scene, the lost
    axis as a dashed line through the centre with dots at its ends."""
    lines: list[LineDraw] = []
    points: list[PointDraw] = []
    for ring in rig.rings:
        n = len(ring.points)
        lines.append(LineDraw(ring.points, np.tile(ring.color, (n, 1)), "line_strip",
                              width_px * (1.5 if ring.coplanar else 1.0), on_top=True))
        spoke_color = (*ring.color[:3], SPOKE_ALPHA)
        lines.append(LineDraw(ring.spoke, np.tile(spoke_color, (2, 1)), "lines", 1.5, on_top=True))
    if rig.lost_axis is not None:
        half = 1.25 * rig.radius * rig.lost_axis
        ends = np.stack([rig.center - half, rig.center + half])
        dashes = np.linspace(0.0, 1.0, 21)
        along = ends[0] + dashes[:, None] * (ends[1] - ends[0])
        segments = along[:20].reshape(10, 2, 3).reshape(-1, 3)  # every other piece: a dashed line
        lines.append(LineDraw(segments, np.tile(LOST_AXIS_COLOR, (len(segments), 1)), "lines", 2.0, on_top=True))
        points.append(PointDraw(ends, np.tile(LOST_AXIS_COLOR, (2, 1)), 9.0, on_top=True))
    return lines, points


@dataclass(frozen=True, slots=True)
class RigRun:
    """A piece of a ring or spoke on the screen: ``xy`` (k, 2) pixels, all on one side of the rig's
    centre (``front``: nearer the viewer); ``level`` 0 is the outermost ring; ``depth`` its mean."""

    level: int
    spoke: bool
    front: bool
    depth: float
    xy: np.ndarray


def rig_screen_runs(rig: GimbalRig, view) -> list[RigRun]:
    """The rings and spokes projected by ``view`` (render.ortho_view.OrthoView), cut into runs behind
    and in front of the rig's centre, sorted back to front: a painter draws the runs behind, then
    the object inside the rig, then the runs in front, so the rings pass behind and before it."""
    from animeditor.render.ortho_view import split_by_depth

    center_depth = float(view.project(rig.center)[1])
    runs = []
    for level, ring in enumerate(rig.rings):
        spoke = ring.spoke[0] + np.linspace(0.0, 1.0, 9)[:, None] * (ring.spoke[1] - ring.spoke[0])
        for points, is_spoke in ((ring.points, False), (spoke, True)):
            xy, depth = view.project(points)
            start = 0
            for front, run in split_by_depth(xy, depth, center_depth):
                mean = float(np.mean(depth[start:start + len(run)]))
                start += len(run) - 1
                runs.append(RigRun(level, is_spoke, front, mean, run))
    runs.sort(key=lambda r: (r.front, r.depth))
    return runs


def pick_ring(rig: GimbalRig, view, x_px: float, y_px: float, tolerance_px: float = 8.0) -> int | None:
    """The angle index of the ring drawn under pixel (x, y) (within ``tolerance_px``), or None.

    Where rings cross, the one nearer the viewer wins.
    """
    best: tuple[float, float, int] | None = None
    p = np.array([x_px, y_px], dtype=np.float64)
    for ring in rig.rings:
        xy, depth = view.project(ring.points)
        a, b = xy[:-1], xy[1:]
        ab = b - a
        u = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-12), 0.0, 1.0)
        distance = np.linalg.norm(a + u[:, None] * ab - p, axis=1)
        i = int(np.argmin(distance))
        if distance[i] <= tolerance_px:
            candidate = (-float(depth[i]), float(distance[i]), ring.angle_index)
            if best is None or candidate < best:
                best = candidate
    return None if best is None else best[2]


def object_rig(document, pose, object_id: str, order: str | None, meshes=()) -> GimbalRig | None:
    """The rig around ``object_id`` as evaluated in ``pose`` (a ``core.evaluate.Pose``), or None.

    ``order``: the Euler order to show; None uses the object's own rotation mode (a quaternion-mode
    object then has no rig). In the object's own order the rings show its evaluated ``rotation_euler``
    (as keyed, not wrapped); in another order the angles of its rotation in that order. The rig sits at
    the object's world origin, in its parent's frame, a little wider than its drawn mesh (``meshes``:
    the frame's MeshDraws; 1 unit for objects without one).
    """
    from animeditor.core.rotation.euler import quat_to_euler

    obj = document.objects.get(object_id)
    object_pose = pose.objects.get(object_id)
    if obj is None or object_pose is None or not obj.visible:
        return None
    order = obj.rotation_mode if order is None else order
    if order == "quaternion":
        return None
    if order == obj.rotation_mode:
        angles = np.array(object_pose.value("rotation_euler"))
    else:
        angles = quat_to_euler(object_pose.rotation_quaternion, order)
    world = object_pose.world_matrix
    parent = pose.objects.get(obj.parent) if obj.parent is not None else None
    basis = np.eye(3) if parent is None else np.array(parent.world_matrix[:3, :3])
    lengths = np.linalg.norm(basis, axis=0)
    basis = basis / np.where(lengths > 0, lengths, 1.0)
    radius = 1.0
    for draw in meshes:
        if draw.object_id == object_id and draw.mesh.vertex_count:
            bmin, bmax = draw.mesh.bounds()
            corners = np.array([[x, y, z] for x in (bmin[0], bmax[0]) for y in (bmin[1], bmax[1])
                                for z in (bmin[2], bmax[2])])
            extent = np.linalg.norm(corners @ draw.world_matrix[:3, :3].T, axis=1).max()
            radius = max(float(extent) * 1.15, 1e-3)
            break
    return gimbal_rig(angles, order, center=world[:3, 3], radius=radius, basis=basis)


__all__ = ["DISPLAY_LOCK_TOL_RAD", "GimbalRig", "GimbalRing", "LOCK_COLOR", "LOST_AXIS_COLOR", "RING_RADII",
           "RigRun", "gimbal_rig", "object_rig", "pick_ring",
           "rig_draws", "rig_screen_runs",
           "ring_frames"]
