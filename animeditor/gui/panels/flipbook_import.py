"""Importing flipbooks: an animated GIF/APNG or a numbered image sequence becomes an atlas PNG, an
image asset that cuts it into frames and a billboard that plays it (one undo step).

File ▸ Import Image… and drag & drop call :func:`import_images` (through ``FileActions``): a still
image is registered as a plain asset, as before; an animated file, or several files named alike but
for a frame number (``fire_001.png``, ``fire_002.png``...), is packed. The atlas is written to
``textures/`` beside the project (beside the images while the project is unsaved) and stays on disk
when the import is undone, like any file the user made.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Callable, Sequence


from animeditor.core.document import Asset, Document
from animeditor.core.texture.flipbook import Flipbook
from animeditor.core.scene_object import SceneObject
from animeditor.gui.commands import push_patch
from animeditor.gui.context import EditorContext
from animeditor.gui.object_commands import add_image_asset
from animeditor.io.media.textures import DEFAULT_MAX_TEXTURE_SIZE_PX, TextureError, image_frame_count, import_flipbook

DEFAULT_FPS = 12.0
_NUMBERED = re.compile(r"^(?P<stem>.*?)(?P<number>\d+)$")


def is_animated_image(path: str | os.PathLike) -> bool:
    """Whether ``path`` is an image with more than one frame (False for anything unreadable)."""
    try:
        return image_frame_count(path) > 1
    except TextureError:
        return False


def sequence_groups(paths: Sequence[str | os.PathLike]) -> list[list[Path]]:
    """Group files that differ only by a trailing frame number (same folder, stem and suffix) into
    sequences in numeric order; every other file is a group of its own. Groups keep the order of
    their first file."""
    groups: dict[tuple, list[tuple[int, Path]]] = {}
    for index, p in enumerate(Path(p) for p in paths):
        m = _NUMBERED.match(p.stem)
        key = (str(p.parent), m.group("stem"), p.suffix.lower()) if m else ("single", index)
        groups.setdefault(key, []).append((int(m.group("number")) if m else 0, p))
    out = []
    for key, members in groups.items():
        if key[0] != "single" and len(members) == 1:
            out.append([members[0][1]])
        else:
            out.append([p for _n, p in sorted(members, key=lambda m: (m[0], m[1].name))])
    return out


def _atlas_path(document: Document, first: Path) -> Path:
    folder = document.path.parent / "textures" if document.path is not None else first.parent
    stem = _NUMBERED.match(first.stem).group("stem").rstrip("_-. ") if _NUMBERED.match(first.stem) else first.stem
    candidate = folder / f"{stem or 'flipbook'}_atlas.png"
    i = 1
    while candidate.exists():
        candidate = folder / f"{stem or 'flipbook'}_atlas.{i:03d}.png"
        i += 1
    return candidate


def _relative(document: Document, path: Path) -> str:
    return document.asset_path_for(path)


def import_flipbook_files(ctx: EditorContext, paths: Sequence[str | os.PathLike], *,
                          max_size_px: int = DEFAULT_MAX_TEXTURE_SIZE_PX) -> tuple[str, str, tuple[str, ...]]:
    """Pack ``paths`` (one animated file, or a sequence in order) into an atlas and add an image asset
    and a billboard playing it, as one undo step. Returns (asset id, object id, warnings).

    Raises TextureError for files that cannot be read or frames of different sizes.
    """
    document, stack = ctx.document, ctx.undo_stack
    paths = [Path(p) for p in paths]
    atlas = _atlas_path(document, paths[0])
    atlas.parent.mkdir(parents=True, exist_ok=True)
    result = import_flipbook(paths, atlas, max_size_px=max_size_px)
    stem = atlas.stem.removesuffix("_atlas") or "flipbook"
    asset_id = document.new_id("assets", stem)
    object_id = document.new_id("objects", stem)
    taken = {o.name for o in document.objects.values()}
    name = stem if stem not in taken else object_id
    frame_w, frame_h = result.frame_size_px
    flipbook = Flipbook(fps=float(round(result.fps_hint, 3)) if result.fps_hint else DEFAULT_FPS)
    obj = SceneObject(name, kind="billboard", properties={"location": (0.0, 1.0, 0.0), "color": (1.0, 1.0, 1.0, 1.0)},
                      data={"texture": {"asset": asset_id, "blend_mode": "alpha"},
                            "billboard": {"mode": "spherical", "size": [round(2.0 * frame_w / frame_h, 4), 2.0]},
                            "flipbook": flipbook.to_mapping()})
    push_patch(stack, document, {("assets", asset_id): Asset("image", _relative(document, atlas), result.settings),
                                 ("objects", object_id): obj},
               f"Import flipbook {paths[0].name}" + (f" (+{len(paths) - 1} frames)" if len(paths) > 1 else ""))
    return asset_id, object_id, result.warnings


def import_images(ctx: EditorContext, paths: Sequence[str | os.PathLike],
                  show_error: Callable[[str, str], None], *,
                  max_size_px: int = DEFAULT_MAX_TEXTURE_SIZE_PX) -> list[str]:
    """Import image files: sequences and animated files as flipbook billboards, still images as
    plain assets. Errors and warnings go to ``show_error(title, text)``. Returns the new object ids
    (flipbooks) and asset ids (still images)."""
    made = []
    for group in sequence_groups(paths):
        if len(group) == 1 and not is_animated_image(group[0]):
            made.append(add_image_asset(ctx, group[0]))
            continue
        try:
            _asset, object_id, warnings = import_flipbook_files(ctx, group, max_size_px=max_size_px)
        except TextureError as exc:
            show_error("Could not import flipbook", f"{exc}. Nothing was added.")
            continue
        if warnings:
            show_error("Flipbook imported with changes", "\n".join(warnings))
        made.append(object_id)
    return made


def import_flipbook_into(window, paths: Sequence[str | os.PathLike]) -> tuple[str, str] | None:
    """What File ▸ Import does with an animated image or a sequence: import it into the window's
    document, select the new billboard, report problems with ``window.file_actions.show_error``.
    Returns (asset id, object id), or None when nothing was imported."""
    show_error = window.file_actions.show_error
    try:
        asset_id, object_id, warnings = import_flipbook_files(window.editor_context, paths)
    except TextureError as exc:
        show_error("Could not import flipbook", f"{exc}. Nothing was added.")
        return None
    if warnings:
        show_error("Flipbook imported with changes", "\n".join(warnings))
    window.selection.select_objects([object_id])
    return asset_id, object_id


__all__ = ["import_flipbook_files", "import_flipbook_into", "import_images", "is_animated_image", "sequence_groups"]
