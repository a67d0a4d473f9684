"""Morph objects in the draw list: their meshes resolved and cached, this frame's weights or states.

``morph_mesh_draw`` is what ``build_frame`` calls for ``"morph_mesh"`` and ``"morph_sequence"``
objects. The expensive part, resolving every mesh reference and computing the target deltas or
stacking the states, happens once per distinct set of references (and file versions): later frames
get the same ``MorphTargets`` / ``MorphStates`` object, so the GPU keeps its buffers and receives
only the weights (or s) of the frame.
"""

from __future__ import annotations

import json
from collections import OrderedDict
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from animeditor.core.document import Document
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.morph import MorphTargets, MorphTopologyError, build_morph_targets, check_same_topology
from animeditor.core.mesh.morph_objects import clamped_weights, morph_mesh_spec, morph_sequence_spec
from animeditor.core.mesh.morph_sequence import MorphStates, build_morph_states, state_blend
from animeditor.core.mesh.morph_shapes import shape_mesh
from animeditor.io.gltf.morph_targets import GltfMorph, load_gltf_morph
from animeditor.io.media.meshes import AssetError
from animeditor.io.media.morph_import import morph_ref_mesh
from animeditor.render.frame import MeshDraw
from animeditor.render.mesh_cache import cached_or_raise, file_mesh, file_stamp, primitive_mesh, remember
from animeditor.render.morph_draw import StateMorph, TargetMorph

_CACHE_LIMIT = 32
_MORPHS: OrderedDict[str, Any] = OrderedDict()     # targets / states by their references' key
_SHAPES: OrderedDict[str, Mesh] = OrderedDict()
_GLTF: OrderedDict[tuple, GltfMorph] = OrderedDict()


def _remember(cache: OrderedDict, key: Any, value: Any) -> Any:
    return remember(cache, key, value, _CACHE_LIMIT)


def _stamp(path: Path) -> tuple:
    return file_stamp(path)


def _gltf(path: Path) -> GltfMorph:
    key = _stamp(path)
    return cached_or_raise(_GLTF, key, lambda: load_gltf_morph(path), _CACHE_LIMIT)


def _shape(ref: Mapping[str, Any]) -> Mesh:
    key = json.dumps(dict(ref), sort_keys=True)
    got = _SHAPES.get(key)
    return got if got is not None else _remember(_SHAPES, key, shape_mesh(ref))


def resolve_ref(document: Document, ref: Mapping[str, Any]) -> Mesh:
    """The Mesh of one morph mesh reference (cached; AssetError/ValueError if unusable)."""
    if "shape" in ref:
        return _shape(ref)
    if "primitive" in ref:
        return primitive_mesh(ref)

    def asset_path(asset_id: str) -> Path:
        if asset_id not in document.assets:
            raise KeyError(asset_id)
        return document.resolve_asset(asset_id)

    return morph_ref_mesh(ref, asset_path, gltf=_gltf, mesh_file=file_mesh)


def _key(document: Document, kind: str, refs: list[Mapping[str, Any]], names: tuple[str, ...]) -> str:
    stamps = []
    for ref in refs:
        if "asset" in ref:
            aid = ref["asset"]
            stamps.append(_stamp(document.resolve_asset(aid)) if aid in document.assets else (aid,))
    return json.dumps([kind, [dict(r) for r in refs], list(names), stamps], sort_keys=True, default=str)


def ref_label(document: Document, ref: Mapping[str, Any]) -> str:
    """Where a mesh reference's mesh comes from, for messages: ``" (mesh asset 'quad', meshes/quad.obj)"``,
    ``" (glTF target 'smile' of asset 'face', face.glb)"``, ``" (shape 'star')"``, ``" (primitive 'cube')"``."""
    if "asset" in ref:
        aid = ref["asset"]
        asset = document.assets.get(aid)
        where = f", {asset.path}" if asset is not None else ", not in the project"
        if "morph_target" in ref:
            return f" (glTF target {ref['morph_target']!r} of asset {aid!r}{where})"
        return f" (mesh asset {aid!r}{where})"
    if "shape" in ref:
        return f" (shape {ref['shape']!r})"
    if "primitive" in ref:
        return f" (primitive {ref['primitive']!r})"
    return ""


