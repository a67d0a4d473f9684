"""What the rotation inspector shows that the document does not hold (ephemeral view state).

- the display order of the Euler page, and the angles last shown in it: in an order that is not the
  object's own, the same rotation has several triples, and the one on screen stays while it still
  describes the object's rotation (else the nearest equivalent to it is shown), so nothing jumps by
  a turn or flips at the lock;
- an edited matrix that is not a rotation, and typed quaternion numbers (any norm), kept while they
  still describe the object's rotation;
- the angles previewed during a ring drag;
- pending values (auto-key off: an animated angle, or an animated quaternion-mode owner's
  orientation as its four ``rotation_quaternion[k]`` components, edited but not keyed,
  ``gui.fields.pending``), read through ``pending``: shown until the frame changes, as the
  properties panel and the viewport show them.
"""

from __future__ import annotations

import numpy as np

from animeditor.core.rotation import quaternion as quat
from animeditor.core.document import Document
from animeditor.core.rotation.euler import quat_from_euler, quat_to_euler
from animeditor.core.rotation.edits import euler_angles_at, nearest_euler, orientation_at, quaternion_at
from animeditor.core.skeleton.edits import owner_value, split_owner
from animeditor.core.target import format_target

SAME_ROTATION_RAD = 1e-9      # typed values still describe the object's rotation within this


class RotationViewState:
    """The inspector's view state for the active object (see the module docstring)."""

    def __init__(self, display_order: str) -> None:
        self.display_order = display_order
        self.shown: tuple[str, str, np.ndarray, np.ndarray] | None = None   # (object, order, angles, q)
        self.pending_matrix: tuple[np.ndarray, np.ndarray] | None = None    # (matrix, orientation then)
        self.pending_quat: np.ndarray | None = None
        self.preview: tuple[int, np.ndarray] | None = None                  # (angle index, angles)
        self.drag_start = np.zeros(3)
        self.pending = lambda: {}   # () -> {target: value} not keyed (the inspector sets it)

    def forget(self) -> None:
        """Drop everything typed (another object, another document)."""
        self.shown = self.pending_matrix = self.pending_quat = self.preview = None

    def angles(self, doc: Document, oid: str) -> np.ndarray:
        """Euler angles (3,) radians in the display order, as to be shown."""
        if self.preview is not None:
            return self.preview[1].copy()
        order = self.display_order
        if order == owner_value(doc, oid).rotation_mode:
            return self.euler_now(doc, oid)
        q = self.orientation_now(doc, oid)
        shown = self.shown
        if shown is not None and shown[0] == oid and shown[1] == order:
            if float(quat.angle_between(shown[3], q)) < SAME_ROTATION_RAD:
                return shown[2].copy()
            return nearest_euler(quat_to_euler(q, order), shown[2], order)
        return quat_to_euler(q, order)

    def orientation(self, doc: Document, oid: str) -> np.ndarray:
        """The orientation (4,) unit as shown: the object's, or the previewed one during a drag."""
        if self.preview is not None:
            return quat_from_euler(self.preview[1], self.display_order)
        return self.orientation_now(doc, oid)

    def _pending_angles(self, doc: Document, oid: str) -> dict[int, float]:
        values = self.pending()
        if not values:
            return {}
        prefix = f"{oid}/rotation_euler["
        return {int(k[len(prefix):-1]): v for k, v in values.items() if k.startswith(prefix) and k.endswith("]")}

    def pending_quaternion(self, doc: Document, oid: str) -> np.ndarray | None:
        """The owner's quaternion (4,) as stored with its pending (unkeyed) components over it, or
        None when none is pending."""
        values = self.pending()
        if not values:
            return None
        object_id, bone = split_owner(oid)
        got = {k: values[t] for k in range(4)
               if (t := format_target(object_id, "rotation_quaternion", k, bone)) in values}
        if not got:
            return None
        q = np.array(quaternion_at(doc, oid, doc.time_s), dtype=np.float64)
        for k, v in got.items():
            q[k] = v
        return q

    def stored_quaternion(self, doc: Document, oid: str) -> np.ndarray:
        """The quaternion (4,) as stored now, pending (unkeyed) components included (any norm)."""
        pending = self.pending_quaternion(doc, oid)
        return pending if pending is not None else quaternion_at(doc, oid, doc.time_s)

    def euler_now(self, doc: Document, oid: str) -> np.ndarray:
        """The owner's Euler angles (3,) in its own mode now, pending (unkeyed) values included."""
        angles = euler_angles_at(doc, oid, doc.time_s)
        for c, v in self._pending_angles(doc, oid).items():
            if 0 <= c < 3:
                angles[c] = v
        return angles

    def orientation_now(self, doc: Document, oid: str) -> np.ndarray:
        """The owner's orientation (4,) now, pending (unkeyed) Euler or quaternion values included."""
        mode = owner_value(doc, oid).rotation_mode
        if mode != "quaternion" and self._pending_angles(doc, oid):
            return quat_from_euler(self.euler_now(doc, oid), mode)
        if mode == "quaternion":
            pending = self.pending_quaternion(doc, oid)
            if pending is not None and float(quat.norm(pending)) > 1e-12:
                return quat.normalize(pending)
        return orientation_at(doc, oid, doc.time_s)

    def remember(self, oid: str, angles, q) -> None:
        self.shown = (oid, self.display_order, np.array(angles, dtype=np.float64), np.array(q, dtype=np.float64))

    def matrix(self, q) -> tuple[np.ndarray, bool]:
        """(matrix to show (3, 3), whether it is a kept edit rather than q's rotation matrix)."""
        pending = self.pending_matrix
        if pending is not None and float(quat.angle_between(pending[1], q)) > SAME_ROTATION_RAD:
            pending = self.pending_matrix = None
        return (pending[0], True) if pending is not None else (quat.to_matrix(q), False)

    def quaternion(self, doc: Document, oid: str, q, stored_raw: bool) -> np.ndarray:
        """The four numbers to show for orientation q: as stored (quaternion objects without a
        track keep any norm), as typed while they still describe q, else q with w >= 0."""
        if self.preview is not None:
            return quat.canonical(q)
        if stored_raw:
            return self.stored_quaternion(doc, oid)
        typed = self.pending_quat
        if typed is not None and float(quat.norm(typed)) > 0 and \
                float(quat.angle_between(quat.normalize(typed), q)) < SAME_ROTATION_RAD:
            return typed
        self.pending_quat = None
        if owner_value(doc, oid).rotation_mode == "quaternion":
            return quat.normalize(self.stored_quaternion(doc, oid))
        return quat.canonical(q)


__all__ = ["RotationViewState", "SAME_ROTATION_RAD"]
