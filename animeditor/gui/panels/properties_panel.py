"""The properties panel: the active object's (or bone's) properties and the selected keys, edited
numerically. An active bone shows ``panels.bone_panel`` in place of the object box; an armature
object shows its armature settings below its object box.

Fields are ``gui.fields.NumberField`` (drag to scrub, click to type an expression, ``I`` over one
keys that property) and show values at the current time (degrees for Euler rotations, as
``gui.keys.units`` decides for the curve editor too; metres; frames for key times). Each edit is
one undo step (a drag or a typed edit is one session). Edits follow auto-key
(``gui.object_commands.edit_property``): with it off, editing an animated property shows the new
value (orange) until the frame changes, and ``I`` keys it; with it on, the edit keys that property.
Colours as Blender's: yellow keyed on this frame, green animated, orange changed but not keyed.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (QColorDialog, QComboBox, QFormLayout, QGroupBox, QHBoxLayout, QLabel, QLineEdit,
                               QPushButton, QScrollArea, QVBoxLayout, QWidget)

from animeditor.core import vocabulary as V
from animeditor.core.curves import edits
from animeditor.core.document import Document
from animeditor.core.properties import ROTATION_MODES
from animeditor.core.target import format_target
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.commands import push_patch
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.keys import actions as key_actions
from animeditor.gui.keys.units import DEG_PER_RAD, display_scale, target_display_scale
from animeditor.gui.fields import NumberField
from animeditor.gui.fields.pending import pending_of
from animeditor.gui.fields.state import field_state
from animeditor.gui.panels.morph_panel import MORPH_KINDS, MorphPanel
from animeditor.gui.object_commands import edit_property, property_title, rename_object, shown_value
from animeditor.gui.rotation_mode_command import convert_rotation



class FieldSpin(NumberField):
    """The panel's number field (``gui.fields.NumberField``): ``FieldSpin(decimals, step, suffix)``."""

    def __init__(self, decimals: int, step: float, suffix: str = "", limit: float = 1e7) -> None:
        super().__init__(decimals, step, suffix, limit)


def _combo(items: tuple[str, ...]) -> QComboBox:
    box = QComboBox()
    for name in items:
        box.addItem(name.replace("_", " ").capitalize(), name)
    return box


def _set_combo(box: QComboBox, name: str | None) -> None:
    box.blockSignals(True)
    box.setCurrentIndex(box.findData(name) if name is not None else -1)
    box.blockSignals(False)


def srgb_from_linear(c: float) -> float:
    c = min(max(c, 0.0), 1.0)
    return 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


def linear_from_srgb(c: float) -> float:
    c = min(max(c, 0.0), 1.0)
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


