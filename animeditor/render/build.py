"""build_frame: a Document at a time, seen by a camera, as a RenderFrame (pure numpy, no GL).

Meshes come from ``mesh_cache``, so consecutive frames hand the renderer the *same* Mesh objects
(and so the GPU uploads nothing) and a frame never reads a file unless it changed on disk. Motion
paths are cached on the document's revision: they take one evaluation per frame of the range, far
too slow to redo per paint.

``check_assets(document) -> (problems, warnings)`` reads every mesh and image file the document's
objects use through those same loaders and caches (``mesh_cache.file_mesh``, ``morph_build.resolve_ref``,
``texture_build.asset_texture``), so the check costs the renderer nothing later: its first frame
finds every file decoded. A file that cannot be used is an :class:`AssetProblem` at the JSON path of
the reference naming it, with the asset and its file::

    objects.ball.data.mesh.asset: mesh asset 'ball' (meshes/ball.obj): vertex 3 (line 3) has a NaN coordinate
    objects.blob.data.morph_sequence.states[1].mesh.asset: morph state 'quad' (mesh asset 'quad',
        quad.obj) has 4 vertices; the first state 'tri' (mesh asset 'tri', tri.obj) has 3

and a texture shrunk to the texture size cap is a warning. ``animeditor check`` prints both;
``render`` and ``export`` refuse a project with problems. ``build_frame`` never raises for them:
it draws a placeholder and lists the same errors in ``RenderFrame.problems``. (It lives in render,
not io.media, because the caches it fills are the renderer's.)
"""

from __future__ import annotations

import weakref
from collections import OrderedDict
from collections.abc import Collection, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from animeditor.core.document import Document
from animeditor.core.evaluate import Pose, evaluate
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.morph import MorphTopologyError
from animeditor.core.mesh.morph_objects import morph_mesh_spec, morph_sequence_spec
from animeditor.io.media.meshes import AssetError
from animeditor.render.bone_draw import bone_draws
from animeditor.render.camera import Camera
from animeditor.render.frame import LineDraw, MeshDraw, PointDraw, RenderFrame
from animeditor.render.mesh_cache import file_mesh, object_mesh, primitive_mesh, remember
from animeditor.render.morph_build import (
    MORPH_ERRORS, MORPH_KINDS, check_topologies, morph_mesh_draw, morph_states_of, morph_targets_of, resolve_ref)
from animeditor.render.skin_build import checked_skin, skinned_mesh_draw
from animeditor.render.texture_build import asset_texture, billboard_batches, with_texture

# A mesh whose file is missing or broken is drawn as this, so the object stays visible and pickable.
PLACEHOLDER_COLOR = (1.0, 0.0, 1.0, 1.0)
EMPTY_COLOR = (0.75, 0.75, 0.75, 1.0)
PATH_COLOR = (0.55, 0.75, 1.0, 1.0)
SELECTED_COLOR = (1.0, 0.6, 0.15, 1.0)
MOTION_PATH_COLOR = (0.95, 0.85, 0.35, 1.0)
MOTION_KEY_COLOR = (1.0, 1.0, 1.0, 1.0)
EMPTY_SIZE = 0.5
PATH_SAMPLES_PER_SEGMENT = 24

# Per document (weakly, so a closed document's paths go with it), then by revision and range.
_MOTION_CACHE: weakref.WeakKeyDictionary[Document, OrderedDict] = weakref.WeakKeyDictionary()


def _transform(points: np.ndarray, world: np.ndarray) -> np.ndarray:
    return points @ world[:3, :3].T + world[:3, 3]


def _empty_lines(world: np.ndarray, color: tuple) -> LineDraw:
    # Blender's "plain axes" empty: three crossing segments through the origin.
    local = np.array([[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1]], float) * EMPTY_SIZE
    return LineDraw(_transform(local, world), np.tile(color, (6, 1)), "lines", 1.5)


