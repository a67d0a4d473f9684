"""Morphs on the GPU: the vertices the GPU path computes (read back with transform feedback) equal the
CPU path's numpy blend, and rendered frames show the morph where camera geometry says they must."""

import math

import numpy as np
import pytest

from animeditor.core.document import Asset, Document
from animeditor.core.mesh.morph import build_morph_targets
from animeditor.core.mesh.morph_objects import TargetSpec, morph_mesh_object, morph_sequence_object, weight_curve
from animeditor.core.mesh.morph_sequence import build_morph_states, state_blend, state_keys
from animeditor.core.mesh.morph_shapes import make_morph_shape
from animeditor.render.build import build_frame
from animeditor.render.camera import Camera
from animeditor.render.frame import MeshDraw, RenderFrame
from animeditor.render.morph_draw import StateMorph, TargetMorph

pytestmark = pytest.mark.gl

NAMES = ("smile", "blink", "puff")
BACKGROUND = (0.2, 0.4, 0.6, 1.0)
BACKGROUND_U8 = [51, 102, 153, 255]
RED = (1.0, 0.0, 0.0, 1.0)
CAMERA = Camera.from_look_at((0.0, 0.0, 3.2), (0.0, 0.0, 0.0), math.radians(60))
FACE_AXES = np.array([0.92, 1.08, 0.95])   # the face blob's ellipsoid (core.mesh.morph_shapes)


@pytest.fixture(scope="module")
def face():
    base = make_morph_shape("face")
    return base, build_morph_targets(base, [(n, make_morph_shape(f"face_{n}")) for n in NAMES])


@pytest.fixture(scope="module")
def states():
    return build_morph_states([(n, make_morph_shape(n)) for n in ("sphere", "cube", "star")])


@pytest.fixture
def morphs(renderer):
    return renderer.morphs


def _draw(morph, mesh, **kw) -> MeshDraw:
    return MeshDraw("m", mesh, np.eye(4), kw.pop("color", RED), lit=kw.pop("lit", False), mesh_key="m", morph=morph, **kw)


@pytest.mark.parametrize("normals", ["blend", "recompute"])
@pytest.mark.parametrize("weights", [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.3, -0.5, 0.9), (-2.0, 4.0, 0.25)])
def test_gpu_vertices_read_back_by_transform_feedback_equal_the_cpu_blend(face, morphs, normals, weights):
    base, targets = face
    morph = TargetMorph(targets, np.array(weights), normals)
    gpu_positions, gpu_normals = morphs.feedback(_draw(morph, base))
    cpu_positions, cpu_normals = morph.cpu_blend()
    np.testing.assert_allclose(gpu_positions, cpu_positions, rtol=0, atol=1e-5)
    np.testing.assert_allclose(gpu_normals, cpu_normals, rtol=0, atol=1e-5)


def test_forty_targets_on_the_gpu_equal_the_cpu(morphs):
    base = make_morph_shape("sphere", segments=24, rings=12)
    rng = np.random.default_rng(7)
    targets = [(f"t{i}", type(base)(base.positions + rng.normal(0, 0.1, base.positions.shape), base.normals,
                                     base.uvs, base.faces)) for i in range(40)]
    morph = TargetMorph(build_morph_targets(base, targets), rng.uniform(-1, 1, 40))
    gpu_positions, gpu_normals = morphs.feedback(_draw(morph, base))
    cpu_positions, cpu_normals = morph.cpu_blend()
    np.testing.assert_allclose(gpu_positions, cpu_positions, rtol=0, atol=1e-5)
    np.testing.assert_allclose(gpu_normals, cpu_normals, rtol=0, atol=1e-5)


@pytest.mark.parametrize("x", [0.0, 0.25, 1.0, 1.6, 2.0])
def test_gpu_state_blend_equals_the_cpu_and_the_quarter_formula(states, morphs, x):
    morph = StateMorph(states, state_blend(x, states.count))
    gpu_positions, gpu_normals = morphs.feedback(_draw(morph, states.first))
    cpu_positions, cpu_normals = morph.cpu_blend()
    np.testing.assert_allclose(gpu_positions, cpu_positions, rtol=0, atol=1e-5)
    np.testing.assert_allclose(gpu_normals, cpu_normals, rtol=0, atol=1e-5)
    if x == 0.25:
        expected = 0.75 * states.meshes[0].positions + 0.25 * states.meshes[1].positions
        np.testing.assert_allclose(gpu_positions, expected, rtol=0, atol=1e-6)


