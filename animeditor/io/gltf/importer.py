"""glTF 2.0 import: a ``.glb``/``.gltf`` file as a project.

- Nodes of the default scene become objects (ids from ``extras.animeditor.id`` when the file came
  from animeditor, else from the node names), with their parents; a node's TRS (or matrix) is the
  object's rest location / rotation (quaternion mode) / scale;
- meshes are written beside the project as mesh assets, one single-mesh ``.glb`` per glTF mesh in
  ``<project stem>_meshes/`` (read back through :mod:`animeditor.io.media.meshes`); a primitive's
  material gives the object its colour, and a base-colour texture becomes an image asset there too;
- skins become armature objects with bones, their joints' animation bone channels, and skinned
  meshes get ``data["skin"]`` (:mod:`animeditor.io.gltf.skins`);
- cameras become ``"camera"`` objects (``data["camera"]``: fov_y_rad, near, far; an orthographic one
  ``projection: "orthographic"``, xmag, ymag, near, far);
- every animation becomes an action named as in the file (unnamed ones ``animation<i>``), all in
  ``document.actions``; each object's (armature's, for bone channels) active action is the first
  animation in the file that animates it (Blender's importer rule; an animeditor export's extras
  say which instead), so its channels for that object are the document's own and the others are
  stored in the actions; an action's frame range is its own keys' range, the document's covers the
  active ones (or the extras'); animeditor's "scene" animation (extras ``role``) is the scene's own.
  Channels (:mod:`animeditor.io.gltf.import_animation`):
  translation/scale as location/scale curves, rotations as quaternion tracks with the matching
  interpolation (CUBICSPLINE ones as component curves), colour animation through
  KHR_animation_pointer as colour curves. Frame rate and range come from the file's animeditor
  extras, else from the key times.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from animeditor.core.actions.action import Action
from animeditor.core.curves.curve import Curve
from animeditor.core.document import Asset, Document, unique_name
from animeditor.core.rotation.matrix import decompose_trs
from animeditor.core.rotation.track import RotationTrack
from animeditor.core.scene_object import SceneObject, with_data, with_property
from animeditor.core.target import target_object_id
from animeditor.io.gltf.read import GltfFormatError, read_gltf
from animeditor.io.gltf.channels import CUBICSPLINE, SamplerKeys, evaluate_keys
from animeditor.io.gltf.import_animation import (
    guess_fps, is_constant, ordinary_channels, read_sampler, rotation_track, scalar_curve, snap_times,
)
from animeditor.io.gltf.mesh_assets import gltf_mesh, gltf_mesh_skin, image_file, import_material, offset_shift, write_mesh_glb
from animeditor.io.gltf.scene import CAMERA_DEFAULTS
from animeditor.io.gltf.skins import SkinImport, skinned_node_transform

_ID_BAD = re.compile(r"[/\[\]]")
_COLOR_POINTER = re.compile(r"^/materials/(\d+)/pbrMetallicRoughness/baseColorFactor$")
_TEXTURE_POINTER = re.compile(r"^/materials/(\d+)/pbrMetallicRoughness/baseColorTexture/extensions/"
                              r"KHR_texture_transform/(offset|rotation|scale)$")
_PATHS = {"translation": ("location", 3), "scale": ("scale", 3)}
_BONE_PATHS = ("translation", "rotation", "scale")


@dataclass(frozen=True, slots=True)
class ImportReport:
    """What an import made: counts, the files written beside the project, and what was left out."""

    source: Path
    object_count: int
    curve_count: int
    rotation_track_count: int
    files_written: tuple[Path, ...]
    warnings: tuple[str, ...]
    notes: tuple[str, ...] = ()

    def lines(self) -> list[str]:
        out = [f"{self.source}: {self.object_count} objects, {self.curve_count} curves, "
               f"{self.rotation_track_count} rotation tracks, {len(self.files_written)} asset files written"]
        return out + ["warning: " + w for w in self.warnings] + ["note: " + n for n in self.notes]


def _object_ids(nodes: list[dict], order: list[int]) -> dict[int, str]:
    """A unique, valid object id per node."""
    out: dict[int, str] = {}
    taken: set[str] = set()
    for index in order:
        node = nodes[index]
        extras = node.get("extras", {})
        wanted = extras.get("animeditor", {}).get("id") if isinstance(extras, dict) else None
        if not isinstance(wanted, str) or not wanted or _ID_BAD.search(wanted):
            wanted = _ID_BAD.sub("_", str(node.get("name") or f"node{index}")) or f"node{index}"
        oid, i = wanted, 1
        while oid in taken:
            oid = f"{wanted}.{i:03d}"
            i += 1
        taken.add(oid)
        out[index] = oid
    return out


def _scene_nodes(gltf: dict) -> tuple[list[int], dict[int, int]]:
    """Nodes of the default scene (depth first from its roots) and each child's parent node."""
    nodes = gltf.get("nodes", [])
    scenes = gltf.get("scenes", [])
    roots = scenes[gltf.get("scene", 0)].get("nodes", []) if scenes else list(range(len(nodes)))
    parent: dict[int, int] = {}
    order: list[int] = []
    stack = list(reversed(roots))
    seen: set[int] = set()
    while stack:
        index = stack.pop()
        if index in seen or not 0 <= index < len(nodes):
            continue
        seen.add(index)
        order.append(index)
        for child in reversed(nodes[index].get("children", [])):
            if child not in seen:
                parent[child] = index
                stack.append(child)
    return order, parent


