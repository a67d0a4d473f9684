"""Skinning on the GPU: the vertices the skinning pass computes (its transform-feedback output, which
the draw then draws) equal the numpy reference ``core.skeleton.skinning.skin_vertices`` to 1e-5, for
linear and dual-quaternion skinning with 1, 2, 4 and 8 influences, rigid and scaled joints, more than
256 joints; a skinned draw looks like the CPU-skinned mesh drawn unskinned, frame after frame."""

from __future__ import annotations

import numpy as np
import pytest

from animeditor.core.mesh.primitives import uv_sphere
from animeditor.core.rotation import quaternion as quat
from animeditor.core.rotation.matrix import compose_trs
from animeditor.core.skeleton.skinning import normalize_weights, skin_vertices
from animeditor.render.frame import MeshDraw
from animeditor.render.skin_draw import SkinBinding

TOL = 1e-5


def _joint_matrices(count: int, rng, scaled: bool) -> np.ndarray:
    q = quat.normalize(rng.normal(size=(count, 4)))
    t = rng.normal(scale=0.8, size=(count, 3))
    s = rng.uniform(0.6, 1.5, size=(count, 3)) if scaled else np.ones((count, 3))
    return compose_trs(t, q, s)


def _case(vertices: int, joints: int, k: int, seed: int, scaled: bool = False):
    rng = np.random.default_rng(seed)
    sphere = uv_sphere(1.0, max(3, vertices // 10), 8)
    n = len(sphere.positions)
    vj = rng.integers(0, joints, size=(n, k))
    vw, _ = normalize_weights(rng.uniform(0.0, 1.0, size=(n, k)) ** 2)
    vj.setflags(write=False)
    vw.setflags(write=False)
    return sphere, _joint_matrices(joints, rng, scaled), vj, vw


@pytest.fixture
def skins(renderer):
    return renderer.skins


@pytest.mark.parametrize("method", ["linear", "dual_quaternion"])
@pytest.mark.parametrize("k", [1, 2, 4, 8])
@pytest.mark.parametrize("scaled", [False, True])
@pytest.mark.parametrize("blocks", [True, False], ids=["uniform_block", "texture_buffer"])
def test_gpu_skinning_read_back_by_transform_feedback_equals_the_cpu(skins, method, k, scaled, blocks):
    skins.use_blocks = blocks
    mesh, matrices, vj, vw = _case(400, 24, k, seed=k + 10 * scaled, scaled=scaled)
    binding = SkinBinding(matrices, vj, vw, method)
    gpu_p, gpu_n = skins.feedback(MeshDraw("skinned", mesh, skin=binding))
    cpu_p, cpu_n = skin_vertices(mesh.positions, matrices, vj, vw, method=method, normals=mesh.normals)
    assert np.abs(gpu_p - cpu_p).max() <= TOL
    assert np.abs(gpu_n - cpu_n).max() <= TOL


@pytest.mark.parametrize("method", ["linear", "dual_quaternion"])
@pytest.mark.parametrize("joints", [300, 2000])   # 2000 x 5 texels: more than any uniform block, a texture buffer
def test_more_than_256_joints_on_the_gpu_equal_the_cpu(skins, method, joints):
    mesh, matrices, vj, vw = _case(2000, joints, 4, seed=3)
    vj = vj.copy()
    vj[:, 0] = np.arange(len(vj)) % joints   # every joint is used, up to the last
    binding = SkinBinding(matrices, vj, vw, method)
    gpu_p, gpu_n = skins.feedback(MeshDraw("many", mesh, skin=binding))
    cpu_p, cpu_n = skin_vertices(mesh.positions, matrices, vj, vw, method=method, normals=mesh.normals)
    assert vj.max() == joints - 1
    assert np.abs(gpu_p - cpu_p).max() <= TOL
    assert np.abs(gpu_n - cpu_n).max() <= TOL


def test_joints_and_weights_upload_once_and_the_joint_data_every_frame(renderer, gl_context):
    from animeditor.render.camera import Camera
    from animeditor.render.frame import RenderFrame

    mesh, matrices, vj, vw = _case(400, 8, 4, seed=5)
    gl_context.make_current()
    frame = lambda m: RenderFrame(Camera(distance=6.0), (MeshDraw("a", mesh, skin=SkinBinding(m, vj, vw)),),
                                  show_grid=False, show_axes=False)
    renderer.draw(frame(matrices), gl_context.width, gl_context.height, gl_context.framebuffer)
    first = renderer.stats.frame
    renderer.draw(frame(matrices @ compose_trs(np.zeros(3), np.array([0.9, 0.1, 0.4, 0.0]) / np.linalg.norm([0.9, 0.1, 0.4]),
                                               np.ones(3))), gl_context.width, gl_context.height, gl_context.framebuffer)
    assert first >= 6      # positions, normals, uvs, faces, joints, weights (+ joint data)
    assert renderer.stats.frame == 1   # only the joint data


def test_the_joint_block_sizes_are_powers_of_two_and_fall_back_to_the_texture_buffer():
    from animeditor.render.gl.skin_renderer import block_rows, variant_of

    assert block_rows(6, 1024) == 64 and block_rows(65, 1024) == 128 and block_rows(1024, 1024) == 1024
    assert block_rows(1025, 1024) is None
    m = np.eye(4)[None].repeat(3, 0)
    binding = SkinBinding(m, np.zeros((1, 2), int), np.ones((1, 2)) / 2, "dual_quaternion")
    assert variant_of(binding, 4, 64) == ("DUAL_QUATERNION", "JOINT_BLOCK 64")
    assert variant_of(binding, 8) == ("DUAL_QUATERNION", "INFLUENCES_8")
    assert variant_of(None, 4) == ()


@pytest.mark.parametrize("method", ["linear", "dual_quaternion"])
@pytest.mark.parametrize("colored", [False, True])
def test_a_skinned_draw_looks_like_the_cpu_skinned_mesh_drawn_unskinned(renderer, gl_context, method, colored):
    from animeditor.core.mesh.mesh import Mesh
    from animeditor.render.camera import Camera
    from animeditor.render.frame import RenderFrame

    mesh, matrices, vj, vw = _case(400, 8, 4, seed=7)
    colors = np.tile(np.array([[0.9, 0.3, 0.2, 1.0]], np.float32), (len(mesh.positions), 1)) if colored else None
    gl_context.make_current()

    def image(draw):
        frame = RenderFrame(Camera(distance=5.0), (draw,), show_grid=False, show_axes=False)
        renderer.draw(frame, gl_context.width, gl_context.height, gl_context.framebuffer)
        return gl_context.read_rgba().astype(int)

    for step in range(3):   # new joint data every frame: the pass runs every frame
        m = matrices @ compose_trs(np.zeros(3), quat.normalize(np.array([1.0, 0.2 * step, 0.1, 0.0])), np.ones(3))
        gpu = image(MeshDraw("skinned", mesh, skin=SkinBinding(m, vj, vw, method), vertex_colors=colors))
        p, n = skin_vertices(mesh.positions, m, vj, vw, method=method, normals=mesh.normals)
        cpu = image(MeshDraw("cpu", Mesh(p, n, mesh.uvs, mesh.faces, mesh.name), vertex_colors=colors))
        assert (gpu != cpu).any(axis=2).sum() < 0.01 * gpu.shape[0] * gpu.shape[1]   # float32 vs float64 edges
        assert (gpu[..., :3] != image(MeshDraw("rest", mesh, vertex_colors=colors))[..., :3]).any()
