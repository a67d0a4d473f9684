"""A mesh object's skin (``data["skin"]``) as a value, its joint matrices at a pose, and the
referential checks of armatures, skins and IK modifiers.

``data["skin"]`` holds the armature object it follows, its joints (bone names; a joint index is a
position in that list), the inverse bind matrices (row-major, identity when absent, as glTF), and
``influences`` joint indices and weights per vertex as flat lists in the mesh's vertex order::

    {"armature": "rig", "joints": ["upper", "lower"], "inverse_bind_matrices": [[16 numbers], ...],
     "influences": 4, "vertex_joints": [...], "vertex_weights": [...], "method": "linear"}

A skinned vertex in scene space is ``Σ w_i (bone_world[joint_i] @ inverse_bind[joint_i]) v``: the
mesh object's own transform does not move a skinned mesh (glTF's rule).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from animeditor.core.skeleton.armature import MAX_INFLUENCES, SKIN_METHODS, armature_of, cached_on_identity
from animeditor.core.skeleton.skinning import normalize_weights


@dataclass(frozen=True, slots=True, eq=False)
class Skin:
    """``vertex_joints`` (n, k) int (indices into ``joints``), ``vertex_weights`` (n, k) float64
    normalised (``weights_were_normalised`` says whether the file's were not), ``inverse_bind`` (j, 4, 4)."""

    armature: str
    joints: tuple[str, ...]
    inverse_bind: np.ndarray
    vertex_joints: np.ndarray
    vertex_weights: np.ndarray
    method: str = "linear"
    weights_were_normalised: bool = False

    @property
    def vertex_count(self) -> int:
        return int(self.vertex_joints.shape[0])

    @property
    def influences(self) -> int:
        return int(self.vertex_joints.shape[1])


# Rows off by more than this count as "not normalised" (a warning on load): float32 and quantised
# weights that sum to 1 up to their precision are normalised silently.
WEIGHT_SUM_TOLERANCE = 1e-5


def skin_from_json(raw: Any) -> Skin:
    """The value of a ``data["skin"]`` (shape checked by the schema; consistency checked here,
    ValueError saying what is wrong)."""
    joints = tuple(raw["joints"])
    if len(set(joints)) != len(joints):
        raise ValueError("a bone is listed twice in joints")
    k = int(raw.get("influences", 4))
    if not 1 <= k <= MAX_INFLUENCES:
        raise ValueError(f"influences must be 1..{MAX_INFLUENCES}; got {k}")
    vj = np.asarray(raw["vertex_joints"], dtype=np.int64).reshape(-1)
    vw = np.asarray(raw["vertex_weights"], dtype=np.float64).reshape(-1)
    if vj.size != vw.size:
        raise ValueError(f"vertex_joints has {vj.size} entries and vertex_weights {vw.size}; they must match")
    if vj.size % k:
        raise ValueError(f"{vj.size} vertex_joints entries are not a whole number of vertices of {k} influences")
    if vj.size and (vj.min() < 0 or vj.max() >= len(joints)):
        bad = int(np.flatnonzero((vj < 0) | (vj >= len(joints)))[0])
        raise ValueError(f"vertex_joints[{bad}] = {int(vj[bad])} is not a joint index (0..{len(joints) - 1})")
    if vw.size and (not np.isfinite(vw).all() or vw.min() < 0):
        raise ValueError("vertex_weights must be finite and ≥ 0")
    ibm_raw = raw.get("inverse_bind_matrices")
    if ibm_raw is None:
        ibm = np.broadcast_to(np.eye(4), (len(joints), 4, 4)).copy()
    else:
        ibm = np.asarray(ibm_raw, dtype=np.float64).reshape(-1, 4, 4)
        if ibm.shape[0] != len(joints):
            raise ValueError(f"{ibm.shape[0]} inverse_bind_matrices for {len(joints)} joints")
    method = raw.get("method", "linear")
    if method not in SKIN_METHODS:
        raise ValueError(f"method {method!r} is not one of {', '.join(SKIN_METHODS)}")
    raw_weights = vw.reshape(-1, k)
    weights, _ = normalize_weights(raw_weights)
    changed = bool(raw_weights.size and np.any(np.abs(raw_weights.sum(axis=1) - 1.0) > WEIGHT_SUM_TOLERANCE))
    for a in (ibm, weights):
        a.setflags(write=False)
    joints_2d = vj.reshape(-1, k).astype(np.intp)
    joints_2d.setflags(write=False)
    return Skin(raw["armature"], joints, ibm, joints_2d, weights, method, changed)


_CACHE: dict[int, tuple[Any, Skin]] = {}


def skin_of(obj: Any) -> Skin | None:
    """The skin of a mesh object, or None (cached on the identity of the immutable data)."""
    raw = obj.data.get("skin")
    return None if raw is None else cached_on_identity(_CACHE, raw, skin_from_json, limit=256)


def joint_indices(skin: Skin, armature_pose) -> np.ndarray:
    """(j,) index of each joint in the armature pose's bone arrays (-1 for a missing bone)."""
    return np.array([armature_pose.index.get(name, -1) for name in skin.joints], dtype=np.intp)


def joint_matrices(skin: Skin, armature_pose, rest: bool = False) -> np.ndarray:
    """(j, 4, 4) ``bone_world @ inverse_bind`` per joint (a missing bone: identity)."""
    idx = joint_indices(skin, armature_pose)
    worlds = armature_pose.rest_world_matrix if rest else armature_pose.world_matrix
    m = np.where((idx >= 0)[:, None, None], worlds[np.maximum(idx, 0)], np.eye(4)) if idx.size else np.zeros((0, 4, 4))
    return m @ skin.inverse_bind


def _reason(exc: Exception) -> str:
    # a KeyError's text is the repr of its argument
    return str(exc.args[0]) if isinstance(exc, KeyError) and exc.args else str(exc)


def _a(kind: str) -> str:
    return ("an " if kind[:1] in "aeiou" else "a ") + kind


def skeleton_problems(document) -> list[tuple[str, str, str]]:
    """Problems of armatures, skins and IK modifiers as ``(json_path, expected, found)``: bones that
    do not parse, skins naming a missing armature or bone, IK targets that are not objects."""
    out: list[tuple[str, str, str]] = []
    objects = document.objects
    for oid, obj in objects.items():
        if obj.kind == "armature":
            where = f"objects.{oid}.data.armature"
            try:
                armature = armature_of(obj)
            except (ValueError, KeyError, TypeError) as exc:
                out.append((where, "valid bones", _reason(exc)))
                continue
            for i, bone in enumerate(armature.bones):
                if bone.ik is None:
                    continue
                for field in ("target", "pole_target"):
                    ref = getattr(bone.ik, field)
                    if ref is not None and ref not in objects:
                        out.append((f"{where}.bones[{i}].ik.{field}", "the id of an object", f"{ref!r} (no such object)"))
                    elif ref == oid:
                        out.append((f"{where}.bones[{i}].ik.{field}", "an object other than the armature", repr(ref)))
                for name in bone.ik.max_angles:
                    if name not in armature.index:
                        out.append((f"{where}.bones[{i}].ik.limits", "names of bones", f"{name!r} (no such bone)"))
        if "skin" in obj.data:
            where = f"objects.{oid}.data.skin"
            try:
                skin = skin_of(obj)
            except (ValueError, KeyError, TypeError) as exc:
                out.append((where, "a consistent skin", _reason(exc)))
                continue
            arm = objects.get(skin.armature)
            if arm is None or arm.kind != "armature":
                found = "no such object" if arm is None else _a(arm.kind)
                out.append((f"{where}.armature", "the id of an armature object", f"{skin.armature!r} ({found})"))
                continue
            try:
                names = armature_of(arm).index
            except (ValueError, KeyError, TypeError):
                continue  # reported above
            missing = [j for j in skin.joints if j not in names]
            if missing:
                out.append((f"{where}.joints", f"bones of {skin.armature!r}",
                            ", ".join(repr(m) for m in missing[:5]) + (" (no such bones)" if len(missing) > 1 else " (no such bone)")))
    return out
