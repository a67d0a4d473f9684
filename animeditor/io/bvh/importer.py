"""A BVH file as a project: one armature object, its bones the joints, one action of the motion.

- **Bones**: every ``ROOT``/``JOINT`` is a bone named as the joint (spaces joined by ``_``, as
  Blender's importer does), its parent the enclosing joint; its rest location the ``OFFSET`` (times
  ``scale``), rest rotation identity (the bone's axes are the joint's, so the file's angles are the
  bone's pose angles unchanged), its length the distance to its tail: the ``End Site`` (a leaf), the
  one child's head, or the mean of the children's heads (Blender's rule); a zero length becomes a
  tenth of the mean length.
- **Rotations**: a joint's rotation channels in file order are an intrinsic rotation (``Zrotation
  Xrotation Yrotation`` is R = Rz·Rx·Ry, what Blender and three.js compute), so the bone's
  ``rotation_mode`` is that order in capitals (``"ZXY"``) and its ``rotation_euler[k]`` curve holds the
  k-th rotation channel in radians, key for key (missing axes come last, at zero). With
  ``rotations="quaternion"`` the bone is in quaternion mode and gets a slerp rotation track of the
  same rotations, hemisphere-continuous (each key on the side of the previous one).
- **Positions**: a joint's position channels replace its ``OFFSET`` (Blender's importer: its pose
  location is position − offset, so the joint's head sits at the channel values in its parent's
  frame; a missing component counts as 0, as in Blender). three.js's ``BVHLoader`` adds them to the
  offset instead; the two agree when the offset is zero (almost every root).
- **Motion**: one key per frame on every channel, linear, frame i at i / fps, fps = 1 / Frame Time
  (rounded to a whole number when within 0.01 of one: 0.0083333 s → 120 fps). The action is named
  after the file and is the armature's active action.
- **Units and axes**: ``scale`` multiplies offsets and positions (0.01 turns centimetres into
  metres); ``up="z"`` turns a Z-up file into the editor's Y-up world by a −90° X rotation of the
  armature object (the channels stay as in the file).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from animeditor.core import vocabulary as V
from animeditor.core.actions.action import Action
from animeditor.core.curves.curve import Curve
from animeditor.core.document import Document
from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.euler import quat_from_euler
from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
from animeditor.core.scene_object import SceneObject
from animeditor.io.bvh.reader import BvhFile, read_bvh

ROTATIONS = ("euler", "quaternion")
UP_AXES = ("y", "z")
_BAD_ID = re.compile(r"[^A-Za-z0-9_.-]+")


@dataclass(frozen=True, slots=True)
class BvhImportReport:
    """What an import made."""

    source: Path
    armature_id: str
    bone_count: int
    frame_count: int
    fps: float
    curve_count: int
    rotation_track_count: int
    warnings: tuple[str, ...] = ()

    def lines(self) -> list[str]:
        return [f"{self.source}: armature {self.armature_id!r} with {self.bone_count} bones, "
                f"{self.frame_count} frames at {self.fps:g} fps, {self.curve_count} curves, "
                f"{self.rotation_track_count} rotation tracks"] + ["warning: " + w for w in self.warnings]


def fps_of(frame_time_s: float) -> float:
    """The frame rate of a BVH ``Frame Time`` (a whole number when the file rounded one)."""
    fps = 1.0 / frame_time_s
    whole = round(fps)
    return float(whole) if whole >= 1 and abs(fps - whole) < 0.01 else fps


def euler_order(channels: tuple[str, ...]) -> str:
    """The intrinsic order string of a joint's rotation channels (missing axes appended)."""
    axes = [c[0] for c in channels if c.endswith("rotation")]
    axes += [a for a in "XYZ" if a not in axes]
    return "".join(axes)


def _tails(bvh: BvhFile, scale: float) -> tuple[np.ndarray, np.ndarray]:
    """Each joint's bone length and tail (n, 3) in its own space: towards its End Site, else the mean
    of its children's offsets (Blender's BVH importer draws bones so); a joint with neither, or whose
    children all sit on it, gets a tenth of the mean length along +Y."""
    n = len(bvh.joints)
    tails = np.zeros((n, 3))
    for i, j in enumerate(bvh.joints):
        kids = bvh.children.get(i, [])
        if j.end_site is not None and not kids:
            tails[i] = j.end_site
        elif kids:
            tails[i] = np.mean([bvh.joints[k].offset for k in kids], axis=0)
        elif j.end_site is not None:
            tails[i] = j.end_site
    tails *= scale
    out = np.linalg.norm(tails, axis=1)
    positive = out[out > 1e-9]
    fallback = 0.1 * float(positive.mean()) if positive.size else 0.1 * max(scale, 1e-9)
    short = ~(out > 1e-9)
    tails[short] = (0.0, fallback, 0.0)
    return np.where(short, fallback, out), tails


