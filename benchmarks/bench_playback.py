"""Editor playback of the showcase, where each frame goes, and a bare GL widget as the floor.

Run: ``python benchmarks/bench_playback.py [--seconds 5] [--no-select]`` (starts a virtual X display
when DISPLAY is unset; Qt on xcb with EGL, llvmpipe on this machine).

1. The real editor (``MainWindow`` on ``examples/showcase.animproj``, default window size 1400 x 900,
   the ball selected so the properties panel, the inspector, the dope sheet and the curve editor show
   something) plays for ``--seconds`` after a real Space key press; the achieved rate is the
   playback controller's own (frames shown / wall seconds). No instrumentation in this run.
2. The same again with timers: every event Qt delivers (``QApplication.notify``, self time, by kind
   and by the editor area its widget is in), the document's signal handlers (by receiver), and
   inside the viewport's paint ``evaluate``, ``build_frame``, onion ghosts and ``Renderer.draw``.
   Printed as milliseconds per shown frame and shares of the wall time. The viewport's pose cache is
   emptied before each run (the showcase's 97 frames loop after ~4 s: the rest of a run reuses poses).
   The viewport alone (the editor's own viewport redrawing the recorded frames, nothing else in the
   window changing) separates Qt's composition of the whole window from the other views' work.
3. The floor: a bare ``QOpenGLWidget`` window of the viewport's size and surface format, drawing the
   RenderFrames the viewport drew in run 1 with the same ``Renderer`` and the same playback quality
   (``gui.viewport.render_target``), as fast as the event loop lets it (one ``update`` per frame swapped).

Each of the ``--modes`` (default ``off,auto``: full quality while playing, as before the preference,
then the default preference: on llvmpipe no MSAA at half size) is measured in the same run.

Target (issue 18): achieved fps >= the document's fps (24), or, where the bare widget itself is slower
than that, achieved fps within 1.15x of the bare widget's. The load average is printed: on a loaded
machine the absolute numbers mean little, the ratio within one run is what counts.
"""

from __future__ import annotations

import argparse
import collections
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
SHOWCASE = ROOT / "examples" / "showcase.animproj"
TARGET_RATIO = 1.15
WINDOW = (1400, 900)


def _ensure_display():
    if os.environ.get("DISPLAY"):
        return None
    from pyvirtualdisplay import Display

    display = Display(visible=False, size=(1920, 1200), color_depth=24)
    display.start()
    return display


class _Profile:
    """Exclusive (self) time per label over a stack of timed sections."""

    def __init__(self) -> None:
        self.enabled = False
        self.self_s: dict[str, float] = collections.defaultdict(float)
        self.calls: dict[str, int] = collections.defaultdict(int)
        self._stack: list[list] = []   # [label, start, child time]

    def run(self, label: str, fn, *args, **kwargs):
        if not self.enabled:
            return fn(*args, **kwargs)
        entry = [label, time.perf_counter(), 0.0]
        self._stack.append(entry)
        try:
            return fn(*args, **kwargs)
        finally:
            self._stack.pop()
            total = time.perf_counter() - entry[1]
            self.self_s[label] += total - entry[2]
            self.calls[label] += 1
            if self._stack:
                self._stack[-1][2] += total

    def reset(self) -> None:
        self.self_s.clear()
        self.calls.clear()


PROFILE = _Profile()


def _area(widget, window) -> str:
    """The editor area a widget belongs to: its dock's name, the viewport, the transport, or the window."""
    from PySide6.QtWidgets import QDockWidget

    w = widget
    while w is not None:
        if w is window.viewport:
            return "viewport"
        if isinstance(w, QDockWidget):
            return w.objectName() or w.windowTitle()
        if w is getattr(window, "transport", None):
            return "transport bar"
        if w is window:
            return "main window"
        w = w.parentWidget()
    return "other window"


