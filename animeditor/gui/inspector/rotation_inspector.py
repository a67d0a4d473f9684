"""The rotation inspector: the active object's orientation at the current time, three ways at once.

The gimbal (``gui/inspector/gimbal_view.py``) sits on top, then three pages (``gui/inspector/rotation_pages.py``) that
all edit the same orientation: Euler angles in a chosen display order, the 3×3 matrix, the
quaternion. An edit in one updates the others at once. Every edit is one undo step (typing into a
field or turning a dial merges into one step per editing session; a ring drag previews in the
inspector without touching the undo stack and pushes one step when it ends, Escape cancels it).
Edits are written in the object's own rotation mode, an Euler object's only in the channels that
change, following auto-key (``gui.object_commands.edit_property``: with it on those channels are
keyed at the playhead; off, animated ones are pending, shown until the frame changes). A
quaternion-mode owner with a keyed rotation track follows it the same way: auto-key on keys the
track (one undo step); off, the orientation is pending in ``<owner>/rotation_quaternion[0..3]``
(shown by the inspector, its w x y z fields orange, and the viewport). ``I`` (over the inspector)
keys the rotation shown at the playhead, a pending one included; over an angle field, that channel.

What is written, and what stays in the inspector:
- Euler: angles typed in the object's own order are written as typed; in another display order the
  rotation they make is written (converted to the object's mode, nearest its current angles).
- Matrix: an edited matrix that is not a rotation (‖RᵀR − I‖ > 1e-9 or det ≤ 0) is kept in the
  inspector with its determinant and error and written only when orthonormalised (nearest rotation).
- Quaternion: a quaternion-mode object without a rotation track stores the four numbers as typed
  (evaluation uses q/|q|; Normalise writes q/|q|); otherwise the rotation of q/|q| is written and the
  typed numbers stay in the inspector while they still describe the object's rotation.
- Rotation mode: choosing another mode converts the object's animation (``core.rotation.conversion``)
  as one undo step and reports the largest orientation error (``status_message`` and a label).
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QCheckBox, QHBoxLayout, QLabel, QPushButton, QTabWidget, QVBoxLayout, QWidget

from animeditor.core.rotation import quaternion as quat
from animeditor.core.document import Document
from animeditor.core.rotation.euler import quat_from_euler, quat_to_euler
from animeditor.core.rotation.gimbal import lock_closeness
from animeditor.gui.rotation_mode_command import convert_rotation, status_listeners
from animeditor.gui.rotation_mode_command import preferences as rotation_mode_preferences
from animeditor.core.rotation.edits import (
    insert_rotation_keys_patch, nearest_euler, rotation_track_of, set_orientation_patch,
    set_quaternion_patch,
)
from animeditor.core.rotation.matrix import orthonormality_error, orthonormalize
from animeditor.core.skeleton.edits import owner_exists, owner_value, split_owner
from animeditor.gui.context import ContextView, EditorContext
from animeditor.gui.commands import push_patch
from animeditor.gui.dock_presence import DockPresence
from animeditor.gui.document_links import DocumentLinks
from animeditor.gui.fields.pending import pending_of
from animeditor.gui.fields.state import field_state
from animeditor.gui.local_key import LocalKey
from animeditor.gui.object_commands import edit_property, property_title
from animeditor.gui.inspector.rotation_fields import order_combo, order_label, set_combo_data
from animeditor.gui.inspector.rotation_view_state import RotationViewState

ROTATION_TOLERANCE = 1e-9     # an edited matrix this close to orthonormal (det > 0) is a rotation
DEFAULT_DISPLAY_ORDER = "XYZ"
NO_OBJECT_HINT = "Select an object to inspect its rotation."
HINT = "Type angles, turn a dial, drag a ring, or edit the matrix or quaternion; I keys the rotation."


class RotationInspector(ContextView, QWidget):
    """Euler / matrix / quaternion views of the active object's orientation, with its gimbal."""

    status_message = Signal(str)
    gimbal_changed = Signal(str, str)   # (object id, display order) whose rig the viewport should draw; ("", "") none

    def __init__(self, context: EditorContext, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("rotation_inspector")
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.editor_context = context
        document = context.document
        selection = context.selection
        self.state = RotationViewState(DEFAULT_DISPLAY_ORDER)
        self.state.pending = lambda: pending_of(self.editor_context).values(self.document)
        self._order_owner: str | None = None   # the owner whose rotation mode the display order follows
        self._gimbal_shown: tuple[str, str] = ("", "")
        self._stale = True
        self._presence = DockPresence(self, self._on_presence_changed)
        # The content is built when the inspector is first in front of the user (or a part of it is
        # first asked for): its tab starts behind Properties, and it would only cost start-up time.
        self._built = False
        selection.changed.connect(self._on_selection_changed)
        pending_of(context).changed.connect(self.refresh)
        self._links = DocumentLinks(self)
        self._links.link(document, [("changed", self.refresh), ("time_changed", self._on_time_changed)])
        self.refresh()

    # ------------------------------------------------------------------ building
    def ensure_built(self) -> None:
        """Build the content (pages, gimbal, fields) now; it is built on first show otherwise.

        Its widgets (``euler_page``, ``matrix_page``, ``quat_page``, ``gimbal``, ``tabs``, ``mode``,
        ``key_button``, ``object_label``, ``status``) exist only after this."""
        if self._built:
            return
        self._built = True
        self._build()
        LocalKey(self, Qt.Key.Key_I, self.insert_rotation_keys).install()   # after the children exist
        # Widgets added to an already visible parent would only appear on the next event loop turn.
        for child in self.findChildren(QWidget, options=Qt.FindChildOption.FindDirectChildrenOnly):
            if not (child.isHidden() and child.testAttribute(Qt.WidgetAttribute.WA_WState_ExplicitShowHide)):
                child.show()

    def _build(self) -> None:
        # the content's modules load with it, on first show (see ensure_built)
        from animeditor.gui.inspector.gimbal_view import GimbalView
        from animeditor.gui.inspector.rotation_pages import DIM_STYLE, EulerPage, MatrixPage, QuaternionPage

        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        header = QHBoxLayout()
        self.object_label = QLabel()
        self.object_label.setStyleSheet("font-weight: bold;")
        header.addWidget(self.object_label, 1)
        self.key_button = QPushButton("Key (I)")
        self.key_button.setObjectName("key_rotation")
        self.key_button.setToolTip("Insert rotation keys at the playhead, in the object's rotation mode")
        self.key_button.clicked.connect(self.insert_rotation_keys)
        header.addWidget(self.key_button)
        layout.addLayout(header)
        mode_row = QHBoxLayout()
        mode_row.addWidget(QLabel("Rotation mode"))
        self.mode = order_combo(with_quaternion=True)
        self.mode.setObjectName("rotation_mode")
        self.mode.setToolTip("How the object stores its rotation. Choosing another converts its animation "
                             "(one undo step): its keys are kept, keys are added only where the orientation "
                             "would drift by more than 0.1°; the status bar says how many and the largest error.")
        self.mode.currentIndexChanged.connect(self._on_mode_chosen)
        mode_row.addWidget(self.mode, 1)
        self.bake = QCheckBox("Bake every frame")
        self.bake.setObjectName("rotation_mode_bake")
        self.bake.setToolTip("Converting the rotation mode keys every frame instead of keeping the keys")
        self.bake.setChecked(rotation_mode_preferences.bake_every_frame)
        self.bake.toggled.connect(lambda on: setattr(rotation_mode_preferences, "bake_every_frame", bool(on)))
        mode_row.addWidget(self.bake)
        layout.addLayout(mode_row)
        self.gimbal = GimbalView()
        self.gimbal.ring_drag_moved.connect(self._on_ring_drag_moved)
        self.gimbal.ring_drag_finished.connect(self._on_ring_drag_finished)
        self.gimbal.ring_drag_cancelled.connect(self._on_ring_drag_cancelled)
        layout.addWidget(self.gimbal, 3)
        self.tabs = QTabWidget()
        self.euler_page = EulerPage()
        self.matrix_page = MatrixPage()
        self.quat_page = QuaternionPage()
        self.tabs.addTab(self.euler_page, "Euler")
        self.tabs.addTab(self.matrix_page, "Matrix")
        self.tabs.addTab(self.quat_page, "Quaternion")
        layout.addWidget(self.tabs, 4)
        self.status = QLabel()
        self.status.setObjectName("inspector_status")
        self.status.setWordWrap(True)
        self.status.setStyleSheet(DIM_STYLE)
        layout.addWidget(self.status)
        self.euler_page.order_chosen.connect(self._on_display_order_chosen)
        self.euler_page.angle_edited.connect(self._on_angle_edited)
        self.matrix_page.cell_edited.connect(self._on_cell_edited)
        self.matrix_page.orthonormalise_clicked.connect(self._on_orthonormalise)
        self.matrix_page.revert_clicked.connect(self._on_matrix_revert)
        self.quat_page.component_edited.connect(self._on_quat_edited)
        self.quat_page.normalise_clicked.connect(self._on_normalise)
        self.quat_page.vector_edited.connect(self.refresh)

    # ------------------------------------------------------------------ document and selection
    def set_document(self, document: Document) -> None:
        self.editor_context.set_document(document)  # a no-op when the window already swapped it
        self._links.link(document, [("changed", self.refresh), ("time_changed", self._on_time_changed)])
        self._forget_typed()
        self.refresh()

    def _on_selection_changed(self) -> None:
        self._forget_typed()
        self.refresh()

    def _on_time_changed(self, _time_s: float) -> None:
        self.state.pending_matrix = None
        self.refresh()

    def _forget_typed(self) -> None:
        self.state.forget()

    @property
    def display_order(self) -> str:
        """The Euler page's order (view state; the object's own mode is separate)."""
        return self.state.display_order

    def showEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().showEvent(event)
        self._presence.widget_shown()

    def hideEvent(self, event) -> None:  # noqa: N802 - Qt override
        super().hideEvent(event)
        self._presence.widget_hidden()

    def _on_presence_changed(self) -> None:
        self._announce_gimbal()
        if self._stale and self._presence.shown:
            self.refresh()

    def _announce_gimbal(self) -> None:
        """Tell the viewport which rig to draw: the active object's in the display order, while shown."""
        oid = self.active_object()
        if oid is not None and oid not in self.document.objects:
            oid = None  # a bone: the viewport's rig is drawn for objects only
        wanted = (oid, self.display_order) if oid is not None and self._presence.shown else ("", "")
        if wanted != self._gimbal_shown:
            self._gimbal_shown = wanted
            self.gimbal_changed.emit(*wanted)

    def active_object(self) -> str | None:
        """The active bone (as its owner path ``"<armature>/bones[<bone>]"``), else the active object."""
        oid = self.selection.active_owner
        return oid if oid is not None and owner_exists(self.document, oid) else None

    # ------------------------------------------------------------------ what is shown
    def shown_angles(self) -> np.ndarray | None:
        """The Euler angles (3,) radians in the display order as shown (the preview during a drag)."""
        oid = self.active_object()
        return None if oid is None else self.state.angles(self.document, oid)

    def shown_quaternion(self) -> np.ndarray | None:
        """The orientation as shown (4,) unit: the object's, or the previewed one during a drag."""
        oid = self.active_object()
        return None if oid is None else self.state.orientation(self.document, oid)

    def refresh(self) -> None:
        """Show the active object's orientation now (skipped while hidden: done when shown again)."""
        self._announce_gimbal()
        if not self._presence.shown:
            self._stale = True
            return
        from animeditor.gui.inspector.rotation_pages import lock_text
        from animeditor.render.gimbal_rig import gimbal_rig

        self._stale = False
        self.ensure_built()
        oid = self.active_object()
        for w in (self.tabs, self.mode, self.key_button):
            w.setEnabled(oid is not None)
        if oid is None:
            self.object_label.setText("No object selected")
            self.gimbal.set_rig(None)
            self.status.setText(NO_OBJECT_HINT)
            return
        if self.status.text() in ("", NO_OBJECT_HINT):
            self.status.setText(HINT)
        doc = self.document
        obj = owner_value(doc, oid)
        owner_name = obj.name if oid in doc.objects else f"{doc.objects[split_owner(oid)[0]].name} ▸ {obj.name}"
        self.object_label.setText(f"{owner_name}  ·  frame {doc.frame:g}")
        set_combo_data(self.mode, obj.rotation_mode)
        if oid != self._order_owner:   # a new object: show its own Euler order (xyz is not XYZ)
            self._order_owner = oid
            if obj.rotation_mode != "quaternion" and self.state.preview is None:
                self.state.display_order = obj.rotation_mode
                self.state.shown = None
        angles = self.shown_angles()
        q = self.shown_quaternion()
        self.state.remember(oid, angles, q)
        order = self.display_order
        closeness = float(lock_closeness(angles, order))
        text, locked = lock_text(angles, order)
        self.euler_page.show_angles(order, np.degrees(angles), closeness, text, locked)
        self._aim_angle_fields(oid, obj, order)
        rig = gimbal_rig(angles, order)
        self.gimbal.set_rig(rig, quat.to_matrix(q), f"{order_label(order)} · outer → inner: "
                            + " → ".join(r.axis_name for r in rig.rings))
        matrix, pending = self.state.matrix(q)
        self.matrix_page.show_matrix(matrix, float(np.linalg.det(matrix)), float(orthonormality_error(matrix)),
                                     pending)
        stored_raw = obj.rotation_mode == "quaternion" and rotation_track_of(doc, oid) is None
        shown_q = self.state.quaternion(doc, oid, q, stored_raw)
        axis, angle = quat.to_axis_angle(shown_q)
        rotated = quat.rotate_vectors_sandwich(quat.normalize(shown_q), np.array(self.quat_page.test_vector()))
        self.quat_page.show_quaternion(shown_q, float(quat.norm(shown_q)), axis, float(angle), rotated, stored_raw,
                                       self._quaternion_states(oid, obj))

    def _quaternion_states(self, oid: str, obj) -> list[str]:
        """The w, x, y, z fields' colours for a quaternion-mode owner: ``"changed"`` where pending,
        else its rotation track's state at the playhead (keyed, animated, locked), else its
        ``rotation_quaternion[k]`` curves'."""
        from animeditor.core.curves.edits import TIME_EPSILON_S
        from animeditor.core.target import format_target

        if obj.rotation_mode != "quaternion":
            return [""] * 4
        doc = self.document
        object_id, bone = split_owner(oid)
        pending = pending_of(self.editor_context).values(doc)
        found = rotation_track_of(doc, oid)
        track = found[1] if found is not None and len(found[1]) else None
        out = []
        for k in range(4):
            target = format_target(object_id, "rotation_quaternion", k, bone)
            if target in pending:
                out.append("changed")
            elif track is not None:
                near = float(np.min(np.abs(track.times - doc.time_s))) <= TIME_EPSILON_S
                out.append("locked" if track.lock else "keyed" if near else "animated")
            else:
                out.append(field_state(self.editor_context, target))
        return out

    def _aim_angle_fields(self, oid: str, obj, order: str) -> None:
        """Angle fields in the owner's own order edit its channels (I over one keys it, coloured by
        its state); in another display order they edit the rotation as a whole."""
        from animeditor.core.target import format_target
        from animeditor.gui.keys.units import DEG_PER_RAD

        object_id, bone = split_owner(oid)
        for k, field in enumerate(self.euler_page.angle_fields):
            if order == obj.rotation_mode:
                target = format_target(object_id, "rotation_euler", k, bone)
                field.set_target(self.editor_context, target, scale=DEG_PER_RAD,
                                 label=property_title(self.document, target))
                field.show_value(field.value(), field_state(self.editor_context, target))
            else:
                field.set_target(None, None, label=f"{order[k]} angle of {order_label(order)} (display only: "
                                                   "written in the object's own mode)")
                field.show_value(field.value(), "")

    # ------------------------------------------------------------------ writing
    def _push(self, patch, text: str, merge_id: int = -1) -> None:
        push_patch(self.undo_stack, self.document, patch, text, merge_id)

    def _write_angles(self, angles: np.ndarray, merge_id: int, text: str) -> None:
        """Angles (3,) radians in the display order become the object's rotation at the playhead."""
        oid = self.active_object()
        order = self.display_order
        q = quat_from_euler(angles, order)
        self.state.remember(oid, angles, q)
        own = order == owner_value(self.document, oid).rotation_mode
        self._write_orientation(q, merge_id, text, np.asarray(angles, dtype=np.float64) if own else None)

    def _write_orientation(self, q, merge_id: int, text: str, wanted: np.ndarray | None = None) -> None:
        """Make the owner's orientation at the playhead q (4,): a quaternion-mode owner's rotation is
        written whole (:meth:`_write_quaternion`); an Euler one's only in the channels that change
        (``wanted``: the angles in its own order, else the triple nearest its current one), through
        ``edit_property``: keyed with auto-key on, pending (shown until the frame changes) with it
        off where animated."""
        oid = self.active_object()
        doc = self.document
        obj = owner_value(doc, oid)
        mode = obj.rotation_mode
        if mode == "quaternion":
            self._write_quaternion(q, merge_id, text)
            return
        current = self.state.euler_now(doc, oid)
        if wanted is None:
            if float(quat.angle_between(quat_from_euler(current, mode), q)) < 1e-12:
                wanted = current
            else:
                wanted = nearest_euler(quat_to_euler(q, mode), current, mode)
        changed = {c: float(wanted[c]) for c in range(3) if abs(float(wanted[c]) - float(current[c])) > 1e-12}
        if changed:
            edit_property(self.editor_context, oid, "rotation_euler", changed, merge_id=merge_id,
                          text=None if len(changed) == 1 else f"{text} of {obj.name}")
        self.refresh()

    def _write_quaternion(self, q, merge_id: int, text: str) -> None:
        """Make a quaternion-mode owner's rotation at the playhead q (4,), following auto-key as a
        field edit does:

        - a rotation track with keys: auto-key on keys the track at the playhead (one undo step);
          off, q/|q| is pending in ``<owner>/rotation_quaternion[0..3]`` (shown by the inspector and
          the viewport until the frame changes; ``I`` keys it), nothing is keyed;
        - ``rotation_quaternion[k]`` curves with keys: per component through ``edit_property``;
        - not animated: the rest rotation takes q as given (any norm; evaluation uses q/|q|), and
          with auto-key on (unless only animated channels are keyed) a rotation track is made with
          one key at the playhead, in the same undo step.
        """
        from animeditor.core.rotation.track import ROTATION_INTERP_CODE, RotationTrack
        from animeditor.core.target import format_target

        ctx = self.editor_context
        oid = self.active_object()
        doc, t = self.document, self.document.time_s
        obj = owner_value(doc, oid)
        object_id, bone = split_owner(oid)
        targets = [format_target(object_id, "rotation_quaternion", k, bone) for k in range(4)]
        q = np.asarray(q, dtype=np.float64).reshape(4)
        current = self.state.stored_quaternion(doc, oid)
        if float(np.dot(q, current)) < 0.0:
            q = -q   # the same rotation, on the stored side: the four numbers do not jump sign
        found = rotation_track_of(doc, oid)
        label = f"{text} of {obj.name}"
        if found is not None and len(found[1]):
            if found[1].lock:   # neither keyed nor pending; the window says why
                self._tell_locked(found[0])
            elif ctx.auto_key:
                self._push(set_orientation_patch(doc, oid, q, t), label, merge_id)
            else:
                pending = pending_of(ctx)
                values = pending.values(doc)
                values.update(zip(targets, (float(c) for c in quat.normalize(q))))
                pending.restamp(doc, values)
                self.status.setText("Not keyed (auto-key is off): shown until the frame changes; I keys it.")
            self.refresh()
            return
        animated = [k for k, target in enumerate(targets)
                    if (c := doc.curve_for(target)) is not None and len(c[1])]
        if animated:
            if float(np.max(np.abs(q - current))) > 1e-12:   # the four components together: one rotation
                edit_property(ctx, oid, "rotation_quaternion", {k: float(q[k]) for k in range(4)},
                              merge_id=merge_id, text=label)
            self.refresh()
            return
        patch = dict(set_quaternion_patch(doc, oid, q, t))
        if ctx.auto_key and not ctx.auto_key_only_animated:
            unit = tuple(float(c) for c in quat.normalize(q))
            if found is not None:
                track = RotationTrack.from_arrays(found[1].target, ["k0"], [t], [unit],
                                                  [ROTATION_INTERP_CODE["slerp"]], **found[1].settings())
                patch[("rotation_tracks", found[0])] = track
            else:
                tid = doc.new_id("rotation_tracks", f"{oid}_rotation")   # as Insert Key names it
                patch[("rotation_tracks", tid)] = RotationTrack.from_arrays(
                    format_target(object_id, "rotation_quaternion", None, bone), ["k0"], [t], [unit],
                    [ROTATION_INTERP_CODE["slerp"]])
        self._push(patch, label, merge_id)
        self.refresh()

    def _tell_locked(self, track_id: str) -> None:
        """Say that the owner's rotation track is locked, as ``push_patch`` says it of a locked channel."""
        from animeditor.gui.commands import locked_channel_listeners, locked_message

        message = locked_message(self.document, [("rotation_tracks", track_id)])
        self.status.setText(message)
        for listener in list(locked_channel_listeners):
            try:
                listener(message)
            except RuntimeError:  # its window was closed
                locked_channel_listeners.remove(listener)

    def _on_angle_edited(self, k: int, degrees: float, merge_id: int) -> None:
        if self.active_object() is None:
            return
        angles = self.shown_angles()
        angles[k] = math.radians(degrees)
        self._write_angles(angles, merge_id, f"Set {self.display_order[k]} angle")

    def _on_display_order_chosen(self, order: str) -> None:
        if order and order != self.display_order:
            self.state.display_order = order
            self.state.shown = None
            self.refresh()

    def _on_cell_edited(self, i: int, j: int, value: float, merge_id: int) -> None:
        oid = self.active_object()
        if oid is None:
            return
        q_now = self.state.orientation_now(self.document, oid)
        base = self.state.pending_matrix[0] if self.state.pending_matrix is not None else quat.to_matrix(q_now)
        matrix = np.array(base)
        matrix[i, j] = value
        if float(orthonormality_error(matrix)) <= ROTATION_TOLERANCE and np.linalg.det(matrix) > 0:
            self.state.pending_matrix = None
            self._write_orientation(quat.from_matrix(matrix), merge_id, "Set rotation matrix")
            return
        else:
            self.state.pending_matrix = (matrix, q_now)
        self.refresh()

    def _on_orthonormalise(self) -> None:
        oid = self.active_object()
        if oid is None:
            return
        q_now = self.state.orientation_now(self.document, oid)
        matrix = self.state.pending_matrix[0] if self.state.pending_matrix is not None else quat.to_matrix(q_now)
        if abs(np.linalg.det(matrix)) < 1e-12:
            self.status.setText("This matrix is singular: it has no nearest rotation. Revert, or edit it further.")
            return
        nearest = orthonormalize(matrix)
        self.state.pending_matrix = None
        self._write_orientation(quat.from_matrix(nearest), -1, "Orthonormalise rotation")

    def _on_matrix_revert(self) -> None:
        self.state.pending_matrix = None
        self.refresh()

    def _on_quat_edited(self, k: int, value: float, merge_id: int) -> None:
        oid = self.active_object()
        if oid is None:
            return
        doc = self.document
        obj = owner_value(doc, oid)
        q = np.array([field.value() for field in self.quat_page.fields])
        q[k] = value
        if float(quat.norm(q)) < 1e-12:
            self.status.setText("q = 0 is not a rotation; nothing was changed.")
            return
        if obj.rotation_mode == "quaternion":   # written as typed where stored raw (no track)
            if rotation_track_of(doc, oid) is not None:
                self.state.pending_quat = q
            self._write_quaternion(q, merge_id, "Set quaternion")
            return
        self.state.pending_quat = q
        self._write_orientation(quat.normalize(q), merge_id, "Set quaternion")

    def _on_normalise(self) -> None:
        oid = self.active_object()
        if oid is None:
            return
        doc = self.document
        q = np.array([f.value() for f in self.quat_page.fields])
        if float(quat.norm(q)) < 1e-12:
            return
        if owner_value(doc, oid).rotation_mode == "quaternion" and rotation_track_of(doc, oid) is None:
            self._write_quaternion(quat.normalize(q), -1, "Normalise quaternion")
        self.state.pending_quat = None  # elsewhere the object already stores this rotation as a unit value
        self.refresh()

    def _on_mode_chosen(self, _index: int) -> None:
        oid = self.active_object()
        mode = self.mode.currentData()
        if oid is None or not mode or mode == owner_value(self.document, oid).rotation_mode:
            return
        old = owner_value(self.document, oid).rotation_mode
        messages: list[str] = []
        status_listeners.append(messages.append)
        try:
            report = convert_rotation(self.editor_context, oid, mode, bake=self.bake.isChecked())
        finally:
            status_listeners.remove(messages.append)
        if report is not None and mode != "quaternion" and self.display_order == old:
            self.state.display_order = mode
        if messages:
            self.status.setText(messages[-1])
            self.status_message.emit(messages[-1])
        self.state.shown = None
        self.refresh()

    def insert_rotation_keys(self) -> None:
        """Key the active object's rotation at the playhead, in its rotation mode (one undo step),
        with the rotation shown: a pending (unkeyed) edit is what gets keyed."""
        from animeditor.core.rotation.edits import set_euler_patch

        oid = self.active_object()
        if oid is None:
            self.status_message.emit("Nothing keyed: select an object first")
            return
        doc, t = self.document, self.document.time_s
        obj = owner_value(doc, oid)
        pending = pending_of(self.editor_context)
        before = pending.values(doc)
        mine = f"{oid}/rotation_"
        patch = dict(insert_rotation_keys_patch(doc, oid, t))
        shown_q = self.state.pending_quaternion(doc, oid) if obj.rotation_mode == "quaternion" else None
        if shown_q is not None and float(quat.norm(shown_q)) > 1e-12:
            patch.update(set_quaternion_patch(doc, oid, quat.normalize(shown_q), t))
        elif obj.rotation_mode != "quaternion" and any(k.startswith(mine + "euler[") for k in before):
            patch.update(set_euler_patch(doc, oid, self.state.euler_now(doc, oid), t))
        revision = doc.revision
        self._push(patch, f"Key rotation of {obj.name}")
        if doc.revision != revision and before:   # the other owners' pending values stay shown
            pending.restamp(doc, {k: v for k, v in before.items() if not k.startswith(mine)})
        message = (f"Keyed the rotation of {obj.name} ({order_label(obj.rotation_mode)}) "
                   f"at frame {self.document.frame:g}")
        self.status.setText(message)
        self.status_message.emit(message)

    # ------------------------------------------------------------------ ring drags
    def _on_ring_drag_moved(self, angle_index: int, delta_rad: float) -> None:
        if self.active_object() is None:
            return
        if self.state.preview is None or self.state.preview[0] != angle_index:
            self.state.preview = (angle_index, self.shown_angles())
            self.state.drag_start = self.state.preview[1].copy()
        angles = self.state.drag_start.copy()
        angles[angle_index] += delta_rad
        self.state.preview = (angle_index, angles)
        self.refresh()

    def _on_ring_drag_finished(self, angle_index: int, delta_rad: float) -> None:
        start = self.state.drag_start.copy() if self.state.preview is not None else self.shown_angles()
        self.state.preview = None
        if self.active_object() is None or delta_rad == 0.0:
            self.refresh()
            return
        start[angle_index] += delta_rad
        self._write_angles(start, -1, f"Turn {self.display_order[angle_index]} ring")

    def _on_ring_drag_cancelled(self) -> None:
        self.state.preview = None
        self.refresh()


__all__ = ["RotationInspector"]
