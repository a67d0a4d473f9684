"""The pyqtgraph pieces of the curve editor, forwarding mouse and key events to its tool.

:class:`CurveViewBox` turns left clicks and drags into the tool's select / drag / box-select calls
(middle drag still pans and right drag zooms, as pyqtgraph does); :class:`ScrubAxis` makes clicking
or dragging along the frame axis scrub; :class:`CurvePlotWidget` hands keys to the editor, claims
them before window shortcuts while it has focus, and while the tool runs a G or S hands it the
mouse: moves with no button held, and the click that confirms (left) or cancels (other buttons).
"""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtCore import QEvent, Qt


class CurveViewBox(pg.ViewBox):
    """A ViewBox whose left button belongs to the curve editor's tool."""

    def __init__(self, tool=None) -> None:
        super().__init__(enableMenu=False)
        self.tool = tool

    def mouseClickEvent(self, ev) -> None:  # noqa: N802 - pyqtgraph override
        if self.tool is None:
            return super().mouseClickEvent(ev)
        if ev.button() == Qt.MouseButton.LeftButton:
            ev.accept()
            self.tool.click(ev.scenePos(), ev.modifiers())
        elif ev.button() == Qt.MouseButton.RightButton:
            ev.accept()
            if not self.tool.cancel():
                self.tool.context_menu(ev.screenPos().toPoint())
        else:
            super().mouseClickEvent(ev)

    def mouseDragEvent(self, ev, axis=None) -> None:  # noqa: N802 - pyqtgraph override
        if self.tool is None or axis is not None or ev.button() != Qt.MouseButton.LeftButton:
            if self.tool is not None and self.tool.active() and ev.button() == Qt.MouseButton.RightButton:
                ev.accept()
                self.tool.cancel()  # right button during a drag cancels it, as in Blender
                return
            return super().mouseDragEvent(ev, axis)
        ev.accept()
        if ev.isStart():
            self.tool.begin_drag(ev.buttonDownScenePos(Qt.MouseButton.LeftButton), ev.scenePos(), ev.modifiers())
        elif ev.isFinish():
            self.tool.end_drag(ev.scenePos(), ev.modifiers())
        else:
            self.tool.drag_to(ev.scenePos(), ev.modifiers())


class ScrubAxis(pg.AxisItem):
    """The frame axis: left click or drag sets the current frame (snapped to whole frames)."""

    def __init__(self, scrub, **kwargs) -> None:
        super().__init__("bottom", **kwargs)
        self._scrub = scrub

    def _frame_at(self, scene_pos) -> float:
        return self.linkedView().mapSceneToView(scene_pos).x()

    def mouseClickEvent(self, ev) -> None:  # noqa: N802 - pyqtgraph override
        if ev.button() == Qt.MouseButton.LeftButton and self.linkedView() is not None:
            ev.accept()
            self._scrub(self._frame_at(ev.scenePos()))
        else:
            super().mouseClickEvent(ev)

    def mouseDragEvent(self, ev) -> None:  # noqa: N802 - pyqtgraph override
        if ev.button() == Qt.MouseButton.LeftButton and self.linkedView() is not None:
            ev.accept()
            self._scrub(self._frame_at(ev.scenePos()))
        else:
            super().mouseDragEvent(ev)


class CurvePlotWidget(pg.PlotWidget):
    """A PlotWidget passing key presses to ``key_handler(event) -> bool`` (True = handled)."""

    def __init__(self, view_box: CurveViewBox, bottom_axis: ScrubAxis, parent=None) -> None:
        super().__init__(parent, viewBox=view_box, axisItems={"bottom": bottom_axis}, enableMenu=False)
        self.key_handler = None
        self.claims_key = None
        self.tool = None                 # the CurveTool, for G and S
        self.last_scene_pos = None       # where the mouse last was (scene coordinates): G/S start there
        self._swallow_release = False
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)

    def event(self, event) -> bool:  # noqa: A003 - Qt override
        if (event.type() == QEvent.Type.ShortcutOverride and self.claims_key is not None
                and self.claims_key(event)):
            event.accept()
            return True
        if (event.type() == QEvent.Type.KeyPress and event.key() in (Qt.Key.Key_Tab, Qt.Key.Key_Backtab)
                and self.tool is not None and self.tool.modal()):
            self.keyPressEvent(event)  # Tab is the running G's (next typed component), not focus traversal
            return True
        return super().event(event)

    def mouseMoveEvent(self, event) -> None:  # noqa: N802 - Qt override
        self.last_scene_pos = self.mapToScene(event.position().toPoint())
        if self.tool is not None and self.tool.modal():
            self.tool.follow(self.mapToScene(event.position().toPoint()), event.modifiers())
            event.accept()
            return
        super().mouseMoveEvent(event)

    def mousePressEvent(self, event) -> None:  # noqa: N802 - Qt override
        if self.tool is not None and self.tool.modal_button(event.button()):
            self._swallow_release = True  # the click ended the G/S: the scene never sees it
            event.accept()
            return
        super().mousePressEvent(event)

    def mouseReleaseEvent(self, event) -> None:  # noqa: N802 - Qt override
        if self._swallow_release:
            self._swallow_release = False
            event.accept()
            return
        super().mouseReleaseEvent(event)

    def keyPressEvent(self, event) -> None:  # noqa: N802 - Qt override
        if self.key_handler is not None and self.key_handler(event):
            event.accept()
            return
        super().keyPressEvent(event)
