"""Evaluated vertices: an object's mesh at a time in scene space, after morphing and skinning.

``evaluated_vertices(document, pose, object_id) -> (n, 3)`` is the CPU reference of what the
viewport draws (``animeditor sample --vertices`` prints it; the GPU skinning is tested against it):
the object's mesh (a primitive, a mesh asset, or a morph object's blend at its evaluated weights or
state), then, for a skinned mesh (``data["skin"]``, ``core.skeleton.skin``), linear or
dual-quaternion skinning by its armature's bones at that pose in scene space; an unskinned mesh is
moved by its object's world matrix. A skin whose vertex count differs from its mesh's is a
ValueError naming both.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.document import Document
from animeditor.core.evaluate import Pose
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.skeleton.skin import Skin, joint_matrices, skin_of
from animeditor.core.skeleton.skinning import skin_vertices
from animeditor.render.mesh_cache import object_mesh
from animeditor.render.morph_build import MORPH_KINDS, morph_mesh_draw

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
