"""The strip layer of evaluation: every object's strips blended into its values before the
document's own (live) curves are written on top.

Built once per document revision (:func:`build_strip_layers`, from the evaluator's flat layout):
for each object with strips, each strip's channels for that object (its action's, see
``core.actions.action.action_channels``) packed for sampling at one time, the flat slots they
drive, grouped into *units*: a number (a location component, a scale, a morph weight ...), or a
rotation (an Euler triple in its owner's rotation mode, or a quaternion), because rotations blend
as quaternions. Per frame (:func:`apply_strip_layers`) each strip is sampled at its own action
time and mixed in by its weight (``strip_influence[<name>]`` × its blend ramp) through
``core.actions.mixer``; the results replace the units' rest values.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from animeditor.core.actions.action import action_channels
from animeditor.core.actions.mixer import Accumulator
from animeditor.core.actions.strips import Strip, StripTiming, strip_timing, strips_of
from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.euler import quat_from_euler, quat_to_euler
from animeditor.core.rotation.packed_tracks import PackedTracks
from animeditor.core.target import parse_target


@dataclass
class _StripPlan:
    strip: Strip
    timing: StripTiming
    influence_slot: int
    curves: object            # PackedCurves of the strip's channels for the object
    curve_slots: np.ndarray
    tracks: PackedTracks
    track_slots: np.ndarray   # (m, 4)
    scalar_units: np.ndarray  # indices into the layer's scalar units
    quat_units: np.ndarray    # indices into the layer's rotation units
    ref_scalars: np.ndarray | None = None   # additive strips: the values at the action's first frame
    ref_quats: np.ndarray | None = None


class StripLayer:
    """One object's strips, ready to blend."""

    def __init__(self, object_id: str) -> None:
        self.object_id = object_id
        self.plans: list[_StripPlan] = []
        self.scalar_slots: list[int] = []
        self.rot_units: list[tuple[str, np.ndarray]] = []   # (mode, slots: 3 Euler or 4 quaternion)
        self._scalar_index: dict[int, int] = {}
        self._rot_index: dict[tuple[int, ...], int] = {}

    def scalar_unit(self, slot: int) -> int:
        i = self._scalar_index.get(slot)
        if i is None:
            i = self._scalar_index[slot] = len(self.scalar_slots)
            self.scalar_slots.append(slot)
        return i

    def rot_unit(self, mode: str, slots: np.ndarray) -> int:
        key = tuple(int(s) for s in slots)
        i = self._rot_index.get(key)
        if i is None:
            i = self._rot_index[key] = len(self.rot_units)
            self.rot_units.append((mode, np.asarray(slots, np.intp)))
        return i

    def finish(self) -> None:
        """Index arrays for the per-frame work (after every unit is known)."""
        self.scalar_array = np.asarray(self.scalar_slots, np.intp)
        groups: dict[str, list[int]] = {}
        for u, (mode, _) in enumerate(self.rot_units):
            groups.setdefault(mode, []).append(u)
        self.mode_groups = [(mode, np.asarray(units, np.intp),
                             np.array([self.rot_units[u][1] for u in units], np.intp))
                            for mode, units in groups.items()]

    def all_quats(self, flat: np.ndarray) -> np.ndarray:
        """Every rotation unit's value in ``flat`` as a unit quaternion, (units, 4)."""
        out = np.empty((len(self.rot_units), 4))
        for mode, units, slots in self.mode_groups:
            out[units] = (quat.normalize_or_identity(flat[slots]) if mode == "quaternion"
                          else quat_from_euler(flat[slots], mode))
        return out

    def unit_values(self, flat: np.ndarray, scalar_idx: np.ndarray, quat_idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The given units' values in ``flat`` (rotations as unit quaternions)."""
        scalars = flat[self.scalar_array[scalar_idx]] if scalar_idx.size else np.zeros(0)
        quats = self.all_quats(flat)[quat_idx] if quat_idx.size else np.zeros((0, 4))
        return scalars, quats

    def write(self, flat: np.ndarray, scalars: np.ndarray, quats: np.ndarray, touched_s: np.ndarray,
              touched_q: np.ndarray) -> None:
        """Write blended units back (rotations in their owner's mode)."""
        if touched_s.any():
            flat[self.scalar_array[touched_s]] = scalars[touched_s]
        for mode, units, slots in self.mode_groups:
            sel = touched_q[units]
            if not sel.any():
                continue
            q = quats[units[sel]]
            flat[slots[sel]] = q if mode == "quaternion" else quat_to_euler(q, mode)


def build_strip_layers(document, slots_of: Callable[[str], dict | None], flat_index: Callable[[str], int],
                       rotation_mode_of: Callable[[str], str | None], rest: np.ndarray) -> list[StripLayer]:
    """The strip layers of every object with strips (objects whose strips do not parse have none;
    the loader reports them)."""
    from animeditor.core.curves.packed_curves import PackedCurves

    layers = []
    for oid, obj in document.objects.items():
        try:
            strips = strips_of(obj)
        except (ValueError, KeyError, TypeError):
            continue
        if not strips:
            continue
        layer = StripLayer(oid)
        influence = slots_of(oid).get("strip_influence") if slots_of(oid) else None
        names = obj.component_names.get("strip_influence", ())
        for strip in strips:
            action = document.actions.get(strip.action)
            if action is None:
                continue
            curves, tracks = action_channels(document, strip.action)
            mine_c = [c for c in curves.values() if parse_target(c.target).object_id == oid and len(c)]
            mine_t = [t for t in tracks.values() if parse_target(t.target).object_id == oid and len(t)]
            c_slots = np.array([flat_index(c.target) for c in mine_c], np.intp)
            keep = c_slots >= 0
            mine_c = [c for c, k in zip(mine_c, keep) if k]
            c_slots = c_slots[keep]
            t_slots = []
            kept_t = []
            for t in mine_t:
                owner_slots = slots_of(parse_target(t.target).owner)
                if owner_slots and "rotation_quaternion" in owner_slots:
                    s = owner_slots["rotation_quaternion"]
                    t_slots.append(np.arange(s.start, s.stop))
                    kept_t.append(t)
            t_slots = np.array(t_slots, np.intp).reshape(len(kept_t), 4)
            scalar_units, rot_units = set(), set()
            for c, slot in zip(mine_c, c_slots):
                target = parse_target(c.target)
                owner_slots = slots_of(target.owner)
                if target.property in ("rotation_euler", "rotation_quaternion"):
                    mode = rotation_mode_of(target.owner) or "xyz"
                    if target.property == "rotation_euler" and mode != "quaternion":
                        s = owner_slots["rotation_euler"]
                        rot_units.add(layer.rot_unit(mode, np.arange(s.start, s.stop)))
                        continue
                    if target.property == "rotation_quaternion":
                        s = owner_slots["rotation_quaternion"]
                        rot_units.add(layer.rot_unit("quaternion", np.arange(s.start, s.stop)))
                        continue
                scalar_units.add(layer.scalar_unit(int(slot)))
            for s in t_slots:
                rot_units.add(layer.rot_unit("quaternion", s))
            slot_index = -1
            if influence is not None and strip.name in names:
                slot_index = influence.start + names.index(strip.name)
            plan = _StripPlan(strip, strip_timing(strip, action.frame_range, document.fps), slot_index,
                              PackedCurves(mine_c, fps=document.fps) if mine_c else None, c_slots,
                              PackedTracks(kept_t), t_slots, np.array(sorted(scalar_units), np.intp),
                              np.array(sorted(rot_units), np.intp))
            layer.plans.append(plan)
        layer.finish()
        for plan in layer.plans:
            if plan.strip.mode == "add":
                local = _sample(plan, rest, plan.timing.action_start_s)
                plan.ref_scalars, plan.ref_quats = layer.unit_values(local, plan.scalar_units, plan.quat_units)
        if layer.plans:
            layer.finish()
            layers.append(layer)
    return layers


def _sample(plan: _StripPlan, rest: np.ndarray, action_time: float) -> np.ndarray:
    local = rest.copy()
    if plan.curves is not None:
        local[plan.curve_slots] = plan.curves.sample_at(action_time)
    if len(plan.tracks):
        local[plan.track_slots] = plan.tracks.sample_at(action_time)
    return local


def apply_strip_layers(layers: list[StripLayer], flat: np.ndarray, influences: np.ndarray, time_s: float) -> None:
    """Blend every layer's strips at ``time_s`` into ``flat`` (rest values in, blended values out);
    ``influences`` is the flat array with the live curves written (where strip influences are read)."""
    for layer in layers:
        rest = flat.copy()
        n_s, n_q = len(layer.scalar_slots), len(layer.rot_units)
        acc = Accumulator(n_s, n_q)
        for plan in layer.plans:
            weight = plan.timing.ramp(time_s)
            if plan.influence_slot >= 0:
                weight *= min(max(float(influences[plan.influence_slot]), 0.0), 1.0)
            if weight <= 0.0:
                continue
            local = _sample(plan, rest, plan.timing.action_time(time_s))
            scalars, quats = layer.unit_values(local, plan.scalar_units, plan.quat_units)
            if plan.strip.mode == "add":
                deltas_q = quat.multiply(quat.conjugate(plan.ref_quats), quats) if quats.size else quats
                acc.accumulate_additive(plan.scalar_units, scalars - plan.ref_scalars, plan.quat_units, deltas_q, weight)
            else:
                acc.accumulate(plan.scalar_units, scalars, plan.quat_units, quats, weight)
        out_s, out_q = acc.result(rest[layer.scalar_array], layer.all_quats(rest))
        layer.write(flat, out_s, out_q, acc.touched_scalar, acc.touched_quat)
