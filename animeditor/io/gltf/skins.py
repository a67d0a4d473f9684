"""glTF skins both ways: skins and their joint nodes as armature objects, and back.

Import (:class:`SkinImport`, used by :mod:`animeditor.io.gltf.importer`):

- every skin becomes an ``"armature"`` object whose bones are the skin's joints, named after the
  joint nodes as the importer names objects (an unnamed node is ``node<i>``); skins sharing a joint
  share one armature. The bones' hierarchy is the node tree (a non-joint node between two joints
  becomes a bone too); a joint's node TRS is its rest; a bone's length is the distance to its first
  child bone (leaves: the parent's length, or 0.1 scene units);
- the armature object takes the place of the skeleton root's parent: its parent is the joints'
  common non-joint ancestor, its own transform identity (a node this module exported as the
  armature object is that object again);
- joint animation becomes bone channels (``"<armature>/bones[<bone>]/location[0]"``, rotation
  tracks ``"<armature>/bones[<bone>]/rotation_quaternion"``), converted exactly into the pose
  relative to the rest (``core.skeleton.pose``'s composition inverted: pose_rot = rest_rot⁻¹·rot,
  pose_scale = scale / rest_scale, pose_loc = rest_rot⁻¹·(loc − rest_loc) / rest_scale; all three
  are linear in the keyed values, so LINEAR, STEP and CUBICSPLINE keys stay exact);
- a skinned mesh node's object gets ``data["skin"]`` (joints by bone name, inverse bind matrices
  row-major, joint indices and weights in the mesh asset's vertex order, normalised with a warning
  when they were not). Per glTF the skinned mesh node's own transform does not move the mesh.

Export (:func:`armature_nodes`, :func:`skin_entry`, :func:`bone_channels`, used by
:mod:`animeditor.io.gltf.export` and :mod:`animeditor.io.gltf.scene`): an armature object is a node
whose children are its bones' joint nodes (TRS: the bone's rest ∘ pose at the first frame); a
skinned mesh gets ``JOINTS_0``/``WEIGHTS_0`` (``_1`` beyond four influences) and a ``skin`` with
the stored inverse bind matrices, its node at identity and at the root (the object's own transform
at the first frame and its parent in the node's ``extras.animeditor`` ``transform`` / ``parent``,
which :func:`skinned_node_transform` reads back); bone channels become node channels through
the same planning as objects' (:func:`animeditor.io.gltf.motion.object_channels`, which takes a bone
as it takes an object).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from typing import Any, Callable

import numpy as np

from animeditor.core.document import unique_name
from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.matrix import compose_trs
from animeditor.core.scene_object import SceneObject
from animeditor.core.skeleton.skinning import normalize_weights
from animeditor.io.gltf.channels import SamplerKeys
from animeditor.io.gltf.import_animation import is_constant, rotation_track, scalar_curve
from animeditor.io.gltf.read import GltfFormatError, read_accessor

_BAD = re.compile(r"[/\[\]]")
# Rows whose weights sum to 1 within float32/quantised precision are normalised without a word.
WEIGHT_SUM_TOLERANCE = 1e-5
LEAF_LENGTH = 0.1          # scene units, for a bone with neither children nor a parent
_CHANNEL_PROP = {"translation": ("location", 3), "rotation": ("rotation_quaternion", 4), "scale": ("scale", 3)}


def _left_matrix(q: np.ndarray) -> np.ndarray:
    """The 4×4 matrix L with L @ p == q ⊗ p for quaternions (w, x, y, z)."""
    w, x, y, z = q
    return np.array([[w, -x, -y, -z], [x, w, -z, y], [y, z, w, -x], [z, -y, x, w]])


def _mine(node: dict) -> dict:
    """A node's ``extras.animeditor`` (what an animeditor export wrote there), or {}."""
    extras = node.get("extras")
    mine = extras.get("animeditor") if isinstance(extras, dict) else None
    return mine if isinstance(mine, dict) else {}


