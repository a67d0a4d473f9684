"""The 3-D viewport: a widget around a QOpenGLWindow hosting ``render.gl.Renderer``.

The GL surface is a ``QOpenGLWindow`` in a window container (a ``QOpenGLWidget`` would make Qt
compose the whole main window through GL on every viewport frame); ``Viewport`` keeps the widget's
calls (``update``, ``makeCurrent``, ``grabFramebuffer``, ``frameSwapped``), gets the GL window's mouse
events, and paints ``grabFramebuffer()`` for ``grab()``; the header is a native child above it.

``paintGL`` draws the RenderFrame that ``render.build.build_frame`` made for the current time and
camera; the widget holds no drawing or camera math (``render/camera.py`` has it). Navigation:
orbit with a left drag (or Alt+left), pan with a middle drag (or Shift+left), zoom with the wheel;
a left click without dragging selects the bone whose segment is under the cursor (within
``BONE_PICK_PX`` on the screen), else the object under it (Ctrl/Shift+click extends); clicking empty
space clears the selection. The weight view (``set_weight_view``) colours the skinned meshes by the
active bone's weights. Escape during a drag puts the camera back. The header over the top-left
corner (``gui.viewport.onion_header``) toggles onion skinning: ghosts of the selected objects at
other times (``render.onion``), in the viewport only.

Quality: the widget's own framebuffer has no samples; the renderer draws into a
``render.gl.render_target.RenderTarget`` with ``MSAA_SAMPLES`` and resolves it into the widget. While
playing (``set_playing``: the window's playback, found as ``window().playback`` when the viewport is
first shown) with ``fast_playback`` on (``EditorContext.fast_playback``, a preference) — ``"auto"``: on when the GL renderer is a software one
(llvmpipe...) — it draws without MSAA at ``FAST_PLAYBACK_SCALE`` of the size and scales up;
stopping paints one frame at full quality. ``render_quality`` is what the next paint uses.
"""

from __future__ import annotations

import atexit
import dataclasses
import math
import weakref

import numpy as np
from PySide6.QtCore import QCoreApplication, QEvent, QPointF, Qt, Signal
from PySide6.QtGui import QColor, QImage, QKeyEvent, QMouseEvent, QPainter, QSurfaceFormat, QWheelEvent
from PySide6.QtOpenGL import QOpenGLWindow
from PySide6.QtWidgets import QWidget

from animeditor.core.document import Document
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.viewport.picking import PickTarget, pick, pick_segment, project_points, world_bounds
from animeditor.gui.viewport.onion_header import OnionHeader
from animeditor.gui.viewport.pose_cache import PoseCache
from animeditor.render.camera import Camera
from animeditor.render.onion import OnionSettings, with_ghosts

ORBIT_RAD_PER_PX = 0.008
WHEEL_DOLLY_PER_NOTCH = 0.88      # one wheel notch moves 12 % closer
CLICK_SLOP_PX = 4                 # a press that moves less than this is a click, not a drag
EMPTY_PICK_HALF_SIZE = 0.25       # empties have no mesh: click within this box around their origin
BONE_PICK_PX = 8                  # a click this close to a bone's segment on the screen selects the bone
MSAA_SAMPLES = 4                  # the still picture's multisampling (the render target's)
FAST_PLAYBACK_SCALE = 0.5         # while playing with fast_playback on: this fraction of the size, no MSAA
FAST_PLAYBACK_MODES = ("auto", "on", "off")
SOFTWARE_GL = ("llvmpipe", "softpipe", "swiftshader", "software rasterizer", "swrast")
DEFAULT_CAMERA = Camera(target=(0.0, 0.5, 0.0), distance=9.0, yaw_rad=math.radians(35.0),
                        pitch_rad=math.radians(24.0))


def surface_format() -> QSurfaceFormat:
    """OpenGL 3.3 core with depth, without samples: the viewport multisamples in its own render
    target (``MSAA_SAMPLES``), so it can draw without them while playing."""
    fmt = QSurfaceFormat()
    fmt.setRenderableType(QSurfaceFormat.RenderableType.OpenGL)
    fmt.setVersion(3, 3)
    fmt.setProfile(QSurfaceFormat.OpenGLContextProfile.CoreProfile)
    fmt.setDepthBufferSize(24)
    fmt.setStencilBufferSize(8)
    fmt.setSamples(0)
    return fmt


