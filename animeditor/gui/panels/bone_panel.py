"""The properties of the active bone and of its armature, shown by the properties panel.

Bone: name (renames it: its tracks follow), parent, rotation mode, the pose location / rotation /
scale at the current time (``gui.fields`` number fields, coloured and keyed like an object's: edits
follow auto-key through ``gui.object_commands.edit_property``, ``I`` over a field keys it), length, IK (target, chain length, solver, pole, influence). Armature: how
bones are drawn (octahedral or stick) and "show rest pose". Every edit is one undo step
(``gui.bone_commands``); typing into one field merges into one step until editing finishes.
"""

from __future__ import annotations

from dataclasses import replace

from PySide6.QtWidgets import (QCheckBox, QComboBox, QFormLayout, QGroupBox, QHBoxLayout, QLineEdit, QSpinBox,
                               QVBoxLayout, QWidget)

from animeditor.core.properties import ROTATION_MODES
from animeditor.core.rotation.edits import quaternion_at
from animeditor.core.skeleton.armature import BONE_DISPLAYS, IK_SOLVERS, IKSettings, armature_of
from animeditor.core.target import format_target
from animeditor.gui import bone_commands as bc
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.rotation_mode_command import convert_rotation
from animeditor.gui.fields.state import field_state
from animeditor.gui.keys.units import display_scale
from animeditor.gui.object_commands import edit_property, property_title, shown_value


def _mode_label(mode: str) -> str:
    return "Quaternion" if mode == "quaternion" else f"{mode}  ({'intrinsic' if mode.isupper() else 'extrinsic'})"


def _set_combo(box: QComboBox, data) -> None:
    box.blockSignals(True)
    box.setCurrentIndex(max(0, box.findData(data)))
    box.blockSignals(False)


