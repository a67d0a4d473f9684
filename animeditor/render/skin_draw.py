"""What a skinned MeshDraw carries: this frame's joint transforms and the mesh's joints and weights.

``MeshDraw.skin`` holds a :class:`SkinBinding`; the draw's ``mesh`` is then the unskinned mesh (after
any morph, blended on the CPU) and its world matrix the identity (a skinned mesh is drawn in scene
space; its object's own transform does not move it, glTF's rule). The renderer skins on the GPU
(``render.gl.skin_renderer``: joint data in a uniform block or texture buffer, joints and weights as
vertex attributes, a skinning pass writing the skinned vertices by transform feedback every frame,
then the draw from them) or, where it cannot (a textured skinned mesh), calls
:meth:`SkinBinding.cpu_skin`, the numpy reference ``core.skeleton.skinning.skin_vertices``.

Joint data per method (what the GPU reads, :meth:`SkinBinding.joint_texels`, float32 RGBA texels):

- ``"linear"``: 3 texels per joint, the rows of ``bone_world @ inverse_bind``'s top 3 x 4;
- ``"dual_quaternion"``: 5 texels per joint, the rigid part's dual quaternion (real, dual; w first)
  and the rows of its scale/shear part (``skinning.split_rigid``; identity rows for rigid joints).

``weight_colors(skin, bone)`` colours vertices by one bone's weight on Blender's weight ramp.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from animeditor.core.skeleton import dual_quaternion as dq
from animeditor.core.skeleton.skinning import METHODS, skin_vertices, split_rigid

MAX_GPU_INFLUENCES = 8
TEXELS = {"linear": 3, "dual_quaternion": 5}


@dataclass(frozen=True, slots=True, eq=False)
class SkinBinding:
    """``joint_matrices`` (j, 4, 4) float64 scene-space ``bone_world @ inverse_bind`` per joint;
    ``vertex_joints`` (n, k) ints into them and ``vertex_weights`` (n, k), k <= 8 (the skin's own
    read-only arrays, the same objects every frame, so the GPU uploads them once); ``method``
    ``"linear"`` or ``"dual_quaternion"``. For dual quaternions ``joint_dqs`` (j, 8) and
    ``scale_matrices`` (j, 4, 4) (None when every joint is rigid) are derived on construction."""

    joint_matrices: np.ndarray
    vertex_joints: np.ndarray
    vertex_weights: np.ndarray
    method: str = "linear"
    joint_dqs: np.ndarray | None = field(default=None, init=False)
    scale_matrices: np.ndarray | None = field(default=None, init=False)

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"SkinBinding method must be one of {', '.join(METHODS)}; got {self.method!r}")
        m = np.asarray(self.joint_matrices, dtype=np.float64)
        if m.ndim != 3 or m.shape[1:] != (4, 4) or len(m) == 0:
            raise ValueError(f"SkinBinding joint_matrices must have shape (j, 4, 4), j >= 1; got {m.shape}")
        if not np.isfinite(m).all():
            raise ValueError("SkinBinding joint_matrices contain NaN or infinite values")
        j, w = self.vertex_joints, self.vertex_weights
        if j.ndim != 2 or j.shape != w.shape or not 1 <= j.shape[1] <= MAX_GPU_INFLUENCES:
            raise ValueError(f"SkinBinding vertex_joints {j.shape} and vertex_weights {w.shape} must both be "
                             f"(n, k) with 1 <= k <= {MAX_GPU_INFLUENCES}")
        if j.size and (j.min() < 0 or j.max() >= len(m)):
            raise ValueError(f"SkinBinding vertex_joints must index the {len(m)} joints")
        if m.flags.writeable:
            m = m.copy()
            m.setflags(write=False)
        object.__setattr__(self, "joint_matrices", m)
        if self.method == "dual_quaternion":
            rigid, scale, scaled = split_rigid(m)
            object.__setattr__(self, "joint_dqs", dq.from_matrices(rigid))
            object.__setattr__(self, "scale_matrices", scale if scaled.any() else None)

    @property
    def vertex_count(self) -> int:
        return int(self.vertex_joints.shape[0])

    @property
    def influences(self) -> int:
        return int(self.vertex_joints.shape[1])

    @property
    def joint_count(self) -> int:
        return int(self.joint_matrices.shape[0])

    @property
    def texels_per_joint(self) -> int:
        return TEXELS[self.method]

    def joint_texels(self) -> np.ndarray:
        """(j * texels_per_joint, 4) float32: the joint data the vertex shader reads (module docstring)."""
        m = self.joint_matrices
        if self.method == "linear":
            return np.ascontiguousarray(m[:, :3, :], dtype=np.float32).reshape(-1, 4)
        scale = self.scale_matrices if self.scale_matrices is not None else np.broadcast_to(np.eye(4), m.shape)
        out = np.empty((len(m), 5, 4), np.float32)
        out[:, 0] = self.joint_dqs[:, :4]
        out[:, 1] = self.joint_dqs[:, 4:]
        out[:, 2:] = scale[:, :3, :]
        return out.reshape(-1, 4)

    def cpu_skin(self, positions: np.ndarray, normals: np.ndarray | None) -> tuple[np.ndarray, np.ndarray | None]:
        """Scene-space (positions, normals) of the unskinned ones: ``core.skeleton.skinning.skin_vertices``."""
        return skin_vertices(positions, self.joint_matrices, self.vertex_joints, self.vertex_weights,
                             method=self.method, normals=normals)


# Blender's weight ramp (0 blue, 0.25 cyan, 0.5 green, 0.75 yellow, 1 red), linear between the stops.
WEIGHT_RAMP_STOPS = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
WEIGHT_RAMP_COLORS = np.array([[0, 0, 1], [0, 1, 1], [0, 1, 0], [1, 1, 0], [1, 0, 0]], dtype=np.float64)


def weight_ramp(weights: np.ndarray) -> np.ndarray:
    """(n,) weights in 0..1 (clamped) -> (n, 4) float32 RGBA on Blender's blue-green-red weight ramp."""
    w = np.clip(np.asarray(weights, dtype=np.float64), 0.0, 1.0)
    rgb = np.stack([np.interp(w, WEIGHT_RAMP_STOPS, WEIGHT_RAMP_COLORS[:, c]) for c in range(3)], axis=1)
    return np.concatenate([rgb, np.ones((len(w), 1))], axis=1).astype(np.float32)