_LIVE: "weakref.WeakSet[Viewport]" = weakref.WeakSet()   # viewports whose GL window may still exist


@atexit.register   # after PySide's own exit handler was registered: runs before it destroys the application
def _delete_gl_windows() -> None:
    """Delete the GL windows of viewports still alive at exit (a window closed but never deleted):
    a QOpenGLWindow deleted after the application (in Python's teardown) crashes the platform plugin."""
    import shiboken6

    for viewport in list(_LIVE):
        try:
            if shiboken6.isValid(viewport._container):
                shiboken6.delete(viewport._container)   # deletes the GL window it owns
        except RuntimeError:   # the viewport itself is gone already
            pass


_FORWARDED = (QEvent.Type.MouseButtonPress, QEvent.Type.MouseButtonRelease, QEvent.Type.MouseButtonDblClick,
              QEvent.Type.MouseMove, QEvent.Type.Wheel, QEvent.Type.KeyPress, QEvent.Type.KeyRelease)


class _GLWindow(QOpenGLWindow):
    """The viewport's GL surface: a window of its own inside the widget (``createWindowContainer``),
    so the main window stays a raster window (a ``QOpenGLWidget`` makes Qt compose the whole top
    level through GL on every viewport frame). GL work and input go to the ``Viewport``."""

    def __init__(self, viewport: "Viewport") -> None:
        super().__init__(QOpenGLWindow.UpdateBehavior.NoPartialUpdate)
        self._viewport = viewport
        self.setFormat(surface_format())
        self.setFlag(Qt.WindowType.WindowDoesNotAcceptFocus)  # keys stay with the main window's focus widget

    def initializeGL(self) -> None:  # noqa: N802 - Qt override
        self._viewport.initializeGL()

    def paintGL(self) -> None:  # noqa: N802 - Qt override
        self._viewport.paintGL()

    def event(self, event: QEvent) -> bool:
        if event.type() in _FORWARDED:   # same coordinates: the container fills the viewport
            QCoreApplication.sendEvent(self._viewport, event.clone())
            return True
        return super().event(event)


