"""glTF animation samplers as the editor's curves and rotation tracks, exactly.

- STEP keys become ``constant`` keys, LINEAR keys ``linear`` keys (rotations: a quaternion track
  with ``slerp`` keys), CUBICSPLINE keys ``bezier`` keys with free handles a third of the way to
  each neighbouring key in time, the tangent times that third in value (tangent × interval / 3):
  the Bezier segment is then exactly glTF's cubic Hermite;
- a CUBICSPLINE rotation becomes ``rotation_quaternion`` component curves, since glTF defines it
  as the cubic of the components, normalised, which is how the editor evaluates such curves;
- key times are float32 in glTF: times within float32 rounding of a frame are snapped to it, so a
  key made on frame 10 is on frame 10 again;
- ``KHR_animation_pointer`` channels that point at what an ordinary channel animates
  (``/nodes/N/translation|rotation|scale|weights``, and ``/meshes/N/weights``: the weights of every
  node using mesh N) are read as those ordinary channels (:func:`ordinary_channels`).
"""

from __future__ import annotations

import re
from collections.abc import Iterator

import numpy as np

from animeditor.core.curves.curve import Curve
from animeditor.core import vocabulary as V
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
from animeditor.io.gltf.read import GltfFormatError, read_accessor
from animeditor.io.gltf.channels import CUBICSPLINE, LINEAR, STEP, SamplerKeys

_NODE_POINTER = re.compile(r"^/nodes/(\d+)/(translation|rotation|scale|weights)$")
_MESH_WEIGHTS_POINTER = re.compile(r"^/meshes/(\d+)/weights$")

COMMON_FPS = (24.0, 25.0, 30.0, 48.0, 50.0, 60.0, 120.0, 23.976, 29.97, 59.94)


def read_sampler(gltf: dict, buffers: list[bytes], sampler: dict, rotation: bool, where: str,
                 values_per_key: int | None = None) -> SamplerKeys:
    """A glTF sampler's keys (rotations in (w, x, y, z)); ``values_per_key``: how many values each key
    must have (a rotation's 4 whatever is asked). GltfFormatError saying what is wrong."""
    interpolation = sampler.get("interpolation", LINEAR)
    if interpolation not in (STEP, LINEAR, CUBICSPLINE):
        raise GltfFormatError(f"{where}: interpolation {interpolation!r} is not STEP, LINEAR or CUBICSPLINE")
    times = read_accessor(gltf, buffers, sampler["input"])[:, 0]
    values = read_accessor(gltf, buffers, sampler["output"])
    k = times.shape[0]
    if k == 0:
        raise GltfFormatError(f"{where}: the sampler has no keys")
    if not np.all(np.diff(times) > 0):
        raise GltfFormatError(f"{where}: key times must be strictly increasing")
    per_key = 3 if interpolation == CUBICSPLINE else 1
    if values.shape[0] == 0 or values.shape[0] % (k * per_key):
        raise GltfFormatError(f"{where}: {values.shape[0]} output values for {k} {interpolation} keys")
    width = values.shape[0] // (k * per_key)
    if width > 1:  # weights: one row per key with all targets (glTF lays them out flat)
        values = values.reshape(-1, width * values.shape[1])
    wanted = 4 if rotation else values_per_key
    if wanted is not None and values.shape[1] != wanted:
        raise GltfFormatError(f"{where}: expected {wanted} values per key; found {values.shape[1]}")
    order = [3, 0, 1, 2] if rotation else slice(None)
    if interpolation == CUBICSPLINE:
        v = values.reshape(k, 3, -1)
        return SamplerKeys(interpolation, times, v[:, 1][:, order], v[:, 0][:, order], v[:, 2][:, order], rotation)
    return SamplerKeys(interpolation, times, values[:, order], rotation=rotation)


def _frame_tolerance(times: np.ndarray) -> np.ndarray:
    """A few float32 ulps at each time: how far a float32-stored time can be from the time meant."""
    return 4.0 * np.spacing(np.maximum(np.abs(times), 1e-3).astype(np.float32)).astype(np.float64)


def snap_times(times: np.ndarray, fps: float) -> np.ndarray:
    """Times within float32 rounding of a frame moved onto it (unchanged if that broke their order)."""
    on_frame = np.round(times * fps) / fps
    out = np.where(np.abs(times - on_frame) <= _frame_tolerance(times), on_frame, times)
    if out.shape[0] > 1 and not np.all(np.diff(out) > 0):
        return times
    return out


def guess_fps(times: np.ndarray) -> float:
    """The common frame rate that puts the most key times on frames (24 when none does better)."""
    times = np.unique(times)
    if times.size == 0:
        return 24.0
    best, best_hits = 24.0, -1
    for fps in COMMON_FPS:
        hits = int(np.sum(np.abs(times - np.round(times * fps) / fps) <= _frame_tolerance(times)))
        if hits > best_hits:
            best, best_hits = fps, hits
    return best