def _path_lines(document: Document, object_id: str, world: np.ndarray, color: tuple) -> LineDraw | None:
    from animeditor.core.paths.spline_path import path_from_object

    path = path_from_object(document.objects[object_id])
    if path.segment_count == 0:
        return None
    u = np.linspace(0.0, 1.0, path.segment_count * PATH_SAMPLES_PER_SEGMENT + 1)
    points = _transform(np.asarray(path.point(u), dtype=np.float64).reshape(-1, 3), world)
    return LineDraw(points, np.tile(color, (len(points), 1)), "line_strip", 1.5)


def _motion_path_draws(document: Document, object_id: str) -> tuple[LineDraw, PointDraw, PointDraw]:
    from animeditor.core.paths.motion_path import motion_path, motion_path_draw_data

    cache = _MOTION_CACHE.setdefault(document, OrderedDict())
    key = (document.revision, object_id, document.frame_start, document.frame_end, document.fps)
    cached = cache.get(key)
    if cached is not None:
        return cached
    mp = motion_path(document, object_id, document.frame_start, document.frame_end)
    data = motion_path_draw_data(mp, MOTION_PATH_COLOR, 3.0, key_color=MOTION_KEY_COLOR, key_size=7.0)
    draws = (LineDraw(data.line_positions, data.line_colors, "line_strip", 1.5),
             PointDraw(data.tick_positions, data.tick_colors, data.tick_size_px),
             PointDraw(data.key_positions, data.key_colors, data.key_size_px, on_top=True))
    return remember(cache, key, draws)


