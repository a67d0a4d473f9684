"""The dialogs of Key ▸ Reduce…, Smooth…, Bake… and Clean: their fields, read as plain settings.

Each dialog only collects settings (``settings()``); ``gui.app.menus`` opens it window-modal and
runs the matching ``gui.keys.mocap_commands`` function when it is accepted. The Smooth dialog
previews: whenever a field changes it hands the smoothed curves to ``preview`` (the curve editor's
``set_preview``, which draws them instead of the document's), and clears the preview when it closes.
"""

from __future__ import annotations

from typing import Callable

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import (QCheckBox, QComboBox, QDialog, QDialogButtonBox, QDoubleSpinBox, QFormLayout, QLabel,
                               QSpinBox, QWidget)


def _spin(name: str, value: float, lo: float, hi: float, decimals: int, suffix: str = "", step: float | None = None,
          tip: str = "") -> QDoubleSpinBox:
    spin = QDoubleSpinBox()
    spin.setObjectName(name)
    spin.setDecimals(decimals)
    spin.setRange(lo, hi)
    spin.setValue(value)
    if step is not None:
        spin.setSingleStep(step)
    if suffix:
        spin.setSuffix(suffix)
    if tip:
        spin.setToolTip(tip)
    return spin


class _Dialog(QDialog):
    def __init__(self, parent: QWidget | None, title: str, scope_text: str) -> None:
        super().__init__(parent)
        self.setWindowTitle(title)
        self.form = QFormLayout(self)
        self.scope_label = QLabel(f"Acts on {scope_text}.")
        self.scope_label.setObjectName("mocap_scope")
        self.form.addRow(self.scope_label)

    def _finish(self) -> None:
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        self.ok_button = self.buttons.button(QDialogButtonBox.StandardButton.Ok)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        self.form.addRow(self.buttons)


class ReduceDialog(_Dialog):
    """Error (value units, degrees for Euler curves, or % of each curve's range) and the
    quaternion tracks' angle."""

    def __init__(self, parent: QWidget | None, scope_text: str) -> None:
        super().__init__(parent, "Reduce Keys", scope_text)
        self.error = _spin("reduce_error", 0.1, 0.0, 1e6, 4, step=0.01,
                           tip="The largest distance from the original curve at any frame or half-frame "
                               "(value units; degrees for Euler rotations)")
        self.relative = QCheckBox("as % of each curve's range")
        self.relative.setObjectName("reduce_relative")
        self.angle = _spin("reduce_angle", 0.5, 0.0, 180.0, 3, "°", 0.1,
                           "How far quaternion rotation tracks may turn from the original")
        self.form.addRow("Error", self.error)
        self.form.addRow("", self.relative)
        self.form.addRow("Rotation track angle", self.angle)
        self._finish()

    def settings(self) -> dict:
        relative = self.relative.isChecked()
        return {"error": self.error.value() / 100.0 if relative else self.error.value(), "relative": relative,
                "angle_deg": self.angle.value()}


SMOOTH_METHODS = (("Butterworth (cut-off)", "butterworth"), ("Gaussian (width)", "gaussian"))


