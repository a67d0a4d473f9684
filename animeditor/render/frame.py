"""RenderFrame: everything one viewport image needs, as plain values (pure numpy, no GL).

``build_frame`` makes one from a document; ``render.gl.Renderer.draw`` turns one into pixels. Keeping
the draw list a value means the GUI viewport holds no math and tests can check what would be drawn
without a GL context.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from animeditor.core.mesh.mesh import Mesh
from animeditor.render.camera import Camera
from animeditor.render.morph_draw import StateMorph, TargetMorph
from animeditor.render.skin_draw import SkinBinding
from animeditor.render.texture_draw import BillboardBatch, TextureBinding

GRID_COLOR = (0.38, 0.38, 0.38, 1.0)
GRID_MAJOR_COLOR = (0.48, 0.48, 0.48, 1.0)
AXIS_COLORS = ((0.90, 0.22, 0.24, 1.0), (0.36, 0.80, 0.24, 1.0), (0.22, 0.45, 0.95, 1.0))  # X red, Y green, Z blue
DEFAULT_BACKGROUND = (0.16, 0.16, 0.17, 1.0)


def _frozen(name: str, value: object, dtype: type, width: int | None = None, shape: tuple | None = None) -> np.ndarray:
    """A read-only copy of ``value``; an array that is already read-only and owns its memory is reused,
    so draws built from the same arrays keep their identity (the GPU side's "unchanged" test)."""
    reusable = (isinstance(value, np.ndarray) and value.dtype == dtype and not value.flags.writeable
                and value.base is None and value.flags.c_contiguous)
    array = value if reusable else np.array(value, dtype=dtype)
    if shape is not None and array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}; got {array.shape}")
    if width is not None and (array.ndim != 2 or array.shape[1] != width):
        raise ValueError(f"{name} must have shape (n, {width}); got {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError(f"{name} contains NaN or infinite values")
    if array.flags.writeable:
        array.flags.writeable = False
    return array


@dataclass(frozen=True, slots=True, eq=False)
class MeshDraw:
    """One mesh instance to draw.

    world_matrix: (4, 4) object-to-world. color: (4,) RGBA in 0..1. ``lit`` selects the Blinn-Phong
    material (else flat ``color``); ``flat_shading`` uses face normals instead of vertex normals.

    The GPU keeps one set of buffers per ``cache_key`` (``mesh_key`` if given, else the mesh's uid)
    and re-uploads a buffer only when the array in that slot is a different object than last
    frame, so a per-object key plus a new Mesh sharing the unchanged arrays (as a morph does)
    re-uploads just the positions and normals.

    ``morph``: blend shapes or keyed states applied on the GPU (or the CPU) when drawn; ``mesh`` is
    then the undeformed shape, for bounds and picking (render.morph_draw).

    ``texture``: an image seen through the mesh's uvs (flipbook frame, UV transform; render.texture_draw).

    ``skin``: joint transforms and per-vertex joints/weights applied on the GPU (render.skin_draw); the
    mesh is then the unskinned one (after any morph) and ``world_matrix`` the identity (scene space).

    ``vertex_colors``: (n, 4) float32 RGBA per vertex replacing ``color`` (the weight view, bones).
    """

    object_id: str
    mesh: Mesh
    world_matrix: np.ndarray = field(default_factory=lambda: np.eye(4))
    color: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)
    lit: bool = True
    selected: bool = False
    flat_shading: bool = False
    mesh_key: str | None = None
    morph: TargetMorph | StateMorph | None = None
    texture: TextureBinding | None = None
    skin: SkinBinding | None = None
    vertex_colors: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.texture is not None and not isinstance(self.texture, TextureBinding):
            raise TypeError(f"MeshDraw {self.object_id!r}: texture must be a TextureBinding; "
                            f"got {type(self.texture).__name__}")
        if self.morph is not None and not isinstance(self.morph, (TargetMorph, StateMorph)):
            raise TypeError(f"MeshDraw {self.object_id!r}: morph must be a TargetMorph or StateMorph; "
                            f"got {type(self.morph).__name__}")
        if not isinstance(self.mesh, Mesh):
            raise TypeError(f"MeshDraw {self.object_id!r}: mesh must be a Mesh; got {type(self.mesh).__name__}")
        object.__setattr__(self, "world_matrix", _frozen(
            f"MeshDraw {self.object_id!r} world_matrix", self.world_matrix, np.float64, shape=(4, 4)))
        n = self.mesh.positions.shape[0]
        if self.skin is not None:
            if not isinstance(self.skin, SkinBinding):
                raise TypeError(f"MeshDraw {self.object_id!r}: skin must be a SkinBinding; "
                                f"got {type(self.skin).__name__}")
            if self.skin.vertex_count != n:
                raise ValueError(f"MeshDraw {self.object_id!r}: skin has {self.skin.vertex_count} vertices; "
                                 f"its mesh has {n}")
        if self.vertex_colors is not None:
            colors = _frozen(f"MeshDraw {self.object_id!r} vertex_colors", self.vertex_colors, np.float32,
                             shape=(n, 4))
            object.__setattr__(self, "vertex_colors", colors)
        object.__setattr__(self, "color", _rgba(f"MeshDraw {self.object_id!r} color", self.color))

    @property
    def cache_key(self) -> str | int:
        return self.mesh_key if self.mesh_key is not None else self.mesh.uid


