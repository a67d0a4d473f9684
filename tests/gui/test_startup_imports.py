"""Start-up stays light: what the first frame does not need is imported when first needed."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytestmark = pytest.mark.gui

ROOT = Path(__file__).resolve().parents[2]

PROGRAM = textwrap.dedent("""
    import os, sys
    from animeditor.gui.app import launch as editor_app
    editor_app.prepare_gl_environment()
    from PySide6.QtCore import QSettings, QStandardPaths, QTimer
    from PySide6.QtWidgets import QApplication
    QStandardPaths.setTestModeEnabled(True)
    qapp = QApplication(sys.argv[:1])
    from animeditor.gui.app.file_actions import load_or_report
    from animeditor.gui.app.main_window import MainWindow
    document = load_or_report(sys.argv[2], lambda path, problems: sys.exit(f"{path}: {problems}"))
    window = MainWindow(document, settings=QSettings(os.path.join(sys.argv[1], "s.ini"), QSettings.Format.IniFormat),
                        recovery_dir=sys.argv[1], offer_recovery=False)
    def first():
        print("first frame:", "pyqtgraph" in sys.modules, "animeditor.gui.inspector.gimbal_view" in sys.modules,
              "OpenGL.GL" in sys.modules, flush=True)
        window.viewport.frame_drawn.disconnect(first)
        window.curve_editor_dock.raise_()  # the curve editor tab: now pyqtgraph is needed
        QTimer.singleShot(200, lambda: (print("curve editor:", "pyqtgraph" in sys.modules, flush=True), qapp.quit()))
    window.viewport.frame_drawn.connect(first)
    window.show()
    qapp.exec()
""")


def test_first_frame_needs_neither_pyqtgraph_nor_the_inspector_content(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    done = subprocess.run([sys.executable, "-c", PROGRAM, str(tmp_path), str(ROOT / "examples" / "showcase.animproj")],
                          capture_output=True, text=True, timeout=120, env=env, cwd=str(ROOT))
    assert done.returncode == 0, done.stderr
    assert "first frame: False False True" in done.stdout, done.stdout + done.stderr
    assert "curve editor: True" in done.stdout, done.stdout + done.stderr
