"""Offline rendering: a document's frames as images, through the headless GL context.

``render_frames`` opens a :class:`~animeditor.render.gl.context.HeadlessContext`, draws
``build_frame`` of every frame with :class:`~animeditor.render.gl.Renderer` and yields the images
one at a time, so a long render never holds the animation in memory; ``render_to_file`` streams
them into :func:`animeditor.io.media.image_export.write_frames` (PNG folder, GIF or MP4). Stopping the
iteration (a cancel, Ctrl-C) closes the context and keeps the frames written so far.

The picture is seen through a scene camera object (``--camera``: its evaluated world transform
and ``data["camera"]`` lens, so an animated camera moves; an orthographic camera
(``projection: "orthographic"``) shows ``2·ymag`` world units top to bottom, its width from the
picture's aspect), else through the project's
saved view (``view["camera"]``: target, distance, yaw_deg, pitch_deg), else a camera framing the
objects. Renders leave out the editor's aids: grid, axes, empties and path lines.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.io.media.image_export import output_kind, write_frames
from animeditor.render.build import build_frame
from animeditor.render.camera import Camera

DEFAULT_FOV_Y_RAD = math.radians(45.0)


@dataclass(frozen=True, slots=True, eq=False)
class ObjectCamera(Camera):
    """A camera placed by a scene object's (4, 4) world matrix, looking down its −Z axis (like glTF),
    with its own clip distances. Scale in the matrix is ignored. ``ortho``: orthographic, ``ortho_height``
    (2·ymag) tall; its near clip distance may then be 0."""

    world: np.ndarray = field(default_factory=lambda: np.eye(4))
    near_m: float = 0.1
    far_m: float = 1000.0

    def __post_init__(self) -> None:
        Camera.__post_init__(self)   # (zero-argument super() does not work in slots dataclasses)
        world = np.array(self.world, dtype=np.float64)
        if world.shape != (4, 4) or not np.all(np.isfinite(world)):
            raise ValueError(f"camera world matrix must be a finite (4, 4) matrix; got shape {world.shape}")
        if not (0.0 <= self.near_m if self.ortho else 0.0 < self.near_m) or not self.near_m < self.far_m:
            raise ValueError(f"camera clip distances must be 0 < near < far; got {self.near_m!r}, {self.far_m!r}")
        world.flags.writeable = False
        object.__setattr__(self, "world", world)

    def _key(self) -> tuple:
        return Camera._key(self) + (tuple(self.world.ravel().tolist()), self.near_m, self.far_m)

    @property
    def near(self) -> float:
        return self.near_m

    @property
    def far(self) -> float:
        return self.far_m

    def _frame(self) -> np.ndarray:
        m = np.array(self.world, dtype=np.float64)
        basis = m[:3, :3] / np.linalg.norm(m[:3, :3], axis=0, keepdims=True)
        out = np.eye(4)
        out[:3, :3], out[:3, 3] = basis, m[:3, 3]
        return out

    def view_matrix(self) -> np.ndarray:
        return np.linalg.inv(self._frame())

    def eye(self) -> np.ndarray:
        return self._frame()[:3, 3]

    def forward(self) -> np.ndarray:
        return -self._frame()[:3, 2]

    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        frame = self._frame()
        return frame[:3, 0].copy(), frame[:3, 1].copy(), -frame[:3, 2]


def find_camera(document: Document, name: str) -> str:
    """The id of the camera object called ``name`` (its id or its name); ValueError listing the cameras."""
    cameras = {oid: o for oid, o in document.objects.items() if o.kind == "camera"}
    if name in cameras:
        return name
    for oid, obj in cameras.items():
        if obj.name == name:
            return oid
    listed = ", ".join(f"{oid!r} ({o.name})" for oid, o in cameras.items()) or "none"
    raise ValueError(f"no camera object {name!r}; the project's cameras: {listed}")


def scene_camera(document: Document, camera_id: str, time_s: float) -> ObjectCamera:
    """The camera object ``camera_id`` at ``time_s``."""
    obj = document.objects[camera_id]
    spec = dict(obj.data.get("camera", {}) or {})
    world = np.array(evaluate(document, time_s).objects[camera_id].world_matrix)
    near, far = float(spec.get("near", 0.1)), float(spec.get("far", 1000.0))
    if spec.get("projection") == "orthographic":
        return ObjectCamera(world=world, ortho=True, ortho_height=2.0 * float(spec.get("ymag", 1.0)),
                            near_m=near, far_m=far)
    if not 0.0 < near < far:   # a perspective camera needs near > 0 (the schema allows 0 for orthographic ones)
        near, far = 0.1, max(far, 1000.0)
    return ObjectCamera(fov_y_rad=float(spec.get("fov_y_rad", DEFAULT_FOV_Y_RAD)), world=world,
                        near_m=near, far_m=far)


def view_camera(document: Document, aspect: float) -> Camera:
    """The project's saved viewport camera, or one framing every object's origin over the frame range."""
    saved = document.view.get("camera") if isinstance(document.view, dict) else None
    if isinstance(saved, dict) and {"target", "distance"} <= set(saved):
        try:
            return Camera(target=saved["target"], distance=float(saved["distance"]),
                          yaw_rad=math.radians(float(saved.get("yaw_deg", 0.0))),
                          pitch_rad=math.radians(float(saved.get("pitch_deg", 20.0))))
        except (TypeError, ValueError):
            pass
    t0, t1 = document.time_range_s()
    points = [np.array(p.world_matrix)[:3, 3] for t in (t0, 0.5 * (t0 + t1), t1)
              for p in evaluate(document, t).objects.values()]
    if not points:
        return Camera(pitch_rad=math.radians(20.0))
    points = np.array(points)
    return Camera(yaw_rad=math.radians(30.0), pitch_rad=math.radians(20.0)).frame_bounds(
        points.min(axis=0) - 1.0, points.max(axis=0) + 1.0, aspect)


def frame_numbers(document: Document, frames: tuple[int, int] | None) -> list[int]:
    """The frames to render: ``(first, last)`` inclusive, or the document's frame range."""
    first, last = frames if frames is not None else (document.frame_start, document.frame_end)
    if last < first:
        raise ValueError(f"frames must be FIRST:LAST with LAST >= FIRST; got {first}:{last}")
    return list(range(int(first), int(last) + 1))


