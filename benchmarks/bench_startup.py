"""Start-up time of the editor on the showcase project, to its first painted viewport frame.

Run: ``python benchmarks/bench_startup.py`` (starts a virtual X display when DISPLAY is unset).
Each measurement is a fresh Python process, timed from just before it is spawned until it reports
that its first ``paintGL`` finished:

* editor: ``MainWindow`` opening ``examples/showcase.animproj`` (theme, docks, outliner,
  properties, dope sheet, viewport with the real renderer; the curve editor and the rotation
  inspector's content are built when first shown). QOpenGLWidget initialises and paints in its
  first resize event, inside ``show()``, so the first viewport frame comes before the other panels'
  first paint in both programs;
* baseline: a minimal PySide6 window holding one pyqtgraph ``PlotWidget`` and one
  ``QOpenGLWidget`` (GL 3.3 core), the least a Qt + pyqtgraph + OpenGL editor could start with.

Both run alternately ``RUNS`` times under the same environment; the medians are compared (this
shared machine's speed drifts between runs by up to ±20 %, hence nine pairs).
Target: editor / baseline <= 1.5.
"""

from __future__ import annotations

import os
import statistics
import compileall
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHOWCASE = ROOT / "examples" / "showcase.animproj"
TARGET_RATIO = 1.5
RUNS = 9
MARKER = "FIRST_FRAME"

EDITOR = textwrap.dedent(f"""
    import os, sys
    from animeditor.gui.app import launch as editor_app
    editor_app.prepare_gl_environment()
    from PySide6.QtCore import QSettings, QStandardPaths
    from PySide6.QtWidgets import QApplication
    QStandardPaths.setTestModeEnabled(True)  # never the user's settings or recovery file
    qapp = QApplication(sys.argv[:1])
    qapp.setOrganizationName("animeditor-bench")
    qapp.setApplicationName("animeditor-bench")
    editor_app.apply_dark_theme(qapp)
    from animeditor.gui.app.file_actions import load_or_report
    from animeditor.gui.app.main_window import MainWindow
    scratch = sys.argv[1]
    # As run_editor does: load, then build the window on the document.
    document = load_or_report(sys.argv[2], lambda path, problems: sys.exit(f"{{path}}: {{problems}}"))
    window = MainWindow(document, settings=QSettings(os.path.join(scratch, "settings.ini"), QSettings.Format.IniFormat),
                        recovery_dir=scratch, offer_recovery=False)
    def first(*_):
        print("{MARKER}", flush=True)
        os._exit(0)
    window.viewport.frame_drawn.connect(first)
    window.resize(1400, 900)
    window.show()
    qapp.exec()
""")

BASELINE = textwrap.dedent(f"""
    import os, sys
    from PySide6.QtGui import QSurfaceFormat
    fmt = QSurfaceFormat()
    fmt.setVersion(3, 3)
    fmt.setProfile(QSurfaceFormat.OpenGLContextProfile.CoreProfile)
    fmt.setDepthBufferSize(24)
    QSurfaceFormat.setDefaultFormat(fmt)
    from PySide6.QtOpenGLWidgets import QOpenGLWidget
    from PySide6.QtWidgets import QApplication, QSplitter
    import pyqtgraph as pg
    class GL(QOpenGLWidget):
        def paintGL(self):
            self.context().functions().glClearColor(0.2, 0.2, 0.2, 1.0)
            self.context().functions().glClear(0x4000)
            print("{MARKER}", flush=True)
            os._exit(0)
    qapp = QApplication(sys.argv[:1])
    window = QSplitter()
    window.addWidget(pg.PlotWidget())
    window.addWidget(GL())
    window.resize(1400, 900)
    window.show()
    qapp.exec()
""")


def _ensure_display():
    if os.environ.get("DISPLAY"):
        return None
    from pyvirtualdisplay import Display

    display = Display(visible=False, size=(1600, 1000), color_depth=24)
    display.start()
    return display


def _child_env() -> dict[str, str]:
    env = dict(os.environ)
    env["QT_QPA_PLATFORM"] = "xcb"
    # Both programs get their GL context through EGL on X11, as the editor does (see gui.app.launch).
    env.setdefault("QT_XCB_GL_INTEGRATION", "xcb_egl")
    env.setdefault("PYOPENGL_PLATFORM", "egl")
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def time_to_first_frame(code: str, *args: str, timeout_s: float = 120.0) -> float:
    """Seconds from spawning ``python -c code args`` until it prints the first-frame marker."""
    start = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-c", code, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=_child_env(), cwd=str(ROOT))
    try:
        for line in proc.stdout:
            if line.strip() == MARKER:
                elapsed = time.perf_counter() - start
                break
        else:
            raise RuntimeError(f"no first frame; stderr:\n{proc.stderr.read()}")
        proc.wait(timeout=timeout_s)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return elapsed


def main() -> int:
    if not SHOWCASE.is_file():
        print(f"expected the showcase project at {SHOWCASE} (make it with examples/make_showcase.py)")
        return 1
    # An installed package has its bytecode compiled (pip does it); an editable checkout under
    # PYTHONDONTWRITEBYTECODE=1 (as on this machine) would recompile ~150 modules on every start,
    # while the baseline's site-packages are compiled: compile ours too, so both start alike.
    compileall.compile_dir(str(ROOT / "animeditor"), quiet=1)
    display = _ensure_display()
    try:
        editor_s, baseline_s = [], []
        with tempfile.TemporaryDirectory(prefix="animeditor-bench-") as scratch:
            time_to_first_frame(BASELINE)  # warm the OS file cache for both, unmeasured
            time_to_first_frame(EDITOR, scratch, str(SHOWCASE))
            for _ in range(RUNS):
                baseline_s.append(time_to_first_frame(BASELINE))
                editor_s.append(time_to_first_frame(EDITOR, scratch, str(SHOWCASE)))
    finally:
        if display is not None:
            display.stop()
    editor, baseline = statistics.median(editor_s), statistics.median(baseline_s)
    ratio = editor / baseline
    print(f"baseline (PySide6 + pyqtgraph PlotWidget + QOpenGLWidget) to first frame: {baseline:.3f} s "
          f"(median of {RUNS}: {', '.join(f'{t:.3f}' for t in baseline_s)})")
    print(f"editor on {SHOWCASE.name} to first viewport frame: {editor:.3f} s "
          f"(median of {RUNS}: {', '.join(f'{t:.3f}' for t in editor_s)})")
    print(f"ratio editor / baseline: {ratio:.2f} (target <= {TARGET_RATIO})")
    return 0 if ratio <= TARGET_RATIO else 1


if __name__ == "__main__":
    sys.exit(main())