class PropertiesPanel(ContextView, QScrollArea):
    """Object and key properties of the current selection."""

    def __init__(self, context: EditorContext, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.editor_context = context
        document = context.document
        selection = context.selection
        self.setWidgetResizable(True)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        body = QWidget()
        layout = QVBoxLayout(body)
        layout.setContentsMargins(6, 6, 6, 6)
        self.empty_label = QLabel("Select an object in the viewport or the outliner.")
        self.empty_label.setWordWrap(True)
        self.empty_label.setEnabled(False)
        layout.addWidget(self.empty_label)
        layout.addStretch(1)
        # The object box, the morph and texture panels and the key box are built when refresh first
        # needs them (the _ensure_* methods), in that order below the hint; None until then: most
        # scenes start with nothing selected, and each costs start-up time (the morph panel also
        # installs an app-wide event filter). Their fields exist once their box does.
        self._body, self._layout = body, layout
        self.object_box: QGroupBox | None = None
        self.morph_panel: MorphPanel | None = None          # morph objects only
        self.flipbook_panel = None                           # textured objects only
        self.key_box: QGroupBox | None = None
        self.bone_panel = None                               # armatures and bones only
        self.setWidget(body)
        selection.changed.connect(self.refresh)
        self._links = DocumentLinks(self)
        self._connect(document)
        pending_of(context).changed.connect(self._on_pending_changed)
        self.refresh()

    def _on_pending_changed(self) -> None:
        if self.isVisible():
            self.refresh()

    # ------------------------------------------------------------------ building
    def _insert_after(self, widget: QWidget, *before: QWidget | None) -> None:
        """Put ``widget`` after the first of ``before`` already built (the hint label always is)."""
        anchor = next(w for w in (*before, self.empty_label) if w is not None)
        widget.hide()   # until refresh decides (an added widget would show itself on the next event loop turn)
        self._layout.insertWidget(self._layout.indexOf(anchor) + 1, widget)

    def _ensure_object_box(self) -> QGroupBox:
        """The object box (name, transform, colour fields), built now if it was not yet."""
        if self.object_box is None:
            self.object_box = self._build_object_box()
            self._insert_after(self.object_box)
        return self.object_box

    def _ensure_key_box(self) -> QGroupBox:
        """The key box (frame, value, interpolation...), built now if it was not yet."""
        if self.key_box is None:
            self.key_box = self._build_key_box()
            self._insert_after(self.key_box, self.flipbook_panel, self.morph_panel, self.object_box)
        return self.key_box

    def _ensure_morph_panel(self) -> MorphPanel:
        """Sliders of the active morph object, just below the object box; built now if it was not yet."""
        if self.morph_panel is None:
            # Parented before its first refresh, so showing itself never opens a top-level window.
            self.morph_panel = MorphPanel(self.editor_context, self._body)
            self._insert_after(self.morph_panel, self.object_box)
            self.morph_panel.refresh()
        return self.morph_panel

    def _ensure_flipbook_panel(self):
        """Texture and flipbook settings of the active textured object; built now if it was not yet."""
        if self.flipbook_panel is None:
            from animeditor.gui.panels.flipbook_panel import FlipbookPanel

            self.flipbook_panel = FlipbookPanel(self.editor_context, self._body)
            self._insert_after(self.flipbook_panel, self.morph_panel, self.object_box)
            self.flipbook_panel.refresh()
        return self.flipbook_panel

    def _ensure_bone_panel(self):
        """The bone and armature boxes, just below the object box; built now if they were not yet."""
        if self.bone_panel is None:
            from animeditor.gui.panels.bone_panel import BonePanel

            self.bone_panel = BonePanel(self.editor_context, FieldSpin, self._body)
            self._insert_after(self.bone_panel, self.object_box)
        return self.bone_panel

    def _build_needed_panels(self, oid: str | None) -> None:
        if oid is None:
            return
        obj = self.document.objects[oid]
        if obj.kind == "armature":
            self._ensure_bone_panel()
        if obj.kind in MORPH_KINDS:
            self._ensure_morph_panel()  # it shows itself for morph objects
        if "texture" in obj.data:
            self._ensure_flipbook_panel()  # it shows itself for textured objects

    def _vector(self, prop: str, labels: str, decimals: int, step: float, suffix: str = "") -> tuple[QWidget, list[FieldSpin]]:
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        h.setSpacing(3)
        spins = []
        for component, label in enumerate(labels):
            spin = FieldSpin(decimals, step, suffix)
            spin.setPrefix(f"{label} ")
            spin.setObjectName(f"{prop}_{component}")
            spin.valueChanged.connect(lambda v, p=prop, c=component, s=spin: self._on_component_edited(p, c, v, s))
            h.addWidget(spin)
            spins.append(spin)
        return row, spins

    def _build_object_box(self) -> QGroupBox:
        box = QGroupBox("Object")
        form = QFormLayout(box)
        self.name_edit = QLineEdit()
        self.name_edit.setObjectName("name")
        self.name_edit.editingFinished.connect(self._on_name_edited)
        form.addRow("Name", self.name_edit)
        row, self.location_spins = self._vector("location", "XYZ", 3, 0.1, " m")
        form.addRow("Location", row)
        self.euler_row, self.euler_spins = self._vector("rotation_euler", "XYZ", 2, 5.0, "°")
        form.addRow("Rotation", self.euler_row)
        self.quat_row, self.quat_spins = self._vector("rotation_quaternion", "WXYZ", 4, 0.05)
        form.addRow("Rotation", self.quat_row)
        self.rotation_mode = QComboBox()
        for mode in ROTATION_MODES:
            label = "Quaternion" if mode == "quaternion" else f"{mode}  (intrinsic)" if mode.isupper() else \
                f"{mode}  (extrinsic{' · Blender ' + mode.upper() if len(set(mode)) == 3 else ''})"
            self.rotation_mode.addItem(label, mode)
        self.rotation_mode.setToolTip("Euler order (scipy convention: lowercase extrinsic, uppercase intrinsic) "
                                      "or quaternion")
        self.rotation_mode.currentIndexChanged.connect(self._on_rotation_mode_chosen)
        form.addRow("Mode", self.rotation_mode)
        row, self.scale_spins = self._vector("scale", "XYZ", 3, 0.1)
        form.addRow("Scale", row)
        color_row = QWidget()
        h = QHBoxLayout(color_row)
        h.setContentsMargins(0, 0, 0, 0)
        self.color_button = QPushButton()
        self.color_button.setObjectName("color")
        self.color_button.setToolTip("Base colour (click to choose)")
        self.color_button.clicked.connect(self._on_color_clicked)
        self.alpha_spin = FieldSpin(2, 0.05, limit=1.0)
        self.alpha_spin.setRange(0.0, 1.0)
        self.alpha_spin.setPrefix("A ")
        self.alpha_spin.valueChanged.connect(lambda v: self._on_component_edited("color", 3, v, self.alpha_spin))
        h.addWidget(self.color_button, 2)
        h.addWidget(self.alpha_spin, 1)
        form.addRow("Colour", color_row)
        self._form = form
        return box

    def _build_key_box(self) -> QGroupBox:
        box = QGroupBox("Key")
        form = QFormLayout(box)
        self.key_label = QLabel()
        self.key_label.setWordWrap(True)
        form.addRow(self.key_label)
        self.key_time = FieldSpin(2, 1.0, " f")
        self.key_time.setObjectName("key_time")
        self.key_time.set_target(self.editor_context, None, label="Frame of the selected key (types s, f units)")
        self.key_time.valueChanged.connect(self._on_key_time_edited)
        form.addRow("Frame", self.key_time)
        self.key_value = FieldSpin(4, 0.1)
        self.key_value.setObjectName("key_value")
        self.key_value.set_target(self.editor_context, None, label="Value of the selected key")
        self.key_value.valueChanged.connect(self._on_key_value_edited)
        form.addRow("Value", self.key_value)
        self.interp = _combo(V.INTERPOLATIONS)
        self.interp.currentIndexChanged.connect(lambda _i: self._on_key_setting("interp"))
        form.addRow("Interpolation", self.interp)
        self.easing = _combo(V.EASINGS)
        self.easing.currentIndexChanged.connect(lambda _i: self._on_key_setting("easing"))
        form.addRow("Easing", self.easing)
        self.handle_left = _combo(V.HANDLE_TYPES)
        self.handle_left.currentIndexChanged.connect(lambda _i: self._on_key_setting("left"))
        form.addRow("Left handle", self.handle_left)
        self.handle_right = _combo(V.HANDLE_TYPES)
        self.handle_right.currentIndexChanged.connect(lambda _i: self._on_key_setting("right"))
        form.addRow("Right handle", self.handle_right)
        return box

    # ------------------------------------------------------------------ document
    def _connect(self, document: Document) -> None:
        self._links.link(document, [("changed", self.refresh), ("time_changed", self._on_time_changed)])

    def set_document(self, document: Document) -> None:
        self.editor_context.set_document(document)  # a no-op when the window already swapped it
        for panel in (self.morph_panel, self.flipbook_panel):
            if panel is not None:
                panel.set_document(document)
        self._connect(document)
        self.refresh()

    def _on_time_changed(self, _time_s: float) -> None:
        if self.isVisible():  # fields follow the playhead; skip the work while hidden
            self.refresh()

    # ------------------------------------------------------------------ showing
    def active_object(self) -> str | None:
        oid = self.selection.active_object
        return oid if oid in self.document.objects else None

    def selected_keys(self) -> list[tuple[str, str]]:
        """Selected (curve id, key id) pairs that exist, in a stable order."""
        curves = self.document.curves
        return sorted((c, k) for c, k in self.selection.keys if c in curves and k in curves[c].key_ids)

    def refresh(self) -> None:
        oid = self.active_object()
        self._build_needed_panels(oid)
        bone_active = self.bone_panel is not None and self.bone_panel.refresh() and \
            self.bone_panel.active()[1] is not None
        if oid is not None or self.object_box is not None:
            self._ensure_object_box().setVisible(oid is not None and not bone_active)
        if oid is not None and not bone_active:
            self._show_object(oid)
        keys = self.selected_keys()
        if keys or self.key_box is not None:
            self._ensure_key_box().setVisible(bool(keys))
        if keys:
            self._show_keys(keys)
        self.empty_label.setVisible(oid is None and not keys)

    def _channel(self, oid: str, prop: str, component: int, rest: float) -> tuple[float, str]:
        """(value shown at the playhead, field state) of one component: a pending (changed, not
        keyed) value first, then its curve's, then the rest value."""
        target = format_target(oid, prop, component)
        state = field_state(self.editor_context, target)
        return (shown_value(self.editor_context, target) if state else rest), state

    def _aim(self, spin: FieldSpin, oid: str, prop: str, component: int) -> None:
        """Tell ``spin`` which property it edits (its label only rebuilt when the document changed)."""
        target = format_target(oid, prop, component)
        stamp = (target, id(self.document), self.document.revision)
        if getattr(spin, "_aimed", None) == stamp:
            return
        spin._aimed = stamp
        spin.set_target(self.editor_context, target, scale=display_scale(prop),
                        label=property_title(self.document, target))

    def _show_object(self, oid: str) -> None:
        obj = self.document.objects[oid]
        if not self.name_edit.hasFocus():
            self.name_edit.setText(obj.name)
        for prop, spins in (("location", self.location_spins), ("scale", self.scale_spins),
                            ("rotation_euler", self.euler_spins)):
            rest, scale = obj.value(prop), display_scale(prop)
            for c, spin in enumerate(spins):
                value, anim = self._channel(oid, prop, c, rest[c])
                self._aim(spin, oid, prop, c)
                spin.show_value(value * scale, anim)
        quat = obj.value("rotation_quaternion")
        tracks = [t for t in self.document.tracks_of(oid).values() if t.target == f"{oid}/rotation_quaternion"]
        if tracks and len(tracks[0].times):
            quat = tuple(float(x) for x in tracks[0].sample([self.document.time_s])[0])
        for c, spin in enumerate(self.quat_spins):
            if tracks:   # a rotation track drives all four: keyed through the rotation inspector or I
                spin.set_target(None, None, label=f"{obj.name} · Quaternion {'WXYZ'[c]} (rotation track: "
                                                  "edit its keys)")
                target = format_target(oid, "rotation_quaternion", c)
                if field_state(self.editor_context, target) == "changed":   # an edit not keyed (auto-key off)
                    spin.show_value(shown_value(self.editor_context, target), "changed")
                else:
                    spin.show_value(quat[c], "driven")
            else:
                value, anim = self._channel(oid, "rotation_quaternion", c, quat[c])
                self._aim(spin, oid, "rotation_quaternion", c)
                spin.show_value(value, anim)
        is_quat = obj.rotation_mode == "quaternion"
        self._form.setRowVisible(self.euler_row, not is_quat)
        self._form.setRowVisible(self.quat_row, is_quat)
        _set_combo(self.rotation_mode, obj.rotation_mode)
        channels = [self._channel(oid, "color", c, obj.value("color")[c]) for c in range(4)]
        rgba = [value for value, _anim in channels]
        self._color = rgba
        shown = QColor.fromRgbF(*(srgb_from_linear(c) for c in rgba[:3]))
        self.color_button.setStyleSheet(f"background-color: {shown.name()}; min-height: 18px;")
        self.color_button.setText("")
        self._aim(self.alpha_spin, oid, "color", 3)
        self.alpha_spin.show_value(rgba[3], channels[3][1])

    def _show_keys(self, keys: list[tuple[str, str]]) -> None:
        curve_id, key_id = keys[0]
        curve = self.document.curves[curve_id]
        key = curve.key(curve.index_of(key_id))
        more = f" (+{len(keys) - 1} more selected: settings apply to all)" if len(keys) > 1 else ""
        self.key_label.setText(f"<b>{curve.target}</b>{more}")
        self.key_time.show_value(key.time_s * self.document.fps)
        scale = target_display_scale(curve.target)
        suffix = "°" if scale == DEG_PER_RAD else ""
        if self.key_value.suffix() != suffix:  # setSuffix rewrites the text, even the one being typed
            self.key_value.setSuffix(suffix)
        self.key_value.show_value(key.value * scale)
        _set_combo(self.interp, key.interp)
        _set_combo(self.easing, key.easing)
        self.easing.setEnabled(key.interp in V.EASING_INTERPOLATIONS)
        _set_combo(self.handle_left, key.handle_left_type)
        _set_combo(self.handle_right, key.handle_right_type)

    # ------------------------------------------------------------------ editing
    def _on_name_edited(self) -> None:
        oid = self.active_object()
        if oid is not None and not rename_object(self.editor_context, oid, self.name_edit.text()):
            self.name_edit.setText(self.document.objects[oid].name)

    def _on_component_edited(self, prop: str, component: int, shown: float, spin: FieldSpin) -> None:
        oid = self.active_object()
        if oid is None:
            return
        value = shown / display_scale(prop)
        edit_property(self.editor_context, oid, prop, {component: value}, merge_id=spin.merge_id)

    def _on_rotation_mode_chosen(self, _index: int) -> None:
        oid = self.active_object()
        mode = self.rotation_mode.currentData()
        if oid is not None and mode:  # the animation is converted, its keys kept (gui.rotation_mode_command)
            convert_rotation(self.editor_context, oid, mode)

    def ask_color(self, initial: QColor) -> QColor | None:
        """The colour chosen in a dialog (None if cancelled); tests replace this method."""
        color = QColorDialog.getColor(initial, self, "Object colour")
        return color if color.isValid() else None

    def _on_color_clicked(self) -> None:
        oid = self.active_object()
        if oid is None:
            return
        initial = QColor.fromRgbF(*(srgb_from_linear(c) for c in self._color[:3]))
        chosen = self.ask_color(initial)
        if chosen is None:
            return
        rgb = (linear_from_srgb(chosen.redF()), linear_from_srgb(chosen.greenF()), linear_from_srgb(chosen.blueF()))
        edit_property(self.editor_context, oid, "color", dict(enumerate(rgb)))

    def _on_key_time_edited(self, frame: float) -> None:
        keys = self.selected_keys()
        if not keys:
            return
        curve_id, key_id = keys[0]
        curve = self.document.curves[curve_id]
        new = edits.set_key(curve, key_id, time_s=frame / self.document.fps)
        push_patch(self.undo_stack, self.document, {("curves", curve_id): new}, "Set key time",
                   self.key_time.merge_id)
        if key_id not in new.key_ids:  # cannot happen today (the moved key wins); keep the selection sane
            self.selection.prune(self.document)

    def _on_key_value_edited(self, shown: float) -> None:
        keys = self.selected_keys()
        if not keys:
            return
        curve_id, key_id = keys[0]
        curve = self.document.curves[curve_id]
        new = edits.set_values(curve, [key_id], [shown / target_display_scale(curve.target)])
        push_patch(self.undo_stack, self.document, {("curves", curve_id): new}, "Set key value",
                   self.key_value.merge_id)

    def _on_key_setting(self, which: str) -> None:
        """Interpolation / easing / handle type for every selected key: one step, by the Key menu's actions."""
        ctx = self.editor_context
        if which == "interp":
            key_actions.set_interpolation(ctx, self.interp.currentData())
        elif which == "easing":
            key_actions.set_easing(ctx, self.easing.currentData())
        else:
            combo = self.handle_left if which == "left" else self.handle_right
            key_actions.set_handle_type(ctx, combo.currentData(), side=which)