def build_frame(
    document: Document,
    time_s: float,
    camera: Camera,
    *,
    selection: Collection[str] = (),
    show_grid: bool = True,
    show_axes: bool = True,
    motion_paths: Iterable[str] = (),
    pose: Pose | None = None,
    gimbal_for: str | None = None,
    gimbal_order: str | None = None,
    bone_selection: Iterable[tuple[str, str]] = (),
    weight_view: tuple[str, str] | None = None,
    show_bones: bool = True,
    only: Collection[str] | None = None,
) -> RenderFrame:
    """What the viewport shows of ``document`` at ``time_s``.

    - ``"mesh"`` objects draw their mesh (``data["mesh"]``: a primitive spec or a mesh asset) at their
      evaluated world matrix in their evaluated ``color``; a mesh that cannot be loaded is drawn as a
      magenta unlit cube and its error is listed in ``RenderFrame.problems``;
    - ``"morph_mesh"`` / ``"morph_sequence"`` objects draw their blend shapes / keyed states at the
      evaluated ``morph_weight`` / ``morph_state`` (render.morph_build; blended on the GPU or the CPU);
    - a mesh with ``data["texture"]`` shows its image (flipbook frame, UV animation; render.texture_build);
      one with ``data["materials"]`` is one draw per primitive's face range with its own colour and texture;
    - a mesh (any mesh kind) with ``data["skin"]`` whose armature is in the pose is skinned on the GPU
      (render.skin_build: morph first, on the CPU, then skin), drawn in scene space (identity world);
      a skin whose vertex count differs from its mesh's is a problem and the mesh is drawn unskinned;
    - ``"armature"`` objects draw their bones (render.bone_draw; octahedral or stick, the rest pose when
      their ``show_rest`` is on) unless ``show_bones`` is False (final renders); ``bone_selection``:
      ``(armature_id, bone_name)`` pairs drawn highlighted;
    - ``weight_view``: ``(armature_id, bone_name)``: skinned meshes of that armature whose skin lists
      that bone are coloured by its weight (Blender's blue-green-red ramp);
    - ``"billboard"`` objects become camera-facing quads, one instanced batch per atlas;
    - ``"empty"`` objects draw small axes, ``"path"`` objects their spline, in world space;
    - objects in ``selection`` are highlighted; invisible objects are skipped;
    - ``motion_paths``: ids of objects whose trajectory over the document's frame range is drawn
      (a line, a dot per frame and a larger dot per key);
    - ``gimbal_for``: an object whose Euler gimbal rig is drawn around it (render.gimbal_rig), in
      ``gimbal_order`` (None: the object's own rotation mode; a quaternion-mode object then has none).

    ``pose``: a ``evaluate(document, time_s)`` result the caller already has, to avoid evaluating twice.
    ``only``: draw just these objects' own geometry (no bones, billboards, paths or rigs), as the
    onion skins (``render.onion``) need.
    """
    if pose is None:
        pose = evaluate(document, time_s)
    selected = set(selection)
    meshes: list[MeshDraw] = []
    lines: list[LineDraw] = []
    points: list[PointDraw] = []
    problems: list[str] = []
    for object_id, obj in document.objects.items():
        object_pose = pose.objects.get(object_id)
        if not obj.visible or object_pose is None or (only is not None and object_id not in only):
            continue
        world = object_pose.world_matrix
        is_selected = object_id in selected
        if obj.kind == "mesh":
            try:   # (not .values: that builds a dict of every property, per object per frame)
                color = object_pose.value("color")
            except KeyError:
                color = None
            # Curves may overshoot [0, 1] (Bezier, back/elastic easing); the GPU colour may not.
            rgba = (0.8, 0.8, 0.8, 1.0) if color is None else tuple(min(max(c, 0.0), 1.0) for c in color.tolist())
            try:
                mesh = object_mesh(document, object_id)
            except (AssetError, ValueError) as error:
                problems.append(f"object {object_id!r}: {error}")
                meshes.append(MeshDraw(object_id, primitive_mesh({"primitive": "cube"}), world, PLACEHOLDER_COLOR,
                                       lit=False, selected=is_selected))
                continue
            if mesh is not None:
                draw = _skinned(document, pose, object_id, mesh, rgba, is_selected, weight_view, problems)
                if draw is None:
                    draw = MeshDraw(object_id, mesh, world, rgba, selected=is_selected)
                if "texture" in obj.data:
                    draw = with_texture(draw, document, obj, object_pose, pose.time_s, problems)
                if "materials" in obj.data:   # one draw per primitive, each with its own material
                    meshes += primitive_draws(draw, document, obj, object_pose, pose.time_s, problems)
                else:
                    meshes.append(draw)
        elif obj.kind in MORPH_KINDS:
            rgba = tuple(min(max(c, 0.0), 1.0) for c in object_pose.value("color").tolist())
            try:
                draw = morph_mesh_draw(document, object_id, object_pose, world, rgba, is_selected)
                if "skin" in obj.data:   # morph first (blended on the CPU), then skin on the GPU
                    positions, normals = draw.morph.cpu_blend()
                    base = draw.mesh
                    blended = Mesh(np.asarray(positions, np.float64), np.asarray(normals, np.float64), base.uvs,
                                   base.faces, base.name)
                    draw = _skinned(document, pose, object_id, blended, rgba, is_selected, weight_view,
                                    problems) or draw
                meshes.append(draw)
            except MORPH_ERRORS as error:
                problems.append(f"object {object_id!r}: {error}")
                meshes.append(MeshDraw(object_id, primitive_mesh({"primitive": "cube"}), world, PLACEHOLDER_COLOR,
                                       lit=False, selected=is_selected))
        elif obj.kind == "empty":
            lines.append(_empty_lines(world, SELECTED_COLOR if is_selected else EMPTY_COLOR))
        elif obj.kind == "path":
            try:
                line = _path_lines(document, object_id, world, SELECTED_COLOR if is_selected else PATH_COLOR)
            except ValueError as error:
                problems.append(f"object {object_id!r}: {error}")
                continue
            if line is not None:
                lines.append(line)
    if only is not None:
        return RenderFrame(camera, tuple(meshes), tuple(lines), tuple(points), show_grid=show_grid,
                           show_axes=show_axes, problems=tuple(problems))
    if show_bones and pose.armatures:
        bone_meshes, bone_lines, bone_points = bone_draws(document, pose, selected, bone_selection)
        meshes += bone_meshes
        lines += bone_lines
        points += bone_points
    billboards = billboard_batches(document, pose, selected, problems)
    for object_id in motion_paths:
        if object_id in document.objects:
            line, ticks, keys = _motion_path_draws(document, object_id)
            lines.append(line)
            points += [ticks, keys]
    if gimbal_for is not None:
        from animeditor.render.gimbal_rig import object_rig, rig_draws

        rig = object_rig(document, pose, gimbal_for, gimbal_order, meshes)
        if rig is not None:
            rig_lines, rig_points = rig_draws(rig)
            lines += rig_lines
            points += rig_points
    return RenderFrame(camera, tuple(meshes), tuple(lines), tuple(points),
                       show_grid=show_grid, show_axes=show_axes, problems=tuple(problems), billboards=billboards)