def pose_keys(rest: tuple[tuple, tuple, tuple], path: str, keys: SamplerKeys) -> SamplerKeys:
    """A joint channel's keys as the bone's pose relative to its rest (exactly: an affine map of
    the values, its linear part applied to the CUBICSPLINE tangents)."""
    loc, rot, scale = (np.asarray(a, dtype=np.float64) for a in rest)
    if path == "translation":
        inv = quat.to_matrix(quat.conjugate(rot))
        linear, offset = inv / scale[:, None], -(inv @ loc) / scale
    elif path == "scale":
        linear, offset = np.diag(1.0 / scale), np.zeros(3)
    else:
        linear, offset = _left_matrix(quat.conjugate(rot)), np.zeros(4)

    def tangents(t):
        return None if t is None else t @ linear.T

    return SamplerKeys(keys.interpolation, keys.times, keys.values @ linear.T + offset,
                       tangents(keys.in_tangents), tangents(keys.out_tangents), keys.rotation)


@dataclass
class _Armature:
    armature_id: str
    top: int | None                    # the node whose object is the armature's parent
    own_node: int | None               # a node that is the armature object itself (our export)
    bones: list[int]                   # bone nodes, file order
    bone_json: dict[int, dict] = field(default_factory=dict)
    names: dict[int, str] = field(default_factory=dict)


