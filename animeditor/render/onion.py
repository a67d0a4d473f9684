"""Onion skinning: translucent ghosts of an object's mesh at other times, for the viewport only.

``OnionSettings`` says which times: ``before`` / ``after`` ghosts every ``step`` frames around the
current time (``mode="frames"``), or at the object's neighbouring keys (``mode="keys"``: the
``before`` keys before the current time and the ``after`` keys after it, of the object's own curves
and rotation tracks). :func:`ghost_times` lists them; :func:`onion_ghosts` makes the ghost draws:
the object's evaluated mesh at each time (morphed and skinned on the CPU into a plain mesh), tinted
red-ish before and green-ish after (as Blender's and Maya's onion skins), fading with distance from
the current time (alpha ``opacity * (n - k + 1) / n`` for the k-th ghost of n on a side).
:func:`with_ghosts` adds them to a ``RenderFrame`` (its ``ghosts``; ``render.gl`` draws them in the
transparent pass, depth-tested without depth writes). Exports and offline renders never call it.

The ghosts of one time are built once per document revision (one evaluation for every object
that needs a ghost then) and kept in an LRU of at least :data:`CACHE_SIZE` times (two loops of the
frame range if longer), so playback re-evaluates only the times it has not seen: each frame moves
the ghost times along, and after one loop every time is cached.

May import: ``render.build``, ``render.frame``, ``core``. Imported by ``gui.viewport``.
"""

from __future__ import annotations

import weakref
from collections import OrderedDict
from dataclasses import dataclass, replace
from typing import Iterable

import numpy as np

from animeditor.core.document import Document
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.target import target_object_id
from animeditor.render.frame import MeshDraw, RenderFrame

BEFORE_TINT = (1.0, 0.32, 0.28)   # red-ish: the past
AFTER_TINT = (0.30, 0.95, 0.40)   # green-ish: the future
CACHE_SIZE = 256
ONION_MODES = ("frames", "keys")
_KEY_EPSILON_S = 1e-6


@dataclass(frozen=True, slots=True)
class OnionSettings:
    """``enabled``; ``before`` / ``after`` ghost counts (0..32); ``step`` frames between ghosts (frames
    mode, >= 1); ``mode`` ``"frames"`` or ``"keys"``; ``opacity`` of the nearest ghost (0..1)."""

    enabled: bool = False
    before: int = 2
    after: int = 2
    step: int = 2
    mode: str = "frames"
    opacity: float = 0.35

    def __post_init__(self) -> None:
        for name in ("before", "after"):
            value = getattr(self, name)
            if not isinstance(value, (int, np.integer)) or not 0 <= value <= 32:
                raise ValueError(f"onion skin {name} must be a whole number from 0 to 32; got {value!r}")
        if not isinstance(self.step, (int, np.integer)) or self.step < 1:
            raise ValueError(f"onion skin step must be a whole number of frames >= 1; got {self.step!r}")
        if self.mode not in ONION_MODES:
            raise ValueError(f"onion skin mode must be one of {', '.join(ONION_MODES)}; got {self.mode!r}")
        if not 0.0 < float(self.opacity) <= 1.0:
            raise ValueError(f"onion skin opacity must be in (0, 1]; got {self.opacity!r}")


@dataclass(frozen=True, slots=True)
class GhostTime:
    """One ghost: its ``time_s``, ``side`` (-1 before, +1 after) and ``rank`` (1 = nearest on its side)."""

    time_s: float
    side: int
    rank: int


def object_key_times(document: Document, object_id: str) -> np.ndarray:
    """Sorted key times (k,) of the object's own curves and rotation tracks (its bones' included), and
    of its armature's when it is skinned (what moves it)."""
    owners = {object_id}
    obj = document.objects.get(object_id)
    skin = obj.data.get("skin") if obj is not None else None
    if isinstance(skin, dict) and isinstance(skin.get("armature"), str):
        owners.add(skin["armature"])
    times = [c.times for c in document.curves.values() if target_object_id(c.target) in owners]
    times += [t.times for t in document.rotation_tracks.values() if target_object_id(t.target) in owners]
    return np.unique(np.concatenate(times)) if times else np.zeros(0)


def ghost_times(document: Document, object_id: str, time_s: float, settings: OnionSettings) -> list[GhostTime]:
    """The ghosts' times around ``time_s``, nearest first on each side, within the document's frame range
    (frames mode) or at the object's keys (keys mode). Empty when the settings are off."""
    if not settings.enabled:
        return []
    t = float(time_s)
    out: list[GhostTime] = []
    if settings.mode == "keys":
        keys = object_key_times(document, object_id)
        earlier = keys[keys < t - _KEY_EPSILON_S][::-1][:settings.before]
        later = keys[keys > t + _KEY_EPSILON_S][:settings.after]
        out += [GhostTime(float(k), -1, i + 1) for i, k in enumerate(earlier)]
        out += [GhostTime(float(k), 1, i + 1) for i, k in enumerate(later)]
        return out
    fps = document.fps
    start, end = document.frame_start / fps, document.frame_end / fps
    for side, count in ((-1, settings.before), (1, settings.after)):
        for rank in range(1, count + 1):
            ghost = t + side * rank * settings.step / fps
            if start - _KEY_EPSILON_S <= ghost <= end + _KEY_EPSILON_S:
                out.append(GhostTime(ghost, side, rank))
    return out


