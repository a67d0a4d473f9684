"""GPU skinning: ``python benchmarks/bench_skinning_gpu.py [--quick]``.

A mesh of about 100,000 vertices (a uv sphere), 4 influences per vertex over 64 joints, drawn skinned
on the GPU (``render.gl.skin_renderer``: joint data of the frame uploaded to a uniform block, joints
and weights uploaded once; every frame a skinning pass writes the skinned positions and normals by
transform feedback, then the triangles are drawn from them) against drawing the same mesh unskinned
through the plain mesh program, on this machine's GL (llvmpipe when headless), 640 x 360. (llvmpipe
shades this sphere's 99,904 vertices 396,182 times in an indexed draw; the pass skins each once. The
skinned shape covers about 6% more fragments than the sphere, which the ratio includes.) Each frame has new joint
matrices (the skinned path really uploads and skins every frame) and ends with ``glFinish``; both
draws alternate in the same context so load from elsewhere lands on both; the best frame of each
counts. Target: skinned / unskinned <= 1.3. Also shown: dual quaternions, and the mesh through the
skinning program with skinning off (the program's own cost).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from animeditor.core.mesh.primitives import uv_sphere  # noqa: E402
from animeditor.core.rotation import quaternion as quat  # noqa: E402
from animeditor.core.rotation.matrix import compose_trs  # noqa: E402
from animeditor.core.skeleton.skinning import normalize_weights  # noqa: E402

TARGET_RATIO = 1.3
WIDTH, HEIGHT = 640, 360


def skinned_sphere(vertices: int, joints: int, k: int, seed: int = 0):
    """A uv sphere of about ``vertices`` vertices with ``k`` smooth influences each over ``joints`` joints."""
    rings = max(2, int(math.sqrt(vertices / 2)))
    segments = max(3, vertices // (rings + 1) - 1)
    mesh = uv_sphere(1.0, segments, rings)
    rng = np.random.default_rng(seed)
    centres = rng.normal(size=(joints, 3))
    centres /= np.linalg.norm(centres, axis=1, keepdims=True)
    d = mesh.positions @ centres.T                                  # (n, j) closeness to each joint
    vj = np.argsort(-d, axis=1)[:, :k]
    vw, _ = normalize_weights(np.exp(4.0 * np.take_along_axis(d, vj, axis=1)))
    vj.setflags(write=False)
    vw.setflags(write=False)
    return mesh, centres, vj, vw


def joint_matrices(centres: np.ndarray, phase: float) -> np.ndarray:
    """Small rotations of each joint about its own centre, changing with ``phase``."""
    axis = np.cross(centres, [0.0, 1.0, 0.3])
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    angle = 0.3 * np.sin(phase + np.arange(len(centres)))
    q = np.concatenate([np.cos(angle / 2)[:, None], axis * np.sin(angle / 2)[:, None]], axis=1)
    rot = compose_trs(np.zeros_like(centres), quat.normalize(q), np.ones_like(centres))
    to, back = compose_trs(centres, np.tile([1.0, 0, 0, 0], (len(centres), 1)), np.ones_like(centres)), None
    back = compose_trs(-centres, np.tile([1.0, 0, 0, 0], (len(centres), 1)), np.ones_like(centres))
    return to @ rot @ back


def gpu_skinning(vertices: int = 100_000, joints: int = 64, k: int = 4, frames: int = 12) -> dict[str, float]:
    from OpenGL import GL

    from animeditor.render.camera import Camera
    from animeditor.render.frame import MeshDraw, RenderFrame
    from animeditor.render.gl.context import HeadlessContext
    from animeditor.render.gl.renderer import Renderer, gl_info
    from animeditor.render.skin_draw import SkinBinding

    mesh, centres, vj, vw = skinned_sphere(vertices, joints, k)
    camera = Camera((0.0, 0.0, 0.0), 4.0, 0.3, 0.2)
    colors = np.full((len(mesh.positions), 4), 0.8, np.float32)
    colors.setflags(write=False)
    with HeadlessContext(WIDTH, HEIGHT, samples=0) as context:
        info = gl_info()
        renderer = Renderer()
        renderer.initialize()

        def frames_of(kind: str, i: int) -> RenderFrame:
            if kind == "unskinned":
                draw = MeshDraw("m", mesh, mesh_key="plain")
            elif kind == "program only":
                draw = MeshDraw("m", mesh, mesh_key="program", vertex_colors=colors)
            else:
                method = "linear" if kind == "skinned linear" else "dual_quaternion"
                draw = MeshDraw("m", mesh, mesh_key=kind, skin=SkinBinding(joint_matrices(centres, 0.4 * i), vj, vw, method))
            return RenderFrame(camera, (draw,), show_grid=False, show_axes=False)

        kinds = ("unskinned", "skinned linear", "skinned dual quaternion", "program only")
        times: dict[str, list[float]] = {kind: [] for kind in kinds}
        for i in range(frames + 1):
            for kind in kinds:
                frame = frames_of(kind, i)
                GL.glFinish()
                start = time.perf_counter()
                renderer.draw(frame, WIDTH, HEIGHT, context.framebuffer)
                GL.glFinish()
                if i:   # frame 0: uploads and shader compiles
                    times[kind].append(time.perf_counter() - start)
        renderer.release()
    best = {kind: min(ts) for kind, ts in times.items()}
    print(f"GPU skinning: {len(mesh.positions):,} vertices x {k} influences x {joints} joints, {WIDTH}x{HEIGHT}, "
          f"{info['renderer']} (GL {info['version']}); best of {frames} alternating frames")
    base = best["unskinned"]
    for kind in kinds:
        print(f"  {kind:>24}: {best[kind] * 1e3:8.2f} ms  {best[kind] / base:5.2f}x unskinned")
    return best


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    best = gpu_skinning(frames=4 if quick else 15)
    ratio = best["skinned linear"] / best["unskinned"]
    print(f"skinned (linear) / unskinned: {ratio:.2f} (target <= {TARGET_RATIO}): "
          f"{'ok' if ratio <= TARGET_RATIO else 'MISSED'}")
    return 0 if ratio <= TARGET_RATIO else 1


if __name__ == "__main__":
    sys.exit(main())