def render_frames(document: Document, frames: list[int], width: int, height: int, camera_id: str | None = None,
                  cancel: Callable[[], bool] | None = None,
                  on_problem: Callable[[str], None] | None = None) -> Iterator[np.ndarray]:
    """(height, width, 4) uint8 RGBA images of ``frames``, one at a time (GLUnavailableError if no GL).

    ``on_problem`` receives each distinct problem of the drawn frames once (an unusable asset drawn
    as a placeholder, a texture shrunk to the size cap), not once per frame."""
    seen: set[str] = set()
    from animeditor.render.gl.context import HeadlessContext
    from animeditor.render.gl.renderer import Renderer

    fixed = None if camera_id is not None else view_camera(document, width / height)
    with HeadlessContext(width, height) as context:
        renderer = Renderer()
        renderer.initialize()
        try:
            for frame in frames:
                if cancel is not None and cancel():
                    return
                time_s = frame / document.fps
                camera = scene_camera(document, camera_id, time_s) if camera_id is not None else fixed
                picture = build_frame(document, time_s, camera, show_grid=False, show_axes=False, show_bones=False)
                if on_problem is not None:
                    for problem in picture.problems:
                        if problem not in seen:
                            seen.add(problem)
                            on_problem(problem)
                # Empties' axes and path lines are editing aids, not part of the picture.
                picture = replace(picture, lines=(), points=())
                renderer.draw(picture, width, height, context.framebuffer)
                yield context.read_rgba()
        finally:
            context.make_current()
            renderer.release()


def render_to_file(document: Document, out_path: str | Path, frames: list[int], width: int, height: int,
                   camera_id: str | None = None, on_frame: Callable[[int], None] | None = None,
                   cancel: Callable[[], bool] | None = None, on_problem: Callable[[str], None] | None = None) -> int:
    """Render ``frames`` into a PNG folder (``frame_0001.png`` numbered by scene frame), a ``.gif`` or an
    ``.mp4``; returns how many frames were written (fewer when cancelled). ``on_problem``: as for
    :func:`render_frames` (the CLI reports assets before it renders, with ``check_assets``)."""
    output_kind(out_path)  # the ExportError for a bad suffix before any GL work
    images = render_frames(document, frames, width, height, camera_id, cancel, on_problem)
    try:
        return write_frames(images, out_path, document.fps, first_frame=frames[0] if frames else 1,
                            on_frame=on_frame)
    finally:
        images.close()


__all__ = ["ObjectCamera", "find_camera", "frame_numbers", "render_frames", "render_to_file", "scene_camera",
           "view_camera"]
