"""What pose modifiers do to objects, as functions of time the glTF exporter can sample.

An object placed by a follow-path binding moves by the modifier's output, not by its own curves.
When the path object and both objects' parents are static, its location and rotation over many
times are one vectorised :func:`~animeditor.core.paths.follow_path.place_on_path` call; otherwise (and for
any object whose exported channels disagree with :func:`~animeditor.core.evaluate.evaluate` at the
check frames) the model is evaluated time by time, which is exact but slower.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.paths.follow_path import FollowPath, place_on_path
from animeditor.core.rotation.matrix import decompose_trs
from animeditor.core.paths.spline_path import path_from_object
from animeditor.core.target import target_object_id

Truth = Callable[[np.ndarray], np.ndarray]


class EvaluatedTruth:
    """An object's local location / rotation (w, x, y, z) / scale at any times, by evaluating the
    document at each time (cached, since the exporter asks again for the same times)."""

    def __init__(self, document: Document, object_id: str) -> None:
        self._document = document
        self._object_id = object_id
        self._cache: dict[float, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def _at(self, t: float):
        got = self._cache.get(t)
        if got is None:
            pose = evaluate(self._document, t).objects[self._object_id]
            got = (np.array(pose.location), np.array(pose.rotation_quaternion), np.array(pose.scale))
            self._cache[t] = got
        return got

    def part(self, index: int) -> Truth:
        def truth(times):
            times = np.asarray(times, dtype=np.float64).reshape(-1)
            if times.size == 0:
                return np.zeros((0, 4 if index == 1 else 3))
            return np.stack([self._at(float(t))[index] for t in times])

        return truth

    def truths(self) -> dict[str, Truth]:
        return {"location": self.part(0), "rotation": self.part(1), "scale": self.part(2)}


def _is_static(document: Document, object_id: str, animated: set[str]) -> bool:
    """Neither the object nor any of its parents is animated or placed by a modifier."""
    seen: set[str] = set()
    oid: str | None = object_id
    while oid is not None and oid in document.objects and oid not in seen:
        if oid in animated or "follow_path" in document.objects[oid].data:
            return False
        seen.add(oid)
        oid = document.objects[oid].parent
    return True


def _follow_path_truths(document: Document, oid: str, animated: set[str], t0: float) -> dict[str, Truth] | None:
    """Vectorised location/rotation of a follow-path object, or None when the fast path does not apply."""
    obj = document.objects[oid]
    try:
        binding = FollowPath.from_data(obj.data["follow_path"])
        path_obj = document.objects[binding.path]
        path = path_from_object(path_obj)
    except (ValueError, KeyError):
        return None
    if not _is_static(document, binding.path, animated):
        return None
    if obj.parent is not None and not _is_static(document, obj.parent, animated):
        return None
    pose = evaluate(document, t0)
    path_world = np.array(pose.objects[binding.path].world_matrix)
    parent = None if obj.parent is None else np.array(pose.objects[obj.parent].world_matrix)
    progress_curve = document.curve_for(f"{oid}/path_progress")
    rest_progress = float(obj.value("path_progress")[0])

    def place(times):
        times = np.asarray(times, dtype=np.float64).reshape(-1)
        progress = progress_curve[1].sample(times, document.fps) if progress_curve else np.full(times.shape, rest_progress)
        position, q = place_on_path(path, path_world, progress, binding)
        position = np.asarray(position).reshape(-1, 3)
        q = np.asarray(q).reshape(-1, 4)
        if parent is not None:
            position = np.linalg.solve(parent, np.concatenate([position, np.ones((position.shape[0], 1))]).T).T[:, :3]
            q = quat.multiply(quat.conjugate(decompose_trs(parent)[1]), q)
        return position, quat.normalize(q)

    truths: dict[str, Truth] = {"location": lambda t: place(t)[0]}
    if binding.orient_to_path:  # otherwise its own rotation channel stays in charge
        truths["rotation"] = lambda t: place(t)[1]
    return truths


def modifier_truths(document: Document, t0: float) -> dict[str, dict[str, Truth]]:
    """``{object: {"location"|"rotation": truth}}`` for the objects pose modifiers place."""
    animated = {target_object_id(c.target) for c in document.curves.values()}
    animated |= {target_object_id(t.target) for t in document.rotation_tracks.values()}
    out: dict[str, dict[str, Truth]] = {}
    for oid, obj in document.objects.items():
        if "follow_path" not in obj.data:
            continue
        truths = _follow_path_truths(document, oid, animated, t0)
        if truths is None:
            evaluated = EvaluatedTruth(document, oid).truths()
            truths = {"location": evaluated["location"], "rotation": evaluated["rotation"]}
        out[oid] = truths
    return out


def check_times(t0: float, t1: float, fps: float, count: int = 25) -> np.ndarray:
    """Frame times spread over [t0, t1] where the export is compared with ``evaluate`` (at most ``count``)."""
    frames = np.arange(np.ceil(t0 * fps - 1e-9), np.floor(t1 * fps + 1e-9) + 1)
    if frames.size > count:
        frames = frames[np.round(np.linspace(0, frames.size - 1, count)).astype(np.intp)]
    return np.unique(np.concatenate([frames / fps, [t0, t1]]))


def evaluated_locals(document: Document, times: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Every object's local (location (m, 3), rotation (m, 4), scale (m, 3)) at ``times``, by evaluate."""
    out: dict[str, list[list[np.ndarray]]] = {oid: [[], [], []] for oid in document.objects}
    for t in times:
        pose = evaluate(document, float(t))
        for oid, op in pose.objects.items():
            entry = out[oid]
            entry[0].append(np.array(op.location))
            entry[1].append(np.array(op.rotation_quaternion))
            entry[2].append(np.array(op.scale))
    return {oid: tuple(np.array(v).reshape(len(times), -1) for v in entry) for oid, entry in out.items()}


__all__ = ["EvaluatedTruth", "check_times", "evaluated_locals", "modifier_truths"]
