"""EditorWindow: what the main window's helpers may use of it, as a Protocol.

The menus, the file actions and the export and glTF dialogs take the window as an
:class:`EditorWindow` instead of importing ``main_window``, which builds them: the imports run one
way (main_window -> helpers -> window), so there is no cycle. ``MainWindow`` is the one
implementation (and a QWidget, the parent of the helpers' dialogs).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from PySide6.QtCore import QSettings
    from PySide6.QtGui import QUndoStack
    from PySide6.QtWidgets import QDockWidget, QMenuBar, QStatusBar

    from animeditor.core.document import Document
    from animeditor.gui.app.autosave import Autosave
    from animeditor.gui.transport.playback import Playback
    from animeditor.gui.app.preferences import Preferences
    from animeditor.gui.context import EditorContext
    from animeditor.gui.panels.outliner import Outliner
    from animeditor.gui.selection import Selection
    from animeditor.gui.viewport.viewport import Viewport


class EditorWindow(Protocol):
    editor_context: EditorContext
    file_actions: Any  # gui.app.file_actions.FileActions, which takes an EditorWindow: not named here
    playback: Playback
    autosave: Autosave
    prefs: Preferences
    settings: QSettings   # the user's (tests: their own ini file); exports remember their choices there
    viewport: Viewport
    outliner: Outliner
    undo_dock: QDockWidget
    actions_dock: QDockWidget
    clip_dock: QDockWidget
    action_list: Any   # gui.clips.action_list.ActionList
    clip_editor: Any   # gui.clips.clip_editor.ClipEditor

    @property
    def document(self) -> Document: ...

    @property
    def undo_stack(self) -> QUndoStack: ...

    @property
    def selection(self) -> Selection: ...

    def set_document(self, document: Document) -> None: ...

    def is_dirty(self) -> bool: ...

    def project_name(self) -> str: ...

    def update_title(self, *_args) -> None: ...

    def focus_area(self) -> str | None: ...

    def docks(self) -> list[QDockWidget]: ...

    def reset_layout(self) -> None: ...

    def apply_preferences(self, prefs: Preferences) -> None: ...

    def statusBar(self) -> QStatusBar: ...  # noqa: N802 - Qt's name

    def menuBar(self) -> QMenuBar: ...  # noqa: N802 - Qt's name

    def close(self) -> bool: ...


__all__ = ["EditorWindow"]
