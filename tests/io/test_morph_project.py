"""Morph objects in project files: the schema names what the core has, they round-trip byte for
byte, and broken morph settings are reported with their JSON paths."""

import json

import pytest

from animeditor.core.document import Document
from animeditor.core.mesh.morph_objects import TargetSpec, add_morph_to_showcase, morph_mesh_object, morph_sequence_object
from animeditor.core.mesh.morph_sequence import state_keys
from animeditor.core.mesh.morph_shapes import MORPH_SHAPES
from animeditor.core.scene_object import OBJECT_KINDS
from animeditor.io.project.json_schema import project_schema
from animeditor.io.project.errors import ProjectError
from animeditor.io.project.load import loads_project
from animeditor.io.project.save import dumps_project


def test_the_schema_names_the_object_kinds_and_morph_shapes_the_core_has():
    d = project_schema()["$defs"]
    assert tuple(d["object"]["properties"]["kind"]["enum"]) == OBJECT_KINDS
    assert tuple(d["morph_mesh_ref"]["oneOf"][1]["properties"]["shape"]["enum"]) == tuple(MORPH_SHAPES)


def _document() -> Document:
    doc = Document(fps=24)
    add_morph_to_showcase(doc)
    doc.apply_patch({("objects", "seq"): morph_sequence_object("Seq", [(n, {"shape": n}) for n in ("sphere", "cube", "star")]),
                     ("curves", "seq_state"): state_keys("seq", [0.0, 1.0, 2.0], interp="sine", easing="ease_in_out")})
    return doc


def test_morph_objects_save_load_save_to_the_same_bytes():
    text = dumps_project(_document())
    again = loads_project(text)
    assert again.objects["blob"].component_names["morph_weight"] == ("smile", "blink", "puff")
    assert dumps_project(again) == text


def _broken(edit) -> list[tuple[str, str]]:
    raw = json.loads(dumps_project(_document()))
    edit(raw)
    with pytest.raises(ProjectError) as info:
        loads_project(json.dumps(raw))
    return [(p.path, p.found) for p in info.value.problems]


def test_schema_problems_name_the_json_path():
    def bad_normals(raw):
        raw["objects"]["blob"]["data"]["morph"]["normals"] = "smooth"

    def bad_range(raw):
        raw["objects"]["blob"]["data"]["morph"]["targets"][0]["max"] = 12

    def bad_shape(raw):
        raw["objects"]["seq"]["data"]["morph_sequence"]["states"][1]["mesh"] = {"shape": "torus"}

    assert [p for p, _ in _broken(bad_normals)] == ["objects.blob.data.morph.normals"]
    assert [p for p, _ in _broken(bad_range)] == ["objects.blob.data.morph.targets[0].max"]
    assert [p for p, _ in _broken(bad_shape)] == ["objects.seq.data.morph_sequence.states[1].mesh"]


def test_semantic_problems_name_the_json_path():
    def renamed(raw):
        raw["objects"]["blob"]["data"]["morph"]["targets"][1]["name"] = "wink"

    def mismatched(raw):
        raw["objects"]["seq"]["data"]["morph_sequence"]["states"][2]["mesh"]["segments"] = 40

    def missing_asset(raw):
        raw["objects"]["blob"]["data"]["morph"]["base"] = {"asset": "face_gltf"}

    assert ("objects.blob.component_names.morph_weight", "['smile', 'blink', 'puff']") in _broken(renamed)
    [(path, found)] = _broken(mismatched)
    assert path == "objects.seq.data.morph_sequence.states[2].mesh"
    assert found.startswith("morph state 'star' has ") and "the first state 'sphere' has" in found
    assert ("objects.blob.data.morph.base.asset", "'face_gltf' (no such asset)") in _broken(missing_asset)


def test_constructors_refuse_ranges_beyond_blender_limits():
    with pytest.raises(ValueError, match=r"range must be min < max within \[-10, 10\]"):
        morph_mesh_object("F", {"shape": "face"}, [TargetSpec("smile", {"shape": "face_smile"}, -11.0, 1.0)])
    with pytest.raises(ValueError, match="normals must be one of blend, recompute"):
        morph_mesh_object("F", {"shape": "face"}, [], normals="flat")
