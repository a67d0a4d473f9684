"""Pure edits of armatures and skins, as document patches.

Each function reads a :class:`core.document.Document` and returns a patch
``{(collection, id): new_value_or_None}`` for :meth:`Document.apply_patch` (the GUI wraps it in one
undo command), without changing the document:

- :func:`add_armature` — a new armature object with one bone;
- :func:`add_bone` — a bone with a unique name (Blender's ``Bone``, ``Bone.001``...);
- :func:`set_bone_parent` — reparent a bone (refusing cycles), keeping its armature-space rest;
- :func:`rename_bone` — the bone, its children's ``parent``, IK ``limits``, every curve and rotation
  track target and every skin's ``joints`` follow the new name;
- :func:`delete_bone` — its curves and tracks go, its children move to its parent keeping their
  armature-space rest, skins lose the joint (its weights go to the parent, else the rows renormalise);
- :func:`set_bone` / :func:`set_bone_property` / :func:`set_armature_settings` — field edits;
- :func:`bind_with_automatic_weights` — a mesh object's ``data["skin"]`` from the bones.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, Sequence

import numpy as np

from animeditor.core.document import Document, Patch, unique_name
from animeditor.core.rotation.matrix import compose_trs, decompose_trs
from animeditor.core.scene_object import SceneObject, with_data
from animeditor.core.skeleton.armature import (
    BONE_PROPERTIES, DEFAULT_BONE_LENGTH, Armature, Bone, armature_of, with_armature)
from animeditor.core.skeleton.auto_weights import automatic_weights
from animeditor.core.skeleton.skin import skin_of
from animeditor.core.target import format_target, parse_target

_Vec = Sequence[float]


def _armature(document: Document, armature_id: str) -> tuple[SceneObject, Armature]:
    obj = document.objects.get(armature_id)
    if obj is None or obj.kind != "armature":
        raise ValueError(f"{armature_id!r} is not an armature object")
    return obj, armature_of(obj)


def _replace_bones(armature: Armature, bones) -> Armature:
    return Armature(tuple(bones), display=armature.display, show_rest=armature.show_rest)


def _id_stem(name: str) -> str:
    stem = "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in name.strip().lower())
    return stem.strip("_") or "armature"


def _bone_name(name: str) -> str:
    name = "".join(ch for ch in name.strip() if ch not in "/[]")
    return name or "Bone"


# ---------------------------------------------------------------- armatures and bones
def add_armature(document: Document, name: str = "Armature", *, location: _Vec = (0.0, 0.0, 0.0),
                 bone_name: str = "Bone", bone_length: float = DEFAULT_BONE_LENGTH) -> tuple[Patch, str]:
    """A new armature object holding one bone at its origin; returns (patch, object id)."""
    display = unique_name(name.strip() or "Armature", {o.name for o in document.objects.values()})
    object_id = document.new_id("objects", _id_stem(display))
    obj = SceneObject(name=display, kind="armature", properties={"location": tuple(location)})
    obj = with_armature(obj, Armature((Bone(_bone_name(bone_name), length=float(bone_length)),)))
    return {("objects", object_id): obj}, object_id


def add_bone(document: Document, armature_id: str, name: str = "Bone", parent: str | None = None, *,
             length: float | None = None, rest_location: _Vec | None = None) -> tuple[Patch, str]:
    """Add a bone; returns (patch, the bone's unique name). With a parent and no ``rest_location`` the
    new bone starts at the parent's tail (``(0, parent.length, 0)`` in the parent's space), as
    Blender's extrude does; its length defaults to the parent's (else 1)."""
    obj, armature = _armature(document, armature_id)
    if parent is not None and parent not in armature.index:
        raise ValueError(f"no bone {parent!r} in {armature_id!r} to parent the new bone to")
    bone_name = unique_name(_bone_name(name), armature.index)
    parent_bone = armature.bone(parent) if parent is not None else None
    if length is None:
        length = parent_bone.length if parent_bone is not None and parent_bone.length > 0 else DEFAULT_BONE_LENGTH
    if rest_location is None:
        rest_location = (0.0, parent_bone.length, 0.0) if parent_bone is not None else (0.0, 0.0, 0.0)
    bone = Bone(bone_name, parent=parent, rest_location=tuple(float(v) for v in rest_location), length=float(length))
    new = _replace_bones(armature, armature.bones + (bone,))
    return {("objects", armature_id): with_armature(obj, new)}, bone_name


def _rest_spaces(armature: Armature) -> dict[str, np.ndarray]:
    """Each bone's rest matrix in armature space."""
    out: dict[str, np.ndarray] = {}
    for i in armature.order:
        b = armature.bones[i]
        local = compose_trs(np.array(b.rest_location), np.array(b.rest_rotation), np.array(b.rest_scale))
        out[b.name] = local if b.parent is None else out[b.parent] @ local
    return out