_SUBMESHES: "OrderedDict[tuple, Mesh]" = OrderedDict()


def _submesh(mesh: Mesh, start: int, count: int) -> Mesh:
    """The faces ``start:start+count`` of ``mesh`` (all its vertices), the same Mesh for the same request."""
    key = (mesh.uid, start, count)
    got = _SUBMESHES.get(key)
    if got is None:
        got = _SUBMESHES[key] = Mesh(mesh.positions, mesh.normals, mesh.uvs, mesh.faces[start:start + count],
                                     mesh.name)
        while len(_SUBMESHES) > 512:
            _SUBMESHES.popitem(last=False)
    return got


def primitive_draws(draw: MeshDraw, document: Document, obj, object_pose, time_s: float,
                    problems: list[str]) -> list[MeshDraw]:
    """``draw`` (the object's own material) split by ``data["materials"]``: one draw per primitive's
    face range; an entry with a ``color`` has its own colour and ``texture`` (seen through the object's
    UV transform), one without is the object's own material. Faces past the entries' ranges keep the
    object's own material."""
    from dataclasses import replace

    mesh, out, start = draw.mesh, [], 0
    total = mesh.face_count
    entries = [e for e in obj.data.get("materials", ()) if isinstance(e, Mapping)]
    for entry in entries:
        count = min(max(int(entry.get("faces", 0)), 0), total - start)
        if count <= 0:
            continue
        part = replace(draw, mesh=_submesh(mesh, start, count))
        start += count
        if "color" in entry:
            rgba = tuple(min(max(float(c), 0.0), 1.0) for c in entry["color"])
            part = replace(part, color=rgba, texture=None)
            if "texture" in entry:
                textured = replace(obj, data={**obj.data, "texture": entry["texture"]})
                part = with_texture(part, document, textured, object_pose, time_s, problems)
        out.append(part)
    if start < total:
        out.append(replace(draw, mesh=_submesh(mesh, start, total - start)))
    return out


def _skinned(document: Document, pose: Pose, object_id: str, mesh: Mesh, rgba: tuple, is_selected: bool,
             weight_view: tuple[str, str] | None, problems: list[str]) -> MeshDraw | None:
    """The skinned draw of a mesh with ``data["skin"]``, or None (no skin, its armature not in the pose,
    or a skin that cannot deform the mesh: a problem, and the caller draws the mesh unskinned)."""
    if "skin" not in document.objects[object_id].data:
        return None
    try:
        return skinned_mesh_draw(document, pose, object_id, mesh, rgba, is_selected, weight_view)
    except (ValueError, KeyError, TypeError) as error:
        problems.append(str(error) if str(error).startswith("object ") else f"object {object_id!r}: {error}")
        return None