def _rest_trs(node: dict, where: str = "a node") -> tuple[tuple, tuple, tuple]:
    if "matrix" in node:
        m = np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T   # glTF stores column-major
        try:
            loc, q, scale = decompose_trs(m)
        except ValueError as exc:
            raise GltfFormatError(f"{where}/matrix: {exc}") from None
        return tuple(loc), tuple(q), tuple(scale)
    x, y, z, w = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    return tuple(node.get("translation", [0.0, 0.0, 0.0])), (w, x, y, z), tuple(node.get("scale", [1.0, 1.0, 1.0]))


class _Importer:
    def __init__(self, path: Path, project_path: Path | None) -> None:
        self.path = path
        self.gltf, self.buffers = read_gltf(path)
        self.project_path = project_path
        stem = project_path.stem if project_path is not None else path.stem
        self.asset_dir = (project_path.parent if project_path is not None else path.parent) / f"{stem}_meshes"
        self.warnings: list[str] = []
        self.notes: list[str] = []
        self.fold_constants = True   # constant channels become rest values (one animation only)
        self.written: list[Path] = []
        self.made: list[Path] = []  # files and folders that did not exist before this import
        # What the document will hold, gathered here and handed to Document.from_parts at the end.
        self.objects: dict[str, SceneObject] = {}
        self.curves: dict[str, Curve] = {}
        self.tracks: dict[str, RotationTrack] = {}
        self.assets: dict[str, Asset] = {}

    def _asset_path(self, name: str, suffix: str, taken: set[str]) -> Path:
        stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "asset"
        candidate, i = stem, 1
        while candidate in taken:
            candidate = f"{stem}_{i}"
            i += 1
        taken.add(candidate)
        return self.asset_dir / f"{candidate}{suffix}"

    def _relative(self, path: Path) -> str:
        if self.project_path is None:
            return str(path.resolve())
        return path.resolve().relative_to(self.project_path.parent.resolve()).as_posix()

    def run(self) -> Document:
        gltf = self.gltf
        extras = gltf.get("asset", {}).get("extras", {})
        info = extras.get("animeditor", {}) if isinstance(extras, dict) else {}
        order, parent = _scene_nodes(gltf)
        order = sorted(order)  # the file's node order (an animeditor export's object order)
        nodes = gltf.get("nodes", [])
        ids = _object_ids(nodes, order)
        animations = [(a, anim) for a, anim in enumerate(gltf.get("animations") or []) if isinstance(anim, dict)]
        # The frame rate from the first animation's keys (always active somewhere; the others' may be
        # on a finer grid: Fox's Walk would make it 120 fps)
        fps = float(info.get("fps") or guess_fps(self._all_times(animations[:1])))
        shift = float(info.get("time_shift_s", 0.0))
        self.fps, self.shift = fps, shift
        material_users: dict[int, list[str]] = {}
        mesh_assets: dict[int, tuple[str | None, list[int], tuple[str, ...]]] = {}
        self.taken: set[str] = set()
        self.skins = skins = SkinImport(gltf, self.buffers, order, parent, ids,
                                        lambda i: _rest_trs(nodes[i], f"/nodes/{i}"), self.warnings)
        restored: dict[str, str] = {}      # skinned mesh objects' parents from our export's extras
        for index in order:
            node, oid = nodes[index], ids[index]
            if index in skins.bone_of:   # a joint: a bone of its armature (the object comes with the first)
                arm = skins.bone_of[index]
                if arm.own_node is None and arm.armature_id not in self.objects:
                    self.objects[arm.armature_id] = skins.armature_object(arm)
                continue
            loc, q, scale = _rest_trs(node, f"/nodes/{index}")
            props: dict[str, tuple] = {"location": loc, "rotation_quaternion": q, "scale": scale}
            data: dict[str, Any] = {}
            names: dict[str, tuple[str, ...]] = {}
            kind = "empty"
            if "mesh" in node:
                kind = "mesh"
                if node["mesh"] not in mesh_assets:
                    mesh_assets[node["mesh"]] = self._mesh_asset(node["mesh"])
                asset_id, materials, targets = mesh_assets[node["mesh"]]
                if asset_id is not None and targets:
                    kind = "morph_mesh"
                    data["morph"] = {"base": {"asset": asset_id}, "normals": "blend",
                                     "targets": [{"name": n, "mesh": {"asset": asset_id, "morph_target": n},
                                                  "min": 0.0, "max": 1.0} for n in targets]}
                    names["morph_weight"] = targets
                    weights = node.get("weights", gltf["meshes"][node["mesh"]].get("weights", [0.0] * len(targets)))
                    props["morph_weight"] = tuple(float(w) for w in list(weights)[:len(targets)])
                elif asset_id is not None:
                    data["mesh"] = {"asset": asset_id}
                material = materials[0] if materials else -1
                if material >= 0:
                    material_users.setdefault(material, []).append(oid)
                    self._material(material, props, data, kind)
                if kind == "mesh" and len(set(materials)) > 1:
                    data["materials"] = self._primitive_materials(node["mesh"], materials)
            elif "camera" in node:
                kind = "camera"
                data["camera"] = self._camera(node["camera"], oid)
            object_parent = skins.object_parent(index, ids.get(parent.get(index)))
            if node.get("skin") is not None and kind in ("mesh", "morph_mesh"):
                skin = skins.skin_data(node["skin"], oid, gltf_mesh_skin(gltf, self.buffers, node["mesh"]))
                if skin is not None:
                    data["skin"] = skin
                stored = skinned_node_transform(node)   # our export: the object's own transform and parent
                if stored is not None:
                    (props["location"], props["rotation_quaternion"], props["scale"]), wanted = stored
                    if object_parent is None and wanted is not None:
                        restored[oid] = wanted
            self.objects[oid] = SceneObject(name=str(node.get("name") or oid), kind=kind,
                                            parent=object_parent,
                                            rotation_mode="quaternion",
                                            properties=props, component_names=names, data=data)
        self._restore_parents(restored)
        actions, active_times = self._actions(animations, ids, material_users)
        skins.finish(self.objects)
        frame_range = info.get("frame_range")
        if not (isinstance(frame_range, list) and len(frame_range) == 2):
            frame_range = self._frame_range(active_times)
        return Document.from_parts(fps=fps, frame_range=(int(frame_range[0]), int(frame_range[1])),
                                   objects=self.objects, curves=self.curves, rotation_tracks=self.tracks,
                                   assets=self.assets, actions=actions)

    def _restore_parents(self, restored: dict[str, str]) -> None:
        """Give skinned mesh objects the parents our export wrote in their extras (one that is not an
        object of this import, or would make a loop, is left out with a warning)."""
        for oid, wanted in restored.items():
            p: str | None = wanted
            seen = {oid}
            while p is not None and p in self.objects and p not in seen:
                seen.add(p)
                p = self.objects[p].parent
            if wanted not in self.objects or p is not None:
                self.warnings.append(f"{oid}: its parent {wanted!r} (from the file's extras) is not an object of "
                                     f"this import or would make a loop; imported without a parent")
                continue
            self.objects[oid] = replace(self.objects[oid], parent=wanted)

    def _frame_range(self, times: np.ndarray) -> list[int]:
        """Whole frames covering key times (as they are imported: shifted and snapped)."""
        # Key times within float32 rounding of a frame count as on it (Fox's last key, 82/24 s, is
        # stored as 82.0000019/24: the range ends at frame 82, not 83).
        fps = self.fps
        first = last = 0.0
        if times.size:
            first, last = (float(snap_times(np.array([t - self.shift]), fps)[0]) for t in (times.min(), times.max()))
        frame_range = [int(np.floor(first * fps + 1e-6)), int(np.ceil(last * fps - 1e-6))]
        frame_range[1] = max(frame_range[1], frame_range[0] + 1)
        return frame_range

    def _actions(self, animations: list[tuple[int, dict]], ids: dict[int, str],
                 material_users: dict[int, list[str]]) -> tuple[dict[str, Action], np.ndarray]:
        """Every animation as an action (see the module docstring); returns the actions and the key
        times of the animations active somewhere (for the document's frame range).

        With several animations a constant channel stays a curve (folding it into the rest value
        would change what the other animations play)."""
        self.fold_constants = len(animations) <= 1
        scene_c, scene_t = self.curves, self.tracks
        taken_channels: set[str] = set(scene_c) | set(scene_t)
        made: list[tuple[str | None, dict, dict, dict, np.ndarray]] = []   # (action id | None: scene's own, ...)
        action_ids: set[str] = set()
        names: set[str] = set()
        actions: dict[str, Action] = {}
        for a, anim in animations:
            self.curves, self.tracks = {}, {}
            self._animation([(a, anim)], ids, material_users)
            curves, tracks = {}, {}
            for got, out in ((self.curves, curves), (self.tracks, tracks)):
                for cid, channel in got.items():
                    nid = unique_name(cid, taken_channels)
                    taken_channels.add(nid)
                    out[nid] = channel
            extras = anim.get("extras", {})
            mine = extras.get("animeditor", {}) if isinstance(extras, dict) else {}
            mine = mine if isinstance(mine, dict) else {}
            times = self._all_times([(a, anim)])
            if mine.get("role") == "scene":
                made.append((None, curves, tracks, mine, times))
                continue
            name = anim.get("name") if isinstance(anim.get("name"), str) and anim.get("name").strip() else f"animation{a}"
            name = unique_name(name, names)
            names.add(name)
            wanted = mine.get("id") if isinstance(mine.get("id"), str) and mine.get("id") else name
            aid = unique_name(_ID_BAD.sub("_", wanted), action_ids)
            action_ids.add(aid)
            rng = mine.get("frame_range")
            if not (isinstance(rng, list) and len(rng) == 2 and all(isinstance(v, int) for v in rng) and rng[1] >= rng[0]):
                rng = self._frame_range(times)
            actions[aid] = Action(name, (int(rng[0]), int(rng[1])))
            made.append((aid, curves, tracks, mine, times))
        self.curves, self.tracks = scene_c, scene_t
        # Which action plays on which object: an animeditor export says so; else the first that animates it.
        listed = any(isinstance(m.get("active"), list) for _, _, _, m, _ in made)
        active: dict[str, str | None] = {}
        for aid, curves, tracks, mine, _ in made:
            if aid is None:
                continue
            owners = {target_object_id(c.target) for c in curves.values()} | \
                     {target_object_id(t.target) for t in tracks.values()}
            chosen = set(mine.get("active") or ()) & owners if listed else owners
            for oid in chosen:
                active.setdefault(oid, aid)
        active_times = []
        for aid, curves, tracks, _, times in made:
            live_c = {k: c for k, c in curves.items() if aid is None or active.get(target_object_id(c.target)) == aid}
            live_t = {k: t for k, t in tracks.items() if aid is None or active.get(target_object_id(t.target)) == aid}
            self.curves.update(live_c)
            self.tracks.update(live_t)
            if aid is None or aid in active.values():
                active_times.append(times)
            if aid is not None:
                actions[aid] = actions[aid].with_stored({k: c for k, c in curves.items() if k not in live_c},
                                                        {k: t for k, t in tracks.items() if k not in live_t})
        for oid, aid in active.items():
            if oid in self.objects:
                self.objects[oid] = with_data(self.objects[oid], animation={"action": aid})
        if len(actions) > 1:
            said = []
            for aid, action in actions.items():
                on = sorted(oid for oid, a in active.items() if a == aid)
                said.append(f"{action.name!r} (playing on {', '.join(on)})" if on else f"{action.name!r} (ready to assign)")
            self.notes.append(f"the file has {len(actions)} animations, imported as actions: {'; '.join(said)}")
        return actions, (np.concatenate(active_times) if active_times else np.zeros(0))

    def _all_times(self, animations: list[tuple[int, dict]]) -> np.ndarray:
        from animeditor.io.gltf.read import read_accessor

        parts = [read_accessor(self.gltf, self.buffers, s["input"])[:, 0]
                 for _, animation in animations for s in animation.get("samplers", [])]
        return np.concatenate(parts) if parts else np.zeros(0)

    def _write(self, path: Path, write) -> None:
        """Write one asset file, remembering what this import made so a failed import can take it back."""
        for folder in reversed(path.parents):
            if not folder.exists():
                folder.mkdir()
                self.made.append(folder)
        existed = path.exists()
        write()
        self.written.append(path)
        if not existed:
            self.made.append(path)

    def discard(self) -> None:
        """Remove the files and folders this import made (a failed import leaves nothing behind)."""
        for made in reversed(self.made):
            try:
                made.rmdir() if made.is_dir() else made.unlink()
            except OSError:
                pass
        self.made.clear()

    def _mesh_asset(self, mesh_index: int) -> tuple[str | None, list[int], tuple[str, ...]]:
        if not hasattr(self, "face_counts"):
            self.face_counts: dict[int, list[int]] = {}
        mesh, materials, warnings, targets = gltf_mesh(self.gltf, self.buffers, mesh_index,
                                                       self.face_counts.setdefault(mesh_index, []))
        self.warnings += warnings
        if mesh is None:
            return None, materials, ()
        path = self._asset_path(mesh.name or f"mesh{mesh_index}", ".glb", self.taken)
        self._write(path, lambda: write_mesh_glb(mesh, path, targets))
        asset_id = unique_name(path.stem, self.assets)
        self.assets[asset_id] = Asset("mesh", self._relative(path))
        if len(set(materials)) > 1 and targets:
            self.warnings.append(f"mesh {mesh.name!r} has primitives with {len(set(materials))} materials; "
                                 f"a morph object takes the first one's colour")
        return asset_id, materials, tuple(name for name, _ in targets)

    def _material(self, index: int, props: dict, data: dict, kind: str) -> None:
        got = import_material(self.gltf, self.buffers, index, self.path.parent, self.warnings)
        props["color"] = got.color
        if got.image is None:
            return
        if got.image_key not in self.assets:
            name, encoded, settings = got.image
            encoded, suffix = image_file(self.gltf, got.image_index, encoded)   # only decoded images are written
            path = self._asset_path(name, suffix, self.taken)
            self._write(path, lambda: path.write_bytes(encoded))
            self.assets[got.image_key] = Asset("image", self._relative(path), settings or None)
        if kind not in ("mesh",):
            self.warnings.append(f"a {kind} cannot show a texture in the editor; its texture is left out")
            return
        data["texture"] = {"asset": got.image_key, **got.texture}
        props.update(got.uv)

    def _primitive_materials(self, mesh_index: int, materials: list[int]) -> list[dict]:
        """``data["materials"]``: each primitive's face count; the first primitive's material (and any
        primitive sharing it) is the object's own, the others have their colour and texture."""
        entries: list[dict] = []
        for material, faces in zip(materials, self.face_counts[mesh_index]):
            if material == materials[0]:
                entries.append({"faces": faces})
                continue
            props: dict = {"color": (1.0, 1.0, 1.0, 1.0)}   # glTF's default material is white
            own: dict = {}
            if material >= 0:
                self._material(material, props, own, "mesh")
                if any(props.get(k) not in (None, v) for k, v in
                       (("uv_offset", (0.0, 0.0)), ("uv_scale", (1.0, 1.0)), ("uv_rotation", (0.0,)))):
                    self.warnings.append(f"mesh {mesh_index} material {material}: its texture transform is "
                                         f"left out (a primitive's texture is seen through the object's)")
            entry: dict = {"faces": faces, "color": [float(c) for c in props["color"]]}
            if "texture" in own:
                entry["texture"] = own["texture"]
            entries.append(entry)
        return entries

    def _camera(self, index: int, oid: str) -> dict:
        camera = self.gltf.get("cameras", [])[index]
        if camera.get("type") == "orthographic" and isinstance(camera.get("orthographic"), dict):
            o = camera["orthographic"]   # glTF's xmag/ymag may be negative (a mirrored view): kept by size
            return {"projection": "orthographic", "xmag": abs(float(o["xmag"])), "ymag": abs(float(o["ymag"])),
                    "near": float(o["znear"]), "far": float(o["zfar"])}
        if camera.get("type") != "perspective":
            self.warnings.append(f"camera {oid!r} is {camera.get('type')!r}; imported as a perspective camera")
            return {k: CAMERA_DEFAULTS[k] for k in ("fov_y_rad", "near", "far")}
        p = camera["perspective"]
        return {"fov_y_rad": float(p["yfov"]), "near": float(p["znear"]),
                "far": float(p.get("zfar", CAMERA_DEFAULTS["far"]))}

    def _animation(self, animations: list[tuple[int, dict]], ids: dict[int, str],
                   material_users: dict[int, list[str]]) -> None:
        texture_channels: dict[str, dict] = {}
        # KHR_animation_pointer channels addressing node TRS or weights come as ordinary channels.
        for a, animation, c, channel in ordinary_channels(self.gltf, animations, ids):
            where = f"/animations/{a}/channels/{c}"
            target = channel.get("target", {})
            path = target.get("path")
            sampler = animation["samplers"][channel["sampler"]]
            if path == "pointer":
                pointer = target.get("extensions", {}).get("KHR_animation_pointer", {}).get("pointer", "")
                match = _COLOR_POINTER.match(pointer) or _TEXTURE_POINTER.match(pointer)
                users = material_users.get(int(match.group(1)), []) if match else []
                untextured = match is not None and match.re is _TEXTURE_POINTER and len(users) == 1 \
                    and "texture" not in self.objects[users[0]].data
                if len(users) != 1 or untextured:
                    self.warnings.append(f"{where}: animation of {pointer!r} is not imported")
                    continue
                per_key = 4 if match.re is _COLOR_POINTER else {"offset": 2, "rotation": 1, "scale": 2}[match.group(2)]
                keys = read_sampler(self.gltf, self.buffers, sampler, False, where, per_key)
                if match.re is _COLOR_POINTER:
                    self._vector(users[0], "color", 4, keys)
                else:
                    texture_channels.setdefault(users[0], {})[match.group(2)] = keys
                continue
            if target.get("node") in self.skins.bone_of and path in _BONE_PATHS:
                keys = read_sampler(self.gltf, self.buffers, sampler, path == "rotation", where,
                                    3 if path in _PATHS else None)
                self.skins.add_channel(target["node"], path, keys, self._times(keys), self.curves, self.tracks,
                                       fold_constants=self.fold_constants)
                continue
            oid = ids.get(target.get("node"))
            if oid is None or target.get("node") in self.skins.bone_of:
                self.warnings.append(f"{where}: targets a node outside the scene; left out")
                continue
            morph = path == "weights" and self.objects[oid].kind == "morph_mesh"
            per_key = (_PATHS[path][1] if path in _PATHS else
                       len(self.objects[oid].component_names.get("morph_weight", ())) if morph else None)
            keys = read_sampler(self.gltf, self.buffers, sampler, path == "rotation", where, per_key)
            if path in _PATHS:
                self._vector(oid, *_PATHS[path], keys)
            elif path == "rotation":
                self._rotation(oid, keys)
            elif path == "weights" and self.objects[oid].kind == "morph_mesh":
                self._weights(oid, keys)
            else:
                self.warnings.append(f"{where}: {path!r} animation is not imported")
        for oid, channels in texture_channels.items():
            self._texture_transform(oid, channels)

    def _weights(self, oid: str, keys) -> None:
        obj = self.objects[oid]
        names = obj.component_names.get("morph_weight", ())
        self._vector(oid, "morph_weight", len(names), keys)
        # The editor clamps weights to each target's range: make it wide enough for every key.
        low = np.minimum(0.0, keys.values.min(axis=0))
        high = np.maximum(1.0, keys.values.max(axis=0))
        morph = dict(obj.data["morph"])
        morph["targets"] = [{**t, "min": float(max(-10.0, low[i])), "max": float(min(10.0, high[i]))}
                            for i, t in enumerate(morph["targets"])]
        self.objects[oid] = with_data(self.objects[oid], morph=morph)

    def _texture_transform(self, oid: str, channels: dict) -> None:
        """KHR_texture_transform channels as uv curves; the offset maps exactly (affinely) while
        rotation and scale hold still, else it is sampled from all three."""
        obj = self.objects[oid]
        if "rotation" in channels:
            self._vector(oid, "uv_rotation", 1, channels["rotation"])
        if "scale" in channels:
            self._vector(oid, "uv_scale", 2, channels["scale"])
        offset = channels.get("offset")
        if offset is None:
            return
        if "rotation" not in channels and "scale" not in channels:
            k = offset_shift(obj.value("uv_rotation")[0], obj.value("uv_scale"))
            flip = np.array([1.0, -1.0])
            mapped = SamplerKeys(offset.interpolation, offset.times, offset.values * flip + k,
                                 None if offset.in_tangents is None else offset.in_tangents * flip,
                                 None if offset.out_tangents is None else offset.out_tangents * flip)
            self._vector(oid, "uv_offset", 2, mapped)
            return
        times = np.unique(np.concatenate([c.times for c in channels.values()]))
        fine = np.unique(np.concatenate([times, np.linspace(times[0], times[-1], 8 * times.size + 1)]))

        def at(name, default):
            return evaluate_keys(channels[name], fine) if name in channels else np.tile(default, (fine.size, 1))

        rotation = at("rotation", obj.value("uv_rotation"))[:, 0]
        scale = at("scale", obj.value("uv_scale"))
        values = evaluate_keys(offset, fine) * np.array([1.0, -1.0])
        values += np.array([offset_shift(r, sc) for r, sc in zip(rotation, scale)])
        self._vector(oid, "uv_offset", 2, SamplerKeys("LINEAR", fine, values))
        self.warnings.append(f"{oid}: its texture offset animates together with rotation or scale; sampled "
                             f"at {fine.size} times")

    def _times(self, keys) -> np.ndarray:
        return snap_times(keys.times - self.shift, self.fps)

    def _vector(self, oid: str, prop: str, size: int, keys) -> None:
        times = self._times(keys)
        obj = self.objects[oid]
        rest = list(obj.value(prop))
        names = obj.component_names.get(prop, ())
        for i in range(min(size, keys.values.shape[1])):
            if self.fold_constants and is_constant(keys, i):
                rest[i] = float(keys.values[0, i])
                continue
            component = names[i] if i < len(names) else i
            target = f"{oid}/{prop}[{component}]"
            self.curves[unique_name(f"{oid}_{prop}_{component}", self.curves)] = scalar_curve(target, keys, i, times)
        self.objects[oid] = with_property(obj, prop, rest)

    def _rotation(self, oid: str, keys) -> None:
        times = self._times(keys)
        target = f"{oid}/rotation_quaternion"
        if keys.interpolation == CUBICSPLINE:
            self._vector(oid, "rotation_quaternion", 4, keys)
            return
        self.tracks[unique_name(f"{oid}_rotation", self.tracks)] = rotation_track(target, keys, times)


