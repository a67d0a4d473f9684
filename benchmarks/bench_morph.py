"""Morph targets: ``python benchmarks/bench_morph.py [--quick]``.

1. CPU blend of 1,000,000 vertices x 8 and x 32 float32 targets (``base + weights @ deltas`` as one
   gemv of [1, w] over the (k + 1, n*3) basis) against the time to read the delta array once
   (``deltas.max()``, the memory-bandwidth floor). Target: ratio <= 1.5. Also shown: positions and
   renormalised normals together, against reading both delta arrays.
2. Frames per second of the GPU path (targets in texture buffers, weights as uniforms) and of the
   CPU path (numpy blend + upload of positions and normals) for 100,000 and 1,000,000 vertices x 8
   targets on this machine's GL (llvmpipe when headless), with the per-frame split into CPU blend,
   upload and draw (``glFinish`` included), and whether ``choose_morph_path`` picked the faster one
   (frame times within 10% of each other count as a tie).
All ratios come from one run; times are the best of several interleaved repeats (the machine is shared).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from animeditor.core.mesh.mesh import Mesh  # noqa: E402
from animeditor.core.mesh.morph import MorphTargets, blend_normals, blend_positions, build_morph_targets  # noqa: E402
from animeditor.core.mesh.primitives import uv_sphere  # noqa: E402

TARGET_RATIO = 1.5
TIE = 0.10   # frame times closer than this are a tie: below what a shared machine can resolve
WIDTH, HEIGHT = 640, 360


def best_of(repeats: int, fn) -> float:
    """The fastest of ``repeats`` runs of ``fn()``, in seconds."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def synthetic_targets(vertices: int, k: int, seed: int = 0) -> MorphTargets:
    """A uv sphere with about ``vertices`` vertices and ``k`` smooth random bulges as targets."""
    rings = max(2, int(math.sqrt(vertices / 2)))
    segments = max(3, vertices // (rings + 1) - 1)
    base = uv_sphere(1.0, segments, rings)
    rng = np.random.default_rng(seed)
    targets = []
    for j in range(k):
        centre = rng.normal(size=3)
        centre /= np.linalg.norm(centre)
        bump = 0.3 * np.exp(-np.sum((base.normals - centre) ** 2, axis=1) / 0.2)[:, None]
        normals = base.normals + 0.2 * bump * rng.normal(size=3)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        targets.append((f"t{j}", Mesh(base.positions + bump * base.normals, normals, base.uvs, base.faces, f"t{j}")))
    return build_morph_targets(base, targets)


def cpu_blend_ratios(vertices: int = 1_000_000, counts=(8, 32), repeats: int = 7) -> dict[int, float]:
    """Print and return blend time / delta read time for each target count."""
    print(f"CPU blend, {vertices:,} vertices (float32), best of {repeats}:")
    print(f"{'targets':>8} {'read deltas ms':>15} {'blend ms':>9} {'ratio':>6} {'+normals ms':>12} {'ratio':>6}")
    ratios = {}
    rng = np.random.default_rng(1)
    n3 = vertices * 3
    for k in counts:
        # Random deltas, straight into the layout build_morph_targets makes (building a million-vertex
        # target mesh per row would only slow the benchmark down).
        basis = rng.standard_normal((k + 1, n3), dtype=np.float32)
        basis.setflags(write=False)
        base = uv_sphere(1.0, 3, 2)
        targets = MorphTargets(base, tuple(f"t{j}" for j in range(k)), basis, basis, np.zeros(0, np.intp))
        weights = rng.random(k).astype(np.float32)
        out = np.empty(n3, dtype=np.float32)
        deltas = targets.deltas
        # Interleaved, best of each: the machine is shared, and a burst of load should hit both alike.
        read_s = blend_s = full_s = math.inf
        for _ in range(repeats):
            read_s = min(read_s, best_of(1, deltas.max))
            blend_s = min(blend_s, best_of(1, lambda: blend_positions(targets, weights, out)))
            full_s = min(full_s, best_of(1, lambda: (blend_positions(targets, weights, out),
                                                     blend_normals(targets, weights))))
        both_read_s = read_s * 2
        ratios[k] = blend_s / read_s
        print(f"{k:>8} {read_s * 1e3:>15.2f} {blend_s * 1e3:>9.2f} {ratios[k]:>6.2f} {full_s * 1e3:>12.2f} "
              f"{full_s / both_read_s:>6.2f}")
    worst = max(ratios.values())
    print(f"blend / read-once ratio: worst {worst:.2f} (target <= {TARGET_RATIO}): "
          f"{'OK' if worst <= TARGET_RATIO else 'MISSED'}")
    print("(+normals: positions and renormalised normals, against reading both delta arrays)")
    return ratios


def gpu_vs_cpu(vertex_counts=(100_000, 1_000_000), k: int = 8, frames: int = 8,
               tie: float = TIE) -> dict[int, dict[str, float]]:
    """Print and return the fastest frame time per path, that frame's split, and the verdict.

    The two paths draw alternately (one renderer each, same context), so load from elsewhere on the
    machine lands on both alike; frame 0 (uploads, shader compiles) is left out.
    """
    from OpenGL import GL

    from animeditor.render.camera import Camera
    from animeditor.render.frame import MeshDraw, RenderFrame
    from animeditor.render.gl.context import HeadlessContext
    from animeditor.render.gl.morph_choice import choose_morph_path
    from animeditor.render.gl.renderer import Renderer, gl_info
    from animeditor.render.morph_draw import TargetMorph

    results: dict[int, dict[str, float]] = {}
    with HeadlessContext(WIDTH, HEIGHT, samples=0) as context:
        info = gl_info()
        chosen = choose_morph_path()
        print(f"\nGPU path vs CPU-upload path, {k} targets, {WIDTH}x{HEIGHT}, {info['renderer']} (GL {info['version']})")
        print(f"choose_morph_path() -> {chosen!r}; fastest of {frames} alternating frames per path")
        print(f"{'vertices':>10} {'path':>4} {'fps':>7} {'frame ms':>9} {'CPU blend':>10} {'upload':>8} {'draw':>8}")
        camera = Camera((0.0, 0.0, 0.0), 4.0, 0.3, 0.2)
        for vertices in vertex_counts:
            targets = synthetic_targets(vertices, k)
            renderers = {}
            for path in ("gpu", "cpu"):
                renderers[path] = Renderer()
                renderers[path].initialize()
                renderers[path].morphs.path = path
            split = {path: {"blend": [], "upload": [], "frame": []} for path in renderers}
            for i in range(frames + 1):
                # New weights every frame, so the CPU path really has to blend each time.
                weights = 0.5 + 0.5 * np.sin(np.arange(k) + i * 0.7)
                draw = MeshDraw("morph", targets.base, mesh_key="morph", morph=TargetMorph(targets, weights))
                frame = RenderFrame(camera, (draw,), show_grid=False, show_axes=False)
                for path, renderer in renderers.items():
                    start = time.perf_counter()
                    renderer.draw(frame, WIDTH, HEIGHT, context.framebuffer)
                    GL.glFinish()
                    elapsed = time.perf_counter() - start
                    if i:
                        split[path]["frame"].append(elapsed)
                        split[path]["blend"].append(renderer.morphs.frame_blend_s)
                        split[path]["upload"].append(renderer.morphs.frame_upload_s)
            for renderer in renderers.values():
                renderer.release()
            row: dict[str, float] = {}
            for path in renderers:
                # The fastest frame, and its split: what the machine does when nothing else runs on it.
                best = int(np.argmin(split[path]["frame"]))
                frame_s, blend_s, upload_s = (split[path][part][best] for part in ("frame", "blend", "upload"))
                row[path] = frame_s
                print(f"{targets.vertex_count:>10,} {path:>4} {1 / frame_s:>7.1f} {frame_s * 1e3:>9.1f} "
                      f"{blend_s * 1e3:>10.1f} {upload_s * 1e3:>8.1f} {(frame_s - blend_s - upload_s) * 1e3:>8.1f}")
            faster = "gpu" if row["gpu"] < row["cpu"] else "cpu"
            ratio = max(row.values()) / min(row.values())
            verdict = "right" if faster == chosen else f"a tie (within {tie:.0%})" if ratio < 1 + tie else "WRONG"
            print(f"{'':>10} faster: {faster} ({ratio:.2f}x); chosen: {chosen} -> {verdict}")
            results[targets.vertex_count] = row
    return results


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    ratios = cpu_blend_ratios(vertices=200_000 if quick else 1_000_000, repeats=3 if quick else 15)
    gpu_vs_cpu((20_000, 100_000) if quick else (100_000, 1_000_000), frames=4 if quick else 12)
    return 0 if max(ratios.values()) <= TARGET_RATIO else 1


if __name__ == "__main__":
    sys.exit(main())