def _linear_curve(target: str, times: np.ndarray, values: np.ndarray, ids: tuple[str, ...]) -> Curve:
    n = times.shape[0]
    return Curve.from_arrays(target, key_ids=ids, times=times, values=values,
                             interp=np.full(n, V.LINEAR, np.int8),
                             handle_left_type=np.full(n, V.H_VECTOR, np.int8),
                             handle_right_type=np.full(n, V.H_VECTOR, np.int8))


def linear_curves(targets: list[str], times: np.ndarray, values: np.ndarray, ids: tuple[str, ...]) -> list[Curve]:
    """One curve per column of ``values`` (frames, k): linear keys at ``times`` with vector handles,
    exactly what :meth:`Curve.from_arrays` builds from them (``tests/io/test_bvh.py`` checks it), but
    with the handles computed for all columns at once and the shared columns shared: a BVH file has
    a key on every frame of every channel, and building 96 curves of 72,000 keys one by one costs
    more than reading the file. The times are strictly increasing and the ids unique by construction."""
    n, k = values.shape
    if n < 2:
        return [_linear_curve(t, times, values[:, i], ids) for i, t in enumerate(targets)]
    # Blender's vector handles: a third of the way to each neighbour; the ends mirror their one neighbour.
    dt = np.diff(times)
    dv = np.diff(values, axis=0)
    left_dt = np.concatenate([dt[:1], dt])
    right_dt = np.concatenate([dt, dt[-1:]])
    left_dv = np.concatenate([dv[:1], dv])
    right_dv = np.concatenate([dv, dv[-1:]])
    hl = np.empty((k, n, 2))
    hr = np.empty((k, n, 2))
    hl[:, :, 0] = times - left_dt / 3.0
    hr[:, :, 0] = times + right_dt / 3.0
    hl[:, :, 1] = (values - left_dv / 3.0).T
    hr[:, :, 1] = (values + right_dv / 3.0).T
    cols = values.T.copy()

    def shared(fill, dtype):
        a = np.full(n, fill, dtype=dtype)
        a.setflags(write=False)
        return a

    t = np.array(times, dtype=np.float64)
    vector, linear = shared(V.H_VECTOR, np.int8), shared(V.LINEAR, np.int8)
    easing, back = shared(V.EASE_AUTO, np.int8), shared(V.DEFAULT_BACK, np.float64)
    amplitude, period = shared(V.DEFAULT_AMPLITUDE, np.float64), shared(V.DEFAULT_PERIOD_S, np.float64)
    t.setflags(write=False)
    return [Curve(target=target, key_ids=ids, times=t, values=cols[i], handle_left=hl[i], handle_right=hr[i],
                  handle_left_type=vector, handle_right_type=vector, interp=linear, easing=easing, back=back,
                  amplitude=amplitude, period_s=period)
            for i, target in enumerate(targets)]


def _unique(wanted: str, taken) -> str:
    name, k = wanted, 1
    while name in taken:
        name = f"{wanted}.{k:03d}"
        k += 1
    return name


