"""1,000 animated billboards sharing one atlas, headless at 640 x 360: ``python benchmarks/bench_texture.py [frames]``.

Each billboard is an object of the document with its own flipbook (fps, start time, loop mode) and a
keyed opacity, all drawing one 4 x 4 atlas of 64 px frames. Per frame it measures:

CPU costs are the calling thread's CPU time (``time.thread_time``), so other processes on the machine
and llvmpipe's rasteriser threads do not count; the GPU part and the frame rate are wall-clock time.

- evaluate: the document at a time (the model's work, shared with every feature; reported, not targeted);
- billboards: ``billboard_batches`` — gathering the 1,000 poses into one instance array (frame pairs,
  sizes, colours, UV matrices);
- draw CPU: ``Renderer.draw`` until it returns (sort, one upload, uniforms), less
- driver: the time inside the one ``glDrawArraysInstanced`` call, which a GPU driver spends queueing
  and llvmpipe spends shading the 4,000 vertices on this thread (GPU work, shown apart);
- GPU: ``glFinish`` after it (llvmpipe rasterising on the CPU's other cores).

Target: billboards + draw CPU ≤ 2 ms per frame for 1,000 billboards. The baseline, measured in the
same run, draws the same billboards as 1,000 one-instance batches (one draw call each), as a
per-billboard loop would. Medians, since the machine may be busy with other work.
"""

from __future__ import annotations

import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from animeditor.core.curves.curve import Curve, Key  # noqa: E402
from animeditor.core.document import Asset, Document  # noqa: E402
from animeditor.core.evaluate import evaluate  # noqa: E402
from animeditor.core.scene_object import SceneObject  # noqa: E402
from animeditor.io.media.textures import write_png  # noqa: E402
from animeditor.render.camera import Camera  # noqa: E402
from animeditor.render.frame import RenderFrame  # noqa: E402
from animeditor.render.gl.context import HeadlessContext  # noqa: E402
from animeditor.render.gl.renderer import Renderer, gl_info  # noqa: E402
from animeditor.render.texture_build import billboard_batches  # noqa: E402
from animeditor.render.texture_draw import BillboardBatch  # noqa: E402

WIDTH, HEIGHT = 640, 360
BILLBOARDS = 1000
TARGET_CPU_MS = 2.0
LOOPS = ("once", "loop", "ping_pong")


def atlas(path: Path) -> None:
    """A 4 x 4 atlas of 64 px frames: a disc that grows and fades, frame by frame."""
    y, x = np.mgrid[0:64, 0:64] - 31.5
    r = np.hypot(x, y)
    pixels = np.zeros((256, 256, 4), np.uint8)
    for k in range(16):
        row, col = divmod(k, 4)
        radius = 8 + 1.5 * k
        alpha = np.clip(radius - r, 0, 1) * (1 - k / 20)
        cell = pixels[row * 64:(row + 1) * 64, col * 64:(col + 1) * 64]
        cell[..., 0], cell[..., 1], cell[..., 2] = 255, 200 - 10 * k, 60
        cell[..., 3] = (alpha * 255).astype(np.uint8)
    write_png(pixels, path)


