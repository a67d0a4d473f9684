"""The undoable edits the transport bar's fields make: the document's frame range and frame rate.

Each is one undo step named as a person reads it ("Frame range 0–96", "Frame rate 30 fps"); a value
that changes nothing pushes nothing. Bad values are refused with a ``ValueError`` that says why
(the bar shows it on the field) before anything is pushed.
"""

from __future__ import annotations

import math
import re

from animeditor.core.document import Document
from animeditor.gui.commands import push_patch

MAX_FRAME = 1_000_000
MAX_FPS = 1000.0


def set_frame_range(stack, document: Document, start: int | None = None, end: int | None = None,
                    merge_id: int = -1) -> bool:
    """Set the first and/or last frame (one undo step; the steps of one field drag, which share a
    ``merge_id``, merge into one); a start past the end pushes the end along and an end before the
    start the start, as Blender's fields do. Returns whether anything changed."""
    new_start = document.frame_start if start is None else int(start)
    new_end = document.frame_end if end is None else int(end)
    for name, value in (("start", new_start), ("end", new_end)):
        if abs(value) > MAX_FRAME:
            raise ValueError(f"the {name} frame must be within ±{MAX_FRAME:,}; got {value}")
    if new_start > new_end:
        if start is not None:
            new_end = new_start
        else:
            new_start = new_end
    patch = {}
    if new_start != document.frame_start:
        patch[("settings", "frame_start")] = new_start
    if new_end != document.frame_end:
        patch[("settings", "frame_end")] = new_end
    if not patch:
        return False
    text = f"Frame range {new_start}–{new_end}"
    push_patch(stack, document, patch, text, merge_id)
    top = stack.command(stack.index() - 1) if stack.index() > 0 else None
    if merge_id != -1 and top is not None and top.id() == merge_id:
        top.setText(text)   # a merged drag says where it ended
    return True


def parse_fps(text: str) -> float:
    """A frame rate typed by a person: ``"30"``, ``"29.97"``, ``"24 fps"``; ValueError saying why not."""
    cleaned = re.sub(r"\s*fps\s*$", "", text.strip(), flags=re.IGNORECASE).replace(",", ".")
    if not cleaned:
        raise ValueError("type a frame rate, like 24 or 29.97")
    try:
        fps = float(cleaned)
    except ValueError:
        raise ValueError(f"{text.strip()!r} is not a number of frames per second") from None
    if not math.isfinite(fps) or not 0 < fps <= MAX_FPS:
        raise ValueError(f"the frame rate must be above 0 and at most {MAX_FPS:g} fps; got {cleaned}")
    return fps


def set_fps(stack, document: Document, fps: float) -> bool:
    """Change the frame rate (one undo step; key times stay in seconds). Returns whether it changed."""
    fps = float(fps)
    if not math.isfinite(fps) or not 0 < fps <= MAX_FPS:
        raise ValueError(f"the frame rate must be above 0 and at most {MAX_FPS:g} fps; got {fps:g}")
    if fps == document.fps:
        return False
    push_patch(stack, document, {("settings", "fps"): fps}, f"Frame rate {fps:g} fps")
    return True


def format_fps(fps: float) -> str:
    return f"{fps:g} fps"
