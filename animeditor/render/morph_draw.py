"""What a morphing MeshDraw carries: the morph's data and this frame's weights or blend factor.

``MeshDraw.morph`` holds one of these; ``MeshDraw.mesh`` is then an undeformed shape (the base, or
the state nearer in time) for bounds and picking. The renderer blends on the GPU (targets in
texture buffers, states as two vertex streams) or calls :meth:`cpu_blend` and uploads the result,
whichever its morph path is (see ``render.gl.morph_renderer``). Both are plain values: the same
``MorphTargets`` / ``MorphStates`` object every frame (cached by ``render.morph_build``), so the GPU
uploads the targets once and afterwards only the weights.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animeditor.core.mesh.morph import MorphTargets, NORMAL_MODES, blend
from animeditor.core.mesh.morph_sequence import MorphStates, StateBlend, blend_states


@dataclass(frozen=True, slots=True, eq=False)
class TargetMorph:
    """Blend shapes: ``targets`` with (k,) float32 ``weights`` (already clamped to their ranges);
    ``normals`` ``"blend"`` or ``"recompute"``."""

    targets: MorphTargets
    weights: np.ndarray
    normals: str = "blend"

    def __post_init__(self) -> None:
        w = np.array(self.weights, dtype=np.float32).reshape(-1)
        if w.shape[0] != self.targets.target_count:
            raise ValueError(f"TargetMorph: {w.shape[0]} weights for {self.targets.target_count} targets; "
                             f"expected one per target")
        if not np.isfinite(w).all():
            raise ValueError("TargetMorph weights contain NaN or infinite values")
        if self.normals not in NORMAL_MODES:
            raise ValueError(f"TargetMorph normals must be one of {', '.join(NORMAL_MODES)}; got {self.normals!r}")
        w.setflags(write=False)
        object.__setattr__(self, "weights", w)

    @property
    def source(self) -> MorphTargets:
        return self.targets

    def cpu_blend(self) -> tuple[np.ndarray, np.ndarray]:
        """Returns ((n, 3), (n, 3)) float32 blended positions and unit normals."""
        return blend(self.targets, self.weights, self.normals)


@dataclass(frozen=True, slots=True, eq=False)
class StateMorph:
    """Keyed states: ``(1 − s)·states[prev] + s·states[next]`` with ``blend`` = (prev, next, s)."""

    states: MorphStates
    blend: StateBlend

    def __post_init__(self) -> None:
        count = self.states.count
        b = self.blend
        if not (0 <= b.prev < count and 0 <= b.next < count and 0.0 <= b.s <= 1.0):
            raise ValueError(f"StateMorph: blend {b} does not fit {count} states with s in [0, 1]")

    @property
    def source(self) -> MorphStates:
        return self.states

    def cpu_blend(self) -> tuple[np.ndarray, np.ndarray]:
        """Returns ((n, 3), (n, 3)) float32 blended positions and unit normals."""
        return blend_states(self.states, self.blend)


Morph = TargetMorph | StateMorph

__all__ = ["Morph", "StateMorph", "TargetMorph"]