class BonePanel(ContextView, QWidget):
    """The active bone's box and its armature's box; ``refresh`` shows the selection's."""

    def __init__(self, context: EditorContext, field_spin, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.editor_context = context
        self._spin = field_spin   # the properties panel's FieldSpin class (one merge id per editing session)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        self.bone_box = QGroupBox("Bone")
        self.bone_box.setObjectName("bone_box")
        form = QFormLayout(self.bone_box)
        self.name_edit = QLineEdit()
        self.name_edit.setObjectName("bone_name")
        self.name_edit.editingFinished.connect(self._on_name_edited)
        form.addRow("Name", self.name_edit)
        self.parent_combo = QComboBox()
        self.parent_combo.setObjectName("bone_parent")
        self.parent_combo.activated.connect(self._on_parent_chosen)
        form.addRow("Parent", self.parent_combo)
        self.rotation_mode = QComboBox()
        self.rotation_mode.setObjectName("bone_rotation_mode")
        for mode in ROTATION_MODES:
            self.rotation_mode.addItem(_mode_label(mode), mode)
        self.rotation_mode.setToolTip("How the bone's pose rotation is stored; the Rotation Inspector converts "
                                      "keyed rotations keeping the orientation")
        self.rotation_mode.activated.connect(self._on_mode_chosen)
        form.addRow("Mode", self.rotation_mode)
        row, self.location_spins = self._vector("location", "XYZ", 3, 0.1, " m")
        form.addRow("Location", row)
        self.euler_row, self.euler_spins = self._vector("rotation_euler", "XYZ", 2, 5.0, "°")
        form.addRow("Rotation", self.euler_row)
        self.quat_row, self.quat_spins = self._vector("rotation_quaternion", "WXYZ", 4, 0.05)
        form.addRow("Rotation", self.quat_row)
        row, self.scale_spins = self._vector("scale", "XYZ", 3, 0.1)
        form.addRow("Scale", row)
        self.length_spin = self._spin(3, 0.1)
        self.length_spin.setObjectName("bone_length")
        self.length_spin.setRange(0.0, 1e6)
        self.length_spin.valueChanged.connect(self._on_length_edited)
        form.addRow("Length", self.length_spin)
        self._form = form

        self.ik_box = QGroupBox("Inverse kinematics")
        self.ik_box.setObjectName("ik_box")
        self.ik_box.setCheckable(True)
        self.ik_box.toggled.connect(self._on_ik_toggled)
        ik = QFormLayout(self.ik_box)
        self.ik_target = QComboBox()
        self.ik_target.setObjectName("ik_target")
        self.ik_target.activated.connect(lambda _i: self._on_ik_edited())
        ik.addRow("Target", self.ik_target)
        self.ik_pole = QComboBox()
        self.ik_pole.setObjectName("ik_pole")
        self.ik_pole.activated.connect(lambda _i: self._on_ik_edited())
        ik.addRow("Pole", self.ik_pole)
        self.ik_chain = QSpinBox()
        self.ik_chain.setObjectName("ik_chain")
        self.ik_chain.setRange(1, 255)
        self.ik_chain.valueChanged.connect(lambda _v: self._on_ik_edited())
        ik.addRow("Chain", self.ik_chain)
        self.ik_solver = QComboBox()
        self.ik_solver.setObjectName("ik_solver")
        for name in IK_SOLVERS:
            self.ik_solver.addItem(name.replace("_", " ").capitalize(), name)
        self.ik_solver.activated.connect(lambda _i: self._on_ik_edited())
        ik.addRow("Solver", self.ik_solver)
        self.influence_spin = self._spin(3, 0.05, limit=1.0)
        self.influence_spin.setObjectName("ik_influence")
        self.influence_spin.setRange(0.0, 1.0)
        self.influence_spin.valueChanged.connect(
            lambda v: self._on_component_edited("ik_influence", 0, v, self.influence_spin))
        ik.addRow("Influence", self.influence_spin)

        self.armature_box = QGroupBox("Armature")
        self.armature_box.setObjectName("armature_box")
        arm = QFormLayout(self.armature_box)
        self.display_combo = QComboBox()
        self.display_combo.setObjectName("armature_display")
        for name in BONE_DISPLAYS:
            self.display_combo.addItem(name.capitalize(), name)
        self.display_combo.activated.connect(self._on_display_chosen)
        arm.addRow("Display", self.display_combo)
        self.show_rest = QCheckBox("Show rest pose")
        self.show_rest.setObjectName("armature_show_rest")
        self.show_rest.toggled.connect(self._on_show_rest_toggled)
        arm.addRow(self.show_rest)
        layout.addWidget(self.bone_box)
        layout.addWidget(self.ik_box)
        layout.addWidget(self.armature_box)

    def _vector(self, prop: str, labels: str, decimals: int, step: float, suffix: str = ""):
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        h.setSpacing(3)
        spins = []
        for component, label in enumerate(labels):
            spin = self._spin(decimals, step, suffix)
            spin.setPrefix(f"{label} ")
            spin.setObjectName(f"bone_{prop}_{component}")
            spin.valueChanged.connect(lambda v, p=prop, c=component, s=spin: self._on_component_edited(p, c, v, s))
            h.addWidget(spin)
            spins.append(spin)
        return row, spins

    # ------------------------------------------------------------------ showing
    def active(self):
        """(armature id, bone name or None) the panel shows, or None."""
        sel, doc = self.selection, self.document
        if sel.active_bone is not None:
            armature_id, bone = sel.active_bone
            obj = doc.objects.get(armature_id)
            if obj is not None and bone in armature_of(obj).index:
                return armature_id, bone
        oid = sel.active_object
        if oid in doc.objects and doc.objects[oid].kind == "armature":
            return oid, None
        return None

    def refresh(self) -> bool:
        """Show the active bone / armature; False (and hidden) when there is none."""
        got = self.active()
        self.setVisible(got is not None)
        if got is None:
            return False
        armature_id, bone_name = got
        doc = self.document
        armature = armature_of(doc.objects[armature_id])
        self.display_combo.setEnabled(True)
        _set_combo(self.display_combo, armature.display)
        self.show_rest.blockSignals(True)
        self.show_rest.setChecked(armature.show_rest)
        self.show_rest.blockSignals(False)
        self.bone_box.setVisible(bone_name is not None)
        self.ik_box.setVisible(bone_name is not None)
        if bone_name is None:
            return True
        bone = armature.bone(bone_name)
        if not self.name_edit.hasFocus():
            self.name_edit.setText(bone.name)
        self.parent_combo.blockSignals(True)
        self.parent_combo.clear()
        self.parent_combo.addItem("(none)", None)
        descendants = self._descendants(armature, bone_name)
        for name in armature.names:
            if name not in descendants:
                self.parent_combo.addItem(name, name)
        self.parent_combo.setCurrentIndex(max(0, self.parent_combo.findData(bone.parent)))
        self.parent_combo.blockSignals(False)
        _set_combo(self.rotation_mode, bone.rotation_mode)
        for prop, spins in (("location", self.location_spins), ("scale", self.scale_spins),
                            ("rotation_euler", self.euler_spins)):
            rest, scale = bone.value(prop), display_scale(prop)
            for c, spin in enumerate(spins):
                value, anim = self._channel(armature_id, bone_name, prop, c, rest[c])
                self._aim(spin, armature_id, bone_name, prop, c)
                spin.show_value(value * scale, anim)
        owner = f"{armature_id}/bones[{bone_name}]"
        tracked = any(t.target == f"{owner}/rotation_quaternion" for t in doc.rotation_tracks.values())
        q = quaternion_at(doc, owner, doc.time_s)
        for c, spin in enumerate(self.quat_spins):
            if tracked:   # the rotation track drives all four: edit its keys in the Rotation Inspector
                spin.set_target(None, None, label=f"{bone_name} · Quaternion {'WXYZ'[c]} (rotation track: edit "
                                                  "its keys in the Rotation Inspector)")
                spin.show_value(float(q[c]), "driven")
            else:
                value, anim = self._channel(armature_id, bone_name, "rotation_quaternion", c, float(q[c]))
                self._aim(spin, armature_id, bone_name, "rotation_quaternion", c)
                spin.show_value(value, anim)
        is_quat = bone.rotation_mode == "quaternion"
        self._form.setRowVisible(self.euler_row, not is_quat)
        self._form.setRowVisible(self.quat_row, is_quat)
        self.length_spin.show_value(bone.length)
        self._show_ik(armature_id, bone_name, bone)
        return True

    @staticmethod
    def _descendants(armature, name: str) -> set[str]:
        out = {name}
        grew = True
        while grew:
            grew = False
            for b in armature.bones:
                if b.parent in out and b.name not in out:
                    out.add(b.name)
                    grew = True
        return out

    def _channel(self, armature_id: str, bone: str, prop: str, component: int, rest: float) -> tuple[float, str]:
        """(value shown, field state): pending, else the curve's at the playhead, else ``rest``."""
        target = format_target(armature_id, prop, component, bone)
        state = field_state(self.editor_context, target)
        return (shown_value(self.editor_context, target) if state else rest), state

    def _aim(self, spin, armature_id: str, bone: str, prop: str, component: int) -> None:
        target = format_target(armature_id, prop, component, bone)
        spin.set_target(self.editor_context, target, scale=display_scale(prop),
                        label=property_title(self.document, target))

    def _show_ik(self, armature_id: str, bone_name: str, bone) -> None:
        ik = bone.ik
        self.ik_box.blockSignals(True)
        self.ik_box.setChecked(ik is not None)
        self.ik_box.blockSignals(False)
        candidates = [(o, obj.name) for o, obj in self.document.objects.items() if o != armature_id]
        for box, current, blank in ((self.ik_target, ik.target if ik else None, "(choose)"),
                                    (self.ik_pole, ik.pole_target if ik else None, "(none)")):
            box.blockSignals(True)
            box.clear()
            box.addItem(blank, None)
            for oid, name in candidates:
                box.addItem(name, oid)
            box.setCurrentIndex(max(0, box.findData(current)))
            box.blockSignals(False)
        self.ik_chain.blockSignals(True)
        self.ik_chain.setValue(ik.chain_length if ik else 2)
        self.ik_chain.blockSignals(False)
        _set_combo(self.ik_solver, ik.solver if ik else "two_bone")
        value, anim = self._channel(armature_id, bone_name, "ik_influence", 0, bone.value("ik_influence")[0])
        self._aim(self.influence_spin, armature_id, bone_name, "ik_influence", 0)
        self.influence_spin.show_value(value, anim)

    # ------------------------------------------------------------------ editing
    def _on_name_edited(self) -> None:
        got = self.active()
        if got is None or got[1] is None:
            return
        if bc.rename_bone(self.editor_context, got[0], got[1], self.name_edit.text()) is None:
            self.name_edit.setText(got[1])

    def _on_parent_chosen(self, _index: int) -> None:
        got = self.active()
        if got is not None and got[1] is not None:
            bc.set_bone_parent(self.editor_context, got[0], got[1], self.parent_combo.currentData())

    def _on_mode_chosen(self, _index: int) -> None:
        got = self.active()
        mode = self.rotation_mode.currentData()
        if got is not None and got[1] is not None and mode:  # the animation is converted, its keys kept
            convert_rotation(self.editor_context, f"{got[0]}/bones[{got[1]}]", mode)

    def _on_component_edited(self, prop: str, component: int, shown: float, spin) -> None:
        got = self.active()
        if got is None or got[1] is None:
            return
        edit_property(self.editor_context, f"{got[0]}/bones[{got[1]}]", prop, {component: shown / display_scale(prop)},
                      merge_id=spin.merge_id)

    def _on_length_edited(self, value: float) -> None:
        got = self.active()
        if got is not None and got[1] is not None:
            bc.set_bone_fields(self.editor_context, got[0], got[1], f"Length of {got[1]}", self.length_spin.merge_id,
                               length=float(value))

    def _on_ik_toggled(self, on: bool) -> None:
        got = self.active()
        if got is None or got[1] is None:
            return
        if not on:
            bc.set_bone_fields(self.editor_context, got[0], got[1], f"Remove IK of {got[1]}", ik=None)
            return
        target = next((o for o in self.document.objects if o != got[0]), None)
        if target is None:  # nothing to reach for: say so by unchecking again
            self.ik_box.blockSignals(True)
            self.ik_box.setChecked(False)
            self.ik_box.blockSignals(False)
            return
        bc.set_bone_fields(self.editor_context, got[0], got[1], f"Add IK to {got[1]}", ik=IKSettings(target=target))

    def _on_ik_edited(self) -> None:
        got = self.active()
        if got is None or got[1] is None:
            return
        bone = armature_of(self.document.objects[got[0]]).bone(got[1])
        if bone.ik is None or self.ik_target.currentData() is None:
            return
        ik = replace(bone.ik, target=self.ik_target.currentData(), pole_target=self.ik_pole.currentData(),
                     chain_length=int(self.ik_chain.value()), solver=self.ik_solver.currentData())
        bc.set_bone_fields(self.editor_context, got[0], got[1], f"IK of {got[1]}", ik=ik)

    def _on_display_chosen(self, _index: int) -> None:
        got = self.active()
        if got is not None:
            bc.set_armature_settings(self.editor_context, got[0], display=self.display_combo.currentData())

    def _on_show_rest_toggled(self, on: bool) -> None:
        got = self.active()
        if got is not None:
            bc.set_armature_settings(self.editor_context, got[0], show_rest=on)


__all__ = ["BonePanel"]