def _with_rest(bone: Bone, matrix: np.ndarray) -> Bone:
    loc, rot, scale = decompose_trs(matrix)
    return replace(bone, rest_location=tuple(float(v) for v in loc), rest_rotation=tuple(float(v) for v in rot),
                   rest_scale=tuple(float(v) for v in scale))


def _ancestors(armature: Armature, name: str | None) -> list[str]:
    out = []
    while name is not None:
        out.append(name)
        name = armature.bone(name).parent
    return out


def set_bone_parent(document: Document, armature_id: str, bone: str, parent: str | None, *,
                    keep_rest: bool = True) -> Patch:
    """Reparent a bone (None: a root). ``keep_rest`` keeps its armature-space rest (the bone does not
    move), else its rest stays relative to the new parent. ValueError for a cycle; {} when unchanged."""
    obj, armature = _armature(document, armature_id)
    b = armature.bone(bone)
    if parent is not None:
        armature.bone(parent)
        if bone in _ancestors(armature, parent):
            raise ValueError(f"bone {parent!r} is {bone!r} or one of its descendants; parenting would make a cycle")
    if b.parent == parent:
        return {}
    new_bone = replace(b, parent=parent)
    if keep_rest:
        spaces = _rest_spaces(armature)
        local = spaces[bone] if parent is None else np.linalg.solve(spaces[parent], spaces[bone])
        new_bone = _with_rest(new_bone, local)
    bones = [new_bone if x.name == bone else x for x in armature.bones]
    return {("objects", armature_id): with_armature(obj, _replace_bones(armature, bones))}


def set_bone(document: Document, armature_id: str, bone: str, **changes: Any) -> Patch:
    """Replace fields of a bone (``rotation_mode``, ``length``, ``ik``...; not ``name`` or ``parent``:
    use :func:`rename_bone` and :func:`set_bone_parent`). {} when nothing changes."""
    if "name" in changes or "parent" in changes:
        raise ValueError("rename with rename_bone and reparent with set_bone_parent")
    obj, armature = _armature(document, armature_id)
    old = armature.bone(bone)
    new = replace(old, **changes)
    if new == old:
        return {}
    bones = [new if x.name == bone else x for x in armature.bones]
    return {("objects", armature_id): with_armature(obj, _replace_bones(armature, bones))}


def set_bone_property(document: Document, armature_id: str, bone: str, prop: str, value: _Vec) -> Patch:
    """Set a bone's un-animated pose value of ``prop`` (``location``, ``rotation_euler``...)."""
    if prop not in BONE_PROPERTIES:
        raise ValueError(f"bones have no property {prop!r}")
    _, armature = _armature(document, armature_id)
    props = dict(armature.bone(bone).properties)
    props[prop] = tuple(float(v) for v in value)
    return set_bone(document, armature_id, bone, properties=props)


def set_armature_settings(document: Document, armature_id: str, *, display: str | None = None,
                          show_rest: bool | None = None) -> Patch:
    """Change how the armature is drawn (``octahedral`` | ``stick``) and whether it shows its rest pose."""
    obj, armature = _armature(document, armature_id)
    new = Armature(armature.bones, display=armature.display if display is None else display,
                   show_rest=armature.show_rest if show_rest is None else bool(show_rest))
    if new.display == armature.display and new.show_rest == armature.show_rest:
        return {}
    return {("objects", armature_id): with_armature(obj, new)}


def _skinned_by(document: Document, armature_id: str):
    for oid, obj in document.objects.items():
        if "skin" in obj.data and obj.data["skin"].get("armature") == armature_id:
            yield oid, obj


