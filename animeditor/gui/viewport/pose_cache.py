"""The poses the viewport drew, kept per (document revision, time, pending-values version).

Playback loops over the same frames: with the poses kept, the second time round a frame costs no
evaluation, only ``build_frame`` and the draw. The key says everything a pose depends on: the
document (one at a time: a different document empties the cache), its revision (every undoable
change bumps it), the time, and the version of the pending values (edits not keyed, shown by the
viewport's evaluation). Pure Python; poses are frozen values, so sharing them is safe.
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Callable

POSE_CACHE_SIZE = 512   # poses kept (least recently used dropped): two loops of a 10 s clip at 24 fps


class PoseCache:
    """``get(document, time_s, pending_version, evaluate)``: the cached pose, or ``evaluate()`` kept."""

    def __init__(self, size: int = POSE_CACHE_SIZE) -> None:
        if size < 1:
            raise ValueError(f"a pose cache holds at least 1 pose; got {size}")
        self.size = int(size)
        self._document = None
        self._poses: OrderedDict[tuple, object] = OrderedDict()
        self.hits = self.misses = 0

    def __len__(self) -> int:
        return len(self._poses)

    def get(self, document, time_s: float, pending_version: int, evaluate: Callable[[], object]):
        if document is not self._document:
            self._poses.clear()
            self._document = document
        key = (document.revision, float(time_s), pending_version)
        pose = self._poses.get(key)
        if pose is not None:
            self._poses.move_to_end(key)
            self.hits += 1
            return pose
        pose = evaluate()
        self.misses += 1
        self._poses[key] = pose
        if len(self._poses) > self.size:
            self._poses.popitem(last=False)
        return pose

    def clear(self) -> None:
        self._poses.clear()
        self._document = None
