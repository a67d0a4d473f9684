"""``animeditor sample``: evaluated channel values and object transforms as JSON or CSV.

JSON: ``{"fps": 24, "times": [...], "channels": {"<target>": [v0, v1, ...]}}`` and, with
``--objects``, ``"objects": {"<id>": {"location": [[x, y, z], ...], "rotation_quaternion":
[[w, x, y, z], ...], "scale": [...], "world_matrix": [4x4 row-major lists, column-vector convention]}}``,
one entry per time.
"""

from __future__ import annotations

import csv
import json
from typing import IO

import numpy as np

from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate, sample_channels


def sample_report(doc: Document, times_s: np.ndarray, *, targets=None, objects: bool = False) -> dict:
    """The report as a JSON-ready dict."""
    channels = sample_channels(doc, times_s, targets=set(targets) if targets else None)
    report: dict = {"fps": doc.fps, "times": [float(t) for t in times_s],
                    "channels": {k: v.tolist() for k, v in sorted(channels.items())}}
    if objects:
        per_object: dict[str, dict[str, list]] = {
            oid: {"location": [], "rotation_quaternion": [], "scale": [], "world_matrix": []} for oid in doc.objects}
        for t in times_s:
            pose = evaluate(doc, float(t))
            for oid, op in pose.objects.items():
                entry = per_object[oid]
                entry["location"].append(op.location.tolist())
                entry["rotation_quaternion"].append(op.rotation_quaternion.tolist())
                entry["scale"].append(op.scale.tolist())
                entry["world_matrix"].append(op.world_matrix.tolist())
        report["objects"] = per_object
    return report


def write_json(report: dict, out: IO[str]) -> None:
    json.dump(report, out, indent=1, allow_nan=False)
    out.write("\n")


def write_csv(report: dict, out: IO[str]) -> None:
    """One row per time: ``time_s``, each channel, then (with objects) ``<id>.location[0]`` ... columns."""
    columns: list[tuple[str, list]] = [(name, values) for name, values in report["channels"].items()]
    for oid, entry in report.get("objects", {}).items():
        for field in ("location", "rotation_quaternion", "scale"):
            rows = entry[field]
            for i in range(len(rows[0]) if rows else 0):
                columns.append((f"{oid}.{field}[{i}]", [r[i] for r in rows]))
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["time_s"] + [name for name, _ in columns])
    for j, t in enumerate(report["times"]):
        writer.writerow([repr(t)] + [repr(values[j]) for _, values in columns])
