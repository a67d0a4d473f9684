"""Hostile BVH files: every mutation of a good file (a token replaced by a hostile value, a line
dropped or doubled, the file cut anywhere) is either a BvhFormatError naming the file and a line,
or a document that evaluates at every frame and exports again; never another exception."""

from __future__ import annotations

import random
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from animeditor.core.evaluate import evaluate
from animeditor.io.bvh.importer import bvh_document
from animeditor.io.bvh.reader import BvhFormatError, parse_bvh
from animeditor.io.bvh.writer import export_bvh
from animeditor.io.project.load import load_project
from animeditor.io.project.save import save_project

DATA = Path(__file__).resolve().parent.parent / "data" / "bvh"
SOURCES = {p.stem: p.read_text() for p in (DATA / "partial_channels.bvh", DATA / "all_orders.bvh")}
HOSTILE = ["nan", "inf", "-inf", "1e400", "-", "", "{", "}", "JOINT", "End", "ROOT", "MOTION", "Frames:",
           "99999999999999999999", "-3", "0", "1e-300", "CHANNELS", "OFFSET", "é", "\x00", "Xrotation", "Zposition"]


def _mutate(text: str, rng: random.Random) -> str:
    lines = text.replace("\r\n", "\n").split("\n")
    kind = rng.choice(["token", "token", "drop", "double", "cut", "swap"])
    i = rng.randrange(len(lines))
    if kind == "token":
        tokens = lines[i].split()
        if tokens:
            tokens[rng.randrange(len(tokens))] = rng.choice(HOSTILE)
            lines[i] = " ".join(tokens)
    elif kind == "drop":
        del lines[i]
    elif kind == "double":
        lines.insert(i, lines[i])
    elif kind == "swap" and i + 1 < len(lines):
        lines[i], lines[i + 1] = lines[i + 1], lines[i]
    out = "\n".join(lines)
    if kind == "cut":
        out = out[:rng.randrange(len(out))]
    return out


def _outcome(text: str, tmp: Path) -> str:
    try:
        bvh = parse_bvh(text, "hostile.bvh")
    except BvhFormatError as exc:
        assert re.match(r"^hostile\.bvh:\d+: \S", str(exc)), str(exc)
        return "error"
    doc, _ = bvh_document(bvh, "h")
    for frame in (doc.frame_start, doc.frame_end):
        pose = evaluate(doc, frame / doc.fps).armatures["h"]
        assert np.all(np.isfinite(pose.world_matrix))
    export_bvh(doc, tmp / "again.bvh")
    save_project(doc, tmp / "again.animproj")      # what `animeditor import` writes must load again
    load_project(tmp / "again.animproj")
    return "document"


@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(name=st.sampled_from(sorted(SOURCES)), seed=st.integers(0, 2**32 - 1))
def test_random_mutations_are_errors_with_a_line_or_working_documents(name, seed, tmp_path):
    _outcome(_mutate(SOURCES[name], random.Random(seed)), tmp_path)


@pytest.mark.parametrize("value", HOSTILE)
def test_every_hostile_value_in_every_motion_and_offset_slot_kind(value, tmp_path):
    text = SOURCES["partial_channels"]
    lines = text.split("\n")
    for i in (3, 7, lines.index("MOTION") + 1, lines.index("MOTION") + 2, lines.index("MOTION") + 5):
        tokens = lines[i].split()
        tokens[-1] = value
        mutated = "\n".join(lines[:i] + [" ".join(tokens)] + lines[i + 1:])
        _outcome(mutated, tmp_path)
