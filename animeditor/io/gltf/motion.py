"""An object's animation as glTF channels: translation, rotation and scale over the frame range.

What each property becomes:
- ``location``/``scale`` curves (or rest values): a vector channel, exact where glTF can be
  (see :mod:`animeditor.io.gltf.channels`);
- a quaternion rotation track: STEP (constant keys) / LINEAR = slerp (slerp keys, long arcs of
  ``shortest_arc=False`` split in three so each part is a short arc); nlerp and squad are sampled;
- ``rotation_quaternion`` component curves: glTF normalises a CUBICSPLINE rotation exactly as the
  model normalises the components, so linear and cubic components are exact as CUBICSPLINE;
- Euler curves: glTF has no Euler angles. Constant keys give STEP quaternions; anything else is
  sampled into slerp keys on the frame grid, refined until the angle error is within tolerance;
- objects placed by a pose modifier (``follow_path``): their location (and rotation when oriented
  to the path) is the modifier's output, sampled the same way.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from animeditor.core.curves.curve_eval import DEFAULT_FPS
from animeditor.core.rotation import quaternion as quat
from animeditor.core.document import Document
from animeditor.core.rotation.euler import quat_from_euler
from animeditor.core.rotation.quaternion_keys import QUAT_CONSTANT, QUAT_SLERP
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.target import parse_target
from animeditor.io.gltf.channels import (
    CUBICSPLINE, LINEAR, SAMPLE_TOLERANCE, STEP, ChannelFit, SamplerKeys, build_sampler, lane_truth,
    pieces_to_sample, sample_channels,
)
from animeditor.io.gltf.pieces import OTHER, Pieces, curve_pieces, one_sided, stack_pieces

Truth = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True, slots=True, eq=False)
class ChannelPlan:
    """One glTF channel: ``path`` is translation | rotation | scale | weights, or a JSON pointer for
    KHR_animation_pointer; ``source`` says what it came from (for the report); ``unit`` its error unit."""

    object_id: str
    path: str
    keys: SamplerKeys
    fit: ChannelFit
    source: str
    unit: str
    truth: Truth


def channel_owner(document: Document, owner: str):
    """What owns channels: the object ``owner``, or the bone of ``"<armature>/bones[<bone>]"`` (a
    ``core.skeleton.armature.Bone``, which reads its values and components as an object does)."""
    if owner in document.objects:
        return document.objects[owner]
    from animeditor.core.skeleton.armature import armature_of

    t = parse_target(f"{owner}/location")
    return armature_of(document.objects[t.object_id]).bone(t.bone)


def curves_by_component(document: Document) -> dict[str, dict[str, dict[int, object]]]:
    """``{owner: {property: {component index: Curve}}}`` for every curve with a valid target; the
    owner is an object id, or ``"<armature>/bones[<bone>]"`` for a bone's curves."""
    out: dict[str, dict[str, dict[int, object]]] = {}
    for curve in document.curves.values():
        try:
            t = parse_target(curve.target)
            index = channel_owner(document, t.owner).component_index(t.property, t.component)
        except (ValueError, KeyError):
            continue
        out.setdefault(t.owner, {}).setdefault(t.property, {})[index] = curve
    return out


def track_of(document: Document, object_id: str) -> RotationTrack | None:
    """The rotation track driving ``object_id`` (an object or a bone owner) in quaternion mode (the
    last one, as evaluate does)."""
    found = None
    for track in document.rotation_tracks.values():
        if track.target == f"{object_id}/rotation_quaternion" and len(track):
            found = track
    return found


def property_pieces(curves: dict[int, object], rest, t0: float, t1: float, fps: float = DEFAULT_FPS,
                    dense: bool = False) -> Pieces:
    """Pieces of a vector property: each component's curve (sampled at ``fps``, the document's), or
    its rest value. ``dense``: its truth is to be sampled finely (see ``curve_pieces``)."""
    rest = tuple(rest)
    return stack_pieces([curve_pieces(curves.get(i), rest[i], t0, t1, fps, dense) for i in range(len(rest))])


def _min_gap(t1: float) -> float:
    return max(4e-5, 64.0 * float(np.spacing(np.float32(max(abs(t1), 1.0)))))


