"""Starting the editor: the QApplication, its OpenGL format and dark theme, the main window, and
the crash guard (``crash_guard``: an exception in a slot writes the recovery file and is shown; the
editor keeps running), installed here and nowhere else.

The default QSurfaceFormat (OpenGL 3.3 core) must be set before the QApplication exists: Qt
creates its shared GL context from it, and a QOpenGLWidget's context must be compatible with that.
"""

from __future__ import annotations

import os
import sys

from PySide6.QtGui import QColor, QPalette, QSurfaceFormat
from PySide6.QtWidgets import QApplication

ORGANIZATION = "animeditor"
APPLICATION = "animeditor"

# Dark greys close to Blender's default theme; accent blue as the dope sheet's playhead.
_PALETTE = {
    QPalette.ColorRole.Window: "#2b2b2b",
    QPalette.ColorRole.WindowText: "#dcdcdc",
    QPalette.ColorRole.Base: "#1f1f1f",
    QPalette.ColorRole.AlternateBase: "#262626",
    QPalette.ColorRole.ToolTipBase: "#1b1b1b",
    QPalette.ColorRole.ToolTipText: "#e8e8e8",
    QPalette.ColorRole.PlaceholderText: "#7d7d7d",
    QPalette.ColorRole.Text: "#dcdcdc",
    QPalette.ColorRole.Button: "#353535",
    QPalette.ColorRole.ButtonText: "#dcdcdc",
    QPalette.ColorRole.BrightText: "#ff6b6b",
    QPalette.ColorRole.Light: "#454545",
    QPalette.ColorRole.Midlight: "#3a3a3a",
    QPalette.ColorRole.Mid: "#2a2a2a",
    QPalette.ColorRole.Dark: "#1a1a1a",
    QPalette.ColorRole.Shadow: "#0c0c0c",
    QPalette.ColorRole.Highlight: "#3d6fb8",
    QPalette.ColorRole.HighlightedText: "#ffffff",
    QPalette.ColorRole.Link: "#6fa8ff",
}
_STYLE_SHEET = """
QMainWindow::separator { background: #1e1e1e; width: 4px; height: 4px; }
QMainWindow::separator:hover { background: #3d6fb8; }
QDockWidget { color: #cfcfcf; }
QDockWidget::title { background: #333333; padding: 4px 6px; border-bottom: 1px solid #1e1e1e; }
QTabBar::tab { background: #2e2e2e; color: #b8b8b8; padding: 4px 12px; border: 1px solid #1e1e1e; }
QTabBar::tab:selected { background: #3a3a3a; color: #ffffff; }
QGroupBox { border: 1px solid #3a3a3a; border-radius: 3px; margin-top: 14px; padding-top: 4px; }
QGroupBox::title { subcontrol-origin: margin; left: 8px; padding: 0 4px; color: #bdbdbd; }
QStatusBar { background: #232323; color: #bdbdbd; }
QStatusBar QLabel { color: #bdbdbd; }
QToolBar { border: none; spacing: 2px; padding: 2px; }
QMenu::item:disabled { color: #6a6a6a; }
"""


def gl_surface_format() -> QSurfaceFormat:
    from animeditor.gui.viewport.viewport import surface_format

    return surface_format()


def apply_dark_theme(app: QApplication) -> None:
    """Fusion style with a dark palette (also used by the screenshot tests)."""
    app.setStyle("Fusion")
    palette = QPalette()
    for role, color in _PALETTE.items():
        palette.setColor(role, QColor(color))
    for role in (QPalette.ColorRole.WindowText, QPalette.ColorRole.Text, QPalette.ColorRole.ButtonText):
        palette.setColor(QPalette.ColorGroup.Disabled, role, QColor("#6e6e6e"))
    app.setPalette(palette)
    app.setStyleSheet(_STYLE_SHEET)


def prepare_gl_environment() -> None:
    """Before the QApplication exists: PyOpenGL runs on its EGL platform (``render.gl`` sets it, as
    the headless renderer needs), so Qt must make its contexts through EGL on X11 as well, or
    PyOpenGL cannot see the context Qt made current (an explicit user choice wins)."""
    os.environ.setdefault("QT_XCB_GL_INTEGRATION", "xcb_egl")
    import animeditor.render.gl  # noqa: F401  (sets PYOPENGL_PLATFORM before OpenGL is imported)

    QSurfaceFormat.setDefaultFormat(gl_surface_format())


def run_editor(project_path: str | None) -> int:
    """Open the editor (on ``project_path`` if given) and run it; returns the exit code."""
    prepare_gl_environment()
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setOrganizationName(ORGANIZATION)
    app.setApplicationName(APPLICATION)
    app.setApplicationDisplayName("animeditor")
    apply_dark_theme(app)

    from animeditor.gui.app.crash_guard import install_crash_guard
    from animeditor.gui.app.file_actions import LoadProblemsDialog, describe_failure, error_dialog, load_or_report
    from animeditor.gui.app.main_window import MainWindow

    def unexpected(path: str, exc: BaseException) -> None:
        text, details = describe_failure(exc, path)
        error_dialog(None, "Could not open project", text + "\n\nThe editor starts with a new project.", details)

    # Load before building the window, so the views are built once, on the project.
    document = None
    warnings: list = []
    if project_path:
        document = load_or_report(project_path, lambda path, problems: LoadProblemsDialog(path, problems).exec(),
                                  warnings=warnings, unexpected=unexpected)
    window = MainWindow(document)
    if document is not None and not window.recovered:
        window.file_actions.remember(project_path)
        window.file_actions.show_load_warnings(project_path, warnings)
    guard = install_crash_guard(window)  # from here on, an exception in a slot saves the work and says so
    window.show()
    try:
        return app.exec()
    finally:
        guard.uninstall()