# ------------------------------------------------------------------------------- asset checks
@dataclass(frozen=True, slots=True)
class AssetProblem:
    """One unusable asset (or, as a warning, one asset used with a change): ``path`` is where the
    project names it (``objects.ball.data.mesh.asset``), ``message`` what is wrong, naming the
    asset and its file. One line: control characters and line breaks are shown as spaces."""

    path: str
    message: str

    def __str__(self) -> str:
        return " ".join(f"{self.path}: {self.message}".split())


def _describe(document: Document, kind: str, asset_id: str) -> str:
    asset = document.assets.get(asset_id)
    return f"{kind} asset {asset_id!r} ({asset.path})" if asset is not None else f"{kind} asset {asset_id!r}"


def _reason(error: Exception) -> str:
    reason = getattr(error, "reason", None)
    return reason if reason else str(error)


class _Checker:
    def __init__(self, document: Document) -> None:
        self.document = document
        self.problems: list[AssetProblem] = []
        self.warnings: list[AssetProblem] = []

    def _asset(self, path: str, kind: str, asset_id: Any) -> bool:
        """Whether ``asset_id`` is an asset of ``kind`` (a problem at ``path`` if not)."""
        asset = self.document.assets.get(asset_id) if isinstance(asset_id, str) else None
        if asset is None:
            self.problems.append(AssetProblem(path, f"{asset_id!r} is not an asset of the project"))
            return False
        if asset.kind != kind:
            self.problems.append(AssetProblem(path, f"{_describe(self.document, asset.kind, asset_id)} is not a "
                                                    f"{kind} asset"))
            return False
        return True

    def mesh(self, path: str, asset_id: Any) -> None:
        if not self._asset(path, "mesh", asset_id):
            return
        try:
            file_mesh(self.document.resolve_asset(asset_id))
        except (AssetError, ValueError, OSError) as error:
            self.problems.append(AssetProblem(path, f"{_describe(self.document, 'mesh', asset_id)}: {_reason(error)}"))

    def texture(self, path: str, asset_id: Any) -> None:
        if not self._asset(path, "image", asset_id):
            return
        where = _describe(self.document, "image", asset_id)
        try:
            image = asset_texture(self.document, asset_id)
        except (AssetError, ValueError, OSError) as error:
            self.problems.append(AssetProblem(path, f"{where}: {_reason(error)}"))
            return
        for warning in image.warnings:
            self.warnings.append(AssetProblem(path, f"{where}: {warning}"))

    def _ref(self, path: str, ref: Mapping[str, Any]) -> Any:
        """The mesh of a morph reference, or None (a problem at ``path``) when it cannot be used."""
        if "asset" in ref and not self._asset(f"{path}.asset", "mesh", ref["asset"]):
            return None
        try:
            return resolve_ref(self.document, ref)
        except MORPH_ERRORS as error:
            where = f"{path}.asset" if "asset" in ref else path
            what = _describe(self.document, "mesh", ref["asset"]) if "asset" in ref else "mesh"
            self.problems.append(AssetProblem(where, f"{what}: {_reason(error)}"))
            return None

    def _pairs(self, what: str, role: str, first: tuple, rest: list[tuple]) -> None:
        """Each of ``rest`` ((path, name, ref, mesh)) against ``first``, where one of them is a file."""
        f_path, f_name, f_ref, f_mesh = first
        for path, name, ref, mesh in rest:
            if "asset" not in ref and "asset" not in f_ref:
                continue   # procedural against procedural: the project loader checked those
            try:
                check_topologies(self.document, what, [(name, ref, mesh)], (f_name, f_ref, f_mesh), role)
            except MorphTopologyError as error:
                self.problems.append(AssetProblem(f"{path}.asset" if "asset" in ref else path, str(error)))

    def skin(self, oid: str, obj) -> None:
        """A skin whose vertex count differs from its mesh's (a problem at ``objects.<id>.data.skin``)."""
        where = f"objects.{oid}.data"
        if any(p.path.startswith(f"{where}.") or p.path == where for p in self.problems):
            return   # the mesh itself cannot be used: said already
        try:
            if obj.kind == "mesh":
                mesh = object_mesh(self.document, oid)
            elif obj.kind == "morph_mesh":
                mesh = morph_targets_of(self.document, oid).base
            else:
                mesh = morph_states_of(self.document, oid).first
        except (AssetError, MorphTopologyError, ValueError, KeyError, OSError):
            return
        if mesh is None:
            return
        try:
            checked_skin(self.document, oid, mesh)
        except (ValueError, KeyError, TypeError) as error:
            self.problems.append(AssetProblem(f"{where}.skin", str(error)))

    def morph(self, oid: str, obj) -> None:
        where = f"objects.{oid}.data"
        try:
            if obj.kind == "morph_mesh":
                spec = morph_mesh_spec(obj)
                base = self._ref(f"{where}.morph.base", spec.base)
                targets = [(f"{where}.morph.targets[{i}].mesh", t.name, t.mesh,
                            self._ref(f"{where}.morph.targets[{i}].mesh", t.mesh)) for i, t in enumerate(spec.targets)]
                if base is None or any(m is None for *_, m in targets):
                    return
                self._pairs("morph target", "base mesh", (f"{where}.morph.base", base.name or "base", spec.base, base),
                            targets)
            else:
                spec_s = morph_sequence_spec(obj)
                states = [(f"{where}.morph_sequence.states[{i}].mesh", name, ref,
                           self._ref(f"{where}.morph_sequence.states[{i}].mesh", ref))
                          for i, (name, ref) in enumerate(spec_s.states)]
                if any(m is None for *_, m in states):
                    return
                self._pairs("morph state", "the first state", states[0], states[1:])
        except (ValueError, KeyError, TypeError) as error:   # settings the project loader reports
            self.problems.append(AssetProblem(f"{where}", str(error)))
            return
        if any(p.path.startswith(f"{where}.") for p in self.problems):
            return
        try:   # what the renderer builds from them, so that its first frame finds it cached
            (morph_targets_of if obj.kind == "morph_mesh" else morph_states_of)(self.document, oid)
        except MORPH_ERRORS as error:
            self.problems.append(AssetProblem(where, _reason(error)))