def _make_app():
    from PySide6.QtCore import QEvent, QObject, QTimer
    from PySide6.QtWidgets import QApplication, QWidget

    class TimedApp(QApplication):
        window = None

        def notify(self, receiver, event):  # noqa: N802 - Qt override
            if not PROFILE.enabled:
                return super().notify(receiver, event)
            kind = event.type()
            if kind == QEvent.Type.Paint and isinstance(receiver, QWidget):
                label = f"paint: {_area(receiver, self.window)}"
            elif kind == QEvent.Type.UpdateRequest and isinstance(receiver, QWidget) and receiver.isWindow():
                label = "window update (compose + flush to X)"
            elif kind == QEvent.Type.Timer and isinstance(receiver, QTimer) and receiver is self.window.playback._timer:
                label = "playback tick (set_frame)"
            elif kind == QEvent.Type.Timer:
                label = "other timers"
            elif isinstance(receiver, QObject) and kind in (QEvent.Type.MetaCall,):
                label = "queued calls"
            else:
                label = "other events"
            return PROFILE.run(label, super().notify, receiver, event)

    return TimedApp.instance() or TimedApp([sys.argv[0]])


def _instrument() -> None:
    """Timers around the viewport's pieces and every document signal handler (only while enabled)."""
    import animeditor.core.evaluate as evaluate_mod
    import animeditor.render.build as build_mod
    import animeditor.render.onion as onion_mod
    from animeditor.core import signals
    from animeditor.gui.viewport import viewport as viewport_mod
    from animeditor.render.gl.renderer import Renderer

    evaluate, build_frame, with_ghosts = evaluate_mod.evaluate, build_mod.build_frame, onion_mod.with_ghosts
    evaluate_mod.evaluate = lambda *a, **k: PROFILE.run("evaluate", evaluate, *a, **k)
    build_mod.build_frame = lambda *a, **k: PROFILE.run("build_frame", build_frame, *a, **k)
    viewport_mod.with_ghosts = lambda *a, **k: PROFILE.run("onion ghosts", with_ghosts, *a, **k)
    draw = Renderer.draw
    Renderer.draw = lambda self, *a, **k: PROFILE.run("Renderer.draw (GL calls)", draw, self, *a, **k)
    resolve = signals._Slot.resolve

    def timed_resolve(slot_self):
        fn = resolve(slot_self)
        if fn is None or not PROFILE.enabled:
            return fn
        owner = getattr(fn, "__self__", None)
        name = getattr(fn, "__name__", "slot")
        label = f"signal: {type(owner).__name__}.{name}" if owner is not None else f"signal: {name}"
        return lambda *a: PROFILE.run(label, fn, *a)

    signals._Slot.resolve = timed_resolve
    paint_gl = viewport_mod.Viewport.paintGL

    def finished_paint(self):
        # While profiling, wait for the GL raster inside the paint (llvmpipe defers it to the flush
        # otherwise), so the raster is told apart from Qt's composition of the window.
        paint_gl(self)
        if PROFILE.enabled and self.renderer is not None:
            from OpenGL import GL

            PROFILE.run("GL raster of the viewport (glFinish)", GL.glFinish)

    viewport_mod.Viewport.paintGL = finished_paint


def _wait(app, seconds: float) -> None:
    from PySide6.QtCore import QEventLoop, QTimer

    loop = QEventLoop()
    QTimer.singleShot(int(seconds * 1000), loop.quit)
    loop.exec()


def _play(app, window, seconds: float, recorded: list | None):
    """Space (a real key press on the viewport), ``seconds`` of the event loop, Space again."""
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest

    viewport = window.viewport
    viewport.poses.clear()   # every run evaluates its first loop afresh (a loop's second round reuses poses)
    build = type(viewport).build
    if recorded is not None:
        def recording(self):
            frame = build(self)
            if not recorded or recorded[-1] is not frame:
                recorded.append(frame)
            return frame
        type(viewport).build = recording
    window.activateWindow()
    QTest.mouseMove(viewport, viewport.rect().center())   # keys go to the editor under the mouse
    viewport.setFocus()
    window.document.set_frame(window.document.frame_start)
    _wait(app, 0.2)
    paints = viewport.paint_count
    start_uploads = viewport.renderer.stats.total if viewport.renderer else 0
    QTest.keyClick(app.focusWidget() or window, Qt.Key.Key_Space)
    assert window.playback.playing, "Space did not start playback"
    _wait(app, seconds)
    quality = viewport.render_quality
    QTest.keyClick(app.focusWidget() or window, Qt.Key.Key_Space)
    assert not window.playback.playing, "Space did not pause playback"
    type(viewport).build = build
    uploads = (viewport.renderer.stats.total - start_uploads) if viewport.renderer else 0
    return window.playback.last_fps or 0.0, viewport.paint_count - paints, uploads, quality


