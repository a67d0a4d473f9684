"""Framing in the curve editor: fit the view to curves (Home, a selection change) or to the selected keys (F).

Whole curves are framed with their keys, the curve between its first and last key and the Bezier
handles of every key (a handle is drawn only for a selected key, but one far out bends the curve
and is one click away); the selected keys with their handles; rotation tracks' components (drawn
read-only, ``tracks``) by the points their caller passes.
"""

from __future__ import annotations

import numpy as np

from animeditor.core import vocabulary as V


def frame_curves(editor, curve_ids, selected_only: bool, extra=()) -> bool:
    """Set ``editor.view_box``'s range to the keys (and handles, and for whole curves the curve
    between its first and last key) of ``curve_ids``; with ``selected_only`` only the selected
    keys and their handles count. ``extra``: more (frames, display values) pairs to fit (the
    rotation tracks' components). False when there was nothing to frame."""
    xs, ys = [a for a, _ in extra], [b for _, b in extra]
    for cid in curve_ids:
        marks = editor.marks(cid)
        if not len(marks.x):
            continue
        pick = marks.selected if selected_only else slice(None)
        xs.append(marks.x[pick])
        ys.append(marks.y[pick])
        for side in (marks.left, marks.right):
            xs.append(side.points[:, 0])
            ys.append(side.points[:, 1])
        if not selected_only and len(marks.x) > 1:
            curve = editor.curve(cid)
            t0, t1 = curve.time_range()
            mapping = editor.mapping(cid)
            ys.append(mapping.to_display(curve.sample(np.linspace(t0, t1, 200))))
            bezier = np.asarray(curve.interp) == V.BEZIER
            fps = editor.document.fps
            # a left handle shapes the segment before its key, a right one the segment it starts
            for points, used in ((curve.handle_left[1:], bezier[:-1]), (curve.handle_right[:-1], bezier[:-1])):
                xs.append(points[used, 0] * fps)
                ys.append(mapping.to_display(points[used, 1]))
    xs = [a for a in xs if len(a)]
    ys = [a for a in ys if len(a)]
    if not xs:
        if selected_only:
            return False
        doc = editor.document
        editor.view_box.setRange(xRange=(doc.frame_start, doc.frame_end), yRange=(-1, 1), padding=0.05)
        return True
    x = np.concatenate(xs)
    y = np.concatenate(ys)
    x0, x1 = float(x.min()), float(x.max())
    y0, y1 = float(y.min()), float(y.max())
    if x1 - x0 < 1:
        x0, x1 = x0 - 5, x1 + 5
    if y1 - y0 < 1e-6:
        y0, y1 = y0 - 1, y1 + 1
    editor.view_box.setRange(xRange=(x0, x1), yRange=(y0, y1), padding=0.08)
    return True