@dataclass(frozen=True, slots=True, eq=False)
class LineDraw:
    """Line segments (``mode="lines"``: pairs of points) or a polyline (``"line_strip"``).

    positions: (n, 3) float32 world points. colors: (n, 4) float32 RGBA per point. width_px: screen
    width. ``on_top`` draws without depth testing (for overlays that must stay visible).
    """

    positions: np.ndarray
    colors: np.ndarray
    mode: Literal["lines", "line_strip"] = "lines"
    width_px: float = 1.0
    on_top: bool = False

    def __post_init__(self) -> None:
        positions = _frozen("LineDraw positions", self.positions, np.float32, width=3)
        colors = _frozen("LineDraw colors", self.colors, np.float32, width=4)
        if len(colors) != len(positions):
            raise ValueError(f"LineDraw has {len(positions)} positions but {len(colors)} colors; expected one per point")
        if self.mode not in ("lines", "line_strip"):
            raise ValueError(f"LineDraw mode must be 'lines' or 'line_strip'; got {self.mode!r}")
        if self.mode == "lines" and len(positions) % 2:
            raise ValueError(f"LineDraw mode 'lines' needs an even number of points; got {len(positions)}")
        if not self.width_px > 0:
            raise ValueError(f"LineDraw width_px must be > 0; got {self.width_px!r}")
        object.__setattr__(self, "positions", positions)
        object.__setattr__(self, "colors", colors)


@dataclass(frozen=True, slots=True, eq=False)
class PointDraw:
    """Round points (keyframe dots on motion paths, pivots).

    positions: (n, 3) float32. colors: (n, 4) float32 RGBA. size_px: diameter on screen.
    """

    positions: np.ndarray
    colors: np.ndarray
    size_px: float = 6.0
    on_top: bool = False

    def __post_init__(self) -> None:
        positions = _frozen("PointDraw positions", self.positions, np.float32, width=3)
        colors = _frozen("PointDraw colors", self.colors, np.float32, width=4)
        if len(colors) != len(positions):
            raise ValueError(f"PointDraw has {len(positions)} positions but {len(colors)} colors; expected one per point")
        if not self.size_px > 0:
            raise ValueError(f"PointDraw size_px must be > 0; got {self.size_px!r}")
        object.__setattr__(self, "positions", positions)
        object.__setattr__(self, "colors", colors)