def bvh_document(bvh: BvhFile, name: str, *, rotations: str = "euler", scale: float = 1.0,
                 up: str = "y") -> tuple[Document, BvhImportReport]:
    """The document of a read BVH file (see the module docstring); ``name`` names the armature
    object and the action (the file's stem)."""
    if rotations not in ROTATIONS:
        raise ValueError(f"rotations must be one of {', '.join(ROTATIONS)}; got {rotations!r}")
    if up not in UP_AXES:
        raise ValueError(f"up must be one of {', '.join(UP_AXES)}; got {up!r}")
    if not (np.isfinite(scale) and scale > 0.0):
        raise ValueError(f"scale must be a positive number; got {scale!r}")
    aid = _BAD_ID.sub("_", name).strip("._") or "bvh"
    fps = fps_of(bvh.frame_time_s)
    frames = bvh.frame_count
    times = np.arange(frames, dtype=np.float64) / fps
    ids = tuple(f"f{i}" for i in range(frames))
    motion = bvh.motion
    lengths, tails = _tails(bvh, scale)
    bones: list[dict] = []
    curves: dict[str, Curve] = {}
    tracks: dict[str, RotationTrack] = {}
    warnings: list[str] = []
    slerp = ROTATION_INTERP_CODE["slerp"]
    pending: list[tuple[str, str, np.ndarray]] = []      # (curve id, target, values) built at once below
    for i, j in enumerate(bvh.joints):
        owner = f"{aid}/bones[{j.name}]"
        stem = f"{aid}_{j.name}"
        offset = np.array(j.offset) * scale
        order = euler_order(j.channels)
        bone: dict = {"name": j.name, "parent": None if j.parent is None else bvh.joints[j.parent].name,
                      "rest": {"location": [float(v) for v in offset], "rotation_quaternion": [1.0, 0.0, 0.0, 0.0],
                               "scale": [1.0, 1.0, 1.0]},
                      "length": float(lengths[i]), "tail": [float(v) for v in tails[i]],
                      "rotation_mode": order if rotations == "euler" else "quaternion"}
        props: dict[str, list[float]] = {}
        if j.position_channels:
            pose_loc = [0.0, 0.0, 0.0]
            for axis in range(3):
                col = j.column("XYZ"[axis] + "position")
                if col is None or frames == 0:
                    pose_loc[axis] = -float(offset[axis])    # a missing component is 0 (Blender)
                    continue
                pending.append((f"{stem}_location_{axis}", f"{owner}/location[{axis}]",
                                motion[:, col] * scale - offset[axis]))
            if any(pose_loc):
                props["location"] = pose_loc
        rot = j.rotation_channels
        if rot and frames:
            angles = np.zeros((frames, 3))
            for k, c in enumerate(rot):
                angles[:, k] = np.deg2rad(motion[:, j.column(c)])
            if rotations == "euler":
                for k in range(len(rot)):
                    pending.append((f"{stem}_rotation_euler_{k}", f"{owner}/rotation_euler[{k}]", angles[:, k]))
            else:
                q = quat.align_hemisphere(quat_from_euler(angles, order))
                tracks[_unique(f"{stem}_rotation", tracks)] = RotationTrack.from_arrays(
                    f"{owner}/rotation_quaternion", ids, times, q, np.full(frames, slerp, np.int8), shortest_arc=True)
        if props:
            bone["properties"] = props
        bones.append(bone)
    if pending:
        columns = np.empty((frames, len(pending)))
        for i, (_, _, values) in enumerate(pending):
            columns[:, i] = values
        for (cid, _, _), curve in zip(pending, linear_curves([p[1] for p in pending], times, columns, ids)):
            curves[_unique(cid, curves)] = curve
    action_id = aid
    armature = SceneObject(name=aid, kind="armature", parent=None,
                           rotation_mode="quaternion",
                           properties={"rotation_quaternion": tuple(float(v) for v in (
                               (np.cos(-np.pi / 4), np.sin(-np.pi / 4), 0.0, 0.0) if up == "z" else (1.0, 0.0, 0.0, 0.0)))},
                           data={"armature": {"display": "octahedral", "show_rest": False, "bones": bones},
                                 "animation": {"action": action_id}})
    last = max(frames - 1, 1)
    action = Action(name, (0, last))
    doc = Document.from_parts(fps=fps, frame_range=(0, last), objects={aid: armature}, curves=curves,
                              rotation_tracks=tracks, actions={action_id: action})
    report = BvhImportReport(Path(bvh.source), aid, len(bones), frames, fps, len(curves), len(tracks), tuple(warnings))
    return doc, report


def import_bvh(path: str | Path, *, rotations: str = "euler", scale: float = 1.0,
               up: str = "y") -> tuple[Document, BvhImportReport]:
    """Read ``path`` into a new Document; raises ``BvhFormatError`` for a file that cannot be read."""
    path = Path(path)
    return bvh_document(read_bvh(path), path.stem, rotations=rotations, scale=scale, up=up)


def import_bvh_project(path: str | Path, project_path: str | Path, **options) -> BvhImportReport:
    """Import ``path`` and save it as the project ``project_path``."""
    from animeditor.io.project.save import save_project

    doc, report = import_bvh(path, **options)
    doc.path = Path(project_path)
    save_project(doc, project_path)
    return report


__all__ = ["BvhImportReport", "ROTATIONS", "UP_AXES", "bvh_document", "euler_order", "fps_of", "import_bvh",
           "import_bvh_project"]
