"""Headless rendering of a 100-object animated scene: ``python benchmarks/bench_render.py [frames]``.

Each frame is split into evaluate (the document at a time), build_frame (the draw list), GL draw
(``Renderer.draw`` + ``glFinish``, so the software rasteriser's work is counted) and readback
(``read_rgba``). Prints fps, the mean milliseconds of each part and the fraction that evaluation +
build_frame take of the frame (target < 10%: the model must not be what limits the frame rate).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from animeditor.core.curves.curve import Curve, Key  # noqa: E402
from animeditor.core.document import Document  # noqa: E402
from animeditor.core.evaluate import evaluate  # noqa: E402
from animeditor.core.scene_object import SceneObject  # noqa: E402
from animeditor.render.build import build_frame  # noqa: E402
from animeditor.render.camera import Camera  # noqa: E402
from animeditor.render.gl.context import HeadlessContext  # noqa: E402
from animeditor.render.gl.renderer import Renderer, gl_info  # noqa: E402

WIDTH, HEIGHT = 640, 360
OBJECTS = 100
PRIMITIVES = ({"primitive": "cube"}, {"primitive": "uv_sphere"}, {"primitive": "icosphere"},
              {"primitive": "airplane"}, {"primitive": "arrow"})


def scene(objects: int = OBJECTS) -> Document:
    """A 10 x 10 field of meshes, each bobbing (location y) and spinning (rotation_euler y) on Bezier keys."""
    rng = np.random.default_rng(0)
    document = Document(fps=24, frame_start=0, frame_end=96)
    patch = {}
    side = math.ceil(math.sqrt(objects))
    for i in range(objects):
        oid = f"obj{i:03d}"
        x, z = (i % side - side / 2) * 1.6, (i // side - side / 2) * 1.6
        color = (*rng.uniform(0.2, 0.95, 3), 1.0)
        patch[("objects", oid)] = SceneObject(
            oid, kind="mesh", rotation_mode="XYZ", properties={"location": (x, 0.5, z), "color": color},
            data={"mesh": dict(PRIMITIVES[i % len(PRIMITIVES)])})
        phase = rng.uniform(0, 1)
        patch[("curves", f"{oid}.y")] = Curve.from_keys(f"{oid}/location[1]", [
            Key(f"k{j}", t, 0.5 + 0.5 * math.sin(2 * math.pi * (t / 4 + phase))) for j, t in enumerate((0, 1, 2, 3, 4))])
        patch[("curves", f"{oid}.ry")] = Curve.from_keys(f"{oid}/rotation_euler[1]", [
            Key("a", 0.0, 0.0), Key("b", 4.0, 2 * math.pi)])
    document.apply_patch(patch)
    return document


def run(frames: int, samples: int) -> dict[str, float]:
    """Render ``frames`` frames with ``samples``x MSAA; prints and returns fps, ms per part and the model fraction."""
    document = scene()
    camera = Camera((0, 0.5, 0), 22.0, math.radians(35), math.radians(30))
    parts = {"evaluate": 0.0, "build_frame": 0.0, "gl_draw": 0.0, "readback": 0.0}
    from OpenGL import GL

    with HeadlessContext(WIDTH, HEIGHT, samples=samples) as context:
        renderer = Renderer()
        renderer.initialize()
        info = gl_info()
        # One warm-up frame: shader compilation, first uploads and the packed-curve cache.
        pose = evaluate(document, 0.0)
        renderer.draw(build_frame(document, 0.0, camera, pose=pose), WIDTH, HEIGHT, context.framebuffer)
        context.read_rgba()
        uploads = 0
        start = time.perf_counter()
        for i in range(frames):
            time_s = i / document.fps
            t0 = time.perf_counter()
            pose = evaluate(document, time_s)
            t1 = time.perf_counter()
            frame = build_frame(document, time_s, camera, pose=pose)
            t2 = time.perf_counter()
            renderer.draw(frame, WIDTH, HEIGHT, context.framebuffer)
            GL.glFinish()
            t3 = time.perf_counter()
            context.read_rgba()
            t4 = time.perf_counter()
            uploads += renderer.stats.frame
            for name, dt in zip(parts, (t1 - t0, t2 - t1, t3 - t2, t4 - t3)):
                parts[name] += dt
        total = time.perf_counter() - start
        renderer.release()

    per_frame_ms = {name: 1000 * value / frames for name, value in parts.items()}
    model_fraction = (parts["evaluate"] + parts["build_frame"]) / sum(parts.values())
    print(f"{info['renderer']} | OpenGL {info['version']}")
    print(f"{OBJECTS} objects, {WIDTH}x{HEIGHT}, {samples}x MSAA, {frames} frames: {frames / total:.1f} fps")
    for name, ms in per_frame_ms.items():
        print(f"  {name:<12} {ms:7.2f} ms/frame")
    print(f"  buffer uploads after warm-up: {uploads} (target 0)")
    verdict = "ok" if model_fraction < 0.10 else "OVER TARGET"
    print(f"evaluate + build_frame = {100 * model_fraction:.1f}% of the frame (target < 10%): {verdict}")
    return {"fps": frames / total, "model_fraction": model_fraction, **per_frame_ms}


def main(frames: int = 120) -> list[dict[str, float]]:
    """The viewport's setting (4x MSAA) and, for comparison, no multisampling (llvmpipe pays dearly for MSAA)."""
    results = []
    for samples in (4, 0):
        results.append(run(frames, samples))
        print()
    return results


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 120)