def scene(folder: Path, count: int = BILLBOARDS) -> Document:
    rng = np.random.default_rng(0)
    atlas(folder / "fire.png")
    document = Document(fps=24, frame_start=0, frame_end=96)
    document.path = folder / "bench.animproj"
    patch = {("assets", "fire"): Asset("image", "fire.png", {"rows": 4, "cols": 4})}
    side = math.ceil(math.sqrt(count))
    for i in range(count):
        oid = f"fire{i:04d}"
        x, z = (i % side - side / 2) * 0.6, (i // side - side / 2) * 0.6
        patch[("objects", oid)] = SceneObject(
            oid, kind="billboard", properties={"location": (x, rng.uniform(0, 1), z), "color": (1, 1, 1, 1)},
            data={"texture": {"asset": "fire", "blend_mode": "additive"},
                  "billboard": {"mode": "spherical", "size": [0.8, 0.8]},
                  "flipbook": {"fps": float(rng.uniform(8, 24)), "start_time_s": float(rng.uniform(0, 2)),
                               "loop": LOOPS[i % 3]}})
        patch[("curves", f"{oid}.alpha")] = Curve.from_keys(f"{oid}/color[3]", [
            Key("a", 0.0, 1.0, "linear"), Key("b", 4.0, 0.3, "linear")])
    document.apply_patch(patch)
    return document


def run(frames: int) -> dict[str, float]:
    with tempfile.TemporaryDirectory() as tmp:
        document = scene(Path(tmp))
        camera = Camera((0, 0.5, 0), 14.0, math.radians(25), math.radians(25))
        times = {"evaluate": [], "billboards": [], "draw": [], "driver": [], "gpu": [], "frame": [], "baseline": []}
        from OpenGL import GL

        with HeadlessContext(WIDTH, HEIGHT, samples=0) as ctx:
            renderer = Renderer()
            renderer.initialize()
            print(f"GL: {gl_info()['renderer']}; {BILLBOARDS} billboards, {WIDTH} x {HEIGHT}")
            for f in range(frames + 3):
                t = f / 24.0
                w0, c0 = time.perf_counter(), time.thread_time()
                pose = evaluate(document, t)
                c1 = time.thread_time()
                batches = billboard_batches(document, pose)
                c2 = time.thread_time()
                frame = RenderFrame(camera, billboards=batches, show_grid=False, show_axes=False)
                renderer.draw(frame, WIDTH, HEIGHT, ctx.framebuffer)
                c3, w3 = time.thread_time(), time.perf_counter()
                GL.glFinish()
                w4 = time.perf_counter()
                if f >= 3:  # the first frames upload the atlas and warm the caches
                    driver = renderer.texture_pass.draw_call_s
                    for name, dt in zip(("evaluate", "billboards", "draw", "driver", "gpu", "frame"),
                                        (c1 - c0, c2 - c1, c3 - c2 - driver, driver, w4 - w3, w4 - w0)):
                        times[name].append(dt * 1e3)
            assert renderer.texture_pass.draw_calls == len(batches) == 1   # one atlas, one instanced draw
            # Baseline: the same instances, one draw call per billboard.
            singles = tuple(BillboardBatch(b.image, b.instances[i:i + 1], (), b.mode, b.blend_mode, b.wrap, b.lit)
                            for b in batches for i in range(len(b)))
            single_frame = RenderFrame(camera, billboards=singles, show_grid=False, show_axes=False)
            for f in range(max(3, frames // 5) + 1):
                c0 = time.thread_time()
                renderer.draw(single_frame, WIDTH, HEIGHT, ctx.framebuffer)
                c1 = time.thread_time()
                GL.glFinish()
                if f:
                    times["baseline"].append((c1 - c0) * 1e3)
            renderer.release()
    return {name: float(np.median(v)) for name, v in times.items()}


def main(frames: int = 60) -> int:
    """Run, print the table and the target; returns 0 when the target is met (for run_all)."""
    ms = run(frames)
    cpu = ms["billboards"] + ms["draw"]
    gl_draw = ms["draw"] + ms["driver"]
    print(f"{'part (CPU time of this thread, except GPU)':<48}{'ms / frame (median)':>20}")
    for label, key in (("evaluate (the document; not targeted)", "evaluate"),
                       ("billboards (1,000 poses -> instance array)", "billboards"),
                       ("draw CPU (sort, upload, uniforms)", "draw"),
                       ("driver inside the one instanced draw call", "driver"),
                       ("GPU (glFinish wall time; llvmpipe rasterising)", "gpu")):
        print(f"{label:<48}{ms[key]:>20.3f}")
    print(f"fps: {1000.0 / ms['frame']:.1f} (wall clock, evaluation included)")
    ok = cpu <= TARGET_CPU_MS
    print(f"billboard CPU per frame (billboards + draw CPU): {cpu:.3f} ms for {BILLBOARDS} "
          f"(target <= {TARGET_CPU_MS} ms): {'OK' if ok else 'MISSED'}; "
          f"{cpu + ms['driver']:.3f} ms counting llvmpipe's vertex work in the draw call")
    print(f"Renderer.draw, one instanced draw vs one draw call per billboard: {gl_draw:.3f} ms vs "
          f"{ms['baseline']:.3f} ms ({ms['baseline'] / gl_draw:.0f}x less)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(int(sys.argv[1]) if len(sys.argv) > 1 else 60))