def rename_bone(document: Document, armature_id: str, old: str, new: str) -> tuple[Patch, str]:
    """Rename a bone; returns (patch, the name it got: ``new`` made unique). Children, IK limits,
    curve and rotation-track targets and skin joint lists follow. ({}, old) for an unchanged name."""
    obj, armature = _armature(document, armature_id)
    armature.bone(old)
    if not "".join(ch for ch in new.strip() if ch not in "/[]"):
        return {}, old  # an empty name (or one of only '/', '[', ']') renames nothing
    new = _bone_name(new)
    if new == old:
        return {}, old
    new = unique_name(new, lambda n: n in armature.index and n != old)

    def ren(name):
        return new if name == old else name

    bones = []
    for b in armature.bones:
        ik = b.ik
        if ik is not None and old in ik.max_angles:
            ik = replace(ik, max_angles={ren(k): v for k, v in ik.max_angles.items()})
        bones.append(replace(b, name=ren(b.name), parent=None if b.parent is None else ren(b.parent), ik=ik))
    patch: Patch = {("objects", armature_id): with_armature(obj, _replace_bones(armature, bones))}
    for collection in ("curves", "rotation_tracks"):
        for cid, item in getattr(document, collection).items():
            t = parse_target(item.target)
            if t.object_id == armature_id and t.bone == old:
                target = format_target(armature_id, t.property, t.component, new)
                patch[(collection, cid)] = item.replace(target=target) if collection == "curves" else \
                    replace(item, target=target)
    patch.update(_stored_bone_channels(document, armature_id, old, new))
    for oid, mesh_obj in _skinned_by(document, armature_id):
        raw = dict(mesh_obj.data["skin"])
        if old in raw.get("joints", ()):
            raw["joints"] = [ren(j) for j in raw["joints"]]
            patch[("objects", oid)] = with_data(mesh_obj, skin=raw)
    return patch, new


def _stored_bone_channels(document: Document, armature_id: str, bone: str, new: str | None) -> Patch:
    """The actions' stored channels of a bone renamed to ``new`` (None: deleted with the bone)."""
    patch: Patch = {}
    for aid, action in document.actions.items():
        stores = []
        for channels, is_curve in ((action.stored_curves, True), (action.stored_tracks, False)):
            out, changed = {}, False
            for cid, item in channels.items():
                t = parse_target(item.target)
                if t.object_id == armature_id and t.bone == bone:
                    changed = True
                    if new is None:
                        continue
                    target = format_target(armature_id, t.property, t.component, new)
                    item = item.replace(target=target) if is_curve else replace(item, target=target)
                out[cid] = item
            stores.append(out if changed else None)
        if any(x is not None for x in stores):
            patch[("actions", aid)] = action.with_stored(*stores)
    return patch


def _rest_worlds(document: Document, armature_id: str) -> tuple[tuple[str, ...], np.ndarray]:
    from animeditor.core.evaluate import evaluate

    pose = evaluate(document, document.time_s).armatures[armature_id]
    return pose.names, np.asarray(pose.rest_world_matrix)


def _skin_without(mesh_obj: SceneObject, bone: str, parent: str | None,
                  parent_world: np.ndarray | None, bone_world: np.ndarray | None) -> dict | None:
    """The skin of ``mesh_obj`` without the joint ``bone`` (None: no joint is left, drop the skin)."""
    skin = skin_of(mesh_obj)
    joints = list(skin.joints)
    if bone not in joints:
        return mesh_obj.data["skin"]
    raw = dict(mesh_obj.data["skin"])
    gone = joints.index(bone)
    vj = np.array(skin.vertex_joints, dtype=np.int64)
    vw = np.array(skin.vertex_weights, dtype=np.float64)
    ibm = [np.array(m) for m in skin.inverse_bind]
    if parent is not None:
        if parent not in joints:  # the parent takes the weights: make it a joint bound as the bone was
            joints.append(parent)
            ibm.append(np.linalg.solve(parent_world, bone_world @ ibm[gone]))
        to = joints.index(parent)
        vj[vj == gone] = to
        is_to = vj == to
        twice = np.flatnonzero(is_to.sum(axis=1) > 1)
        for r in twice:  # the parent listed twice in a row: one column with the summed weight
            cols = np.flatnonzero(is_to[r])
            vw[r, cols[0]] += vw[r, cols[1:]].sum()
            vw[r, cols[1:]] = 0.0
            vj[r, cols[1:]] = 0
    else:
        vw[vj == gone] = 0.0
        vj[vj == gone] = 0
    del joints[gone]
    del ibm[gone]
    if not joints:
        return None
    vj = np.where(vj > gone, vj - 1, vj)
    vj = np.where((vw == 0.0) & (vj >= len(joints)), 0, vj)
    total = vw.sum(axis=1, keepdims=True)
    vw = np.divide(vw, total, out=np.zeros_like(vw), where=total > 0)
    vw[(total[:, 0] <= 0), 0] = 1.0
    raw["joints"] = joints
    raw["inverse_bind_matrices"] = [np.asarray(m, float).reshape(16).tolist() for m in ibm]
    raw["vertex_joints"] = vj.reshape(-1).astype(int).tolist()
    raw["vertex_weights"] = vw.reshape(-1).tolist()
    return raw


