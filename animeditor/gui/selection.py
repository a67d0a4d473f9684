"""Selection: ephemeral state shared by the views (neither saved nor undoable).

Objects are selected by id (one of them active); bones by ``(armature_id, bone_name)`` pairs (one of
them active; selecting bones makes their armature the active object, as Blender's pose mode does,
and selecting objects clears the bones); keys by ``(curve_id, key_id)`` pairs, which survive
re-sorting and undo because they are ids, not indices. Views listen to ``changed``.
"""

from __future__ import annotations

from typing import Iterable

from PySide6.QtCore import QObject, Signal


class Selection(QObject):
    """Selected objects (with an active one) and selected keys."""

    changed = Signal()
    objects_changed = Signal()
    bones_changed = Signal()
    keys_changed = Signal()

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._objects: list[str] = []
        self._bones: list[tuple[str, str]] = []
        self._keys: set[tuple[str, str]] = set()

    # objects
    @property
    def objects(self) -> tuple[str, ...]:
        return tuple(self._objects)

    @property
    def active_object(self) -> str | None:
        return self._objects[-1] if self._objects else None

    def select_objects(self, ids: Iterable[str], *, extend: bool = False) -> None:
        ids = list(ids)
        new = [o for o in self._objects if o not in ids] + ids if extend else ids
        bones_cleared = bool(self._bones)
        self._bones = []
        if new != self._objects:
            self._objects = new
            if bones_cleared:
                self.bones_changed.emit()
            self.objects_changed.emit()
            self.changed.emit()
        elif bones_cleared:
            self.bones_changed.emit()
            self.changed.emit()

    # bones
    @property
    def bones(self) -> tuple[tuple[str, str], ...]:
        """Selected bones as ``(armature_id, bone_name)``, the active one last."""
        return tuple(self._bones)

    @property
    def active_bone(self) -> tuple[str, str] | None:
        return self._bones[-1] if self._bones else None

    @property
    def active_owner(self) -> str | None:
        """What the active channels belong to: the active bone (``"rig/bones[arm]"``), else the
        active object's id."""
        if self._bones:
            armature_id, bone = self._bones[-1]
            return f"{armature_id}/bones[{bone}]"
        return self.active_object

    def select_bones(self, pairs: Iterable[tuple[str, str]], *, extend: bool = False) -> None:
        """Select bones (the last one active); their armatures become the selected objects, the
        active bone's armature the active object."""
        pairs = [tuple(p) for p in pairs]
        new = [b for b in self._bones if b not in pairs] + pairs if extend else pairs
        armatures = list(dict.fromkeys(a for a, _ in new))
        if new:
            armatures = [a for a in armatures if a != new[-1][0]] + [new[-1][0]]
        objects = armatures if new else ([] if not extend else self._objects)
        changed_bones = new != self._bones
        changed_objects = objects != self._objects
        self._bones, self._objects = new, objects
        if changed_objects:
            self.objects_changed.emit()
        if changed_bones:
            self.bones_changed.emit()
        if changed_bones or changed_objects:
            self.changed.emit()

    # keys
    @property
    def keys(self) -> frozenset[tuple[str, str]]:
        return frozenset(self._keys)

    def keys_of(self, curve_id: str) -> set[str]:
        return {k for c, k in self._keys if c == curve_id}

    def select_keys(self, pairs: Iterable[tuple[str, str]], *, extend: bool = False, toggle: bool = False) -> None:
        pairs = set(pairs)
        if toggle:
            new = self._keys ^ pairs
        elif extend:
            new = self._keys | pairs
        else:
            new = pairs
        if new != self._keys:
            self._keys = new
            self.keys_changed.emit()
            self.changed.emit()

    def missing_bones(self, document) -> bool:
        """Whether a selected bone no longer exists (renamed, deleted, undone)."""
        from animeditor.core.skeleton.armature import armature_of

        for armature_id, bone in self._bones:
            obj = document.objects.get(armature_id)
            try:
                if obj is None or bone not in armature_of(obj).index:
                    return True
            except (ValueError, KeyError, TypeError):
                return True
        return False

    def prune(self, document) -> None:
        """Forget selected objects, bones and keys that no longer exist (after undo, delete, load)."""
        from animeditor.core.skeleton.armature import armature_of

        objects = [o for o in self._objects if o in document.objects]
        keys = {(c, k) for c, k in self._keys if c in document.curves and k in document.curves[c].key_ids}
        bones = []
        for armature_id, bone in self._bones:
            obj = document.objects.get(armature_id)
            try:
                if obj is not None and bone in armature_of(obj).index:
                    bones.append((armature_id, bone))
            except (ValueError, KeyError, TypeError):
                pass
        if bones != self._bones:
            self._bones = bones
            self.bones_changed.emit()
        if objects != self._objects:
            self._objects = objects
            self.objects_changed.emit()
        if keys != self._keys:
            self._keys = keys
            self.keys_changed.emit()
        self.changed.emit()
