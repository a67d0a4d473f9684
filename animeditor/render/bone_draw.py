"""Bones in the viewport: octahedral or stick shapes of every visible armature's bones (pure numpy).

``bone_segments(document, pose)`` lists every drawn bone as ``(armature_id, bone_name, head, tail)``
in scene space (the rest pose when the armature's ``show_rest`` is on): what is drawn, and what the
viewport picks against in screen space.

``bone_draws(document, pose, selection, bone_selection)`` makes the draw list entries, per armature
(``data.armature.display``):

- ``"octahedral"``: Blender's bone, a bipyramid from head to tail whose square waist (side 0.1 of
  the length, in the bone's X and Z) is at 10% of the length, as one flat-shaded lit mesh with a
  colour per vertex, and its edges as lines drawn on top (so bones inside a skinned mesh show);
- ``"stick"``: a thick line from head to tail per bone with a dot at each end, on top.

Bones are in the armature object's ``color``; the bones in ``bone_selection`` ((armature_id,
bone_name) pairs) are in :data:`BONE_SELECTED_COLOR`, and a selected armature's outlines in the
object selection colour. Bones are editing aids: offline renders do not draw them.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable

import numpy as np

from animeditor.core.document import Document
from animeditor.core.evaluate import Pose
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.skeleton.armature import armature_of
from animeditor.render.frame import LineDraw, MeshDraw, PointDraw

BONE_SELECTED_COLOR = (0.35, 0.75, 1.0, 1.0)     # Blender's pose-mode selection blue
OBJECT_SELECTED_COLOR = (1.0, 0.6, 0.15, 1.0)    # as render.build's SELECTED_COLOR
OUTLINE_ALPHA = 0.85
WAIST = 0.1                                      # the waist's place along the bone and its half-size
STICK_WIDTH_PX = 4.0
MIN_LENGTH = 1e-9

# Octahedron: 0 head, 1 tail, 2..5 the waist (+X, +Z, -X, -Z); faces counter-clockwise from outside.
_FACES = np.array([[0, 2, 3], [0, 3, 4], [0, 4, 5], [0, 5, 2],
                   [1, 3, 2], [1, 4, 3], [1, 5, 4], [1, 2, 5]], dtype=np.int32)
_EDGES = np.array([[0, 2], [0, 3], [0, 4], [0, 5], [1, 2], [1, 3], [1, 4], [1, 5],
                   [2, 3], [3, 4], [4, 5], [5, 2]], dtype=np.intp)


def _armatures(document: Document, pose: Pose):
    """(armature_id, Armature, ArmaturePose, rest) of every visible armature in the pose."""
    for armature_id, armature_pose in pose.armatures.items():
        obj = document.objects.get(armature_id)
        if obj is None or not obj.visible or not len(armature_pose.names):
            continue
        try:
            armature = armature_of(obj)
        except (ValueError, KeyError, TypeError):
            continue
        yield armature_id, armature, armature_pose, bool(armature.show_rest)


def bone_segments(document: Document, pose: Pose) -> list[tuple[str, str, np.ndarray, np.ndarray]]:
    """``(armature_id, bone_name, head (3,), tail (3,))`` in scene space of every drawn bone."""
    out = []
    for armature_id, _, armature_pose, rest in _armatures(document, pose):
        heads, tails = armature_pose.heads(rest), armature_pose.tails(rest)
        out += [(armature_id, name, heads[i], tails[i]) for i, name in enumerate(armature_pose.names)]
    return out


def octahedra(matrices: np.ndarray, lengths: np.ndarray, tails: np.ndarray | None = None) -> np.ndarray:
    """(b, 6, 3) octahedron corners of bones with scene-space matrices (b, 4, 4) and lengths (b,),
    from head to ``tails`` (b, 3) when given (a bone's ``tail``), else ``length`` along local +Y; the
    waist's axes are the bone's X and Z made square to the head-to-tail direction."""
    head = matrices[:, :3, 3]
    y = matrices[:, :3, 1] * lengths[:, None] if tails is None else tails - head
    size = np.linalg.norm(y, axis=1, keepdims=True) * WAIST
    along = y / np.maximum(np.linalg.norm(y, axis=1, keepdims=True), MIN_LENGTH)
    x, z = (matrices[:, :3, c] for c in (0, 2))
    if tails is not None:   # square to the bone's direction (X first, then Z from both)
        x = x - np.sum(x * along, axis=1, keepdims=True) * along
        small = np.linalg.norm(x, axis=1) < 1e-6 * np.maximum(np.linalg.norm(matrices[:, :3, 0], axis=1), MIN_LENGTH)
        x[small] = (matrices[small, :3, 2] - np.sum(matrices[small, :3, 2] * along[small], axis=1, keepdims=True)
                    * along[small])
        z = np.cross(x, along)
    x = x / np.maximum(np.linalg.norm(x, axis=1, keepdims=True), MIN_LENGTH) * size
    z = z / np.maximum(np.linalg.norm(z, axis=1, keepdims=True), MIN_LENGTH) * size
    waist = head + WAIST * y
    return np.stack([head, head + y, waist + x, waist + z, waist - x, waist - z], axis=1)


def _octahedral_draws(armature_id: str, corners: np.ndarray, colors: np.ndarray, outline: np.ndarray,
                      is_selected: bool) -> tuple[MeshDraw, LineDraw]:
    b = len(corners)
    positions = corners.reshape(-1, 3)
    centre = corners[:, 2:].mean(axis=1, keepdims=True)
    normals = corners - centre
    normals /= np.maximum(np.linalg.norm(normals, axis=2, keepdims=True), MIN_LENGTH)
    normals = normals.reshape(-1, 3)
    normals[np.linalg.norm(normals, axis=1) < 0.5] = (0.0, 1.0, 0.0)
    faces = (_FACES[None] + 6 * np.arange(b)[:, None, None]).reshape(-1, 3)
    mesh = Mesh(positions, normals, None, faces, f"bones of {armature_id}")
    draw = MeshDraw(armature_id, mesh, np.eye(4), (1.0, 1.0, 1.0, 1.0), lit=True, selected=False,
                    flat_shading=True, mesh_key=f"bones:{armature_id}", vertex_colors=np.repeat(colors, 6, axis=0))
    edges = corners[:, _EDGES].reshape(-1, 3)
    line_colors = np.repeat(outline, len(_EDGES) * 2, axis=0)
    return draw, LineDraw(edges, line_colors, "lines", 1.5 if not is_selected else 2.0, on_top=True)


def bone_draws(document: Document, pose: Pose, selection: Collection[str] = (),
               bone_selection: Iterable[tuple[str, str]] = ()) -> tuple[list[MeshDraw], list[LineDraw], list[PointDraw]]:
    """The meshes, lines and points that draw every visible armature's bones (module docstring)."""
    chosen = {tuple(pair) for pair in bone_selection}
    meshes: list[MeshDraw] = []
    lines: list[LineDraw] = []
    points: list[PointDraw] = []
    for armature_id, armature, armature_pose, rest in _armatures(document, pose):
        object_pose = pose.objects.get(armature_id)
        color = object_pose.values.get("color") if object_pose is not None else None
        base = (0.8, 0.8, 0.8, 1.0) if color is None else tuple(min(max(c, 0.0), 1.0) for c in color.tolist())
        base = (*base[:3], 1.0)
        picked = np.array([(armature_id, name) in chosen for name in armature_pose.names])
        colors = np.where(picked[:, None], BONE_SELECTED_COLOR, base)
        is_selected = armature_id in selection
        matrices = armature_pose.rest_world_matrix if rest else armature_pose.world_matrix
        lengths = np.asarray(armature_pose.lengths, dtype=np.float64)
        heads, tails = armature_pose.heads(rest), armature_pose.tails(rest)
        keep = np.linalg.norm(tails - heads, axis=1) > MIN_LENGTH
        if not keep.any():
            continue
        if armature.display == "stick":
            segment = np.stack([heads[keep], tails[keep]], axis=1).reshape(-1, 3)
            stick_colors = np.repeat(colors[keep], 2, axis=0)
            lines.append(LineDraw(segment, stick_colors, "lines", STICK_WIDTH_PX * (1.5 if is_selected else 1.0),
                                  on_top=True))
            points.append(PointDraw(segment, stick_colors, STICK_WIDTH_PX * 2.0, on_top=True))
            continue
        outline_base = OBJECT_SELECTED_COLOR if is_selected else tuple(0.35 * c for c in base[:3]) + (1.0,)
        outline = np.where(picked[:, None], BONE_SELECTED_COLOR, outline_base)[keep]
        outline[:, 3] = OUTLINE_ALPHA
        mesh, line = _octahedral_draws(armature_id, octahedra(matrices[keep], lengths[keep], tails[keep]),
                                       colors[keep], outline, is_selected)
        meshes.append(mesh)
        lines.append(line)
    return meshes, lines, points


__all__ = ["BONE_SELECTED_COLOR", "bone_draws", "bone_segments", "octahedra"]