def delete_bone(document: Document, armature_id: str, bone: str) -> Patch:
    """Delete a bone with its curves and rotation tracks. Its children move to its parent keeping
    their armature-space rest (they do not move); skins lose the joint: its weights go to the bone's
    parent, or, for a root, the other influences are renormalised; IK limits naming it go."""
    obj, armature = _armature(document, armature_id)
    doomed = armature.bone(bone)
    spaces = _rest_spaces(armature)
    bones = []
    for b in armature.bones:
        if b.name == bone:
            continue
        if b.parent == bone:
            local = spaces[b.name] if doomed.parent is None else np.linalg.solve(spaces[doomed.parent], spaces[b.name])
            b = _with_rest(replace(b, parent=doomed.parent), local)
        if b.ik is not None and bone in b.ik.max_angles:
            b = replace(b, ik=replace(b.ik, max_angles={k: v for k, v in b.ik.max_angles.items() if k != bone}))
        bones.append(b)
    patch: Patch = {("objects", armature_id): with_armature(obj, _replace_bones(armature, bones))}
    for collection in ("curves", "rotation_tracks"):
        for cid, item in getattr(document, collection).items():
            t = parse_target(item.target)
            if t.object_id == armature_id and t.bone == bone:
                patch[(collection, cid)] = None
    patch.update(_stored_bone_channels(document, armature_id, bone, None))
    parent_world = bone_world = None
    skinned = list(_skinned_by(document, armature_id))
    if doomed.parent is not None and skinned:
        names, worlds = _rest_worlds(document, armature_id)
        parent_world, bone_world = worlds[names.index(doomed.parent)], worlds[names.index(bone)]
    for oid, mesh_obj in skinned:
        try:
            raw = _skin_without(mesh_obj, bone, doomed.parent, parent_world, bone_world)
        except (ValueError, KeyError, TypeError):
            continue  # a skin that does not parse is reported by the loader's checks; leave it
        if raw is not mesh_obj.data["skin"]:
            patch[("objects", oid)] = with_data(mesh_obj, skin=raw)
    return patch


# ---------------------------------------------------------------- binding
def bind_with_automatic_weights(document: Document, mesh_object_id: str, armature_id: str, mesh, *,
                                influences: int = 4, falloff: float = 2.0, method: str = "linear") -> Patch:
    """Skin ``mesh_object_id`` (whose geometry is ``mesh``, a ``core.mesh.Mesh``) to every bone of
    ``armature_id`` with automatic weights, bound at the document's current time.

    Joints are all the bones; weights come from :func:`automatic_weights` on the mesh's scene-space
    positions against the bones' rest segments; each joint's inverse bind matrix is the inverse of
    the bone's rest world matrix times the mesh object's world matrix (identity for a mesh at the
    origin), so the skinned mesh stays exactly where it was drawn until the bones are posed.
    """
    from animeditor.core.evaluate import evaluate

    if mesh_object_id not in document.objects:
        raise ValueError(f"no object {mesh_object_id!r}")
    _, armature = _armature(document, armature_id)
    if not armature.bones:
        raise ValueError(f"armature {armature_id!r} has no bones to bind to")
    if mesh_object_id == armature_id:
        raise ValueError("an armature cannot be bound to itself")
    pose_all = evaluate(document, document.time_s)
    pose = pose_all.armatures[armature_id]
    mesh_world = np.asarray(pose_all.objects[mesh_object_id].world_matrix)
    positions = np.asarray(mesh.positions, dtype=np.float64)
    scene = positions @ mesh_world[:3, :3].T + mesh_world[:3, 3]
    vj, vw = automatic_weights(scene, pose.heads(rest=True), pose.tails(rest=True),
                               falloff=falloff, max_influences=influences)
    ibm = np.linalg.inv(np.asarray(pose.rest_world_matrix)) @ mesh_world
    raw = {"armature": armature_id, "joints": list(pose.names),
           "inverse_bind_matrices": [m.reshape(16).tolist() for m in ibm],
           "influences": int(influences), "vertex_joints": vj.reshape(-1).astype(int).tolist(),
           # six decimals: rows still sum to 1 within the loader's tolerance, and the project file stays small
           "vertex_weights": np.round(vw, 6).reshape(-1).tolist(), "method": method}
    obj = document.objects[mesh_object_id]
    return {("objects", mesh_object_id): with_data(obj, skin=raw)}