def check_topologies(document: Document, what: str, pairs: list[tuple[str, Mapping[str, Any], Mesh]],
                     reference: tuple[str, Mapping[str, Any], Mesh], reference_role: str) -> None:
    """MorphTopologyError naming both meshes, where they come from (assets and their files) and both
    counts, for the first of ``pairs`` ((name, ref, mesh)) whose topology differs from ``reference``'s."""
    ref_name, ref_ref, ref_mesh = reference
    for name, ref, mesh in pairs:
        check_same_topology(what, name, mesh, f"{reference_role} {ref_name!r}{ref_label(document, ref_ref)}",
                            ref_mesh, source=ref_label(document, ref))


def morph_targets_of(document: Document, object_id: str) -> MorphTargets:
    """The cached MorphTargets of a ``morph_mesh`` object (MorphTopologyError/AssetError if unusable)."""
    spec = morph_mesh_spec(document.objects[object_id])
    refs = [spec.base] + [t.mesh for t in spec.targets]
    key = _key(document, "targets", refs, spec.names)
    got = _MORPHS.get(key)
    if got is None:
        base = resolve_ref(document, spec.base)
        targets = [(t.name, resolve_ref(document, t.mesh)) for t in spec.targets]
        check_topologies(document, "morph target", [(t.name, t.mesh, m) for t, (_, m) in zip(spec.targets, targets)],
                         (base.name or "base", spec.base, base), "base mesh")
        got = _remember(_MORPHS, key, build_morph_targets(base, targets, base_name=base.name or "base"))
    return got


def morph_states_of(document: Document, object_id: str) -> MorphStates:
    """The cached MorphStates of a ``morph_sequence`` object."""
    spec = morph_sequence_spec(document.objects[object_id])
    refs = [ref for _, ref in spec.states]
    key = _key(document, "states", refs, spec.names)
    got = _MORPHS.get(key)
    if got is None:
        meshes = [(n, r, resolve_ref(document, r)) for n, r in spec.states]
        check_topologies(document, "morph state", meshes[1:], meshes[0], "the first state")
        got = _remember(_MORPHS, key, build_morph_states([(n, m) for n, _, m in meshes]))
    return got


def morph_mesh_draw(document: Document, object_id: str, object_pose, world: np.ndarray,
                    rgba: tuple[float, float, float, float], selected: bool) -> MeshDraw:
    """The MeshDraw of a morph object at its evaluated ``morph_weight`` / ``morph_state``.

    Raises AssetError, MorphTopologyError or ValueError (with the object's reason) when its meshes
    cannot be used; ``build_frame`` then draws a placeholder and lists the problem.
    """
    obj = document.objects[object_id]
    if obj.kind == "morph_mesh":
        targets = morph_targets_of(document, object_id)
        spec = morph_mesh_spec(obj)
        weights = clamped_weights(spec, object_pose.value("morph_weight"))
        morph = TargetMorph(targets, weights, spec.normals)
        mesh = targets.base
    elif obj.kind == "morph_sequence":
        states = morph_states_of(document, object_id)
        blend = state_blend(float(object_pose.value("morph_state")[0]), states.count)
        morph = StateMorph(states, blend)
        mesh = states.meshes[blend.next if blend.s >= 0.5 else blend.prev]
    else:
        raise ValueError(f"object {object_id!r} of kind {obj.kind!r} is not a morph")
    # A per-object key: the GPU keeps this object's buffers however its morph data changes.
    return MeshDraw(object_id, mesh, world, rgba, selected=selected, mesh_key=f"morph:{object_id}", morph=morph)


def evaluated_morph_mesh(document: Document, object_id: str, time_s: float) -> Mesh:
    """The blended mesh of a morph object at ``time_s`` on the CPU (exports, picking, tests)."""
    from animeditor.core.evaluate import evaluate

    pose = evaluate(document, time_s).objects[object_id]
    draw = morph_mesh_draw(document, object_id, pose, pose.world_matrix, (1.0, 1.0, 1.0, 1.0), False)
    positions, normals = draw.morph.cpu_blend()
    base = draw.mesh
    return Mesh(positions.astype(np.float64), normals.astype(np.float64), base.uvs, base.faces, base.name)


MORPH_KINDS = ("morph_mesh", "morph_sequence")
MORPH_ERRORS = (AssetError, MorphTopologyError, ValueError, KeyError)

__all__ = ["MORPH_ERRORS", "MORPH_KINDS", "check_topologies", "evaluated_morph_mesh", "morph_mesh_draw",
           "morph_states_of", "morph_targets_of", "ref_label", "resolve_ref"]
