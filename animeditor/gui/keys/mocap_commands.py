"""Key ▸ Reduce…, Smooth…, Bake…, Clean Keys, Clean Channels: the core's motion-capture patches as undo steps.

What they act on (:func:`mocap_scope`), as the dope sheet and the curve editor show it:
the selected keys (each channel with a selected key, between its first and last selected key);
else the channels of the selected bones or objects, whole; else every channel of the scene (the
active actions' and the scene's own animation). Each command is one undo step (``push_patch``,
which leaves locked channels alone) and returns the core's report for the status bar.
"""

from __future__ import annotations

from dataclasses import dataclass

from animeditor.core.document import Document
from animeditor.core.mocap.bake import bake_patch
from animeditor.core.mocap.clean import CleanReport, clean_patch
from animeditor.core.mocap.edits import ReduceReport, reduce_patch, smooth_patch
from animeditor.core.target import parse_target
from animeditor.gui.commands import push_patch
from animeditor.gui.context import EditorContext


@dataclass(frozen=True)
class Scope:
    """Channels (curve and track ids), and per channel the selected keys (None: whole channels)."""

    curve_ids: tuple[str, ...]
    track_ids: tuple[str, ...]
    key_ids: dict | None
    what: str

    def __bool__(self) -> bool:
        return bool(self.curve_ids or self.track_ids)


def _owner(target: str) -> str | None:
    try:
        return parse_target(target).owner
    except ValueError:
        return None


def mocap_scope(ctx: EditorContext) -> Scope:
    """What the commands act on now (see the module docstring)."""
    document, sel = ctx.document, ctx.selection
    keys = [(c, k) for c, k in sel.keys if c in document.curves or c in document.rotation_tracks]
    if keys:
        by_channel: dict[str, list[str]] = {}
        for c, k in keys:
            by_channel.setdefault(c, []).append(k)
        curves = tuple(c for c in by_channel if c in document.curves)
        tracks = tuple(c for c in by_channel if c in document.rotation_tracks)
        return Scope(curves, tracks, by_channel, f"{len(keys)} selected key{'s' * (len(keys) != 1)}")
    owners = [f"{a}/bones[{b}]" for a, b in sel.bones] or list(sel.objects)
    if owners:
        chosen = set(owners)
        curves = tuple(cid for cid, c in document.curves.items() if _owner(c.target) in chosen)
        tracks = tuple(tid for tid, t in document.rotation_tracks.items() if _owner(t.target) in chosen)
        return Scope(curves, tracks, None, f"the channels of {len(owners)} selected "
                                           f"{'bone' if sel.bones else 'object'}{'s' * (len(owners) != 1)}")
    return Scope(tuple(document.curves), tuple(document.rotation_tracks), None, "every channel")


def reduce_keys(ctx: EditorContext, error: float, *, angle_deg: float | None = None,
                relative: bool = False) -> ReduceReport:
    """Key ▸ Reduce: one undo step; returns the report."""
    scope = mocap_scope(ctx)
    patch, report = reduce_patch(ctx.document, error, angle_deg=angle_deg, relative=relative,
                                 curve_ids=scope.curve_ids, track_ids=scope.track_ids, key_ids=scope.key_ids)
    push_patch(ctx.undo_stack, ctx.document, patch, "Reduce Keys")
    return report


def smoothed(document: Document, scope: Scope, settings: dict) -> dict:
    """The patch smoothing ``scope`` with the dialog's ``settings`` (method, cutoff_hz, order, sigma_frames)."""
    patch, _locked = smooth_patch(document, curve_ids=scope.curve_ids, track_ids=scope.track_ids,
                                  key_ids=scope.key_ids, **settings)
    return patch


def smooth_preview(ctx: EditorContext, settings: dict) -> dict:
    """The smoothed curves by id (what the curve editor previews before Smooth is applied)."""
    patch = smoothed(ctx.document, mocap_scope(ctx), settings)
    return {cid: c for (collection, cid), c in patch.items() if collection == "curves"}


def smooth_keys(ctx: EditorContext, settings: dict) -> int:
    """Key ▸ Smooth: one undo step; returns how many channels changed."""
    patch = smoothed(ctx.document, mocap_scope(ctx), settings)
    push_patch(ctx.undo_stack, ctx.document, patch, "Smooth Keys")
    return len(patch)


def clean(ctx: EditorContext, tolerance: float, *, channels: bool) -> CleanReport:
    """Key ▸ Clean Keys (``channels=False``) / Clean Channels: one undo step; returns the report."""
    scope = mocap_scope(ctx)
    patch, report = clean_patch(ctx.document, tolerance, curve_ids=scope.curve_ids, track_ids=scope.track_ids,
                                channels=channels)
    push_patch(ctx.undo_stack, ctx.document, patch, "Clean Channels" if channels else "Clean Keys")
    return report


def bake_objects(ctx: EditorContext) -> tuple[str, ...]:
    """What Bake bakes: the selected objects (the armatures of selected bones), else every object
    something moves (a follow-path binding, strips, IK)."""
    sel, document = ctx.selection, ctx.document
    chosen = list(dict.fromkeys([a for a, _ in sel.bones] + list(sel.objects)))
    if chosen:
        return tuple(chosen)
    moved = []
    for oid, obj in document.objects.items():
        anim = obj.data.get("animation") or {}
        bones = (obj.data.get("armature") or {}).get("bones", ()) if obj.kind == "armature" else ()
        if "follow_path" in obj.data or anim.get("strips") or any(isinstance(b, dict) and b.get("ik") for b in bones):
            moved.append(oid)
    return tuple(moved)


def bake(ctx: EditorContext, frame_start: int, frame_end: int, *, step: int = 1,
         reduce_error: float | None = None):
    """Key ▸ Bake: one undo step; returns (objects baked, stats)."""
    objects = bake_objects(ctx)
    if not objects:
        return (), None
    patch, stats = bake_patch(ctx.document, objects, frame_start, frame_end, step=step, reduce_error=reduce_error)
    push_patch(ctx.undo_stack, ctx.document, patch, "Bake")
    return objects, stats


__all__ = ["Scope", "bake", "bake_objects", "clean", "mocap_scope", "reduce_keys", "smooth_keys", "smooth_preview",
           "smoothed"]