class SkinImport:
    """What the skins of a file make: armatures, the bone of every joint node, the skins' data."""

    def __init__(self, gltf: dict, buffers: list[bytes], order: list[int], parent: dict[int, int],
                 ids: dict[int, str], rest_of: Callable[[int], tuple[tuple, tuple, tuple]], warnings: list[str]) -> None:
        self._buffers = buffers
        self.gltf, self.ids, self.parent, self.rest_of, self.warnings = gltf, ids, parent, rest_of, warnings
        nodes = gltf.get("nodes", [])
        skins = gltf.get("skins", [])
        in_scene = set(order)
        self.armatures: list[_Armature] = []
        self.bone_of: dict[int, _Armature] = {}
        self.armature_of_skin: dict[int, _Armature] = {}
        self.own_nodes: dict[int, _Armature] = {}
        groups: list[tuple[set[int], list[int]]] = []      # (joints, skins)
        for s, skin in enumerate(skins):
            joints = {j for j in skin.get("joints", []) if j in in_scene}
            overlapping = [g for g in groups if g[0] & joints]
            merged = (joints.union(*(g[0] for g in overlapping)), sum((g[1] for g in overlapping), []) + [s])
            groups = [g for g in groups if g not in overlapping] + [merged]
        taken = set(ids.values())
        for joints, skin_list in sorted(groups, key=lambda g: min(g[1])):
            if not joints:
                continue
            arm = self._armature(joints, skin_list, nodes, taken)
            self.armatures.append(arm)
            for s in skin_list:
                self.armature_of_skin[s] = arm
            for b in arm.bones:
                self.bone_of[b] = arm
            if arm.own_node is not None:
                self.own_nodes[arm.own_node] = arm
        for arm in self.armatures:
            self._bones(arm, nodes)

    def _chain(self, node: int) -> list[int]:
        out = [node]
        while out[-1] in self.parent:
            out.append(self.parent[out[-1]])
        return out

    def _armature(self, joints: set[int], skin_list: list[int], nodes: list[dict], taken: set[str]) -> _Armature:
        chains = [self._chain(j) for j in sorted(joints)]
        common = set(chains[0]).intersection(*map(set, chains[1:]))
        lca = next((n for n in chains[0] if n in common), None)
        bones = set(joints)
        for c in chains:
            for n in c:
                if n == lca:
                    break
                bones.add(n)
        top = self.parent.get(lca) if lca in joints else lca
        if top is not None and _mine(nodes[top]).get("kind") == "armature":
            return _Armature(self.ids[top], self.parent.get(top), top, sorted(bones))
        for b in bones - joints:
            if "mesh" in nodes[b] or "camera" in nodes[b]:
                self.warnings.append(f"node {self.ids[b]!r} lies between joints; it became a bone and its "
                                     f"mesh or camera is not imported")
        name = _BAD.sub("_", str(self.gltf["skins"][skin_list[0]].get("name") or "armature")) or "armature"
        armature_id = unique_name(name, {t: None for t in taken})
        taken.add(armature_id)
        return _Armature(armature_id, top, None, sorted(bones))

    def _bones(self, arm: _Armature, nodes: list[dict]) -> None:
        names: dict[int, str] = {}
        for b in arm.bones:   # unique within the armature: an export's bone name, else as objects are named
            wanted = _mine(nodes[b]).get("bone")
            if not isinstance(wanted, str) or not wanted or _BAD.search(wanted):
                wanted = _BAD.sub("_", str(nodes[b].get("name") or f"node{b}")) or f"node{b}"
            names[b] = unique_name(wanted, set(names.values()))
        arm.names = names
        world: dict[int, np.ndarray] = {}
        for b in sorted(arm.bones, key=lambda n: len(self._chain(n))):   # parents first
            trs = self.rest_of(b)
            local = compose_trs(*(np.array(a, dtype=np.float64) for a in trs))
            p = self.parent.get(b)
            world[b] = world[p] @ local if p in names else local
            mine = _mine(nodes[b])
            stored = mine.get("rest") if isinstance(mine.get("rest"), dict) else None
            rest = trs if stored is None else (tuple(stored.get("location", (0.0,) * 3)),
                                               tuple(stored.get("rotation_quaternion", (1.0, 0.0, 0.0, 0.0))),
                                               tuple(stored.get("scale", (1.0,) * 3)))
            arm.bone_json[b] = {"name": names[b], "parent": names.get(p),
                                "rest": {"location": list(rest[0]), "rotation_quaternion": list(rest[1]),
                                         "scale": list(rest[2])},
                                "rotation_mode": "quaternion"}
            if stored is not None:   # our export: the node holds rest ∘ pose at the first frame
                arm.bone_json[b]["properties"] = {
                    prop: [float(x) for x in pose_keys(rest, path, SamplerKeys("LINEAR", np.zeros(1),
                                                                               np.array([trs[i]], np.float64))).values[0]]
                    for i, (path, (prop, _)) in enumerate(_CHANNEL_PROP.items())}
                if isinstance(mine.get("length"), (int, float)):
                    arm.bone_json[b]["length"] = float(mine["length"])
                tail = mine.get("tail")
                if (isinstance(tail, list) and len(tail) == 3
                        and all(isinstance(v, (int, float)) and not isinstance(v, bool) and abs(v) <= 1e12
                                for v in tail)):
                    arm.bone_json[b]["tail"] = [float(v) for v in tail]
        for b in sorted(arm.bones, key=lambda n: len(self._chain(n))):
            if "length" in arm.bone_json[b]:
                continue
            kids = [c for c in nodes[b].get("children", []) if c in names]
            length = float(np.linalg.norm(arm.bone_json[kids[0]]["rest"]["location"])) if kids else 0.0
            if length <= 1e-9:
                p = self.parent.get(b)
                if p in names:
                    length = arm.bone_json[p]["length"]
                else:
                    y = float(np.linalg.norm(world[b][:3, 1]))
                    length = LEAF_LENGTH / y if y > 1e-12 else LEAF_LENGTH
            arm.bone_json[b]["length"] = length

    # ------------------------------------------------------------------ objects
    def object_parent(self, index: int, parent_id: str | None) -> str | None:
        """The object parent of a non-bone node: a bone parent is replaced by its armature."""
        p = self.parent.get(index)
        if p in self.bone_of:
            if self.gltf["nodes"][index].get("skin") is None:
                self.warnings.append(f"node {self.ids[index]!r} is a child of joint {self.ids[p]!r}; it is placed "
                                     f"under the armature {self.bone_of[p].armature_id!r} and does not follow the bone")
            return self.bone_of[p].armature_id
        return parent_id

    def armature_object(self, arm: _Armature) -> SceneObject:
        return SceneObject(name=arm.armature_id, kind="armature", parent=self.ids.get(arm.top) if arm.top is not None
                           else None, rotation_mode="quaternion", properties={}, data={})

    def skin_data(self, skin_index: int, oid: str, joints_weights: tuple[np.ndarray, np.ndarray] | None) -> dict | None:
        arm = self.armature_of_skin.get(skin_index)
        if arm is None or joints_weights is None:
            self.warnings.append(f"node {oid!r} is skinned but its mesh has no JOINTS_0/WEIGHTS_0 (or its skin "
                                 f"has no joints in the scene); imported unskinned")
            return None
        skin = self.gltf["skins"][skin_index]
        joints = [arm.names[j] for j in skin["joints"]]
        vj, vw = joints_weights
        bad = (vj >= len(joints)) | (vj < 0)
        if np.any(bad & (vw > 0)):
            raise GltfFormatError(f"/skins/{skin_index}: a vertex of {oid!r} uses joint "
                                  f"{int(vj[bad & (vw > 0)][0])} of {len(joints)}")
        vj = np.where(bad, 0, vj)
        weights, _ = normalize_weights(vw)
        if vw.size and np.any(np.abs(vw.sum(axis=1) - 1.0) > WEIGHT_SUM_TOLERANCE):
            self.warnings.append(f"{oid}: vertex weights that did not sum to 1 were normalised")
        out: dict[str, Any] = {"armature": arm.armature_id, "joints": joints}
        if "inverseBindMatrices" in skin:
            ibm = read_accessor(self.gltf, self._buffers, skin["inverseBindMatrices"])
            if ibm.shape != (len(joints), 16):
                raise GltfFormatError(f"/skins/{skin_index}/inverseBindMatrices: expected {len(joints)} MAT4; "
                                      f"found {ibm.shape[0]} of {ibm.shape[1]} values")
            out["inverse_bind_matrices"] = ibm.reshape(-1, 4, 4).transpose(0, 2, 1).reshape(-1, 16).tolist()
        out.update({"influences": int(vj.shape[1]), "vertex_joints": vj.reshape(-1).tolist(),
                    "vertex_weights": weights.reshape(-1).tolist(), "method": "linear"})
        return out

    # ------------------------------------------------------------------ animation
    def add_channel(self, node: int, path: str, keys: SamplerKeys, times: np.ndarray, curves: dict, tracks: dict,
                    fold_constants: bool = True) -> None:
        """A joint node's translation / rotation / scale channel as its bone's channels (constant
        components as the bone's pose values when ``fold_constants``, else as curves)."""
        arm = self.bone_of[node]
        bone = arm.bone_json[node]
        prop, size = _CHANNEL_PROP[path]
        r = bone["rest"]
        posed = pose_keys((r["location"], r["rotation_quaternion"], r["scale"]), path, keys)
        owner = f"{arm.armature_id}/bones[{bone['name']}]"
        if path == "rotation" and keys.interpolation != "CUBICSPLINE":
            tracks[unique_name(f"{arm.armature_id}_{bone['name']}_rotation", tracks)] = \
                rotation_track(f"{owner}/rotation_quaternion", posed, times)
            return
        value = list(bone.get("properties", {}).get(prop, (1.0, 0.0, 0.0, 0.0) if prop == "rotation_quaternion"
                                                           else (1.0,) * 3 if prop == "scale" else (0.0,) * 3))
        for i in range(size):
            if fold_constants and is_constant(posed, i):
                value[i] = float(posed.values[0, i])
                continue
            curves[unique_name(f"{arm.armature_id}_{bone['name']}_{prop}_{i}", curves)] = \
                scalar_curve(f"{owner}/{prop}[{i}]", posed, i, times)
        bone.setdefault("properties", {})[prop] = value

    def finish(self, objects: dict[str, SceneObject]) -> None:
        """Put every armature's bones into its object's ``data["armature"]``."""
        for arm in self.armatures:
            raw = {"display": "octahedral", "show_rest": False, "bones": [arm.bone_json[b] for b in arm.bones]}
            obj = objects[arm.armature_id]
            objects[arm.armature_id] = replace(obj, kind="armature", data={**obj.data, "armature": raw})