def unbind(document: Document, mesh_object_id: str) -> Patch:
    """Remove a mesh object's skin."""
    obj = document.objects[mesh_object_id]
    if "skin" not in obj.data:
        return {}
    return {("objects", mesh_object_id): with_data(obj, skin=None)}




# ---------------------------------------------------------------- owners: an object or a bone
# An *owner* is what a channel's properties belong to: an object id (``"ball"``) or a bone of an
# armature (``"rig/bones[forearm]"``, ``core.target.Target.owner``). Code that edits an object's
# channels (rotation-mode conversion, orientation edits, the Euler filter) works on owners through
# these helpers, so the same code edits a bone's channels.
def split_owner(owner: str) -> tuple[str, str | None]:
    """(object id, bone name or None) of an owner string."""
    t = parse_target(f"{owner}/location")
    return t.object_id, t.bone


def owner_value(document: Document, owner: str):
    """The ``SceneObject`` or ``Bone`` an owner names (both have ``value``, ``animatable``,
    ``component_index``, ``rotation_mode``); KeyError when there is none."""
    object_id, bone = split_owner(owner)
    obj = document.objects[object_id]
    return obj if bone is None else armature_of(obj).bone(bone)


def owner_exists(document: Document, owner: str) -> bool:
    try:
        owner_value(document, owner)
    except (KeyError, ValueError):
        return False
    return True


def owner_curves(document: Document, owner: str) -> dict:
    """The curves whose target belongs to ``owner`` (an object's own: not its bones'), by id."""
    return {cid: c for cid, c in document.curves.items() if _owner_of(c.target) == owner}


def owner_tracks(document: Document, owner: str) -> dict:
    """The rotation tracks of ``owner``, by id."""
    return {tid: t for tid, t in document.rotation_tracks.items() if _owner_of(t.target) == owner}


def _owner_of(target: str) -> str | None:
    try:
        return parse_target(target).owner
    except ValueError:
        return None


def with_owner_value(document: Document, owner: str, value, patch: Patch) -> Patch:
    """Put a changed ``SceneObject`` or ``Bone`` of ``owner`` into ``patch`` (a bone goes into its
    armature object, on top of what ``patch`` already holds for it); returns ``patch``."""
    object_id, bone = split_owner(owner)
    if bone is None:
        patch[("objects", object_id)] = value
        return patch
    obj = patch.get(("objects", object_id)) or document.objects[object_id]
    armature = armature_of(obj)
    bones = [value if b.name == bone else b for b in armature.bones]
    patch[("objects", object_id)] = with_armature(obj, _replace_bones(armature, bones))
    return patch


def owner_patch_value(document: Document, owner: str, patch: Patch):
    """The owner's value as ``patch`` would leave it (the document's when the patch does not touch it)."""
    object_id, bone = split_owner(owner)
    obj = patch.get(("objects", object_id)) or document.objects[object_id]
    return obj if bone is None else armature_of(obj).bone(bone)


__all__ = ["add_armature", "add_bone", "set_bone_parent", "set_bone", "set_bone_property",
           "set_armature_settings", "rename_bone", "delete_bone", "bind_with_automatic_weights", "unbind",
           "split_owner", "owner_value", "owner_exists", "owner_curves", "owner_tracks", "with_owner_value",
           "owner_patch_value"]


def forget_objects(document: Document, object_ids: set[str]) -> Patch:
    """What deleting objects does to the skeletons that name them: IK modifiers whose target goes
    are removed, pole targets that go are cleared, skins whose armature goes are removed (the mesh
    is drawn unskinned). Undo restores all of it with the objects."""
    from dataclasses import replace as _replace

    patch: Patch = {}
    for oid, obj in document.objects.items():
        if oid in object_ids:
            continue
        if obj.kind == "armature":
            armature = armature_of(obj)
            bones, changed = [], False
            for bone in armature.bones:
                ik = bone.ik
                if ik is not None and ik.target in object_ids:
                    bone, changed = _replace(bone, ik=None), True
                elif ik is not None and ik.pole_target in object_ids:
                    bone, changed = _replace(bone, ik=_replace(ik, pole_target=None)), True
                bones.append(bone)
            if changed:
                patch[("objects", oid)] = with_armature(obj, _replace_bones(armature, bones))
        skin = obj.data.get("skin")
        if skin is not None and skin.get("armature") in object_ids:
            patch[("objects", oid)] = with_data(patch.get(("objects", oid), obj), skin=None)
    return patch