def _viewport_only(app, window, frames: list, seconds: float) -> float:
    """Frames per second of the editor's own viewport drawing ``frames`` round and round, nothing else
    in the window changing: the cost of Qt composing the whole window around a GL widget."""
    viewport = window.viewport
    index = [0]
    cls = type(viewport)
    build = cls.build

    def replay(self):
        return frames[index[0] % len(frames)]

    def next_frame():
        index[0] += 1
        viewport.update()

    cls.build = replay
    viewport.frameSwapped.connect(next_frame)
    start, painted = time.perf_counter(), viewport.paint_count
    viewport.update()
    _wait(app, seconds)
    elapsed = time.perf_counter() - start
    viewport.frameSwapped.disconnect(next_frame)
    _wait(app, 0.2)
    cls.build = build
    return (viewport.paint_count - painted) / elapsed


def _bare(app, window, frames: list, seconds: float, played_quality: tuple[float, int]) -> float:
    """Frames per second of a bare QOpenGLWidget drawing ``frames`` round and round."""
    from PySide6.QtOpenGLWidgets import QOpenGLWidget

    from animeditor.gui.viewport import viewport as viewport_mod
    from animeditor.render.gl.render_target import RenderTarget
    from animeditor.render.gl.renderer import Renderer

    size = window.viewport.size()
    quality = played_quality

    class Bare(QOpenGLWidget):
        def __init__(self):
            super().__init__()
            self.setFormat(viewport_mod.surface_format())
            self.renderer = None
            self.index = 0
            self.drawn = 0
            self.target = None

        def initializeGL(self):  # noqa: N802
            self.renderer = Renderer()
            self.renderer.initialize()
            self.target = RenderTarget()

        def paintGL(self):  # noqa: N802
            frame = frames[self.index % len(frames)]
            ratio = self.devicePixelRatioF()
            w, h = max(1, round(self.width() * ratio)), max(1, round(self.height() * ratio))
            scale, samples = quality
            self.target.draw(self.renderer, frame, w, h, self.defaultFramebufferObject(), scale, samples)
            self.index += 1
            self.drawn += 1

    bare = Bare()
    bare.resize(size)
    bare.show()
    _wait(app, 0.5)
    bare.frameSwapped.connect(bare.update)
    bare.drawn = 0
    start = time.perf_counter()
    bare.update()
    _wait(app, seconds)
    elapsed = time.perf_counter() - start
    bare.frameSwapped.disconnect(bare.update)
    fps = bare.drawn / elapsed
    bare.close()
    return fps