def skinned_node_transform(node: dict) -> tuple[tuple[tuple, tuple, tuple], str | None] | None:
    """((location, rotation (w, x, y, z), scale), parent id) of a skinned mesh node this module
    exported, from its ``extras.animeditor``; None for a node without them (a file we did not make)."""
    stored = _mine(node).get("transform")
    if not isinstance(stored, dict):
        return None
    try:
        trs = (tuple(float(v) for v in stored.get("location", (0.0,) * 3)),
               tuple(float(v) for v in stored.get("rotation_quaternion", (1.0, 0.0, 0.0, 0.0))),
               tuple(float(v) for v in stored.get("scale", (1.0,) * 3)))
    except (TypeError, ValueError):
        return None
    if tuple(map(len, trs)) != (3, 4, 3) or not np.all(np.isfinite(np.concatenate(trs))):
        return None
    parent = _mine(node).get("parent")
    return trs, parent if isinstance(parent, str) and parent else None


# ---------------------------------------------------------------------------- export
def bone_owner_of(armature_id: str, bone: str) -> str:
    return f"{armature_id}/bones[{bone}]"


def add_joint_nodes(parts, document, pose) -> None:
    """Joint nodes of every armature object's bones, under the armature's node (TRS: rest ∘ pose at
    the first frame); ``parts.node_of`` maps each bone owner to its node."""
    from animeditor.core.skeleton.armature import armature_of

    for aid, obj in document.objects.items():
        if obj.kind != "armature" or aid not in parts.node_of:
            continue
        armature, ap = armature_of(obj), pose.armatures.get(aid)
        if ap is None:
            continue
        for i in armature.order:
            bone = armature.bones[i]
            k = ap.index[bone.name]
            loc, q, scale = ap.local_location[k], ap.local_rotation[k], ap.local_scale[k]
            node: dict[str, Any] = {"name": bone.name}
            if np.any(loc != 0.0):
                node["translation"] = [float(x) for x in loc]
            if np.any(q[1:] != 0.0) or q[0] != 1.0:
                node["rotation"] = [float(q[1]), float(q[2]), float(q[3]), float(q[0])]
            if np.any(scale != 1.0):
                node["scale"] = [float(x) for x in scale]
            node["extras"] = {"animeditor": {"armature": aid, "bone": bone.name, "length": bone.length,
                                             "rest": {"location": list(bone.rest_location),
                                                      "rotation_quaternion": list(bone.rest_rotation),
                                                      "scale": list(bone.rest_scale)}}}
            if bone.tail is not None:
                node["extras"]["animeditor"]["tail"] = list(bone.tail)
            owner = bone_owner_of(aid, bone.name)
            parts.node_of[owner] = len(parts.nodes)
            parts.nodes.append(node)
            up = parts.node_of[bone_owner_of(aid, bone.parent) if bone.parent is not None else aid]
            parts.nodes[up].setdefault("children", []).append(parts.node_of[owner])