def bone_weights(joints: tuple[str, ...], vertex_joints: np.ndarray, vertex_weights: np.ndarray,
                 bone: str) -> np.ndarray | None:
    """(n,) each vertex's total weight on ``bone``, or None when the skin's joints do not list it."""
    if bone not in joints:
        return None
    index = joints.index(bone)
    return np.where(vertex_joints == index, vertex_weights, 0.0).sum(axis=1)


_COLOR_CACHE: dict[tuple[int, str], tuple[object, np.ndarray | None]] = {}


def weight_colors(skin, bone: str) -> np.ndarray | None:
    """(n, 4) float32 read-only weight-ramp colours of ``skin``'s (a ``core.skeleton.skin.Skin``)
    vertices for ``bone``, or None when the skin does not use it. The same array for the same skin
    and bone (cached), so the GPU uploads it once."""
    key = (id(skin), bone)
    got = _COLOR_CACHE.get(key)
    if got is not None and got[0] is skin:
        return got[1]
    weights = bone_weights(skin.joints, skin.vertex_joints, skin.vertex_weights, bone)
    colors = None if weights is None else weight_ramp(weights)
    if colors is not None:
        colors.setflags(write=False)
    if len(_COLOR_CACHE) > 64:
        _COLOR_CACHE.clear()
    _COLOR_CACHE[key] = (skin, colors)
    return colors


__all__ = ["MAX_GPU_INFLUENCES", "SkinBinding", "bone_weights", "weight_colors", "weight_ramp"]
