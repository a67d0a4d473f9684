"""A document with actions and clip layers for the GUI tests and screenshots: object 'ball' with
action 'walk' active (x 0 → 2 over a second), 'run' stored (x 0 → 6, y 1), and an empty 'box'."""

from __future__ import annotations

from animeditor.core.actions import edits
from animeditor.core.actions.action import Action
from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.scene_object import SceneObject

FPS = 24.0


def line(target: str, v0: float, v1: float, t1: float = 1.0) -> Curve:
    return Curve.from_keys(target, [Key("a", 0.0, v0, interp="linear"), Key("b", t1, v1, interp="linear")])


def two_actions() -> Document:
    doc = Document.from_parts(fps=FPS, frame_range=(0, 72), objects={
        "ball": SceneObject("Ball", kind="mesh", data={"mesh": {"primitive": "sphere"}}),
        "box": SceneObject("Box", kind="mesh", data={"mesh": {"primitive": "cube"}})})
    doc.apply_patch({("curves", "walk_x"): line("ball/location[0]", 0.0, 2.0)})
    patch, _ = edits.create_action_from(doc, "ball", "walk")
    doc.apply_patch(patch)
    doc.apply_patch({("actions", "run"): Action("run", (0, 24), {
        "run_x": line("ball/location[0]", 0.0, 6.0), "run_y": line("ball/location[1]", 1.0, 1.0)})})
    return doc


def cross_faded() -> Document:
    """two_actions() with walk pushed down and cross-faded to run at 1 s over 0.5 s."""
    doc = two_actions()
    patch, _ = edits.cross_fade(doc, "ball", "run", 1.0, 0.5)
    doc.apply_patch(patch)
    return doc