class SmoothDialog(_Dialog):
    """Butterworth cut-off and order, or Gaussian width; previews through ``preview``."""

    def __init__(self, parent: QWidget | None, scope_text: str, fps: float,
                 compute: Callable[[dict], dict] | None = None, preview: Callable[[dict], None] | None = None) -> None:
        super().__init__(parent, "Smooth Keys", scope_text)
        self._compute, self._preview = compute, preview
        self.method = QComboBox()
        self.method.setObjectName("smooth_method")
        for label, name in SMOOTH_METHODS:
            self.method.addItem(label, name)
        nyquist = fps / 2.0
        self.cutoff = _spin("smooth_cutoff", min(3.0, nyquist * 0.5), 0.01, nyquist - 0.01, 2, " Hz", 0.5,
                            f"Motion faster than this is removed (below {nyquist:g} Hz, half the frame rate)")
        self.order = QSpinBox()
        self.order.setObjectName("smooth_order")
        self.order.setRange(1, 8)
        self.order.setValue(2)
        self.sigma = _spin("smooth_sigma", 2.0, 0.1, 1000.0, 2, " frames", 0.5, "The Gaussian's standard deviation")
        self.form.addRow("Filter", self.method)
        self.form.addRow("Cut-off", self.cutoff)
        self.form.addRow("Order", self.order)
        self.form.addRow("Width", self.sigma)
        self.error_label = QLabel("")
        self.error_label.setObjectName("smooth_problem")
        self.form.addRow(self.error_label)
        self._finish()
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(0)
        self._timer.timeout.connect(self.update_preview)
        for signal in (self.method.currentIndexChanged, self.cutoff.valueChanged, self.order.valueChanged,
                       self.sigma.valueChanged):
            signal.connect(lambda *_: self._timer.start())
        self.method.currentIndexChanged.connect(self._show_fields)
        self.finished.connect(self._clear_preview)
        self._show_fields()
        self.previewed: dict = {}
        self._timer.start()

    def _show_fields(self) -> None:
        butter = self.method.currentData() == "butterworth"
        for widget, show in ((self.cutoff, butter), (self.order, butter), (self.sigma, not butter)):
            widget.setVisible(show)
            label = self.form.labelForField(widget)
            if label is not None:
                label.setVisible(show)

    def settings(self) -> dict:
        if self.method.currentData() == "butterworth":
            return {"method": "butterworth", "cutoff_hz": self.cutoff.value(), "order": self.order.value()}
        return {"method": "gaussian", "sigma_frames": self.sigma.value()}

    def update_preview(self) -> None:
        if self._compute is None:
            return
        try:
            self.previewed = self._compute(self.settings())
        except ValueError as exc:
            self.previewed = {}
            self.error_label.setText(str(exc))
            self.ok_button.setEnabled(False)
        else:
            self.error_label.setText("")
            self.ok_button.setEnabled(True)
        if self._preview is not None:
            self._preview(self.previewed)

    def _clear_preview(self) -> None:
        self._timer.stop()
        if self._preview is not None:
            self._preview({})


class BakeDialog(_Dialog):
    """Frame range, step, and an optional reduction right after."""

    def __init__(self, parent: QWidget | None, scope_text: str, frame_start: int, frame_end: int) -> None:
        super().__init__(parent, "Bake", scope_text)
        self.first, self.last, self.step = QSpinBox(), QSpinBox(), QSpinBox()
        for spin, name, value in ((self.first, "bake_first", frame_start), (self.last, "bake_last", frame_end)):
            spin.setObjectName(name)
            spin.setRange(-100000, 100000)
            spin.setValue(value)
        self.step.setObjectName("bake_step")
        self.step.setRange(1, 1000)
        self.step.setValue(1)
        self.step.setSuffix(" frames")
        self.reduce = QCheckBox("reduce right after, within")
        self.reduce.setObjectName("bake_reduce")
        self.reduce_error = _spin("bake_reduce_error", 0.01, 0.0, 1e6, 4, step=0.01,
                                  tip="Value units; degrees for rotations")
        self.form.addRow("First frame", self.first)
        self.form.addRow("Last frame", self.last)
        self.form.addRow("Key every", self.step)
        self.form.addRow(self.reduce, self.reduce_error)
        self._finish()

    def settings(self) -> dict:
        return {"frame_start": self.first.value(), "frame_end": self.last.value(), "step": self.step.value(),
                "reduce_error": self.reduce_error.value() if self.reduce.isChecked() else None}


class CleanDialog(_Dialog):
    """The tolerance under which a key changes nothing (and a channel is constant)."""

    def __init__(self, parent: QWidget | None, scope_text: str, channels: bool) -> None:
        super().__init__(parent, "Clean Channels" if channels else "Clean Keys", scope_text)
        self.tolerance = _spin("clean_tolerance", 0.001, 0.0, 1e6, 6, step=0.001,
                               tip="Value units; degrees for rotations")
        self.channels = QCheckBox("also remove constant channels (their value becomes the rest value)")
        self.channels.setObjectName("clean_channels")
        self.channels.setChecked(channels)
        self.form.addRow("Tolerance", self.tolerance)
        self.form.addRow(self.channels)
        self._finish()

    def settings(self) -> dict:
        return {"tolerance": self.tolerance.value(), "channels": self.channels.isChecked()}