class Viewport(ContextView, QWidget):
    """Draws the document at its current time; ``frame_drawn`` after every paint.

    A widget holding the GL window (``_GLWindow`` in a window container filling it) and the header;
    it keeps ``QOpenGLWidget``'s calls (``update``, ``makeCurrent``, ``grabFramebuffer``,
    ``frameSwapped``...). ``grab()`` of it or of the main window shows the picture: ``paintEvent``
    paints ``grabFramebuffer()`` under the container (a native window is not in widget grabs).
    """

    frame_drawn = Signal()
    camera_changed = Signal()
    frameSwapped = Signal()  # noqa: N815 - QOpenGLWidget's name

    def __init__(self, context: EditorContext, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("viewport")
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setMouseTracking(True)  # hover moves forwarded from the GL window reach the key router
        self.setMinimumSize(200, 150)
        self._gl = _GLWindow(self)
        self._gl.frameSwapped.connect(self.frameSwapped)
        self._container = QWidget.createWindowContainer(self._gl, self)
        self._container.setObjectName("viewport_gl")
        self._container.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self._container.setAttribute(Qt.WidgetAttribute.WA_DontCreateNativeAncestors)
        self._container.setAttribute(Qt.WidgetAttribute.WA_NativeWindow)
        _LIVE.add(self)
        self.editor_context = context
        document = context.document
        selection = context.selection
        self.camera = DEFAULT_CAMERA
        self.show_motion_path = False
        self.gimbal: tuple[str, str | None] | None = None  # (object, Euler order) whose rig is drawn
        self.weight_view = False          # colour skinned meshes by the active bone's weights
        self.renderer = None
        self.paint_count = 0
        self.gl_error: str | None = None
        self._last_frame = None
        self._last_key: tuple | None = None
        self._last_pose = None
        self.poses = PoseCache()          # poses by (revision, time, pending version): loops evaluate once
        self._press: tuple[QPointF, Qt.MouseButton, str] | None = None  # (position, button, mode)
        self._drag_start_camera: Camera | None = None
        self._dragging = False
        self.software_gl = False          # the GL renderer is a software rasteriser (set in initializeGL)
        self.playing = False
        self._target = None               # render.gl.render_target.RenderTarget, made in initializeGL
        self._playback_source = None
        # Onion skinning (render.onion): ghosts of the selected objects, toggled in the header.
        self.onion = OnionSettings()
        self.header = OnionHeader(self, self.onion)
        self.header.settings_changed.connect(self.set_onion)
        self.header.move(0, 0)
        # over the GL window only as a native window of its own, stacked above the container's
        self.header.setAutoFillBackground(True)
        self.header.setAttribute(Qt.WidgetAttribute.WA_DontCreateNativeAncestors)
        self.header.setAttribute(Qt.WidgetAttribute.WA_NativeWindow)
        self.header.raise_()
        selection.changed.connect(self.update)
        from animeditor.gui.fields.pending import pending_of

        pending_of(context).changed.connect(self.update)
        self._links = DocumentLinks(self)
        self._connect(document)

    # ------------------------------------------------------------------ document
    def _connect(self, document: Document) -> None:
        self._links.link(document, [("changed", self._on_document_changed),
                                    ("time_changed", self._on_time_changed)])

    def set_document(self, document: Document) -> None:
        self.editor_context.set_document(document)  # a no-op when the window already swapped it
        self._connect(document)
        self._last_frame = None
        self.restore_camera()

    def _on_document_changed(self) -> None:
        self.update()

    def _on_time_changed(self, _time_s: float) -> None:
        self.update()

    def set_gimbal(self, object_id: str | None, order: str | None = None) -> None:
        """Draw the Euler gimbal rig of ``object_id`` in ``order`` (its own mode if None); None: no rig."""
        gimbal = (object_id, order) if object_id else None
        if gimbal != self.gimbal:
            self.gimbal = gimbal
            self.update()

    def set_weight_view(self, on: bool) -> None:
        """Colour the skinned meshes by the active bone's weights (view state, not undoable)."""
        self.weight_view = bool(on)
        self.update()

    def set_onion(self, settings: OnionSettings) -> None:
        """Draw onion-skin ghosts of the selected objects with these settings (view state)."""
        if settings != self.onion:
            self.onion = settings
            if self.header.settings != settings:
                self.header.set_settings(settings)
            self.update()

    # ------------------------------------------------------------------ quality while playing
    @property
    def fast_playback(self) -> str:
        """The editor context's preference: ``"auto"`` (fast while playing on software GL), ``"on"``, ``"off"``."""
        return getattr(self.editor_context, "fast_playback", "auto")

    def set_fast_playback(self, mode: str) -> None:
        if mode not in FAST_PLAYBACK_MODES:
            raise ValueError(f"fast playback is 'auto', 'on' or 'off'; got {mode!r}")
        self.editor_context.fast_playback = mode
        self.update()

    def set_playing(self, playing: bool) -> None:
        """Playback started or stopped; on stop the next paint is at full quality again."""
        if bool(playing) != self.playing:
            self.playing = bool(playing)
            self.update()

    @property
    def render_quality(self) -> tuple[float, int]:
        """(scale of the widget's size, MSAA samples) the next paint draws with."""
        fast = self.fast_playback == "on" or (self.fast_playback == "auto" and self.software_gl)
        return self.playback_quality if self.playing and fast else (1.0, MSAA_SAMPLES)

    @property
    def playback_quality(self) -> tuple[float, int]:
        """(scale, samples) while playing with fast playback on."""
        return FAST_PLAYBACK_SCALE, 0

    @property
    def last_render(self) -> tuple[int, int, int] | None:
        """(width, height, samples) the last paint rendered at, in device pixels (None before one)."""
        if self._target is None or self._target.last_size == (0, 0):
            return None
        return (*self._target.last_size, self._target.last_samples)

    def showEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().showEvent(event)
        # The window's playback (gui.transport.Playback, which this package does not import): follow
        # its playing state. Duck-typed so the viewport works in any window, or none.
        playback = getattr(self.window(), "playback", None)
        signal = getattr(playback, "playing_changed", None)
        if signal is not None and playback is not self._playback_source:
            signal.connect(self.set_playing)
            self._playback_source = playback
            self.set_playing(bool(getattr(playback, "playing", False)))

    def set_show_motion_path(self, on: bool) -> None:
        self.show_motion_path = bool(on)
        self.update()

    def camera_view_state(self) -> dict:
        """The camera as the project's view state (``view["camera"]``, as ``render.offline`` reads it)."""
        cam = self.camera
        return {"target": [float(x) for x in cam.target], "distance": cam.distance,
                "yaw_deg": math.degrees(cam.yaw_rad), "pitch_deg": math.degrees(cam.pitch_rad)}

    def restore_camera(self) -> None:
        """The camera saved in the document's view state, else one framing everything."""
        saved = self.document.view.get("camera") if isinstance(self.document.view, dict) else None
        try:
            camera = Camera(target=saved["target"], distance=float(saved["distance"]),
                            yaw_rad=math.radians(float(saved.get("yaw_deg", 0.0))),
                            pitch_rad=math.radians(float(saved.get("pitch_deg", 0.0))))
        except (TypeError, KeyError, ValueError):  # none saved, or not what we write: frame instead
            self.frame_all()
            return
        self.set_camera(camera)

    def set_camera(self, camera: Camera) -> None:
        if camera != self.camera:
            self.camera = camera
            self.camera_changed.emit()
            self.update()

    # ------------------------------------------------------------------ drawing
    def build(self):
        """The RenderFrame for the current time, camera and selection.

        ``build_frame`` uses the camera only to hand it on, so while the scene is unchanged (an
        orbit, a zoom, framing then painting) the last frame is reused with the new camera.
        """
        from animeditor.render.build import build_frame

        active = self.selection.active_object
        paths = (active,) if self.show_motion_path and active in self.document.objects else ()
        doc = self.document
        bones = self.selection.bones
        weights = self.selection.active_bone if self.weight_view else None
        from animeditor.gui.fields.pending import displayed, pending_of

        pending = pending_of(self.editor_context)   # edits not keyed (auto-key off) show until the frame changes
        pending.values(doc)
        key = (id(doc), doc.revision, doc.time_s, tuple(self.selection.objects), paths, self.gimbal, bones, weights,
               self.onion, pending.version)
        if self._last_frame is not None and self._last_key == key:
            if self._last_frame.camera != self.camera:
                self._last_frame = dataclasses.replace(self._last_frame, camera=self.camera)
            return self._last_frame
        from animeditor.core.evaluate import evaluate

        def evaluate_shown():
            with displayed(self.editor_context, doc):
                return evaluate(doc, doc.time_s)

        # kept: picking needs the poses of objects without meshes; a loop of playback reuses them
        pose = self.poses.get(doc, doc.time_s, pending.version, evaluate_shown)
        gimbal_for, gimbal_order = self.gimbal or (None, None)
        frame = build_frame(doc, doc.time_s, self.camera, selection=key[3], motion_paths=paths, pose=pose,
                            gimbal_for=gimbal_for, gimbal_order=gimbal_order, bone_selection=bones,
                            weight_view=weights)
        frame = with_ghosts(frame, doc, key[3], doc.time_s, self.onion)
        self._last_frame, self._last_key, self._last_pose = frame, key, pose
        return frame

    # ------------------------------------------------------------------ the GL window (QOpenGLWidget's calls)
    @property
    def gl_window(self) -> QOpenGLWindow:
        """The QOpenGLWindow the picture is drawn in (inside this widget's window container)."""
        return self._gl

    def update(self, *args) -> None:
        """Schedule a repaint of the picture (with arguments: QWidget's update of a region)."""
        if args:
            QWidget.update(self, *args)
        else:
            self._gl.update()

    def makeCurrent(self) -> None:  # noqa: N802 - QOpenGLWidget's name
        self._gl.makeCurrent()

    def doneCurrent(self) -> None:  # noqa: N802 - QOpenGLWidget's name
        self._gl.doneCurrent()

    def context(self):
        return self._gl.context()

    def isValid(self) -> bool:  # noqa: N802 - QOpenGLWidget's name
        return self._gl.isValid()

    def defaultFramebufferObject(self) -> int:  # noqa: N802 - QOpenGLWidget's name
        return self._gl.defaultFramebufferObject()

    def _device_size(self) -> tuple[int, int]:
        ratio = self._gl.devicePixelRatio()
        return max(1, round(self.width() * ratio)), max(1, round(self.height() * ratio))

    def grabFramebuffer(self) -> QImage:  # noqa: N802 - QOpenGLWidget's name
        """The picture as the next paint draws it (``render_quality``), rendered offscreen; a null
        image before the GL window is initialised or without GL 3.3."""
        if self.renderer is None or not self._gl.isValid():
            return QImage()
        self.makeCurrent()
        try:
            w, h = self._device_size()
            scale, samples = self.render_quality
            pixels = self._target.read(self.renderer, self.build(), w, h, scale, samples)
        finally:
            self.doneCurrent()
        self.paint_count += 1
        self.frame_drawn.emit()
        image = QImage(pixels.data, w, h, 4 * w, QImage.Format.Format_RGBA8888).copy()
        image.setDevicePixelRatio(self._gl.devicePixelRatio())
        return image.convertToFormat(QImage.Format.Format_RGB32)

    def resizeEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().resizeEvent(event)
        self._container.setGeometry(self.rect())
        self.header.raise_()

    def paintEvent(self, event) -> None:  # noqa: N802 - Qt override
        # On screen the GL window covers this; in grab()/render() (of this or of the main window)
        # this is the picture, since a native window's pixels are not in a widget grab.
        image = self.grabFramebuffer() if self.renderer is not None else QImage()
        painter = QPainter(self)
        if image.isNull():
            painter.fillRect(self.rect(), QColor("#202020"))
        else:
            painter.drawImage(self.rect(), image)
        painter.end()

    def initializeGL(self) -> None:  # noqa: N802 - Qt override
        from animeditor.render.gl.render_target import RenderTarget
        from animeditor.render.gl.renderer import Renderer, gl_info

        renderer = Renderer()
        try:
            renderer.initialize()
        except Exception as exc:  # no GL 3.3 here: say so in the viewport instead of crashing the editor
            self.gl_error = f"OpenGL 3.3 is not available: {exc}"
            return
        self.renderer = renderer
        self._target = RenderTarget()
        self.software_gl = any(name in gl_info()["renderer"].lower() for name in SOFTWARE_GL)
        # The GL window's destructor makes its context current, then deletes it: release there. A
        # function of the GL objects, not a method of the viewport (which is being destroyed then).
        target = self._target

        def release_gl() -> None:
            renderer.release()
            target.release()

        self.context().aboutToBeDestroyed.connect(release_gl)

    def paintGL(self) -> None:  # noqa: N802 - Qt override
        if self.renderer is None:
            if self.gl_error:  # say why there is no picture rather than show a black rectangle
                painter = QPainter(self._gl)
                painter.fillRect(self.rect(), QColor("#202020"))
                painter.setPen(QColor("#e08080"))
                painter.drawText(self.rect().adjusted(20, 20, -20, -20), Qt.TextFlag.TextWordWrap
                                 | Qt.AlignmentFlag.AlignCenter, self.gl_error)
                painter.end()
            return
        w, h = self._device_size()
        scale, samples = self.render_quality
        self._target.draw(self.renderer, self.build(), w, h, self.defaultFramebufferObject(), scale, samples)
        self.paint_count += 1
        self.frame_drawn.emit()

    # ------------------------------------------------------------------ picking and framing
    def pick_targets(self, object_ids=None) -> list[PickTarget]:
        """Boxes of the objects (all, or ``object_ids``) as last drawn; empties get a small box."""
        frame = self.build()  # the cached frame unless the scene changed
        wanted = set(self.document.objects) if object_ids is None else set(object_ids)
        targets = []
        seen = set()
        for draw in frame.meshes:
            if draw.object_id in wanted and draw.mesh.vertex_count:
                bmin, bmax = draw.mesh.bounds()
                targets.append(PickTarget(draw.object_id, bmin, bmax, draw.world_matrix))
                seen.add(draw.object_id)
        rest = [oid for oid in wanted if oid not in seen and oid in self.document.objects]
        if rest:
            pose = self._last_pose
            half = np.full(3, EMPTY_PICK_HALF_SIZE)
            for oid in rest:
                if self.document.objects[oid].visible and oid in pose.objects:
                    world = np.eye(4)
                    world[:3, 3] = pose.objects[oid].world_matrix[:3, 3]
                    targets.append(PickTarget(oid, -half, half, world))
        return targets

    def bone_segments(self) -> list[tuple[str, str, np.ndarray, np.ndarray]]:
        """(armature id, bone name, head, tail) of every drawn bone, scene space, as last drawn."""
        from animeditor.render.bone_draw import bone_segments

        self.build()
        return bone_segments(self.document, self._last_pose)

    def bone_at(self, x_px: float, y_px: float) -> tuple[str, str] | None:
        """The bone whose segment passes within BONE_PICK_PX of widget position (x, y), or None."""
        segments = self.bone_segments()
        if not segments:
            return None
        w, h = max(1, self.width()), max(1, self.height())
        vp = self.camera.projection_matrix(w / h) @ self.camera.view_matrix()
        heads, depth = project_points([s[2] for s in segments], vp, w, h)
        tails, depth_t = project_points([s[3] for s in segments], vp, w, h)
        hit = pick_segment(x_px, y_px, heads, tails, np.minimum(depth, depth_t), BONE_PICK_PX)
        return None if hit is None else (segments[hit][0], segments[hit][1])

    def object_at(self, x_px: float, y_px: float) -> str | None:
        """The object under widget position (x, y) (logical pixels from the top-left), or None."""
        w, h = max(1, self.width()), max(1, self.height())
        origin, direction = self.camera.ray_from_pixel(x_px, y_px, w, h)
        return pick(origin, direction, self.pick_targets())

    def _aspect(self) -> float:
        return max(1, self.width()) / max(1, self.height())

    def frame_all(self) -> None:
        """Fit every object (and every bone) into view (keeping the view direction)."""
        bones = [PickTarget(a, p, p, np.eye(4)) for a, _b, head, tail in self.bone_segments() for p in (head, tail)]
        self._frame_targets(self.pick_targets() + bones)

    def frame_selected(self) -> None:
        """Fit the selected objects into view; everything when nothing is selected."""
        targets = self.pick_targets(self.selection.objects) if self.selection.objects else []
        self._frame_targets(targets or self.pick_targets())

    def _frame_targets(self, targets: list[PickTarget]) -> None:
        bounds = world_bounds(targets)
        if bounds is None:
            self.set_camera(DEFAULT_CAMERA)
            return
        self.set_camera(self.camera.frame_bounds(bounds[0], bounds[1], self._aspect()))

    # ------------------------------------------------------------------ mouse
    def mousePressEvent(self, event: QMouseEvent) -> None:  # noqa: N802 - Qt override
        button, mods = event.button(), event.modifiers()
        if button == Qt.MouseButton.LeftButton:
            mode = "pan" if mods & Qt.KeyboardModifier.ShiftModifier and not mods & Qt.KeyboardModifier.AltModifier \
                else "orbit"
        elif button == Qt.MouseButton.MiddleButton:
            mode = "pan"
        else:
            return super().mousePressEvent(event)
        self.setFocus(Qt.FocusReason.MouseFocusReason)
        self._press = (event.position(), button, mode)
        self._drag_start_camera = self.camera
        self._dragging = False
        event.accept()

    def mouseMoveEvent(self, event: QMouseEvent) -> None:  # noqa: N802 - Qt override
        if self._press is None:
            return super().mouseMoveEvent(event)
        start, _button, mode = self._press
        delta = event.position() - start
        if not self._dragging and max(abs(delta.x()), abs(delta.y())) < CLICK_SLOP_PX:
            return
        self._dragging = True
        base = self._drag_start_camera
        if mode == "orbit":
            camera = base.orbit(-delta.x() * ORBIT_RAD_PER_PX, delta.y() * ORBIT_RAD_PER_PX)
        else:
            camera = base.pan(delta.x(), delta.y(), max(1, self.height()))
        self.set_camera(camera)
        event.accept()

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:  # noqa: N802 - Qt override
        if self._press is None or event.button() != self._press[1]:
            return super().mouseReleaseEvent(event)
        clicked = not self._dragging and self._press[1] == Qt.MouseButton.LeftButton
        self._press = None
        self._dragging = False
        if clicked:
            self._select_at(event.position(), event.modifiers())
        event.accept()

    def _select_at(self, pos: QPointF, mods) -> None:
        extend = bool(mods & (Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier))
        bone = self.bone_at(pos.x(), pos.y())
        if bone is not None:
            self.selection.select_bones([bone], extend=extend)
            return
        hit = self.object_at(pos.x(), pos.y())
        if hit is None:
            if not extend:
                self.selection.select_objects([])
        else:
            self.selection.select_objects([hit], extend=extend)

    def wheelEvent(self, event: QWheelEvent) -> None:  # noqa: N802 - Qt override
        notches = event.angleDelta().y() / 120.0
        if notches:
            self.set_camera(self.camera.dolly(WHEEL_DOLLY_PER_NOTCH ** notches))
        event.accept()

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 - Qt override
        if event.key() == Qt.Key.Key_Escape and self._press is not None:
            if self._drag_start_camera is not None:
                self.set_camera(self._drag_start_camera)
            self._press = None
            self._dragging = False
            event.accept()
            return
        super().keyPressEvent(event)
