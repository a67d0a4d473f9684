"""Small widgets shared by the rotation inspector and the interpolation lab: number fields
(``gui.fields.NumberField``, edits merging into one undo step per editing session), and Euler-order
choosers with clear labels."""

from __future__ import annotations

import itertools

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QComboBox, QLabel

from animeditor.core.rotation.euler import EULER_ORDERS, parse_euler_order
from animeditor.gui.fields import NumberField as BlenderField

_merge_ids = itertools.count(40_000)  # one id per editing session of one field (or one dial drag)


def new_merge_id() -> int:
    """A merge id no other edit uses: commands pushed with it merge into one undo step."""
    return next(_merge_ids)


def order_label(order: str) -> str:
    """'XYZ (intrinsic)', 'xyz (extrinsic · Blender XYZ)', 'Quaternion' — how an order or rotation
    mode is shown (a lowercase Tait-Bryan order is Blender's Euler mode of the same letters)."""
    if order == "quaternion":
        return "Quaternion (w, x, y, z)"
    if parse_euler_order(order).intrinsic:
        return f"{order} (intrinsic)"
    blender = f" · Blender {order.upper()}" if len(set(order)) == 3 else ""
    return f"{order} (extrinsic{blender})"


ORDER_TOOLTIP = ("Uppercase: intrinsic, about the object's own (moving) axes — XYZ means R = Rx·Ry·Rz. "
                 "Lowercase: extrinsic, about the fixed world axes in the order written — xyz means "
                 "R = Rz·Ry·Rx (Blender's 'XYZ Euler'). The same strings as scipy's Rotation.from_euler.")


def order_combo(with_quaternion: bool = False) -> QComboBox:
    """A combo of the 24 Euler orders (intrinsic first), optionally followed by 'quaternion'."""
    box = QComboBox()
    for order in EULER_ORDERS + (("quaternion",) if with_quaternion else ()):
        box.addItem(order_label(order), order)
    box.setToolTip(ORDER_TOOLTIP)
    return box


def set_combo_data(box: QComboBox, data: str) -> None:
    """Select the item holding ``data`` without emitting."""
    box.blockSignals(True)
    box.setCurrentIndex(box.findData(data))
    box.blockSignals(False)


class NumberField(BlenderField):
    """The inspector's number field (``gui.fields.NumberField``: drag to scrub, click to type an
    expression, Ctrl+wheel); one merge id per editing session."""

    def __init__(self, decimals: int, step: float, suffix: str = "", limit: float = 1e6) -> None:
        super().__init__(decimals, step, suffix, limit)
        self.setMinimumWidth(58)


def value_label(text: str = "", *, mono: bool = True, selectable: bool = True) -> QLabel:
    """A read-only label for computed values (monospace, so columns of numbers line up)."""
    label = QLabel(text)
    if mono:
        label.setStyleSheet("font-family: monospace;")
    if selectable:
        label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
    return label


def fmt_vector(values, decimals: int = 4) -> str:
    """'(0.7071, 0.0000, …)' with a fixed number of decimals and no '-0.0000'."""
    parts = []
    for v in values:
        text = f"{float(v):.{decimals}f}"
        if text.startswith("-") and float(text) == 0.0:
            text = text[1:]
        parts.append(text)
    return "(" + ", ".join(parts) + ")"


__all__ = ["NumberField", "ORDER_TOOLTIP", "fmt_vector", "new_merge_id", "order_combo", "order_label",
           "set_combo_data", "value_label"]