# ---------------------------------------------------------------------------- rotations
def euler_rotation_pieces(curves: dict[int, object], rest, order: str, t0: float, t1: float,
                          fps: float = DEFAULT_FPS) -> Pieces:
    """Quaternion pieces of Euler curves: constant where every angle is constant, else sampled."""
    e = property_pieces(curves, rest, t0, t1, fps, dense=True)
    degree = np.where(e.degree == 0, 0, OTHER).astype(np.int8)
    zero = np.zeros((e.count, 4))
    return Pieces(e.breaks, degree, quat_from_euler(e.v0, order), quat_from_euler(e.v1, order), zero, zero.copy(),
                  EulerTruth(e.truth, order))


class EulerTruth:
    """The quaternions (m, 4) of Euler angles given by ``angles(times) -> (m, 3)`` in ``order``."""

    def __init__(self, angles: Truth, order: str) -> None:
        self.angles, self.order = angles, order

    def __call__(self, times) -> np.ndarray:
        return quat_from_euler(self.angles(np.asarray(times, dtype=np.float64)), self.order)


def _euler_lane_truth(truths: list[EulerTruth]):
    """Several Euler channels' model at (times, lanes): each channel's angles on its run of times,
    then every order's quaternions in one conversion."""
    angles = lane_truth([t.angles for t in truths])
    orders = np.array([t.order for t in truths])

    def truth(t, lanes):
        if not lanes.size:
            return np.zeros((0, 4))
        a = angles(t, lanes)
        lane_order = orders[lanes]
        if (lane_order == lane_order[0]).all():
            return quat_from_euler(a, str(lane_order[0]))
        out = np.empty((a.shape[0], 4))
        for order in np.unique(lane_order).tolist():
            rows = lane_order == order
            out[rows] = quat_from_euler(a[rows], order)
        return out

    return truth


def sample_rotations(channels: dict[str, Pieces], fps: float, tol: float = SAMPLE_TOLERANCE,
                     rows_per_batch: int = 2_000, workers: int | None = None,
                     step: Callable[[float], None] | None = None) -> dict[str, tuple[SamplerKeys, ChannelFit]]:
    """The sampler keys and fits of many objects' Euler rotations (``{owner: pieces}`` from
    :func:`euler_rotation_pieces`), each what ``build_sampler`` gives it alone, with the sampling
    done for all of them together, a batch of channels at a time (their pieces spanning about
    ``rows_per_batch`` frames), for ``object_channels``. Channels that are not sampled (constant keys: STEP)
    are left out.

    Batches are independent and run on ``workers`` threads (default: up to 4, one per core; numpy
    releases the GIL in its loops), so the result does not depend on how many. ``step(fraction)``
    is called in the caller's thread as batches finish; if it raises (a cancelled export), batches
    not yet started are dropped and the exception propagates."""
    todo = [(owner, p, which) for owner, p in channels.items()
            if isinstance(p.truth, EulerTruth) and (which := pieces_to_sample(p, (STEP,))) is not None and which.size]
    # A channel's weight: the frames its pieces span (a long piece refines into as many samples).
    weights = [float(np.maximum(1.0, np.ceil((p.breaks[w + 1] - p.breaks[w]) * fps)).sum()) for _, p, w in todo]
    batches: list[list[tuple[str, Pieces, np.ndarray]]] = []
    start = 0
    while start < len(todo):
        stop, rows = start, 0.0
        while stop < len(todo) and (stop == start or rows + weights[stop] <= rows_per_batch):
            rows += weights[stop]
            stop += 1
        batches.append(todo[start:stop])
        start = stop

    def run(batch):
        found = sample_channels([(p, which) for _, p, which in batch], fps, True, tol,
                                truth=_euler_lane_truth([p.truth for _, p, _ in batch]))
        return [build_sampler(p, fps=fps, allowed=(STEP,), rotation=True, tol=tol, presampled=f)
                for (_, p, _), f in zip(batch, found)]

    workers = min(len(batches), 4, os.cpu_count() or 1) if workers is None else max(1, min(workers, len(batches)))
    out: dict[str, tuple[SamplerKeys, ChannelFit]] = {}

    def take(i, batch, found):
        out.update((owner, f) for (owner, _, _), f in zip(batch, found))
        if step is not None:
            step((i + 1) / len(batches))

    if workers <= 1:
        for i, batch in enumerate(batches):
            take(i, batch, run(batch))
        return out
    pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="gltf-sampling")
    try:
        futures = [pool.submit(run, batch) for batch in batches]
        for i, (batch, future) in enumerate(zip(batches, futures)):
            take(i, batch, future.result())
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    return out


