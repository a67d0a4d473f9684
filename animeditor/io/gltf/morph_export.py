"""Morph objects as glTF morph targets, and their weights as a ``weights`` channel.

- A ``"morph_mesh"`` (blend shapes): the base mesh with one target per blend shape (POSITION and
  NORMAL displacements, names in ``mesh.extras.targetNames`` as Blender and three.js read them);
  the weights are the ``morph_weight`` curves clamped to each target's [min, max] as the editor
  clamps them, exact (STEP / LINEAR / CUBICSPLINE) where no clamp cuts into a key segment.
- A ``"morph_sequence"`` (keyed states): the first state is the base, every later state a target.
  At a fractional state x the editor shows (1 − s)·state[i] + s·state[i + 1] (i = ⌊x⌋, s = x − i),
  which is the base plus the weights w_i = 1 − s and w_(i+1) = s: each weight is a hat function of
  x, one-hot at whole states. Splitting x's key segments where x passes a whole state keeps the
  weights as exact as x's own interpolation.

Normals blend like positions and are renormalised, in glTF as in the editor; a morph whose
normals are ``"recompute"``d from the blended positions exports its targets' own normals instead,
which the report notes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animeditor.core.document import Document
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.morph_objects import morph_mesh_spec, morph_sequence_spec
from animeditor.io.gltf.buffer import ARRAY_BUFFER, FLOAT
from animeditor.io.gltf.channels import CUBICSPLINE, LINEAR, STEP, build_sampler
from animeditor.io.gltf.motion import ChannelPlan, property_pieces
from animeditor.io.gltf.pieces import curve_pieces, fit_pieces, level_crossings, split_at
from animeditor.io.media.morph_import import morph_ref_mesh

MORPH_KINDS = ("morph_mesh", "morph_sequence")


@dataclass(frozen=True, slots=True, eq=False)
class MorphGeometry:
    """A morph object's base mesh and its targets as full meshes (same topology), with names."""

    base: Mesh
    names: tuple[str, ...]
    targets: tuple[Mesh, ...]
    recomputed_normals: bool = False


def morph_geometry(document: Document, object_id: str) -> MorphGeometry:
    """The base and targets of a morph object (AssetError / ValueError / KeyError if unusable)."""
    obj = document.objects[object_id]

    def mesh(ref) -> Mesh:
        return morph_ref_mesh(ref, lambda aid: document.resolve_asset(aid))

    if obj.kind == "morph_mesh":
        spec = morph_mesh_spec(obj)
        return MorphGeometry(mesh(spec.base), spec.names, tuple(mesh(t.mesh) for t in spec.targets),
                             spec.normals == "recompute")
    spec_s = morph_sequence_spec(obj)
    meshes = [mesh(ref) for _, ref in spec_s.states]
    return MorphGeometry(meshes[0], spec_s.names[1:], tuple(meshes[1:]))


def morph_target_accessors(builder, geometry: MorphGeometry) -> list[dict[str, int]]:
    """POSITION / NORMAL displacement accessors of each target (positions carry the min/max glTF requires)."""
    out = []
    base = geometry.base
    for name, target in zip(geometry.names, geometry.targets):
        if target.vertex_count != base.vertex_count:
            raise ValueError(f"morph target {name!r} has {target.vertex_count} vertices; the base has "
                             f"{base.vertex_count}")
        position = (target.positions - base.positions).astype(np.float32)
        normal = (target.normals - base.normals).astype(np.float32)
        out.append({"POSITION": builder.add_accessor(position, FLOAT, target=ARRAY_BUFFER, bounds=True),
                    "NORMAL": builder.add_accessor(normal, FLOAT, target=ARRAY_BUFFER)})
    return out


def _hat_weights(x: np.ndarray, count: int) -> np.ndarray:
    """(m, count − 1) weights of states 1.. for fractional state indices x (m,) (see the docstring)."""
    x = np.clip(np.nan_to_num(x), 0.0, float(count - 1))
    k = np.arange(1, count, dtype=np.float64)
    return np.maximum(0.0, 1.0 - np.abs(x[:, None] - k[None, :]))


def weight_values(document: Document, object_id: str, curves: dict[str, dict[int, object]], times) -> np.ndarray:
    """The object's morph weights (m, k) at ``times`` as the editor applies them."""
    obj = document.objects[object_id]
    times = np.asarray(times, dtype=np.float64).reshape(-1)
    if obj.kind == "morph_mesh":
        ranges = morph_mesh_spec(obj).ranges()
        rest = obj.value("morph_weight")
        own = curves.get("morph_weight", {})
        raw = np.stack([own[i].sample(times, document.fps) if i in own else np.full(times.shape, rest[i])
                        for i in range(len(rest))], axis=1).reshape(times.shape[0], len(rest))
        return np.clip(raw, ranges[:, 0], ranges[:, 1])
    count = len(morph_sequence_spec(obj).states)
    state = curves.get("morph_state", {}).get(0)
    x = state.sample(times, document.fps) if state is not None else np.full(times.shape, obj.value("morph_state")[0])
    return _hat_weights(x, count)


def weights_plan(document: Document, object_id: str, curves: dict[str, dict[int, object]], t0: float,
                 t1: float) -> ChannelPlan | None:
    """The ``weights`` channel of a morph object over [t0, t1] (None when the weights never change)."""
    obj = document.objects[object_id]
    if obj.kind == "morph_mesh":
        spec = morph_mesh_spec(obj)
        if not spec.targets:
            return None
        ranges = spec.ranges()
        raw = property_pieces(curves.get("morph_weight", {}), obj.value("morph_weight"), t0, t1, document.fps)

        def truth(t):
            return np.clip(raw.truth(np.asarray(t, dtype=np.float64)), ranges[:, 0], ranges[:, 1])

        pieces = fit_pieces(truth, raw.breaks, raw.degree)
        source = "morph_weight curves"
    else:
        count = len(morph_sequence_spec(obj).states)
        if count < 2:
            return None
        x = curve_pieces(curves.get("morph_state", {}).get(0), obj.value("morph_state")[0], t0, t1, document.fps)
        crossings = level_crossings(x.truth, x.breaks, np.arange(count, dtype=np.float64))
        near = np.min(np.abs(crossings[:, None] - x.breaks[None, :]), axis=1) > 1e-9 if crossings.size else []
        x = split_at(x, np.unique(np.concatenate([x.breaks, crossings[near] if crossings.size else crossings])))

        def truth(t):
            return _hat_weights(x.truth(np.asarray(t, dtype=np.float64))[:, 0], count)

        pieces = fit_pieces(truth, x.breaks, x.degree)
        source = "morph_state curve (one target per later state)"
    keys, fit = build_sampler(pieces, fps=document.fps, allowed=(STEP, LINEAR, CUBICSPLINE))
    if np.all(keys.values == keys.values[0]):
        return None
    return ChannelPlan(object_id, "weights", keys, fit, source, "", pieces.truth)


__all__ = ["MORPH_KINDS", "MorphGeometry", "morph_geometry", "morph_target_accessors", "weight_values", "weights_plan"]