def _key_ids(n: int) -> tuple[str, ...]:
    return tuple(f"k{i}" for i in range(n))


def scalar_curve(target: str, keys: SamplerKeys, column: int, times: np.ndarray) -> Curve:
    """One component of a sampler as an F-curve (``times``: the snapped key times)."""
    n = times.shape[0]
    values = keys.values[:, column]
    if keys.interpolation == STEP or n == 1:
        interp = np.full(n, V.CONSTANT if keys.interpolation == STEP else V.LINEAR, dtype=np.int8)
        return Curve.from_arrays(target, key_ids=_key_ids(n), times=times, values=values, interp=interp,
                                 handle_left_type=np.full(n, V.H_VECTOR, np.int8),
                                 handle_right_type=np.full(n, V.H_VECTOR, np.int8))
    if keys.interpolation == LINEAR:
        interp = np.full(n, V.LINEAR, dtype=np.int8)
        return Curve.from_arrays(target, key_ids=_key_ids(n), times=times, values=values, interp=interp,
                                 handle_left_type=np.full(n, V.H_VECTOR, np.int8),
                                 handle_right_type=np.full(n, V.H_VECTOR, np.int8))
    # CUBICSPLINE: tangents (value per second) × a third of the interval on each side.
    third = np.diff(times) / 3.0
    left_third = np.concatenate([third[:1], third])
    right_third = np.concatenate([third, third[-1:]])
    hl = np.stack([times - left_third, values - keys.in_tangents[:, column] * left_third], axis=1)
    hr = np.stack([times + right_third, values + keys.out_tangents[:, column] * right_third], axis=1)
    free = np.full(n, V.H_FREE, dtype=np.int8)
    return Curve.from_arrays(target, key_ids=_key_ids(n), times=times, values=values, handle_left=hl,
                             handle_right=hr, handle_left_type=free, handle_right_type=free,
                             interp=np.full(n, V.BEZIER, dtype=np.int8))


def rotation_track(target: str, keys: SamplerKeys, times: np.ndarray) -> RotationTrack:
    """A STEP or LINEAR rotation sampler as a quaternion track (constant / slerp keys)."""
    code = ROTATION_INTERP_CODE["constant" if keys.interpolation == STEP else "slerp"]
    n = times.shape[0]
    return RotationTrack.from_arrays(target, _key_ids(n), times, keys.values, np.full(n, code, dtype=np.int8),
                                     shortest_arc=True)


def is_constant(keys: SamplerKeys, column: int) -> bool:
    """True when a component never changes (its values equal and, for CUBICSPLINE, its tangents zero)."""
    v = keys.values[:, column]
    if np.any(v != v[0]):
        return False
    if keys.interpolation == CUBICSPLINE:
        return bool(np.all(keys.in_tangents[:, column] == 0.0) and np.all(keys.out_tangents[:, column] == 0.0))
    return True


def pointer_targets(gltf: dict, pointer: object, scene_nodes=None) -> list[tuple[int, str]]:
    """The ordinary (node, path) targets a KHR_animation_pointer ``pointer`` means: one for
    ``/nodes/N/translation|rotation|scale|weights``, one per node using mesh N (of ``scene_nodes``,
    default every node) for ``/meshes/N/weights``; [] for anything else."""
    if not isinstance(pointer, str):
        return []
    nodes = gltf.get("nodes", [])
    match = _NODE_POINTER.match(pointer)
    if match:
        node = int(match.group(1))
        return [(node, match.group(2))] if node < len(nodes) else []
    match = _MESH_WEIGHTS_POINTER.match(pointer)
    if match:
        mesh = int(match.group(1))
        wanted = range(len(nodes)) if scene_nodes is None else sorted(scene_nodes)
        return [(n, "weights") for n in wanted if 0 <= n < len(nodes) and nodes[n].get("mesh") == mesh]
    return []


def ordinary_channels(gltf: dict, animations: list[tuple[int, dict]], scene_nodes=None
                      ) -> Iterator[tuple[int, dict, int, dict]]:
    """(animation index, animation, channel index, channel) of every channel, KHR_animation_pointer
    channels that mean an ordinary channel given as that channel (``target: {node, path}``; a mesh
    weights pointer as one channel per node using the mesh), the others as they are."""
    for a, animation in animations:
        for c, channel in enumerate(animation.get("channels", [])):
            target = channel.get("target", {}) if isinstance(channel, dict) else {}
            if isinstance(target, dict) and target.get("path") == "pointer":
                ext = target.get("extensions", {}).get("KHR_animation_pointer", {})
                found = pointer_targets(gltf, ext.get("pointer") if isinstance(ext, dict) else None, scene_nodes)
                if found:
                    for node, path in found:
                        yield a, animation, c, {**channel, "target": {"node": node, "path": path}}
                    continue
            yield a, animation, c, channel


__all__ = ["guess_fps", "ordinary_channels", "pointer_targets", "is_constant", "read_sampler", "rotation_track", "scalar_curve", "snap_times"]
