"""Importing morphs from files written in the test: OBJ sequences and glTF/GLB morph targets, each
read back against the arrays that were written; mismatches refused with nothing imported."""

import numpy as np
import pytest

from animeditor.core.document import Document
from animeditor.core.mesh.morph_objects import morph_mesh_spec, morph_problems, morph_sequence_spec
from animeditor.core.mesh.morph_shapes import make_morph_shape
from animeditor.io.gltf.morph_targets import load_gltf_morph
from animeditor.io.media.meshes import AssetError
from animeditor.io.media.morph_import import (MorphImportError, load_morph_states, load_morph_targets, morph_import_patch,
                                        sorted_sequence)
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project
from tests.io.morph_files import write_gltf, write_obj

NAMES = ("smile", "blink", "puff")
SHAPE = {"segments": 12, "rings": 6}


@pytest.fixture(scope="module")
def face():
    base = make_morph_shape("face", **SHAPE)
    return base, [(n, make_morph_shape(f"face_{n}", **SHAPE)) for n in NAMES]


def _sequence(tmp_path, names=("sphere", "cube", "star"), **overrides):
    paths = []
    for i, name in enumerate(names):
        params = {**SHAPE, **overrides.get(name, {})}
        paths.append(write_obj(tmp_path / f"blob_{i + 1:02d}.obj", make_morph_shape(name, **params)))
    return paths


def test_an_obj_sequence_loads_in_order_with_the_written_vertices(tmp_path):
    paths = _sequence(tmp_path)
    states = load_morph_states(paths)
    assert [n for n, _ in states] == [p.stem for p in paths]
    for (_, mesh), shape in zip(states, ("sphere", "cube", "star")):
        written = make_morph_shape(shape, **SHAPE)
        np.testing.assert_allclose(mesh.positions, written.positions, atol=1e-8)
        assert np.array_equal(mesh.faces, written.faces)


def test_natural_order_puts_frame_2_before_frame_10(tmp_path):
    names = [tmp_path / f"f{i}.obj" for i in (10, 2, 1)]
    assert [p.name for p in sorted_sequence(names)] == ["f1.obj", "f2.obj", "f10.obj"]


def test_a_state_with_another_vertex_count_is_refused_naming_both_files_and_counts(tmp_path):
    paths = _sequence(tmp_path, star={"segments": 14})
    n_star = make_morph_shape("star", segments=14, rings=6).vertex_count
    n_first = make_morph_shape("sphere", **SHAPE).vertex_count
    with pytest.raises(MorphImportError) as info:
        load_morph_states(paths)
    assert str(info.value) == (f"morph state '{paths[2].stem}' has {n_star} vertices; "
                               f"the first state '{paths[0].stem}' has {n_first}")
    doc = Document()
    with pytest.raises(MorphImportError):
        morph_import_patch(doc, paths)
    assert not doc.objects and not doc.assets   # nothing half-imported


def test_an_obj_sequence_becomes_a_keyed_morph_sequence_in_one_patch(tmp_path):
    doc = Document(fps=24)
    doc.path = tmp_path / "scene.animproj"
    paths = _sequence(tmp_path)
    patch, oid = morph_import_patch(doc, list(reversed(paths)))
    doc.apply_patch(patch)
    obj = doc.objects[oid]
    assert obj.kind == "morph_sequence" and oid == "blob"
    assert morph_sequence_spec(obj).names == tuple(p.stem for p in paths)   # natural order, not the order given
    assert [a.path for a in doc.assets.values()] == [p.name for p in paths]  # relative to the project
    curve = doc.curve_for(f"{oid}/morph_state")[1]
    assert curve.times.tolist() == [0.0, 1.0, 2.0] and curve.values.tolist() == [0.0, 1.0, 2.0]
    assert morph_problems(doc) == []
    save_project(doc, doc.path)
    again = load_project(doc.path)
    assert morph_sequence_spec(again.objects[oid]) == morph_sequence_spec(obj)