def track_pieces(track: RotationTrack, t0: float, t1: float) -> Pieces:
    """Quaternion pieces of a rotation track: constant keys 0, slerp 1 (glTF LINEAR), others sampled."""
    times, keys = track.times, track.values
    extra = []
    for i in range(len(track) - 1):
        if (track.interp[i] == QUAT_SLERP and not track.shortest_arc
                and float(np.dot(keys[i], keys[i + 1])) < 0.0):
            # The long arc as keyed: three parts of at most 60° (in quaternion space) are short arcs.
            extra += [times[i] + (times[i + 1] - times[i]) / 3.0, times[i] + 2.0 * (times[i + 1] - times[i]) / 3.0]
    breaks = np.unique(np.concatenate([[t0, t1], times, extra]))
    breaks = breaks[(breaks >= t0) & (breaks <= t1)]
    a, b = breaks[:-1], breaks[1:]
    seg = np.searchsorted(times, 0.5 * (a + b), side="right") - 1
    degree = np.full(a.shape[0], OTHER, dtype=np.int8)
    outside = (seg < 0) | (seg >= len(track) - 1)
    code = track.interp[np.clip(seg, 0, len(track) - 1)]
    degree[(code == QUAT_SLERP) & ~outside] = 1
    degree[(code == QUAT_CONSTANT) | outside] = 0
    mid = track.sample(0.5 * (a + b))
    v0, v1 = track.sample(a), track.sample(b)
    v0[degree == 0] = mid[degree == 0]
    v1[degree == 0] = mid[degree == 0]
    # Within one slerp segment the track's own (aligned) signs are continuous; keep them.
    v1 = np.where((np.sum(v0 * v1, axis=1) < 0.0)[:, None], -v1, v1)
    zero = np.zeros((a.shape[0], 4))

    def truth(t):
        return track.sample(np.asarray(t, dtype=np.float64))

    return Pieces(breaks, degree, v0, v1, zero, zero.copy(), truth)


def quaternion_curve_pieces(curves: dict[int, object], rest, t0: float, t1: float, fps: float = DEFAULT_FPS) -> Pieces:
    """Pieces of ``rotation_quaternion`` component curves; their truth is the normalised quaternion."""
    p = property_pieces(curves, rest, t0, t1, fps)
    raw = p.truth

    def truth(t):
        return quat.normalize(raw(np.asarray(t, dtype=np.float64)))

    return replace(p, truth=truth)


# ---------------------------------------------------------------------------- baked (pose modifiers)
def sampled_pieces(truth: Truth, t0: float, t1: float, fps: float, rotation: bool = False) -> Pieces:
    """One piece per frame, all to be sampled (for values only a pose modifier knows)."""
    frames = np.arange(np.ceil(t0 * fps - 1e-9), np.floor(t1 * fps + 1e-9) + 1) / fps
    breaks = np.unique(np.concatenate([[t0, t1], frames]))
    breaks = breaks[(breaks >= t0) & (breaks <= t1)]
    if breaks.shape[0] > 2:
        gap = _min_gap(t1)
        keep = np.concatenate([[True], np.diff(breaks) >= gap])
        keep[-1] = True
        breaks = breaks[keep]
    h = np.diff(breaks)
    v0 = one_sided(truth, breaks[:-1], 1, h, rotation)
    v1 = one_sided(truth, breaks[1:], -1, h, rotation)
    k = breaks.shape[0] - 1
    zero = np.zeros((k, v0.shape[1]))
    return Pieces(breaks, np.full(k, OTHER, dtype=np.int8), v0, v1, zero, zero.copy(), truth)


# ---------------------------------------------------------------------------- one object
def _plan(oid: str, path: str, pieces: Pieces, fps: float, *, allowed, rotation: bool, source: str,
          unit: str, tol: float, keep_constant: bool = False,
          built: tuple[SamplerKeys, ChannelFit] | None = None) -> ChannelPlan | None:
    keys, fit = built or build_sampler(pieces, fps=fps, allowed=allowed, rotation=rotation, tol=tol)
    if rotation and keys.interpolation == CUBICSPLINE:
        norms = np.linalg.norm(keys.values, axis=1)
        if np.any(np.abs(norms - 1.0) > 1e-6):
            # glTF wants unit rotation values; non-unit keyed components are sampled instead.
            keys, fit = build_sampler(replace(pieces, degree=np.full(pieces.count, OTHER, dtype=np.int8)),
                                      fps=fps, allowed=(), rotation=True, tol=tol)
    if keys.count and np.all(keys.values == keys.values[0]) and not keep_constant:
        return None  # it never moves: the node's static value says it
    return ChannelPlan(oid, path, keys, fit, source, unit, pieces.truth)