def ghost_color(ghost: GhostTime, settings: OnionSettings) -> tuple[float, float, float, float]:
    """The ghost's RGBA: the side's tint, fading with rank."""
    count = settings.before if ghost.side < 0 else settings.after
    alpha = float(settings.opacity) * (count - ghost.rank + 1) / max(count, 1)
    tint = BEFORE_TINT if ghost.side < 0 else AFTER_TINT
    return (tint[0], tint[1], tint[2], min(max(alpha, 0.02), 1.0))


# Per document (weakly), then (revision, object, time) -> the object's plain draws at that time.
_CACHE: "weakref.WeakKeyDictionary[Document, OrderedDict]" = weakref.WeakKeyDictionary()
stats = {"built": 0, "reused": 0}   # how many (object, ghost time)s were built / taken from the cache


def _plain(draw: MeshDraw, tag: str) -> MeshDraw:
    """``draw`` as a plain untextured mesh draw: a morph blended and a skin applied on the CPU."""
    if draw.morph is None and draw.skin is None:
        return replace(draw, texture=None, vertex_colors=None, selected=False)
    mesh = draw.mesh
    positions, normals = mesh.positions, mesh.normals
    if draw.morph is not None:
        positions, normals = draw.morph.cpu_blend()
    if draw.skin is not None:
        positions, normals = draw.skin.cpu_skin(positions, normals)
    plain = Mesh(np.asarray(positions, np.float64), np.asarray(normals, np.float64), mesh.uvs, mesh.faces,
                 mesh.name)
    return MeshDraw(draw.object_id, plain, draw.world_matrix, draw.color, lit=draw.lit,
                    flat_shading=draw.flat_shading, mesh_key=f"onion:{tag}")


def _draws_at(document: Document, object_ids: tuple[str, ...], time_s: float, camera) -> dict[str, tuple]:
    """The plain draws of each of ``object_ids`` at ``time_s``: one evaluation for all those not cached."""
    from animeditor.render.build import build_frame

    cache = _CACHE.setdefault(document, OrderedDict())
    key = (document.revision, round(float(time_s), 9))
    got = cache.get(key)
    if got is None:
        got = cache[key] = {}
    cache.move_to_end(key)
    missing = tuple(oid for oid in object_ids if oid not in got)
    stats["reused"] += len(object_ids) - len(missing)
    if missing:
        stats["built"] += len(missing)
        frame = build_frame(document, float(time_s), camera, only=missing, show_bones=False,
                            show_grid=False, show_axes=False)
        tag = f"@{key[1]!r}#{document.revision}"
        for oid in missing:
            got[oid] = tuple(_plain(d, f"{oid}{tag}/{i}")
                             for i, d in enumerate(d for d in frame.meshes if d.object_id == oid))
    # Enough times for a whole loop of the frame range on both sides, so playback never thrashes the LRU.
    limit = max(CACHE_SIZE, 2 * (document.frame_end - document.frame_start + 1))
    while len(cache) > limit:
        cache.popitem(last=False)
    return got


def ghosted_objects(document: Document, selected: Iterable[str]) -> list[str]:
    """What onion skins show for a selection: the selected objects, an armature standing for the
    meshes skinned to it (it has no mesh of its own)."""
    out: dict[str, None] = {}
    for oid in selected:
        obj = document.objects.get(oid)
        if obj is None:
            continue
        if obj.kind == "armature":
            for mid, mesh in document.objects.items():
                skin = mesh.data.get("skin")
                if isinstance(skin, dict) and skin.get("armature") == oid:
                    out[mid] = None
        else:
            out[oid] = None
    return list(out)


def onion_ghosts(document: Document, object_ids: Iterable[str], time_s: float, settings: OnionSettings,
                 camera) -> tuple[MeshDraw, ...]:
    """The ghost draws of ``object_ids`` around ``time_s`` (see the module docstring)."""
    if not settings.enabled:
        return ()
    wanted = [oid for oid in dict.fromkeys(object_ids)
              if oid in document.objects and document.objects[oid].visible]
    by_time: dict[float, list[tuple[str, GhostTime]]] = {}
    for oid in wanted:
        for ghost in ghost_times(document, oid, time_s, settings):
            by_time.setdefault(ghost.time_s, []).append((oid, ghost))
    out: list[MeshDraw] = []
    for t, entries in by_time.items():
        draws = _draws_at(document, tuple(oid for oid, _ in entries), t, camera)
        for oid, ghost in entries:
            color = ghost_color(ghost, settings)
            out += [replace(d, color=color, lit=True) for d in draws[oid]]
    order = {oid: i for i, oid in enumerate(wanted)}
    out.sort(key=lambda d: order[d.object_id])   # each object's ghosts together, nearest first on each side
    return tuple(out)


def with_ghosts(frame: RenderFrame, document: Document, object_ids: Iterable[str], time_s: float,
                settings: OnionSettings | None) -> RenderFrame:
    """``frame`` with the onion-skin ghosts of ``object_ids`` (a selection: see :func:`ghosted_objects`;
    the frame itself when off or none)."""
    if settings is None or not settings.enabled:
        return frame
    ghosts = onion_ghosts(document, ghosted_objects(document, object_ids), time_s, settings, frame.camera)
    return replace(frame, ghosts=ghosts) if ghosts else frame


__all__ = ["AFTER_TINT", "BEFORE_TINT", "GhostTime", "ONION_MODES", "OnionSettings", "ghost_color", "ghost_times",
           "ghosted_objects",
           "object_key_times", "onion_ghosts", "stats", "with_ghosts"]
