"""Hostile project files made from the bundled examples, and the one rule every one of them must obey.

Each mutation replaces one leaf of an example's JSON with a hostile value (a 5,000-digit integer,
``1e308``, ``5e-324``, ``[]``, ``{}``, a 100,000-character string, deeply nested lists, ...). The rule
(:func:`outcome`): loading gives either a ``ProjectError`` whose problems name the leaf (its path or
one of its parents'), or a document on which evaluation, sampling with ``--objects`` and
``build_frame`` run over the whole frame range without raising. Used by the suite's property test
and fuzz test, and by ``scripts/fuzz_projects.py`` for long runs.
"""

from __future__ import annotations

import json
import math
import random
import re
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

import numpy as np

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

# JSON text of each hostile value (some cannot be made by json.dumps: a 5,000-digit integer).
HOSTILE: dict[str, str] = {
    "5000 digits": "9" * 5000,
    "1e308": "1e308",
    "-1e308": "-1e308",
    "5e-324": "5e-324",
    "[]": "[]",
    "{}": "{}",
    '""': '""',
    "long string": json.dumps("x" * 100_000),
    "nested lists": "[" * 50_000 + "]" * 50_000,
    "true": "true",
}
_SENTINEL = "\u0000HOSTILE\u0000"


def leaves(value: Any, path: tuple = ()) -> Iterator[tuple]:
    """Every leaf's path (keys and indices) in a JSON value."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield from leaves(v, path + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from leaves(v, path + (i,))
    else:
        yield path


def dotted(path: tuple) -> str:
    """``("curves", "c1", "keys", 0, "t")`` -> ``curves.c1.keys[0].t``, the loader's path spelling."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def leaf_classes(raw: Any) -> dict[str, tuple]:
    """One leaf per shape of path (indices and ids folded), the first met: the leaves worth trying."""
    classes: dict[str, tuple] = {}
    for path in leaves(raw):
        shape = re.sub(r"\[\d+\]", "[]", dotted(tuple(p if isinstance(p, int) or i < 1 or path[i - 1] not in
                                                      ("objects", "curves", "rotation_tracks", "assets") else "*"
                                                      for i, p in enumerate(path))))
        classes.setdefault(shape, path)
    return classes


def mutated_text(raw: Any, path: tuple, hostile_json: str) -> str:
    """The example's JSON with the leaf at ``path`` replaced by ``hostile_json`` (raw JSON text)."""
    copy = json.loads(json.dumps(raw))
    node = copy
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = _SENTINEL
    return json.dumps(copy).replace(json.dumps(_SENTINEL), hostile_json, 1)


@dataclass
class Outcome:
    kind: str                   # "error" (a ProjectError) or "loaded"
    problems: list[str]


def _times_over(doc) -> np.ndarray:
    start, end = doc.time_range_s()
    span = end - start
    inner = np.linspace(start, end, 5) if math.isfinite(span) and span > 0 else np.array([start])
    return np.unique(np.concatenate([inner, [start - 1.0, end + 1.0, 0.0]]))


def outcome(text: str, *, base_dir: Path = EXAMPLES) -> Outcome:
    """Load ``text`` and use the document as the editor and the CLI would; raises on any other failure."""
    from animeditor.cli.sample import sample_report
    from animeditor.core.evaluate import evaluate
    from animeditor.io.project.errors import ProjectError
    from animeditor.io.project.load import loads_project
    from animeditor.render.build import build_frame
    from animeditor.render.camera import Camera

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a RuntimeWarning (overflow, invalid value) is a failure too
        try:
            doc = loads_project(text, base_dir=base_dir)
        except ProjectError as exc:
            return Outcome("error", [p.path for p in exc.problems])
        times = _times_over(doc)
        camera = Camera()
        for t in times:
            build_frame(doc, float(t), camera, pose=evaluate(doc, float(t)))   # (one evaluation a time)
        sample_report(doc, times, objects=True)
    return Outcome("loaded", [])


def names_the_leaf(problems: list[str], path: tuple) -> bool:
    """Whether some problem's path is the leaf's or one of its parents' (or a child of the leaf)."""
    leaf = dotted(path)
    parents = {dotted(path[:i]) for i in range(1, len(path) + 1)}
    return any(p in parents or p.startswith(leaf) for p in problems)


def example_projects() -> dict[str, Any]:
    return {p.name: json.loads(p.read_text(encoding="utf-8")) for p in sorted(EXAMPLES.glob("*.animproj"))}


def random_mutation(raw: Any, rng: random.Random) -> tuple[str, str]:
    """One seeded random mutation of ``raw``: a leaf replaced, a key deleted, a number scaled, a container emptied."""
    copy = json.loads(json.dumps(raw))
    paths = list(leaves(copy))
    path = rng.choice(paths)
    choice = rng.randrange(5)
    node = copy
    for part in path[:-1]:
        node = node[part]
    if choice == 0:
        name = rng.choice(list(HOSTILE))
        return f"{dotted(path)} = {name}", mutated_text(raw, path, HOSTILE[name])
    if choice == 1 and isinstance(node, dict):
        del node[path[-1]]
        return f"del {dotted(path)}", json.dumps(copy)
    if choice == 2 and isinstance(node[path[-1]], (int, float)) and not isinstance(node[path[-1]], bool):
        factor = rng.choice([-1, 0, 1e-300, 1e-9, 1e9, 1e300, 10 ** rng.randint(-20, 20)])
        node[path[-1]] = node[path[-1]] * factor
        return f"{dotted(path)} *= {factor}", json.dumps(copy)
    if choice == 3 and len(path) > 1:
        parent = copy
        for part in path[:-2]:
            parent = parent[part]
        parent[path[-2]] = type(parent[path[-2]])()
        return f"{dotted(path[:-1])} emptied", json.dumps(copy)
    other = rng.choice(paths)
    value = copy
    for part in other:
        value = value[part]
    node[path[-1]] = value
    return f"{dotted(path)} = value of {dotted(other)}", json.dumps(copy)
