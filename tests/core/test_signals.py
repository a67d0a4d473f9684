import gc

import pytest

from animeditor.core.signals import Signal, SignalInstance


class Model:
    changed = Signal()
    moved = Signal(str, float)


class Receiver:
    def __init__(self):
        self.calls = []

    def on_moved(self, name, value):
        self.calls.append((name, value))

    def on_any(self):
        self.calls.append("any")


def test_each_instance_has_its_own_signal_and_the_class_keeps_the_declaration():
    a, b = Model(), Model()
    assert isinstance(a.moved, SignalInstance) and a.moved is a.moved and a.moved is not b.moved
    assert isinstance(Model.moved, Signal) and Model.moved.types == (str, float)
    seen = []
    a.moved.connect(lambda n, v: seen.append((n, v)))
    b.moved.emit("b", 2.0)
    a.moved.emit("a", 1.0)
    assert seen == [("a", 1.0)]


def test_slots_run_in_order_with_as_many_arguments_as_they_take():
    m, r = Model(), Receiver()
    m.moved.connect(r.on_moved)
    m.moved.connect(r.on_any)        # takes none of the two
    m.moved.connect(lambda name: r.calls.append(name))
    m.moved.connect(lambda *args: r.calls.append(args))
    m.moved.emit("x", 0.5)
    assert r.calls == [("x", 0.5), "any", "x", ("x", 0.5)]


def test_bound_methods_are_held_weakly_and_dropped_when_their_object_goes():
    m, r = Model(), Receiver()
    m.changed.connect(r.on_any)
    assert len(m.changed) == 1
    del r
    gc.collect()
    m.changed.emit()  # no error: the dead receiver is skipped and forgotten
    assert len(m.changed) == 0


def test_functions_are_held_strongly():
    m, seen = Model(), []

    def slot():
        seen.append(1)

    m.changed.connect(slot)
    del slot
    gc.collect()
    m.changed.emit()
    assert seen == [1]


def test_disconnect_one_everything_or_something_never_connected():
    m, r = Model(), Receiver()
    m.changed.connect(r.on_any)
    m.changed.connect(r.on_any)
    other = Receiver()
    m.changed.connect(other.on_any)
    m.changed.disconnect(r.on_any)   # every connection of it
    m.changed.disconnect(Receiver().on_any)  # not connected: fine
    m.changed.emit()
    assert r.calls == [] and other.calls == ["any"]
    m.changed.disconnect()
    m.changed.emit()
    assert other.calls == ["any"]


def test_a_slot_disconnected_during_an_emission_is_not_called_and_errors_propagate():
    m, late = Model(), Receiver()
    m.changed.connect(lambda: m.changed.disconnect(late.on_any))
    m.changed.connect(late.on_any)
    m.changed.emit()
    assert late.calls == []

    def broken():
        raise KeyError("slot failed")

    m.moved.connect(broken)
    with pytest.raises(KeyError):
        m.moved.emit("a", 1.0)
    with pytest.raises(TypeError):
        m.moved.connect(42)


def test_qt_object_methods_are_held_weakly_too():
    from PySide6.QtCore import QObject

    m = Model()
    obj = QObject()
    m.changed.connect(obj.deleteLater)  # a method of the extension type, not a Python function
    assert len(m.changed) == 1
    m.changed.disconnect(obj.deleteLater)
    assert len(m.changed) == 0