def check_assets(document: Document) -> tuple[list[AssetProblem], list[AssetProblem]]:
    """``(problems, warnings)`` of every mesh and image file the document's objects use, in object order.

    Problems: a file that cannot be read, decoded or used (a mesh with NaN vertices or faces naming
    no vertex, an image that is truncated or a decompression bomb, morph states or targets whose
    vertex counts or faces differ, a skin whose vertex count differs from its mesh's). Warnings: textures shrunk to the texture size cap.
    """
    checker = _Checker(document)
    for oid, obj in document.objects.items():
        data = obj.data if isinstance(obj.data, Mapping) else {}
        mesh = data.get("mesh")
        if obj.kind == "mesh" and isinstance(mesh, Mapping) and "asset" in mesh:
            checker.mesh(f"objects.{oid}.data.mesh.asset", mesh["asset"])
        if obj.kind in ("morph_mesh", "morph_sequence"):
            checker.morph(oid, obj)
        texture = data.get("texture")
        if isinstance(texture, Mapping) and "asset" in texture:
            checker.texture(f"objects.{oid}.data.texture.asset", texture["asset"])
        for i, entry in enumerate(data.get("materials", ()) or ()):
            texture = entry.get("texture") if isinstance(entry, Mapping) else None
            if isinstance(texture, Mapping) and "asset" in texture:
                checker.texture(f"objects.{oid}.data.materials[{i}].texture.asset", texture["asset"])
        if "skin" in data and obj.kind in ("mesh", "morph_mesh", "morph_sequence"):
            checker.skin(oid, obj)
    return checker.problems, checker.warnings


__all__ = ["AssetProblem", "build_frame", "check_assets", "file_mesh", "object_mesh", "primitive_mesh"]
