"""Project loading's fast path (msgspec, keys decoded straight into rows) gives the same documents as
the standard library's path, and leaves every file it cannot take, or finds a problem in, to it: the
same problems, word for word."""

import json
from pathlib import Path

import pytest

from animeditor.io.project import load as load_module
from animeditor.io.project.errors import ProjectError
from animeditor.io.project.fast_load import decode, has_long_integer
from animeditor.io.project.load import loads_project
from animeditor.io.project.save import dumps_project

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.animproj"))


def _standard(monkeypatch, text, **kw):
    monkeypatch.setattr(load_module, "fast_decode", lambda data: None)
    try:
        return loads_project(text, **kw)
    finally:
        monkeypatch.undo()


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_every_example_takes_the_fast_path_and_loads_as_the_standard_path_does(path, monkeypatch):
    data = path.read_bytes()
    assert decode(data) is not None
    fast = loads_project(data, base_dir=path.parent)
    standard = _standard(monkeypatch, data, base_dir=path.parent)
    assert dumps_project(fast) == dumps_project(standard) == data.decode("utf-8")


def _doc_text(key_overrides=None, track_key=None, version=1, extra_top=None):
    key = {"id": "k0", "t": 0.0, "value": 1.0, "interp": "bezier", "handle_left": [-0.1, 1.0],
           "handle_right": [0.1, 1.0], "handle_left_type": "auto_clamped", "handle_right_type": "auto_clamped"}
    key.update(key_overrides or {})
    raw = {"format": "animeditor-project", "format_version": version, "fps": 24, "frame_range": [0, 48],
           "objects": {"ball": {"name": "Ball", "kind": "mesh", "rotation_mode": "quaternion",
                                "properties": {"location": [0, 0, 0]}, "visible": True}},
           "curves": {"c": {"target": "ball/location[0]", "keys": [key]}},
           "rotation_tracks": {"r": {"target": "ball/rotation_quaternion",
                                     "keys": [track_key or {"id": "q0", "t": 0, "value": [1, 0, 0, 0],
                                                            "interp": "slerp"}]}},
           "assets": {}, "view": {}}
    raw.update(extra_top or {})
    return json.dumps(raw)


def test_a_small_project_takes_the_fast_path():
    text = _doc_text()
    assert json.loads(text)["format"] == load_module.FORMAT
    assert decode(text) is not None
    doc = loads_project(text)
    assert doc.curves["c"].values.tolist() == [1.0] and doc.rotation_tracks["r"].values.tolist() == [[1, 0, 0, 0]]


BAD_FILES = {
    "a string time": _doc_text({"t": "soon"}),
    "an unknown interpolation": _doc_text({"interp": "wobbly"}),
    "an unknown key field": _doc_text({"colour": 3}),
    "a huge value": _doc_text({"value": 1e300}),
    "a boolean value": _doc_text({"value": True}),
    "an empty key id": _doc_text({"id": ""}),
    "a 25-digit integer": _doc_text({"value": 1234567890123456789012345}),
    "a zero quaternion": _doc_text(track_key={"id": "q0", "t": 0, "value": [0, 0, 0, 0], "interp": "slerp"}),
    "a three-number quaternion": _doc_text(track_key={"id": "q0", "t": 0, "value": [1, 0, 0], "interp": "slerp"}),
    "an unknown top-level field": _doc_text(extra_top={"colour": 1}),
    "a newer format": _doc_text(version=99),
    "a dangling target": _doc_text().replace('"ball/location[0]"', '"nobody/location[0]"'),
}


@pytest.mark.parametrize("name", list(BAD_FILES))
def test_bad_files_give_the_standard_paths_problems_word_for_word(name, monkeypatch):
    text = BAD_FILES[name]
    with pytest.raises(ProjectError) as fast:
        loads_project(text)
    with pytest.raises(ProjectError) as standard:
        _standard(monkeypatch, text)
    assert str(fast.value) == str(standard.value)
    assert fast.value.problems


def test_long_integer_literals_are_found_and_fractions_are_not():
    assert has_long_integer(b"[123456789012345678901]")
    assert has_long_integer(b'{"a": -12345678901234567890}')
    assert not has_long_integer(b"[1234567890123456789]")
    assert not has_long_integer(b"[0.00023967736485003177]")      # 20 digits of a fraction
    assert not has_long_integer(b"[12345678901234567890.5, 1e-123456789012345678901]")