def import_gltf(path: str | Path, project_path: str | Path | None = None) -> tuple[Document, ImportReport]:
    """Read ``path`` into a new Document whose mesh and image assets are written beside
    ``project_path`` (the project it will be saved as; None: beside the glTF file, absolute paths).

    Raises GltfFormatError for a file that is not usable glTF 2.0; then the files it had written are
    removed again (all or nothing).
    """
    _, doc, report = _import(path, project_path)
    return doc, report


def _import(path: str | Path, project_path: str | Path | None) -> tuple[_Importer, Document, ImportReport]:
    path = Path(path)
    importer = _Importer(path, Path(project_path).resolve() if project_path is not None else None)
    try:
        doc = importer.run()
    except BaseException:
        importer.discard()  # the mesh and image files written before the error go too
        raise
    # Asset paths are relative to the project it is meant to become; say where that is.
    doc.path = importer.project_path
    report = ImportReport(path, len(doc.objects), len(doc.curves), len(doc.rotation_tracks), tuple(importer.written),
                          tuple(importer.warnings), tuple(importer.notes))
    return importer, doc, report


def import_gltf_project(path: str | Path, project_path: str | Path) -> ImportReport:
    """Import ``path`` and save it as the project ``project_path`` (assets beside it); all or nothing."""
    from animeditor.io.project.save import save_project

    importer, doc, report = _import(path, project_path)
    try:
        save_project(doc, project_path)
    except BaseException:
        importer.discard()
        raise
    return report


__all__ = ["ImportReport", "import_gltf", "import_gltf_project"]