def _measure(app, window, seconds: float, mode: str):
    """Runs 1-3 with the viewport's fast playback ``mode``; returns (editor fps, bare fps, quality played)."""
    vp = window.viewport
    frames: list = []
    fps, paints, uploads, quality = _play(app, window, seconds, frames)
    print(f"\n=== fast_playback={mode}: while playing the viewport rendered at {quality[0]:g}x its size, "
          f"{quality[1]} MSAA samples")
    print(f"1. editor, no instrumentation: {fps:.1f} fps achieved (target {window.document.fps:g}); "
          f"{paints} viewport paints, {uploads} buffer uploads while playing")
    PROFILE.reset()
    PROFILE.enabled = True
    start = time.perf_counter()
    fps2, _paints, _uploads, _quality = _play(app, window, seconds, None)
    wall = time.perf_counter() - start
    PROFILE.enabled = False
    shown = max(1, round(fps2 * seconds))
    print(f"2. editor, instrumented: {fps2:.1f} fps; where the wall time goes (self time; ms per shown frame):")
    busy = sum(PROFILE.self_s.values())
    for label, s in sorted(PROFILE.self_s.items(), key=lambda kv: -kv[1]):
        if s / wall < 0.002 and "raster" not in label:
            continue
        print(f"   {label:<58} {s / shown * 1e3:8.2f} ms {100 * s / wall:6.1f} %  ({PROFILE.calls[label]} calls)")
    print(f"   {'idle (waiting in the event loop) and the rest':<58} {(wall - busy) / shown * 1e3:8.2f} ms "
          f"{100 * (wall - busy) / wall:6.1f} %")
    viewport_labels = ("paint: viewport", "Renderer.draw (GL calls)", "GL raster of the viewport (glFinish)")
    raster = sum(s for label, s in PROFILE.self_s.items() if label in viewport_labels)
    model = sum(s for label, s in PROFILE.self_s.items() if label in ("evaluate", "build_frame", "onion ghosts"))
    print(f"   viewport paint (GL calls + raster) {raster / shown * 1e3:.2f} ms, evaluate + build_frame "
          f"{model / shown * 1e3:.2f} ms per frame")
    vp.set_playing(True)   # the replay draws at the quality of playback
    alone_fps = _viewport_only(app, window, frames, seconds)
    vp.set_playing(False)
    print(f"   the editor's viewport alone repainting the same frames (nothing else changing): {alone_fps:.1f} fps")
    bare_fps = _bare(app, window, frames, seconds, quality)
    print(f"3. bare QOpenGLWidget {vp.width()}x{vp.height()}, same Renderer, the same {len(frames)} RenderFrames, "
          f"same quality: {bare_fps:.1f} fps (as fast as it can)")
    return fps, bare_fps, quality


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--no-select", action="store_true", help="play with nothing selected")
    parser.add_argument("--curve-editor", action="store_true",
                        help="the curve editor's tab in front instead of the dope sheet's")
    parser.add_argument("--modes", default="off,auto",
                        help="fast_playback modes to measure, comma-separated (off: full quality, as before)")
    args = parser.parse_args(argv if argv is not None else [])
    display = _ensure_display()
    os.environ.setdefault("QT_QPA_PLATFORM", "xcb")
    try:
        from animeditor.gui.app import launch

        launch.prepare_gl_environment()
        from PySide6.QtCore import QSettings

        app = _make_app()
        from animeditor.gui.app.main_window import MainWindow
        from animeditor.io.project.load import load_project

        scratch = tempfile.mkdtemp(prefix="bench_playback_")
        document = load_project(SHOWCASE)
        _instrument()   # before the window exists: Qt binds the Python overrides when it is made
        window = MainWindow(document, settings=QSettings(os.path.join(scratch, "settings.ini"),
                                                         QSettings.Format.IniFormat),
                            recovery_dir=Path(scratch), offer_recovery=False)
        type(app).window = window
        window.resize(*WINDOW)
        window.show()
        _wait(app, 1.5)
        if not args.no_select and "ball" in document.objects:
            window.selection.select_objects(["ball"])
            _wait(app, 0.5)
        if args.curve_editor:
            window.curve_editor_dock.raise_()
            _wait(app, 1.0)
        from animeditor.render.gl.renderer import gl_info

        window.viewport.makeCurrent()
        info = gl_info()
        window.viewport.doneCurrent()
        vp = window.viewport
        print(f"showcase, window {window.width()}x{window.height()}, {'curve editor' if args.curve_editor else 'dope sheet'} in front, viewport {vp.width()}x{vp.height()}, "
              f"GL: {info['renderer']}; selected: {', '.join(window.selection.objects) or 'nothing'}; "
              f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
        results = {}
        for mode in args.modes.split(","):
            vp.set_fast_playback(mode)
            results[mode] = _measure(app, window, args.seconds, mode)
        print(f"\n{'summary':<44} {'editor fps':>10} {'bare fps':>9} {'bare/editor':>12}")
        met = False
        for mode, (fps, bare_fps, quality) in results.items():
            ratio = bare_fps / fps if fps else float("inf")
            label = f"fast_playback={mode} (scale {quality[0]:g}, {quality[1]} samples)"
            print(f"{label:<44} {fps:10.1f} {bare_fps:9.1f} {ratio:12.2f}")
        last = list(results)[-1]
        fps, bare_fps, _quality = results[last]
        ratio = bare_fps / fps if fps else float("inf")
        met = fps >= document.fps - 0.5 or (bare_fps < document.fps and ratio <= TARGET_RATIO)
        gain = (f", {fps / max(results['off'][0], 1e-9):.2f}x full quality's" if "off" in results and last != "off"
                else "")
        print(f"fast_playback={last}: achieved {fps:.1f} fps{gain}; bare widget / editor = {ratio:.2f}x (target: >= {document.fps:g} fps, or <= "
              f"{TARGET_RATIO}x where the bare widget is slower than that): {'met' if met else 'MISSED'}")
        window.close()
        return 0 if met else 1
    finally:
        if display is not None:
            display.stop()


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
