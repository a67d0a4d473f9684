"""Build ``examples/texture_demo.animproj``: animated textures — cheap, flexible, but flat.

Run ``python examples/make_texture_demo.py [OUT]``; the images go to ``textures/`` beside OUT.
- ``fireball``: an explosion flipbook on a billboard — 16 frames (4 × 4 atlas of 64 px, drawn
  here from seeded value noise) of a fireball that swells, burns out and turns to smoke, played at
  its own 12 fps, looping, blended additively (fire only adds light) and cross-faded between frames;
- ``fireball_pixel``: the same atlas as pixel art — nearest filtering, no frame blending — so the
  frames switch crisply (compare the two in slow motion);
- ``sea``: a plane (just below the grid) whose wave texture scrolls (``uv_offset`` keyed, linear, cycling) and repeats
  six times across (``uv_scale``); lit, like any mesh;
- ``sky``: a big sphere seen from inside, unlit, whose clouds drift round, slowly;
- ``face``: a face texture swap on a plane — a 2-frame atlas (eyes open, eyes shut) with hand-timed
  ``flipbook_frame`` keys (constant interpolation): it blinks twice;
- ``cube``: a lit cube beside the fireball. Orbit the camera: the cube turns its faces and its
  shading changes, while the fireball always shows the same flat picture — the animation carries
  no perspective and no lighting of its own, which is what makes it cheap.
The script is deterministic (fixed seeds, arithmetic only): rerunning it gives the same bytes.
Copy it to make your own flipbooks: it uses only the public model and io API.
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

import numpy as np

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Asset, Document
from animeditor.core.scene_object import SceneObject
from animeditor.io.project.save import save_project
from animeditor.io.media.textures import write_png

FPS = 24.0
FRAME_END = 96
FRAME_PX = 64


def _value_noise(rng: np.random.Generator, size_px: int, cells: int) -> np.ndarray:
    """A (size, size) tileable noise in [0, 1]: random values on a cells × cells lattice, smoothly
    interpolated (smoothstep weights: arithmetic only, so every machine gives the same bits)."""
    lattice = rng.random((cells, cells))
    t = np.arange(size_px) * (cells / size_px)
    i = t.astype(np.int64)
    f = t - i
    f = f * f * (3.0 - 2.0 * f)
    i0, i1 = i % cells, (i + 1) % cells
    rows = lattice[i0][:, None, :] * (1 - f)[:, None, None] + lattice[i1][:, None, :] * f[:, None, None]
    out = rows[:, 0, i0] * (1 - f)[None, :] + rows[:, 0, i1] * f[None, :]
    return out


def _smoothstep(edge0: float, edge1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - edge0) / (edge1 - edge0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _to_u8(rgba: np.ndarray) -> np.ndarray:
    return np.floor(np.clip(rgba, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)


def explosion_atlas(frames: int = 16, cols: int = 4) -> np.ndarray:
    """Returns the (256, 256, 4) uint8 atlas: a fireball that swells, burns out and turns to smoke."""
    rng = np.random.default_rng(20240611)
    noise = 0.5 * _value_noise(rng, FRAME_PX, 4) + 0.3 * _value_noise(rng, FRAME_PX, 8) \
        + 0.2 * _value_noise(rng, FRAME_PX, 16)
    later = 0.6 * _value_noise(rng, FRAME_PX, 6) + 0.4 * _value_noise(rng, FRAME_PX, 12)   # the rim boils into this
    y, x = np.mgrid[0:FRAME_PX, 0:FRAME_PX] + 0.5
    r = np.sqrt((x - FRAME_PX / 2) ** 2 + (y - FRAME_PX / 2) ** 2) / (FRAME_PX / 2)   # 0 centre, 1 edge
    rows = -(-frames // cols)
    atlas = np.zeros((rows * FRAME_PX, cols * FRAME_PX, 4))
    for k in range(frames):
        age = k / (frames - 1)                              # 0 flash .. 1 smoke
        radius = 0.3 + 0.62 * math.sqrt(age)                 # swells fast, then slows
        rim = noise * (1.0 - age) + later * age
        edge = radius * (0.7 + 0.5 * rim)                    # a ragged rim that boils as it grows
        depth = np.clip(1.0 - r / edge, 0.0, 1.0)            # 1 at the centre, 0 on the rim
        body = _smoothstep(0.0, 0.35, depth)
        heat = body * (1.0 - 0.8 * age) * (0.45 + 0.8 * noise + 0.5 * depth)   # cools as it grows
        fire = np.stack([np.clip(2.0 * heat, 0, 1), np.clip(1.8 * heat - 0.45, 0, 1),
                         np.clip(2.5 * heat - 1.6, 0, 1)], axis=-1)
        smoke = np.full(fire.shape, 0.25) * (0.6 + 0.8 * noise[..., None])
        smokiness = _smoothstep(0.3, 1.0, age)
        rgb = fire * (1.0 - smokiness) + smoke * smokiness
        alpha = body * (1.0 - 0.8 * age * math.sqrt(age))
        row, col = divmod(k, cols)
        cell = atlas[row * FRAME_PX:(row + 1) * FRAME_PX, col * FRAME_PX:(col + 1) * FRAME_PX]
        cell[..., :3], cell[..., 3] = rgb, alpha
    return _to_u8(atlas)


def face_atlas() -> np.ndarray:
    """Returns the (64, 128, 4) uint8 2-frame atlas: a smiling face, eyes open, then eyes shut."""
    y, x = np.mgrid[0:FRAME_PX, 0:FRAME_PX] + 0.5
    u, v = (x - 32) / 28, (y - 32) / 28                      # v down, as the image's rows run
    face = (u * u + v * v) <= 1.0
    mouth = (np.abs(np.sqrt(u * u + (v + 0.15) ** 2) - 0.55) < 0.07) & (v > 0.2)
    frames = []
    for eyes_open in (True, False):
        rgba = np.zeros((FRAME_PX, FRAME_PX, 4))
        rgba[face] = (1.0, 0.82, 0.25, 1.0)
        for eye_u in (-0.38, 0.38):
            if eyes_open:
                eye = ((u - eye_u) ** 2 / 0.012 + (v + 0.3) ** 2 / 0.03) <= 1.0
            else:
                eye = (np.abs(v + 0.3) < 0.04) & (np.abs(u - eye_u) < 0.16)
            rgba[eye] = (0.15, 0.1, 0.05, 1.0)
        rgba[mouth] = (0.55, 0.15, 0.1, 1.0)
        frames.append(rgba)
    return _to_u8(np.concatenate(frames, axis=1))


def sea_texture() -> np.ndarray:
    """Returns a (64, 64, 4) uint8 tileable wave pattern, opaque."""
    rng = np.random.default_rng(7)
    n = 0.65 * _value_noise(rng, FRAME_PX, 4) + 0.35 * _value_noise(rng, FRAME_PX, 16)
    crest = _smoothstep(0.55, 0.8, n)
    rgb = np.stack([0.05 + 0.5 * crest, 0.25 + 0.5 * crest, 0.45 + 0.45 * crest], axis=-1)
    return _to_u8(np.concatenate([rgb, np.ones((FRAME_PX, FRAME_PX, 1))], axis=-1))


def sky_texture() -> np.ndarray:
    """Returns a (64, 128, 4) uint8 sky for the inside of a sphere, tileable left to right: deep blue
    at the top row (the zenith), clouds thinning towards the middle row (the horizon), haze below."""
    rng = np.random.default_rng(11)
    wide = np.concatenate([_value_noise(rng, FRAME_PX, 4)] * 2, axis=1) * 0.6 \
        + np.concatenate([_value_noise(rng, FRAME_PX, 8)] * 2, axis=1) * 0.4
    height = np.clip((np.arange(FRAME_PX) / (FRAME_PX / 2 - 1))[:, None], 0.0, 1.0) * np.ones((1, 2 * FRAME_PX))
    blue = np.stack([0.12 + 0.45 * height, 0.3 + 0.4 * height, 0.8 + 0.15 * height], axis=-1)   # 0 zenith .. 1 horizon
    cloud = (_smoothstep(0.45, 0.7, wide) * (1.0 - _smoothstep(0.85, 1.0, height)))[..., None]
    rgb = blue * (1 - cloud) + cloud * 0.97
    return _to_u8(np.concatenate([rgb, np.ones(height.shape + (1,))], axis=-1))


def _relative(path: Path, project_dir: Path) -> str:
    return Path(os.path.relpath(path, project_dir)).as_posix()


def _linear(target: str, points, **settings) -> Curve:
    return Curve.from_keys(target, [Key(f"k{i}", frame / FPS, value, interp="linear")
                                    for i, (frame, value) in enumerate(points)], **settings)


def _explosion_billboard(name: str, location, asset: str, **flipbook) -> SceneObject:
    return SceneObject(name, kind="billboard", properties={"location": location, "color": (1.0, 1.0, 1.0, 1.0)},
                       data={"texture": {"asset": asset, "blend_mode": "additive"},
                             "billboard": {"mode": "spherical", "size": [2.5, 2.5]},
                             "flipbook": {"fps": 12.0, "start_time_s": 0.0, "loop": "loop", **flipbook}})


def add_texture_to_showcase(doc: Document, assets_dir: str | os.PathLike) -> None:
    """Add a small explosion flipbook billboard (``texture_fireball``) and its atlas to ``doc``.

    The atlas is written to ``assets_dir``/explosion.png; the asset's path is relative to the
    folder of ``doc.path`` when the document has one, else to the folder that holds ``assets_dir``
    (where the caller then saves the project).
    """
    assets_dir = Path(assets_dir)
    assets_dir.mkdir(parents=True, exist_ok=True)
    png = assets_dir / "explosion.png"
    write_png(explosion_atlas(), png)
    project_dir = doc.path.parent if doc.path is not None else assets_dir.parent
    doc.apply_patch({
        ("assets", "explosion"): Asset("image", _relative(png, project_dir), {"rows": 4, "cols": 4}),
        ("objects", "texture_fireball"): SceneObject(
            "Fireball", kind="billboard", properties={"location": (-2.5, 1.4, -2.5), "color": (1.0, 1.0, 1.0, 1.0)},
            data={"texture": {"asset": "explosion", "blend_mode": "additive"},
                  "billboard": {"mode": "spherical", "size": [1.8, 1.8]},
                  "flipbook": {"fps": 12.0, "loop": "loop"}}),
    })


def build_texture_demo(project_dir: Path) -> Document:
    """The demo document; its images are written to ``project_dir``/textures."""
    textures = project_dir / "textures"
    textures.mkdir(parents=True, exist_ok=True)
    images = {"explosion": explosion_atlas(), "face": face_atlas(), "sea": sea_texture(), "sky": sky_texture()}
    for name, pixels in images.items():
        write_png(pixels, textures / f"{name}.png")
    doc = Document(fps=FPS, frame_start=0, frame_end=FRAME_END)
    path = {name: _relative(textures / f"{name}.png", project_dir) for name in images}
    doc.apply_patch({
        ("assets", "explosion"): Asset("image", path["explosion"], {"rows": 4, "cols": 4}),
        # The same picture as pixel art: a second asset, filtered nearest.
        ("assets", "explosion_pixel"): Asset("image", path["explosion"], {"rows": 4, "cols": 4, "filter": "nearest"}),
        ("assets", "face"): Asset("image", path["face"], {"rows": 1, "cols": 2}),
        ("assets", "sea"): Asset("image", path["sea"]),
        ("assets", "sky"): Asset("image", path["sky"]),
    })
    upright = (math.pi / 2, 0.0, 0.0)   # the XZ plane primitive stood up to face +Z
    doc.apply_patch({
        ("objects", "sea"): SceneObject("Sea", kind="mesh", properties={
            "location": (0.0, -0.02, 0.0), "scale": (90.0, 1.0, 90.0), "color": (1.0, 1.0, 1.0, 1.0),
            "uv_scale": (20.0, 20.0)},
            data={"mesh": {"primitive": "plane", "size": 1.0}, "texture": {"asset": "sea", "wrap": "repeat"}}),
        # The sky: a big sphere seen from inside (faces are not culled), its texture four times round.
        ("objects", "sky"): SceneObject("Sky", kind="mesh", properties={
            "scale": (45.0, 45.0, 45.0), "color": (1.0, 1.0, 1.0, 1.0), "uv_scale": (4.0, 1.0)},
            data={"mesh": {"primitive": "uv_sphere", "radius": 1.0},
                  "texture": {"asset": "sky", "wrap": "repeat", "lit": False}}),
        ("objects", "fireball"): _explosion_billboard("Fireball", (0.0, 1.6, 0.0), "explosion"),
        ("objects", "fireball_pixel"): _explosion_billboard("Fireball (pixel art)", (3.2, 1.6, 0.0), "explosion_pixel",
                                                            blend_frames=False, loop="ping_pong"),
        ("objects", "face"): SceneObject("Face", kind="mesh", properties={
            "location": (-3.2, 1.6, 0.0), "rotation_euler": upright, "scale": (2.0, 1.0, 2.0),
            "color": (1.0, 1.0, 1.0, 1.0)},
            data={"mesh": {"primitive": "plane", "size": 1.0},
                  "texture": {"asset": "face", "wrap": "clamp", "blend_mode": "alpha", "lit": False},
                  "flipbook": {"timing": "flipbook_frame", "loop": "once", "blend_frames": False}}),
        ("objects", "cube"): SceneObject("Cube", kind="mesh", properties={
            "location": (1.6, 0.8, 1.2), "rotation_euler": (0.0, math.radians(30), 0.0),
            "scale": (0.8, 0.8, 0.8), "color": (0.85, 0.45, 0.2, 1.0)},
            data={"mesh": {"primitive": "cube", "size": 1.0}}),
    })
    # Eyes shut for four frames, twice: hand-timed frames on constant keys.
    blink = Curve.from_keys("face/flipbook_frame", [
        Key(f"k{i}", frame / FPS, value, interp="constant")
        for i, (frame, value) in enumerate([(0, 0.0), (30, 1.0), (34, 0.0), (70, 1.0), (73, 0.0)])])
    curves = {
        "sea_scroll": _linear("sea/uv_offset[0]", [(0, 0.0), (FRAME_END, 2.0)],
                              extrapolation_before="cycle_offset", extrapolation_after="cycle_offset"),
        "sea_swell": _linear("sea/uv_offset[1]", [(0, 0.0), (FRAME_END, 0.25)],
                             extrapolation_before="cycle_offset", extrapolation_after="cycle_offset"),
        "sky_drift": _linear("sky/uv_offset[0]", [(0, 0.0), (FRAME_END, -0.1)],
                             extrapolation_before="cycle_offset", extrapolation_after="cycle_offset"),
        "face_blink": blink,
    }
    doc.apply_patch({("curves", cid): c for cid, c in curves.items()})
    doc.view = {"camera": {"target": [0.0, 2.2, 0.0], "distance": 11.0, "yaw_deg": 20.0, "pitch_deg": 8.0}}
    return doc


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent / "texture_demo.animproj"
    doc = build_texture_demo(out.resolve().parent)
    save_project(doc, out)
    print(f"wrote {out} and its images in {out.parent / 'textures'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
