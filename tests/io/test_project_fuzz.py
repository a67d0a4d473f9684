"""Fuzzing the loader: mutated and truncated project files give ProjectError, never another exception,
and whatever the loader accepts also validates against the published schema (jsonschema)."""

import copy
import json
import random

import jsonschema
import pytest

from animeditor.io.project.json_schema import project_schema
from animeditor.io.project.errors import ProjectError
from animeditor.io.project.load import loads_project
from animeditor.io.project.save import dumps_project

from tests.io.test_project_files import _doc

_ODD_VALUES = [None, True, False, 0, -1, 1e308, -1e-308, float("nan"), float("inf"), "", "x", "ball",
               "bezier", "auto", [], [1], [1, 2], [1, 2, 3], ["a", "b"], {}, {"t": 1}, 2 ** 70, 0.5]


def _nodes(value, path=()):
    yield path, value
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _nodes(v, path + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _nodes(v, path + (i,))


def _mutate(raw, rng: random.Random):
    raw = copy.deepcopy(raw)
    for _ in range(rng.randint(1, 3)):
        nodes = list(_nodes(raw))
        path, node = rng.choice(nodes[1:])
        parent = raw
        for part in path[:-1]:
            parent = parent[part]
        op = rng.random()
        if op < 0.5:
            parent[path[-1]] = copy.deepcopy(rng.choice(_ODD_VALUES))
        elif op < 0.7 and isinstance(parent, dict):
            del parent[path[-1]]
        elif op < 0.8 and isinstance(parent, list):
            parent.insert(rng.randrange(len(parent) + 1), copy.deepcopy(rng.choice(parent)))
        elif op < 0.9 and isinstance(node, dict):
            node[rng.choice(["extra", "id", "t", "kind", "target"])] = copy.deepcopy(rng.choice(_ODD_VALUES))
        elif isinstance(node, (int, float)) and not isinstance(node, bool):
            parent[path[-1]] = node + rng.choice([-1, 1e-9, 1, 1000])
        else:
            parent[path[-1]] = copy.deepcopy(rng.choice(_ODD_VALUES))
    return raw


def _load(text):
    try:
        return loads_project(text)
    except ProjectError as exc:
        assert exc.problems and all(isinstance(str(p), str) for p in exc.problems)
        return None


def test_mutated_projects_give_project_error_only():
    base = json.loads(dumps_project(_doc()))
    rng = random.Random(1234)
    reference = jsonschema.Draft202012Validator(project_schema())  # check_schema once, not per file
    accepted = 0
    for _ in range(2500):
        raw = _mutate(base, rng)
        doc = _load(json.dumps(raw, allow_nan=True))
        if doc is not None:
            accepted += 1
            reference.validate(raw)  # the loader is never laxer than the schema
    assert accepted < 2500  # the mutations do break files


def test_truncated_and_corrupted_bytes_give_project_error_only():
    text = dumps_project(_doc()).encode()
    rng = random.Random(99)
    for cut in range(0, len(text), max(1, len(text) // 400)):
        assert _load(text[:cut]) is None
    for _ in range(1000):
        data = bytearray(text)
        for _ in range(rng.randint(1, 4)):
            data[rng.randrange(len(data))] = rng.randrange(256)
        _load(bytes(data))


@pytest.mark.parametrize("text", ["[]", "null", "1", '"x"', "{}", '{"format": "animeditor-project"}',
                                  '{"format": "animeditor-project", "format_version": true}',
                                  "[" * 100000])
def test_odd_documents(text):
    assert _load(text) is None
