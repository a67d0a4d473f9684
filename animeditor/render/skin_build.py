"""Evaluated vertices: an object's mesh at a time in scene space, after morphing and skinning.

``evaluated_vertices(document, pose, object_id) -> (n, 3)`` is the CPU reference of what the
viewport draws (``animeditor sample --vertices`` prints it; the GPU skinning is tested against it):
the object's mesh (a primitive, a mesh asset, or a morph object's blend at its evaluated weights or
state), then, for a skinned mesh (``data["skin"]``, ``core.skeleton.skin``), linear or
dual-quaternion skinning by its armature's bones at that pose in scene space; an unskinned mesh is
moved by its object's world matrix. A skin whose vertex count differs from its mesh's is a
ValueError naming both.

``skinned_mesh_draw`` is what ``build_frame`` draws for a skinned mesh: the unskinned mesh (after
any morph) with a ``SkinBinding`` of this frame's joint matrices (the rest pose's when the armature's
``show_rest`` is on), skinned on the GPU, at the identity world matrix; in the weight view, coloured
by one bone's weights.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.document import Document
from animeditor.core.evaluate import Pose
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.skeleton.armature import armature_of
from animeditor.core.skeleton.skin import Skin, joint_matrices, skin_of
from animeditor.core.skeleton.skinning import skin_vertices
from animeditor.render.frame import MeshDraw
from animeditor.render.mesh_cache import object_mesh
from animeditor.render.morph_build import MORPH_KINDS, morph_mesh_draw
from animeditor.render.skin_draw import SkinBinding, weight_colors

MESH_KINDS = ("mesh", "morph_mesh", "morph_sequence")


def object_base_mesh(document: Document, pose: Pose, object_id: str) -> Mesh | None:
    """The object's mesh at the pose before skinning (morphs blended on the CPU), or None."""
    obj = document.objects[object_id]
    if obj.kind in MORPH_KINDS:
        object_pose = pose.objects[object_id]
        draw = morph_mesh_draw(document, object_id, object_pose, object_pose.world_matrix, (1.0, 1.0, 1.0, 1.0), False)
        positions, normals = draw.morph.cpu_blend()
        base = draw.mesh
        return Mesh(np.asarray(positions, np.float64), np.asarray(normals, np.float64), base.uvs, base.faces, base.name)
    if obj.kind == "mesh":
        return object_mesh(document, object_id)
    return None


def checked_skin(document: Document, object_id: str, mesh: Mesh) -> Skin | None:
    """The object's skin when it can deform ``mesh`` (ValueError saying why not), or None."""
    obj = document.objects[object_id]
    skin = skin_of(obj)
    if skin is None:
        return None
    if skin.vertex_count != mesh.positions.shape[0]:
        raise ValueError(f"object {object_id!r}: its skin has weights for {skin.vertex_count} vertices; "
                         f"its mesh {mesh.name!r} has {mesh.positions.shape[0]}")
    return skin


def skinned(document: Document, pose: Pose, object_id: str, mesh: Mesh, *, rest: bool = False,
            with_normals: bool = False) -> tuple[np.ndarray, np.ndarray | None] | None:
    """Scene-space positions (and normals) of a skinned mesh at the pose, or None when the object
    has no skin or its armature is not in the pose."""
    skin = checked_skin(document, object_id, mesh)
    if skin is None:
        return None
    armature_pose = pose.armatures.get(skin.armature)
    if armature_pose is None:
        return None
    matrices = joint_matrices(skin, armature_pose, rest=rest)
    return skin_vertices(mesh.positions, matrices, skin.vertex_joints, skin.vertex_weights, method=skin.method,
                         normals=mesh.normals if with_normals else None)


def shows_rest(document: Document, armature_id: str) -> bool:
    """Whether the armature's ``show_rest`` toggle is on (the viewport then shows its rest pose)."""
    obj = document.objects.get(armature_id)
    try:
        return obj is not None and bool(armature_of(obj).show_rest)
    except (ValueError, KeyError, TypeError):
        return False


def skinned_mesh_draw(document: Document, pose: Pose, object_id: str, mesh: Mesh,
                      color: tuple[float, float, float, float], selected: bool,
                      weight_view: tuple[str, str] | None = None) -> MeshDraw | None:
    """The object's skinned MeshDraw at the pose, or None when it has no skin or its armature is not
    in the pose; ValueError when the skin cannot deform ``mesh`` (its vertex count differs)."""
    skin = checked_skin(document, object_id, mesh)
    if skin is None:
        return None
    armature_pose = pose.armatures.get(skin.armature)
    if armature_pose is None:
        return None
    matrices = joint_matrices(skin, armature_pose, rest=shows_rest(document, skin.armature))
    binding = SkinBinding(matrices, skin.vertex_joints, skin.vertex_weights, skin.method)
    colors = None
    if weight_view is not None and weight_view[0] == skin.armature:
        colors = weight_colors(skin, weight_view[1])
    return MeshDraw(object_id, mesh, np.eye(4), color, selected=selected, mesh_key=f"skin:{object_id}",
                    skin=binding, vertex_colors=colors)


def evaluated_vertices(document: Document, pose: Pose, object_id: str) -> np.ndarray:
    """(n, 3) scene-space vertex positions of a mesh object at the pose (after morph and skin)."""
    obj = document.objects.get(object_id)
    if obj is None:
        raise KeyError(f"no object {object_id!r}")
    if obj.kind not in MESH_KINDS:
        raise ValueError(f"object {object_id!r} is a {obj.kind}, which has no vertices "
                         f"(objects with vertices: kinds {', '.join(MESH_KINDS)})")
    mesh = object_base_mesh(document, pose, object_id)
    if mesh is None:
        raise ValueError(f"object {object_id!r} has no mesh")
    result = skinned(document, pose, object_id, mesh)
    if result is not None:
        return result[0]
    world = pose.objects[object_id].world_matrix
    return mesh.positions @ world[:3, :3].T + world[:3, 3]