@pytest.mark.parametrize("glb", [False, True], ids=["gltf", "glb"])
@pytest.mark.parametrize("sparse", [False, True], ids=["dense", "sparse"])
def test_gltf_morph_targets_read_back_as_written(tmp_path, face, glb, sparse):
    base, targets = face
    path = write_gltf(tmp_path / ("face.glb" if glb else "face.gltf"), base, targets, weights=[0.25, 0.0, 1.0],
                      glb=glb, sparse=sparse)
    morph = load_gltf_morph(path)
    assert morph.names == NAMES and morph.weights == (0.25, 0.0, 1.0)
    np.testing.assert_allclose(morph.base.positions, base.positions, atol=1e-6)
    np.testing.assert_allclose(morph.base.uvs, base.uvs, atol=1e-6)
    assert np.array_equal(morph.base.faces, base.faces)
    for (name, written), (got_name, got) in zip(targets, morph.targets):
        assert got_name == name
        np.testing.assert_allclose(got.positions, written.positions, atol=1e-6)
        np.testing.assert_allclose(got.normals, written.normals, atol=1e-6)


def test_gltf_without_names_or_target_normals_and_with_a_node_offset(tmp_path, face):
    base, targets = face
    path = write_gltf(tmp_path / "plain.gltf", base, targets, normals=False, names=False, translation=(0.0, 2.0, 0.0))
    morph = load_gltf_morph(path)
    assert morph.names == ("target0", "target1", "target2") and morph.weights == (0.0, 0.0, 0.0)
    np.testing.assert_allclose(morph.base.positions, base.positions + (0.0, 2.0, 0.0), atol=1e-6)
    np.testing.assert_allclose(morph.targets[2][1].positions, targets[2][1].positions + (0.0, 2.0, 0.0), atol=1e-6)
    np.testing.assert_allclose(morph.targets[0][1].normals, morph.base.normals, atol=1e-6)  # no NORMAL: unchanged


def test_gltf_import_makes_a_morph_mesh_with_the_files_targets_and_weights(tmp_path, face):
    base, targets = face
    path = write_gltf(tmp_path / "face.glb", base, targets, weights=[0.0, 0.5, 0.0], glb=True)
    doc = Document()
    doc.path = tmp_path / "scene.animproj"
    patch, oid = morph_import_patch(doc, [path])
    doc.apply_patch(patch)
    obj = doc.objects[oid]
    assert obj.kind == "morph_mesh" and obj.component_names["morph_weight"] == NAMES
    assert obj.value("morph_weight") == (0.0, 0.5, 0.0)
    spec = morph_mesh_spec(obj)
    assert spec.base == {"asset": "face"} and spec.targets[2].mesh == {"asset": "face", "morph_target": "puff"}
    save_project(doc, doc.path)
    assert load_project(doc.path).objects[oid] .data == obj.data


def test_separate_target_files_are_checked_against_the_base(tmp_path, face):
    base, targets = face
    base_path = write_obj(tmp_path / "base.obj", base)
    good = [write_obj(tmp_path / f"{n}.obj", m) for n, m in targets]
    loaded_base, loaded = load_morph_targets(base_path, good)
    assert [n for n, _ in loaded] == list(NAMES)
    wrong = write_obj(tmp_path / "wrong.obj", make_morph_shape("star", segments=10, rings=6))
    with pytest.raises(MorphImportError, match=rf"morph target 'wrong' has \d+ vertices; base mesh 'base' has {loaded_base.vertex_count}"):
        load_morph_targets(base_path, good + [wrong])


def test_unusable_gltf_files_say_why(tmp_path, face):
    base, _ = face
    no_targets = write_gltf(tmp_path / "still.gltf", base, [])
    with pytest.raises(AssetError, match="no usable morph targets.*no mesh in it has morph targets"):
        load_gltf_morph(no_targets)
    garbage = tmp_path / "bad.glb"
    garbage.write_bytes(b"glTF\x02\x00\x00\x00\x10\x00\x00\x00junk")
    with pytest.raises(AssetError, match="bad.glb"):
        load_gltf_morph(garbage)
    with pytest.raises(AssetError, match="expected a .gltf or .glb"):
        load_gltf_morph(tmp_path / "face.obj")


def test_target_names_that_cannot_be_components_are_made_valid_and_unique(tmp_path, face):
    base, targets = face
    renamed = [("jaw/open", targets[0][1]), ("jaw/open", targets[1][1]), ("brow[l]", targets[2][1])]
    morph = load_gltf_morph(write_gltf(tmp_path / "odd.gltf", base, renamed))
    assert morph.names == ("jaw_open", "jaw_open.001", "brow_l_")
    doc = Document()
    patch, oid = morph_import_patch(doc, [tmp_path / "odd.gltf"])
    doc.apply_patch(patch)
    assert doc.objects[oid].component_names["morph_weight"] == morph.names and morph_problems(doc) == []