def add_skins(parts, document, roots: list[int], pose=None) -> None:
    """JOINTS/WEIGHTS of skinned meshes, their ``skins`` (the stored inverse bind matrices), and their
    nodes at identity and at the root (glTF ignores a skinned mesh node's transform and parents).
    An armature no mesh is skinned to (a motion capture rig) still gets a skin of all its bones, its
    inverse bind matrices those of the rest pose in ``pose`` (the first frame's): importers (ours,
    Blender's) make armatures of skins, and would read its joints as plain nodes otherwise."""
    from animeditor.core.skeleton.skin import skin_of
    from animeditor.io.gltf.buffer import ARRAY_BUFFER, FLOAT, UNSIGNED_BYTE, UNSIGNED_SHORT

    b = parts.builder
    for oid, obj in document.objects.items():
        try:
            skin = skin_of(obj)
        except (ValueError, KeyError, TypeError) as exc:
            parts.warnings.append(f"object {oid!r}: its skin cannot be read ({exc}); exported unskinned")
            continue
        if skin is None or oid not in parts.mesh_of:
            continue
        primitive = parts.meshes[parts.mesh_of[oid]]["primitives"][0]
        count = b.accessors[primitive["attributes"]["POSITION"]]["count"]
        nodes = [parts.node_of.get(bone_owner_of(skin.armature, j)) for j in skin.joints]
        if skin.vertex_count != count or None in nodes:
            parts.warnings.append(f"object {oid!r}: its skin does not fit its mesh or armature; exported unskinned")
            continue
        width = 4 * ((skin.influences + 3) // 4)
        j = np.zeros((count, width), np.int64)
        w = np.zeros((count, width))
        j[:, :skin.influences], w[:, :skin.influences] = skin.vertex_joints, skin.vertex_weights
        w32 = w.astype(np.float32)
        w32 /= w32.sum(axis=1, keepdims=True)
        j = np.where(w32 > 0.0, j, 0)
        joint_type = UNSIGNED_BYTE if len(skin.joints) <= 256 else UNSIGNED_SHORT
        for s in range(width // 4):
            primitive["attributes"][f"JOINTS_{s}"] = b.add_accessor(j[:, 4 * s:4 * s + 4], joint_type, target=ARRAY_BUFFER)
            primitive["attributes"][f"WEIGHTS_{s}"] = b.add_accessor(w32[:, 4 * s:4 * s + 4], FLOAT, target=ARRAY_BUFFER)
        ibm = np.ascontiguousarray(skin.inverse_bind.transpose(0, 2, 1), dtype="<f4")   # column-major
        view = b.add_view(ibm.tobytes())
        b.accessors.append({"bufferView": view, "componentType": FLOAT, "count": len(skin.joints), "type": "MAT4"})
        parts.skins.append({"name": oid, "joints": nodes, "inverseBindMatrices": len(b.accessors) - 1})
        index = parts.node_of[oid]
        node = parts.nodes[index]
        # glTF ignores a skinned mesh node's transform (the validator warns unless it is at the root
        # and identity), so the object's own first-frame transform and parent go into the extras,
        # where an import of this file finds them again.
        trs = [node.pop("translation", [0.0, 0.0, 0.0]), node.pop("rotation", [0.0, 0.0, 0.0, 1.0]),
               node.pop("scale", [1.0, 1.0, 1.0])]
        mine = node.setdefault("extras", {}).setdefault("animeditor", {})
        x, y, z, w = trs[1]
        mine["transform"] = {"location": list(trs[0]), "rotation_quaternion": [w, x, y, z], "scale": list(trs[2])}
        mine["parent"] = next((o for o, i in parts.node_of.items() if "/" not in o and
                               index in parts.nodes[i].get("children", ())), None)
        node["skin"] = len(parts.skins) - 1
        parts.skinned.add(oid)
        for other in parts.nodes:
            if index in other.get("children", ()):
                other["children"].remove(index)
                if not other["children"]:
                    del other["children"]
                roots.append(index)
        if skin.method == "dual_quaternion":
            parts.notes.append(f"{oid}: dual-quaternion skinning has no glTF equivalent; exported as linear "
                               f"blend skinning (viewers show linear skinning)")
    if pose is None:
        return
    used = {j for skin in parts.skins for j in skin["joints"]}
    for aid, ap in pose.armatures.items():
        nodes = [parts.node_of.get(bone_owner_of(aid, name)) for name in ap.names]
        if not nodes or None in nodes or used.intersection(nodes):
            continue
        ibm = np.linalg.inv(ap.rest_world_matrix)
        ibm = np.ascontiguousarray(ibm.transpose(0, 2, 1), dtype="<f4")   # column-major
        view = b.add_view(ibm.tobytes())
        b.accessors.append({"bufferView": view, "componentType": FLOAT, "count": len(nodes), "type": "MAT4"})
        parts.skins.append({"name": aid, "joints": nodes, "inverseBindMatrices": len(b.accessors) - 1})


def bone_plans(document, aid: str, curves: dict, t0: float, t1: float, pose_at, *, keep_constant: bool = False,
               bake_all: bool = False) -> list:
    """The channels of an armature's bones as joint-node channels: each bone's pose channels planned as
    an object's (exact where glTF can say them), then mapped exactly to rest ∘ pose; bones moved by
    IK (every bone when ``bake_all``) are baked from the evaluated pose (``pose_at(times) -> list of
    Pose``). ``keep_constant``: channels that do not change are kept too."""
    from animeditor.core.skeleton.armature import armature_of
    from animeditor.io.gltf.channels import LINEAR, build_sampler
    from animeditor.io.gltf.motion import ChannelPlan, object_channels, sampled_pieces

    armature = armature_of(document.objects[aid])
    baked_bones = {name for b in armature.bones if b.ik is not None for name in armature.chain(b.name, b.ik.chain_length)}
    if bake_all:
        baked_bones = {b.name for b in armature.bones}
    out = []
    for bone in armature.bones:
        owner = bone_owner_of(aid, bone.name)
        if bone.name in baked_bones:
            for prop, path, rotation, unit in (("local_location", "translation", False, "m"),
                                               ("local_rotation", "rotation", True, "rad"),
                                               ("local_scale", "scale", False, "")):
                def truth(times, prop=prop, name=bone.name):
                    return np.array([getattr(p.armatures[aid], prop)[p.armatures[aid].index[name]]
                                     for p in pose_at(np.atleast_1d(times))])
                pieces = sampled_pieces(truth, t0, t1, document.fps, rotation=rotation)
                keys, fit = build_sampler(pieces, fps=document.fps, allowed=() if rotation else (LINEAR,),
                                          rotation=rotation)
                if keep_constant or not np.all(keys.values == keys.values[0]):
                    out.append(ChannelPlan(owner, path, keys, fit, f"bone {bone.name} (IK, evaluated frame by frame)",
                                           unit, truth))
            continue
        rest = (bone.rest_location, bone.rest_rotation, bone.rest_scale)
        for plan in object_channels(document, owner, curves.get(owner, {}), t0, t1, keep_constant=keep_constant):
            out.append(_local_plan(plan, rest))
    return out


def _local_plan(plan, rest):
    """A bone's pose channel as its joint node's rest ∘ pose channel (an exact affine map of the keys)."""
    loc, rot, scale = (np.asarray(a, dtype=np.float64) for a in rest)
    if plan.path == "translation":
        linear, offset = quat.to_matrix(rot) * scale[None, :], loc
    elif plan.path == "scale":
        linear, offset = np.diag(scale), np.zeros(3)
    else:
        linear, offset = _left_matrix(rot), np.zeros(4)
    k = plan.keys

    def mapped(t):
        return None if t is None else t @ linear.T

    keys = SamplerKeys(k.interpolation, k.times, k.values @ linear.T + offset, mapped(k.in_tangents),
                       mapped(k.out_tangents), k.rotation)
    truth = plan.truth
    return replace(plan, keys=keys, truth=lambda t: truth(t) @ linear.T + offset)