def _render(renderer, ctx, *draws) -> np.ndarray:
    renderer.draw(RenderFrame(CAMERA, draws, background=BACKGROUND, show_grid=False, show_axes=False),
                  ctx.width, ctx.height, ctx.framebuffer)
    return ctx.read_rgba()


def _pixel(point, w: int, h: int) -> tuple[int, int]:
    """(row, column) of a world point, by the camera's own matrices."""
    clip = CAMERA.projection_matrix(w / h) @ CAMERA.view_matrix() @ np.append(point, 1.0)
    ndc = clip[:3] / clip[3]
    return int((1 - ndc[1]) / 2 * h), int((ndc[0] + 1) / 2 * w)


def _ray_misses_ellipsoid(row: int, col: int, w: int, h: int, axes) -> bool:
    origin, direction = CAMERA.ray_from_pixel(col + 0.5, row + 0.5, w, h)
    o, d = origin / axes, direction / axes
    a, b, c = d @ d, 2 * o @ d, o @ o - 1.0
    return b * b - 4 * a * c < 0


@pytest.mark.parametrize("path", ["gpu", "cpu"])
def test_puffed_cheeks_cover_pixels_the_base_leaves_empty(face, renderer, gl_context, path):
    base, targets = face
    renderer.morphs.path = path
    w, h = gl_context.width, gl_context.height
    puff = make_morph_shape("face_puff")
    extreme = puff.positions[np.argmax(puff.positions[:, 0])]
    row, col = _pixel(extreme * 0.97, w, h)   # just inside the puffed cheek's outline
    assert _ray_misses_ellipsoid(row, col, w, h, FACE_AXES)   # the base blob cannot cover it
    rest = _render(renderer, gl_context, _draw(TargetMorph(targets, np.zeros(3)), base))
    puffed = _render(renderer, gl_context, _draw(TargetMorph(targets, np.array([0.0, 0.0, 1.0])), base))
    assert rest[row, col].tolist() == BACKGROUND_U8
    assert puffed[row, col].tolist() == [255, 0, 0, 255]
    assert rest[h // 2, w // 2].tolist() == puffed[h // 2, w // 2].tolist() == [255, 0, 0, 255]


def test_both_paths_render_the_same_lit_image(face, renderer, gl_context):
    base, targets = face
    draw = _draw(TargetMorph(targets, np.array([0.7, 0.4, 0.6])), base, color=(0.8, 0.6, 0.4, 1.0), lit=True)
    images = {}
    for path in ("gpu", "cpu"):
        renderer.morphs.path = path
        images[path] = _render(renderer, gl_context, draw).astype(int)
    assert np.abs(images["gpu"] - images["cpu"]).max() <= 2


@pytest.mark.parametrize("path", ["gpu", "cpu"])
def test_a_keyed_sequence_grows_star_tips_where_the_sphere_was_not(renderer, gl_context, path):
    renderer.morphs.path = path
    doc = Document(fps=24)
    doc.apply_patch({("objects", "m"): morph_sequence_object("M", [(n, {"shape": n}) for n in ("sphere", "cube", "star")],
                                                              properties={"color": RED}),
                     ("curves", "s"): state_keys("m", [0.0, 1.0, 2.0])})
    w, h = gl_context.width, gl_context.height
    tip = (0.0, 1.2, 0.0)   # star tips reach radius 1.3 straight up; the sphere has radius 1
    row, col = _pixel(tip, w, h)
    assert _ray_misses_ellipsoid(row, col, w, h, np.ones(3))
    images = {}
    for t in (0.0, 2.0):
        frame = build_frame(doc, t, CAMERA, show_grid=False, show_axes=False)
        [draw] = frame.meshes
        draw = MeshDraw("m", draw.mesh, draw.world_matrix, RED, lit=False, mesh_key="m", morph=draw.morph)
        images[t] = _render(renderer, gl_context, draw)
    assert images[0.0][row, col].tolist() == BACKGROUND_U8
    assert images[2.0][row, col].tolist() == [255, 0, 0, 255]


def test_the_gpu_path_uploads_the_targets_once_and_then_only_weights(face, renderer, gl_context):
    base, targets = face
    renderer.morphs.path = "gpu"
    _render(renderer, gl_context, _draw(TargetMorph(targets, np.array([1.0, 0.0, 0.0])), base))
    assert renderer.stats.frame >= 5   # base, normals, uvs, faces, two delta buffers
    _render(renderer, gl_context, _draw(TargetMorph(targets, np.array([0.2, 0.5, 0.0])), base))
    assert renderer.stats.frame == 0
    renderer.morphs.path = "cpu"
    _render(renderer, gl_context, _draw(TargetMorph(targets, np.array([0.2, 0.5, 0.0])), base))
    _render(renderer, gl_context, _draw(TargetMorph(targets, np.array([0.3, 0.5, 0.0])), base))
    assert renderer.stats.frame == 2   # positions and normals, every frame


def test_more_active_targets_than_uniform_slots_fall_back_to_the_cpu(morphs):
    base = make_morph_shape("sphere", segments=6, rings=3)
    targets = build_morph_targets(base, [(f"t{i}", base) for i in range(300)])
    morphs.path = "gpu"
    assert morphs.path_for(TargetMorph(targets, np.full(300, 0.1))) == "cpu"
    assert morphs.path_for(TargetMorph(targets, np.r_[np.full(200, 0.1), np.zeros(100)])) == "gpu"


def test_build_frame_draws_morph_objects_at_their_evaluated_weights_and_reports_broken_ones(tmp_path):
    doc = Document(fps=24)
    shape = {"segments": 16, "rings": 8}
    doc.apply_patch({
        ("objects", "face"): morph_mesh_object("Face", {"shape": "face", **shape},
                                               [TargetSpec(n, {"shape": f"face_{n}", **shape}) for n in NAMES]),
        ("curves", "smile"): weight_curve("face", "smile", [(0.0, 0.0), (1.0, 2.0)], interp="linear"),
        ("assets", "gone"): Asset("mesh", str(tmp_path / "gone.glb")),
        ("objects", "broken"): morph_mesh_object("Broken", {"asset": "gone"}, [TargetSpec("a", {"asset": "gone", "morph_target": "a"})]),
    })
    frame = build_frame(doc, 0.25, CAMERA)
    draws = {d.object_id: d for d in frame.meshes}
    np.testing.assert_allclose(draws["face"].morph.weights, (0.5, 0.0, 0.0))
    assert build_frame(doc, 0.75, CAMERA).meshes[0].morph.weights[0] == 1.0   # clamped to the 0..1 range
    assert draws["broken"].morph is None and draws["broken"].color == (1.0, 0.0, 1.0, 1.0)
    assert any("'broken'" in p and "gone.glb" in p for p in frame.problems)
    # the cached targets are the same object frame after frame: the GPU keeps its buffers
    assert build_frame(doc, 0.5, CAMERA).meshes[0].morph.targets is draws["face"].morph.targets


def test_the_path_rule_picks_the_cpu_on_software_rasterisers_only(face, renderer, gl_context):
    from animeditor.render.gl.morph_choice import is_software_renderer
    from animeditor.render.gl.renderer import gl_info

    assert is_software_renderer("llvmpipe (LLVM 15.0.6, 256 bits)")
    assert is_software_renderer("Google SwiftShader")
    assert not is_software_renderer("NVIDIA GeForce RTX 3060/PCIe/SSE2")
    assert not is_software_renderer("AMD Radeon RX 6800 (radeonsi, navi21, LLVM 15.0.7, DRM 3.49)")
    base, targets = face
    assert renderer.morphs.path is None   # chosen at the first morph draw, in its context
    _render(renderer, gl_context, _draw(TargetMorph(targets, np.zeros(3)), base))
    assert renderer.morphs.path == ("cpu" if is_software_renderer(gl_info()["renderer"]) else "gpu")