@dataclass(frozen=True, slots=True, eq=False)
class RenderFrame:
    """One viewport image: camera, meshes, overlay lines and points, background, grid and axes.

    The grid (``grid_size`` wide, lines every ``grid_step``) lies in the XZ plane through the origin.
    ``problems``: messages about what could not be drawn as asked (a missing mesh file), for the UI.
    ``billboards``: camera-facing textured quads, one instanced batch per atlas (render.texture_draw).
    ``ghosts``: translucent onion-skin draws of an object at other times (render.onion; viewport only),
    drawn with the transparent meshes.
    """

    camera: Camera
    meshes: tuple[MeshDraw, ...] = ()
    lines: tuple[LineDraw, ...] = ()
    points: tuple[PointDraw, ...] = ()
    background: tuple[float, float, float, float] = DEFAULT_BACKGROUND
    show_grid: bool = True
    show_axes: bool = True
    grid_size: float = 20.0
    grid_step: float = 1.0
    axes_length: float = 1.5
    problems: tuple[str, ...] = ()
    billboards: tuple[BillboardBatch, ...] = ()
    ghosts: tuple[MeshDraw, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "problems", tuple(self.problems))
        for name, kind in (("meshes", MeshDraw), ("lines", LineDraw), ("points", PointDraw),
                           ("billboards", BillboardBatch), ("ghosts", MeshDraw)):
            items = tuple(getattr(self, name))
            for item in items:
                if not isinstance(item, kind):
                    raise TypeError(f"RenderFrame.{name} must hold {kind.__name__}; got {type(item).__name__}")
            object.__setattr__(self, name, items)
        object.__setattr__(self, "background", _rgba("RenderFrame background", self.background))


def _rgba(name: str, value: object) -> tuple[float, float, float, float]:
    # Plain Python: this runs for every mesh of every frame, where numpy's per-call overhead shows.
    try:
        rgba = tuple(float(c) for c in value)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        rgba = ()
    if len(rgba) != 4 or not all(0.0 <= c <= 1.0 for c in rgba):   # NaN fails the comparison too
        raise ValueError(f"{name} must be 4 numbers in [0, 1] (RGBA); got {value!r}")
    return rgba  # type: ignore[return-value]


def grid_lines(size: float = 20.0, step: float = 1.0, major_every: int = 10) -> LineDraw:
    """A size x size ground grid in the XZ plane, centred on the origin, with a line every ``step``.

    Every ``major_every``-th line is drawn brighter.
    """
    if not (size > 0 and step > 0):
        raise ValueError(f"grid size and step must be > 0; got size={size!r}, step={step!r}")
    count = int(np.floor(size / 2.0 / step + 1e-9))
    if count > 10_000:
        raise ValueError(f"grid of size {size} with step {step} would need {2 * count + 1} lines per axis; max 20001")
    offsets = np.arange(-count, count + 1) * step
    half = size / 2.0
    n = len(offsets)
    along_x = np.zeros((n, 2, 3))
    along_x[:, :, 0] = (-half, half)
    along_x[:, :, 2] = offsets[:, None]
    along_z = along_x[:, :, [2, 1, 0]]
    positions = np.concatenate([along_x, along_z]).reshape(-1, 3)
    major = (np.abs(np.arange(-count, count + 1)) % max(1, major_every)) == 0
    colors = np.where(np.tile(np.repeat(major, 2), 2)[:, None], GRID_MAJOR_COLOR, GRID_COLOR)
    return LineDraw(positions, colors, "lines", 1.0)


def axes_lines(length: float = 1.5) -> LineDraw:
    """The world axes from the origin: X red, Y green, Z blue, each ``length`` long."""
    if not length > 0:
        raise ValueError(f"axes length must be > 0; got {length!r}")
    positions = np.zeros((6, 3))
    positions[[1, 3, 5], [0, 1, 2]] = length
    colors = np.repeat(np.array(AXIS_COLORS), 2, axis=0)
    return LineDraw(positions, colors, "lines", 2.0)