class MocapMenu:
    """The Key menu's Reduce…, Smooth…, Bake…, Clean Keys… and Clean Channels… entries for a window
    (duck-typed: ``editor_context``, ``statusBar()``, and ``curve_editor`` with ``set_preview`` for
    the Smooth preview). Each opens its dialog window-modal (``dialog`` is the open one) and, when
    accepted, runs its ``gui.keys.mocap_commands`` command (one undo step) and shows its report in
    the status bar."""

    def __init__(self, window, menu) -> None:
        from PySide6.QtGui import QAction

        self.w = window
        self.dialog: QDialog | None = None
        self.actions = {}
        for name, text, slot, tip in (
                ("reduce", "&Reduce…", self.reduce, "Replace dense keys by the fewest Bezier keys within an error"),
                ("smooth", "S&mooth…", self.smooth, "Low-pass filter the keys (Butterworth or Gaussian), previewed "
                                                     "in the curve editor"),
                ("bake", "&Bake…", self.bake, "Key what follow-path, IK and clip layers do to the selected objects, "
                                               "then switch those off"),
                ("clean_keys", "C&lean Keys…", lambda: self.clean(False), "Remove keys that change nothing"),
                ("clean_channels", "Clean C&hannels…", lambda: self.clean(True),
                 "Remove keys that change nothing and channels that are constant")):
            action = QAction(text, window)
            action.setToolTip(tip)
            action.setStatusTip(tip)
            action.triggered.connect(lambda _c=False, s=slot: s())
            menu.addAction(action)
            self.actions[name] = action

    # helpers
    def _ctx(self):
        return self.w.editor_context

    def _say(self, text: str) -> None:
        self.w.statusBar().showMessage(text, 8000)

    def _open(self, dialog: QDialog, run: Callable[[dict], None]) -> QDialog:
        self.dialog = dialog

        def accepted() -> None:
            try:
                run(dialog.settings())
            except (ValueError, KeyError) as exc:
                self._say(f"{dialog.windowTitle()}: {exc}")

        dialog.accepted.connect(accepted)
        dialog.open()
        return dialog

    def _scope_text(self) -> str | None:
        from animeditor.gui.keys.mocap_commands import mocap_scope

        scope = mocap_scope(self._ctx())
        if not scope:
            self._say("Nothing to work on: the scene has no animated channel")
            return None
        return scope.what

    # commands
    def reduce(self) -> QDialog | None:
        from animeditor.gui.keys.mocap_commands import reduce_keys

        what = self._scope_text()
        if what is None:
            return None
        return self._open(ReduceDialog(self.w, what),
                          lambda s: self._say(f"Reduce: {reduce_keys(self._ctx(), **s).describe()}"))

    def smooth(self) -> QDialog | None:
        from animeditor.gui.keys.mocap_commands import smooth_keys, smooth_preview

        what = self._scope_text()
        if what is None:
            return None
        ctx = self._ctx()
        editor = getattr(self.w, "curve_editor", None)
        preview = getattr(editor, "set_preview", None)
        dialog = SmoothDialog(self.w, what, ctx.document.fps, compute=lambda s: smooth_preview(ctx, s), preview=preview)

        def run(settings: dict) -> None:
            n = smooth_keys(ctx, settings)
            self._say(f"Smooth: {n} channel{'s' * (n != 1)} smoothed")

        return self._open(dialog, run)

    def bake(self) -> QDialog | None:
        from animeditor.gui.keys.mocap_commands import bake, bake_objects

        ctx = self._ctx()
        objects = bake_objects(ctx)
        if not objects:
            self._say("Bake: select the objects to bake (nothing in the scene is moved by a path, IK or strips)")
            return None
        doc = ctx.document
        what = f"{len(objects)} object{'s' * (len(objects) != 1)}: {', '.join(objects[:4])}{'…' if len(objects) > 4 else ''}"

        def run(settings: dict) -> None:
            baked, stats = bake(ctx, **settings)
            keys = f"{stats.keys_after} keys" if stats.keys_after == stats.keys_before else \
                f"{stats.keys_before} keys reduced to {stats.keys_after}"
            self._say(f"Bake: {len(baked)} object{'s' * (len(baked) != 1)}, {stats.channels} channels, {keys}")

        return self._open(BakeDialog(self.w, what, doc.frame_start, doc.frame_end), run)

    def clean(self, channels: bool) -> QDialog | None:
        from animeditor.gui.keys.mocap_commands import clean

        what = self._scope_text()
        if what is None:
            return None
        return self._open(CleanDialog(self.w, what, channels),
                          lambda s: self._say(f"Clean: {clean(self._ctx(), s['tolerance'], channels=s['channels']).describe()}"))
__all__ = ["BakeDialog", "CleanDialog", "MocapMenu", "ReduceDialog", "SMOOTH_METHODS", "SmoothDialog"]
