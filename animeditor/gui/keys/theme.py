"""Colours and sizes shared by the dope sheet and the curve editor (a dark theme, Blender-like).

Keys are coloured by the interpolation of the segment they start, in four classes shown in each
editor's legend: Bezier (light grey, Blender's plain keyframe colour), Linear (blue), Constant
(red, a "hold"), Easing (green, any of Blender's easing interpolations). Selected keys get
Blender's orange.
"""

from __future__ import annotations

import colorsys

import numpy as np
from PySide6.QtGui import QColor

from animeditor.core import vocabulary as V

INTERP_CLASSES: tuple[str, ...] = ("Bezier", "Linear", "Constant", "Easing")

# interp code -> class index (0 Bezier, 1 Linear, 2 Constant, 3 Easing)
_CLASS_OF_CODE = np.array([{V.CONSTANT: 2, V.LINEAR: 1, V.BEZIER: 0}.get(code, 3)
                           for code in range(len(V.INTERPOLATIONS))], dtype=np.int8)

KEY_FILL: tuple[QColor, ...] = (QColor("#e4e4e4"), QColor("#6fb2ff"), QColor("#f07070"), QColor("#72d27a"))
KEY_OUTLINE = QColor("#141414")
SUMMARY_KEY = QColor("#bdbdbd")
CURVE_KEY = QColor("#e8e8e8")          # unselected keys on a curve (the curve's colour shows the channel)
SELECTED = QColor("#ffa833")            # Blender's selected keyframe orange
SELECTED_OUTLINE = QColor("#fff1c4")

BACKGROUND = QColor("#2a2a2a")
ROW_EVEN = QColor("#2e2e2e")
ROW_ODD = QColor("#2a2a2a")
GROUP_ROW = QColor("#3b3f46")
GROUP_ROW_ACTIVE = QColor("#45536a")    # the group of a selected object
CHANNEL_PANEL = QColor("#252525")
TEXT = QColor("#d8d8d8")
TEXT_DIM = QColor("#9a9a9a")
GRID = QColor(255, 255, 255, 18)
GRID_MAJOR = QColor(255, 255, 255, 34)
OUT_OF_RANGE = QColor(0, 0, 0, 80)      # shading outside [frame_start, frame_end]
RULER = QColor("#1f1f1f")
RULER_TEXT = QColor("#b8b8b8")
PLAYHEAD = QColor("#4f8ff0")            # Blender's playhead blue
PLAYHEAD_TEXT = QColor("#ffffff")
HINT_BACKGROUND = QColor(20, 20, 20, 210)
BOX_FILL = QColor(255, 255, 255, 24)
BOX_EDGE = QColor(255, 255, 255, 140)

# Header bars of the editors (object name "editorHeader"), styled here so they match the canvases.
HEADER_STYLE = f"""
#editorHeader {{ background: {RULER.name()}; border-bottom: 1px solid #151515; }}
#editorHeader QToolButton {{ color: {TEXT.name()}; background: #3a3a3a; border: 1px solid #1c1c1c;
                             border-radius: 3px; padding: 1px 8px; }}
#editorHeader QToolButton:hover {{ background: #474747; }}
#editorHeader QToolButton:checked {{ background: #4f6d9a; }}
#editorHeader QToolButton::menu-indicator {{ image: none; }}
#editorHeader QLabel {{ color: {TEXT_DIM.name()}; }}
"""
SPLITTER_STYLE = "QSplitter::handle { background: #151515; }"


def interp_classes(interp_codes: np.ndarray) -> np.ndarray:
    """(n,) int8 class index (see INTERP_CLASSES) of each key's interpolation code."""
    return _CLASS_OF_CODE[np.asarray(interp_codes, dtype=np.intp)]


# Blender colours X/Y/Z channels red/green/blue; properties get their own shade so location X and
# rotation X are told apart when shown together.
_COMPONENT_HUES = (0.0, 0.33, 0.6, 0.13)
_PROPERTY_SHADES = {"location": (0.62, 0.95), "rotation_euler": (0.45, 0.98), "scale": (0.75, 0.78)}


def channel_color(prop: str, component_index: int, object_index: int = 0) -> QColor:
    """The curve colour of a channel: hue from the component, shade from the property, and a small
    hue shift per object so the same channel of two objects differs."""
    hue = _COMPONENT_HUES[component_index % len(_COMPONENT_HUES)]
    if component_index >= len(_COMPONENT_HUES):
        hue = (0.07 * component_index) % 1.0
    saturation, value = _PROPERTY_SHADES.get(prop, (0.5, 0.9))
    if prop not in _PROPERTY_SHADES:
        hue = (hue + 0.5 + 0.11 * (sum(map(ord, prop)) % 5)) % 1.0
    hue = (hue + 0.045 * (object_index % 5)) % 1.0
    r, g, b = colorsys.hsv_to_rgb(hue, saturation, value)
    return QColor.fromRgbF(r, g, b)


def curve_color(document, curve_id: str) -> QColor:
    """The colour of a curve in both editors (from its target; grey when the target is malformed)."""
    from animeditor.core.target import parse_target

    try:
        t = parse_target(document.curves[curve_id].target)
    except (KeyError, ValueError):
        return TEXT_DIM
    objects = list(document.objects)
    index = t.component if isinstance(t.component, int) else 0
    return channel_color(t.property, index, objects.index(t.object_id) if t.object_id in objects else 0)
