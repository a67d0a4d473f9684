"""three.js plays every exported example as the editor does.

three.js's GLTFLoader parses the .glb in node (no WebGL) and an AnimationMixer plays its clip; the
local transforms and world matrices it computes for every node at 64 times spread over the clip
(between frames, where sampled channels are interpolated) must match ``animeditor sample
--objects`` of the source project to 1e-4. glTF has no Euler angles, so rotations are compared as
quaternions up to sign. Morph weights (three.js's morphTargetInfluences) must match the weights the
editor applies to the sampled ``morph_weight`` / ``morph_state`` channels.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from animeditor.io.project.load import load_project
from tests.interop.conftest import HERE, PROJECTS, node_or_skip

TOL = 1e-4
SAMPLES = 64


def _times(project) -> np.ndarray:
    t0, t1 = load_project(project).time_range_s()
    return t0 + (t1 - t0) * (np.arange(SAMPLES) + 0.4321) / SAMPLES


def _sample(project, times) -> dict:
    text = ",".join(repr(float(t)) for t in times)
    result = subprocess.run([sys.executable, "-m", "animeditor", "sample", str(project), "--times", text, "--objects"],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def _three(node: str, glb, times) -> dict:
    text = ",".join(repr(float(t)) for t in times)
    result = subprocess.run([node, str(HERE / "three_sample.mjs"), str(glb), text], capture_output=True, text=True,
                            timeout=300, cwd=HERE)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


@pytest.mark.parametrize("name", [p.stem for p in PROJECTS])
def test_threejs_plays_the_export_like_the_editor(name, exported):
    node = node_or_skip()
    project, glb = exported[name]
    times = _times(project)
    sampled = _sample(project, times)
    ours = sampled["objects"]
    three = _three(node, glb, times)
    assert three["clips"], "the export has no animation clip"
    assert set(three["objects"]) == set(ours)
    doc = load_project(project)
    skinned = {oid for oid, obj in doc.objects.items() if "skin" in obj.data}
    for oid, want in ours.items():
        got = three["objects"][oid]
        if oid in skinned:
            # glTF ignores a skinned mesh node's transform, so the export puts it at identity (the
            # object's own transform travels in its extras); its vertices are compared below
            world_three = np.array(got["matrixWorld"]).reshape(-1, 4, 4)
            np.testing.assert_allclose(world_three, np.broadcast_to(np.eye(4), world_three.shape), atol=1e-12)
            continue
        np.testing.assert_allclose(got["position"], want["location"], atol=TOL, err_msg=f"{oid} location")
        np.testing.assert_allclose(got["scale"], want["scale"], atol=TOL, err_msg=f"{oid} scale")
        q_three = np.array(got["quaternion"])[:, [3, 0, 1, 2]]          # (x, y, z, w) -> (w, x, y, z)
        q_ours = np.array(want["rotation_quaternion"])
        sign = np.where(np.sum(q_three * q_ours, axis=1) < 0.0, -1.0, 1.0)[:, None]
        np.testing.assert_allclose(q_three * sign, q_ours, atol=TOL, err_msg=f"{oid} rotation")
        world_three = np.array(got["matrixWorld"]).reshape(-1, 4, 4).transpose(0, 2, 1)   # column-major
        np.testing.assert_allclose(world_three, np.array(want["world_matrix"]), atol=TOL, err_msg=f"{oid} world")
    if skinned:   # bones and skinned vertices (linear skins: glTF has no dual quaternions)
        _compare_skins(node, glb, project, times, identity_mesh_nodes=True, methods=("linear",))
    for oid, obj in doc.objects.items():
        if obj.kind in ("morph_mesh", "morph_sequence"):
            want = _editor_weights(doc, oid, sampled["channels"], times.size)
            np.testing.assert_allclose(np.array(three["objects"][oid]["morph"]), want, atol=TOL,
                                       err_msg=f"{oid} morph weights")


def _editor_weights(doc, oid, channels, count) -> np.ndarray:
    """The weights the editor shows, from ``animeditor sample``'s channels and the morph semantics of
    core.mesh.morph_objects (clamped to each target's range) and core.mesh.morph_sequence (state blends)."""
    from animeditor.core.mesh.morph_objects import clamped_weights, morph_mesh_spec, morph_sequence_spec
    from animeditor.core.mesh.morph_sequence import state_blend

    obj = doc.objects[oid]
    if obj.kind == "morph_mesh":
        spec = morph_mesh_spec(obj)
        raw = np.array([channels.get(f"{oid}/morph_weight[{name}]", [obj.value("morph_weight")[i]] * count)
                        for i, name in enumerate(spec.names)]).T
        return np.array([clamped_weights(spec, row) for row in raw])
    states = len(morph_sequence_spec(obj).states)
    x = channels.get(f"{oid}/morph_state", [obj.value("morph_state")[0]] * count)
    out = np.zeros((count, states - 1))
    for row, value in enumerate(x):
        blend = state_blend(value, states)
        for state, weight in ((blend.prev, 1.0 - blend.s), (blend.next, blend.s)):
            if state >= 1:
                out[row, state - 1] += weight
    return out


def test_the_comparison_can_fail(exported):
    """Sampling the editor at shifted times must not match three.js: the oracle sees motion."""
    node = node_or_skip()
    project, glb = exported["showcase"] if "showcase" in exported else next(iter(exported.values()))
    times = _times(project)
    ours = _sample(project, times + 0.05)["objects"]
    three = _three(node, glb, times)["objects"]
    worst = max(float(np.max(np.abs(np.array(three[o]["position"]) - np.array(ours[o]["location"])))) for o in ours)
    assert worst > 1e-2


# ---------------------------------------------------------------------------- skins
# glTF (and the editor) ignore a skinned mesh node's transform: world = Σ w (joint world · IBM) v.
# three.js's GLTFLoader binds every skinned mesh with an identity bind matrix, and a SkinnedMesh in
# its default "attached" bind mode sets bindMatrixInverse = matrixWorld⁻¹ on every matrix update, so
# matrixWorld · applyBoneTransform(v) = Σ w (bone.matrixWorld · boneInverse) v: three.js ignores the
# node's transform too, also for files whose skinned mesh node is not at identity (RiggedSimple's
# sits under a node rotated by −90° about X). animeditor's exports put skinned mesh nodes at the
# root at identity anyway (glTF's validator warns otherwise).
SKIN_SAMPLES = ("SimpleSkin", "RiggedSimple", "RiggedFigure", "CesiumMan", "Fox", "BrainStem")


def _bone_names(gltf: dict) -> dict[int, str]:
    """glTF node index -> bone name as the importer names it (an animeditor export's extras, else the
    node's name made valid, else node<i>)."""
    import re

    out = {}
    for i, node in enumerate(gltf["nodes"]):
        mine = (node.get("extras") or {}).get("animeditor") or {}
        out[i] = mine.get("bone") or (re.sub(r"[/\[\]]", "_", node.get("name") or "") or f"node{i}")
    return out


def _three_skin(node: str, path, times) -> dict:
    text = ",".join(repr(float(t)) for t in times)
    result = subprocess.run([node, str(HERE / "three_skin.mjs"), str(path), text], capture_output=True, text=True,
                            timeout=600, cwd=HERE)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def _compare_skins(node: str, gltf_path, project, times, *, identity_mesh_nodes: bool,
                   methods: tuple[str, ...] = ("linear", "dual_quaternion")) -> None:
    """Joint world matrices and skinned vertices of three.js against the editor's; vertices only for
    skins whose method is in ``methods``."""
    from animeditor.io.gltf.read import read_gltf

    gltf, _ = read_gltf(gltf_path)
    doc = load_project(project)
    skinned = [oid for oid, o in doc.objects.items() if "skin" in o.data]
    args = [sys.executable, "-m", "animeditor", "sample", str(project), "--times",
            ",".join(repr(float(t)) for t in times), "--objects"] + [a for oid in skinned for a in ("--vertices", oid)]
    result = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    ours = json.loads(result.stdout)
    three = _three_skin(node, gltf_path, times)
    names = _bone_names(gltf)
    joints = {j for s in gltf["skins"] for j in s["joints"]}
    armatures = {oid: entry["bones"] for oid, entry in ours["objects"].items() if "bones" in entry}
    parent = {c: i for i, n in enumerate(gltf["nodes"]) for c in n.get("children", ())}
    for j in joints:
        # the armature a joint belongs to: the nearest ancestor exported as an armature object (our
        # files), else the one armature with a bone of that name (a file we did not make)
        owner, k = None, j
        while k in parent and owner is None:
            k = parent[k]
            owner = ((gltf["nodes"][k].get("extras") or {}).get("animeditor") or {}).get("id")
            owner = owner if owner in armatures else None
        if owner is None:
            (owner,) = [a for a, bones in armatures.items() if names[j] in bones]
        world = np.array(three["nodes"][str(j)]["matrixWorld"]).reshape(-1, 4, 4).transpose(0, 2, 1)
        np.testing.assert_allclose(world, np.array(armatures[owner][names[j]]["world_matrix"]), atol=TOL,
                                   err_msg=f"{owner}/bones[{names[j]}]")
    mesh_nodes = [i for i, n in enumerate(gltf["nodes"]) if "skin" in n and "mesh" in n]
    assert len(mesh_nodes) == len(skinned)
    for index, oid in zip(mesh_nodes, sorted(skinned, key=lambda o: list(doc.objects).index(o))):
        mine = (gltf["nodes"][index].get("extras") or {}).get("animeditor") or {}
        assert mine.get("id", oid) == oid, (mine, oid)
        if doc.objects[oid].data["skin"].get("method", "linear") not in methods:
            continue
        want = np.array(ours["vertices"][oid])
        pre = np.array(three["meshes"][str(index)]["skinned"])
        mesh_world = np.array(three["meshes"][str(index)]["matrixWorld"]).reshape(-1, 4, 4).transpose(0, 2, 1)
        got = np.einsum("tij,tvj->tvi", mesh_world[:, :3, :3], pre) + mesh_world[:, None, :3, 3]
        size = float(np.ptp(want.reshape(-1, 3), axis=0).max())
        np.testing.assert_allclose(got, want, atol=TOL * max(size, 1.0), err_msg=oid)
        if identity_mesh_nodes:
            world = np.array(three["meshes"][str(index)]["matrixWorld"]).reshape(-1, 4, 4)
            np.testing.assert_allclose(world, np.broadcast_to(np.eye(4), world.shape), atol=1e-12)


@pytest.mark.parametrize("name", SKIN_SAMPLES)
def test_threejs_skins_imported_and_exported_characters_like_the_editor(name, tmp_path):
    from animeditor.io.gltf.importer import import_gltf_project
    from tests.io.test_gltf_skins import sample_file

    node = node_or_skip()
    path = sample_file(name)
    import_gltf_project(path, tmp_path / "a.animproj")
    times = _times(tmp_path / "a.animproj")
    _compare_skins(node, path, tmp_path / "a.animproj", times, identity_mesh_nodes=False)
    from animeditor.io.gltf.export import export_gltf

    export_gltf(load_project(tmp_path / "a.animproj"), tmp_path / "a.glb")
    _compare_skins(node, tmp_path / "a.glb", tmp_path / "a.animproj", times, identity_mesh_nodes=True)
