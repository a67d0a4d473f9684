"""Importing morphs: mesh states from several files (an OBJ sequence), blend shapes from glTF.

Everything is read and checked before anything is returned, so a failed import changes nothing:
a state or target whose vertex count or face list differs from the first (or the base) raises
:class:`MorphImportError` naming both meshes and both counts. :func:`morph_import_patch` turns a
successful import into one document patch (assets and an object, plus the sequence's
``morph_state`` curve), for one undo step.

Mesh references inside morph data resolve here too (:func:`morph_ref_mesh`): ``{"asset": id}`` of
a .gltf/.glb file is that file's morph base (as :func:`load_gltf_morph` reads it), of any other
file the whole file (:func:`io.media.meshes.load_mesh`); ``{"asset": id, "morph_target": name}`` is a
named glTF target.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from animeditor.core.document import Asset, Document, Patch
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.morph import MorphTopologyError, check_same_topology
from animeditor.core.mesh.morph_objects import TargetSpec, morph_mesh_object, morph_sequence_object, procedural_mesh
from animeditor.core.mesh.morph_sequence import state_keys
from animeditor.io.gltf.morph_targets import GltfMorph, load_gltf_morph
from animeditor.io.media.meshes import AssetError, load_mesh

GLTF_SUFFIXES = (".gltf", ".glb")


class MorphImportError(AssetError):
    """A morph import that was refused; nothing was imported."""


def _natural_key(path: Path) -> list:
    # frame_2.obj before frame_10.obj
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", path.name)]


def sorted_sequence(paths: Sequence[str | os.PathLike]) -> list[Path]:
    """``paths`` in natural name order (``f2.obj`` before ``f10.obj``): the order of an OBJ sequence."""
    return sorted((Path(p) for p in paths), key=_natural_key)


def load_morph_states(paths: Sequence[str | os.PathLike],
                      loader: Callable[[Path], Mesh] = load_mesh) -> list[tuple[str, Mesh]]:
    """Each file as one state (named after the file), in the order given, all checked against the first.

    Raises MorphImportError (a state whose vertex count or faces differ: "morph state 'star' has
    2000 vertices; the first state 'sphere' has 1984"), or AssetError for a file that cannot be read.
    """
    if not paths:
        raise MorphImportError("a morph sequence needs at least one mesh file; got none")
    states = [(Path(p).stem, loader(Path(p))) for p in paths]
    names = [n for n, _ in states]
    if len(set(names)) != len(names):
        states = [(f"{i}_{n}", m) for i, (n, m) in enumerate(states)]   # same stem in two folders
    first_name, first = states[0]
    for name, mesh in states[1:]:
        try:
            check_same_topology("morph state", name, mesh, f"the first state {first_name!r}", first)
        except MorphTopologyError as error:
            raise MorphImportError(str(error)) from None
    return states


def load_morph_targets(base_path: str | os.PathLike,
                       target_paths: Sequence[str | os.PathLike]) -> tuple[Mesh, list[tuple[str, Mesh]]]:
    """A base mesh file and one file per target (named after the files), each checked against the base."""
    base = load_mesh(base_path)
    targets = [(Path(p).stem, load_mesh(p)) for p in target_paths]
    for name, mesh in targets:
        try:
            check_same_topology("morph target", name, mesh, f"base mesh {base.name!r}", base)
        except MorphTopologyError as error:
            raise MorphImportError(str(error)) from None
    return base, targets


def morph_ref_mesh(ref: Mapping[str, Any], resolve_asset: Callable[[str], Path],
                   gltf: Callable[[Path], GltfMorph] = load_gltf_morph,
                   mesh_file: Callable[[Path], Mesh] = load_mesh) -> Mesh:
    """The mesh a morph mesh reference names; ``resolve_asset(id)`` gives an asset's path (KeyError
    if there is none). ``gltf`` and ``mesh_file`` may be caching versions of the loaders."""
    if "asset" not in ref:
        return procedural_mesh(ref)
    try:
        path = resolve_asset(ref["asset"])
    except KeyError:
        raise AssetError(f"mesh asset {ref['asset']!r} is not in the project") from None
    if "morph_target" in ref:
        try:
            return gltf(path).target(ref["morph_target"])
        except KeyError as error:
            raise AssetError(f"{str(path)!r}: {error.args[0]}") from None
    if path.suffix.lower() in GLTF_SUFFIXES:
        return gltf(path).base
    return mesh_file(path)


def _asset_path(document: Document, path: Path) -> str:
    return document.asset_path_for(path)


def _stem_id(text: str) -> str:
    stem = "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in text.strip().lower()).strip("_")
    return stem or "morph"


def morph_import_patch(document: Document, paths: Sequence[str | os.PathLike], *, name: str | None = None,
                       state_spacing_s: float = 1.0) -> tuple[Patch, str]:
    """One patch adding the morph in ``paths`` to ``document``, and the new object's id.

    One .gltf/.glb file: a ``morph_mesh`` with the file's targets (rest weights = the file's
    default weights). Several files (an OBJ sequence, in natural name order): a ``morph_sequence``
    with one state per file, state i keyed at i·``state_spacing_s`` seconds from the document's
    first frame (linear). Everything is loaded and checked first; on any error nothing is returned.
    """
    paths = [Path(p) for p in paths]
    if not paths:
        raise MorphImportError("nothing to import: expected a glTF file or a sequence of mesh files")
    patch: Patch = {}
    taken: set[str] = set()

    def new_asset(path: Path) -> str:
        stem, i = _stem_id(path.stem), 1
        aid = document.new_id("assets", stem)
        while aid in taken:
            aid, i = document.new_id("assets", f"{stem}.{i:03d}"), i + 1
        taken.add(aid)
        patch[("assets", aid)] = Asset("mesh", _asset_path(document, path))
        return aid

    if len(paths) == 1 and paths[0].suffix.lower() in GLTF_SUFFIXES:
        morph = load_gltf_morph(paths[0])
        try:
            for target_name, mesh in morph.targets:
                check_same_topology("morph target", target_name, mesh, f"base mesh {morph.base.name!r}", morph.base)
        except MorphTopologyError as error:
            raise MorphImportError(str(error)) from None
        aid = new_asset(paths[0])
        display = name or morph.base.name or paths[0].stem
        oid = document.new_id("objects", _stem_id(display))
        obj = morph_mesh_object(display, {"asset": aid},
                                [TargetSpec(n, {"asset": aid, "morph_target": n}) for n in morph.names],
                                properties={"morph_weight": morph.weights} if morph.names else None)
        patch[("objects", oid)] = obj
        return patch, oid
    ordered = sorted_sequence(paths)
    states = load_morph_states(ordered)
    display = name or _sequence_name(ordered)
    oid = document.new_id("objects", _stem_id(display))
    refs = [(state_name, {"asset": new_asset(path)}) for (state_name, _), path in zip(states, ordered)]
    patch[("objects", oid)] = morph_sequence_object(display, refs)
    if len(states) > 1:
        start_s = document.frame_start / document.fps
        curve = state_keys(oid, [start_s + i * state_spacing_s for i in range(len(states))])
        patch[("curves", document.new_id("curves", f"{oid}/morph_state"))] = curve
    return patch, oid


def _sequence_name(paths: list[Path]) -> str:
    """``walk_001.obj, walk_002.obj`` -> ``walk``; else the first file's stem."""
    stems = [re.sub(r"[\W_]*\d+$", "", p.stem) for p in paths]
    return stems[0] if stems[0] and len(set(stems)) == 1 else paths[0].stem


__all__ = ["GLTF_SUFFIXES", "MorphImportError", "load_morph_states", "load_morph_targets", "morph_import_patch",
           "morph_ref_mesh", "sorted_sequence"]
