"""Keyed mesh states: a ``"morph_sequence"`` object morphs through an ordered list of meshes.

The states share one topology (same vertex count and faces, vertex i of each corresponding).
Between two states the mesh is ``(1 − s)·prev + s·next``, positions and normals alike (normals
renormalised), as the vertex shader of the lecture blends two vertex streams with a uniform s.

Design: which states and which s come from the animatable, float-valued ``morph_state``
property, keyed with ordinary F-curves. The value x is a fractional state index: clamped to
[0, N − 1], prev = ⌊x⌋ (the last but one state at the end), next = prev + 1, s = x − prev.
So "state i at time t" is a key (t, i) on ``<object>/morph_state`` (see :func:`state_keys`), and the
interpolation of the key that starts a segment shapes s over it: ``linear`` keys give s linear in
time, ``constant`` keys jump from state to state, ``bezier`` / easing keys (sine, back, elastic ...)
ease s exactly as they ease any channel (values overshooting the first or last state are clamped).
One curve drives the whole sequence, so the dope sheet and curve editor edit it like any channel,
a state may be revisited, and keys may sit between states (x = 1.5: halfway from state 1 to 2).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.mesh.mesh import Mesh
from animeditor.core.mesh.morph import check_same_topology, normalize_rows

_UIDS = itertools.count(1)


@dataclass(frozen=True, slots=True)
class StateBlend:
    """Where a ``morph_state`` value x falls: ``(1 − s)·states[prev] + s·states[next]``."""

    prev: int
    next: int
    s: float


def state_blend(state: float, count: int) -> StateBlend:
    """The two states and the blend factor s ∈ [0, 1] for the fractional state index ``state``.

    x is clamped to [0, count − 1]; a whole x blends nothing (s = 0) except at the last state,
    which is reached as s = 1 of the last pair so that prev/next stay neighbours.
    """
    if count < 1:
        raise ValueError(f"a morph sequence needs at least one state; got {count}")
    if count == 1:
        return StateBlend(0, 0, 0.0)
    x = float(state)
    x = 0.0 if not math.isfinite(x) else min(max(x, 0.0), float(count - 1))
    prev = min(int(math.floor(x)), count - 2)
    return StateBlend(prev, prev + 1, x - prev)


@dataclass(frozen=True, slots=True, eq=False)
class MorphStates:
    """N mesh states of one topology, stacked for the GPU and the CPU blend.

    names: N names. positions, normals: (N, n, 3) float32, read-only. meshes: the N Meshes (the
    first one's uvs and faces are the sequence's). ``uid`` keys GPU caches.
    """

    names: tuple[str, ...]
    positions: np.ndarray
    normals: np.ndarray
    meshes: tuple[Mesh, ...]
    uid: int = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "uid", next(_UIDS))

    @property
    def count(self) -> int:
        return len(self.names)

    @property
    def vertex_count(self) -> int:
        return self.positions.shape[1]

    @property
    def first(self) -> Mesh:
        return self.meshes[0]


def build_morph_states(states: Sequence[tuple[str, Mesh]]) -> MorphStates:
    """Stack (name, mesh) states; MorphTopologyError names a state that does not match the first."""
    if not states:
        raise ValueError("a morph sequence needs at least one state; got none")
    names = [name for name, _ in states]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"morph state names must be unique; {', '.join(map(repr, repeated))} repeated")
    first_name, first = states[0]
    for name, mesh in states[1:]:
        check_same_topology("morph state", name, mesh, f"the first state {first_name!r}", first)
    positions = np.stack([m.positions for _, m in states]).astype(np.float32)
    normals = np.stack([m.normals for _, m in states]).astype(np.float32)
    positions.setflags(write=False)
    normals.setflags(write=False)
    return MorphStates(tuple(names), positions, normals, tuple(m for _, m in states))


def blend_states(states: MorphStates, blend: StateBlend) -> tuple[np.ndarray, np.ndarray]:
    """Returns ((n, 3), (n, 3)) float32 ``(1 − s)·prev + s·next`` positions and renormalised normals."""
    s = np.float32(blend.s)
    one = np.float32(1.0) - s
    a, b = blend.prev, blend.next
    positions = one * states.positions[a] + s * states.positions[b]
    normals = one * states.normals[a] + s * states.normals[b]
    return positions, normalize_rows(normals)


def state_keys(object_id: str, times_s: Sequence[float], *, interp: str = "linear", easing: str = "auto",
               handle_type: str = "auto_clamped") -> Curve:
    """The ``morph_state`` curve placing state i at ``times_s[i]`` (keys (t_i, i) with ``interp``)."""
    keys = [Key(id=f"state{i}", time_s=float(t), value=float(i), interp=interp, easing=easing,
                handle_left_type=handle_type, handle_right_type=handle_type) for i, t in enumerate(times_s)]
    return Curve.from_keys(f"{object_id}/morph_state", keys)


__all__ = ["MorphStates", "StateBlend", "blend_states", "build_morph_states", "state_blend", "state_keys"]