def euler_pieces_of(document: Document, oid: str, curves: dict[str, dict[int, object]], t0: float, t1: float,
                    baked: dict[str, Truth] | None = None) -> Pieces | None:
    """The Euler rotation pieces ``object_channels`` would sample for ``oid``, or None when its
    rotation is not its Euler curves' (a pose modifier's, a quaternion's, or none)."""
    obj = channel_owner(document, oid)
    if "rotation" in (baked or {}) or obj.rotation_mode == "quaternion" or not curves.get("rotation_euler"):
        return None
    return euler_rotation_pieces(curves["rotation_euler"], obj.value("rotation_euler"), obj.rotation_mode, t0, t1,
                                 document.fps)


def object_channels(document: Document, oid: str, curves: dict[str, dict[int, object]], t0: float, t1: float,
                    *, baked: dict[str, Truth] | None = None, tol: float = SAMPLE_TOLERANCE,
                    keep_constant: bool = False,
                    euler: tuple[Pieces, tuple[SamplerKeys, ChannelFit] | None] | None = None) -> list[ChannelPlan]:
    """translation / rotation / scale channels of one object (those that change over [t0, t1]; all
    that have channels when ``keep_constant``: the node's static value is then not this animation's).

    ``baked``: truth functions replacing the model's own for ``"location"``/``"rotation"`` (the
    outputs of pose modifiers): (m,) times -> (m, 3) locations or (m, 4) quaternions (w, x, y, z).
    ``oid`` may name a bone (``"<armature>/bones[<bone>]"``): its pose channels, planned alike.
    ``euler``: its Euler rotation pieces (:func:`euler_pieces_of`) and their keys and fit
    (:func:`sample_rotations`, done with other objects'), when the caller has them.
    """
    obj = channel_owner(document, oid)
    fps = document.fps
    baked = baked or {}
    plans: list[ChannelPlan | None] = []
    vec = (STEP, LINEAR, CUBICSPLINE)
    if "location" in baked:
        plans.append(_plan(oid, "translation", sampled_pieces(baked["location"], t0, t1, fps), fps, allowed=vec,
                           rotation=False, source="location (pose modifier, sampled)", unit="m", tol=tol, keep_constant=keep_constant))
    elif curves.get("location"):
        plans.append(_plan(oid, "translation", property_pieces(curves["location"], obj.value("location"), t0, t1, fps),
                           fps, allowed=vec, rotation=False, source="location curves", unit="m", tol=tol, keep_constant=keep_constant))
    if "rotation" in baked:
        pieces = sampled_pieces(baked["rotation"], t0, t1, fps, rotation=True)
        allowed, source = (), "rotation (pose modifier, sampled)"
    elif obj.rotation_mode == "quaternion" and (track := track_of(document, oid)) is not None:
        pieces, allowed, source = track_pieces(track, t0, t1), (STEP, LINEAR), "rotation track"
    elif obj.rotation_mode == "quaternion" and curves.get("rotation_quaternion"):
        pieces = quaternion_curve_pieces(curves["rotation_quaternion"], obj.value("rotation_quaternion"), t0, t1, fps)
        allowed, source = (STEP, CUBICSPLINE), "rotation_quaternion curves"
    elif obj.rotation_mode != "quaternion" and curves.get("rotation_euler"):
        pieces = (euler[0] if euler is not None else
                  euler_rotation_pieces(curves["rotation_euler"], obj.value("rotation_euler"), obj.rotation_mode,
                                        t0, t1, fps))
        allowed, source = (STEP,), f"rotation_euler curves ({obj.rotation_mode})"
    else:
        pieces = None
    if pieces is not None:
        plans.append(_plan(oid, "rotation", pieces, fps, allowed=allowed, rotation=True, source=source,
                           unit="rad", tol=tol, keep_constant=keep_constant,
                           built=euler[1] if euler is not None else None))
    if curves.get("scale"):
        plans.append(_plan(oid, "scale", property_pieces(curves["scale"], obj.value("scale"), t0, t1, fps), fps,
                           allowed=vec, rotation=False, source="scale curves", unit="", tol=tol, keep_constant=keep_constant))
    return [p for p in plans if p is not None]


__all__ = ["ChannelPlan", "EulerTruth", "channel_owner", "curves_by_component", "euler_pieces_of", "euler_rotation_pieces",
           "object_channels", "property_pieces", "sample_rotations",
           "quaternion_curve_pieces", "sampled_pieces", "track_of", "track_pieces"]
